//! The priority queue of the searches: a binary min-heap of `(key, node)`
//! with the key an `f64 >= 0` as its bit pattern (for non-negative floats
//! the bit order is the numeric order, so keys compare as integers). Ties go
//! to the lower node id. Its memory is kept across queries.
//!
//! (A radix heap on the same keys was measured slower on map-like graphs:
//! nearby distances differ in middle mantissa bits, so entries are
//! redistributed many times.)

use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// A min-priority queue of `(key, node)` entries.
#[derive(Debug, Clone, Default)]
pub(super) struct MinHeap {
    heap: BinaryHeap<Reverse<(u64, u32)>>,
}

impl MinHeap {
    /// Empties the heap, keeping its memory.
    #[inline]
    pub(super) fn clear(&mut self) {
        self.heap.clear();
    }

    /// Adds an entry of key `key` (the bits of an `f64 >= 0`).
    #[inline]
    pub(super) fn push(&mut self, key: f64, node: u32) {
        self.heap.push(Reverse((key.to_bits(), node)));
    }

    /// The least key, without removing it.
    #[inline]
    pub(super) fn peek_key(&self) -> Option<f64> {
        self.heap.peek().map(|Reverse((k, _))| f64::from_bits(*k))
    }

    /// Removes an entry of least key (lowest node on ties).
    #[inline]
    pub(super) fn pop(&mut self) -> Option<(f64, u32)> {
        self.heap
            .pop()
            .map(|Reverse((k, v))| (f64::from_bits(k), v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pops_in_key_order_then_node_order() {
        let mut h = MinHeap::default();
        for (k, v) in [(2.5, 1), (0.0, 9), (1e-300, 3), (2.5, 0), (7.0, 4)] {
            h.push(k, v);
        }
        assert_eq!(h.peek_key(), Some(0.0));
        let order: Vec<_> = std::iter::from_fn(|| h.pop()).collect();
        assert_eq!(order, [(0.0, 9), (1e-300, 3), (2.5, 0), (2.5, 1), (7.0, 4)]);
        h.push(1.0, 1);
        h.clear();
        assert_eq!(h.pop(), None);
    }
}
