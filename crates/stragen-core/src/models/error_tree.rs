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

/// Slots under one inner slot: one cache line of keys. The winner's key is
/// set every signal, and its new stamp makes it the largest of most
/// subtrees, so a set walks nearly to the root: eight-way, that walk is a
/// third as many levels as a binary tree's, each one line (on a map of
/// 5e4 nodes, 6 levels where a binary tree had 16). The largest of a set is
/// the same whatever the tree's shape, so the candidates are too.
const ARITY: usize = 8;

/// [`ARITY`] slots of one level, in a cache line of their own.
#[derive(Debug, Clone, Copy)]
#[repr(C, align(64))]
struct Line([f64; ARITY]);

const EMPTY_LINE: Line = Line([f64::NEG_INFINITY; ARITY]);

impl Line {
    /// The largest of the line's slots (NaN ones ignored; `-inf` when all
    /// are).
    #[inline]
    fn largest(&self) -> f64 {
        self.0.iter().fold(f64::NEG_INFINITY, |m, &k| m.max(k))
    }
}

/// Largest of a set of keys indexed `0..len`, with `set`, `push` and
/// `swap_remove` in O(log len).
#[derive(Debug, Clone)]
pub(crate) struct ErrorTree {
    /// Number of leaves in use.
    len: usize,
    /// `levels[0]`: the keys by id, unused slots `-inf`; slot `j` of level
    /// `l + 1`: the largest of line `j` of level `l`. The last level is one
    /// line, whose largest is the largest key.
    levels: Vec<Vec<Line>>,
}

impl Default for ErrorTree {
    fn default() -> ErrorTree {
        ErrorTree::from_keys(std::iter::empty())
    }
}

/// Slot `i` of a level.
#[inline]
fn slot(level: &[Line], i: usize) -> f64 {
    level[i / ARITY].0[i % ARITY]
}

#[inline]
fn slot_mut(level: &mut [Line], i: usize) -> &mut f64 {
    &mut level[i / ARITY].0[i % ARITY]
}

impl ErrorTree {
    /// A tree over `keys`.
    pub(crate) fn from_keys(keys: impl ExactSizeIterator<Item = f64>) -> ErrorTree {
        let len = keys.len();
        ErrorTree::with_room(keys, len.div_ceil(ARITY).max(1))
    }

    /// A tree over `keys` with room for `lines` lines of leaves.
    fn with_room(keys: impl ExactSizeIterator<Item = f64>, lines: usize) -> ErrorTree {
        let len = keys.len();
        let mut leaves = vec![EMPTY_LINE; lines.max(len.div_ceil(ARITY)).max(1)];
        for (i, k) in keys.enumerate() {
            *slot_mut(&mut leaves, i) = k;
        }
        let mut levels = vec![leaves];
        while let Some(below) = levels.last().filter(|l| l.len() > 1) {
            let mut up = vec![EMPTY_LINE; below.len().div_ceil(ARITY)];
            for (j, line) in below.iter().enumerate() {
                *slot_mut(&mut up, j) = line.largest();
            }
            levels.push(up);
        }
        ErrorTree { len, levels }
    }

    /// Key `i`.
    fn key(&self, i: usize) -> f64 {
        slot(&self.levels[0], i)
    }

    /// Sets key `i` (`i < len`).
    pub(crate) fn set(&mut self, i: usize, key: f64) {
        *slot_mut(&mut self.levels[0], i) = key;
        let mut j = i / ARITY;
        for l in 1..self.levels.len() {
            let (below, up) = self.levels.split_at_mut(l);
            let m = below[l - 1][j].largest();
            let s = slot_mut(&mut up[0], j);
            if *s == m {
                break;
            }
            *s = m;
            j /= ARITY;
        }
    }

    /// Appends a key (id `len`).
    pub(crate) fn push(&mut self, key: f64) {
        if self.len == self.levels[0].len() * ARITY {
            let keys: Vec<f64> = (0..self.len).map(|i| self.key(i)).chain([key]).collect();
            *self = ErrorTree::with_room(keys.into_iter(), 2 * self.levels[0].len());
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
        let top_level = self.levels.len() - 1;
        let top = self.levels[top_level][0].largest();
        if !top.is_finite() {
            out.extend(0..self.len);
            return;
        }
        let floor = top - TOLERANCE * (top.abs() + 1500.0);
        // Depth first, left to right: ids come out in increasing order.
        let mut stack: Vec<(usize, usize)> = (0..ARITY).rev().map(|j| (top_level, j)).collect();
        while let Some((l, j)) = stack.pop() {
            let k = slot(&self.levels[l], j);
            if k.is_nan() || k < floor {
                continue;
            }
            if l == 0 {
                out.push(j);
            } else {
                stack.extend((0..ARITY).rev().map(|c| (l - 1, j * ARITY + c)));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Against a scan, through sets, pushes and swap-removes, with ties:
    /// from 5 keys (one line of leaves, growing to two levels) and from 700
    /// (four levels).
    #[test]
    fn proposes_every_key_near_the_largest() {
        for start in [5, 700] {
            agrees_with_a_scan(start);
        }
    }

    fn agrees_with_a_scan(start: usize) {
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(4);
        let mut keys: Vec<f64> = (0..start).map(|_| r.random_range(0..4) as f64).collect();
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
