//! Joining each cloud with its `GroundTruth` by `header.seq` (either may arrive first)
//! and rewriting the truth for the points a node kept. Same approach as `denoise`'s
//! `align` (and the same `runtime_sdk::join::Pending` buffers), reduced to what subset
//! filters need: no point is merged here.

use runtime_sdk::join::Pending;
use runtime_sdk::schemas::GroundTruth;

/// The truth of the kept points: `point_labels` of the input points with `kept` true,
/// in order; header, scenario and objects copied. Errors when the truth does not
/// describe the cloud (`kept` has one flag per input point).
pub fn align(kept: &[bool], truth: &GroundTruth) -> Result<GroundTruth, String> {
    if truth.point_labels.len() != kept.len() {
        return Err(format!(
            "truth for seq {} has {} point_labels but its cloud has {} points",
            truth.header.seq,
            truth.point_labels.len(),
            kept.len()
        ));
    }
    let point_labels = truth
        .point_labels
        .iter()
        .zip(kept)
        .filter(|(_, k)| **k)
        .map(|(l, _)| *l)
        .collect();
    Ok(GroundTruth {
        point_labels,
        ..truth.clone()
    })
}

pub struct TruthJoin {
    /// Per waiting cloud: which of its input points the node kept.
    clouds: Pending<Vec<bool>>,
    truths: Pending<GroundTruth>,
    max_pending: usize,
    /// No truth at all: the input is not wired, and waiting clouds mean nothing.
    truth_seen: bool,
}

impl TruthJoin {
    pub fn new(max_pending: usize) -> Self {
        TruthJoin {
            clouds: Pending::with_optional_partner(max_pending),
            truths: Pending::new(max_pending),
            max_pending,
            truth_seen: false,
        }
    }

    /// A cloud was processed; its aligned truth if that truth came already.
    pub fn on_cloud(&mut self, seq: u64, kept: Vec<bool>) -> Result<Option<GroundTruth>, String> {
        self.clouds.insert(seq, kept);
        self.join(seq)
    }

    /// A truth arrived; aligned if its cloud came already.
    pub fn on_truth(&mut self, truth: GroundTruth) -> Result<Option<GroundTruth>, String> {
        let seq = truth.header.seq;
        self.truth_seen = true;
        self.clouds.partner_seen();
        self.truths.insert(seq, truth);
        self.join(seq)
    }

    /// Both partners are forgotten once joined, also when they do not match (an error).
    fn join(&mut self, seq: u64) -> Result<Option<GroundTruth>, String> {
        if !(self.clouds.contains(seq) && self.truths.contains(seq)) {
            return Ok(None);
        }
        let (Some(kept), Some(truth)) = (self.clouds.take(seq), self.truths.take(seq)) else {
            return Ok(None);
        };
        align(&kept, &truth).map(Some)
    }

    /// For the finish summary.
    pub fn unmatched(&self) -> String {
        if !self.truth_seen {
            return "no truth came (input `truth` not wired?)".into();
        }
        format!(
            "unmatched: {} clouds and {} truths evicted (max_pending {}), {} clouds and {} truths still waiting",
            self.clouds.evicted(),
            self.truths.evicted(),
            self.max_pending,
            self.clouds.len(),
            self.truths.len()
        )
    }
}
