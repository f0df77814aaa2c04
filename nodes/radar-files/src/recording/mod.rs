//! The recording format: JSON Lines, one frame per line.
//!
//! ```text
//! {"seq":0,"stamp_ns":0,"frame_id":"radar","points":[[x,y,z,v,power],...],
//!  "truth":{"scenario":"walk","objects":[{"id":1,"class":"Human","position":[..],
//!  "velocity":[..],"extent":[..]}],"labels":[1,1,-1,...]}}
//! ```
//!
//! `truth` is optional; when present, `labels` has exactly one entry per point. Numbers
//! are f32 written in their shortest form, so a file reads back bit for bit. Unknown keys
//! are ignored (newer writers may add some). [`write`] produces lines, [`parse`] checks
//! one line, [`read`] walks a file of any size line by line.

pub mod parse;
pub mod read;
pub mod write;

#[cfg(test)]
mod tests;

use runtime_sdk::schemas::{GroundTruth, PointCloud};

pub use parse::{LineDefaults, LineError, parse_line};
pub use read::{ReadOptions, RecordingReader};
pub use write::{FrameProblem, RecordingWriter, frame_line};

/// One line of a recording: the cloud and, if recorded, its truth (same header).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordedFrame {
    pub cloud: PointCloud,
    pub truth: Option<GroundTruth>,
}

/// Why a line was skipped; the summary counts lines per reason.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SkipReason {
    InvalidJson,
    /// Valid JSON, but a top-level field is missing or of the wrong type.
    BadField,
    BadPoint,
    NonFinite,
    BadTruth,
    LabelCount,
    TooManyPoints,
    LineTooLong,
    Truncated,
}

impl SkipReason {
    pub fn label(self) -> &'static str {
        match self {
            SkipReason::InvalidJson => "invalid JSON",
            SkipReason::BadField => "bad field",
            SkipReason::BadPoint => "bad point",
            SkipReason::NonFinite => "non-finite number",
            SkipReason::BadTruth => "bad truth",
            SkipReason::LabelCount => "label count ≠ point count",
            SkipReason::TooManyPoints => "too many points",
            SkipReason::LineTooLong => "line too long",
            SkipReason::Truncated => "truncated last line",
        }
    }
}
