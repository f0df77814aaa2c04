//! `ti-csv-source`'s config: which columns hold our fields (by header name or 0-based
//! index, since some exports leave header names blank) and where the time comes from.

use super::{check_source, require_path, sensor_over};
use runtime_sdk::NodeError;
use runtime_sdk::sensor::{PowerUnits, SensorConfig};
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::{Deserialize, Serialize, Serializer};
use std::fmt;
use std::path::PathBuf;

/// One CSV column: its header name (matched case-insensitively after trimming) or its
/// 0-based index (a column whose header name is blank can only be named so).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ColumnRef {
    Name(String),
    Index(usize),
}

impl From<&str> for ColumnRef {
    fn from(name: &str) -> Self {
        ColumnRef::Name(name.into())
    }
}

impl From<usize> for ColumnRef {
    fn from(index: usize) -> Self {
        ColumnRef::Index(index)
    }
}

impl fmt::Display for ColumnRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ColumnRef::Name(name) => write!(f, "`{}`", name.trim()),
            ColumnRef::Index(index) => write!(f, "column {index}"),
        }
    }
}

impl Serialize for ColumnRef {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            ColumnRef::Name(name) => s.serialize_str(name),
            ColumnRef::Index(index) => s.serialize_u64(*index as u64),
        }
    }
}

/// Hand-written rather than `#[serde(untagged)]`, whose error ("did not match any
/// variant") would not say what a column may be.
struct ColumnVisitor;

impl<'de> Visitor<'de> for ColumnVisitor {
    type Value = ColumnRef;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a CSV header name (string) or a 0-based column index (integer)")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<ColumnRef, E> {
        Ok(ColumnRef::Name(v.into()))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<ColumnRef, E> {
        usize::try_from(v).map(ColumnRef::Index).map_err(|_| E::custom(format!("column index {v} is too large")))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<ColumnRef, E> {
        match u64::try_from(v) {
            Ok(v) => self.visit_u64(v),
            Err(_) => Err(E::custom(format!("column index {v}: indexes count from 0, they cannot be negative"))),
        }
    }
}

impl<'de> Deserialize<'de> for ColumnRef {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(ColumnVisitor)
    }
}

/// Where a frame's time comes from.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub enum TimestampColumns {
    /// `Abs Time` if the header has it, else split date/time columns if it has them
    /// (see [`SPLIT_NAMES`]), else none.
    #[default]
    Auto,
    /// No time: stamps are seq × `period_ms`.
    None,
    /// One column of numbers in `timestamp_unit`.
    One(ColumnRef),
    /// Calendar columns: year, month, day, hour, minute, second (fractions allowed).
    Split(Box<[ColumnRef; 6]>),
}

/// Header names `auto` recognises for split date/time columns, per position (year,
/// month, day, hour, minute, second), matched case-insensitively; the six must be next
/// to each other and in this order, which is what tells month `m` from minute `m`.
pub const SPLIT_NAMES: [&[&str]; 6] = [
    &["year", "y"],
    &["month", "mon", "m"],
    &["day", "d"],
    &["hour", "h"],
    &["minute", "min", "m"],
    &["second", "sec", "s"],
];

impl From<&str> for TimestampColumns {
    /// One column by name (not `auto` / `none`: those are for configs).
    fn from(name: &str) -> Self {
        TimestampColumns::One(name.into())
    }
}

impl Serialize for TimestampColumns {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            TimestampColumns::Auto => s.serialize_str("auto"),
            TimestampColumns::None => s.serialize_str("none"),
            TimestampColumns::One(column) => column.serialize(s),
            TimestampColumns::Split(columns) => columns.serialize(s),
        }
    }
}

struct TimestampVisitor;

impl<'de> Visitor<'de> for TimestampVisitor {
    type Value = TimestampColumns;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(
            "`auto`, `none`, a header name or 0-based index, or a list of 6 (year, month, day, hour, minute, second)",
        )
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<TimestampColumns, E> {
        Ok(match v.trim() {
            t if t.eq_ignore_ascii_case("auto") => TimestampColumns::Auto,
            t if t.is_empty() || t.eq_ignore_ascii_case("none") => TimestampColumns::None,
            _ => TimestampColumns::One(ColumnRef::Name(v.into())),
        })
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<TimestampColumns, E> {
        ColumnVisitor.visit_u64(v).map(TimestampColumns::One)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<TimestampColumns, E> {
        ColumnVisitor.visit_i64(v).map(TimestampColumns::One)
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<TimestampColumns, A::Error> {
        let mut columns = Vec::new();
        while let Some(column) = seq.next_element::<ColumnRef>()? {
            columns.push(column);
            if columns.len() > 6 {
                break;
            }
        }
        let n = columns.len();
        let columns: [ColumnRef; 6] = columns.try_into().map_err(|_| {
            de::Error::custom(format!(
                "a list of date/time columns has 6 entries (year, month, day, hour, minute, second), got {}",
                if n > 6 { "more".to_string() } else { n.to_string() }
            ))
        })?;
        Ok(TimestampColumns::Split(Box::new(columns)))
    }
}

impl<'de> Deserialize<'de> for TimestampColumns {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(TimestampVisitor)
    }
}

/// Unit of a single timestamp column.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TimestampUnit {
    /// By column: `Abs Time` is epoch seconds, any other column milliseconds.
    #[default]
    Auto,
    S,
    Ms,
    Us,
    Ns,
}

impl TimestampUnit {
    /// Nanoseconds per unit; `Auto` is resolved by the reader first.
    pub fn ns(self) -> u64 {
        match self {
            TimestampUnit::S => 1_000_000_000,
            TimestampUnit::Ms | TimestampUnit::Auto => 1_000_000,
            TimestampUnit::Us => 1_000,
            TimestampUnit::Ns => 1,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            TimestampUnit::Auto => "auto",
            TimestampUnit::S => "s",
            TimestampUnit::Ms => "ms",
            TimestampUnit::Us => "us",
            TimestampUnit::Ns => "ns",
        }
    }
}

/// Which columns hold our fields.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TiColumns {
    pub frame: ColumnRef,
    pub x: ColumnRef,
    pub y: ColumnRef,
    pub z: ColumnRef,
    pub v: ColumnRef,
    pub power: ColumnRef,
    pub timestamp: TimestampColumns,
}

impl Default for TiColumns {
    fn default() -> Self {
        TiColumns {
            frame: "Frame #".into(),
            x: "X".into(),
            y: "Y".into(),
            z: "Z".into(),
            v: "Doppler".into(),
            power: "Intensity".into(),
            timestamp: TimestampColumns::Auto,
        }
    }
}

impl TiColumns {
    /// (config key, column) of the point fields, frame number first.
    pub fn fields(&self) -> [(&'static str, &ColumnRef); 6] {
        [("frame", &self.frame), ("x", &self.x), ("y", &self.y), ("z", &self.z), ("v", &self.v), ("power", &self.power)]
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TiCsvConfig {
    /// CSV export to read.
    pub path: PathBuf,
    pub columns: TiColumns,
    /// Unit of a single timestamp column.
    pub timestamp_unit: TimestampUnit,
    /// One ASCII character, e.g. "," or ";" or "\t".
    pub delimiter: String,
    pub frame_id: String,
    /// Frames with more points are skipped with a warning.
    pub max_points: usize,
    /// Frame period for stamps when the file has no usable time: stamp = seq × period.
    pub period_ms: f64,
    #[serde(deserialize_with = "ti_sensor")]
    pub sensor: SensorConfig,
}

/// The TI demo visualizer's `Intensity` is a raw linear value (MARS: 5–240, i.e. 7–24
/// dB), and its axes are TI's: so are the defaults.
pub fn ti_default_sensor() -> SensorConfig {
    SensorConfig { power_units: PowerUnits::Linear, ..SensorConfig::default() }
}

fn ti_sensor<'de, D: Deserializer<'de>>(d: D) -> Result<SensorConfig, D::Error> {
    sensor_over(ti_default_sensor(), d)
}

impl Default for TiCsvConfig {
    fn default() -> Self {
        TiCsvConfig {
            path: PathBuf::new(),
            columns: TiColumns::default(),
            timestamp_unit: TimestampUnit::Auto,
            delimiter: ",".into(),
            frame_id: "radar".into(),
            max_points: 100_000,
            period_ms: 100.0,
            sensor: ti_default_sensor(),
        }
    }
}

impl TiCsvConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        require_path(&self.path, "read, e.g. `path: captures/iwr6843.csv`")?;
        self.delimiter_byte()?;
        let mut named: Vec<(String, &ColumnRef)> =
            self.columns.fields().iter().map(|(key, c)| (format!("columns.{key}"), *c)).collect();
        match &self.columns.timestamp {
            TimestampColumns::One(c) => named.push(("columns.timestamp".into(), c)),
            TimestampColumns::Split(cs) => {
                if self.timestamp_unit != TimestampUnit::Auto {
                    return Err(NodeError::new(
                        "config.timestamp_unit: applies to one timestamp column; date/time columns are calendar time",
                    ));
                }
                named.extend(cs.iter().enumerate().map(|(i, c)| (format!("columns.timestamp[{i}]"), c)));
            }
            TimestampColumns::Auto | TimestampColumns::None => {}
        }
        for (key, column) in named {
            if matches!(column, ColumnRef::Name(name) if name.trim().is_empty()) {
                return Err(NodeError::new(format!(
                    "config.{key}: empty; set the CSV header name of that column, or its 0-based index when \
                     its header name is blank (e.g. `{key}: 6`)"
                )));
            }
        }
        check_source(self.max_points, Some(self.period_ms), &self.sensor)
    }

    pub fn delimiter_byte(&self) -> Result<u8, NodeError> {
        match self.delimiter.as_bytes() {
            [b] if b.is_ascii() => Ok(*b),
            _ => Err(NodeError::new(format!(
                "config.delimiter: must be one ASCII character such as \",\", \";\" or \"\\t\", got {:?}",
                self.delimiter
            ))),
        }
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "TI mmWave demo CSV export to read (required)"),
        (
            "columns",
            "our fields' columns: frame, x, y, z, v, power — header name (case-insensitive) or 0-based index; \
             timestamp: auto | none | column | [year, month, day, hour, minute, second]",
        ),
        ("timestamp_unit", "unit of one timestamp column: auto (Abs Time = s, others ms) | s | ms | us | ns"),
        ("delimiter", "field separator, one ASCII character"),
        ("frame_id", "frame id written into every header"),
        ("max_points", "frames with more points are skipped with a warning"),
        ("period_ms", "without usable timestamps: stamp = seq × period (said once at start)"),
        (
            "sensor",
            "mounting and units (default: axes ti, power_units linear): {x, y, height, yaw, pitch, roll, axes, \
             power_units, power_scale, power_offset, invert_doppler}",
        ),
    ];
}
