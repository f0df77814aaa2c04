//! Joins the dataset sink's three inputs by `header.seq`, in any arrival order, with
//! bounded buffers.

use runtime_sdk::schemas::{ClusterFeatures, ClusteredCloud, GroundTruth, Message};
use std::collections::BTreeMap;

/// The three messages of one seq.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub features: ClusterFeatures,
    pub clusters: ClusteredCloud,
    pub truth: GroundTruth,
}

pub struct Join {
    max_pending: usize,
    features: BTreeMap<u64, ClusterFeatures>,
    clusters: BTreeMap<u64, ClusteredCloud>,
    truths: BTreeMap<u64, GroundTruth>,
    /// Messages pushed out of a full buffer, or replaced by a later one of the same seq.
    pub evicted: u64,
}

impl Join {
    /// At most `max_pending` messages wait per input (at least 1).
    pub fn new(max_pending: usize) -> Join {
        Join {
            max_pending: max_pending.max(1),
            features: BTreeMap::new(),
            clusters: BTreeMap::new(),
            truths: BTreeMap::new(),
            evicted: 0,
        }
    }

    pub fn push_features(&mut self, m: ClusterFeatures) -> Option<Frame> {
        let seq = m.header.seq;
        self.evicted += insert(&mut self.features, m) as u64;
        self.complete(seq)
    }

    pub fn push_clusters(&mut self, m: ClusteredCloud) -> Option<Frame> {
        let seq = m.header.seq;
        self.evicted += insert(&mut self.clusters, m) as u64;
        self.complete(seq)
    }

    pub fn push_truth(&mut self, m: GroundTruth) -> Option<Frame> {
        let seq = m.header.seq;
        self.evicted += insert(&mut self.truths, m) as u64;
        self.complete(seq)
    }

    /// Messages still waiting for a partner.
    pub fn pending(&self) -> usize {
        self.features.len() + self.clusters.len() + self.truths.len()
    }

    /// Takes frame `seq` out if it is whole, then trims the buffers. In that order, so a
    /// message that completes its frame is never the one evicted.
    fn complete(&mut self, seq: u64) -> Option<Frame> {
        let whole = self.features.contains_key(&seq) && self.clusters.contains_key(&seq) && self.truths.contains_key(&seq);
        let frame = if whole {
            match (self.features.remove(&seq), self.clusters.remove(&seq), self.truths.remove(&seq)) {
                (Some(features), Some(clusters), Some(truth)) => Some(Frame { features, clusters, truth }),
                _ => None,
            }
        } else {
            None
        };
        let max = self.max_pending;
        self.evicted += trim(&mut self.features, max) + trim(&mut self.clusters, max) + trim(&mut self.truths, max);
        frame
    }
}

/// Buffers `m` under its seq; true if it replaced an earlier message of that seq.
fn insert<T: Message>(map: &mut BTreeMap<u64, T>, m: T) -> bool {
    map.insert(m.header().seq, m).is_some()
}

/// Evicts the lowest seqs (the oldest frames) beyond `max`; returns how many.
fn trim<T>(map: &mut BTreeMap<u64, T>, max: usize) -> u64 {
    let mut evicted = 0;
    while map.len() > max {
        map.pop_first();
        evicted += 1;
    }
    evicted
}
