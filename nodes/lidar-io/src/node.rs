//! Thin adapters from the format libraries to the node ABI: one cloud per `next`.

use crate::config::{FramesConfig, VELODYNE_DOCS, VelodyneConfig, frames_docs};
use crate::pcap_source::{PcapScans, ScanOptions};
use crate::{frames, kitti, pcd_source};
use runtime_sdk::prelude::*;
use std::fs::File;
use std::path::PathBuf;

/// Numbers the clouds and stops at `frames` (0 = no limit).
struct Clouds {
    sent: u64,
    limit: u64,
    frame_id: String,
}

impl Clouds {
    fn new(limit: u64, frame_id: &str) -> Clouds {
        Clouds {
            sent: 0,
            limit,
            frame_id: frame_id.to_string(),
        }
    }
    fn full(&self) -> bool {
        self.limit > 0 && self.sent >= self.limit
    }
    fn send(
        &mut self,
        out: &mut Output<'_>,
        points: Vec<Point>,
        stamp_ns: u64,
    ) -> Result<Poll, NodeError> {
        let header = Header {
            seq: self.sent,
            stamp_ns,
            frame_id: self.frame_id.clone(),
        };
        out.send("cloud", &PointCloud { header, points })?;
        self.sent += 1;
        Ok(Poll::Ready)
    }
}

fn cloud_port() -> Vec<Port> {
    vec![Port::of::<PointCloud>("cloud")]
}

pub struct VelodynePcap {
    scans: PcapScans<File>,
    clouds: Clouds,
}

impl VelodynePcap {
    fn print_warnings(&mut self) {
        for warning in self.scans.take_warnings() {
            eprintln!("{}: {warning}", Self::KIND);
        }
    }
}

impl Node for VelodynePcap {
    type Config = VelodyneConfig;
    const KIND: &'static str = "velodyne-pcap";
    const DESCRIPTION: &'static str = "Velodyne VLP-16 pcap capture: one cloud per revolution";

    fn outputs() -> Vec<Port> {
        cloud_port()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        VELODYNE_DOCS.to_vec()
    }
    fn validate(config: &VelodyneConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(config: VelodyneConfig) -> Result<Self, NodeError> {
        Self::validate(&config)?;
        let path = &config.path;
        let file = File::open(path).map_err(|e| {
            NodeError::new(format!("config.path: cannot open {}: {e}", path.display()))
        })?;
        let scans = PcapScans::new(
            file,
            path.display().to_string(),
            ScanOptions::from_config(&config),
        )
        .map_err(NodeError::new)?;
        Ok(VelodynePcap {
            scans,
            clouds: Clouds::new(config.frames, &config.frame_id),
        })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        if self.clouds.full() {
            return Ok(Poll::Done);
        }
        let scan = self.scans.next_scan();
        self.print_warnings();
        match scan.map_err(NodeError::new)? {
            Some(scan) => self.clouds.send(out, scan.points, scan.stamp_ns),
            None => Ok(Poll::Done),
        }
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        eprintln!("{}: {}", Self::KIND, self.scans.summary());
        Ok(())
    }
}

/// A folder's frames played one per call.
struct FrameFiles {
    config: FramesConfig,
    files: Vec<PathBuf>,
    next: usize,
    clouds: Clouds,
}

impl FrameFiles {
    fn open(config: FramesConfig, extension: &str) -> Result<FrameFiles, NodeError> {
        config.validate().map_err(NodeError::new)?;
        let files = frames::list(&config.path, extension).map_err(NodeError::new)?;
        let clouds = Clouds::new(config.frames, &config.frame_id);
        Ok(FrameFiles {
            config,
            files,
            next: 0,
            clouds,
        })
    }

    /// The next file's bytes and name, `None` when done.
    fn next_file(&mut self) -> Result<Option<(Vec<u8>, String)>, NodeError> {
        if self.clouds.full() || self.next >= self.files.len() {
            return Ok(None);
        }
        let path = &self.files[self.next];
        self.next += 1;
        Ok(Some((
            frames::read(path).map_err(NodeError::new)?,
            path.display().to_string(),
        )))
    }

    fn send(&mut self, out: &mut Output<'_>, points: Vec<Point>) -> Result<Poll, NodeError> {
        let stamp = self.config.stamp_ns(self.clouds.sent);
        self.clouds.send(out, points, stamp)
    }
}

pub struct KittiBin {
    frames: FrameFiles,
    points: u64,
}

impl Node for KittiBin {
    type Config = FramesConfig;
    const KIND: &'static str = "kitti-bin";
    const DESCRIPTION: &'static str =
        "KITTI Velodyne .bin frames (float32 x, y, z, reflectance): one cloud per file";

    fn outputs() -> Vec<Port> {
        cloud_port()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        frames_docs("bin")
    }
    fn validate(config: &FramesConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(config: FramesConfig) -> Result<Self, NodeError> {
        Ok(KittiBin {
            frames: FrameFiles::open(config, "bin")?,
            points: 0,
        })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some((bytes, name)) = self.frames.next_file()? else {
            return Ok(Poll::Done);
        };
        let points = kitti::decode(&bytes, &name).map_err(NodeError::new)?;
        self.points += points.len() as u64;
        self.frames.send(out, points)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        let f = &self.frames;
        eprintln!(
            "{}: {}: {} frames of {} files, {} points",
            Self::KIND,
            f.config.path.display(),
            f.clouds.sent,
            f.files.len(),
            self.points
        );
        Ok(())
    }
}

pub struct Pcd {
    frames: FrameFiles,
    points: u64,
    dropped: u64,
}

impl Node for Pcd {
    type Config = FramesConfig;
    const KIND: &'static str = "pcd";
    const DESCRIPTION: &'static str =
        "PCD files (ascii, binary, binary_compressed): one cloud per file";

    fn outputs() -> Vec<Port> {
        cloud_port()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        frames_docs("pcd")
    }
    fn validate(config: &FramesConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(config: FramesConfig) -> Result<Self, NodeError> {
        Ok(Pcd {
            frames: FrameFiles::open(config, "pcd")?,
            points: 0,
            dropped: 0,
        })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some((bytes, name)) = self.frames.next_file()? else {
            return Ok(Poll::Done);
        };
        let frame = pcd_source::decode(&bytes, &name).map_err(NodeError::new)?;
        self.points += frame.points.len() as u64;
        self.dropped += frame.dropped_non_finite;
        self.frames.send(out, frame.points)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        let f = &self.frames;
        eprintln!(
            "{}: {}: {} frames of {} files, {} points, {} non-finite points dropped",
            Self::KIND,
            f.config.path.display(),
            f.clouds.sent,
            f.files.len(),
            self.points,
            self.dropped
        );
        Ok(())
    }
}
