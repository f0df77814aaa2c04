//! A frame being gathered: its frame number, seq, first stamp, lines and points; how
//! the reader starts and finishes one.

use super::{MAX_FRAME_GAP, TiCsvReader, rows::Row};
use runtime_sdk::schemas::{Header, Point, PointCloud};
use std::io::Read;

pub(super) struct FrameBuilder {
    pub frame_no: u64,
    seq: u64,
    /// From the timestamp column (the frame's first good row).
    pub stamp_ns: Option<u64>,
    first_line: u64,
    last_line: u64,
    points: Vec<Point>,
    /// Point rows seen, including those past `max_points` (not stored).
    point_rows: usize,
}

impl FrameBuilder {
    pub(super) fn add(&mut self, point: Option<Point>, line: u64, max_points: usize) {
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

impl<R: Read> TiCsvReader<R> {
    pub(super) fn start_frame(&mut self, row: Row, line: u64) -> FrameBuilder {
        let seq = match self.last {
            None => 0,
            Some((last_no, last_seq)) if row.frame_no > last_no && row.frame_no - last_no <= MAX_FRAME_GAP => {
                last_seq.saturating_add(row.frame_no - last_no)
            }
            Some((_, last_seq)) => last_seq.saturating_add(1),
        };
        self.last = Some((row.frame_no, seq));
        let mut frame = FrameBuilder {
            frame_no: row.frame_no,
            seq,
            stamp_ns: row.stamp_ns,
            first_line: line,
            last_line: line,
            points: Vec::new(),
            point_rows: 0,
        };
        frame.add(row.point, line, self.options.max_points);
        frame
    }

    pub(super) fn finish_frame(&mut self, frame: FrameBuilder) -> Option<(PointCloud, Option<u64>)> {
        if frame.point_rows > self.options.max_points {
            self.skipped_frames += 1;
            self.warnings.warn(format!(
                "{}:{}-{}: frame {} has {} points, more than max_points = {}; frame skipped",
                self.name, frame.first_line, frame.last_line, frame.frame_no, frame.point_rows, self.options.max_points
            ));
            return None;
        }
        self.frames_read += 1;
        let header = Header { seq: frame.seq, stamp_ns: 0, frame_id: self.options.frame_id.clone() };
        Some((PointCloud { header, points: frame.points }, frame.stamp_ns))
    }
}
