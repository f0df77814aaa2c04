//! The three node kinds' configs. `check` has no side effects (`runtime check` calls it);
//! opening files is `new`'s job.

use runtime_sdk::NodeError;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

fn missing_path(example: &str) -> NodeError {
    NodeError::new(format!("config.path: missing; set the file to {example}"))
}

fn check_period(period_ms: f64) -> Result<(), NodeError> {
    if period_ms.is_finite() && period_ms > 0.0 {
        Ok(())
    } else {
        Err(NodeError::new(format!("config.period_ms: must be a positive number of milliseconds, got {period_ms}")))
    }
}

fn check_max_points(max_points: usize) -> Result<(), NodeError> {
    if max_points == 0 {
        return Err(NodeError::new("config.max_points: must be at least 1"));
    }
    Ok(())
}

/// Milliseconds to nanoseconds for a checked, positive period.
pub(crate) fn period_ns(period_ms: f64) -> u64 {
    (period_ms * 1e6).round() as u64
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RecordingSinkConfig {
    /// Recording to write (replaced); parent folders are created.
    pub path: PathBuf,
    /// Flush after every line instead of only at end of stream.
    pub flush_each: bool,
    /// Wait for truth to join each cloud by seq. Off: write clouds as they arrive.
    pub with_truth: bool,
    /// Clouds (and truths) waiting for their partner before the oldest is given up.
    pub max_pending: usize,
    /// A progress line on stderr every N frames (0 = off).
    pub progress_every: u64,
}

impl Default for RecordingSinkConfig {
    fn default() -> Self {
        RecordingSinkConfig {
            path: PathBuf::new(),
            flush_each: false,
            with_truth: true,
            max_pending: 1000,
            progress_every: 5000,
        }
    }
}

impl RecordingSinkConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        if self.path.as_os_str().is_empty() {
            return Err(missing_path("write, e.g. `path: recordings/walk.jsonl`"));
        }
        if self.max_pending == 0 {
            return Err(NodeError::new("config.max_pending: must be at least 1 frame"));
        }
        Ok(())
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "recording (JSON Lines) to write (required); replaced; parent folders are created"),
        ("flush_each", "flush after every line instead of at end of stream"),
        ("with_truth", "join each cloud with the truth of the same seq; false: write clouds at once"),
        ("max_pending", "frames waiting for their partner before the oldest cloud is written without truth"),
        ("progress_every", "progress line on stderr every N frames (0 = off)"),
    ];
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JsonlSourceConfig {
    /// Recording to read.
    pub path: PathBuf,
    /// Frame id for lines without one.
    pub frame_id: String,
    /// Stop after this many frames (0 = all).
    pub max_frames: u64,
    /// Frames with more points are skipped with a warning.
    pub max_points: usize,
    /// Frame period for lines without `stamp_ns`: stamp = seq × period.
    pub period_ms: f64,
}

impl Default for JsonlSourceConfig {
    fn default() -> Self {
        JsonlSourceConfig {
            path: PathBuf::new(),
            frame_id: "radar".into(),
            max_frames: 0,
            max_points: 100_000,
            period_ms: 100.0,
        }
    }
}

impl JsonlSourceConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        if self.path.as_os_str().is_empty() {
            return Err(missing_path("read, e.g. `path: recordings/walk.jsonl`"));
        }
        check_max_points(self.max_points)?;
        check_period(self.period_ms)
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "recording (JSON Lines) to read (required)"),
        ("frame_id", "frame id for lines without `frame_id`"),
        ("max_frames", "stop after this many frames (0 = all)"),
        ("max_points", "frames with more points are skipped with a warning"),
        ("period_ms", "for lines without `stamp_ns`: stamp = seq × period"),
    ];
}

/// Which CSV header names hold our fields; matched case-insensitively after trimming.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TiColumns {
    pub frame: String,
    pub x: String,
    pub y: String,
    pub z: String,
    pub v: String,
    pub power: String,
    /// Frame timestamp in milliseconds; empty = none (stamps from `period_ms`).
    pub timestamp: String,
}

impl Default for TiColumns {
    fn default() -> Self {
        TiColumns {
            frame: "Frame #".into(),
            x: "X".into(),
            y: "Y".into(),
            z: "Z".into(),
            v: "Doppler".into(),
            power: "Intensity".into(),
            timestamp: String::new(),
        }
    }
}

impl TiColumns {
    /// (config key, header name) of every column to look up, required ones first.
    pub fn wanted(&self) -> Vec<(&'static str, &str)> {
        let mut wanted = vec![
            ("frame", self.frame.as_str()),
            ("x", self.x.as_str()),
            ("y", self.y.as_str()),
            ("z", self.z.as_str()),
            ("v", self.v.as_str()),
            ("power", self.power.as_str()),
        ];
        if !self.timestamp.trim().is_empty() {
            wanted.push(("timestamp", self.timestamp.as_str()));
        }
        wanted
    }
}

#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TiCsvConfig {
    /// CSV export to read.
    pub path: PathBuf,
    pub columns: TiColumns,
    /// One ASCII character, e.g. "," or ";" or "\t".
    pub delimiter: String,
    pub frame_id: String,
    /// Frames with more points are skipped with a warning.
    pub max_points: usize,
    /// Frame period for stamps when no timestamp column is configured: stamp = seq × period.
    pub period_ms: f64,
}

impl Default for TiCsvConfig {
    fn default() -> Self {
        TiCsvConfig {
            path: PathBuf::new(),
            columns: TiColumns::default(),
            delimiter: ",".into(),
            frame_id: "radar".into(),
            max_points: 100_000,
            period_ms: 100.0,
        }
    }
}

impl TiCsvConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        if self.path.as_os_str().is_empty() {
            return Err(missing_path("read, e.g. `path: captures/iwr6843.csv`"));
        }
        self.delimiter_byte()?;
        for (key, name) in self.columns.wanted() {
            if name.trim().is_empty() {
                return Err(NodeError::new(format!(
                    "config.columns.{key}: empty; set the CSV header name of that column"
                )));
            }
        }
        check_max_points(self.max_points)?;
        check_period(self.period_ms)
    }

    pub fn delimiter_byte(&self) -> Result<u8, NodeError> {
        match self.delimiter.as_bytes() {
            [b] if b.is_ascii() => Ok(*b),
            _ => Err(NodeError::new(format!(
                "config.delimiter: must be one ASCII character such as \",\", \";\" or \"\\t\", got {:?}",
                self.delimiter
            ))),
        }
    }

    pub const DOCS: &'static [(&'static str, &'static str)] = &[
        ("path", "TI mmWave demo CSV export to read (required)"),
        (
            "columns",
            "header names of our fields: frame, x, y, z, v, power, timestamp (ms; \"\" = none); case-insensitive",
        ),
        ("delimiter", "field separator, one ASCII character"),
        ("frame_id", "frame id written into every header"),
        ("max_points", "frames with more points are skipped with a warning"),
        ("period_ms", "without a timestamp column: stamp = seq × period"),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn missing_path_and_bad_values_are_refused_with_the_key() {
        let err = RecordingSinkConfig::default().check().unwrap_err();
        assert!(err.0.starts_with("config.path: missing;"), "{err}");
        assert!(JsonlSourceConfig::default().check().unwrap_err().0.starts_with("config.path: missing;"));
        assert!(TiCsvConfig::default().check().unwrap_err().0.starts_with("config.path: missing;"));

        let path = PathBuf::from("x");
        let bad = JsonlSourceConfig { path: path.clone(), period_ms: 0.0, ..Default::default() };
        assert!(bad.check().unwrap_err().0.contains("config.period_ms"));
        let bad = TiCsvConfig { path: path.clone(), delimiter: ";;".into(), ..Default::default() };
        assert!(bad.check().unwrap_err().0.contains("config.delimiter"));
        let columns = TiColumns { x: " ".into(), ..TiColumns::default() };
        let bad = TiCsvConfig { path, columns, ..Default::default() };
        assert!(bad.check().unwrap_err().0.contains("config.columns.x"));
    }

    #[test]
    fn configs_parse_from_json_and_refuse_unknown_keys() {
        let c: TiCsvConfig =
            serde_json::from_str(r#"{"path":"a.csv","columns":{"v":"Velocity"},"delimiter":";"}"#).unwrap();
        assert_eq!((c.columns.v.as_str(), c.columns.x.as_str()), ("Velocity", "X"));
        assert_eq!(c.delimiter_byte().unwrap(), b';');
        assert!(serde_json::from_str::<TiCsvConfig>(r#"{"columns":{"speed":"V"}}"#).is_err());
        assert!(serde_json::from_str::<RecordingSinkConfig>(r#"{"paht":"x"}"#).is_err());
    }
}
