//! The common part of a labelled-dataset sink (`feature-dataset`, `vector-dataset`): the
//! output file, the seq join of a per-cluster message with its clusters and truth, the
//! checks every whole frame must pass, one CSV line per row and the label tally. What a
//! row holds (features, vectors) stays with each sink.

use crate::truth::{ClusterFrame, ClusterJoin, LabelTally, Majority, NOISE};
use crate::{Input, NodeError};
use schemas::{ClusteredCloud, Message};
use std::collections::BTreeMap;
use std::fmt::Display;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// Creates `path` (and its parent directories) for writing; errors name `config.path`.
pub fn create_file(path: &str) -> Result<BufWriter<File>, NodeError> {
    let path = Path::new(path);
    let fail = |e: std::io::Error| {
        NodeError::new(format!(
            "config.path: cannot create {}: {e}",
            path.display()
        ))
    };
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(fail)?;
    }
    File::create(path).map(BufWriter::new).map_err(fail)
}

/// RFC 4180 quoting, only when needed: scenario names are free text in recordings.
pub fn quoted(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_string()
    }
}

/// Checks that a frame's clusters have one label per point and that its truth has
/// `n_truth` point labels for as many points. `wire` names the truth output to wire
/// instead (e.g. `denoise/truth`).
pub fn check_aligned(
    seq: u64,
    clusters: &ClusteredCloud,
    n_truth: usize,
    wire: &str,
) -> Result<(), NodeError> {
    let (n_points, n_labels) = (clusters.points.len(), clusters.labels.len());
    if n_labels != n_points {
        return Err(NodeError::new(format!(
            "seq {seq}: clusters message has {n_labels} labels for {n_points} points"
        )));
    }
    if n_truth != n_points {
        return Err(NodeError::new(format!(
            "seq {seq}: clusters have {n_points} points but truth has {n_truth} point_labels \
             (wire the truth aligned to the clustered cloud, e.g. {wire})"
        )));
    }
    Ok(())
}

/// The majority of `cluster`, or the error that a per-cluster message (`what`: features,
/// vectors) names a cluster with no finite point.
pub fn majority_of(
    majority: &BTreeMap<i32, Majority>,
    seq: u64,
    what: &str,
    cluster: i32,
) -> Result<Majority, NodeError> {
    majority.get(&cluster).copied().ok_or_else(|| {
        NodeError::new(format!(
            "seq {seq}: {what} name cluster {cluster} which has no finite point in the clusters message"
        ))
    })
}

/// A labelled CSV output fed by a [`ClusterJoin`]: the writer, the name errors and the
/// summary use (the path as configured), the join and the tally.
pub struct LabelledCsv<T, W: Write> {
    writer: W,
    name: String,
    join: ClusterJoin<T>,
    /// Names of labels −1, 0, 1 for the summary (e.g. noise, drone, human).
    classes: [&'static str; 3],
    pub tally: LabelTally,
}

impl<T: Message, W: Write> LabelledCsv<T, W> {
    /// Writes nothing yet: the caller writes its header with [`LabelledCsv::line`].
    pub fn new(writer: W, name: String, max_pending: usize, classes: [&'static str; 3]) -> Self {
        LabelledCsv {
            writer,
            name,
            join: ClusterJoin::new(max_pending),
            classes,
            tally: LabelTally::default(),
        }
    }

    pub fn push_items(&mut self, m: T) -> Option<ClusterFrame<T>> {
        self.join.push_items(m)
    }
    pub fn push_clusters(&mut self, m: ClusteredCloud) -> Option<ClusterFrame<T>> {
        self.join.push_clusters(m)
    }
    pub fn push_truth(&mut self, m: schemas::GroundTruth) -> Option<ClusterFrame<T>> {
        self.join.push_truth(m)
    }

    /// Decodes an input of the sink's three ports (`items_port`, `clusters`, `truth`)
    /// into the join: the frame it completes, if any.
    pub fn push_input(
        &mut self,
        input: Input<'_>,
        items_port: &str,
    ) -> Result<Option<ClusterFrame<T>>, NodeError> {
        Ok(match input.port {
            "clusters" => self.push_clusters(input.decode()?),
            "truth" => self.push_truth(input.decode()?),
            port if port == items_port => self.push_items(input.decode()?),
            other => return Err(NodeError::new(format!("no input port `{other}`"))),
        })
    }

    /// Writes `line` and a newline.
    pub fn line(&mut self, line: impl Display) -> Result<(), NodeError> {
        writeln!(self.writer, "{line}").map_err(|e| self.io_error(e))
    }

    /// Writes the row of `class` (a label, or `None` for a majority object of no
    /// trained class: written as [`NOISE`] and counted as unclassed) and tallies it.
    /// `line` builds the row from the label it is written with.
    pub fn row(
        &mut self,
        class: Option<i32>,
        line: impl FnOnce(i32) -> String,
    ) -> Result<(), NodeError> {
        let label = class.unwrap_or_else(|| {
            self.tally.unclassed += 1;
            NOISE
        });
        self.line(line(label))?;
        self.tally.row(label);
        Ok(())
    }

    /// End of stream (or Ctrl-C): flushes, and returns the summary to print.
    pub fn finish(&mut self) -> Result<String, NodeError> {
        self.writer.flush().map_err(|e| self.io_error(e))?;
        Ok(self.summary())
    }

    pub fn summary(&self) -> String {
        self.tally.summary(
            &self.name,
            self.classes,
            self.join.evicted,
            self.join.pending(),
        )
    }

    pub fn io_error(&self, e: std::io::Error) -> NodeError {
        NodeError::new(format!("cannot write {}: {e}", self.name))
    }

    pub fn name(&self) -> &str {
        &self.name
    }
    pub fn evicted(&self) -> u64 {
        self.join.evicted
    }
    pub fn pending(&self) -> usize {
        self.join.pending()
    }
    pub fn writer(&self) -> &W {
        &self.writer
    }
}

#[cfg(test)]
mod tests;
