//! `lidar-file`: one source for any LiDAR recording, the format chosen by `path` — so a
//! graph can swap its simulator for a user's capture with two `--set`s.

use crate::config::{FramesConfig, KITTI_TRUTH_DOCS, KittiConfig, check_truth_keys};
use crate::node::{KittiBin, Pcd, VelodynePcap, kitti_ports};
use crate::{VelodyneConfig, frames};
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// `lidar-file`'s config. Keys that are not ours are ignored with a warning, not refused:
/// a graph swaps its simulator for a recording with `--set nodes.source.plugin=lidar-file`,
/// and the simulator's keys stay in the merged config.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default)]
pub struct LidarFileConfig {
    pub path: PathBuf,
    pub frame_id: String,
    pub frames: u64,
    pub frame_rate_hz: f64,
    /// KITTI truth (`.bin` only): as `kitti-bin`'s keys.
    pub labels: PathBuf,
    pub calib: PathBuf,
    pub label_margin: f64,
    #[serde(flatten, skip_serializing)]
    pub ignored: BTreeMap<String, serde::de::IgnoredAny>,
}

impl Default for LidarFileConfig {
    fn default() -> Self {
        let f = KittiConfig::default();
        LidarFileConfig {
            path: f.path,
            frame_id: f.frame_id,
            frames: f.frames,
            frame_rate_hz: f.frame_rate_hz,
            labels: f.labels,
            calib: f.calib,
            label_margin: f.label_margin,
            ignored: BTreeMap::new(),
        }
    }
}

impl LidarFileConfig {
    fn frames_config(&self) -> FramesConfig {
        FramesConfig {
            path: self.path.clone(),
            frame_id: self.frame_id.clone(),
            frames: self.frames,
            frame_rate_hz: self.frame_rate_hz,
        }
    }

    fn kitti_config(&self) -> KittiConfig {
        KittiConfig {
            path: self.path.clone(),
            frame_id: self.frame_id.clone(),
            frames: self.frames,
            frame_rate_hz: self.frame_rate_hz,
            labels: self.labels.clone(),
            calib: self.calib.clone(),
            label_margin: self.label_margin,
        }
    }
}

/// The formats `lidar-file` reads, by extension.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Format {
    VelodynePcap,
    KittiBin,
    Pcd,
}

/// The format of `path`: a `.pcap` file, or a `.bin` / `.pcd` file or a folder of them.
pub fn format_of(path: &Path) -> Result<Format, String> {
    let by_extension = |p: &Path| match p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("pcap") => Some(Format::VelodynePcap),
        Some("bin") => Some(Format::KittiBin),
        Some("pcd") => Some(Format::Pcd),
        _ => None,
    };
    let meta = std::fs::metadata(path)
        .map_err(|e| format!("config.path: cannot read {}: {e}", path.display()))?;
    if meta.is_file() {
        return by_extension(path).ok_or_else(|| {
            format!("config.path: {}: not a .pcap, .bin or .pcd file (use velodyne-pcap, kitti-bin or pcd for other names)", path.display())
        });
    }
    let mut found = Vec::new();
    for ext in ["bin", "pcd"] {
        if frames::list(path, ext).is_ok() {
            found.push(ext);
        }
    }
    match found.as_slice() {
        ["bin"] => Ok(Format::KittiBin),
        ["pcd"] => Ok(Format::Pcd),
        [] => Err(format!(
            "config.path: folder {} has no .bin or .pcd files",
            path.display()
        )),
        _ => Err(format!(
            "config.path: folder {} has both .bin and .pcd files; use kitti-bin or pcd",
            path.display()
        )),
    }
}

pub enum LidarFile {
    // Boxed: the pcap reader and decoder state are much larger than the others.
    Pcap(Box<VelodynePcap>),
    Kitti(KittiBin),
    Pcd(Pcd),
}

pub const LIDAR_FILE_DOCS: &[(&str, &str)] = &[
    (
        "path",
        "a .pcap capture (VLP-16), or a .bin (KITTI) or .pcd file or a folder of them (required)",
    ),
    ("frame_id", "frame id of every header"),
    ("frames", "stop after this many clouds (0 = all)"),
    (
        "frame_rate_hz",
        "stamp rate of .bin / .pcd frames (a pcap has its own stamps); > 0",
    ),
];

impl Node for LidarFile {
    type Config = LidarFileConfig;
    const KIND: &'static str = "lidar-file";
    const DESCRIPTION: &'static str =
        "any LiDAR recording: VLP-16 .pcap, KITTI .bin or PCD, chosen by path";

    fn outputs() -> Vec<Port> {
        // `truth` is sent only for KITTI frames with config.labels set.
        kitti_ports()
    }
    fn config_docs() -> Vec<(&'static str, &'static str)> {
        let mut docs = LIDAR_FILE_DOCS.to_vec();
        docs.extend_from_slice(KITTI_TRUTH_DOCS);
        docs
    }
    fn validate(config: &LidarFileConfig) -> Result<(), NodeError> {
        config.frames_config().validate().map_err(NodeError::new)?;
        check_truth_keys(&config.labels, &config.calib, config.label_margin)
            .map_err(NodeError::new)?;
        let format = format_of(&config.path).map_err(NodeError::new)?;
        if format != Format::KittiBin && !config.labels.as_os_str().is_empty() {
            return Err(NodeError::new(format!(
                "config.labels: only KITTI .bin frames have labels; {} is read as {format:?}",
                config.path.display()
            )));
        }
        Ok(())
    }
    fn new(file_config: LidarFileConfig) -> Result<Self, NodeError> {
        Self::validate(&file_config)?;
        if !file_config.ignored.is_empty() {
            let keys: Vec<&str> = file_config.ignored.keys().map(String::as_str).collect();
            runtime_sdk::tracing::warn!(
                "lidar-file: ignoring config keys it does not have: {} (ours: path, frame_id, frames, frame_rate_hz, labels, calib, label_margin)",
                keys.join(", ")
            );
        }
        let config = file_config.frames_config();
        let format = format_of(&config.path).map_err(NodeError::new)?;
        runtime_sdk::tracing::info!(
            "lidar-file: {} is read as {format:?}",
            config.path.display()
        );
        Ok(match format {
            Format::VelodynePcap => {
                let v = VelodyneConfig {
                    path: config.path,
                    frame_id: config.frame_id,
                    frames: config.frames,
                    ..VelodyneConfig::default()
                };
                LidarFile::Pcap(Box::new(VelodynePcap::new(v)?))
            }
            Format::KittiBin => LidarFile::Kitti(KittiBin::new(file_config.kitti_config())?),
            Format::Pcd => LidarFile::Pcd(Pcd::new(config)?),
        })
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        match self {
            LidarFile::Pcap(n) => n.next(out),
            LidarFile::Kitti(n) => n.next(out),
            LidarFile::Pcd(n) => n.next(out),
        }
    }
    fn finish(&mut self, out: &mut Output<'_>) -> Result<(), NodeError> {
        match self {
            LidarFile::Pcap(n) => n.finish(out),
            LidarFile::Kitti(n) => n.finish(out),
            LidarFile::Pcd(n) => n.finish(out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_format_follows_the_path() {
        let dir = tempfile::tempdir().unwrap();
        let file = |name: &str| {
            let p = dir.path().join(name);
            std::fs::write(&p, b"").unwrap();
            p
        };
        assert_eq!(format_of(&file("a.pcap")).unwrap(), Format::VelodynePcap);
        assert_eq!(format_of(&file("000001.BIN")).unwrap(), Format::KittiBin);
        assert_eq!(format_of(&file("scan.pcd")).unwrap(), Format::Pcd);
        let err = format_of(&file("notes.txt")).unwrap_err();
        assert!(
            err.contains("notes.txt") && err.contains("not a .pcap"),
            "{err}"
        );
        // A folder: by what it holds; both kinds is ambiguous.
        let bins = dir.path().join("bins");
        std::fs::create_dir(&bins).unwrap();
        let err = format_of(&bins).unwrap_err();
        assert!(err.contains("no .bin or .pcd"), "{err}");
        std::fs::write(bins.join("0.bin"), b"").unwrap();
        assert_eq!(format_of(&bins).unwrap(), Format::KittiBin);
        std::fs::write(bins.join("0.pcd"), b"").unwrap();
        assert!(format_of(&bins).unwrap_err().contains("both"));
        assert!(
            format_of(&dir.path().join("missing"))
                .unwrap_err()
                .contains("cannot read")
        );
    }

    #[test]
    fn the_real_capture_plays_through_lidar_file() {
        let Some(path) = crate::pcap_source::build::shared_capture_path() else {
            return;
        };
        // The simulator's keys left over from a graph's merged config are ignored.
        let config: LidarFileConfig =
            serde_json::from_value(serde_json::json!({"path": path, "scenario": "all", "seed": 2}))
                .unwrap();
        assert_eq!(config.ignored.len(), 2);
        let node = LidarFile::new(config).unwrap();
        assert!(matches!(node, LidarFile::Pcap(_)));
    }
}
