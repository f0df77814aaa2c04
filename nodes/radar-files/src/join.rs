//! Joining clouds with their truth by `header.seq`, releasing them in cloud order.
//!
//! The two arrive on separate inputs in any interleaving. A truth that comes first waits
//! for its cloud; a cloud waits for its truth, and clouds behind it wait too, so that
//! the recording keeps the order the clouds came in. A waiting cloud gives up (is
//! released without truth) when
//! - the truth of a later seq arrives: sources emit truth in seq order over a FIFO link,
//!   so its own truth is not coming (a frame recorded without truth);
//! - more than `max_pending` clouds wait: the oldest goes, so that a truth stream that
//!   never comes cannot grow memory without end;
//! - the stream ends ([`SeqJoin::drain`]).

use runtime_sdk::schemas::{GroundTruth, PointCloud};
use std::collections::VecDeque;

/// Why a cloud left without its truth.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoTruth {
    /// The truth of a later seq arrived first.
    LaterTruthArrived,
    /// More than `max_pending` clouds were waiting.
    Evicted,
    /// Still waiting at end of stream.
    EndOfStream,
}

/// A cloud ready to be written, with its truth or the reason it has none.
#[derive(Debug, PartialEq)]
pub struct Released {
    pub cloud: PointCloud,
    pub truth: Result<GroundTruth, NoTruth>,
}

#[derive(Debug)]
enum Slot {
    Waiting,
    Done(Result<GroundTruth, NoTruth>),
}

pub struct SeqJoin {
    /// Clouds in arrival order, each waiting or resolved.
    clouds: VecDeque<(PointCloud, Slot)>,
    /// Truth whose cloud has not come yet, in arrival order.
    truths: VecDeque<GroundTruth>,
    max_pending: usize,
    /// Truth messages pushed out of a full buffer (their cloud never came).
    pub truths_dropped: u64,
}

impl SeqJoin {
    pub fn new(max_pending: usize) -> SeqJoin {
        SeqJoin { clouds: VecDeque::new(), truths: VecDeque::new(), max_pending: max_pending.max(1), truths_dropped: 0 }
    }

    pub fn push_cloud(&mut self, cloud: PointCloud) -> Vec<Released> {
        let seq = cloud.header.seq;
        let slot = match self.truths.iter().position(|t| t.header.seq == seq).and_then(|i| self.truths.remove(i)) {
            Some(truth) => Slot::Done(Ok(truth)),
            None => Slot::Waiting,
        };
        self.clouds.push_back((cloud, slot));
        self.release()
    }

    pub fn push_truth(&mut self, truth: GroundTruth) -> Vec<Released> {
        let seq = truth.header.seq;
        for (cloud, slot) in self.clouds.iter_mut().filter(|(_, slot)| matches!(slot, Slot::Waiting)) {
            if cloud.header.seq < seq {
                *slot = Slot::Done(Err(NoTruth::LaterTruthArrived));
            }
        }
        let waiting = self.clouds.iter_mut().find(|(c, slot)| matches!(slot, Slot::Waiting) && c.header.seq == seq);
        match waiting {
            Some((_, slot)) => *slot = Slot::Done(Ok(truth)),
            None => {
                self.truths.push_back(truth);
                if self.truths.len() > self.max_pending {
                    self.truths.pop_front();
                    self.truths_dropped += 1;
                }
            }
        }
        self.release()
    }

    /// End of stream: every cloud still held, in order, and how many truths never found
    /// their cloud.
    pub fn drain(&mut self) -> (Vec<Released>, usize) {
        let truths_left = self.truths.len();
        self.truths.clear();
        let released = self
            .clouds
            .drain(..)
            .map(|(cloud, slot)| match slot {
                Slot::Waiting => Released { cloud, truth: Err(NoTruth::EndOfStream) },
                Slot::Done(truth) => Released { cloud, truth },
            })
            .collect();
        (released, truths_left)
    }

    pub fn pending_clouds(&self) -> usize {
        self.clouds.len()
    }

    /// Pops resolved clouds from the front, and the oldest waiting ones past the bound.
    fn release(&mut self) -> Vec<Released> {
        let mut out = Vec::new();
        while let Some((_, front)) = self.clouds.front() {
            let over = self.clouds.len() > self.max_pending;
            if matches!(front, Slot::Waiting) && !over {
                break;
            }
            let Some((cloud, slot)) = self.clouds.pop_front() else { break };
            let truth = match slot {
                Slot::Waiting => Err(NoTruth::Evicted),
                Slot::Done(truth) => truth,
            };
            out.push(Released { cloud, truth });
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use runtime_sdk::schemas::Header;

    fn cloud(seq: u64) -> PointCloud {
        PointCloud { header: Header { seq, ..Header::default() }, points: vec![] }
    }
    fn truth(seq: u64) -> GroundTruth {
        GroundTruth { header: Header { seq, ..Header::default() }, ..GroundTruth::default() }
    }
    /// (seq, matched?) of what was released.
    fn seqs(released: Vec<Released>) -> Vec<(u64, Result<(), NoTruth>)> {
        released
            .into_iter()
            .map(|r| {
                if let Ok(t) = &r.truth {
                    assert_eq!(t.header.seq, r.cloud.header.seq);
                }
                (r.cloud.header.seq, r.truth.map(|_| ()))
            })
            .collect()
    }

    #[test]
    fn truth_before_or_after_its_cloud_is_matched_and_cloud_order_kept() {
        let mut join = SeqJoin::new(10);
        assert_eq!(seqs(join.push_truth(truth(0))), vec![]);
        assert_eq!(seqs(join.push_cloud(cloud(0))), vec![(0, Ok(()))]);
        assert_eq!(seqs(join.push_cloud(cloud(1))), vec![]);
        assert_eq!(seqs(join.push_cloud(cloud(2))), vec![]);
        // Truth of 1 first releases 1; 2 still waits for its own.
        assert_eq!(seqs(join.push_truth(truth(1))), vec![(1, Ok(()))]);
        assert_eq!(seqs(join.push_truth(truth(2))), vec![(2, Ok(()))]);
        assert_eq!(join.drain(), (vec![], 0));
    }

    #[test]
    fn a_cloud_gives_up_when_a_later_truth_arrives_and_order_is_kept() {
        let mut join = SeqJoin::new(10);
        assert_eq!(seqs(join.push_cloud(cloud(5))), vec![]);
        assert_eq!(seqs(join.push_cloud(cloud(6))), vec![]);
        assert_eq!(seqs(join.push_truth(truth(6))), vec![(5, Err(NoTruth::LaterTruthArrived)), (6, Ok(()))]);
    }

    #[test]
    fn a_full_buffer_evicts_the_oldest_cloud_and_drain_returns_the_rest_in_order() {
        let mut join = SeqJoin::new(2);
        assert_eq!(seqs(join.push_cloud(cloud(0))), vec![]);
        assert_eq!(seqs(join.push_cloud(cloud(1))), vec![]);
        assert_eq!(seqs(join.push_cloud(cloud(2))), vec![(0, Err(NoTruth::Evicted))]);
        for seq in [20, 21, 22] {
            join.push_cloud(cloud(seq));
        }
        for seq in [10, 11, 12] {
            join.push_truth(truth(seq));
        }
        assert_eq!(join.truths_dropped, 1);
        let (released, truths_left) = join.drain();
        assert_eq!(seqs(released), vec![(21, Err(NoTruth::EndOfStream)), (22, Err(NoTruth::EndOfStream))]);
        assert_eq!(truths_left, 2);
    }
}
