//! Joining two message streams by `header.seq`, in any arrival order, with bounded
//! buffers: the building block of every node with two inputs of one frame. [`SeqPair`]
//! pairs two messages; [`Pending`] is one side's buffer for nodes that keep something
//! else than the message while they wait (denoise's point map, lidar-seg's kept flags).

use schemas::Message;
use std::collections::{BTreeMap, VecDeque};

/// Two inputs of the same seq, `A` and `B`; whichever comes first waits.
pub struct SeqPair<A, B> {
    max_pending: usize,
    a: BTreeMap<u64, A>,
    b: BTreeMap<u64, B>,
    /// Messages pushed out of a full buffer, or replaced by a later one of the same seq.
    pub evicted: u64,
    overflow: Overflow,
}

impl<A: Message, B: Message> SeqPair<A, B> {
    /// At most `max_pending` messages wait per input (at least 1).
    pub fn new(max_pending: usize) -> Self {
        SeqPair {
            max_pending: max_pending.max(1),
            a: BTreeMap::new(),
            b: BTreeMap::new(),
            evicted: 0,
            overflow: Overflow::default(),
        }
    }

    pub fn push_a(&mut self, m: A) -> Option<(A, B)> {
        let seq = m.header().seq;
        self.evicted += insert(&mut self.a, m) as u64;
        self.complete(seq)
    }

    pub fn push_b(&mut self, m: B) -> Option<(A, B)> {
        let seq = m.header().seq;
        self.evicted += insert(&mut self.b, m) as u64;
        self.complete(seq)
    }

    /// Messages still waiting for a partner: (a, b).
    pub fn pending(&self) -> (usize, usize) {
        (self.a.len(), self.b.len())
    }

    /// Messages still waiting for a partner, both inputs together.
    pub fn waiting(&self) -> usize {
        self.a.len() + self.b.len()
    }

    /// Takes frame `seq` out if both halves are here, then trims: in that order, so a
    /// message that completes its frame is never the one evicted.
    fn complete(&mut self, seq: u64) -> Option<(A, B)> {
        let pair = match (self.a.contains_key(&seq), self.b.contains_key(&seq)) {
            (true, true) => self.a.remove(&seq).zip(self.b.remove(&seq)),
            _ => None,
        };
        let dropped = trim(&mut self.a, self.max_pending) + trim(&mut self.b, self.max_pending);
        self.evicted += dropped;
        self.overflow.note(dropped, self.max_pending);
        pair
    }

    /// Whether a full buffer has dropped a message (and the warning was logged).
    pub fn overflowed(&self) -> bool {
        self.overflow.warned
    }
}

/// Warns once when a full buffer drops a message unpaired. The frame is then missing
/// from the node's output (a dataset's rows, an evaluator's frames); without the warning
/// that loss shows only as a count in the end-of-run summary, which a run that "worked"
/// hides. The usual cause: a file source (a truth file, a recording) at `--speed max`
/// runs a whole recording ahead of the stages its partner passes through.
#[derive(Clone, Debug, Default)]
pub(crate) struct Overflow {
    pub(crate) warned: bool,
}

impl Overflow {
    pub(crate) fn note(&mut self, dropped: u64, max_pending: usize) {
        if dropped == 0 || self.warned {
            return;
        }
        self.warned = true;
        tracing::warn!(
            "a join buffer is full (max_pending {max_pending}): the oldest waiting message \
             was dropped before its partner came, so its frame is missing from this node's \
             output (later drops are only counted, in the summary). A file source at \
             --speed max can run a whole recording ahead of the pipeline: raise \
             config.max_pending above the recording's frames"
        );
    }
}

/// Buffers `m` under its seq; true if it replaced an earlier message of that seq.
pub(crate) fn insert<T: Message>(map: &mut BTreeMap<u64, T>, m: T) -> bool {
    map.insert(m.header().seq, m).is_some()
}

/// Evicts the lowest seqs (the oldest frames) beyond `max`; returns how many.
pub(crate) fn trim<T>(map: &mut BTreeMap<u64, T>, max: usize) -> u64 {
    let mut evicted = 0;
    while map.len() > max {
        map.pop_first();
        evicted += 1;
    }
    evicted
}

/// A small FIFO keyed by frame seq, bounded: when full, the oldest arrival goes.
#[derive(Clone, Debug)]
pub struct Pending<T> {
    capacity: usize,
    /// Oldest first. Linear search is fine: partners normally arrive within a frame or
    /// two, so the wanted seq sits near the back and the queue stays short.
    items: VecDeque<(u64, T)>,
    evicted: u64,
    overflow: Overflow,
    /// Whether drops are lost frames yet (see [`Pending::with_optional_partner`]).
    partner_seen: bool,
}

impl<T> Pending<T> {
    /// `capacity` 0 is treated as 1. The first entry dropped from the full buffer is
    /// warned about: its partner will find nothing to join.
    pub fn new(capacity: usize) -> Self {
        Pending {
            capacity: capacity.max(1),
            items: VecDeque::new(),
            evicted: 0,
            overflow: Overflow::default(),
            partner_seen: true,
        }
    }

    /// For the side whose partner input is optional (denoise's and lidar-seg's clouds
    /// wait for a truth that an unwired `truth` never sends): drops are only warned about
    /// once [`Self::partner_seen`] says the partner stream exists.
    pub fn with_optional_partner(capacity: usize) -> Self {
        Pending {
            partner_seen: false,
            ..Pending::new(capacity)
        }
    }

    /// The partner stream has sent something: drops matter from now on, and any that
    /// came before are warned about now.
    pub fn partner_seen(&mut self) {
        if !self.partner_seen {
            self.partner_seen = true;
            self.overflow.note(self.evicted, self.capacity);
        }
    }

    /// Add an entry; a previous entry of the same seq is replaced (a restarted source
    /// re-sends seqs, and the newer message is the one its partner belongs to).
    pub fn insert(&mut self, seq: u64, item: T) {
        self.take(seq);
        self.items.push_back((seq, item));
        while self.items.len() > self.capacity {
            self.items.pop_front();
            self.evicted += 1;
            if self.partner_seen {
                self.overflow.note(1, self.capacity);
            }
        }
    }

    pub fn take(&mut self, seq: u64) -> Option<T> {
        let at = self.items.iter().rposition(|(s, _)| *s == seq)?;
        self.items.remove(at).map(|(_, item)| item)
    }

    pub fn contains(&self, seq: u64) -> bool {
        self.items.iter().rev().any(|(s, _)| *s == seq)
    }

    pub fn len(&self) -> usize {
        self.items.len()
    }

    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Entries dropped because the buffer was full.
    pub fn evicted(&self) -> u64 {
        self.evicted
    }

    /// Whether the full buffer has dropped an entry (and the warning was logged).
    pub fn overflowed(&self) -> bool {
        self.overflow.warned
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use schemas::{ClusteredCloud, GroundTruth, Header};

    fn clusters(seq: u64) -> ClusteredCloud {
        ClusteredCloud {
            header: Header {
                seq,
                ..Header::default()
            },
            ..ClusteredCloud::default()
        }
    }
    fn truth(seq: u64, scenario: &str) -> GroundTruth {
        GroundTruth {
            header: Header {
                seq,
                ..Header::default()
            },
            scenario: scenario.into(),
            ..GroundTruth::default()
        }
    }

    #[test]
    fn pairs_in_any_order_and_evicts_the_oldest() {
        let mut join = SeqPair::<ClusteredCloud, GroundTruth>::new(2);
        assert!(join.push_a(clusters(1)).is_none());
        let (c, t) = join.push_b(truth(1, "x")).unwrap();
        assert_eq!((c.header.seq, t.header.seq), (1, 1));
        assert!(join.push_b(truth(3, "x")).is_none());
        assert_eq!(join.push_a(clusters(3)).unwrap().1.header.seq, 3);
        // Three unpaired a's in a buffer of two: seq 4 goes.
        for s in 4..7 {
            assert!(join.push_a(clusters(s)).is_none());
        }
        assert_eq!((join.pending(), join.evicted), ((2, 0), 1));
        assert!(join.push_b(truth(4, "x")).is_none());
        assert!(join.push_b(truth(6, "x")).is_some());
        // A second b of a waiting seq replaces the first (counted).
        assert!(join.push_b(truth(9, "old")).is_none());
        assert!(join.push_b(truth(9, "new")).is_none());
        assert_eq!(join.push_a(clusters(9)).unwrap().1.scenario, "new");
    }

    #[test]
    fn a_replaced_message_is_no_overflow() {
        // A restarted source re-sends its seqs: counted, but nothing was lost.
        let mut j = SeqPair::<ClusteredCloud, GroundTruth>::new(2);
        assert!(j.push_b(truth(7, "first")).is_none());
        assert!(j.push_b(truth(7, "second")).is_none());
        assert_eq!((j.evicted, j.overflowed()), (1, false));
    }

    #[test]
    fn pairs_in_either_order() {
        let mut j = SeqPair::<ClusteredCloud, GroundTruth>::new(10);
        assert!(j.push_a(clusters(1)).is_none());
        assert!(j.push_b(truth(2, "b2")).is_none());
        let (c, t) = j.push_b(truth(1, "b1")).unwrap();
        assert_eq!((c.header.seq, t.scenario.as_str()), (1, "b1"));
        let (c, t) = j.push_a(clusters(2)).unwrap();
        assert_eq!((c.header.seq, t.scenario.as_str()), (2, "b2"));
        assert_eq!((j.pending(), j.evicted), ((0, 0), 0));
    }

    #[test]
    fn bounded_buffer_evicts_the_oldest_and_counts_replacements() {
        let mut j = SeqPair::<ClusteredCloud, GroundTruth>::new(2);
        for seq in 0..2 {
            assert!(j.push_b(truth(seq, "")).is_none());
        }
        assert!(!j.overflowed(), "a full buffer has dropped nothing yet");
        for seq in 2..4 {
            assert!(j.push_b(truth(seq, "")).is_none());
        }
        // 0 and 1 were pushed out: their partners now wait in vain.
        assert_eq!(j.evicted, 2);
        assert!(j.overflowed(), "the first drop is warned about");
        assert!(j.push_a(clusters(0)).is_none());
        assert_eq!(j.push_a(clusters(3)).map(|(c, _)| c.header.seq), Some(3));
        // Same seq again: the first one is replaced and counted.
        assert!(j.push_b(truth(7, "first")).is_none());
        assert!(j.push_b(truth(7, "second")).is_none());
        assert_eq!(j.evicted, 3);
        let (_, t) = j.push_a(clusters(7)).unwrap();
        assert_eq!(t.scenario, "second");
        assert_eq!(j.pending(), (1, 1), "clusters 0 and truth 2 still wait");
    }

    #[test]
    fn pending_is_a_bounded_fifo_by_seq() {
        let mut p = Pending::new(2);
        p.insert(1, "a");
        p.insert(2, "b");
        assert!(!p.overflowed());
        p.insert(3, "c");
        assert_eq!((p.len(), p.evicted(), p.overflowed()), (2, 1, true));
        assert!(!p.contains(1) && p.contains(2));
        p.insert(2, "b again");
        p.insert(4, "d");
        assert_eq!(p.evicted(), 2, "3 was the oldest once 2 was re-inserted");
        assert_eq!(p.take(2), Some("b again"));
        assert_eq!(p.take(2), None);
        assert_eq!(p.take(4), Some("d"));
        assert!(p.is_empty());
        let mut zero = Pending::new(0);
        zero.insert(1, ());
        zero.insert(2, ());
        assert_eq!((zero.len(), zero.evicted()), (1, 1), "capacity 0 holds one");
    }

    #[test]
    fn drops_before_an_optional_partner_shows_up_are_warned_about_when_it_does() {
        let mut p = Pending::with_optional_partner(1);
        p.insert(1, ());
        p.insert(2, ());
        assert_eq!(
            (p.evicted(), p.overflowed()),
            (1, false),
            "no truth wired: nothing lost"
        );
        p.partner_seen();
        assert!(p.overflowed(), "the partner came: seq 1 found nothing");
        let mut quiet = Pending::with_optional_partner(1);
        quiet.insert(1, ());
        quiet.partner_seen();
        assert!(!quiet.overflowed(), "nothing was dropped");
        quiet.insert(2, ());
        assert!(quiet.overflowed(), "dropped while the partner flows");
    }
}
