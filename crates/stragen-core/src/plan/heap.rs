//! The priority queue of the searches: a 4-ary min-heap of `(key, node)`
//! with the key an `f64 >= 0` stored as its bit pattern (for non-negative
//! floats the bit order is the numeric order, so keys compare as integers).
//! Keys and nodes live in two arrays; a sift-down step picks the least of
//! four children without data-dependent branches. Its memory is kept across
//! queries. The naive twin is `std::collections::BinaryHeap` (see the tests).
//!
//! (Measured on map-like graphs: `BinaryHeap` spent twice as long per pop,
//! and a radix heap on the same keys was slower still, nearby distances
//! differing in middle mantissa bits.)

/// Children per node.
const ARITY: usize = 4;

/// A min-priority queue of `(key, node)` entries.
#[derive(Debug, Clone, Default)]
pub(super) struct MinHeap {
    keys: Vec<u64>,
    nodes: Vec<u32>,
}

impl MinHeap {
    /// Number of entries.
    #[inline]
    pub(super) fn len(&self) -> usize {
        self.keys.len()
    }

    /// Empties the heap, keeping its memory.
    #[inline]
    pub(super) fn clear(&mut self) {
        self.keys.clear();
        self.nodes.clear();
    }

    /// Adds an entry of key `key` (an `f64 >= 0`).
    #[inline]
    pub(super) fn push(&mut self, key: f64, node: u32) {
        let key = key.to_bits();
        let mut i = self.keys.len();
        self.keys.push(key);
        self.nodes.push(node);
        while i > 0 {
            let parent = (i - 1) / ARITY;
            if self.keys[parent] <= key {
                break;
            }
            self.keys[i] = self.keys[parent];
            self.nodes[i] = self.nodes[parent];
            i = parent;
        }
        self.keys[i] = key;
        self.nodes[i] = node;
    }

    /// The least key, without removing it.
    #[inline]
    pub(super) fn peek_key(&self) -> Option<f64> {
        self.keys.first().map(|&k| f64::from_bits(k))
    }

    /// Removes an entry of least key.
    #[inline]
    pub(super) fn pop(&mut self) -> Option<(f64, u32)> {
        let top = (*self.keys.first()?, self.nodes[0]);
        let (Some(key), Some(node)) = (self.keys.pop(), self.nodes.pop()) else {
            return None;
        };
        let n = self.keys.len();
        if n > 0 {
            let mut i = 0;
            loop {
                let first = ARITY * i + 1;
                if first >= n {
                    break;
                }
                let (mut m, mut mk) = (first, self.keys[first]);
                if first + ARITY <= n {
                    for c in first + 1..first + ARITY {
                        let k = self.keys[c];
                        let less = k < mk;
                        mk = if less { k } else { mk };
                        m = if less { c } else { m };
                    }
                } else {
                    for c in first + 1..n {
                        let k = self.keys[c];
                        if k < mk {
                            mk = k;
                            m = c;
                        }
                    }
                }
                if mk >= key {
                    break;
                }
                self.keys[i] = mk;
                self.nodes[i] = self.nodes[m];
                i = m;
            }
            self.keys[i] = key;
            self.nodes[i] = node;
        }
        Some((f64::from_bits(top.0), top.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;
    use std::cmp::Reverse;
    use std::collections::BinaryHeap;

    #[test]
    fn pops_the_same_keys_as_a_binary_heap() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let mut heap = MinHeap::default();
        for round in 0..60 {
            heap.clear();
            let mut naive = BinaryHeap::new();
            let mut entries = 0;
            for _ in 0..3000 {
                if rng.random_range(0..3) > 0 || naive.is_empty() {
                    // Many exact repeats on odd rounds.
                    let mut key: f64 = rng.random_range(0.0..10.0);
                    if round % 2 == 1 {
                        key = key.round();
                    }
                    let node = rng.random_range(0..1000u32);
                    heap.push(key, node);
                    naive.push(Reverse((key.to_bits(), node)));
                    entries += 1;
                } else {
                    let (k, v) = heap.pop().unwrap();
                    let Reverse((nk, _)) = naive.pop().unwrap();
                    assert_eq!(k.to_bits(), nk);
                    assert!(v < 1000);
                }
                assert_eq!(
                    heap.peek_key().map(f64::to_bits),
                    naive.peek().map(|r| r.0 .0)
                );
            }
            while let Some(Reverse((nk, _))) = naive.pop() {
                assert_eq!(heap.pop().map(|e| e.0.to_bits()), Some(nk));
            }
            assert_eq!(heap.pop(), None);
            assert!(entries > 0);
        }
    }

    #[test]
    fn every_pushed_node_comes_out_once() {
        let mut heap = MinHeap::default();
        for v in 0..100u32 {
            heap.push(f64::from((v * 37) % 11), v);
        }
        let mut out: Vec<u32> = std::iter::from_fn(|| heap.pop().map(|e| e.1)).collect();
        out.sort_unstable();
        assert_eq!(out, (0..100).collect::<Vec<_>>());
    }
}
