//! Thin adapters from the libraries to the node ABI.

use crate::config::{JsonlSourceConfig, RecordingSinkConfig, RostopicSourceConfig, TiCsvConfig, period_ns};
use crate::recorder::Recorder;
use crate::recording::{ReadOptions, RecordingReader};
use crate::rostopic::{RostopicOptions, RostopicReader};
use crate::ti_csv::{TiCsvOptions, TiCsvReader};
use runtime_sdk::prelude::*;
use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::path::Path;

pub(crate) fn open(path: &Path) -> Result<File, NodeError> {
    File::open(path)
        .map_err(|e| NodeError::new(format!("config.path: cannot open {} for reading: {e}", path.display())))
}

/// A cloud reader's next frame on `cloud`, or the end of the stream; `what` names the
/// input in the error (`cannot read the CSV: …`).
fn send_cloud(frame: std::io::Result<Option<PointCloud>>, what: &str, out: &mut Output<'_>) -> Result<Poll, NodeError> {
    match frame.map_err(|e| NodeError::new(format!("cannot read {what}: {e}")))? {
        Some(cloud) => {
            out.send("cloud", &cloud)?;
            Ok(Poll::Ready)
        }
        None => Ok(Poll::Done),
    }
}

/// A file source's end: its reader's summary in the log.
fn log_summary(kind: &str, summary: impl std::fmt::Display) -> Result<(), NodeError> {
    runtime_sdk::tracing::info!("{kind}: {summary}");
    Ok(())
}

pub struct JsonlSource {
    reader: RecordingReader<BufReader<File>>,
}

impl Node for JsonlSource {
    node_spec!(config: JsonlSourceConfig, kind: "jsonl-source",
        description: "replays a recording (JSON Lines): clouds and, where recorded, their truth",
        outputs: [Port::of::<PointCloud>("cloud"), Port::of::<GroundTruth>("truth")],
        docs: JsonlSourceConfig::DOCS, validate: check);
    fn new(config: JsonlSourceConfig) -> Result<Self, NodeError> {
        let file = open(&config.path)?;
        let options = ReadOptions {
            frame_id: config.frame_id.clone(),
            max_points: config.max_points,
            max_frames: config.max_frames,
            period_ns: period_ns(config.period_ms),
            sensor: config.sensor.clone(),
        };
        let mut reader = RecordingReader::new(BufReader::new(file), config.path.display().to_string(), options);
        reader.warnings.echo_to_stderr(Self::KIND);
        Ok(JsonlSource { reader })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let frame = self.reader.next_frame().map_err(|e| {
            NodeError::new(format!("cannot read the recording after line {}: {e}", self.reader.line_no()))
        })?;
        let Some(frame) = frame else { return Ok(Poll::Done) };
        out.send("cloud", &frame.cloud)?;
        if let Some(truth) = &frame.truth {
            out.send("truth", truth)?;
        }
        Ok(Poll::Ready)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        log_summary(Self::KIND, self.reader.summary())
    }
}

/// `pub struct $node`: a source of the clouds its `$reader` reads from `config.path`.
/// `open` makes the reader of the buffered file, its name and the config; `what` names the
/// input in read errors (`cannot read the CSV: …`).
macro_rules! cloud_file_source {
    ($node:ident($config:ty) => $reader:ident, kind: $kind:literal, description: $description:literal,
     what: $what:literal, open: $open:expr) => {
        pub struct $node {
            reader: $reader<BufReader<File>>,
        }

        impl Node for $node {
            node_spec!(config: $config, kind: $kind, description: $description,
                outputs: [Port::of::<PointCloud>("cloud")],
                docs: <$config>::DOCS, validate: check);
            fn new(config: $config) -> Result<Self, NodeError> {
                let file = BufReader::new(open(&config.path)?);
                let open: fn(BufReader<File>, String, &$config) -> Result<$reader<BufReader<File>>, NodeError> = $open;
                let mut reader = open(file, config.path.display().to_string(), &config)?;
                reader.warnings.echo_to_stderr(Self::KIND);
                Ok($node { reader })
            }
            fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
                send_cloud(self.reader.next_frame(), $what, out)
            }
            fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
                log_summary(Self::KIND, self.reader.summary())
            }
        }
    };
}

cloud_file_source!(TiCsvSource(TiCsvConfig) => TiCsvReader, kind: "ti-csv-source",
    description: "reads a TI mmWave demo CSV export (one row per point) as point clouds",
    what: "the CSV",
    open: |file, name, config| TiCsvReader::new(file, name, TiCsvOptions::from_config(config)?).map_err(NodeError::new));

cloud_file_source!(RostopicSource(RostopicSourceConfig) => RostopicReader, kind: "rostopic-source",
    description: "reads the `rostopic echo` text of a ti_mmwave_rospkg point topic (one point per block) as point clouds",
    what: "the text",
    open: |file, name, config| Ok(RostopicReader::new(file, name, RostopicOptions::from_config(config))));

pub struct RecordingSink {
    recorder: Recorder<BufWriter<File>>,
    path: String,
}

impl RecordingSink {
    fn io_error(&self, e: std::io::Error) -> NodeError {
        NodeError::new(format!("cannot write {}: {e}", self.path))
    }
}

impl Node for RecordingSink {
    node_spec!(config: RecordingSinkConfig, kind: "recording-sink",
        description: "writes clouds joined with their truth by seq as a recording (JSON Lines)",
        inputs: [Port::of::<PointCloud>("cloud"), Port::of::<GroundTruth>("truth").optional()],
        docs: RecordingSinkConfig::DOCS, validate: check);
    fn new(config: RecordingSinkConfig) -> Result<Self, NodeError> {
        let mut recorder = Recorder::create(&config)?;
        recorder.warnings.echo_to_stderr(Self::KIND);
        Ok(RecordingSink { recorder, path: config.path.display().to_string() })
    }
    fn on_input(&mut self, input: Input<'_>, _out: &mut Output<'_>) -> Result<(), NodeError> {
        let written = match input.port {
            "cloud" => self.recorder.on_cloud(input.decode()?),
            "truth" => self.recorder.on_truth(input.decode()?),
            other => return Err(NodeError::new(format!("no input port `{other}`"))),
        };
        written.map_err(|e| self.io_error(e))
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        let summary = self.recorder.finish().map_err(|e| self.io_error(e))?;
        self.recorder.close().map_err(|e| self.io_error(e))?;
        runtime_sdk::tracing::info!("{}: {summary}", Self::KIND);
        Ok(())
    }
}

/// `kinect-truth`: a Kinect skeleton CSV (MARS) as the truth of the radar recording its
/// rows belong to: row i is the i-th frame of `radar`, whose seq and stamp it takes, and
/// whose `sensor` block moves the joints into the pipeline frame like the radar's points.
pub struct KinectTruth {
    radar: TiCsvReader<BufReader<File>>,
    kinect: crate::kinect::KinectReader<BufReader<File>>,
    transform: runtime_sdk::sensor::SensorTransform,
    scenario: String,
    extent: [f32; 3],
    offset: [f32; 3],
    frames: u64,
    with_truth: u64,
    rows_short: bool,
}

impl Node for KinectTruth {
    node_spec!(config: crate::config::KinectTruthConfig, kind: "kinect-truth",
        description: "a Kinect skeleton CSV (MARS) as GroundTruth of its radar recording: one Human at the torso per radar frame",
        outputs: [Port::of::<GroundTruth>("truth")],
        docs: crate::config::KinectTruthConfig::DOCS, validate: check);
    fn new(config: Self::Config) -> Result<Self, NodeError> {
        let kinect_file = open(&config.path)?;
        let mut kinect = crate::kinect::KinectReader::new(
            BufReader::new(kinect_file),
            config.path.display().to_string(),
            &config.joints,
        )
        .map_err(NodeError::new)?;
        kinect.warnings.echo_to_stderr(Self::KIND);
        let radar_file = open(&config.radar.path)
            .map_err(|e| NodeError::new(e.0.replacen("config.path", "config.radar.path", 1)))?;
        let options = TiCsvOptions::from_config(&config.radar)?;
        let radar = TiCsvReader::new(BufReader::new(radar_file), config.radar.path.display().to_string(), options)
            .map_err(NodeError::new)?;
        let scenario = if config.scenario.is_empty() {
            config.radar.path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
        } else {
            config.scenario.clone()
        };
        Ok(KinectTruth {
            radar,
            kinect,
            transform: config.radar.sensor.transform(),
            scenario,
            extent: config.extent,
            offset: config.offset,
            frames: 0,
            with_truth: 0,
            rows_short: false,
        })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some(cloud) =
            self.radar.next_frame().map_err(|e| NodeError::new(format!("cannot read the radar CSV: {e}")))?
        else {
            return Ok(Poll::Done);
        };
        self.frames += 1;
        let row = self.kinect.next_row().map_err(|e| NodeError::new(format!("cannot read the Kinect CSV: {e}")))?;
        self.rows_short |= row.is_none();
        let objects = match row.flatten() {
            Some(joint) => {
                self.with_truth += 1;
                let moved = std::array::from_fn(|axis| joint[axis] + self.offset[axis]);
                let position = self.transform.position(moved);
                vec![TruthObject { id: 1, class: Class::Human, position, velocity: [0.0; 3], extent: self.extent }]
            }
            None => Vec::new(),
        };
        out.send(
            "truth",
            &GroundTruth { header: cloud.header, scenario: self.scenario.clone(), objects, point_labels: Vec::new() },
        )?;
        Ok(Poll::Ready)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        let mut extra = 0;
        while self.kinect.next_row().map_err(|e| NodeError::new(format!("cannot read the Kinect CSV: {e}")))?.is_some()
        {
            extra += 1;
        }
        runtime_sdk::tracing::info!(
            "{}: {}; {} radar frames, {} with a position",
            Self::KIND,
            self.kinect.summary(),
            self.frames,
            self.with_truth
        );
        if self.rows_short || extra > 0 {
            runtime_sdk::tracing::warn!(
                "{}: the Kinect file has {} rows for {} radar frames: rows are paired with frames in order, so the pairing is off",
                Self::KIND,
                self.kinect.rows_read,
                self.frames
            );
        }
        Ok(())
    }
}
