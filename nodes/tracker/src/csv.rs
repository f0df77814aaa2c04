//! `track-csv`: one CSV row per track per frame, for plots and offline evaluation.

pub use runtime_sdk::names::{class_name, state_name};
use runtime_sdk::prelude::*;
use serde::{Deserialize, Serialize};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::PathBuf;

pub const HEADER: &str = "seq,stamp_ns,id,class,state,x,y,z,vx,vy,vz,std_x,std_y,age,hits";

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TrackCsvConfig {
    /// File to write (required, replaced); parent folders are created.
    pub path: PathBuf,
}

impl TrackCsvConfig {
    pub fn check(&self) -> Result<(), NodeError> {
        runtime_sdk::checks::path_set(
            &self.path,
            "set the CSV file to write, e.g. `path: out/tracks.csv`",
        )
        .map_err(NodeError::new)
    }
}

/// Writes the header at creation, then rows; usable without the runtime.
pub struct TrackCsvWriter<W: Write> {
    out: W,
    /// How errors name the output.
    name: String,
    pub rows: u64,
}

impl TrackCsvWriter<BufWriter<File>> {
    pub fn create(config: &TrackCsvConfig) -> Result<Self, NodeError> {
        config.check()?;
        let path = &config.path;
        runtime_sdk::create_parent_dirs("path", path)?;
        let file = File::create(path).map_err(|e| {
            NodeError::new(format!(
                "config.path: cannot create {}: {e}",
                path.display()
            ))
        })?;
        TrackCsvWriter::new(BufWriter::new(file), path.display().to_string())
    }

    /// Flush and sync to disk.
    pub fn close(&mut self) -> Result<(), NodeError> {
        self.flush()?;
        self.out.get_ref().sync_data().map_err(|e| self.fail(e))
    }
}

impl<W: Write> TrackCsvWriter<W> {
    pub fn new(mut out: W, name: String) -> Result<Self, NodeError> {
        writeln!(out, "{HEADER}")
            .map_err(|e| NodeError::new(format!("cannot write {name}: {e}")))?;
        Ok(TrackCsvWriter { out, name, rows: 0 })
    }

    fn fail(&self, e: std::io::Error) -> NodeError {
        NodeError::new(format!("cannot write {}: {e}", self.name))
    }

    pub fn write(&mut self, tracks: &Tracks) -> Result<(), NodeError> {
        let h = &tracks.header;
        for t in &tracks.tracks {
            let [x, y, z] = t.position;
            let [vx, vy, vz] = t.velocity;
            let [sx, sy, _] = t.position_std;
            writeln!(
                self.out,
                "{},{},{},{},{},{x},{y},{z},{vx},{vy},{vz},{sx},{sy},{},{}",
                h.seq,
                h.stamp_ns,
                t.id,
                class_name(t.class),
                state_name(t.state),
                t.age,
                t.hits
            )
            .map_err(|e| self.fail(e))?;
            self.rows += 1;
        }
        Ok(())
    }

    pub fn flush(&mut self) -> Result<(), NodeError> {
        self.out.flush().map_err(|e| self.fail(e))
    }

    pub fn into_inner(self) -> W {
        self.out
    }
}

pub struct TrackCsv {
    writer: TrackCsvWriter<BufWriter<File>>,
}

impl Node for TrackCsv {
    node_spec!(config: TrackCsvConfig, kind: "track-csv",
        description: "writes tracks as CSV: one row per track and frame",
        inputs: [Port::of::<Tracks>("tracks")],
        docs: [("path", "CSV file to write (required, replaced); parent folders are created")], validate: check);
    fn new(config: TrackCsvConfig) -> Result<Self, NodeError> {
        Ok(TrackCsv {
            writer: TrackCsvWriter::create(&config)?,
        })
    }
    fn on_input(&mut self, input: Input<'_>, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.writer.write(&input.decode()?)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        self.writer.close()
    }
}
