//! Checking one recording line. Every problem becomes a [`LineError`] — a reason for the
//! summary and a message that says where (point index, field, column) — never a panic.
//!
//! The line is deserialized by hand-written visitors rather than `derive`, so that they
//! can say which point is wrong and stop storing points past `max_points`.

use super::{RecordedFrame, SkipReason};
use runtime_sdk::schemas::{GroundTruth, Header, Point, PointCloud, TruthObject};
use serde::Deserialize;
use serde::de::{self, DeserializeSeed, Deserializer, Error as _, IgnoredAny, MapAccess, SeqAccess, Visitor};
use std::cell::Cell;
use std::fmt;

const POINT_FIELDS: [&str; 5] = ["x", "y", "z", "v", "power"];

/// What a line may leave out, and the limit on its size.
#[derive(Clone, Debug)]
pub struct LineDefaults<'a> {
    pub frame_id: &'a str,
    /// Used when the line has no `seq`: the frame's index in the file.
    pub seq: u64,
    /// Used when the line has no `stamp_ns`: `seq × period_ns`.
    pub period_ns: u64,
    pub max_points: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct LineError {
    pub reason: SkipReason,
    pub message: String,
}

impl LineError {
    fn new(reason: SkipReason, message: impl Into<String>) -> Self {
        LineError { reason, message: message.into() }
    }
}

/// Parses and checks one line (without its newline).
pub fn parse_line(bytes: &[u8], defaults: &LineDefaults<'_>) -> Result<RecordedFrame, LineError> {
    let ctx = Ctx::new(defaults.max_points);
    let mut de = serde_json::Deserializer::from_slice(bytes);
    let raw = LineSeed(&ctx).deserialize(&mut de).and_then(|raw| de.end().map(|()| raw));
    let raw = raw.map_err(|e| describe(&e, &ctx))?;

    let points = raw.points.ok_or_else(|| LineError::new(SkipReason::BadField, "missing field `points`"))?;
    let seq = raw.seq.unwrap_or(defaults.seq);
    let header = Header {
        seq,
        stamp_ns: raw.stamp_ns.unwrap_or_else(|| seq.saturating_mul(defaults.period_ns)),
        frame_id: raw.frame_id.unwrap_or_else(|| defaults.frame_id.to_string()),
    };
    let truth = match raw.truth {
        None => None,
        Some(truth) => Some(check_truth(truth, &header, points.len())?),
    };
    Ok(RecordedFrame { cloud: PointCloud { header, points }, truth })
}

fn check_truth(truth: RawTruth, header: &Header, n_points: usize) -> Result<GroundTruth, LineError> {
    let labels = match truth.labels {
        Some(labels) if labels.len() == n_points => labels,
        Some(labels) => {
            return Err(LineError::new(
                SkipReason::LabelCount,
                format!("truth has {} labels but the frame has {n_points} points (one label per point)", labels.len()),
            ));
        }
        None if n_points == 0 => Vec::new(),
        None => {
            return Err(LineError::new(
                SkipReason::LabelCount,
                format!("truth has no `labels` but the frame has {n_points} points (one label per point)"),
            ));
        }
    };
    // serde_json already refuses numbers outside the f32 range; this keeps the promise
    // should that ever change.
    for (i, o) in truth.objects.iter().enumerate() {
        if !o.position.iter().chain(&o.velocity).chain(&o.extent).all(|v| v.is_finite()) {
            return Err(LineError::new(
                SkipReason::NonFinite,
                format!("truth object {i} (id {}) has a non-finite value", o.id),
            ));
        }
    }
    Ok(GroundTruth { header: header.clone(), scenario: truth.scenario, objects: truth.objects, point_labels: labels })
}

/// Turns a serde_json error into a reason and a message with the column, using what the
/// visitors recorded about where they were.
fn describe(err: &serde_json::Error, ctx: &Ctx) -> LineError {
    let full = err.to_string();
    let suffix = format!(" at line {} column {}", err.line(), err.column());
    let text = full.strip_suffix(&suffix).unwrap_or(&full);
    let column = err.column();
    if let Some(reason) = ctx.reason.get() {
        return LineError::new(reason, text);
    }
    let place = match ctx.point.get() {
        Some((index, field)) => format!("point {index} {}", POINT_FIELDS[field]),
        None => ctx.field.get().to_string(),
    };
    if text.starts_with("number out of range") {
        return LineError::new(
            SkipReason::NonFinite,
            format!("{place}: number out of the f32 range (column {column}); values must be finite"),
        );
    }
    match (err.classify(), ctx.section.get()) {
        (serde_json::error::Category::Data, Section::Points) => {
            LineError::new(SkipReason::BadPoint, format!("{text} (column {column})"))
        }
        (serde_json::error::Category::Data, Section::Truth) => {
            LineError::new(SkipReason::BadTruth, format!("truth: {text} (column {column})"))
        }
        (serde_json::error::Category::Data, Section::Top) => {
            LineError::new(SkipReason::BadField, format!("{text} (column {column})"))
        }
        _ => LineError::new(SkipReason::InvalidJson, format!("invalid JSON: {text} (column {column})")),
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Section {
    Top,
    Points,
    Truth,
}

/// Where the visitors are, so that an error raised by serde_json itself (which knows
/// only a column) can still name the point or field.
struct Ctx {
    max_points: usize,
    /// Set by our own checks, which know the reason better than the error category.
    reason: Cell<Option<SkipReason>>,
    section: Cell<Section>,
    field: Cell<&'static str>,
    /// (point index, value index) being read.
    point: Cell<Option<(usize, usize)>>,
}

impl Ctx {
    fn new(max_points: usize) -> Ctx {
        Ctx {
            max_points,
            reason: Cell::new(None),
            section: Cell::new(Section::Top),
            field: Cell::new("frame"),
            point: Cell::new(None),
        }
    }

    fn fail<E: de::Error>(&self, reason: SkipReason, message: String) -> E {
        self.reason.set(Some(reason));
        E::custom(message)
    }
}

#[derive(Default)]
struct RawLine {
    seq: Option<u64>,
    stamp_ns: Option<u64>,
    frame_id: Option<String>,
    points: Option<Vec<Point>>,
    truth: Option<RawTruth>,
}

#[derive(Deserialize)]
struct RawTruth {
    #[serde(default)]
    scenario: String,
    #[serde(default)]
    objects: Vec<TruthObject>,
    #[serde(default)]
    labels: Option<Vec<i32>>,
}

#[derive(Deserialize)]
#[serde(field_identifier, rename_all = "snake_case")]
enum Field {
    Seq,
    StampNs,
    FrameId,
    Points,
    Truth,
    #[serde(other)]
    Other,
}

/// Each seed below is its own visitor: deserializing it asks for the one shape it visits
/// (`$how`, e.g. `deserialize_seq`).
macro_rules! seed_visits {
    ($seed:ident, $value:ty, $how:ident) => {
        impl<'de> DeserializeSeed<'de> for $seed<'_> {
            type Value = $value;
            fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<$value, D::Error> {
                d.$how(self)
            }
        }
    };
}

struct LineSeed<'c>(&'c Ctx);

seed_visits!(LineSeed, RawLine, deserialize_map);

impl<'de> Visitor<'de> for LineSeed<'_> {
    type Value = RawLine;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a frame object {\"seq\", \"stamp_ns\", \"frame_id\", \"points\", \"truth\"}")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<RawLine, A::Error> {
        let ctx = self.0;
        let mut line = RawLine::default();
        let mut seen = [false; 5];
        let mut first = |i: usize, name: &'static str| {
            ctx.field.set(name);
            if std::mem::replace(&mut seen[i], true) { Err(A::Error::duplicate_field(name)) } else { Ok(()) }
        };
        while let Some(key) = map.next_key::<Field>()? {
            match key {
                Field::Seq => {
                    first(0, "seq")?;
                    line.seq = map.next_value()?;
                }
                Field::StampNs => {
                    first(1, "stamp_ns")?;
                    line.stamp_ns = map.next_value()?;
                }
                Field::FrameId => {
                    first(2, "frame_id")?;
                    line.frame_id = map.next_value()?;
                }
                Field::Points => {
                    first(3, "points")?;
                    ctx.section.set(Section::Points);
                    line.points = Some(map.next_value_seed(PointsSeed(ctx))?);
                    ctx.section.set(Section::Top);
                }
                Field::Truth => {
                    first(4, "truth")?;
                    ctx.section.set(Section::Truth);
                    line.truth = map.next_value()?;
                    ctx.section.set(Section::Top);
                }
                Field::Other => {
                    ctx.field.set("an unknown field");
                    map.next_value::<IgnoredAny>()?;
                }
            }
        }
        Ok(line)
    }
}

struct PointsSeed<'c>(&'c Ctx);

seed_visits!(PointsSeed, Vec<Point>, deserialize_seq);

impl<'de> Visitor<'de> for PointsSeed<'_> {
    type Value = Vec<Point>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("`points` as an array of [x, y, z, v, power] arrays")
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Vec<Point>, A::Error> {
        let ctx = self.0;
        let mut points = Vec::new();
        let count = count_seq(&mut seq, |seq, index| {
            (index < ctx.max_points)
                .then(|| seq.next_element_seed(PointSeed { ctx, index }).map(|p| p.map(|p| points.push(p)).is_some()))
        })?;
        if count > ctx.max_points {
            let msg = format!("frame has {count} points, more than max_points = {}", ctx.max_points);
            return Err(ctx.fail(SkipReason::TooManyPoints, msg));
        }
        Ok(points)
    }
}

/// Counts the elements of `seq`: `read(seq, i)` reads element `i` (whether there was one)
/// until it returns `None`, a limit; past it the rest are only counted, so the error can
/// say how many while the memory stays bounded.
fn count_seq<'de, A: SeqAccess<'de>>(
    seq: &mut A,
    mut read: impl FnMut(&mut A, usize) -> Option<Result<bool, A::Error>>,
) -> Result<usize, A::Error> {
    let mut count = 0usize;
    loop {
        let more = match read(seq, count) {
            Some(more) => more?,
            None => seq.next_element::<IgnoredAny>()?.is_some(),
        };
        if !more {
            return Ok(count);
        }
        count += 1;
    }
}

struct PointSeed<'c> {
    ctx: &'c Ctx,
    index: usize,
}

seed_visits!(PointSeed, Point, deserialize_seq);

impl<'de> Visitor<'de> for PointSeed<'_> {
    type Value = Point;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "point {} as an array [x, y, z, v, power]", self.index)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Point, A::Error> {
        let ctx = self.ctx;
        let mut values = [0f32; 5];
        let index = self.index;
        let count = count_seq(&mut seq, |seq, field| {
            let slot = values.get_mut(field)?;
            ctx.point.set(Some((index, field)));
            Some(seq.next_element_seed(ValueSeed { ctx, index, field }).map(|v| v.map(|v| *slot = v).is_some()))
        })?;
        ctx.point.set(None);
        if count != 5 {
            let msg = format!("point {} has {count} values, expected 5 (x, y, z, v, power)", self.index);
            return Err(ctx.fail(SkipReason::BadPoint, msg));
        }
        let [x, y, z, v, power] = values;
        Ok(Point { x, y, z, v, power })
    }
}

struct ValueSeed<'c> {
    ctx: &'c Ctx,
    index: usize,
    field: usize,
}

impl ValueSeed<'_> {
    fn finite<E: de::Error>(&self, value: f32, shown: &dyn fmt::Display) -> Result<f32, E> {
        if value.is_finite() {
            Ok(value)
        } else {
            let name = POINT_FIELDS.get(self.field).copied().unwrap_or("value");
            let msg = format!("point {} {name} = {shown} is not a finite f32", self.index);
            Err(self.ctx.fail(SkipReason::NonFinite, msg))
        }
    }
}

// deserialize_f32 (with serde_json's float_roundtrip) rounds the decimal straight to f32:
// a written f32 reads back bit for bit.
seed_visits!(ValueSeed, f32, deserialize_f32);

impl<'de> Visitor<'de> for ValueSeed<'_> {
    type Value = f32;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = POINT_FIELDS.get(self.field).copied().unwrap_or("value");
        write!(f, "a finite number for {name} of point {}", self.index)
    }

    fn visit_f32<E: de::Error>(self, v: f32) -> Result<f32, E> {
        self.finite(v, &v)
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<f32, E> {
        self.finite(v as f32, &v)
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<f32, E> {
        Ok(v as f32)
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<f32, E> {
        Ok(v as f32)
    }
}
