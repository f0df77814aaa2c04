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
//!
//! The `csv` crate tokenizes, with quoting off (the exports have no quotes, and an
//! unbalanced `"` must not swallow the rest of the file into one field; quotes around a
//! value are trimmed) and lines capped at [`MAX_LINE_BYTES`], so that no input can make
//! a record grow without bound.

use crate::config::{TiColumns, TiCsvConfig, period_ns};
use crate::warnings::{Tally, Warnings};
use runtime_sdk::NodeError;
use runtime_sdk::schemas::{Header, Point, PointCloud};
use std::io::{self, Read};

mod line_cap;
#[cfg(test)]
mod tests;

use line_cap::LineCap;

/// A larger jump of frame number is not dropped frames but a restart or a corrupt
/// number: `seq` then goes on by one, like after a wrap.
pub const MAX_FRAME_GAP: u64 = 1_000_000;

/// Longest CSV line kept; the rest of a longer line is dropped and the row skipped.
pub const MAX_LINE_BYTES: usize = 64 * 1024;

#[derive(Clone, Debug)]
pub struct TiCsvOptions {
    pub columns: TiColumns,
    pub delimiter: u8,
    pub frame_id: String,
    pub max_points: usize,
    /// Stamps without a timestamp column: seq × period_ns.
    pub period_ns: u64,
}

impl Default for TiCsvOptions {
    fn default() -> Self {
        TiCsvOptions {
            columns: TiColumns::default(),
            delimiter: b',',
            frame_id: "radar".into(),
            max_points: 100_000,
            period_ns: 100_000_000,
        }
    }
}

impl TiCsvOptions {
    pub fn from_config(config: &TiCsvConfig) -> Result<Self, NodeError> {
        Ok(TiCsvOptions {
            columns: config.columns.clone(),
            delimiter: config.delimiter_byte()?,
            frame_id: config.frame_id.clone(),
            max_points: config.max_points,
            period_ns: period_ns(config.period_ms),
        })
    }
}

/// Positions of our fields in a row.
struct ColumnIndex {
    frame: usize,
    /// x, y, z, v, power.
    values: [usize; 5],
    timestamp: Option<usize>,
    /// Header names, for messages.
    names: Vec<String>,
}

struct FrameBuilder {
    frame_no: u64,
    seq: u64,
    stamp_ns: u64,
    first_line: u64,
    last_line: u64,
    points: Vec<Point>,
    /// Point rows seen, including those past `max_points` (not stored).
    point_rows: usize,
}

struct Row {
    frame_no: u64,
    /// `None`: the all-zero "no objects" placeholder.
    point: Option<Point>,
    stamp_ns: Option<u64>,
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
        let wanted = options.columns.wanted();
        match csv.read_byte_record(&mut header) {
            Ok(true) => {}
            Ok(false) => {
                let names: Vec<&str> = wanted.iter().map(|(_, n)| *n).collect();
                return Err(format!("{name}: empty file; expected a header row with the columns {}", names.join(", ")));
            }
            Err(e) => return Err(format!("{name}: cannot read the header row: {e}")),
        }
        let columns = find_columns(&name, &header, &options)?;
        Ok(TiCsvReader {
            csv,
            name,
            options,
            columns,
            record: csv::ByteRecord::new(),
            building: None,
            last: None,
            ended: false,
            frames_read: 0,
            rows_read: 0,
            skipped_rows: Tally::default(),
            skipped_frames: 0,
            warnings: Warnings::quiet(),
        })
    }

    /// The next frame; bad rows on the way are warned about, counted and skipped. `Err`
    /// only for I/O errors of the input itself.
    pub fn next_frame(&mut self) -> io::Result<Option<PointCloud>> {
        loop {
            if self.ended {
                // The last frame (or what was read of it, if the file was cut).
                let Some(done) = self.building.take() else { return Ok(None) };
                match self.finish_frame(done) {
                    Some(cloud) => return Ok(Some(cloud)),
                    None => continue,
                }
            }
            match self.csv.read_byte_record(&mut self.record) {
                Ok(true) => {}
                Ok(false) => {
                    self.ended = true;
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
            let row = match row {
                Ok(row) => row,
                Err((reason, message)) => {
                    self.skipped_rows.add(reason);
                    self.warnings.warn(format!("{}:{line}: {message}; row skipped", self.name));
                    continue;
                }
            };
            self.rows_read += 1;
            match &mut self.building {
                Some(frame) if frame.frame_no == row.frame_no => frame.add(row.point, line, self.options.max_points),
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
        if let Some(note) = self.warnings.suppressed_note() {
            s += &format!("; {note}");
        }
        s
    }

    fn start_frame(&mut self, row: Row, line: u64) -> FrameBuilder {
        let seq = match self.last {
            None => 0,
            Some((last_no, last_seq)) if row.frame_no > last_no && row.frame_no - last_no <= MAX_FRAME_GAP => {
                last_seq.saturating_add(row.frame_no - last_no)
            }
            Some((_, last_seq)) => last_seq.saturating_add(1),
        };
        self.last = Some((row.frame_no, seq));
        let stamp_ns = row.stamp_ns.unwrap_or_else(|| seq.saturating_mul(self.options.period_ns));
        let mut frame = FrameBuilder {
            frame_no: row.frame_no,
            seq,
            stamp_ns,
            first_line: line,
            last_line: line,
            points: Vec::new(),
            point_rows: 0,
        };
        frame.add(row.point, line, self.options.max_points);
        frame
    }

    fn finish_frame(&mut self, frame: FrameBuilder) -> Option<PointCloud> {
        if frame.point_rows > self.options.max_points {
            self.skipped_frames += 1;
            self.warnings.warn(format!(
                "{}:{}-{}: frame {} has {} points, more than max_points = {}; frame skipped",
                self.name, frame.first_line, frame.last_line, frame.frame_no, frame.point_rows, self.options.max_points
            ));
            return None;
        }
        self.frames_read += 1;
        let header = Header { seq: frame.seq, stamp_ns: frame.stamp_ns, frame_id: self.options.frame_id.clone() };
        Some(PointCloud { header, points: frame.points })
    }

    fn parse_row(&self) -> Result<Row, (&'static str, String)> {
        let record = &self.record;
        let expected = self.columns.names.len();
        // Tolerate trailing empty fields (a delimiter at the end of each row).
        let extra_empty = record.iter().skip(expected).all(|f| field_text(f).is_some_and(str::is_empty));
        if record.len() < expected || !extra_empty {
            return Err(("wrong field count", format!("row has {} fields, the header has {expected}", record.len())));
        }
        let text = |index: usize| -> Result<&str, (&'static str, String)> {
            field_text(record.get(index).unwrap_or_default())
                .ok_or_else(|| ("not UTF-8", format!("column `{}` is not valid UTF-8", self.columns.names[index])))
        };
        let frame_text = text(self.columns.frame)?;
        let frame_no = parse_frame_number(frame_text).ok_or_else(|| {
            let column = &self.columns.names[self.columns.frame];
            (
                "bad frame number",
                format!("column `{column}`: `{frame_text}` is not a frame number (a non-negative integer)"),
            )
        })?;
        let mut values = [0f32; 5];
        for (value, &index) in values.iter_mut().zip(&self.columns.values) {
            let t = text(index)?;
            let column = &self.columns.names[index];
            let number: f64 =
                t.parse().map_err(|_| ("not a number", format!("column `{column}`: `{t}` is not a number")))?;
            *value = number as f32;
            if !value.is_finite() {
                return Err(("non-finite number", format!("column `{column}`: `{t}` is not a finite f32 number")));
            }
        }
        let stamp_ns = match self.columns.timestamp {
            None => None,
            Some(index) => {
                let t = text(index)?;
                let column = &self.columns.names[index];
                let bad = || ("bad timestamp", format!("column `{column}`: `{t}` is not a timestamp in milliseconds"));
                Some(parse_timestamp_ms(t).ok_or_else(bad)?)
            }
        };
        let [x, y, z, v, power] = values;
        let point = (values != [0.0; 5]).then_some(Point { x, y, z, v, power });
        Ok(Row { frame_no, point, stamp_ns })
    }
}

impl FrameBuilder {
    fn add(&mut self, point: Option<Point>, line: u64, max_points: usize) {
        self.last_line = line;
        if let Some(point) = point {
            self.point_rows += 1;
            // Past the limit the frame will be skipped: count, do not store.
            if self.points.len() < max_points {
                self.points.push(point);
            }
        }
    }
}

/// Field text without surrounding blanks or quotes; `None` if not UTF-8.
fn field_text(field: &[u8]) -> Option<&str> {
    let text = std::str::from_utf8(field).ok()?;
    Some(text.trim().trim_matches('"').trim())
}

fn normalize_header(name: &[u8]) -> String {
    let text = String::from_utf8_lossy(name);
    text.trim().trim_start_matches('\u{feff}').trim().trim_matches('"').trim().to_string()
}

fn find_columns(name: &str, header: &csv::ByteRecord, options: &TiCsvOptions) -> Result<ColumnIndex, String> {
    let mut names: Vec<String> = header.iter().map(normalize_header).collect();
    // A delimiter at the end of the header row gives an empty last name: not a column.
    while names.len() > 1 && names.last().is_some_and(String::is_empty) {
        names.pop();
    }
    let lower: Vec<String> = names.iter().map(|n| n.to_lowercase()).collect();
    let mut found = Vec::new();
    let mut missing = Vec::new();
    for (key, wanted) in options.columns.wanted() {
        let wanted_lower = wanted.trim().to_lowercase();
        match lower.iter().position(|n| *n == wanted_lower) {
            Some(index) => found.push(index),
            None => missing.push(format!("`{}` (columns.{key})", wanted.trim())),
        }
    }
    if !missing.is_empty() {
        let have: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        let hint = if names.len() == 1 {
            format!(" (only one column: is the delimiter right? it is {:?})", options.delimiter as char)
        } else {
            String::new()
        };
        return Err(format!(
            "{name}: column{} {} not found in the header row; it has {}{hint}; set config.columns to the names used",
            if missing.len() == 1 { "" } else { "s" },
            missing.join(", "),
            have.join(", "),
        ));
    }
    let [frame, x, y, z, v, power, ref rest @ ..] = found[..] else {
        return Err(format!("{name}: internal error: column lookup incomplete"));
    };
    Ok(ColumnIndex { frame, values: [x, y, z, v, power], timestamp: rest.first().copied(), names })
}

/// `12` or `12.0`; frame numbers are non-negative integers.
fn parse_frame_number(text: &str) -> Option<u64> {
    if let Ok(n) = text.parse::<u64>() {
        return Some(n);
    }
    let f: f64 = text.parse().ok()?;
    (f.is_finite() && f >= 0.0 && f.fract() == 0.0 && f < 2f64.powi(53)).then_some(f as u64)
}

/// Milliseconds (integer or decimal) to nanoseconds.
fn parse_timestamp_ms(text: &str) -> Option<u64> {
    if let Ok(ms) = text.parse::<u64>() {
        return ms.checked_mul(1_000_000);
    }
    let ms: f64 = text.parse().ok()?;
    let ns = ms * 1e6;
    (ns.is_finite() && ns >= 0.0 && ns < u64::MAX as f64).then_some(ns.round() as u64)
}
