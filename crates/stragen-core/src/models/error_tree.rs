//! GNG's node of largest error without a scan of every node (step 9 every
//! `lam` signals; docs/thesis-readings.md, reading 5).
//!
//! With the error decay kept lazy (`gng.rs`), node `i` stores an error
//! `e_i` current at cycle `s_i`; at cycle `c` its error is
//! `e_i * beta^(c - s_i)`, whose logarithm is `key_i + c ln(beta)` with
//! `key_i = ln(e_i) - s_i ln(beta)`. So the order of the errors is the
//! order of the keys, which change only when a node's stored error does: a
//! tournament tree over the keys (leaves by node id, each inner slot the
//! largest key below it) finds the largest in O(1) and is kept up to date in
//! O(log N) a change. The keys are rounded, so the tree only proposes: the
//! nodes whose keys lie within a tolerance of the largest are compared by
//! their errors themselves, as a scan would compare them.

/// The keys' tolerance relative to their size: far above the rounding of a
/// logarithm and of the error products, far below any real gap between
/// errors.
const TOLERANCE: f64 = 1e-12;

/// Largest of a set of keys indexed `0..len`, with `set`, `push` and
/// `swap_remove` in O(log len).
#[derive(Debug, Clone, Default)]
pub(crate) struct ErrorTree {
    /// Number of leaves in use.
    len: usize,
    /// Leaves at `cap..2 cap` (unused ones `-inf`), inner slot `k` the
    /// larger of slots `2k` and `2k + 1`; slot 0 unused.
    slots: Vec<f64>,
}

impl ErrorTree {
    /// A tree over `keys`.
    pub(crate) fn from_keys(keys: impl ExactSizeIterator<Item = f64>) -> ErrorTree {
        let len = keys.len();
        let cap = len.next_power_of_two().max(1);
        let mut slots = vec![f64::NEG_INFINITY; 2 * cap];
        for (i, k) in keys.enumerate() {
            slots[cap + i] = k;
        }
        for k in (1..cap).rev() {
            slots[k] = slots[2 * k].max(slots[2 * k + 1]);
        }
        ErrorTree { len, slots }
    }

    fn cap(&self) -> usize {
        self.slots.len() / 2
    }

    /// Key `i`.
    fn key(&self, i: usize) -> f64 {
        self.slots[self.cap() + i]
    }

    /// Sets key `i` (`i < len`).
    pub(crate) fn set(&mut self, i: usize, key: f64) {
        let mut k = self.cap() + i;
        self.slots[k] = key;
        while k > 1 {
            k /= 2;
            let m = self.slots[2 * k].max(self.slots[2 * k + 1]);
            if self.slots[k] == m {
                break;
            }
            self.slots[k] = m;
        }
    }

    /// Appends a key (id `len`).
    pub(crate) fn push(&mut self, key: f64) {
        if self.len == self.cap() {
            let keys: Vec<f64> = (0..self.len).map(|i| self.key(i)).chain([key]).collect();
            *self = ErrorTree::from_keys(keys.into_iter());
            return;
        }
        self.len += 1;
        self.set(self.len - 1, key);
    }

    /// Removes key `i`; the last key takes id `i` (as `Network::remove_node`
    /// renames the last node).
    pub(crate) fn swap_remove(&mut self, i: usize) {
        let last = self.len - 1;
        let moved = self.key(last);
        self.set(last, f64::NEG_INFINITY);
        self.len = last;
        if i != last {
            self.set(i, moved);
        }
    }

    /// The ids whose keys are within the tolerance of the largest, in
    /// increasing order, into `out`; every id when the largest is `-inf` or
    /// NaN.
    pub(crate) fn candidates(&self, out: &mut Vec<usize>) {
        out.clear();
        let top = self.slots.get(1).copied().unwrap_or(f64::NEG_INFINITY);
        if !top.is_finite() {
            out.extend(0..self.len);
            return;
        }
        let floor = top - TOLERANCE * (top.abs() + 1500.0);
        let cap = self.cap();
        // Depth first, left to right: ids come out in increasing order.
        let mut stack = vec![1usize];
        while let Some(k) = stack.pop() {
            if self.slots[k].is_nan() || self.slots[k] < floor {
                continue;
            }
            if k >= cap {
                out.push(k - cap);
            } else {
                stack.push(2 * k + 1);
                stack.push(2 * k);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Against a scan, through sets, pushes and swap-removes, with ties.
    #[test]
    fn proposes_every_key_near_the_largest() {
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(4);
        let mut keys: Vec<f64> = (0..5).map(|_| r.random_range(0..4) as f64).collect();
        let mut tree = ErrorTree::from_keys(keys.iter().copied());
        let mut got = Vec::new();
        for step in 0..5000 {
            match r.random_range(0..4) {
                0 if keys.len() > 1 => {
                    let i = r.random_range(0..keys.len());
                    keys.swap_remove(i);
                    tree.swap_remove(i);
                }
                1 => {
                    let k = r.random_range(0..50) as f64;
                    keys.push(k);
                    tree.push(k);
                }
                _ => {
                    let i = r.random_range(0..keys.len());
                    keys[i] = r.random_range(0..50) as f64;
                    tree.set(i, keys[i]);
                }
            }
            let top = keys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let want: Vec<usize> = (0..keys.len()).filter(|&i| keys[i] == top).collect();
            tree.candidates(&mut got);
            assert_eq!(got, want, "step {step}");
        }
        // No finite key: every id.
        let tree = ErrorTree::from_keys([f64::NEG_INFINITY; 3].into_iter());
        tree.candidates(&mut got);
        assert_eq!(got, [0, 1, 2]);
    }
}
