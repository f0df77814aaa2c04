//! Thin adapters from the format libraries to the node ABI: one cloud per `next`.

use crate::config::{
    FramesConfig, KITTI_TRUTH_DOCS, KittiConfig, VELODYNE_DOCS, VELODYNE_UDP_DOCS, VelodyneConfig,
    VelodyneUdpConfig, frames_docs,
};
use crate::kitti_labels::{self, CalibSource};
use crate::pcap_source::PcapScans;
use crate::udp_source::{UdpOptions, UdpScans};
use crate::{frames, kitti, pcd_source};
use runtime_sdk::prelude::*;
use std::fs::File;
use std::path::{Path, PathBuf};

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
    /// The header the next cloud gets.
    fn header(&self, stamp_ns: u64) -> Header {
        Header {
            seq: self.sent,
            stamp_ns,
            frame_id: self.frame_id.clone(),
        }
    }
    fn send(
        &mut self,
        out: &mut Output<'_>,
        points: Vec<Point>,
        stamp_ns: u64,
    ) -> Result<Poll, NodeError> {
        let header = self.header(stamp_ns);
        out.send("cloud", &PointCloud { header, points })?;
        self.sent += 1;
        Ok(Poll::Ready)
    }
}

/// A source that takes a swapped-out node's keys says once which it ignores, and its own.
pub(crate) fn warn_ignored<'a>(
    kind: &str,
    ignored: impl IntoIterator<Item = &'a String>,
    docs: &[(&str, &str)],
) {
    let keys: Vec<&str> = ignored.into_iter().map(String::as_str).collect();
    if keys.is_empty() {
        return;
    }
    let ours: Vec<&str> = docs.iter().map(|(k, _)| *k).collect();
    runtime_sdk::tracing::warn!(
        "{kind}: ignoring config keys it does not have: {} (ours: {})",
        keys.join(", "),
        ours.join(", ")
    );
}

/// What a Velodyne decoder noted since it was last asked, one log line each.
fn log_warnings(kind: &str, warnings: Vec<String>) {
    for warning in warnings {
        runtime_sdk::tracing::warn!("{kind}: {warning}");
    }
}

fn cloud_port() -> Vec<Port> {
    vec![Port::of::<PointCloud>("cloud")]
}

pub struct VelodynePcap {
    scans: PcapScans<File>,
    clouds: Clouds,
}

impl Node for VelodynePcap {
    node_spec!(config: VelodyneConfig, kind: "velodyne-pcap",
        description: "Velodyne VLP-16 pcap capture: one cloud per revolution",
        outputs: cloud_port(),
        docs: VELODYNE_DOCS, validate: validate);
    fn new(config: VelodyneConfig) -> Result<Self, NodeError> {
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
        log_warnings(Self::KIND, self.scans.take_warnings());
        match scan.map_err(NodeError::new)? {
            Some(scan) => self.clouds.send(out, scan.points, scan.stamp_ns),
            None => Ok(Poll::Done),
        }
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        runtime_sdk::tracing::info!("{}: {}", Self::KIND, self.scans.summary());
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
    node_spec!(config: VelodyneUdpConfig, kind: "velodyne-udp",
        description: "Velodyne VLP-16 live on UDP (port 2368): one cloud per revolution",
        outputs: cloud_port(),
        docs: VELODYNE_UDP_DOCS, validate: validate);
    fn new(config: VelodyneUdpConfig) -> Result<Self, NodeError> {
        warn_ignored(Self::KIND, config.ignored.keys(), VELODYNE_UDP_DOCS);
        let ip = config.bind_address().map_err(NodeError::new)?;
        let options = UdpOptions::from_seconds(config.no_data_warn_s, config.timeout_s);
        let scans = UdpScans::bind(ip, config.port, config.scan_options(), options)
            .map_err(NodeError::new)?;
        let buffer = scans.receive_buffer().map_or(String::new(), |b| {
            format!(", receive buffer {} KiB", b / 1024)
        });
        runtime_sdk::tracing::info!(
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
            log_warnings(Self::KIND, self.scans.take_warnings());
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
        runtime_sdk::tracing::info!("{}: {}", Self::KIND, self.scans.summary(&how));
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
        Ok(self
            .next_path()?
            .map(|(bytes, path)| (bytes, path.display().to_string())))
    }

    /// The next file's bytes and path, `None` when done.
    fn next_path(&mut self) -> Result<Option<(Vec<u8>, PathBuf)>, NodeError> {
        if self.clouds.full() || self.next >= self.files.len() {
            return Ok(None);
        }
        let path = self.files[self.next].clone();
        self.next += 1;
        Ok(Some((frames::read(&path).map_err(NodeError::new)?, path)))
    }

    /// The header of the cloud `send` sends next.
    fn next_header(&self) -> Header {
        self.clouds.header(self.config.stamp_ns(self.clouds.sent))
    }

    fn send(&mut self, out: &mut Output<'_>, points: Vec<Point>) -> Result<Poll, NodeError> {
        let stamp = self.config.stamp_ns(self.clouds.sent);
        self.clouds.send(out, points, stamp)
    }
}

/// KITTI labels as ground truth for the frames (`config.labels`).
struct KittiTruth {
    labels: PathBuf,
    calib: CalibSource,
    margin: f64,
    objects: u64,
    labelled_points: u64,
}

impl KittiTruth {
    fn open(config: &KittiConfig) -> Result<Option<KittiTruth>, NodeError> {
        if config.labels.as_os_str().is_empty() {
            return Ok(None);
        }
        if !config.labels.is_dir() {
            return Err(NodeError::new(format!(
                "config.labels: {} is not a folder (KITTI's label_2 folder, one <frame>.txt per .bin)",
                config.labels.display()
            )));
        }
        let calib = CalibSource::open(&config.calib).map_err(NodeError::new)?;
        Ok(Some(KittiTruth {
            labels: config.labels.clone(),
            calib,
            margin: config.label_margin,
            objects: 0,
            labelled_points: 0,
        }))
    }

    /// The truth of the frame read from `path`, with the cloud's header.
    fn frame(
        &mut self,
        path: &Path,
        points: &[Point],
        header: Header,
    ) -> Result<GroundTruth, NodeError> {
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let boxes = kitti_labels::read_frame_boxes(&self.labels, &self.calib, &stem)
            .map_err(|e| NodeError::new(format!("{}: {e}", path.display())))?;
        let point_labels = kitti_labels::point_labels(points, &boxes, self.margin);
        self.objects += boxes.len() as u64;
        self.labelled_points += point_labels.iter().filter(|&&l| l >= 0).count() as u64;
        Ok(GroundTruth {
            header,
            scenario: String::new(),
            objects: boxes.iter().map(|b| b.truth_object()).collect(),
            point_labels,
        })
    }
}

pub struct KittiBin {
    frames: FrameFiles,
    truth: Option<KittiTruth>,
    points: u64,
}

pub(crate) fn kitti_ports() -> Vec<Port> {
    vec![
        Port::of::<PointCloud>("cloud"),
        Port::of::<GroundTruth>("truth"),
    ]
}

impl Node for KittiBin {
    node_spec!(config: KittiConfig, kind: "kitti-bin",
        description: "KITTI Velodyne .bin frames (float32 x, y, z, reflectance): one cloud per file; with labels + calib also their boxes as truth",
        // `truth` is sent only when config.labels is set.
        outputs: kitti_ports(), docs: [frames_docs("bin"), KITTI_TRUTH_DOCS.to_vec()].concat(), validate: validate);
    fn new(config: KittiConfig) -> Result<Self, NodeError> {
        let truth = KittiTruth::open(&config)?;
        Ok(KittiBin {
            frames: FrameFiles::open(config.frames_config(), "bin")?,
            truth,
            points: 0,
        })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        let Some((bytes, path)) = self.frames.next_path()? else {
            return Ok(Poll::Done);
        };
        let points = kitti::decode(&bytes, &path.display().to_string()).map_err(NodeError::new)?;
        self.points += points.len() as u64;
        // Read (and check) the truth before the cloud goes out: a bad label file stops
        // the stream without an unlabelled cloud.
        let truth = match &mut self.truth {
            Some(t) => Some(t.frame(&path, &points, self.frames.next_header())?),
            None => None,
        };
        let poll = self.frames.send(out, points)?;
        if let Some(truth) = truth {
            out.send("truth", &truth)?;
        }
        Ok(poll)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        let f = &self.frames;
        let truth = self.truth.as_ref().map_or(String::new(), |t| {
            format!(
                "; truth from {}: {} boxes, {} points in a box",
                t.labels.display(),
                t.objects,
                t.labelled_points
            )
        });
        runtime_sdk::tracing::info!(
            "{}: {}: {} frames of {} files, {} points{truth}",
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
    node_spec!(config: FramesConfig, kind: "pcd",
        description: "PCD files (ascii, binary, binary_compressed): one cloud per file",
        outputs: cloud_port(),
        docs: frames_docs("pcd"), validate: validate);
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
        runtime_sdk::tracing::info!(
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
