//! `lidar-file`: one source for any LiDAR recording, the format chosen by `path` — so a
//! graph can swap its simulator for a user's capture with two `--set`s.

use crate::config::{KITTI_TRUTH_DOCS, KittiConfig};
use crate::lenient;
use crate::node::{KittiBin, Pcd, VelodynePcap, kitti_ports, warn_ignored};
use crate::{VelodyneConfig, frames};
use runtime_sdk::prelude::*;
use serde::{Deserialize, Deserializer, Serialize};
use std::collections::BTreeSet;
use std::path::Path;

/// `lidar-file`'s config: `kitti-bin`'s keys (the truth ones for `.bin` frames only).
/// Keys that are not ours are ignored with a warning, not refused: a graph swaps its
/// simulator for a recording with `--set nodes.source.plugin=lidar-file`, and the
/// simulator's keys stay in the merged config.
#[derive(Clone, Debug, Default, Serialize)]
#[serde(transparent)]
pub struct LidarFileConfig {
    pub kitti: KittiConfig,
    /// The keys that are not ours, sorted.
    #[serde(skip)]
    pub ignored: BTreeSet<String>,
}

impl<'de> Deserialize<'de> for LidarFileConfig {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let (kitti, ignored) = lenient::deserialize(d, "struct LidarFileConfig")?;
        Ok(LidarFileConfig { kitti, ignored })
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
    node_spec!(config: LidarFileConfig, kind: "lidar-file",
        description: "any LiDAR recording: VLP-16 .pcap, KITTI .bin or PCD, chosen by path",
        // `truth` is sent only for KITTI frames with config.labels set.
        outputs: kitti_ports(), docs: [LIDAR_FILE_DOCS, KITTI_TRUTH_DOCS].concat());

    fn validate(config: &LidarFileConfig) -> Result<(), NodeError> {
        let config = &config.kitti;
        config.validate().map_err(NodeError::new)?;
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
        warn_ignored(Self::KIND, &file_config.ignored, &Self::config_docs());
        let kitti = file_config.kitti;
        let config = kitti.frames_config();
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
                // The reader nodes' own checks, on the configs made here from ours.
                LidarFile::Pcap(Box::new(VelodynePcap::checked(v)?))
            }
            Format::KittiBin => LidarFile::Kitti(KittiBin::checked(kitti)?),
            Format::Pcd => LidarFile::Pcd(Pcd::checked(config)?),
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
    fn config_errors_name_the_key_and_other_keys_are_set_aside() {
        let parse = |json: &str| {
            runtime_sdk::export::parse_config::<LidarFileConfig>(json).map_err(|e| e.0)
        };
        let c = parse(r#"{"path": "a.bin", "seed": 2, "label_margin": 0.5, "eps": 1}"#).unwrap();
        assert_eq!((c.kitti.label_margin, c.kitti.frame_rate_hz), (0.5, 10.0));
        assert_eq!(c.ignored.into_iter().collect::<Vec<_>>(), ["eps", "seed"]);
        for (json, err) in [
            (
                r#"{"seed": 2, "frames": -1}"#,
                "config.frames: invalid value: integer `-1`, expected u64",
            ),
            (
                r#"{"path": 5}"#,
                "config.path: invalid type: integer `5`, expected path string",
            ),
            (
                r#"{"path": "a", "path": "b"}"#,
                "config: duplicate field `path`",
            ),
            (
                "[]",
                "config: invalid type: sequence, expected struct LidarFileConfig",
            ),
        ] {
            assert_eq!(parse(json).unwrap_err(), err, "{json}");
        }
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
