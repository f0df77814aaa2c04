//! Thin adapters from the format libraries to the node ABI: one cloud per `next`.

use crate::config::{
    FramesConfig, VELODYNE_DOCS, VELODYNE_UDP_DOCS, VelodyneConfig, VelodyneUdpConfig, frames_docs,
};
use crate::pcap_source::PcapScans;
use crate::udp_source::{UdpOptions, UdpScans};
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
        let scans = PcapScans::new(file, path.display().to_string(), config.scan_options())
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

/// The VLP-16 live. `next` returns within about 100 ms even when nothing comes (the
/// runtime checks Ctrl-C between calls), and sends every scan completed by then.
pub struct VelodyneUdp {
    scans: UdpScans,
    clouds: Clouds,
    /// `next` said Done (frames reached, or timeout_s); otherwise the runtime stopped us.
    done: bool,
}

impl VelodyneUdp {
    fn print_warnings(&mut self) {
        for warning in self.scans.take_warnings() {
            eprintln!("{}: {warning}", Self::KIND);
        }
    }

    /// Sends the ready scans up to the `frames` limit.
    fn send_ready(&mut self, out: &mut Output<'_>) -> Result<(), NodeError> {
        while !self.clouds.full() {
            let Some(scan) = self.scans.next_ready() else {
                break;
            };
            self.clouds.send(out, scan.points, scan.stamp_ns)?;
        }
        Ok(())
    }
}

impl Node for VelodyneUdp {
    type Config = VelodyneUdpConfig;
    const KIND: &'static str = "velodyne-udp";
    const DESCRIPTION: &'static str =
        "Velodyne VLP-16 live on UDP (port 2368): one cloud per revolution";

    fn outputs() -> Vec<Port> {
        cloud_port()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        VELODYNE_UDP_DOCS.to_vec()
    }
    fn validate(config: &VelodyneUdpConfig) -> Result<(), NodeError> {
        config.validate().map_err(NodeError::new)
    }
    fn new(config: VelodyneUdpConfig) -> Result<Self, NodeError> {
        Self::validate(&config)?;
        if !config.ignored.is_empty() {
            let keys: Vec<&str> = config.ignored.keys().map(String::as_str).collect();
            let ours: Vec<&str> = VELODYNE_UDP_DOCS.iter().map(|(k, _)| *k).collect();
            eprintln!(
                "{}: warning: ignoring config keys it does not have: {} (ours: {})",
                Self::KIND,
                keys.join(", "),
                ours.join(", ")
            );
        }
        let ip = config.bind_address().map_err(NodeError::new)?;
        let options = UdpOptions::from_seconds(config.no_data_warn_s, config.timeout_s);
        let scans = UdpScans::bind(ip, config.port, config.scan_options(), options)
            .map_err(NodeError::new)?;
        let buffer = scans.receive_buffer().map_or(String::new(), |b| {
            format!(", receive buffer {} KiB", b / 1024)
        });
        eprintln!(
            "{}: listening on {} (UDP{buffer}) for VLP-16 data packets",
            Self::KIND,
            scans.address()
        );
        Ok(VelodyneUdp {
            scans,
            clouds: Clouds::new(config.frames, &config.frame_id),
            done: false,
        })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let mut live = true;
        if !self.scans.has_ready() {
            let received = self.scans.receive();
            self.print_warnings();
            live = received.map_err(NodeError::new)?;
        }
        self.send_ready(out)?;
        if self.clouds.full() || (!live && !self.scans.has_ready()) {
            self.done = true;
            return Ok(Poll::Done);
        }
        Ok(Poll::Ready)
    }
    fn finish(&mut self, out: &mut Output<'_>) -> Result<(), NodeError> {
        let how = if !self.done {
            // Stopped from outside (Ctrl-C): the scan in progress goes out, as at a file's end.
            self.scans.finish();
            self.send_ready(out)?;
            "stopped by the runtime (Ctrl-C, or the graph ending)".to_string()
        } else {
            format!("stopped after {} clouds (config.frames)", self.clouds.sent)
        };
        eprintln!("{}: {}", Self::KIND, self.scans.summary(&how));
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
