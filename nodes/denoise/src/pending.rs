//! A small FIFO keyed by frame seq, bounded: when full, the oldest entry goes.

use std::collections::VecDeque;

#[derive(Clone, Debug)]
pub struct Pending<T> {
    capacity: usize,
    /// Oldest first. Linear search is fine: partners normally arrive within a frame or
    /// two, so the wanted seq sits near the back and the queue stays short.
    items: VecDeque<(u64, T)>,
    evicted: u64,
}

impl<T> Pending<T> {
    /// `capacity` 0 is treated as 1.
    pub fn new(capacity: usize) -> Self {
        Pending {
            capacity: capacity.max(1),
            items: VecDeque::new(),
            evicted: 0,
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
}
