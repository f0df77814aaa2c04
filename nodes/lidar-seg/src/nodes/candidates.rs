use crate::candidates::{CANDIDATE_DOCS, CandidateParams, GroundModel, Tally, select};
use crate::points::Finite;
use runtime_sdk::join::SeqPair;
use runtime_sdk::prelude::*;

/// `person-candidates`: the clusters that could be people, judged against the ground
/// under each (module `candidates`); the rest relabelled −1.
pub struct PersonCandidates {
    params: CandidateParams,
    join: SeqPair<ClusteredCloud, ClusteredCloud>,
    tally: Tally,
}

impl Node for PersonCandidates {
    node_spec!(config: CandidateParams, kind: "person-candidates",
        description: "clusters whose height above the local ground, footprint, aspect and point count could be a person (too-wide ones split at their heads); the rest relabelled -1",
        inputs: [Port::of::<ClusteredCloud>("clusters"), Port::of::<ClusteredCloud>("ground")],
        outputs: [Port::of::<ClusteredCloud>("clusters")],
        docs: CANDIDATE_DOCS, validate: validate);
    fn new(params: CandidateParams) -> Result<Self, NodeError> {
        Ok(PersonCandidates {
            join: SeqPair::new(params.max_pending),
            params,
            tally: Tally::default(),
        })
    }
    fn on_input(&mut self, input: Input<'_>, out: &mut Output<'_>) -> Result<(), NodeError> {
        let pair = match input.port {
            "clusters" => self.join.push_a(input.decode()?),
            "ground" => self.join.push_b(input.decode()?),
            other => {
                return Err(NodeError::new(format!(
                    "{} has no input `{other}`",
                    Self::KIND
                )));
            }
        };
        let Some((clusters, ground)) = pair else {
            return Ok(());
        };
        let judged = candidates(&clusters, &ground, &self.params, &mut self.tally)?;
        out.send("clusters", &judged)
    }
    fn finish(&mut self, _out: &mut Output<'_>) -> Result<(), NodeError> {
        let (waiting_clusters, waiting_ground) = self.join.pending();
        runtime_sdk::tracing::info!(
            "{}: {}; unmatched: {} evicted, {} clusters and {} ground messages still waiting",
            Self::KIND,
            self.tally.line(),
            self.join.evicted,
            waiting_clusters,
            waiting_ground
        );
        Ok(())
    }
}

/// `clusters` with only the candidates labelled. `ground` is `ground-ransac`'s `labels`
/// output: every point it saw, −1 for the ground it removed.
pub fn candidates(
    clusters: &ClusteredCloud,
    ground: &ClusteredCloud,
    params: &CandidateParams,
    tally: &mut Tally,
) -> Result<ClusteredCloud, NodeError> {
    for (name, m) in [("clusters", clusters), ("ground", ground)] {
        runtime_sdk::labels::check_labels(m, &format!("`{name}`"))?;
    }
    let ground_points: Vec<[f32; 3]> = ground
        .points
        .iter()
        .zip(&ground.labels)
        .filter(|(p, l)| **l < 0 && p.x.is_finite() && p.y.is_finite() && p.z.is_finite())
        .map(|(p, _)| [p.x, p.y, p.z])
        .collect();
    let model = GroundModel::new(&ground_points, params.ground_cell);
    let finite = Finite::of(&clusters.points);
    let finite_labels: Vec<i32> = finite.index.iter().map(|&i| clusters.labels[i]).collect();
    let (kept, n_clusters) = select(&finite.xyz, &finite_labels, &model, params, tally);
    Ok(ClusteredCloud {
        labels: finite.to_input(&kept, -1),
        n_clusters,
        ..clusters.clone()
    })
}
