//! What `vector-dataset` does, as a library: join vectors, clusters and truth by seq,
//! label each vector by its cluster's majority truth object, write CSV rows, keep the tally.

use crate::config::VectorDatasetConfig;
use crate::csv::{self, Row};
use crate::labels::{class_label, majorities};
use runtime_sdk::dataset::{LabelledCsv, check_aligned, create_file, majority_of};
use runtime_sdk::schemas::{ClusterVectors, ClusteredCloud, GroundTruth};
use runtime_sdk::truth::{ClusterFrame, LabelTally};
use runtime_sdk::{Input, NodeError};
use std::fs::File;
use std::io::{BufWriter, Write};

pub struct Dataset<W: Write> {
    /// The file (named as configured), the seq join and the tally.
    out: LabelledCsv<ClusterVectors, W>,
    width: usize,
}

impl Dataset<BufWriter<File>> {
    /// Creates the file (and its parent directories) and writes the header.
    pub fn create(config: &VectorDatasetConfig) -> Result<Self, NodeError> {
        config.validate().map_err(NodeError::new)?;
        Dataset::new(
            create_file(&config.path)?,
            config.path.clone(),
            config.width,
            config.max_pending,
        )
    }
}

impl<W: Write> Dataset<W> {
    pub fn new(
        writer: W,
        name: String,
        width: usize,
        max_pending: usize,
    ) -> Result<Self, NodeError> {
        let mut out = LabelledCsv::new(writer, name, max_pending, ["noise", "non-human", "human"]);
        out.line(csv::header(width))?;
        Ok(Dataset { out, width })
    }

    pub fn push_vectors(&mut self, m: ClusterVectors) -> Result<(), NodeError> {
        let frame = self.out.push_items(m);
        self.write_frame(frame)
    }
    pub fn push_clusters(&mut self, m: ClusteredCloud) -> Result<(), NodeError> {
        let frame = self.out.push_clusters(m);
        self.write_frame(frame)
    }
    pub fn push_truth(&mut self, m: GroundTruth) -> Result<(), NodeError> {
        let frame = self.out.push_truth(m);
        self.write_frame(frame)
    }
    /// An input of the node's ports `vectors`, `clusters`, `truth`.
    pub fn push_input(&mut self, input: Input<'_>) -> Result<(), NodeError> {
        let frame = self.out.push_input(input, "vectors")?;
        self.write_frame(frame)
    }

    pub fn tally(&self) -> &LabelTally {
        &self.out.tally
    }
    pub fn evicted(&self) -> u64 {
        self.out.evicted()
    }
    pub fn pending(&self) -> usize {
        self.out.pending()
    }
    pub fn writer(&self) -> &W {
        self.out.writer()
    }

    /// End of stream (or Ctrl-C): flushes, and returns the summary to print.
    pub fn finish(&mut self) -> Result<String, NodeError> {
        self.out.finish()
    }

    pub fn summary(&self) -> String {
        self.out.summary()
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
        check_aligned(
            seq,
            &clusters,
            truth.point_labels.len(),
            "<clusterer>/truth",
        )?;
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
            let m = majority_of(&majority, seq, "vectors", vector.cluster_id)?;
            self.out.row(class_label(&truth, m.object_id), |label| {
                csv::line(&Row {
                    scenario: &truth.scenario,
                    seq,
                    cluster_id: vector.cluster_id,
                    object_id: m.object_id,
                    label,
                    purity: m.purity(),
                    values: &vector.values,
                })
            })?;
        }
        self.out.tally.frames += 1;
        Ok(())
    }
}
