//! Writing recording lines.

use runtime_sdk::NodeError;
use runtime_sdk::schemas::{GroundTruth, Point, PointCloud, TruthObject};
use serde::Serialize;
use serde::ser::Serializer;
use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

/// Why a frame cannot be written as a valid line (the reader would reject it).
#[derive(Debug, PartialEq)]
pub enum FrameProblem {
    /// JSON cannot hold NaN or infinity (serde_json would write `null`).
    NonFinite(String),
    LabelCount {
        labels: usize,
        points: usize,
    },
    /// serde_json refused the frame (not expected for checked frames).
    Encode(String),
}

impl std::fmt::Display for FrameProblem {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FrameProblem::NonFinite(what) => write!(f, "{what} is not finite (JSON cannot hold NaN or infinity)"),
            FrameProblem::LabelCount { labels, points } => {
                write!(f, "truth has {labels} labels but the cloud has {points} points")
            }
            FrameProblem::Encode(e) => write!(f, "cannot encode the frame: {e}"),
        }
    }
}

#[derive(Serialize)]
struct LineOut<'a> {
    seq: u64,
    stamp_ns: u64,
    frame_id: &'a str,
    #[serde(serialize_with = "points_as_arrays")]
    points: &'a [Point],
    #[serde(skip_serializing_if = "Option::is_none")]
    truth: Option<TruthOut<'a>>,
}

#[derive(Serialize)]
struct TruthOut<'a> {
    scenario: &'a str,
    objects: &'a [TruthObject],
    labels: &'a [i32],
}

/// `[x, y, z, v, power]` per point, as f32 so serde_json writes the shortest f32 form.
fn points_as_arrays<S: Serializer>(points: &&[Point], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(points.iter().map(|p| [p.x, p.y, p.z, p.v, p.power]))
}

/// Checks what the reader checks, so every written line reads back.
pub fn check_frame(cloud: &PointCloud, truth: Option<&GroundTruth>) -> Result<(), FrameProblem> {
    for (i, p) in cloud.points.iter().enumerate() {
        let values = [p.x, p.y, p.z, p.v, p.power];
        if let Some(field) = values.iter().position(|v| !v.is_finite()) {
            let name = ["x", "y", "z", "v", "power"][field];
            return Err(FrameProblem::NonFinite(format!("point {i} {name} = {}", values[field])));
        }
    }
    if let Some(truth) = truth {
        if truth.point_labels.len() != cloud.points.len() {
            return Err(FrameProblem::LabelCount { labels: truth.point_labels.len(), points: cloud.points.len() });
        }
        for o in &truth.objects {
            let finite = o.position.iter().chain(&o.velocity).chain(&o.extent).all(|v| v.is_finite());
            if !finite {
                return Err(FrameProblem::NonFinite(format!("truth object {} position/velocity/extent", o.id)));
            }
        }
    }
    Ok(())
}

/// One recording line (without the newline). The header comes from the cloud.
pub fn frame_line(cloud: &PointCloud, truth: Option<&GroundTruth>) -> Result<String, FrameProblem> {
    check_frame(cloud, truth)?;
    let line = LineOut {
        seq: cloud.header.seq,
        stamp_ns: cloud.header.stamp_ns,
        frame_id: &cloud.header.frame_id,
        points: &cloud.points,
        truth: truth.map(|t| TruthOut { scenario: &t.scenario, objects: &t.objects, labels: &t.point_labels }),
    };
    serde_json::to_string(&line).map_err(|e| FrameProblem::Encode(e.to_string()))
}

/// Writes recording lines to any `Write` (a file for the node, a `Vec<u8>` in tests).
pub struct RecordingWriter<W: Write> {
    out: W,
    flush_each: bool,
    pub frames: u64,
}

impl RecordingWriter<BufWriter<File>> {
    /// Creates (truncates) `path`, creating parent folders. Errors name the path.
    pub fn create(path: &Path, flush_each: bool) -> Result<Self, NodeError> {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)
                .map_err(|e| NodeError::new(format!("config.path: cannot create folder {}: {e}", dir.display())))?;
        }
        let file = File::create(path)
            .map_err(|e| NodeError::new(format!("config.path: cannot open {} for writing: {e}", path.display())))?;
        Ok(RecordingWriter::new(BufWriter::new(file), flush_each))
    }

    /// Flushes and syncs, so the file is complete on disk at end of stream.
    pub fn close(&mut self) -> io::Result<()> {
        self.out.flush()?;
        self.out.get_ref().sync_data()
    }
}

impl<W: Write> RecordingWriter<W> {
    pub fn new(out: W, flush_each: bool) -> Self {
        RecordingWriter { out, flush_each, frames: 0 }
    }

    /// Writes one frame; a frame that would not read back is refused, nothing written.
    /// The outer error is I/O (fatal), the inner one a problem with this frame only.
    pub fn write_frame(
        &mut self,
        cloud: &PointCloud,
        truth: Option<&GroundTruth>,
    ) -> io::Result<Result<(), FrameProblem>> {
        let line = match frame_line(cloud, truth) {
            Ok(line) => line,
            Err(problem) => return Ok(Err(problem)),
        };
        self.out.write_all(line.as_bytes())?;
        self.out.write_all(b"\n")?;
        if self.flush_each {
            self.out.flush()?;
        }
        self.frames += 1;
        Ok(Ok(()))
    }

    pub fn flush(&mut self) -> io::Result<()> {
        self.out.flush()
    }

    pub fn get_ref(&self) -> &W {
        &self.out
    }
}
