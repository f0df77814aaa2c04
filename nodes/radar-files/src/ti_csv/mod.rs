//! TI mmWave demo CSV exports (IWR1443 / IWR6843 capture tools): one row per point,
//! grouped into frames by the frame-number column.
//!
//! - A row whose x, y, z, v and power are all zero is the tools' "no objects" placeholder:
//!   its frame is emitted with no points.
//! - Any change of frame number starts a new frame. `seq` follows the frame numbers (a
//!   gap of dropped frames stays a gap), and when they go down (the 16-bit counter
//!   wrapped, or the capture restarted) or jump by more than [`MAX_FRAME_GAP`], `seq`
//!   just goes on by one: it never decreases.
//! - A bad row costs one warning and is skipped; the frame around it is still emitted.
//! - Stamps come from the timestamp columns when they time frames finely enough (judged
//!   on the first [`JUDGE_FRAMES`] frames, held back until then), else from `period_ms`,
//!   said once.
//! - Every point goes through the `sensor:` transform ([`Converter`]).
//!
//! The `csv` crate tokenizes, with quoting off (the exports have no quotes, and an
//! unbalanced `"` must not swallow the rest of the file into one field; quotes around a
//! value are trimmed) and lines capped at [`MAX_LINE_BYTES`], so that no input can make
//! a record grow without bound.

use crate::config::{TiColumns, TiCsvConfig, TimestampUnit, period_ns, ti_default_sensor};
use crate::convert::Converter;
use crate::warnings::{Tally, Warnings};
use runtime_sdk::NodeError;
use runtime_sdk::schemas::PointCloud;
use runtime_sdk::sensor::SensorConfig;
use std::collections::VecDeque;
use std::io::{self, Read};

mod columns;
mod frames;
mod line_cap;
mod rows;
mod stamps;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod tests_stamps;

use columns::{ColumnIndex, StampColumns, find_columns};
use frames::FrameBuilder;
use line_cap::LineCap;
use rows::field_text;

/// Frames read before deciding whether the timestamps can stamp them.
pub const JUDGE_FRAMES: usize = 17;

/// Points held back while judging, at most (frames can be large).
const JUDGE_MAX_POINTS: usize = 200_000;

/// A larger jump of frame number is not dropped frames but a restart or a corrupt
/// number: `seq` then goes on by one, like after a wrap.
pub const MAX_FRAME_GAP: u64 = 1_000_000;

/// Longest CSV line kept; the rest of a longer line is dropped and the row skipped.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

#[derive(Clone, Debug)]
pub struct TiCsvOptions {
    pub columns: TiColumns,
    pub timestamp_unit: TimestampUnit,
    pub delimiter: u8,
    pub frame_id: String,
    pub max_points: usize,
    /// Stamps without usable timestamps: seq × period_ns.
    pub period_ns: u64,
    pub sensor: SensorConfig,
}

impl Default for TiCsvOptions {
    fn default() -> Self {
        TiCsvOptions {
            columns: TiColumns::default(),
            timestamp_unit: TimestampUnit::Auto,
            delimiter: b',',
            frame_id: "radar".into(),
            max_points: 100_000,
            period_ns: 100_000_000,
            sensor: ti_default_sensor(),
        }
    }
}

impl TiCsvOptions {
    pub fn from_config(config: &TiCsvConfig) -> Result<Self, NodeError> {
        Ok(TiCsvOptions {
            columns: config.columns.clone(),
            timestamp_unit: config.timestamp_unit,
            delimiter: config.delimiter_byte()?,
            frame_id: config.frame_id.clone(),
            max_points: config.max_points,
            period_ns: period_ns(config.period_ms),
            sensor: config.sensor.clone(),
        })
    }
}

/// Where stamps come from.
#[derive(Clone, Copy, Debug, PartialEq)]
enum StampMode {
    /// Holding frames back until the first ones show whether the timestamps are usable.
    Judging,
    Column,
    Period,
}

pub struct TiCsvReader<R: Read> {
    csv: csv::Reader<LineCap<R>>,
    name: String,
    options: TiCsvOptions,
    columns: ColumnIndex,
    record: csv::ByteRecord,
    building: Option<FrameBuilder>,
    /// Frame number and seq of the last frame started.
    last: Option<(u64, u64)>,
    ended: bool,
    converter: Converter,
    mode: StampMode,
    /// Frames held back while judging, with their column stamps.
    judged: VecDeque<(PointCloud, Option<u64>)>,
    /// Stamped frames to hand out.
    ready: VecDeque<PointCloud>,
    /// The first timestamp as printed (for the resolution) and its resolution in s.
    stamp_sample: Option<(String, Option<f64>)>,
    pub frames_read: u64,
    pub rows_read: u64,
    pub skipped_rows: Tally,
    pub skipped_frames: u64,
    pub warnings: Warnings,
}

impl<R: Read> TiCsvReader<R> {
    /// Reads the header row. Errors name the input, the missing columns and the ones
    /// that exist.
    pub fn new(input: R, name: impl Into<String>, options: TiCsvOptions) -> Result<Self, String> {
        let name = name.into();
        let mut csv = csv::ReaderBuilder::new()
            .has_headers(false)
            .flexible(true)
            .quoting(false)
            // Records end at '\n' only (a '\r' before it is trimmed with the last field):
            // csv's own CRLF handling numbers the lines after a CRLF one too low.
            .terminator(csv::Terminator::Any(b'\n'))
            .delimiter(options.delimiter)
            .from_reader(LineCap::new(input));
        let mut header = csv::ByteRecord::new();
        match csv.read_byte_record(&mut header) {
            Ok(true) => {}
            Ok(false) => {
                let names: Vec<String> = options.columns.fields().iter().map(|(_, c)| c.to_string()).collect();
                return Err(format!("{name}: empty file; expected a header row with the columns {}", names.join(", ")));
            }
            Err(e) => return Err(format!("{name}: cannot read the header row: {e}")),
        }
        let columns = find_columns(&name, &header, &options)?;
        let mut warnings = Warnings::quiet();
        if let Some(note) = &columns.note {
            warnings.warn(note.clone());
        }
        let mode = match columns.stamps {
            StampColumns::None => {
                // Only when the user did not say `timestamp: none` themselves.
                if options.columns.timestamp == crate::config::TimestampColumns::Auto {
                    warnings.warn(format!(
                        "{name}: no timestamp column (no `Abs Time`, no year, month, day, hour, minute, second \
                         columns); stamps are seq × period_ms = {} ms — set config.period_ms to the board's frame \
                         period, or config.columns.timestamp to the column that holds the time",
                        options.period_ns as f64 / 1e6
                    ));
                }
                StampMode::Period
            }
            _ => StampMode::Judging,
        };
        Ok(TiCsvReader {
            csv,
            name,
            converter: Converter::new(&options.sensor),
            options,
            columns,
            record: csv::ByteRecord::new(),
            building: None,
            last: None,
            ended: false,
            mode,
            judged: VecDeque::new(),
            ready: VecDeque::new(),
            stamp_sample: None,
            frames_read: 0,
            rows_read: 0,
            skipped_rows: Tally::default(),
            skipped_frames: 0,
            warnings,
        })
    }

    /// The next frame; bad rows on the way are warned about, counted and skipped. `Err`
    /// only for I/O errors of the input itself.
    pub fn next_frame(&mut self) -> io::Result<Option<PointCloud>> {
        loop {
            if let Some(cloud) = self.ready.pop_front() {
                return Ok(Some(cloud));
            }
            if self.ended && self.building.is_none() {
                if self.mode == StampMode::Judging {
                    self.judge();
                    continue;
                }
                return Ok(None);
            }
            if let Some((cloud, stamp)) = self.next_unstamped()? {
                self.stamp(cloud, stamp);
            }
        }
    }

    fn stamp(&mut self, mut cloud: PointCloud, stamp: Option<u64>) {
        match self.mode {
            StampMode::Judging => {
                self.judged.push_back((cloud, stamp));
                let points: usize = self.judged.iter().map(|(c, _)| c.points.len()).sum();
                if self.judged.len() >= JUDGE_FRAMES || points >= JUDGE_MAX_POINTS {
                    self.judge();
                }
            }
            StampMode::Column => {
                cloud.header.stamp_ns = stamp.unwrap_or_else(|| self.period_stamp(cloud.header.seq));
                self.ready.push_back(cloud);
            }
            StampMode::Period => {
                cloud.header.stamp_ns = self.period_stamp(cloud.header.seq);
                self.ready.push_back(cloud);
            }
        }
    }

    fn period_stamp(&self, seq: u64) -> u64 {
        seq.saturating_mul(self.options.period_ns)
    }

    /// Decides from the frames held back whether the timestamps stamp frames, says so
    /// once if they cannot, and releases the frames.
    fn judge(&mut self) {
        let stamps: Vec<u64> = self.judged.iter().filter_map(|(_, s)| *s).collect();
        let (sample, resolution) = self.stamp_sample.clone().unwrap_or_default();
        self.mode = match stamps::too_coarse(&stamps, resolution, &sample) {
            None => StampMode::Column,
            Some(why) => {
                let label = self.columns.stamp_label();
                self.warnings.warn(format!(
                    "{}: {label} {why}; stamps from period_ms = {} ms — set config.period_ms to the board's frame \
                     period",
                    self.name,
                    self.options.period_ns as f64 / 1e6
                ));
                StampMode::Period
            }
        };
        for (cloud, stamp) in std::mem::take(&mut self.judged) {
            self.stamp(cloud, stamp);
        }
    }

    /// The next frame as read, with its column stamp; stamps are set by [`Self::stamp`].
    fn next_unstamped(&mut self) -> io::Result<Option<(PointCloud, Option<u64>)>> {
        loop {
            if self.ended {
                // The last frame (or what was read of it, if the file was cut).
                return Ok(self.building.take().and_then(|done| self.finish_frame(done)));
            }
            match self.csv.read_byte_record(&mut self.record) {
                Ok(true) => {}
                Ok(false) => {
                    self.ended = true;
                    self.converter.finish(&mut self.warnings, &self.name);
                    continue;
                }
                Err(e) => return Err(io::Error::other(format!("{}: {e}", self.name))),
            }
            // A blank line (csv skips empty ones; a lone '\r' or spaces reach us).
            if self.record.len() == 1 && self.record[0].iter().all(u8::is_ascii_whitespace) {
                continue;
            }
            let line = self.record.position().map_or(0, |p| p.line());
            let row = if self.csv.get_mut().was_cut(line) {
                Err(("line too long", format!("line is longer than {MAX_LINE_BYTES} bytes")))
            } else {
                self.parse_row()
            };
            let row = row.and_then(|mut row| {
                if let Some(raw) = row.point {
                    let point = self.converter.point(raw, &mut self.warnings, &self.name).map_err(|field| {
                        ("non-finite number", format!("`{field}` is not a finite f32 after the sensor transform"))
                    })?;
                    row.point = Some(point);
                }
                Ok(row)
            });
            let row = match row {
                Ok(row) => row,
                Err((reason, message)) => {
                    self.skipped_rows.add(reason);
                    self.warnings.warn(format!("{}:{line}: {message}; row skipped", self.name));
                    continue;
                }
            };
            self.rows_read += 1;
            if self.stamp_sample.is_none()
                && let Some(text) = self.stamp_text()
            {
                self.stamp_sample = Some(text);
            }
            match &mut self.building {
                Some(frame) if frame.frame_no == row.frame_no => {
                    frame.stamp_ns = frame.stamp_ns.or(row.stamp_ns);
                    frame.add(row.point, line, self.options.max_points)
                }
                _ => {
                    let started = self.start_frame(row, line);
                    if let Some(done) = self.building.replace(started)
                        && let Some(cloud) = self.finish_frame(done)
                    {
                        return Ok(Some(cloud));
                    }
                }
            }
        }
    }

    /// The first row's timestamp as printed and its resolution in seconds, for saying
    /// why stamps are too coarse.
    fn stamp_text(&self) -> Option<(String, Option<f64>)> {
        let (index, unit_s, what) = match &self.columns.stamps {
            StampColumns::None => return None,
            StampColumns::One { index, unit } => (*index, unit.ns() as f64 / 1e9, "printed as"),
            StampColumns::Split(indexes) => (indexes[5], 1.0, "seconds printed as"),
        };
        let text = field_text(self.record.get(index)?)?;
        Some((format!("{what} {text}"), stamps::printed_resolution(text).map(|r| r * unit_s)))
    }

    /// `capture.csv: 120 frames read (5000 rows), 2 rows skipped (1 wrong field count, …)`.
    pub fn summary(&self) -> String {
        let rows = self.skipped_rows.total();
        let mut s =
            format!("{}: {} frames read ({} rows), {rows} rows skipped", self.name, self.frames_read, self.rows_read);
        if rows > 0 {
            s += &format!(" ({})", self.skipped_rows);
        }
        if self.skipped_frames > 0 {
            s += &format!(", {} frames skipped (more than max_points)", self.skipped_frames);
        }
        match (self.mode, &self.columns.stamps) {
            (StampMode::Column, StampColumns::One { unit, .. }) => {
                s += &format!("; stamps from {} ({})", self.columns.stamp_label(), unit.name())
            }
            (StampMode::Column, _) => s += &format!("; stamps from {}", self.columns.stamp_label()),
            _ => s += &format!("; stamps seq × {} ms (period_ms)", self.options.period_ns as f64 / 1e6),
        }
        if let Some(note) = self.warnings.suppressed_note() {
            s += &format!("; {note}");
        }
        s
    }
}
