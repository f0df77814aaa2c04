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

/// A dataset sink's writer around its [`LabelledCsv`]: the implementor writes the rows of
/// each whole frame; feeding the join, the tally and the end of stream are the same for
/// every dataset node, so they are provided here.
pub trait CsvDataset<T: Message, W: Write> {
    /// The input port of the per-cluster messages (`features`, `vectors`).
    const ITEMS_PORT: &'static str;

    fn csv(&self) -> &LabelledCsv<T, W>;
    fn csv_mut(&mut self) -> &mut LabelledCsv<T, W>;
    /// Writes the rows of one whole frame (and bumps the frame tally).
    fn write_frame(&mut self, frame: ClusterFrame<T>) -> Result<(), NodeError>;
    /// What end of stream writes before the flush (a header not yet written, say).
    fn before_finish(&mut self) -> Result<(), NodeError> {
        Ok(())
    }

    fn push_items(&mut self, m: T) -> Result<(), NodeError> {
        let frame = self.csv_mut().push_items(m);
        frame.map_or(Ok(()), |f| self.write_frame(f))
    }
    fn push_clusters(&mut self, m: ClusteredCloud) -> Result<(), NodeError> {
        let frame = self.csv_mut().push_clusters(m);
        frame.map_or(Ok(()), |f| self.write_frame(f))
    }
    fn push_truth(&mut self, m: schemas::GroundTruth) -> Result<(), NodeError> {
        let frame = self.csv_mut().push_truth(m);
        frame.map_or(Ok(()), |f| self.write_frame(f))
    }
    /// An input of the node's ports [`Self::ITEMS_PORT`], `clusters`, `truth`.
    fn push_input(&mut self, input: Input<'_>) -> Result<(), NodeError> {
        let frame = self.csv_mut().push_input(input, Self::ITEMS_PORT)?;
        frame.map_or(Ok(()), |f| self.write_frame(f))
    }

    fn tally<'a>(&'a self) -> &'a LabelTally
    where
        W: 'a,
    {
        &self.csv().tally
    }
    fn evicted(&self) -> u64 {
        self.csv().evicted()
    }
    fn pending(&self) -> usize {
        self.csv().pending()
    }
    fn writer(&self) -> &W {
        self.csv().writer()
    }
    fn summary(&self) -> String {
        self.csv().summary()
    }

    /// End of stream (or Ctrl-C): flushes, and returns the summary to print.
    fn finish(&mut self) -> Result<String, NodeError> {
        self.before_finish()?;
        self.csv_mut().finish()
    }

    /// A dataset node's `finish`: flushes and prints the summary after the node kind.
    fn finish_and_print(&mut self, kind: &str) -> Result<(), NodeError> {
        let summary = self.finish()?;
        print!("{kind}: {summary}");
        Ok(())
    }
}

/// A dataset node: the struct `$name` holding a file-backed [`CsvDataset`] `$dataset`
/// (whose `create(&config)` makes the file), and its [`Node`](crate::Node) impl: inputs
/// [`CsvDataset::ITEMS_PORT`] (of `$items`), `clusters` and `truth`, no outputs; `finish`
/// prints the summary after the kind. `validate: check` names the config's check method,
/// as in [`node_spec!`](crate::node_spec).
#[macro_export]
macro_rules! dataset_node {
    (
        $name:ident($dataset:ty), items: $items:ty, config: $config:ty, kind: $kind:expr,
        description: $description:expr, docs: $docs:expr,
        validate: $check:ident
    ) => {
        pub struct $name {
            dataset: $dataset,
        }

        impl $crate::Node for $name {
            $crate::node_spec!(config: $config, kind: $kind, description: $description,
                inputs: [
                    $crate::Port::of::<$items>(
                        <$dataset as $crate::dataset::CsvDataset<
                            $items,
                            ::std::io::BufWriter<::std::fs::File>,
                        >>::ITEMS_PORT,
                    ),
                    $crate::Port::of::<$crate::schemas::ClusteredCloud>("clusters"),
                    $crate::Port::of::<$crate::schemas::GroundTruth>("truth"),
                ],
                docs: $docs, validate: $check);
            fn new(config: $config) -> ::std::result::Result<Self, $crate::NodeError> {
                Ok($name {
                    dataset: <$dataset>::create(&config)?,
                })
            }
            fn on_input(
                &mut self,
                input: $crate::Input<'_>,
                _out: &mut $crate::Output<'_>,
            ) -> ::std::result::Result<(), $crate::NodeError> {
                $crate::dataset::CsvDataset::push_input(&mut self.dataset, input)
            }
            fn finish(
                &mut self,
                _out: &mut $crate::Output<'_>,
            ) -> ::std::result::Result<(), $crate::NodeError> {
                $crate::dataset::CsvDataset::finish_and_print(&mut self.dataset, Self::KIND)
            }
        }
    };
}

#[cfg(test)]
mod tests;
