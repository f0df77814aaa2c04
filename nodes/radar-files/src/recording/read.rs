//! Walking a recording line by line. A bad line costs one warning and is skipped; the
//! file is never loaded whole, and no line is held beyond a size bound (a multi-GB file
//! without newlines must not end up in memory).

use super::parse::{LineDefaults, LineError, parse_line};
use super::{RecordedFrame, SkipReason};
use crate::convert::Converter;
use crate::lines::read_bounded_line;
use crate::warnings::{Tally, Warnings};
use runtime_sdk::sensor::SensorConfig;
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
    /// Applied to every point and truth object (default: the identity).
    pub sensor: SensorConfig,
}

impl Default for ReadOptions {
    fn default() -> Self {
        ReadOptions {
            frame_id: "radar".into(),
            max_points: 100_000,
            max_frames: 0,
            period_ns: 100_000_000,
            sensor: SensorConfig::default(),
        }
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
    converter: Converter,
    pub frames_read: u64,
    pub skipped: Tally,
    pub warnings: Warnings,
}

impl<R: BufRead> RecordingReader<R> {
    pub fn new(input: R, name: impl Into<String>, options: ReadOptions) -> Self {
        let converter = Converter::new(&options.sensor);
        RecordingReader {
            input,
            converter,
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
                self.converter.finish(&mut self.warnings, &self.name);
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
                parse_line(&self.line, &defaults).and_then(|frame| self.convert(frame))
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

    /// The frame in the pipeline frame (`sensor`); a value that is no longer finite
    /// after the transform skips the frame.
    fn convert(&mut self, mut frame: RecordedFrame) -> Result<RecordedFrame, LineError> {
        for (i, p) in frame.cloud.points.iter_mut().enumerate() {
            *p = self.converter.point(*p, &mut self.warnings, &self.name).map_err(|field| LineError {
                reason: SkipReason::NonFinite,
                message: format!("point {i}: `{field}` is not a finite f32 after the sensor transform"),
            })?;
        }
        if let Some(truth) = &mut frame.truth {
            truth.objects.iter_mut().for_each(|o| self.converter.truth_object(o));
        }
        Ok(frame)
    }

    /// Lines read so far (1-based number of the last line).
    pub fn line_no(&self) -> u64 {
        self.line_no
    }
}
