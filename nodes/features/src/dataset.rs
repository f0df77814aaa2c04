//! What `feature-dataset` does, as a library: join features, clusters and truth by seq,
//! label each cluster by its majority truth object, write CSV rows, keep the tally.

use crate::config::FeatureDatasetConfig;
use crate::csv::{self, Row};
use crate::labels::{NOISE, class_label, majorities};
use runtime_sdk::NodeError;
use runtime_sdk::dataset::{CsvDataset, LabelledCsv, check_aligned, create_file, majority_of};
use runtime_sdk::schemas::{ClusterFeatures, ClusteredCloud, FeatureSet, GroundTruth};
use runtime_sdk::truth::ClusterFrame;
use std::fs::File;
use std::io::{BufWriter, Write};

pub struct Dataset<W: Write> {
    /// The file (named as configured), the seq join and the tally.
    out: LabelledCsv<ClusterFeatures, W>,
    label_distance: f32,
    /// The feature set of the header once written: the first frame's (the paper's if
    /// the stream ends without one). A later frame of another set is an error, not a
    /// file whose columns lie.
    header: Option<FeatureSet>,
}

impl Dataset<BufWriter<File>> {
    /// Creates the file (and its parent directories); the header follows with the first frame.
    pub fn create(config: &FeatureDatasetConfig) -> Result<Self, NodeError> {
        config.check()?;
        let mut dataset = Dataset::new(
            create_file(&config.path)?,
            config.path.clone(),
            config.max_pending,
        )?;
        dataset.label_distance = config.label_distance;
        Ok(dataset)
    }
}

impl<W: Write> Dataset<W> {
    /// The header is written with the first frame, whose feature set it names.
    pub fn new(writer: W, name: String, max_pending: usize) -> Result<Self, NodeError> {
        Ok(Dataset {
            out: LabelledCsv::new(writer, name, max_pending, ["noise", "drone", "human"]),
            label_distance: 0.6,
            header: None,
        })
    }

    /// The `features` input (the SDK's [`CsvDataset::push_items`]).
    pub fn push_features(&mut self, m: ClusterFeatures) -> Result<(), NodeError> {
        self.push_items(m)
    }

    fn write_header(&mut self, set: FeatureSet) -> Result<(), NodeError> {
        self.out.line(csv::header_of(set))?;
        self.header = Some(set);
        Ok(())
    }
}

impl<W: Write> CsvDataset<ClusterFeatures, W> for Dataset<W> {
    const ITEMS_PORT: &'static str = "features";

    fn csv(&self) -> &LabelledCsv<ClusterFeatures, W> {
        &self.out
    }
    fn csv_mut(&mut self) -> &mut LabelledCsv<ClusterFeatures, W> {
        &mut self.out
    }
    /// A stream without frames still gets a header: the paper's set.
    fn before_finish(&mut self) -> Result<(), NodeError> {
        if self.header.is_none() {
            self.write_header(FeatureSet::Paper)?;
        }
        Ok(())
    }

    fn write_frame(&mut self, frame: ClusterFrame<ClusterFeatures>) -> Result<(), NodeError> {
        let ClusterFrame {
            items: features,
            clusters,
            truth,
        } = frame;
        let seq = clusters.header.seq;
        match self.header {
            None => self.write_header(features.feature_set)?,
            Some(set) if set != features.feature_set => {
                return Err(NodeError::new(format!(
                    "seq {seq}: features of the `{}` set, but {} holds the `{}` set (one file, one set)",
                    features.feature_set.name(),
                    self.out.name(),
                    set.name()
                )));
            }
            Some(_) => {}
        }
        // Objects without point labels (a Kinect's skeleton): a point is the nearest
        // object's within label_distance in x-y.
        let by_distance;
        let point_labels = if truth.point_labels.is_empty() && !clusters.points.is_empty() {
            by_distance = nearest_object_labels(&clusters, &truth, self.label_distance);
            &by_distance
        } else {
            &truth.point_labels
        };
        // (Labels are checked first: a cloud of mismatched labels is named as such.)
        check_aligned(seq, &clusters, point_labels.len(), "denoise/truth")?;
        let majority = majorities(&clusters, point_labels);
        for feature in &features.clusters {
            let m = majority_of(&majority, seq, "features", feature.cluster_id)?;
            self.out.row(class_label(&truth, m.object_id), |label| {
                csv::line(&Row {
                    scenario: &truth.scenario,
                    seq,
                    stamp_ns: features.header.stamp_ns,
                    cluster_id: feature.cluster_id,
                    object_id: m.object_id,
                    label,
                    purity: m.purity(),
                    values: &feature.values,
                })
            })?;
        }
        self.out.tally.frames += 1;
        Ok(())
    }
}

/// Per point: the id of the nearest truth object within `max` (x-y), else −1.
fn nearest_object_labels(clusters: &ClusteredCloud, truth: &GroundTruth, max: f32) -> Vec<i32> {
    clusters
        .points
        .iter()
        .map(|p| {
            truth
                .objects
                .iter()
                .map(|o| {
                    (
                        (o.position[0] - p.x).hypot(o.position[1] - p.y),
                        o.id as i32,
                    )
                })
                .filter(|(d, _)| *d <= max)
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .map_or(NOISE, |(_, id)| id)
        })
        .collect()
}
