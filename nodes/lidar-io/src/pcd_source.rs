//! PCD frames (ASCII, binary and binary_compressed, version 0.7) through `pcd-rs`.
//!
//! Fields `x`, `y`, `z` are required, `intensity` is optional (→ power, else 0); any
//! numeric type is read. Points with a non-finite coordinate or intensity are dropped
//! and counted: PCL writes NaN points into organized clouds (`is_dense` false), so they
//! are expected data, not corruption.

use pcd_rs::{DataKind, DynReader, Field};
use runtime_sdk::schemas::Point;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct PcdFrame {
    pub points: Vec<Point>,
    pub dropped_non_finite: u64,
}

/// What we need to know of the header before handing the bytes to `pcd-rs`.
struct HeaderFacts {
    /// Lines up to and including `DATA`.
    lines: usize,
    /// Where the data starts.
    data_offset: usize,
    compressed: bool,
    points: Option<u64>,
    /// Bytes per point from SIZE × COUNT.
    point_bytes: Option<u64>,
}

fn numbers(tokens: &[&str]) -> Option<Vec<u64>> {
    tokens.iter().map(|t| t.parse().ok()).collect()
}

fn scan_header(bytes: &[u8]) -> Option<HeaderFacts> {
    let (mut offset, mut lines) = (0, 0);
    let (mut points, mut sizes, mut counts) = (None, None, None);
    while offset < bytes.len() {
        let end = bytes[offset..]
            .iter()
            .position(|&b| b == b'\n')
            .map_or(bytes.len(), |i| offset + i + 1);
        let line = String::from_utf8_lossy(&bytes[offset..end]);
        let content = line.split('#').next().unwrap_or("");
        let tokens: Vec<&str> = content.split_ascii_whitespace().collect();
        (offset, lines) = (end, lines + 1);
        match tokens.split_first() {
            Some((key, rest)) if key.eq_ignore_ascii_case("POINTS") => {
                points = numbers(rest).and_then(|n| n.first().copied())
            }
            Some((key, rest)) if key.eq_ignore_ascii_case("SIZE") => sizes = numbers(rest),
            Some((key, rest)) if key.eq_ignore_ascii_case("COUNT") => counts = numbers(rest),
            Some((key, rest)) if key.eq_ignore_ascii_case("DATA") => {
                let point_bytes = sizes.map(|sizes: Vec<u64>| {
                    let counts = counts.unwrap_or_else(|| vec![1; sizes.len()]);
                    sizes
                        .iter()
                        .zip(counts.iter().chain(std::iter::repeat(&1)))
                        .map(|(s, c)| s * (*c).max(1))
                        .sum()
                });
                let compressed = rest.first() == Some(&"binary_compressed");
                return Some(HeaderFacts {
                    lines,
                    data_offset: offset,
                    compressed,
                    points,
                    point_bytes,
                });
            }
            _ => {}
        }
    }
    None
}

/// `pcd-rs` trusts the two sizes in front of compressed data (it allocates them and
/// indexes by POINTS): check them against the file first.
fn check_compressed(bytes: &[u8], facts: &HeaderFacts, name: &str) -> Result<(), String> {
    let at = facts.data_offset;
    let Some(sizes) = bytes.get(at..at + 8) else {
        return Err(format!(
            "{name}: binary_compressed data (byte {at}) is shorter than its 8-byte size prefix"
        ));
    };
    let compressed = u32::from_le_bytes(sizes[..4].try_into().expect("4 bytes")) as usize;
    let uncompressed = u32::from_le_bytes(sizes[4..].try_into().expect("4 bytes")) as u64;
    let left = bytes.len() - at - 8;
    if compressed > left {
        return Err(format!(
            "{name}: binary_compressed data (byte {at}) says {compressed} compressed bytes, but the file has {left} after the sizes"
        ));
    }
    if let (Some(points), Some(point_bytes)) = (facts.points, facts.point_bytes) {
        let expected = points.saturating_mul(point_bytes);
        if uncompressed != expected {
            return Err(format!(
                "{name}: binary_compressed data (byte {at}) says {uncompressed} uncompressed bytes, \
                 but POINTS {points} × {point_bytes} bytes per point is {expected}"
            ));
        }
    }
    Ok(())
}

fn first_value(field: &Field) -> Option<f64> {
    Some(match field {
        Field::I8(v) => *v.first()? as f64,
        Field::I16(v) => *v.first()? as f64,
        Field::I32(v) => *v.first()? as f64,
        Field::I64(v) => *v.first()? as f64,
        Field::U8(v) => *v.first()? as f64,
        Field::U16(v) => *v.first()? as f64,
        Field::U32(v) => *v.first()? as f64,
        Field::U64(v) => *v.first()? as f64,
        Field::F32(v) => *v.first()? as f64,
        Field::F64(v) => *v.first()?,
    })
}

/// The points of one PCD file's bytes; `name` (the file) goes into every error.
pub fn decode(bytes: &[u8], name: &str) -> Result<PcdFrame, String> {
    let facts = scan_header(bytes)
        .ok_or_else(|| format!("{name}: no DATA line: not a PCD file, or its header is cut"))?;
    if facts.compressed {
        check_compressed(bytes, &facts, name)?;
    }
    guard_panics(name, || read_points(bytes, name, &facts))
}

/// pcd-rs indexes by sizes taken from the file; `check_compressed` mirrors its header
/// parsing to refuse the ones we know of, and the fuzzer (`fuzz/`, target `pcd`) found
/// no other panic. Should one remain, it becomes an error naming the file instead of
/// unwinding through the node.
fn guard_panics(
    name: &str,
    read: impl FnOnce() -> Result<PcdFrame, String> + std::panic::UnwindSafe,
) -> Result<PcdFrame, String> {
    std::panic::catch_unwind(read).unwrap_or_else(|panic| {
        let why = panic
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_default();
        Err(format!(
            "{name}: pcd-rs panicked reading it ({why}): a malformed PCD file"
        ))
    })
}

fn read_points(bytes: &[u8], name: &str, facts: &HeaderFacts) -> Result<PcdFrame, String> {
    let reader = DynReader::from_bytes(bytes).map_err(|e| format!("{name}: {e}"))?;
    let meta = reader.meta().clone();
    let index_of = |wanted: &str| -> Result<Option<usize>, String> {
        let Some(i) = meta.field_defs.iter().position(|f| f.name == wanted) else {
            return Ok(None);
        };
        match meta.field_defs[i].count {
            1 => Ok(Some(i)),
            n => Err(format!(
                "{name}: field `{wanted}` has COUNT {n}; one value per point is read"
            )),
        }
    };
    let mut axes = [0; 3];
    for (axis, wanted) in axes.iter_mut().zip(["x", "y", "z"]) {
        *axis = index_of(wanted)?.ok_or_else(|| {
            let names: Vec<&str> = meta.field_defs.iter().map(|f| f.name.as_str()).collect();
            format!(
                "{name}: no field `{wanted}` (FIELDS {}); x, y and z are required",
                names.join(" ")
            )
        })?;
    }
    let intensity = index_of("intensity")?;

    let mut frame = PcdFrame {
        // POINTS is outside bytes: no more than the file could hold (a point takes a byte
        // at least, compressed ones too, nearly) is reserved up front.
        points: Vec::with_capacity(meta.num_points.min(bytes.len() as u64).min(10_000_000) as usize),
        ..PcdFrame::default()
    };
    for (i, record) in reader.enumerate() {
        let record = record.map_err(|e| {
            let place = match meta.data {
                DataKind::Ascii => format!("line {}", facts.lines + i + 1),
                DataKind::Binary => format!(
                    "byte {}",
                    facts.data_offset as u64 + i as u64 * facts.point_bytes.unwrap_or(0)
                ),
                DataKind::BinaryCompressed => "in the decompressed data".into(),
            };
            format!("{name}: point {i} ({place}) of {}: {e}", meta.num_points)
        })?;
        let value = |field: usize| first_value(&record.0[field]).unwrap_or(f64::NAN) as f32;
        let [x, y, z] = axes.map(value);
        let power = intensity.map_or(0.0, value);
        if [x, y, z, power].iter().all(|v| v.is_finite()) {
            frame.points.push(Point {
                x,
                y,
                z,
                v: 0.0,
                power,
            });
        } else {
            frame.dropped_non_finite += 1;
        }
    }
    Ok(frame)
}

#[cfg(test)]
pub(crate) mod tests;
