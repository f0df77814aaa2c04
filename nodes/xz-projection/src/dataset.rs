//! What `vector-dataset` does, as a library: join vectors, clusters and truth by seq,
//! label each vector by its cluster's majority truth object, write CSV rows, keep the tally.

use crate::config::VectorDatasetConfig;
use crate::csv::{self, Row};
use crate::labels::{NOISE, class_label, majorities};
use runtime_sdk::NodeError;
use runtime_sdk::schemas::{ClusterVectors, ClusteredCloud, GroundTruth};
use runtime_sdk::truth::{ClusterFrame, ClusterJoin, LabelTally};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

pub struct Dataset<W: Write> {
    writer: W,
    /// How errors and the summary name the output (the path as configured).
    name: String,
    width: usize,
    join: ClusterJoin<ClusterVectors>,
    pub tally: LabelTally,
}

impl Dataset<BufWriter<File>> {
    /// Creates the file (and its parent directories) and writes the header.
    pub fn create(config: &VectorDatasetConfig) -> Result<Self, NodeError> {
        config.validate().map_err(NodeError::new)?;
        let path = Path::new(&config.path);
        let fail = |e: std::io::Error| {
            NodeError::new(format!(
                "config.path: cannot create {}: {e}",
                path.display()
            ))
        };
        if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(fail)?;
        }
        let file = File::create(path).map_err(fail)?;
        Dataset::new(
            BufWriter::new(file),
            config.path.clone(),
            config.width,
            config.max_pending,
        )
    }
}

impl<W: Write> Dataset<W> {
    pub fn new(
        mut writer: W,
        name: String,
        width: usize,
        max_pending: usize,
    ) -> Result<Self, NodeError> {
        writeln!(writer, "{}", csv::header(width))
            .map_err(|e| NodeError::new(format!("cannot write {name}: {e}")))?;
        Ok(Dataset {
            writer,
            name,
            width,
            join: ClusterJoin::new(max_pending),
            tally: LabelTally::default(),
        })
    }

    pub fn push_vectors(&mut self, m: ClusterVectors) -> Result<(), NodeError> {
        let frame = self.join.push_items(m);
        self.write_frame(frame)
    }
    pub fn push_clusters(&mut self, m: ClusteredCloud) -> Result<(), NodeError> {
        let frame = self.join.push_clusters(m);
        self.write_frame(frame)
    }
    pub fn push_truth(&mut self, m: GroundTruth) -> Result<(), NodeError> {
        let frame = self.join.push_truth(m);
        self.write_frame(frame)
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

    /// End of stream (or Ctrl-C): flushes, and returns the summary to print.
    pub fn finish(&mut self) -> Result<String, NodeError> {
        self.writer.flush().map_err(|e| self.io_error(e))?;
        Ok(self.summary())
    }

    pub fn summary(&self) -> String {
        self.tally.summary(
            &self.name,
            ["noise", "non-human", "human"],
            self.join.evicted,
            self.join.pending(),
        )
    }

    fn io_error(&self, e: std::io::Error) -> NodeError {
        NodeError::new(format!("cannot write {}: {e}", self.name))
    }

    fn write_frame(
        &mut self,
        frame: Option<ClusterFrame<ClusterVectors>>,
    ) -> Result<(), NodeError> {
        let Some(ClusterFrame {
            items: vectors,
            clusters,
            truth,
        }) = frame
        else {
            return Ok(());
        };
        let seq = clusters.header.seq;
        let (n_points, n_labels, n_truth) = (
            clusters.points.len(),
            clusters.labels.len(),
            truth.point_labels.len(),
        );
        if n_labels != n_points {
            return Err(NodeError::new(format!(
                "seq {seq}: clusters message has {n_labels} labels for {n_points} points"
            )));
        }
        if n_truth != n_points {
            return Err(NodeError::new(format!(
                "seq {seq}: clusters have {n_points} points but truth has {n_truth} point_labels \
                 (wire the truth aligned to the clustered cloud, e.g. <clusterer>/truth)"
            )));
        }
        if vectors.width as usize != self.width {
            return Err(NodeError::new(format!(
                "seq {seq}: vectors `{}` have width {}, but config.width is {} (the CSV header's)",
                vectors.names, vectors.width, self.width
            )));
        }
        let majority = majorities(&clusters, &truth.point_labels);
        for vector in &vectors.clusters {
            if vector.values.len() != self.width {
                return Err(NodeError::new(format!(
                    "seq {seq}: cluster {} has {} values, but the message says width {}",
                    vector.cluster_id,
                    vector.values.len(),
                    vectors.width
                )));
            }
            let Some(m) = majority.get(&vector.cluster_id) else {
                return Err(NodeError::new(format!(
                    "seq {seq}: vectors name cluster {} which has no finite point in the clusters message",
                    vector.cluster_id
                )));
            };
            let label = class_label(&truth, m.object_id).unwrap_or_else(|| {
                self.tally.unclassed += 1;
                NOISE
            });
            let row = Row {
                scenario: &truth.scenario,
                seq,
                cluster_id: vector.cluster_id,
                object_id: m.object_id,
                label,
                purity: m.purity(),
                values: &vector.values,
            };
            writeln!(self.writer, "{}", csv::line(&row)).map_err(|e| self.io_error(e))?;
            self.tally.row(label);
        }
        self.tally.frames += 1;
        Ok(())
    }
}
