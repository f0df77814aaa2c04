//! What `feature-dataset` does, as a library: join features, clusters and truth by seq,
//! label each cluster by its majority truth object, write CSV rows, keep the tally.

use crate::config::FeatureDatasetConfig;
use crate::csv::{self, Row};
use crate::labels::{NOISE, class_label, majorities};
use runtime_sdk::NodeError;
use runtime_sdk::schemas::{ClusterFeatures, ClusteredCloud, FeatureSet, GroundTruth};
use runtime_sdk::truth::{ClusterFrame, ClusterJoin, LabelTally};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

pub struct Dataset<W: Write> {
    writer: W,
    /// How errors and the summary name the output (the path as configured).
    name: String,
    join: ClusterJoin<ClusterFeatures>,
    label_distance: f32,
    /// The feature set of the header once written: the first frame's (the paper's if
    /// the stream ends without one). A later frame of another set is an error, not a
    /// file whose columns lie.
    header: Option<FeatureSet>,
    pub tally: LabelTally,
}

impl Dataset<BufWriter<File>> {
    /// Creates the file (and its parent directories) and writes the header.
    pub fn create(config: &FeatureDatasetConfig) -> Result<Self, NodeError> {
        config.check()?;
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
        let mut dataset = Dataset::new(
            BufWriter::new(file),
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
            writer,
            name,
            join: ClusterJoin::new(max_pending),
            label_distance: 0.6,
            header: None,
            tally: LabelTally::default(),
        })
    }

    pub fn push_features(&mut self, m: ClusterFeatures) -> Result<(), NodeError> {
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
        if self.header.is_none() {
            self.write_header(FeatureSet::Paper)?;
        }
        self.writer.flush().map_err(|e| self.io_error(e))?;
        Ok(self.summary())
    }

    pub fn summary(&self) -> String {
        self.tally.summary(
            &self.name,
            ["noise", "drone", "human"],
            self.join.evicted,
            self.join.pending(),
        )
    }

    fn io_error(&self, e: std::io::Error) -> NodeError {
        NodeError::new(format!("cannot write {}: {e}", self.name))
    }

    fn write_header(&mut self, set: FeatureSet) -> Result<(), NodeError> {
        writeln!(self.writer, "{}", csv::header_of(set)).map_err(|e| self.io_error(e))?;
        self.header = Some(set);
        Ok(())
    }

    fn write_frame(
        &mut self,
        frame: Option<ClusterFrame<ClusterFeatures>>,
    ) -> Result<(), NodeError> {
        let Some(ClusterFrame {
            items: features,
            clusters,
            truth,
        }) = frame
        else {
            return Ok(());
        };
        let seq = clusters.header.seq;
        match self.header {
            None => self.write_header(features.feature_set)?,
            Some(set) if set != features.feature_set => {
                return Err(NodeError::new(format!(
                    "seq {seq}: features of the `{}` set, but {} holds the `{}` set (one file, one set)",
                    features.feature_set.name(),
                    self.name,
                    set.name()
                )));
            }
            Some(_) => {}
        }
        let (n_points, n_labels) = (clusters.points.len(), clusters.labels.len());
        if n_labels != n_points {
            return Err(NodeError::new(format!(
                "seq {seq}: clusters message has {n_labels} labels for {n_points} points"
            )));
        }
        // Objects without point labels (a Kinect's skeleton): a point is the nearest
        // object's within label_distance in x-y.
        let by_distance;
        let point_labels = if truth.point_labels.is_empty() && n_points > 0 {
            by_distance = nearest_object_labels(&clusters, &truth, self.label_distance);
            &by_distance
        } else {
            &truth.point_labels
        };
        let n_truth = point_labels.len();
        if n_truth != n_points {
            return Err(NodeError::new(format!(
                "seq {seq}: clusters have {n_points} points but truth has {n_truth} point_labels \
                 (wire the truth aligned to the clustered cloud, e.g. denoise/truth)"
            )));
        }
        let majority = majorities(&clusters, point_labels);
        for feature in &features.clusters {
            let Some(m) = majority.get(&feature.cluster_id) else {
                return Err(NodeError::new(format!(
                    "seq {seq}: features name cluster {} which has no finite point in the clusters message",
                    feature.cluster_id
                )));
            };
            let label = class_label(&truth, m.object_id).unwrap_or_else(|| {
                self.tally.unclassed += 1;
                NOISE
            });
            let row = Row {
                scenario: &truth.scenario,
                seq,
                stamp_ns: features.header.stamp_ns,
                cluster_id: feature.cluster_id,
                object_id: m.object_id,
                label,
                purity: m.purity(),
                values: &feature.values,
            };
            writeln!(self.writer, "{}", csv::line(&row)).map_err(|e| self.io_error(e))?;
            self.tally.row(label);
        }
        self.tally.frames += 1;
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
