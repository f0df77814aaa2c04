//! Thin adapters from the [`Stage`](crate::stage::Stage)s to the node ABI. All four
//! kinds share the wiring: input `cloud` (+ optional `truth`), outputs sent as the cloud
//! arrives, the aligned truth once both halves of a seq are in.

mod background;
mod candidates;
mod euclidean;
mod ground;
mod region;

pub use background::BackgroundSubtract;
pub use candidates::{PersonCandidates, candidates};
pub use euclidean::EuclideanCluster;
pub use ground::GroundRansac;
pub use region::RegionGrowing;

/// The `Node` impl every stage node shares (ports, docs, validation, the runner); each
/// adapter names its kind, config and outputs (the keys of [`node_spec!`]) and says how
/// its stage is built.
macro_rules! stage_node {
    (
        $(#[$meta:meta])*
        $name:ident($stage:ty), config: $config:ty, kind: $kind:expr, description: $description:expr,
        outputs: $outputs:expr, docs: $docs:expr,
        build: |$c:ident| $build:expr
    ) => {
        $(#[$meta])*
        pub struct $name(super::Runner<$stage>);

        impl Node for $name {
            runtime_sdk::node_spec!(config: $config, kind: $kind, description: $description,
                inputs: super::inputs(), outputs: $outputs, docs: $docs, validate: validate);
            fn new($c: $config) -> Result<Self, NodeError> {
                let max_pending = $c.max_pending;
                let stage = $build;
                Ok($name(super::Runner::new(Self::KIND, stage, max_pending)))
            }
            fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
                self.0.on_input(input, out)
            }
            fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
                self.0.finish();
                Ok(())
            }
        }
    };
}
use stage_node;

use crate::join::TruthJoin;
use crate::stage::{Processed, Stage};
use runtime_sdk::prelude::*;

fn filter_outputs() -> Vec<Port> {
    vec![
        Port::of::<PointCloud>("cloud"),
        Port::of::<ClusteredCloud>("labels"),
        Port::of::<GroundTruth>("truth"),
    ]
}

fn cluster_outputs() -> Vec<Port> {
    vec![
        Port::of::<ClusteredCloud>("clusters"),
        Port::of::<GroundTruth>("truth"),
    ]
}

fn inputs() -> Vec<Port> {
    vec![
        Port::of::<PointCloud>("cloud"),
        Port::of::<GroundTruth>("truth").optional(),
    ]
}

struct Runner<S> {
    kind: &'static str,
    stage: S,
    join: TruthJoin,
}

impl<S: Stage> Runner<S> {
    fn new(kind: &'static str, stage: S, max_pending: usize) -> Self {
        Runner {
            kind,
            stage,
            join: TruthJoin::new(max_pending),
        }
    }

    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let aligned = match input.port {
            "truth" => self.join.on_truth(input.decode()?),
            "cloud" => {
                let cloud: PointCloud = input.decode()?;
                let seq = cloud.header.seq;
                let processed = self.stage.process(cloud)?;
                let kept = processed.kept();
                match processed {
                    Processed::Filtered { cloud, labels } => {
                        out.send("cloud", &cloud)?;
                        out.send("labels", &labels)?;
                    }
                    Processed::Clustered(clusters) => out.send("clusters", &clusters)?,
                }
                self.join.on_cloud(seq, kept)
            }
            other => {
                return Err(NodeError::new(format!(
                    "{} has no input `{other}`",
                    self.kind
                )));
            }
        };
        match aligned.map_err(NodeError::new)? {
            Some(truth) => out.send("truth", &truth),
            None => Ok(()),
        }
    }

    fn finish(&self) {
        runtime_sdk::tracing::info!("{}; {}", self.stage.summary(), self.join.unmatched());
    }
}
