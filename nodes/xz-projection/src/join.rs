//! Joins the dataset sink's three inputs by `header.seq`, in any arrival order, with
//! bounded buffers (the approach of `feature-dataset`).

use runtime_sdk::schemas::{ClusterVectors, ClusteredCloud, GroundTruth, Message};
use std::collections::BTreeMap;

/// The three messages of one seq.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    pub vectors: ClusterVectors,
    pub clusters: ClusteredCloud,
    pub truth: GroundTruth,
}

pub struct Join {
    max_pending: usize,
    vectors: BTreeMap<u64, ClusterVectors>,
    clusters: BTreeMap<u64, ClusteredCloud>,
    truths: BTreeMap<u64, GroundTruth>,
    /// Messages pushed out of a full buffer, or replaced by a later one of the same seq.
    pub evicted: u64,
}

impl Join {
    /// At most `max_pending` messages wait per input (at least 1).
    pub fn new(max_pending: usize) -> Join {
        Join { max_pending: max_pending.max(1), vectors: BTreeMap::new(), clusters: BTreeMap::new(), truths: BTreeMap::new(), evicted: 0 }
    }

    pub fn push_vectors(&mut self, m: ClusterVectors) -> Option<Frame> {
        let seq = m.header.seq;
        self.evicted += insert(&mut self.vectors, m) as u64;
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
        self.vectors.len() + self.clusters.len() + self.truths.len()
    }

    /// Takes frame `seq` out if it is whole, then trims the buffers. In that order, so a
    /// message that completes its frame is never the one evicted.
    fn complete(&mut self, seq: u64) -> Option<Frame> {
        let frame = match (self.vectors.contains_key(&seq), self.clusters.contains_key(&seq), self.truths.contains_key(&seq)) {
            (true, true, true) => match (self.vectors.remove(&seq), self.clusters.remove(&seq), self.truths.remove(&seq)) {
                (Some(vectors), Some(clusters), Some(truth)) => Some(Frame { vectors, clusters, truth }),
                _ => None,
            },
            _ => None,
        };
        let max = self.max_pending;
        self.evicted += trim(&mut self.vectors, max) + trim(&mut self.clusters, max) + trim(&mut self.truths, max);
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
