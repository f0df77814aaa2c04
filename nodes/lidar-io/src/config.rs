//! The kinds' configs. `validate` has no side effects (`runtime check` calls it);
//! whether the path exists is checked when the node opens it, and named then.

use crate::velodyne::ScanOptions;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::net::IpAddr;
use std::path::{Path, PathBuf};

/// The one sensor model decoded (others have other laser tables and timings).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    #[default]
    Vlp16,
}

/// Which returns to keep; see the README for how each meets each packet mode.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ReturnMode {
    Strongest,
    Last,
    Dual,
    #[default]
    Any,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct VelodyneConfig {
    pub path: PathBuf,
    pub frame_id: String,
    pub frames: u64,
    pub port: u16,
    pub model: Model,
    pub return_mode: ReturnMode,
    pub min_range: f32,
    pub max_range: f32,
    pub emit_partial: bool,
}

impl Default for VelodyneConfig {
    fn default() -> Self {
        VelodyneConfig {
            path: PathBuf::new(),
            frame_id: "lidar".into(),
            frames: 0,
            port: 2368,
            model: Model::Vlp16,
            return_mode: ReturnMode::Any,
            min_range: 0.4,
            max_range: 100.0,
            emit_partial: true,
        }
    }
}

/// The decoding keys both Velodyne kinds share, documented once.
const SCAN_DOCS: [(&str, &str); 4] = [
    ("model", "sensor model: vlp16 (the only one)"),
    (
        "return_mode",
        "strongest, last, dual or any (see README: which packets each accepts)",
    ),
    ("min_range", "drop echoes nearer than this (m); >= 0"),
    (
        "max_range",
        "drop echoes farther than this (m); > min_range",
    ),
];

pub const VELODYNE_DOCS: &[(&str, &str)] = &[
    (
        "path",
        "pcap capture to read (required; libpcap format, Ethernet link type)",
    ),
    ("frame_id", "frame id of every header"),
    ("frames", "stop after this many clouds (0 = all)"),
    (
        "port",
        "UDP destination port of the data packets; 1..=65535",
    ),
    SCAN_DOCS[0],
    SCAN_DOCS[1],
    SCAN_DOCS[2],
    SCAN_DOCS[3],
    (
        "emit_partial",
        "also emit the first and last scans, which do not cover a whole revolution",
    ),
];

/// A folder of frames or one file: KITTI `.bin` or PCD.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FramesConfig {
    pub path: PathBuf,
    pub frame_id: String,
    pub frames: u64,
    pub frame_rate_hz: f64,
}

impl Default for FramesConfig {
    fn default() -> Self {
        FramesConfig {
            path: PathBuf::new(),
            frame_id: "lidar".into(),
            frames: 0,
            frame_rate_hz: 10.0,
        }
    }
}

/// `kitti-bin`: the frames, and optionally their KITTI labels as ground truth.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct KittiConfig {
    pub path: PathBuf,
    pub frame_id: String,
    pub frames: u64,
    pub frame_rate_hz: f64,
    /// The `label_2` folder (`<frame stem>.txt` per frame); empty = no truth.
    pub labels: PathBuf,
    /// The `calib` folder (`<frame stem>.txt` per frame), one calibration file for every
    /// frame, or the raw-data split's folder (`calib_velo_to_cam.txt`,
    /// `calib_cam_to_cam.txt`). Required with `labels`.
    pub calib: PathBuf,
    /// Metres a point may lie outside a box and still be labelled with it; >= 0.
    pub label_margin: f64,
}

impl Default for KittiConfig {
    fn default() -> Self {
        let f = FramesConfig::default();
        KittiConfig {
            path: f.path,
            frame_id: f.frame_id,
            frames: f.frames,
            frame_rate_hz: f.frame_rate_hz,
            labels: PathBuf::new(),
            calib: PathBuf::new(),
            label_margin: 0.05,
        }
    }
}

pub const KITTI_TRUTH_DOCS: &[(&str, &str)] = &[
    (
        "labels",
        "KITTI label_2 folder (<frame stem>.txt per frame): also emit `truth` (GroundTruth); empty = off",
    ),
    (
        "calib",
        "KITTI calib folder (<frame stem>.txt per frame), one calib file for all frames, or a raw-data folder with calib_velo_to_cam.txt + calib_cam_to_cam.txt; required with labels",
    ),
    (
        "label_margin",
        "metres a point may lie outside a box and still get its id in point_labels; >= 0",
    ),
];

impl KittiConfig {
    pub fn frames_config(&self) -> FramesConfig {
        FramesConfig {
            path: self.path.clone(),
            frame_id: self.frame_id.clone(),
            frames: self.frames,
            frame_rate_hz: self.frame_rate_hz,
        }
    }

    pub fn validate(&self) -> Result<(), String> {
        self.frames_config().validate()?;
        check_truth_keys(&self.labels, &self.calib, self.label_margin)
    }
}

/// `labels` and `calib` go together; `label_margin` is a distance.
pub fn check_truth_keys(labels: &Path, calib: &Path, margin: f64) -> Result<(), String> {
    match (labels.as_os_str().is_empty(), calib.as_os_str().is_empty()) {
        (false, true) => {
            return Err(
                "config.calib: missing; with config.labels set, the calibration is needed to put the boxes in the LiDAR frame"
                    .into(),
            );
        }
        (true, false) => {
            return Err("config.labels: missing; config.calib is only used with labels".into());
        }
        _ => {}
    }
    if !(margin.is_finite() && margin >= 0.0) {
        return Err(format!(
            "config.label_margin: must be a distance >= 0 m (got {margin})"
        ));
    }
    Ok(())
}

pub fn frames_docs(extension: &'static str) -> Vec<(&'static str, &'static str)> {
    let path = match extension {
        "bin" => {
            "a folder of .bin frames (read in sorted file-name order) or one .bin file (required)"
        }
        _ => "a folder of .pcd frames (read in sorted file-name order) or one .pcd file (required)",
    };
    vec![
        ("path", path),
        ("frame_id", "frame id of every header"),
        ("frames", "stop after this many clouds (0 = all)"),
        (
            "frame_rate_hz",
            "for timestamps: stamp_ns = seq / frame_rate_hz (pacing is the graph's rate_hz); > 0",
        ),
    ]
}

fn require_path(path: &Path) -> Result<(), String> {
    runtime_sdk::checks::path_set(path, "set the file or folder to read")
}

impl VelodyneConfig {
    pub fn validate(&self) -> Result<(), String> {
        require_path(&self.path)?;
        if self.port == 0 {
            return Err("config.port: must be within 1..=65535 (got 0)".into());
        }
        check_ranges(self.min_range, self.max_range)
    }

    pub fn scan_options(&self) -> ScanOptions {
        let range = [self.min_range, self.max_range];
        scan_options(self.port, self.return_mode, range, self.emit_partial)
    }
}

/// The decoder's options from the keys both Velodyne kinds share.
fn scan_options(
    port: u16,
    return_mode: ReturnMode,
    range: [f32; 2],
    emit_partial: bool,
) -> ScanOptions {
    ScanOptions {
        port,
        return_mode,
        min_range_m: range[0] as f64,
        max_range_m: range[1] as f64,
        emit_partial,
    }
}

fn check_ranges(min_range: f32, max_range: f32) -> Result<(), String> {
    if !(min_range.is_finite() && min_range >= 0.0) {
        return Err(format!(
            "config.min_range: must be finite and >= 0 (got {min_range})"
        ));
    }
    if !(max_range.is_finite() && max_range > min_range) {
        return Err(format!(
            "config.max_range: must be finite and > min_range (got {max_range} with min_range {min_range})"
        ));
    }
    Ok(())
}

/// `velodyne-udp`: the live sensor. Keys that are not ours are ignored with a warning,
/// not refused, like `lidar-file`'s: a graph swaps its simulator for the sensor with
/// `--set nodes.source.plugin=velodyne-udp`, and the simulator's keys stay in the config.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct VelodyneUdpConfig {
    pub bind: String,
    pub port: u16,
    pub frame_id: String,
    pub frames: u64,
    pub model: Model,
    pub return_mode: ReturnMode,
    pub min_range: f32,
    pub max_range: f32,
    pub emit_partial: bool,
    pub no_data_warn_s: f64,
    pub timeout_s: f64,
    #[serde(flatten, skip_serializing)]
    pub ignored: BTreeMap<String, serde::de::IgnoredAny>,
}

impl Default for VelodyneUdpConfig {
    fn default() -> Self {
        let v = VelodyneConfig::default();
        VelodyneUdpConfig {
            bind: "0.0.0.0".into(),
            port: v.port,
            frame_id: v.frame_id,
            frames: v.frames,
            model: v.model,
            return_mode: v.return_mode,
            min_range: v.min_range,
            max_range: v.max_range,
            emit_partial: v.emit_partial,
            no_data_warn_s: 5.0,
            timeout_s: 0.0,
            ignored: BTreeMap::new(),
        }
    }
}

pub const VELODYNE_UDP_DOCS: &[(&str, &str)] = &[
    (
        "bind",
        "local address to receive on: 0.0.0.0 (every interface) or this host's address on the sensor's network",
    ),
    (
        "port",
        "UDP port the sensor sends data packets to (its web page's data port); 0 = any free port, printed at start (tests)",
    ),
    ("frame_id", "frame id of every header"),
    (
        "frames",
        "stop after this many clouds (0 = until Ctrl-C or timeout_s)",
    ),
    SCAN_DOCS[0],
    SCAN_DOCS[1],
    SCAN_DOCS[2],
    SCAN_DOCS[3],
    (
        "emit_partial",
        "also emit scans that do not cover a whole revolution (the first, and those cut by a silence or the end)",
    ),
    (
        "no_data_warn_s",
        "warn once per silence when no packet came for this long (s); 0 = never; >= 0",
    ),
    (
        "timeout_s",
        "end the stream after this long without a packet (s); 0 = wait forever; >= 0",
    ),
];

impl VelodyneUdpConfig {
    pub fn validate(&self) -> Result<(), String> {
        self.bind_address()?;
        check_ranges(self.min_range, self.max_range)?;
        for (key, value) in runtime_sdk::keyed![self; no_data_warn_s, timeout_s] {
            // Past a year a Duration is still fine, but it is surely a typo.
            if !(value.is_finite() && (0.0..=3.2e7).contains(&value)) {
                return Err(format!(
                    "config.{key}: must be a number of seconds >= 0 (0 = off; at most a year) (got {value})"
                ));
            }
        }
        Ok(())
    }

    pub fn bind_address(&self) -> Result<IpAddr, String> {
        self.bind.trim().parse().map_err(|_| {
            format!(
                "config.bind: `{}` is not an IP address; use 0.0.0.0 (every interface) or this host's address on the sensor's network",
                self.bind
            )
        })
    }

    pub fn scan_options(&self) -> ScanOptions {
        let range = [self.min_range, self.max_range];
        scan_options(self.port, self.return_mode, range, self.emit_partial)
    }
}

impl FramesConfig {
    pub fn validate(&self) -> Result<(), String> {
        require_path(&self.path)?;
        if !(self.frame_rate_hz.is_finite() && self.frame_rate_hz > 0.0) {
            return Err(format!(
                "config.frame_rate_hz: must be finite and > 0 (got {})",
                self.frame_rate_hz
            ));
        }
        Ok(())
    }

    /// Timestamp of frame `seq` at the configured rate.
    pub fn stamp_ns(&self, seq: u64) -> u64 {
        (seq as f64 * 1e9 / self.frame_rate_hz).round() as u64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn velodyne(json: &str) -> Result<VelodyneConfig, String> {
        let config: VelodyneConfig = serde_json::from_str(json).map_err(|e| e.to_string())?;
        config.validate().map(|_| config)
    }

    #[test]
    fn defaults_and_errors_name_the_key() {
        let c = velodyne(r#"{"path": "a.pcap"}"#).unwrap();
        assert_eq!(
            (c.port, c.min_range, c.max_range, c.return_mode),
            (2368, 0.4, 100.0, ReturnMode::Any)
        );
        assert_eq!(
            velodyne("{}").unwrap_err(),
            "config.path: missing; set the file or folder to read"
        );
        assert!(
            velodyne(r#"{"path": "a", "port": 0}"#)
                .unwrap_err()
                .starts_with("config.port:")
        );
        assert!(
            velodyne(r#"{"path": "a", "min_range": -1}"#)
                .unwrap_err()
                .starts_with("config.min_range:")
        );
        assert!(
            velodyne(r#"{"path": "a", "max_range": 0.2}"#)
                .unwrap_err()
                .starts_with("config.max_range:")
        );
        assert!(
            velodyne(r#"{"path": "a", "model": "hdl32"}"#)
                .unwrap_err()
                .contains("unknown variant `hdl32`")
        );
        assert!(
            velodyne(r#"{"path": "a", "return": "dual"}"#)
                .unwrap_err()
                .contains("unknown field `return`")
        );

        let frames = |json: &str| {
            serde_json::from_str::<FramesConfig>(json)
                .unwrap()
                .validate()
        };
        assert!(
            frames(r#"{"path": "d", "frame_rate_hz": 0}"#)
                .unwrap_err()
                .starts_with("config.frame_rate_hz:")
        );
        assert!(
            frames(r#"{"frame_rate_hz": 10}"#)
                .unwrap_err()
                .starts_with("config.path:")
        );
        let c = FramesConfig {
            frame_rate_hz: 3.0,
            ..FramesConfig::default()
        };
        assert_eq!(c.stamp_ns(2), 666_666_667);
    }
}
