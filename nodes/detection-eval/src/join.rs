//! Pairs two streams by `header.seq`, in either arrival order, with a bounded buffer.

use std::collections::BTreeMap;

/// Waiting messages of both inputs. Whichever message of a seq comes first waits for its
/// partner; each side keeps at most `max_pending`, evicting its lowest seq (the oldest
/// frame) first.
pub struct Join<A, B> {
    max_pending: usize,
    left: BTreeMap<u64, A>,
    right: BTreeMap<u64, B>,
    /// Messages pushed out of a full buffer, or replaced by a later one of the same seq.
    pub evicted: u64,
}

impl<A, B> Join<A, B> {
    pub fn new(max_pending: usize) -> Self {
        Join {
            max_pending: max_pending.max(1),
            left: BTreeMap::new(),
            right: BTreeMap::new(),
            evicted: 0,
        }
    }

    /// The pair, if `b` of this seq was waiting; else `a` waits.
    pub fn push_left(&mut self, seq: u64, a: A) -> Option<(A, B)> {
        match self.right.remove(&seq) {
            Some(b) => Some((a, b)),
            None => {
                self.evicted += keep(&mut self.left, seq, a, self.max_pending);
                None
            }
        }
    }

    pub fn push_right(&mut self, seq: u64, b: B) -> Option<(A, B)> {
        match self.left.remove(&seq) {
            Some(a) => Some((a, b)),
            None => {
                self.evicted += keep(&mut self.right, seq, b, self.max_pending);
                None
            }
        }
    }

    /// Messages still waiting for their partner.
    pub fn pending(&self) -> usize {
        self.left.len() + self.right.len()
    }
}

/// Buffers `msg`; returns how many messages were dropped for it.
fn keep<T>(map: &mut BTreeMap<u64, T>, seq: u64, msg: T, max: usize) -> u64 {
    let mut dropped = map.insert(seq, msg).is_some() as u64;
    while map.len() > max {
        map.pop_first();
        dropped += 1;
    }
    dropped
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pairs_in_either_order() {
        let mut j: Join<&str, i32> = Join::new(10);
        assert_eq!(j.push_left(1, "a1"), None);
        assert_eq!(j.push_right(2, 20), None);
        assert_eq!(j.push_right(1, 10), Some(("a1", 10)));
        assert_eq!(j.push_left(2, "a2"), Some(("a2", 20)));
        assert_eq!((j.pending(), j.evicted), (0, 0));
    }

    #[test]
    fn bounded_buffer_evicts_the_oldest_and_counts_replacements() {
        let mut j: Join<u64, u64> = Join::new(2);
        for seq in 0..4 {
            j.push_left(seq, seq);
        }
        // 0 and 1 were pushed out: their partners now wait in vain.
        assert_eq!(j.evicted, 2);
        assert_eq!(j.push_right(0, 0), None);
        assert_eq!(j.push_right(3, 30), Some((3, 30)));
        // Same seq again on the left: the first one is replaced and counted.
        j.push_left(7, 1);
        j.push_left(7, 2);
        assert_eq!(j.evicted, 3);
        assert_eq!(j.push_right(7, 70), Some((2, 70)));
        assert_eq!(j.pending(), 2, "left 2 and right 0 still wait");
    }
}
