//! What `recording-sink` does, as a library: join clouds with truth, write recording
//! lines, count what went where, report progress and the composition at the end.

use crate::composition::Composition;
use crate::config::RecordingSinkConfig;
use crate::join::{NoTruth, Released, SeqJoin};
use crate::recording::{FrameProblem, RecordingWriter};
use crate::warnings::Warnings;
use runtime_sdk::NodeError;
use runtime_sdk::schemas::{GroundTruth, PointCloud};
use std::fs::File;
use std::io::{self, BufWriter, Write};

/// Frames that did not go into the file as received.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RecorderCounts {
    /// Written without truth because the truth of a later seq arrived first.
    pub later_truth_arrived: u64,
    /// Pushed out of a full join buffer, written without truth.
    pub evicted: u64,
    /// Still waiting for truth at end of stream, written without truth.
    pub unmatched_at_finish: u64,
    /// Truth whose label count did not fit its cloud: the cloud was written without it.
    pub label_mismatch: u64,
    /// Frames with NaN or infinite values: not written (the file could not hold them).
    pub not_written: u64,
    /// Truth messages received while `with_truth` is false.
    pub truth_ignored: u64,
    /// Truth messages whose cloud never came.
    pub truth_dropped: u64,
}

pub struct Recorder<W: Write> {
    writer: RecordingWriter<W>,
    /// How messages name the output (the path as configured).
    name: String,
    join: SeqJoin,
    with_truth: bool,
    progress_every: u64,
    pub composition: Composition,
    pub counts: RecorderCounts,
    pub warnings: Warnings,
}

impl Recorder<BufWriter<File>> {
    pub fn create(config: &RecordingSinkConfig) -> Result<Self, NodeError> {
        config.check()?;
        let writer = RecordingWriter::create(&config.path, config.flush_each)?;
        Ok(Recorder::new(writer, config.path.display().to_string(), config))
    }

    /// Flushes and syncs the file.
    pub fn close(&mut self) -> io::Result<()> {
        self.writer.close()
    }
}

impl<W: Write> Recorder<W> {
    pub fn new(writer: RecordingWriter<W>, name: String, config: &RecordingSinkConfig) -> Self {
        Recorder {
            writer,
            name,
            join: SeqJoin::new(config.max_pending),
            with_truth: config.with_truth,
            progress_every: config.progress_every,
            composition: Composition::default(),
            counts: RecorderCounts::default(),
            warnings: Warnings::quiet(),
        }
    }

    pub fn on_cloud(&mut self, cloud: PointCloud) -> io::Result<()> {
        if !self.with_truth {
            return self.write(cloud, None);
        }
        let released = self.join.push_cloud(cloud);
        self.write_released(released)
    }

    pub fn on_truth(&mut self, truth: GroundTruth) -> io::Result<()> {
        if !self.with_truth {
            self.counts.truth_ignored += 1;
            return Ok(());
        }
        let released = self.join.push_truth(truth);
        self.counts.truth_dropped = self.join.truths_dropped;
        self.write_released(released)
    }

    /// End of stream: writes the clouds still waiting (without truth), flushes, and
    /// returns the summary to print.
    pub fn finish(&mut self) -> io::Result<String> {
        let (held, truths_left) = self.join.drain();
        self.counts.truth_dropped += truths_left as u64;
        let waiting: Vec<u64> =
            held.iter().filter(|r| r.truth == Err(NoTruth::EndOfStream)).map(|r| r.cloud.header.seq).collect();
        if let Some(first) = waiting.first() {
            self.warnings.warn(format!(
                "{} clouds were still waiting for truth at end of stream (first seq {first}); written without truth \
                 (if the truth input is not wired, set `with_truth: false`)",
                waiting.len(),
            ));
        }
        self.write_released(held)?;
        self.writer.flush()?;
        Ok(self.summary())
    }

    pub fn summary(&self) -> String {
        let mut s = format!("{}: {}", self.name, self.composition);
        let c = &self.counts;
        let without_truth = "frames written without truth";
        let notes = [
            (c.later_truth_arrived, without_truth, "(the truth of a later seq came first)"),
            (c.evicted, without_truth, "(the join buffer, max_pending, was full)"),
            (c.unmatched_at_finish, without_truth, "at end of stream (their truth never came)"),
            (c.label_mismatch, without_truth, "(its label count did not match the points)"),
            (c.not_written, "frames not written", "(NaN or infinite values)"),
            (c.truth_ignored, "truth messages ignored", "(with_truth is false)"),
            (c.truth_dropped, "truth messages dropped", "(their cloud never came)"),
        ];
        for (n, what, why) in notes.iter().filter(|(n, _, _)| *n > 0) {
            s += &format!("\n  {n} {what} {why}");
        }
        if let Some(note) = self.warnings.suppressed_note() {
            s += &format!("\n  {note}");
        }
        s
    }

    pub fn writer(&self) -> &RecordingWriter<W> {
        &self.writer
    }

    fn write_released(&mut self, released: Vec<Released>) -> io::Result<()> {
        for Released { cloud, truth } in released {
            let truth = match truth {
                Ok(truth) => Some(truth),
                Err(why) => {
                    *match why {
                        NoTruth::LaterTruthArrived => &mut self.counts.later_truth_arrived,
                        NoTruth::Evicted => &mut self.counts.evicted,
                        NoTruth::EndOfStream => &mut self.counts.unmatched_at_finish,
                    } += 1;
                    None
                }
            };
            self.write(cloud, truth)?;
        }
        Ok(())
    }

    fn write(&mut self, cloud: PointCloud, truth: Option<GroundTruth>) -> io::Result<()> {
        let seq = cloud.header.seq;
        let mut written_truth = truth.as_ref();
        let mut result = self.writer.write_frame(&cloud, written_truth)?;
        if let Err(problem @ FrameProblem::LabelCount { .. }) = &result {
            self.warnings.warn(format!("seq {seq}: {problem}; cloud written without truth"));
            self.counts.label_mismatch += 1;
            written_truth = None;
            result = self.writer.write_frame(&cloud, None)?;
        }
        if let Err(problem) = result {
            self.warnings.warn(format!("seq {seq}: {problem}; frame not written"));
            self.counts.not_written += 1;
            return Ok(());
        }
        self.composition.add(&cloud, written_truth);
        let frames = self.composition.frames;
        if self.progress_every > 0 && frames.is_multiple_of(self.progress_every) {
            runtime_sdk::tracing::info!(
                "recording-sink: {frames} frames written to {} ({} with truth)",
                self.name,
                self.composition.with_truth
            );
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recording::{ReadOptions, RecordedFrame, RecordingReader};
    use runtime_sdk::schemas::{Header, Point};

    fn cloud(seq: u64, n: usize) -> PointCloud {
        let points = (0..n).map(|i| Point { x: i as f32 * 0.5, power: 10.0, ..Point::default() }).collect();
        PointCloud { header: Header { seq, stamp_ns: seq * 100, frame_id: "radar".into() }, points }
    }
    fn truth(seq: u64, n: usize) -> GroundTruth {
        GroundTruth {
            header: Header { seq, ..Header::default() },
            scenario: "walk".into(),
            objects: vec![],
            point_labels: vec![-1; n],
        }
    }
    fn recorder(config: RecordingSinkConfig) -> Recorder<Vec<u8>> {
        Recorder::new(RecordingWriter::new(Vec::new(), false), "mem.jsonl".into(), &config)
    }
    fn read_back(r: &Recorder<Vec<u8>>) -> Vec<RecordedFrame> {
        let bytes = r.writer().get_ref().as_slice();
        let mut reader = RecordingReader::new(bytes, "mem.jsonl", ReadOptions::default());
        let mut frames = Vec::new();
        while let Some(f) = reader.next_frame().unwrap() {
            frames.push(f);
        }
        assert_eq!(reader.skipped.total(), 0, "{:?}", reader.warnings.shown());
        frames
    }
    fn seqs_with_truth(frames: &[RecordedFrame]) -> Vec<(u64, bool)> {
        frames.iter().map(|f| (f.cloud.header.seq, f.truth.is_some())).collect()
    }

    #[test]
    fn truth_before_or_after_its_cloud_is_joined_and_the_unmatched_are_written_at_finish() {
        let mut r = recorder(RecordingSinkConfig::default());
        r.on_cloud(cloud(0, 3)).unwrap();
        r.on_truth(truth(0, 3)).unwrap(); // after its cloud
        r.on_truth(truth(1, 2)).unwrap(); // before its cloud
        r.on_cloud(cloud(1, 2)).unwrap();
        r.on_cloud(cloud(2, 4)).unwrap(); // its truth never comes
        assert_eq!(r.writer().frames, 2);
        let summary = r.finish().unwrap();
        let frames = read_back(&r);
        assert_eq!(seqs_with_truth(&frames), vec![(0, true), (1, true), (2, false)]);
        assert_eq!(frames[0].truth.as_ref().unwrap().point_labels, vec![-1; 3]);
        assert_eq!(r.counts.unmatched_at_finish, 1);
        assert!(
            r.warnings.shown()[0].starts_with("1 clouds were still waiting for truth at end of stream (first seq 2)")
        );
        assert!(summary.starts_with("mem.jsonl: 3 frames written, 2 with truth"), "{summary}");
        assert!(summary.contains("points per frame: mean 3.0, min 2, max 4"), "{summary}");
        assert!(summary.lines().any(|l| l.split_whitespace().take(3).eq(["walk", "1", "2"])), "{summary}");
        assert!(summary.contains("1 frames written without truth at end of stream"), "{summary}");
    }

    #[test]
    fn a_frame_without_truth_in_the_middle_does_not_hold_back_the_rest() {
        let mut r = recorder(RecordingSinkConfig::default());
        for seq in 0..4 {
            r.on_cloud(cloud(seq, 1)).unwrap();
            if seq != 1 {
                r.on_truth(truth(seq, 1)).unwrap();
            }
        }
        assert_eq!(r.writer().frames, 4, "seq 1 gave up once truth 2 arrived");
        r.finish().unwrap();
        assert_eq!(seqs_with_truth(&read_back(&r)), vec![(0, true), (1, false), (2, true), (3, true)]);
        assert_eq!(r.counts.later_truth_arrived, 1);
    }

    #[test]
    fn without_truth_clouds_are_written_at_once_and_truth_is_ignored() {
        let mut r = recorder(RecordingSinkConfig { with_truth: false, ..RecordingSinkConfig::default() });
        r.on_cloud(cloud(0, 1)).unwrap();
        assert_eq!(r.writer().frames, 1);
        r.on_truth(truth(0, 1)).unwrap();
        let summary = r.finish().unwrap();
        assert_eq!(seqs_with_truth(&read_back(&r)), vec![(0, false)]);
        assert!(summary.contains("1 truth messages ignored (with_truth is false)"), "{summary}");
        assert!(r.warnings.shown().is_empty());
    }

    #[test]
    fn a_full_join_buffer_writes_the_oldest_cloud_without_truth() {
        let mut r = recorder(RecordingSinkConfig { max_pending: 2, ..RecordingSinkConfig::default() });
        for seq in 0..5 {
            r.on_cloud(cloud(seq, 1)).unwrap();
        }
        assert_eq!(r.writer().frames, 3);
        r.finish().unwrap();
        assert_eq!(seqs_with_truth(&read_back(&r)).len(), 5);
        assert_eq!((r.counts.evicted, r.counts.unmatched_at_finish), (3, 2));
    }

    #[test]
    fn mismatched_labels_drop_the_truth_and_nan_frames_are_not_written() {
        let mut r = recorder(RecordingSinkConfig::default());
        r.on_cloud(cloud(0, 3)).unwrap();
        r.on_truth(truth(0, 2)).unwrap();
        let mut bad = cloud(1, 1);
        bad.points[0].v = f32::INFINITY;
        r.on_cloud(bad).unwrap();
        r.on_truth(truth(1, 1)).unwrap();
        r.finish().unwrap();
        assert_eq!(seqs_with_truth(&read_back(&r)), vec![(0, false)]);
        assert_eq!((r.counts.label_mismatch, r.counts.not_written), (1, 1));
        let w = r.warnings.shown();
        assert_eq!(w[0], "seq 0: truth has 2 labels but the cloud has 3 points; cloud written without truth");
        assert_eq!(w[1], "seq 1: point 0 v = inf is not finite (JSON cannot hold NaN or infinity); frame not written");
    }

    #[test]
    fn the_file_recorder_creates_folders_and_names_the_path_in_errors() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a/b/rec.jsonl");
        let config = RecordingSinkConfig { path: path.clone(), ..RecordingSinkConfig::default() };
        let mut r = Recorder::create(&config).unwrap();
        r.on_cloud(cloud(0, 2)).unwrap();
        r.finish().unwrap();
        r.close().unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap().lines().count(), 1);

        let config = RecordingSinkConfig { path: dir.path().to_path_buf(), ..RecordingSinkConfig::default() };
        let err = Recorder::create(&config).err().unwrap();
        assert!(err.0.starts_with(&format!("config.path: cannot open {} for writing", dir.path().display())), "{err}");
    }
}
