//! `radar-file`: one source for any radar recording we read, the reader picked from the
//! file itself, so that `--set nodes.source.config.path=F` is all a user sets. The other
//! keys are the chosen reader's (`sensor`, `columns`, `fields`, …) and are checked by it.

use crate::config::{JsonlSourceConfig, RostopicSourceConfig, TiCsvConfig};
use crate::nodes::{JsonlSource, RostopicSource, TiCsvSource, open};
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Format {
    /// From the file's first line (see [`sniff`]).
    #[default]
    Auto,
    TiCsv,
    Rostopic,
    Jsonl,
}

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(default)]
pub struct RadarFileConfig {
    pub path: PathBuf,
    pub format: Format,
    /// Every other key goes to the chosen reader.
    #[serde(flatten)]
    pub reader: serde_json::Map<String, serde_json::Value>,
}

/// The format of a recording from its first non-blank line: `header:` or `---` is the
/// text of `rostopic echo`, `{` a JSON Lines recording, anything else a TI demo CSV.
pub fn sniff(first_line: &str) -> Format {
    let line = first_line.trim_start_matches('\u{feff}').trim();
    if line.starts_with("header:") || line == "---" || line.starts_with("point_id:") {
        Format::Rostopic
    } else if line.starts_with('{') {
        Format::Jsonl
    } else {
        Format::TiCsv
    }
}

fn first_line(path: &Path) -> Result<String, NodeError> {
    let mut reader = BufReader::new(open(path)?);
    let mut line = String::new();
    // A line of 64 KiB is no header of ours; the reader will say what is wrong with it.
    while reader
        .by_ref()
        .take(64 * 1024)
        .read_line(&mut line)
        .map_err(|e| NodeError::new(format!("config.path: cannot read {}: {e}", path.display())))?
        > 0
    {
        if !line.trim().is_empty() {
            break;
        }
        line.clear();
    }
    Ok(line)
}

/// The reader's config: `path` plus the other keys.
fn reader_config<T: serde::de::DeserializeOwned>(c: &RadarFileConfig, kind: &str) -> Result<T, NodeError> {
    let mut map = c.reader.clone();
    map.insert("path".into(), serde_json::to_value(&c.path).unwrap_or_default());
    serde_json::from_value(serde_json::Value::Object(map))
        .map_err(|e| NodeError::new(format!("config (read as {kind}, the file's format): {e}")))
}

impl RadarFileConfig {
    /// The format: as set, else sniffed from the file (`None` when it cannot be read yet,
    /// as in `runtime check` before a recording exists).
    fn format(&self) -> Result<Option<Format>, NodeError> {
        match self.format {
            Format::Auto if !self.path.is_file() => Ok(None),
            Format::Auto => Ok(Some(sniff(&first_line(&self.path)?))),
            other => Ok(Some(other)),
        }
    }

    pub fn check(&self) -> Result<(), NodeError> {
        crate::config::require_path(&self.path, "read, e.g. `path: captures/walk.csv`")?;
        match self.format()? {
            Some(Format::TiCsv) => reader_config::<TiCsvConfig>(self, "ti-csv")?.check(),
            Some(Format::Rostopic) => reader_config::<RostopicSourceConfig>(self, "rostopic")?.check(),
            Some(Format::Jsonl) => reader_config::<JsonlSourceConfig>(self, "jsonl")?.check(),
            Some(Format::Auto) | None => Ok(()),
        }
    }
}

// One reader per node, made once: the size of the larger variant costs nothing.
#[allow(clippy::large_enum_variant)]
enum Reader {
    TiCsv(TiCsvSource),
    Rostopic(RostopicSource),
    Jsonl(JsonlSource),
}

pub struct RadarFile(Reader);

impl Node for RadarFile {
    node_spec!(config: RadarFileConfig, kind: "radar-file",
    description: "any radar recording: TI demo CSV, `rostopic echo` text of a ti_mmwave_rospkg topic, or a JSON Lines recording (picked from the file)",
    // `truth` only for recordings that hold it (JSON Lines).
    outputs: [Port::of::<PointCloud>("cloud"), Port::of::<GroundTruth>("truth")],
    docs: [
        ("path", "the recording (required)"),
        ("format", "auto (from the file's first line) | ti-csv | rostopic | jsonl"),
        ("sensor",
            "mounting and units, as for the chosen reader (TI CSV: ti axes, linear power; rostopic: ros axes, dB; jsonl: the identity)"),
        ("…",
            "any other key of the chosen reader (ti-csv-source, rostopic-source, jsonl-source), e.g. columns, fields, period_ms"),
    ], validate: check);
    fn new(config: RadarFileConfig) -> Result<Self, NodeError> {
        let format = config.format()?.ok_or_else(|| {
            NodeError::new(format!("config.path: cannot open {} for reading: no such file", config.path.display()))
        })?;
        // `checked`: `validate` could not check the reader's keys when the file was not
        // there yet to pick the reader.
        let reader = match format {
            Format::Rostopic => Reader::Rostopic(RostopicSource::checked(reader_config(&config, "rostopic")?)?),
            Format::Jsonl => Reader::Jsonl(JsonlSource::checked(reader_config(&config, "jsonl")?)?),
            Format::TiCsv | Format::Auto => Reader::TiCsv(TiCsvSource::checked(reader_config(&config, "ti-csv")?)?),
        };
        Ok(RadarFile(reader))
    }
    fn next(&mut self, out: &mut Output<'_>) -> Result<Poll, NodeError> {
        match &mut self.0 {
            Reader::TiCsv(r) => r.next(out),
            Reader::Rostopic(r) => r.next(out),
            Reader::Jsonl(r) => r.next(out),
        }
    }
    fn finish(&mut self, out: &mut Output<'_>) -> Result<(), NodeError> {
        match &mut self.0 {
            Reader::TiCsv(r) => r.finish(out),
            Reader::Rostopic(r) => r.finish(out),
            Reader::Jsonl(r) => r.finish(out),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_line_tells_the_format() {
        assert_eq!(sniff("header: \n"), Format::Rostopic);
        assert_eq!(sniff("---"), Format::Rostopic);
        assert_eq!(sniff("{\"seq\":0,\"points\":[]}"), Format::Jsonl);
        assert_eq!(sniff("\u{feff}Frame #,# Obj,X,Y,Z,Doppler,Intensity,Abs Time"), Format::TiCsv);
    }

    fn config(json: serde_json::Value) -> RadarFileConfig {
        serde_json::from_value(json).unwrap()
    }

    #[test]
    fn keys_go_to_the_reader_of_the_files_format() {
        let dir = tempfile::tempdir().unwrap();
        let csv = dir.path().join("walk.csv");
        std::fs::write(&csv, "Frame #,X,Y,Z,Doppler,Intensity\n1,0,2,0,0.5,100\n").unwrap();
        let ok = config(serde_json::json!({"path": csv, "sensor": {"height": 1.2}}));
        assert!(ok.check().is_ok());
        let typo = config(serde_json::json!({"path": csv, "colums": {}}));
        let err = typo.check().unwrap_err().0;
        assert!(err.starts_with("config (read as ti-csv, the file's format): unknown field `colums`"), "{err}");
        let bad = config(serde_json::json!({"path": csv, "sensor": {"pitch": 100}}));
        assert!(bad.check().unwrap_err().0.starts_with("config.sensor.pitch"));
        let text = dir.path().join("walk.txt");
        std::fs::write(&text, "header: \n  seq: 1\n").unwrap();
        let ros_key_on_csv = config(serde_json::json!({"path": text, "columns": {"x": "X"}}));
        assert!(ros_key_on_csv.check().unwrap_err().0.contains("read as rostopic"));
        // Not there yet (`runtime check` before the capture): only the path is checked.
        assert!(config(serde_json::json!({"path": dir.path().join("later.csv")})).check().is_ok());
        assert!(config(serde_json::json!({})).check().unwrap_err().0.starts_with("config.path: missing"));
        let missing = RadarFile::new(config(serde_json::json!({"path": dir.path().join("later.csv")}))).err().unwrap();
        assert!(missing.0.starts_with("config.path: cannot open"), "{missing}");
    }
}
