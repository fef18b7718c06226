//! A fixed-capacity history of the latest measurements (no allocation after creation).

use crate::sensor::PoseSample;

/// The last up to `CAP` samples, newest last.
#[derive(Clone, Debug)]
pub struct History {
    items: [Option<PoseSample>; CAP],
    head: usize,
    len: usize,
}

/// Capacity of a [`History`].
pub const CAP: usize = 64;

impl Default for History {
    fn default() -> Self {
        History {
            items: [None; CAP],
            head: 0,
            len: 0,
        }
    }
}

impl History {
    /// Appends a sample, dropping the oldest when full.
    pub fn push(&mut self, s: PoseSample) {
        self.items[self.head] = Some(s);
        self.head = (self.head + 1) % CAP;
        self.len = (self.len + 1).min(CAP);
    }

    /// Number of samples held.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no sample is held.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The `k`-th newest sample (`k = 0` is the newest).
    pub fn newest(&self, k: usize) -> Option<PoseSample> {
        if k >= self.len {
            return None;
        }
        self.items[(self.head + CAP - 1 - k) % CAP]
    }
}
