//! What `vector-dataset` does, as a library: join vectors, clusters and truth by seq,
//! label each vector by its cluster's majority truth object, write CSV rows, keep the tally.

use crate::config::VectorDatasetConfig;
use crate::csv::{self, Row};
use crate::labels::{class_label, majorities};
use runtime_sdk::NodeError;
use runtime_sdk::dataset::{CsvDataset, LabelledCsv, check_aligned, create_file, majority_of};
use runtime_sdk::schemas::ClusterVectors;
use runtime_sdk::truth::ClusterFrame;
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

    /// The `vectors` input (the SDK's [`CsvDataset::push_items`]).
    pub fn push_vectors(&mut self, m: ClusterVectors) -> Result<(), NodeError> {
        self.push_items(m)
    }
}

impl<W: Write> CsvDataset<ClusterVectors, W> for Dataset<W> {
    const ITEMS_PORT: &'static str = "vectors";

    fn csv(&self) -> &LabelledCsv<ClusterVectors, W> {
        &self.out
    }
    fn csv_mut(&mut self) -> &mut LabelledCsv<ClusterVectors, W> {
        &mut self.out
    }

    fn write_frame(&mut self, frame: ClusterFrame<ClusterVectors>) -> Result<(), NodeError> {
        let ClusterFrame {
            items: vectors,
            clusters,
            truth,
        } = frame;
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
