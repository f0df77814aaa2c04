//! The text `rostopic echo` prints for a ti_mmwave_rospkg point topic (RadHAR's format):
//! one point per block, blocks ended by `---`:
//!
//! ```text
//! header:
//!   seq: 1332214
//!   stamp:
//!     secs: 1561683369
//!     nsecs: 983682118
//!   frame_id: "ti_mmwave"
//! point_id: 0
//! x: 0.01171875
//! ...
//! velocity: 0.0
//! intensity: 30.7481651306
//! ---
//! ```
//!
//! - Keys nested under another are named with dots (`header.stamp.secs`); unknown keys
//!   are ignored. ROS 2's `sec` / `nanosec` are read as well as ROS 1's `secs` / `nsecs`.
//! - A frame starts at `point_id` 0 or at a point id that does not increase (a frame
//!   whose point 0 was lost still starts anew); `seq` counts frames from 0 (skipped ones
//!   included, so they leave a gap); the stamp is the first point's header stamp.
//! - A bad block costs one warning and is skipped; a bad block whose point id was read
//!   still delimits frames.
//! - Every point goes through the `sensor:` transform ([`Converter`]).
//!
//! Read line by line with lines capped at [`MAX_LINE_BYTES`]: files can be many GB.

use crate::config::{RosFields, RostopicSourceConfig, ros_default_sensor};
use crate::convert::Converter;
use crate::lines::read_bounded_line;
use crate::warnings::{Tally, Warnings};
use runtime_sdk::schemas::{Header, Point, PointCloud};
use runtime_sdk::sensor::SensorConfig;
use std::io::{self, BufRead};

#[cfg(test)]
mod tests;

/// Longest line kept; a longer one spoils its block.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

/// Nesting deeper than this is not a point message.
const MAX_DEPTH: usize = 8;

const STAMP_SECS: [&str; 2] = ["header.stamp.secs", "header.stamp.sec"];
const STAMP_NSECS: [&str; 2] = ["header.stamp.nsecs", "header.stamp.nanosec"];

#[derive(Clone, Debug)]
pub struct RostopicOptions {
    pub fields: RosFields,
    pub frame_id: String,
    pub max_points: usize,
    pub sensor: SensorConfig,
}

impl Default for RostopicOptions {
    fn default() -> Self {
        RostopicOptions {
            fields: RosFields::default(),
            frame_id: "radar".into(),
            max_points: 100_000,
            sensor: ros_default_sensor(),
        }
    }
}

impl RostopicOptions {
    pub fn from_config(config: &RostopicSourceConfig) -> Self {
        RostopicOptions {
            fields: config.fields.clone(),
            frame_id: config.frame_id.clone(),
            max_points: config.max_points,
            sensor: config.sensor.clone(),
        }
    }
}

/// One block being read.
#[derive(Default)]
struct Block {
    /// 0: no block open.
    start_line: u64,
    /// x, y, z, v, power.
    values: [Option<f32>; 5],
    point_id: Option<u64>,
    secs: Option<u64>,
    nsecs: Option<u64>,
    /// The first problem: (reason, line, message).
    error: Option<(&'static str, u64, String)>,
    /// (indent, key) of the keys the next lines may be nested under.
    path: Vec<(usize, String)>,
}

struct FrameBuilder {
    seq: u64,
    stamp_ns: Option<u64>,
    last_id: u64,
    first_line: u64,
    points: Vec<Point>,
    /// Good points, including those past `max_points` (not stored).
    point_count: usize,
}

/// Frame stamps seen, for the summary's period.
#[derive(Default)]
struct StampStats {
    first: Option<u64>,
    last: u64,
    steps: u64,
    min_step: u64,
    max_step: u64,
    backwards: u64,
}

pub struct RostopicReader<R> {
    input: R,
    name: String,
    options: RostopicOptions,
    converter: Converter,
    line: Vec<u8>,
    line_no: u64,
    block: Block,
    building: Option<FrameBuilder>,
    next_seq: u64,
    ended: bool,
    stamps: StampStats,
    pub frames_read: u64,
    pub points_read: u64,
    pub skipped_blocks: Tally,
    pub skipped_frames: Tally,
    pub warnings: Warnings,
}

/// What a value line means for the block.
enum Slot {
    Value(usize),
    PointId,
    Secs,
    Nsecs,
}

impl<R: BufRead> RostopicReader<R> {
    pub fn new(input: R, name: impl Into<String>, options: RostopicOptions) -> Self {
        RostopicReader {
            input,
            name: name.into(),
            converter: Converter::new(&options.sensor),
            options,
            line: Vec::new(),
            line_no: 0,
            block: Block::default(),
            building: None,
            next_seq: 0,
            ended: false,
            stamps: StampStats::default(),
            frames_read: 0,
            points_read: 0,
            skipped_blocks: Tally::default(),
            skipped_frames: Tally::default(),
            warnings: Warnings::quiet(),
        }
    }

    /// The next frame; bad blocks on the way are warned about, counted and skipped.
    /// `Err` only for I/O errors of the input itself.
    pub fn next_frame(&mut self) -> io::Result<Option<PointCloud>> {
        loop {
            if self.ended {
                return Ok(self.building.take().and_then(|frame| self.finish_frame(frame)));
            }
            let Some(end) = read_bounded_line(&mut self.input, &mut self.line, MAX_LINE_BYTES)? else {
                let mut done = None;
                if self.block.start_line != 0 {
                    // No `---` after the last block: the file was cut.
                    let line = self.block.start_line;
                    let message = "last block is incomplete (no `---` after it)".to_string();
                    self.block.error = Some(("truncated last block", line, message));
                    done = self.end_block();
                }
                self.ended = true;
                self.converter.finish(&mut self.warnings, &self.name);
                if done.is_some() {
                    return Ok(done);
                }
                continue;
            };
            self.line_no += 1;
            let too_long = end.len > MAX_LINE_BYTES;
            let text = self.line.strip_suffix(b"\r").unwrap_or(&self.line);
            if !too_long && text.trim_ascii() == b"---" {
                if self.block.start_line != 0
                    && let Some(done) = self.end_block()
                {
                    return Ok(Some(done));
                }
                continue;
            }
            if !too_long && text.trim_ascii().is_empty() {
                continue;
            }
            if self.block.start_line == 0 {
                self.block.start_line = self.line_no;
            }
            if self.block.error.is_none()
                && let Err((reason, message)) = self.read_line(too_long)
            {
                self.block.error = Some((reason, self.line_no, message));
            }
        }
    }

    /// One `key: value` line of the current block.
    fn read_line(&mut self, too_long: bool) -> Result<(), (&'static str, String)> {
        if too_long {
            return Err(("line too long", format!("line is longer than {MAX_LINE_BYTES} bytes")));
        }
        let raw = self.line.strip_suffix(b"\r").unwrap_or(&self.line);
        let text = std::str::from_utf8(raw).map_err(|_| ("not UTF-8", "line is not valid UTF-8".to_string()))?;
        let indent = text.len() - text.trim_start_matches(' ').len();
        let junk = || ("junk line", format!("`{}` is not `key: value`", shorten(text.trim())));
        let (key, value) = text.split_once(':').ok_or_else(junk)?;
        let (key, value) = (key.trim(), value.trim());
        if key.is_empty() {
            return Err(junk());
        }
        let path = &mut self.block.path;
        while path.last().is_some_and(|(i, _)| *i >= indent) {
            path.pop();
        }
        let full: String = path.iter().map(|(_, k)| k.as_str()).chain([key]).collect::<Vec<_>>().join(".");
        if value.is_empty() {
            if path.len() >= MAX_DEPTH {
                return Err(("junk line", format!("keys nested deeper than {MAX_DEPTH} levels")));
            }
            path.push((indent, key.to_string()));
            return Ok(());
        }
        let fields = &self.options.fields;
        let slot = if full == fields.point_id {
            Slot::PointId
        } else if STAMP_SECS.contains(&full.as_str()) {
            Slot::Secs
        } else if STAMP_NSECS.contains(&full.as_str()) {
            Slot::Nsecs
        } else if let Some(i) =
            [&fields.x, &fields.y, &fields.z, &fields.v, &fields.power].iter().position(|f| **f == full)
        {
            Slot::Value(i)
        } else {
            return Ok(());
        };
        let twice = || ("duplicate key", format!("`{full}` given twice in the block"));
        let block = &mut self.block;
        let integer = |what: &str| {
            value.parse::<u64>().map_err(|_| ("bad integer", format!("`{full}: {}` is not {what}", shorten(value))))
        };
        match slot {
            Slot::PointId if block.point_id.is_some() => return Err(twice()),
            Slot::PointId => block.point_id = Some(integer("a point id (a non-negative integer)")?),
            Slot::Secs if block.secs.is_some() => return Err(twice()),
            Slot::Secs => block.secs = Some(integer("whole seconds")?),
            Slot::Nsecs if block.nsecs.is_some() => return Err(twice()),
            Slot::Nsecs => {
                let ns = integer("nanoseconds (0 to 999999999)")?;
                if ns >= 1_000_000_000 {
                    return Err(("bad integer", format!("`{full}: {value}` is not nanoseconds (0 to 999999999)")));
                }
                block.nsecs = Some(ns);
            }
            Slot::Value(i) if block.values[i].is_some() => return Err(twice()),
            Slot::Value(i) => {
                let number: f64 = value
                    .parse()
                    .map_err(|_| ("not a number", format!("`{full}: {}` is not a number", shorten(value))))?;
                let number = number as f32;
                if !number.is_finite() {
                    return Err(("non-finite number", format!("`{full}: {}` is not a finite f32", shorten(value))));
                }
                block.values[i] = Some(number);
            }
        }
        Ok(())
    }

    /// Closes the current block: its point joins a frame, or it is warned about and
    /// counted. Returns a frame the block completed.
    fn end_block(&mut self) -> Option<PointCloud> {
        let block = std::mem::take(&mut self.block);
        let point = match self.check_block(&block) {
            Ok(point) => Some(point),
            Err((reason, line, message)) => {
                self.skipped_blocks.add(reason);
                self.warnings.warn(format!("{}:{line}: {message}; point skipped", self.name));
                None
            }
        };
        let id = block.point_id?;
        let starts = self.building.as_ref().is_none_or(|f| id == 0 || id <= f.last_id);
        let mut done = None;
        if starts {
            let frame = FrameBuilder {
                seq: self.next_seq,
                stamp_ns: None,
                last_id: id,
                first_line: block.start_line,
                points: Vec::new(),
                point_count: 0,
            };
            self.next_seq += 1;
            done = self.building.replace(frame).and_then(|f| self.finish_frame(f));
        }
        let frame = self.building.as_mut()?;
        frame.last_id = id;
        if let Some((point, stamp)) = point {
            frame.stamp_ns = frame.stamp_ns.or(Some(stamp));
            frame.point_count += 1;
            if frame.points.len() < self.options.max_points {
                frame.points.push(point);
            }
        }
        done
    }

    /// The block's point in the pipeline frame and its stamp, or why it is skipped.
    fn check_block(&mut self, block: &Block) -> Result<(Point, u64), (&'static str, u64, String)> {
        if let Some(error) = &block.error {
            return Err(error.clone());
        }
        let f = &self.options.fields;
        let keys = [f.x.as_str(), &f.y, &f.z, &f.v, &f.power];
        let mut missing: Vec<String> =
            keys.iter().zip(&block.values).filter(|(_, v)| v.is_none()).map(|(k, _)| format!("`{k}`")).collect();
        if block.point_id.is_none() {
            missing.push(format!("`{}`", f.point_id));
        }
        if block.secs.is_none() || block.nsecs.is_none() {
            missing.push("`header.stamp` (secs, nsecs)".into());
        }
        let line = block.start_line;
        if !missing.is_empty() {
            return Err(("missing field", line, format!("block has no {}", missing.join(", "))));
        }
        let [x, y, z, v, power] = block.values.map(Option::unwrap_or_default);
        let (secs, nsecs) = (block.secs.unwrap_or_default(), block.nsecs.unwrap_or_default());
        let stamp = secs.checked_mul(1_000_000_000).and_then(|ns| ns.checked_add(nsecs)).ok_or((
            "bad integer",
            line,
            format!("stamp {secs} s is past what nanoseconds since 1970 can hold"),
        ))?;
        let point =
            self.converter.point(Point { x, y, z, v, power }, &mut self.warnings, &self.name).map_err(|field| {
                ("non-finite number", line, format!("`{field}` is not a finite f32 after the sensor transform"))
            })?;
        Ok((point, stamp))
    }

    fn finish_frame(&mut self, frame: FrameBuilder) -> Option<PointCloud> {
        let Some(stamp_ns) = frame.stamp_ns else {
            // Every block of it was bad, and each was warned about.
            self.skipped_frames.add("no good point");
            return None;
        };
        if frame.point_count > self.options.max_points {
            self.skipped_frames.add("more than max_points");
            self.warnings.warn(format!(
                "{}:{}: frame {} has {} points, more than max_points = {}; frame skipped",
                self.name, frame.first_line, frame.seq, frame.point_count, self.options.max_points
            ));
            return None;
        }
        self.frames_read += 1;
        self.points_read += frame.points.len() as u64;
        self.stamps.add(stamp_ns);
        let header = Header { seq: frame.seq, stamp_ns, frame_id: self.options.frame_id.clone() };
        Some(PointCloud { header, points: frame.points })
    }

    /// `walk.txt: 600 frames read (13943 points), 0 blocks skipped; stamps over 19.98 s:
    /// mean period 33.4 ms (29.9 fps), steps 0.8–60.3 ms`.
    pub fn summary(&self) -> String {
        let blocks = self.skipped_blocks.total();
        let mut s = format!(
            "{}: {} frames read ({} points), {blocks} blocks skipped",
            self.name, self.frames_read, self.points_read
        );
        if blocks > 0 {
            s += &format!(" ({})", self.skipped_blocks);
        }
        if self.skipped_frames.total() > 0 {
            s += &format!(", {} frames skipped ({})", self.skipped_frames.total(), self.skipped_frames);
        }
        s += &self.stamps.describe();
        if let Some(note) = self.warnings.suppressed_note() {
            s += &format!("; {note}");
        }
        s
    }

    /// Mean frame period from the stamps (first to last over the steps), if there were
    /// two frames or more.
    pub fn mean_period_ns(&self) -> Option<f64> {
        let first = self.stamps.first?;
        (self.stamps.steps > 0).then(|| self.stamps.last.abs_diff(first) as f64 / self.stamps.steps as f64)
    }
}

impl StampStats {
    fn add(&mut self, stamp: u64) {
        let Some(_) = self.first else {
            self.first = Some(stamp);
            self.last = stamp;
            return;
        };
        let step = stamp.abs_diff(self.last);
        if stamp < self.last {
            self.backwards += 1;
        }
        self.min_step = if self.steps == 0 { step } else { self.min_step.min(step) };
        self.max_step = self.max_step.max(step);
        self.steps += 1;
        self.last = stamp;
    }

    fn describe(&self) -> String {
        let Some(first) = self.first.filter(|_| self.steps > 0) else { return String::new() };
        let span = self.last.abs_diff(first) as f64;
        if span == 0.0 {
            return format!("; stamps all equal ({} frames)", self.steps + 1);
        }
        let mean_ms = span / self.steps as f64 / 1e6;
        let mut s = format!(
            "; stamps over {:.2} s: mean period {mean_ms:.1} ms ({:.1} fps), steps {:.1}–{:.1} ms",
            span / 1e9,
            1e3 / mean_ms,
            self.min_step as f64 / 1e6,
            self.max_step as f64 / 1e6
        );
        if self.backwards > 0 {
            s += &format!(", {} backwards", self.backwards);
        }
        s
    }
}

/// At most 40 characters of a value for a message.
fn shorten(text: &str) -> String {
    match text.char_indices().nth(40) {
        Some((i, _)) => format!("{}…", &text[..i]),
        None => text.to_string(),
    }
}
