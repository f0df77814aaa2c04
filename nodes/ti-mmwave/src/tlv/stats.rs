//! What the decoder saw and dropped, by reason.

use std::collections::BTreeMap;

/// Why a frame was dropped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Reason {
    /// The next magic word came before the frame's end: bytes were lost.
    Cut,
    /// totalPacketLen shorter than the header or beyond `max_frame_bytes`.
    BadLength,
    /// numTLVs or a TLV length does not fit the packet, or a points TLV has a bad size.
    BadTlv,
    /// The points TLV disagrees with numDetectedObj, or the side info with the points.
    PointCount,
    /// xyzQFormat too large to be real.
    QFormat,
    /// The stream ended in the middle of a frame.
    Incomplete,
}

impl Reason {
    pub fn text(self) -> &'static str {
        match self {
            Reason::Cut => "cut short",
            Reason::BadLength => "bad totalPacketLen",
            Reason::BadTlv => "bad TLV length",
            Reason::PointCount => "point count mismatch",
            Reason::QFormat => "bad xyzQFormat",
            Reason::Incomplete => "incomplete at the end",
        }
    }
}

/// What the decoder saw and dropped.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Stats {
    pub bytes: u64,
    pub frames: u64,
    pub frame_bytes: u64,
    pub points: u64,
    pub garbage_bytes: u64,
    pub garbage_runs: u64,
    /// Dropped frames and their bytes, by reason.
    pub dropped: BTreeMap<Reason, (u64, u64)>,
    pub non_finite_points: u64,
    /// frameNumber gaps between accepted frames: frames the board sent that never decoded.
    pub skipped_numbers: u64,
    /// frameNumber went backwards or jumped far: the board restarted (or a header lied).
    pub restarts: u64,
}

impl Stats {
    pub fn dropped_frames(&self) -> u64 {
        self.dropped.values().map(|(f, _)| f).sum()
    }
    /// Bytes in frames, garbage and dropped frames: equals `bytes` when nothing is pending.
    pub fn accounted(&self) -> u64 {
        self.frame_bytes + self.garbage_bytes + self.dropped.values().map(|(_, b)| b).sum::<u64>()
    }
    /// E.g. `120 frames (3400 points); dropped 2 frames (1 cut, 1 bad TLV length), 530 B garbage in 3 runs`.
    pub fn summary(&self) -> String {
        let mut s = format!("{} frames ({} points)", self.frames, self.points);
        let mut lost = Vec::new();
        if self.dropped_frames() > 0 {
            let why: Vec<String> = self.dropped.iter().map(|(r, (f, _))| format!("{f} {}", r.text())).collect();
            lost.push(format!("{} frames ({})", self.dropped_frames(), why.join(", ")));
        }
        if self.garbage_bytes > 0 {
            lost.push(format!("{} B of garbage in {} runs", self.garbage_bytes, self.garbage_runs));
        }
        if self.non_finite_points > 0 {
            lost.push(format!("{} non-finite points", self.non_finite_points));
        }
        s += &if lost.is_empty() { "; nothing dropped".to_string() } else { format!("; dropped {}", lost.join(", ")) };
        if self.skipped_numbers > 0 {
            s += &format!("; {} frame numbers never arrived", self.skipped_numbers);
        }
        if self.restarts > 0 {
            s += &format!("; frame numbering restarted {} times", self.restarts);
        }
        s
    }
}
