//! Walking a recording line by line. A bad line costs one warning and is skipped; the
//! file is never loaded whole, and no line is held beyond a size bound (a multi-GB file
//! without newlines must not end up in memory).

use super::parse::{LineDefaults, LineError, parse_line};
use super::{RecordedFrame, SkipReason};
use crate::warnings::{Tally, Warnings};
use std::io::{self, BufRead};

#[derive(Clone, Debug)]
pub struct ReadOptions {
    /// Frame id for lines without `frame_id`.
    pub frame_id: String,
    /// Lines with more points are skipped.
    pub max_points: usize,
    /// Stop after this many frames (0 = all).
    pub max_frames: u64,
    /// Lines without `stamp_ns` get `seq × period_ns`.
    pub period_ns: u64,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions { frame_id: "radar".into(), max_points: 100_000, max_frames: 0, period_ns: 100_000_000 }
    }
}

impl ReadOptions {
    /// Longest line read into memory: generous for `max_points` full-precision points
    /// plus their truth, small enough that junk without newlines cannot exhaust memory.
    pub fn max_line_bytes(&self) -> usize {
        self.max_points.saturating_mul(200).saturating_add(1 << 20)
    }
}

pub struct RecordingReader<R> {
    input: R,
    /// How warnings name the input (the path as configured).
    name: String,
    options: ReadOptions,
    line: Vec<u8>,
    line_no: u64,
    /// Index of the next frame line in the file (skipped ones included): the default seq.
    frame_index: u64,
    ended: bool,
    pub frames_read: u64,
    pub skipped: Tally,
    pub warnings: Warnings,
}

impl<R: BufRead> RecordingReader<R> {
    pub fn new(input: R, name: impl Into<String>, options: ReadOptions) -> Self {
        RecordingReader {
            input,
            name: name.into(),
            options,
            line: Vec::new(),
            line_no: 0,
            frame_index: 0,
            ended: false,
            frames_read: 0,
            skipped: Tally::default(),
            warnings: Warnings::quiet(),
        }
    }

    /// The next good frame; bad lines on the way are warned about, counted and skipped.
    /// `Err` only for I/O errors of the input itself.
    pub fn next_frame(&mut self) -> io::Result<Option<RecordedFrame>> {
        let limit = self.options.max_line_bytes();
        loop {
            let max = self.options.max_frames;
            if self.ended || (max != 0 && self.frames_read >= max) {
                return Ok(None);
            }
            let Some(end) = read_bounded_line(&mut self.input, &mut self.line, limit)? else {
                self.ended = true;
                return Ok(None);
            };
            self.line_no += 1;
            if end.len <= limit && self.line.iter().all(u8::is_ascii_whitespace) {
                continue;
            }
            let defaults = LineDefaults {
                frame_id: &self.options.frame_id,
                seq: self.frame_index,
                period_ns: self.options.period_ns,
                max_points: self.options.max_points,
            };
            self.frame_index += 1;
            let result = if end.len > limit {
                Err(LineError {
                    reason: SkipReason::LineTooLong,
                    message: format!(
                        "line is {} bytes, more than the {limit} bytes allowed for max_points = {} (200 B per point + 1 MiB)",
                        end.len, self.options.max_points
                    ),
                })
            } else {
                parse_line(&self.line, &defaults)
            };
            match result {
                Ok(frame) => {
                    self.frames_read += 1;
                    return Ok(Some(frame));
                }
                Err(mut error) => {
                    // An unparsable last line without its newline is a cut-off recording.
                    if !end.newline && error.reason == SkipReason::InvalidJson {
                        error.reason = SkipReason::Truncated;
                        error.message =
                            format!("last line is incomplete (no newline at end of file): {}", error.message);
                    }
                    self.skipped.add(error.reason.label());
                    self.warnings.warn(format!("{}:{}: {}; frame skipped", self.name, self.line_no, error.message));
                }
            }
        }
    }

    /// `walk.jsonl: 120 frames read, 2 skipped (1 invalid JSON, 1 too many points)`.
    pub fn summary(&self) -> String {
        let skipped = self.skipped.total();
        let mut s = format!("{}: {} frames read, {skipped} skipped", self.name, self.frames_read);
        if skipped > 0 {
            s += &format!(" ({})", self.skipped);
        }
        if let Some(note) = self.warnings.suppressed_note() {
            s += &format!("; {note}");
        }
        s
    }

    /// Lines read so far (1-based number of the last line).
    pub fn line_no(&self) -> u64 {
        self.line_no
    }
}

struct LineEnd {
    /// Length of the whole line without the newline; `buf` holds at most `limit` bytes.
    len: usize,
    newline: bool,
}

/// Reads one line into `buf` (newline excluded), keeping at most `limit` bytes of it and
/// skipping the rest. `None` at end of input.
fn read_bounded_line(input: &mut impl BufRead, buf: &mut Vec<u8>, limit: usize) -> io::Result<Option<LineEnd>> {
    buf.clear();
    let mut len = 0usize;
    let mut started = false;
    loop {
        let chunk = match input.fill_buf() {
            Ok(chunk) => chunk,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        if chunk.is_empty() {
            return Ok(started.then_some(LineEnd { len, newline: false }));
        }
        started = true;
        let newline_at = chunk.iter().position(|&b| b == b'\n');
        let part = &chunk[..newline_at.unwrap_or(chunk.len())];
        let room = limit.saturating_sub(buf.len());
        buf.extend_from_slice(&part[..part.len().min(room)]);
        len = len.saturating_add(part.len());
        let used = part.len() + usize::from(newline_at.is_some());
        input.consume(used);
        if newline_at.is_some() {
            return Ok(Some(LineEnd { len, newline: true }));
        }
    }
}
