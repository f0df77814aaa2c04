//! `jsonl-sink`: one JSON object per message, `{"schema": …, "seq": …, "msg": {…}}`.

use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Write};
use std::path::PathBuf;

#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct JsonlConfig {
    /// File to write; parent folders are created.
    pub path: PathBuf,
    /// Append to an existing file instead of replacing it.
    pub append: bool,
    /// Flush after every line (a crash loses nothing) instead of only at end of stream.
    pub flush_each: bool,
}

impl JsonlConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        runtime_sdk::checks::path_set(
            &self.path,
            "set the JSON Lines file to write, e.g. `path: out/frames.jsonl`",
        )
        .map_err(NodeError::new)
    }
}

/// Writes messages as JSON lines; usable without the runtime.
pub struct JsonlWriter {
    out: BufWriter<File>,
    flush_each: bool,
    pub lines: u64,
}

impl JsonlWriter {
    pub fn create(config: &JsonlConfig) -> Result<JsonlWriter, NodeError> {
        config.check()?;
        let path = &config.path;
        runtime_sdk::create_parent_dirs("path", path)?;
        let file = OpenOptions::new()
            .create(true)
            .write(true)
            .append(config.append)
            .truncate(!config.append)
            .open(path)
            .map_err(|e| {
                NodeError::new(format!(
                    "config.path: cannot open {} for writing: {e}",
                    path.display()
                ))
            })?;
        Ok(JsonlWriter {
            out: BufWriter::new(file),
            flush_each: config.flush_each,
            lines: 0,
        })
    }

    /// Write one encoded message of schema `schema`.
    pub fn write(&mut self, schema: &str, bytes: &[u8]) -> Result<(), NodeError> {
        let version = schemas::find(schema)
            .ok_or_else(|| {
                NodeError::new(format!(
                    "cannot write schema `{schema}`: not a known schema"
                ))
            })?
            .version;
        let msg = schemas::to_json_text(schema, version, bytes)?;
        let seq = schemas::header_of(schema, bytes)?.seq;
        // The message text is written as is: it keeps f32 values short.
        writeln!(
            self.out,
            "{{\"schema\":{},\"seq\":{seq},\"msg\":{msg}}}",
            serde_json::to_string(schema)?
        )?;
        if self.flush_each {
            self.out.flush()?;
        }
        self.lines += 1;
        Ok(())
    }

    pub fn flush(&mut self) -> Result<(), NodeError> {
        self.out.flush()?;
        self.out.get_ref().sync_data()?;
        Ok(())
    }
}

pub struct JsonlSink {
    writer: JsonlWriter,
}

impl Node for JsonlSink {
    node_spec!(config: JsonlConfig, kind: "jsonl-sink",
    description: "writes every message as one JSON line",
    inputs: [Port::any("in")],
    docs: [
        ("path", "JSON Lines file to write (required); parent folders are created"),
        ("append", "append instead of replacing the file"),
        ("flush_each", "flush after every line instead of at end of stream"),
    ], validate: check);
    fn new(config: JsonlConfig) -> Result<Self, NodeError> {
        Ok(JsonlSink {
            writer: JsonlWriter::create(&config)?,
        })
    }
    fn on_input(&mut self, input: Input<'_>, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.writer.write(input.schema, input.bytes)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.writer.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn temp(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("jsonl-sink-test-{}", std::process::id()));
        dir.join(name)
    }

    #[test]
    fn writes_one_line_per_message_in_order() {
        let path = temp("sub/out.jsonl");
        let config = JsonlConfig {
            path: path.clone(),
            ..Default::default()
        };
        let mut w = JsonlWriter::create(&config).unwrap();
        for seq in 0..3 {
            let cloud = PointCloud {
                header: Header {
                    seq,
                    ..Header::default()
                },
                points: vec![Point::default(); 2],
            };
            w.write("PointCloud", &schemas::encode(&cloud).unwrap())
                .unwrap();
        }
        w.flush().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let seqs: Vec<u64> = text
            .lines()
            .map(|l| {
                serde_json::from_str::<serde_json::Value>(l).unwrap()["seq"]
                    .as_u64()
                    .unwrap()
            })
            .collect();
        assert_eq!(seqs, vec![0, 1, 2]);
    }

    #[test]
    fn missing_path_and_unknown_schema_are_errors() {
        let err = JsonlConfig::default().check().unwrap_err();
        assert!(err.0.contains("config.path"), "{err}");
        let mut w = JsonlWriter::create(&JsonlConfig {
            path: temp("x.jsonl"),
            ..Default::default()
        })
        .unwrap();
        assert!(w.write("Bogus", &[]).unwrap_err().0.contains("Bogus"));
        assert!(w.write("PointCloud", &[1, 2, 3]).is_err());
    }
}
