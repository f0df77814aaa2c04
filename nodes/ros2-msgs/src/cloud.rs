//! `sensor_msgs/msg/PointCloud2` ⇄ our `PointCloud`.
//!
//! Written: one row (height 1) of 20-byte points, fields `x y z doppler power`, FLOAT32,
//! little-endian. Read: any cloud a ROS driver publishes — organised or not, any point
//! layout, either byte order, fields of any PointField datatype — as long as it has x, y
//! and z; doppler comes from `doppler` or `velocity`, power from `power` or `intensity`,
//! 0 when the cloud has neither.

use crate::cdr::{CdrError, Reader, Writer};
use crate::header::{self, EncodeError};
use schemas::{Point, PointCloud};

pub const TYPE: &str = "sensor_msgs/msg/PointCloud2";

/// PointField datatype constants.
pub const INT8: u8 = 1;
pub const UINT8: u8 = 2;
pub const INT16: u8 = 3;
pub const UINT16: u8 = 4;
pub const INT32: u8 = 5;
pub const UINT32: u8 = 6;
pub const FLOAT32: u8 = 7;
pub const FLOAT64: u8 = 8;

const FIELDS: [&str; 5] = ["x", "y", "z", "doppler", "power"];
const POINT_STEP: u32 = 4 * FIELDS.len() as u32;

/// A PointField.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    pub name: String,
    pub offset: u32,
    pub datatype: u8,
    pub count: u32,
}

fn size_of(datatype: u8) -> Option<usize> {
    match datatype {
        INT8 | UINT8 => Some(1),
        INT16 | UINT16 => Some(2),
        INT32 | UINT32 | FLOAT32 => Some(4),
        FLOAT64 => Some(8),
        _ => None,
    }
}

fn type_name(datatype: u8) -> &'static str {
    match datatype {
        INT8 => "INT8",
        UINT8 => "UINT8",
        INT16 => "INT16",
        UINT16 => "UINT16",
        INT32 => "INT32",
        UINT32 => "UINT32",
        FLOAT32 => "FLOAT32",
        FLOAT64 => "FLOAT64",
        _ => "unknown",
    }
}

pub fn encode(cloud: &PointCloud) -> Result<Vec<u8>, EncodeError> {
    let n = cloud.points.len();
    let row_step = u32::try_from(n)
        .ok()
        .and_then(|n| n.checked_mul(POINT_STEP))
        .ok_or_else(|| EncodeError(format!("{n} points do not fit a PointCloud2 row")))?;
    let mut w = Writer::new();
    header::write(&mut w, &cloud.header)?;
    w.u32(1);
    w.u32(n as u32);
    w.len(FIELDS.len());
    for (i, name) in FIELDS.iter().enumerate() {
        w.string(name);
        w.u32(4 * i as u32);
        w.u8(FLOAT32);
        w.u32(1);
    }
    w.bool(false);
    w.u32(POINT_STEP);
    w.u32(row_step);
    let mut data = Vec::with_capacity(row_step as usize);
    for p in &cloud.points {
        for v in [p.x, p.y, p.z, p.v, p.power] {
            data.extend_from_slice(&v.to_le_bytes());
        }
    }
    w.bytes(&data);
    let dense = cloud
        .points
        .iter()
        .all(|p| p.x.is_finite() && p.y.is_finite() && p.z.is_finite());
    w.bool(dense);
    Ok(w.finish())
}

/// A decoded PointCloud2, its point data not yet interpreted.
#[derive(Clone, Debug, PartialEq)]
pub struct PointCloud2<'a> {
    pub header: schemas::Header,
    pub height: u32,
    pub width: u32,
    pub fields: Vec<Field>,
    pub is_bigendian: bool,
    pub point_step: u32,
    pub row_step: u32,
    pub data: &'a [u8],
    pub is_dense: bool,
}

/// Decode the CDR message; `seq` becomes the header's seq (ROS 2 headers have none).
pub fn decode(bytes: &[u8], seq: u64) -> Result<PointCloud2<'_>, CdrError> {
    let mut r = Reader::new(bytes)?;
    let header = header::read(&mut r, seq)?;
    let height = r.u32("height")?;
    let width = r.u32("width")?;
    // A PointField is at least 13 bytes (a 1-byte string, offset, datatype, count).
    let n = r.len("fields", 13)?;
    let mut fields = Vec::with_capacity(n);
    for i in 0..n {
        fields.push(Field {
            name: r.string(&format!("fields[{i}].name"))?,
            offset: r.u32(&format!("fields[{i}].offset"))?,
            datatype: r.u8(&format!("fields[{i}].datatype"))?,
            count: r.u32(&format!("fields[{i}].count"))?,
        });
    }
    Ok(PointCloud2 {
        header,
        height,
        width,
        fields,
        is_bigendian: r.bool("is_bigendian")?,
        point_step: r.u32("point_step")?,
        row_step: r.u32("row_step")?,
        data: r.bytes("data")?,
        is_dense: r.bool("is_dense")?,
    })
}

/// Where one of our values is in a point.
struct Slot {
    offset: usize,
    datatype: u8,
}

impl PointCloud2<'_> {
    /// The first field named one of `names`, checked against the point layout.
    fn slot(&self, names: &[&str]) -> Result<Option<Slot>, String> {
        let Some(f) = self
            .fields
            .iter()
            .find(|f| names.contains(&f.name.as_str()))
        else {
            return Ok(None);
        };
        let Some(size) = size_of(f.datatype) else {
            return Err(format!(
                "field `{}` has datatype {}, not a PointField constant (INT8 = 1 … FLOAT64 = 8)",
                f.name, f.datatype
            ));
        };
        if f.count == 0 {
            return Err(format!("field `{}` has count 0: it holds no value", f.name));
        }
        let end = f.offset as usize + size;
        if end > self.point_step as usize {
            return Err(format!(
                "field `{}` ({} at offset {}) ends at byte {end} of a point, past point_step {}",
                f.name,
                type_name(f.datatype),
                f.offset,
                self.point_step
            ));
        }
        Ok(Some(Slot {
            offset: f.offset as usize,
            datatype: f.datatype,
        }))
    }

    fn value(&self, point: &[u8], s: &Slot) -> f32 {
        let b = &point[s.offset..];
        macro_rules! get {
            ($t:ty, $n:literal) => {{
                let a: [u8; $n] = b[..$n].try_into().expect("checked by slot()");
                if self.is_bigendian {
                    <$t>::from_be_bytes(a)
                } else {
                    <$t>::from_le_bytes(a)
                }
            }};
        }
        match s.datatype {
            INT8 => b[0] as i8 as f32,
            UINT8 => b[0] as f32,
            INT16 => get!(i16, 2) as f32,
            UINT16 => get!(u16, 2) as f32,
            INT32 => get!(i32, 4) as f32,
            UINT32 => get!(u32, 4) as f32,
            FLOAT32 => get!(f32, 4),
            _ => get!(f64, 8) as f32,
        }
    }

    /// Our cloud: every point of every row, in row-major order.
    pub fn to_cloud(&self) -> Result<PointCloud, String> {
        let names: Vec<&str> = self.fields.iter().map(|f| f.name.as_str()).collect();
        let mut xyz = Vec::new();
        for axis in ["x", "y", "z"] {
            match self.slot(&[axis])? {
                Some(s) => xyz.push(s),
                None => {
                    return Err(format!(
                        "no field `{axis}`: a cloud needs x, y and z (its fields: {})",
                        names.join(", ")
                    ));
                }
            }
        }
        let v = self.slot(&["doppler", "velocity"])?;
        let power = self.slot(&["power", "intensity"])?;
        let (width, step) = (self.width as usize, self.point_step as usize);
        let row_bytes = width
            .checked_mul(step)
            .filter(|b| *b <= self.row_step as usize);
        if width > 0 && row_bytes.is_none() {
            return Err(format!(
                "row_step {} is less than width {width} × point_step {step}",
                self.row_step
            ));
        }
        let need = (self.height as usize).checked_mul(self.row_step as usize);
        if width > 0 && need.is_none_or(|n| n > self.data.len()) {
            return Err(format!(
                "data holds {} bytes, less than height {} × row_step {}",
                self.data.len(),
                self.height,
                self.row_step
            ));
        }
        let mut points = Vec::with_capacity(self.height as usize * width);
        if width > 0 {
            for row in self
                .data
                .chunks(self.row_step as usize)
                .take(self.height as usize)
            {
                for point in row.chunks(step).take(width) {
                    let get = |s: &Option<Slot>| s.as_ref().map_or(0.0, |s| self.value(point, s));
                    points.push(Point {
                        x: self.value(point, &xyz[0]),
                        y: self.value(point, &xyz[1]),
                        z: self.value(point, &xyz[2]),
                        v: get(&v),
                        power: get(&power),
                    });
                }
            }
        }
        Ok(PointCloud {
            header: self.header.clone(),
            points,
        })
    }
}

/// CDR bytes of a PointCloud2 → our cloud; the error says what is wrong and, for bytes
/// that do not decode, where.
pub fn to_cloud(bytes: &[u8], seq: u64) -> Result<PointCloud, String> {
    decode(bytes, seq).map_err(|e| e.to_string())?.to_cloud()
}
