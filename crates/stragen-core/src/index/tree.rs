//! The loose k-d tree: exact nearest-two search over 5 to 8 columns
//! ([`TREE_MIN_DIM`]..=[`TREE_MAX_DIM`]), where a uniform grid would pay
//! `3^d` cells a ring, for points that move every step (docs/design.md,
//! "Maps in 5 to 8 dimensions", has the measurements behind the choice).
//!
//! **Shape.** A k-d tree built by median splits on the axis of largest
//! spread, down to leaves of at most `LEAF_SIZE` points. Every tree node
//! keeps a bounding box of the points below it; the boxes are *loose*: a
//! point that moves inside its leaf's box costs a copy of its coordinates,
//! a point that leaves it enlarges the leaf's box and the boxes above it
//! until one already holds the point, and a removal shrinks nothing. So a
//! box always holds every point below it (each parent's box holds its
//! children's), never more tightly than at the build. A new point goes down
//! to the child whose box is nearest to it and enlarges the boxes on its
//! way. The index rebuilds the tree when the point count has doubled or
//! shrunk by four, or when more moves have left their leaf's box than there
//! are points ([`BoxTree::is_stale`]).
//!
//! **Search.** Depth first, the child whose box is nearer first; a subtree
//! is skipped when the squared distance from the query to its box is
//! greater than the second-best squared distance so far. A leaf keeps a
//! copy of its points' coordinates column by column and measures them in
//! blocks of 16: per point the sum of `sq_dist`, term for term, given up
//! for the block once every partial sum passes the second best. The leaf
//! scan is compiled for AVX2 and AVX-512F too and picked at run time; the
//! lanes run across points, so every width gives the same bits.
//!
//! **Exactness.** The squared distance to a box is summed axis by axis in
//! the order of [`crate::geometry::sq_dist`], each term the square of the
//! query's gap to the box on that axis (0 inside). For a point `p` in the
//! box, `|p_a - q_a|` is at least that gap, and floating-point subtraction,
//! squaring and addition are monotone, so the computed bound is at most the
//! computed `sq_dist(p, q)`, bit for bit, with no margin. A skipped subtree
//! therefore holds only points strictly farther than the second best, which
//! the scan would not have taken either (an equal distance with a lower id
//! could win a tie, so equality is never skipped). Every point that is
//! measured is measured by `sq_dist` on the same values as the scan's, and
//! offered under the same order (distance, then id): the answer is the
//! brute-force scan's bit for bit.

use super::{BestTwo, NearestTwo};

/// Fewest columns the tree serves (below, the grid).
pub const TREE_MIN_DIM: usize = 5;
/// Most columns the tree serves: measured faster than the scan from 32
/// points in 5 to 8 columns (`cargo bench --bench index --
/// nearest_two_high`); wider maps, not measured, scan.
pub const TREE_MAX_DIM: usize = 8;
/// Points per leaf at the build: 128 measured fastest at 1e4 and 1e5
/// points in 7 columns, uniform and clustered, within 10 % of the best
/// (64) at 1e3 (leaves of 8 to 128 tried).
const LEAF_SIZE: usize = 128;
/// Marks a leaf in [`BoxTree::kids`].
const LEAF: u32 = u32::MAX;

/// Points scanned together (the width of a leaf's blocks).
const BLOCK: usize = 16;

/// A leaf: the ids it holds and a copy of their coordinates, axis by axis
/// (`cap` values an axis, padded to whole blocks), so that a scan
/// computes the distances of a block of points column by column.
#[derive(Debug, Clone, Default)]
struct Leaf {
    node: u32,
    ids: Vec<u32>,
    cap: usize,
    coords: Vec<f64>,
}

impl Leaf {
    /// An empty leaf of tree node `node` with room for `n` points.
    fn new(node: u32, n: usize, dim: usize) -> Leaf {
        let cap = n.div_ceil(BLOCK).max(1) * BLOCK;
        Leaf {
            node,
            ids: Vec::with_capacity(n),
            cap,
            coords: vec![0.0; cap * dim],
        }
    }

    /// Appends point `id` at `p`.
    fn push(&mut self, id: u32, p: &[f64]) {
        let dim = p.len();
        let j = self.ids.len();
        if j == self.cap {
            let mut grown = Leaf::new(self.node, 2 * self.cap, dim);
            for a in 0..dim {
                grown.coords[a * grown.cap..][..j]
                    .copy_from_slice(&self.coords[a * self.cap..][..j]);
            }
            grown.ids = std::mem::take(&mut self.ids);
            *self = grown;
        }
        self.ids.push(id);
        self.set(j, p);
    }

    /// Writes `p` as point `j`'s coordinates.
    fn set(&mut self, j: usize, p: &[f64]) {
        for (a, &v) in p.iter().enumerate() {
            self.coords[a * self.cap + j] = v;
        }
    }

    /// Point `j`'s coordinate on axis `a`.
    #[cfg(test)]
    fn at(&self, j: usize, a: usize) -> f64 {
        self.coords[a * self.cap + j]
    }

    /// Removes point `j` (the last takes its place); returns the id that
    /// moved into `j`, if any.
    fn swap_remove(&mut self, j: usize, dim: usize) -> Option<u32> {
        let last = self.ids.len() - 1;
        self.ids.swap_remove(j);
        if j == last {
            return None;
        }
        for a in 0..dim {
            self.coords[a * self.cap + j] = self.coords[a * self.cap + last];
        }
        Some(self.ids[j])
    }

    /// The squared distances from `q` of the points `start..start +
    /// BLOCK` (padding past the last point), summed column by column: per
    /// point the sum of [`sq_dist`](crate::geometry::sq_dist), term for term in its order, so the
    /// same bits (checked in the tests). `None` when, after an even number
    /// of columns, every partial sum is already above `cut`: the terms are
    /// not negative and a float sum never decreases as they are added, so
    /// no full sum could come back to it (measured: 3.6 to 2.7 us a GNG
    /// step at 1e4 nodes in 7-D, checking after every second column).
    #[inline(always)]
    fn block_sq<const K: usize>(
        &self,
        start: usize,
        q: &[f64; K],
        cut: f64,
    ) -> Option<[f64; BLOCK]> {
        let mut s = [0.0f64; BLOCK];
        for (a, &qa) in q.iter().enumerate() {
            if let Some(col) = self.coords[a * self.cap + start..].first_chunk::<BLOCK>() {
                for (s, &x) in s.iter_mut().zip(col) {
                    let d = x - qa;
                    *s += d * d;
                }
            }
            if a % 2 == 1 && a + 1 < K && s.iter().all(|&v| v > cut) {
                return None;
            }
        }
        Some(s)
    }

    /// Offers every point of the leaf no farther than the second best, on
    /// the widest vectors this CPU has: the lanes run across a block's
    /// points, each point's sum keeps its scalar operations in their order
    /// (no fused multiply-add), so every width gives the same bits.
    #[inline(always)]
    fn scan<const K: usize>(&self, q: &[f64; K], best: &mut BestTwo) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F, checked just above.
                return unsafe { self.scan_avx512::<K>(q, best) };
            }
            if std::arch::is_x86_feature_detected!("avx2") {
                // SAFETY: the CPU has AVX2, checked just above.
                return unsafe { self.scan_avx2::<K>(q, best) };
            }
        }
        self.scan_portable::<K>(q, best)
    }

    /// [`Leaf::scan`] compiled for AVX2 (4 lanes).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn scan_avx2<const K: usize>(&self, q: &[f64; K], best: &mut BestTwo) {
        self.scan_portable::<K>(q, best)
    }

    /// [`Leaf::scan`] compiled for AVX-512F (8 lanes).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn scan_avx512<const K: usize>(&self, q: &[f64; K], best: &mut BestTwo) {
        self.scan_portable::<K>(q, best)
    }

    /// [`Leaf::scan`] on the baseline instruction set (inlined into the
    /// wider versions, which compile it for their vectors).
    #[inline(always)]
    fn scan_portable<const K: usize>(&self, q: &[f64; K], best: &mut BestTwo) {
        let n = self.ids.len();
        for start in (0..n).step_by(BLOCK) {
            let Some(s) = self.block_sq::<K>(start, q, best.d2) else {
                continue;
            };
            for (j, &d) in s.iter().enumerate().take(n - start) {
                if d <= best.d2 {
                    best.offer(d, self.ids[start + j] as usize);
                }
            }
        }
    }
}

/// A k-d tree with loose bounding boxes over `dim` columns, ids dense.
#[derive(Debug, Clone)]
pub struct BoxTree {
    dim: usize,
    /// Per tree node, its box: `dim` lows and `dim` highs, node-major.
    lo: Vec<f64>,
    hi: Vec<f64>,
    /// Per tree node: its two children, or `(LEAF, leaf number)`.
    kids: Vec<(u32, u32)>,
    /// Per tree node: its parent (the root's is itself).
    parent: Vec<u32>,
    leaves: Vec<Leaf>,
    /// For each id: its leaf and its position in that leaf.
    slot: Vec<(u32, u32)>,
    /// Points per leaf at the build.
    leaf_size: usize,
    /// Moves that left their leaf's box since the build.
    escapes: usize,
    /// Points at the build.
    built_at: usize,
}

impl BoxTree {
    /// A tree over the rows of `coords` (`dim` columns), id = row.
    pub fn build(coords: &[f64], dim: usize) -> BoxTree {
        BoxTree::build_with_leaf(coords, dim, LEAF_SIZE)
    }

    /// [`BoxTree::build`] with leaves of at most `leaf` points (benches).
    #[doc(hidden)]
    pub fn build_with_leaf(coords: &[f64], dim: usize, leaf: usize) -> BoxTree {
        let n = coords.len() / dim.max(1);
        let mut tree = BoxTree {
            dim,
            lo: Vec::new(),
            hi: Vec::new(),
            kids: Vec::new(),
            parent: Vec::new(),
            leaves: Vec::new(),
            slot: vec![(u32::MAX, u32::MAX); n],
            leaf_size: leaf.max(1),
            escapes: 0,
            built_at: n,
        };
        let mut ids: Vec<u32> = (0..n as u32).collect();
        tree.build_node(coords, &mut ids, 0);
        tree
    }

    /// Builds the subtree over `ids` under `parent`; returns its node.
    fn build_node(&mut self, coords: &[f64], ids: &mut [u32], parent: u32) -> u32 {
        let dim = self.dim;
        let node = self.kids.len() as u32;
        self.kids.push((LEAF, 0));
        self.parent.push(parent);
        let (mut lo, mut hi) = (vec![f64::INFINITY; dim], vec![f64::NEG_INFINITY; dim]);
        for &id in ids.iter() {
            let p = &coords[id as usize * dim..][..dim];
            for a in 0..dim {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        if ids.is_empty() {
            lo.fill(0.0);
            hi.fill(0.0);
        }
        let axis = (0..dim)
            .max_by(|&a, &b| (hi[a] - lo[a]).total_cmp(&(hi[b] - lo[b])).then(b.cmp(&a)))
            .unwrap_or(0);
        let flat = hi[axis] - lo[axis] <= 0.0;
        self.lo.extend_from_slice(&lo);
        self.hi.extend_from_slice(&hi);
        if ids.len() <= self.leaf_size || flat {
            let leaf = self.leaves.len() as u32;
            let mut l = Leaf::new(node, ids.len(), dim);
            for (pos, &id) in ids.iter().enumerate() {
                l.push(id, &coords[id as usize * dim..][..dim]);
                self.slot[id as usize] = (leaf, pos as u32);
            }
            self.leaves.push(l);
            self.kids[node as usize] = (LEAF, leaf);
            return node;
        }
        // The median on the widest axis, ties by id: the same tree for the
        // same points.
        let mid = ids.len() / 2;
        let key = |id: u32| coords[id as usize * dim + axis];
        ids.select_nth_unstable_by(mid, |&a, &b| key(a).total_cmp(&key(b)).then(a.cmp(&b)));
        let (left, right) = ids.split_at_mut(mid);
        let l = self.build_node(coords, left, node);
        let r = self.build_node(coords, right, node);
        self.kids[node as usize] = (l, r);
        node
    }

    /// Whether the index should build the tree afresh: the point count has
    /// doubled or fallen to a quarter since the build, or more moves have
    /// left their leaf's box than there are points.
    pub fn is_stale(&self, n: usize) -> bool {
        n > 2 * self.built_at || 4 * n < self.built_at || self.escapes > n
    }

    /// Squared distance from `q` to the box of tree node `node`, summed in
    /// the order of [`sq_dist`](crate::geometry::sq_dist) (at most `sq_dist(p, q)` for every `p` in
    /// the box, bit for bit).
    #[inline(always)]
    fn box_sq<const K: usize>(&self, node: usize, q: &[f64; K]) -> f64 {
        let (Some(lo), Some(hi)) = (
            self.lo[node * K..].first_chunk::<K>(),
            self.hi[node * K..].first_chunk::<K>(),
        ) else {
            return 0.0;
        };
        // Branch free (a query falls on either side at random): the gap is
        // `lo - q` below the box, `q - hi` above it and 0 inside, the
        // values the comparisons would pick (`lo <= hi`).
        let mut s = 0.0;
        for a in 0..K {
            let d = (lo[a] - q[a]).max(q[a] - hi[a]).max(0.0);
            s += d * d;
        }
        s
    }

    /// Whether `p` lies in the box of tree node `node`.
    fn holds(&self, node: usize, p: &[f64]) -> bool {
        let d = self.dim;
        let (lo, hi) = (&self.lo[node * d..][..d], &self.hi[node * d..][..d]);
        (0..d).all(|a| lo[a] <= p[a] && p[a] <= hi[a])
    }

    /// Enlarges the box of tree node `node` to hold `p`.
    fn enlarge(&mut self, node: usize, p: &[f64]) {
        let d = self.dim;
        for (a, &v) in p.iter().enumerate().take(d) {
            let (lo, hi) = (&mut self.lo[node * d + a], &mut self.hi[node * d + a]);
            *lo = lo.min(v);
            *hi = hi.max(v);
        }
    }

    /// Enlarges the boxes from tree node `node` up until one holds `p`.
    fn enlarge_up(&mut self, mut node: usize, p: &[f64]) {
        loop {
            if self.holds(node, p) {
                return;
            }
            self.enlarge(node, p);
            let up = self.parent[node] as usize;
            if up == node {
                return;
            }
            node = up;
        }
    }

    /// Adds id `id` (ids must be added as 0, 1, 2, ... or re-added after
    /// removal) at position `p`: down to the leaf whose boxes are nearest.
    pub fn insert(&mut self, id: usize, p: &[f64]) {
        let d = self.dim;
        let mut node = 0;
        loop {
            self.enlarge(node, p);
            let (l, r) = self.kids[node];
            if l == LEAF {
                let leaf = &mut self.leaves[r as usize];
                if self.slot.len() <= id {
                    self.slot.resize(id + 1, (u32::MAX, u32::MAX));
                }
                self.slot[id] = (r, leaf.ids.len() as u32);
                leaf.push(id as u32, &p[..d]);
                return;
            }
            let gap = |n: u32| -> f64 {
                let n = n as usize;
                let (lo, hi) = (&self.lo[n * d..][..d], &self.hi[n * d..][..d]);
                (0..d)
                    .map(|a| {
                        let g = (lo[a] - p[a]).max(p[a] - hi[a]).max(0.0);
                        g * g
                    })
                    .sum()
            };
            node = if gap(r) < gap(l) { r } else { l } as usize;
        }
    }

    /// Takes id `id` out of its leaf (the boxes stay as they are).
    pub fn remove(&mut self, id: usize) {
        let d = self.dim;
        let (leaf, pos) = self.slot[id];
        if let Some(moved) = self.leaves[leaf as usize].swap_remove(pos as usize, d) {
            self.slot[moved as usize].1 = pos;
        }
        self.slot[id] = (u32::MAX, u32::MAX);
    }

    /// Records that id `id` now sits at `p`: its coordinates copied, and
    /// its leaf's boxes enlarged when it left them.
    pub fn update(&mut self, id: usize, p: &[f64]) {
        let d = self.dim;
        let (leaf, pos) = self.slot[id];
        let l = &mut self.leaves[leaf as usize];
        l.set(pos as usize, &p[..d]);
        let node = l.node as usize;
        if !self.holds(node, p) {
            self.escapes += 1;
            self.enlarge_up(node, p);
        }
    }

    /// Renames id `from` to `to` (`to` must be free): the swap-remove fix-up.
    pub fn rename(&mut self, from: usize, to: usize) {
        let (leaf, pos) = self.slot[from];
        self.leaves[leaf as usize].ids[pos as usize] = to as u32;
        self.slot[to] = (leaf, pos);
        self.slot[from] = (u32::MAX, u32::MAX);
    }

    /// Drops the slot table to `n` ids (after the last id was removed).
    pub fn truncate(&mut self, n: usize) {
        self.slot.truncate(n);
    }

    /// Exact nearest two of `q` (ties to the lower id), the brute-force
    /// scan's answer bit for bit; `None` with fewer than two points.
    pub fn nearest_two(&self, q: &[f64]) -> Option<NearestTwo> {
        match self.dim {
            5 => self.nearest_two_k::<5>(q),
            6 => self.nearest_two_k::<6>(q),
            7 => self.nearest_two_k::<7>(q),
            8 => self.nearest_two_k::<8>(q),
            _ => None,
        }
    }

    fn nearest_two_k<const K: usize>(&self, q: &[f64]) -> Option<NearestTwo> {
        let q: &[f64; K] = q.first_chunk()?;
        let mut best = BestTwo::EMPTY;
        self.visit::<K>(0, q, &mut best);
        best.result()
    }

    fn visit<const K: usize>(&self, node: usize, q: &[f64; K], best: &mut BestTwo) {
        let (l, r) = self.kids[node];
        if l == LEAF {
            self.leaves[r as usize].scan::<K>(q, best);
            return;
        }
        let (l, r) = (l as usize, r as usize);
        let (dl, dr) = (self.box_sq::<K>(l, q), self.box_sq::<K>(r, q));
        let (near, d_near, far, d_far) = if dr < dl {
            (r, dr, l, dl)
        } else {
            (l, dl, r, dr)
        };
        // Skipped only when strictly farther: an equal distance may tie.
        if d_near <= best.d2 {
            self.visit::<K>(near, q, best);
        }
        if d_far <= best.d2 {
            self.visit::<K>(far, q, best);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{sq_dist, Metric, Topology};
    use crate::index::tests::random_points;
    use crate::index::{brute_nearest_two, Index, TREE_MIN_POINTS};
    use proptest::prelude::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// Clustered rows: a few tight blobs (their boxes overlap little).
    fn blobs(n: usize, dim: usize, seed: u64) -> Vec<f64> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let centers = random_points(6, dim, seed + 1, None);
        (0..n)
            .flat_map(|i| {
                let c = &centers[(i % 6) * dim..][..dim];
                c.iter()
                    .map(|v| v + rng.random_range(-0.05..0.05))
                    .collect::<Vec<_>>()
            })
            .collect()
    }

    #[test]
    fn the_tree_matches_the_brute_force_scan_with_ties() {
        for dim in TREE_MIN_DIM..=TREE_MAX_DIM {
            for (seed, step) in [(1, None), (2, Some(0.5)), (3, Some(2.0))] {
                let mut sets = vec![random_points(700, dim, seed, step), blobs(500, dim, seed)];
                // Every point on one spot, and only two points.
                sets.push(vec![0.25; dim * 40]);
                sets.push(random_points(2, dim, seed, step));
                for (pts, leaf) in sets.iter().flat_map(|p| [(p, 1), (p, 8), (p, LEAF_SIZE)]) {
                    let tree = BoxTree::build_with_leaf(pts, dim, leaf);
                    let mut queries = random_points(300, dim, seed + 100, step);
                    // The points themselves (distance 0), and far outside.
                    queries.extend_from_slice(&pts[..dim * 20.min(pts.len() / dim)]);
                    queries.extend(vec![40.0; dim]);
                    for q in queries.chunks_exact(dim) {
                        assert_eq!(
                            tree.nearest_two(q),
                            brute_nearest_two(pts, dim, q),
                            "dim {dim}, seed {seed}, leaf {leaf}, q {q:?}"
                        );
                    }
                }
            }
        }
    }

    /// Every move, insertion and removal of a random walk, the index and
    /// its brute-force twin side by side; moves jump far (out of their
    /// leaf's box) or step a little (within it), as a learner's do.
    fn follow(dim: usize, seed: u64, steps: usize, snap: Option<f64>) -> (Index, usize) {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut fast = Index::new(dim);
        let mut slow = Index::brute_force(dim);
        let mut trees = 0;
        let snapped = |v: f64| snap.map_or(v, |s| (v / s).round() * s);
        for step in 0..steps {
            let p: Vec<f64> = (0..dim)
                .map(|_| snapped(rng.random_range(0.0..1.0)))
                .collect();
            match rng.random_range(0..10) {
                0..=3 => {
                    fast.push(&p);
                    slow.push(&p);
                }
                4..=7 if !fast.is_empty() => {
                    let id = rng.random_range(0..fast.len());
                    let w = fast.point(id).to_vec();
                    let rate = if rng.random::<bool>() { 0.05 } else { 1.0 };
                    let moved: Vec<f64> = w
                        .iter()
                        .zip(&p)
                        .map(|(w, x)| snapped(w + rate * (x - w)))
                        .collect();
                    fast.set(id, &moved);
                    slow.set(id, &moved);
                }
                8 if !fast.is_empty() => {
                    let id = rng.random_range(0..fast.len());
                    fast.swap_remove(id);
                    slow.swap_remove(id);
                }
                _ => {}
            }
            assert_eq!(fast.coords(), slow.coords());
            let q: Vec<f64> = (0..dim)
                .map(|_| snapped(rng.random_range(-0.2..1.2)))
                .collect();
            assert_eq!(fast.nearest_two(&q), slow.nearest_two(&q), "step {step}");
            assert_eq!(fast.nearest(&q), slow.nearest(&q), "step {step}");
            trees += usize::from(fast.uses_tree());
        }
        (fast, trees)
    }

    #[test]
    fn a_leaf_block_sums_as_sq_dist_bit_for_bit() {
        let dim = 7;
        let pts = random_points(3000, dim, 9, None);
        let tree = BoxTree::build(&pts, dim);
        for q in random_points(50, dim, 10, None).chunks_exact(dim) {
            let q: &[f64; 7] = q.first_chunk().unwrap();
            for leaf in &tree.leaves {
                for start in (0..leaf.ids.len()).step_by(BLOCK) {
                    let s = leaf.block_sq::<7>(start, q, f64::INFINITY).unwrap();
                    for (j, &id) in leaf.ids[start..].iter().take(BLOCK).enumerate() {
                        let p = &pts[id as usize * dim..][..dim];
                        assert_eq!(s[j].to_bits(), sq_dist(p, q).to_bits());
                    }
                }
            }
        }
    }

    /// Every vector width the CPU offers finds what the baseline finds, bit
    /// for bit: distances, ids and order of offers (ties included).
    #[test]
    fn every_vector_width_scans_as_the_baseline() {
        let dim = 7;
        let mut pts = random_points(3000, dim, 11, Some(0.5)); // a lattice: ties
        pts.extend(random_points(1000, dim, 12, None));
        let tree = BoxTree::build(&pts, dim);
        let mut widths = 0;
        for q in random_points(200, dim, 13, Some(0.5)).chunks_exact(dim) {
            let q: &[f64; 7] = q.first_chunk().unwrap();
            for leaf in &tree.leaves {
                // From an empty best and from a tight one (most points skipped).
                for start in [BestTwo::EMPTY, tree_best(&pts, dim, q)] {
                    let mut base = start;
                    leaf.scan_portable::<7>(q, &mut base);
                    let mut chosen = start;
                    leaf.scan::<7>(q, &mut chosen);
                    assert_eq!(format!("{chosen:?}"), format!("{base:?}"));
                    #[cfg(target_arch = "x86_64")]
                    {
                        if std::arch::is_x86_feature_detected!("avx2") {
                            let mut v = start;
                            unsafe { leaf.scan_avx2::<7>(q, &mut v) };
                            assert_eq!(format!("{v:?}"), format!("{base:?}"));
                            widths += 1;
                        }
                        if std::arch::is_x86_feature_detected!("avx512f") {
                            let mut v = start;
                            unsafe { leaf.scan_avx512::<7>(q, &mut v) };
                            assert_eq!(format!("{v:?}"), format!("{base:?}"));
                        }
                    }
                }
            }
        }
        eprintln!("{widths} scans compared at AVX2 width");
    }

    /// The brute-force best two of `q`, as a starting best.
    fn tree_best(pts: &[f64], dim: usize, q: &[f64]) -> BestTwo {
        let nt = brute_nearest_two(pts, dim, q).unwrap();
        BestTwo {
            d1: nt.first_sq,
            i1: nt.first,
            d2: nt.second_sq,
            i2: nt.second,
        }
    }

    #[test]
    fn an_index_with_a_tree_follows_moves_inserts_and_removals() {
        for dim in TREE_MIN_DIM..=TREE_MAX_DIM {
            for snap in [None, Some(0.25)] {
                let (fast, trees) = follow(dim, dim as u64, 3000, snap);
                assert!(fast.uses_tree() && !fast.uses_grid(), "dim {dim}");
                assert!(trees > 2000, "{trees}");
            }
        }
    }

    #[test]
    fn loose_boxes_hold_their_points_and_the_tree_is_rebuilt() {
        let dim = 7;
        let pts = random_points(1000, dim, 5, None);
        // Small leaves: many boxes to leave.
        let mut tree = BoxTree::build_with_leaf(&pts, dim, 8);
        let mut coords = pts.clone();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(6);
        for _ in 0..999 {
            let id = rng.random_range(0..1000);
            let p = random_points(1, dim, rng.random::<u64>(), None);
            tree.update(id, &p);
            coords[id * dim..][..dim].copy_from_slice(&p);
        }
        assert!(tree.escapes > 500 && !tree.is_stale(1000));
        // Each box holds the points of its leaf and its children's boxes.
        for (n, &(l, r)) in tree.kids.iter().enumerate() {
            if l == LEAF {
                let leaf = &tree.leaves[r as usize];
                for (j, &id) in leaf.ids.iter().enumerate() {
                    let p: Vec<f64> = (0..dim).map(|a| leaf.at(j, a)).collect();
                    assert_eq!(p, &coords[id as usize * dim..][..dim]);
                    assert!(tree.holds(n, &p));
                }
            } else {
                for c in [l as usize, r as usize] {
                    assert!(tree.holds(n, &tree.lo[c * dim..][..dim]));
                    assert!(tree.holds(n, &tree.hi[c * dim..][..dim]));
                }
            }
        }
        for q in random_points(200, dim, 8, None).chunks_exact(dim) {
            assert_eq!(tree.nearest_two(q), brute_nearest_two(&coords, dim, q));
        }
        // One more escape than points: stale.
        for k in tree.escapes..=1000 {
            tree.update(k % 2, &[9.0 + k as f64; 7]);
        }
        assert!(tree.escapes == 1001 && tree.is_stale(1000));
    }

    #[test]
    fn periodic_or_wider_columns_keep_the_scan() {
        let circle = Topology::periodic(std::f64::consts::TAU).unwrap();
        let mut topo = vec![Topology::Linear; 7];
        topo[3] = circle;
        let mut wrapped = Index::with_metric(Metric::new(topo));
        let mut wide = Index::new(TREE_MAX_DIM + 1);
        let mut small = Index::new(7);
        let pts = random_points(500, 9, 3, None);
        for p in pts.chunks_exact(9) {
            wrapped.push(&p[..7]);
            wide.push(p);
            if small.len() + 1 < TREE_MIN_POINTS {
                small.push(&p[..7]);
            }
        }
        assert!(!wrapped.uses_tree() && !wide.uses_tree() && !small.uses_tree());
        let mut plain = Index::new(7);
        for p in wrapped.coords().chunks_exact(7) {
            plain.push(p);
        }
        assert!(plain.uses_tree());
        assert!(plain
            .clone()
            .without_grid()
            .nearest_two(&[0.0; 7])
            .is_some());
        assert!(!plain.cleared().uses_tree());
    }

    /// One step of a random walk over an index: push, move (by a fraction
    /// of the way to `p`) or remove.
    #[derive(Debug, Clone)]
    enum Op {
        Push(Vec<f64>),
        Move(usize, f64, Vec<f64>),
        Remove(usize),
    }

    fn arb_op(dim: usize) -> impl Strategy<Value = Op> {
        // Coordinates on a coarse lattice now and then: exact ties.
        let coord = prop_oneof![-2.0..2.0f64, (-4i32..4).prop_map(|k| k as f64 * 0.5)];
        let point = proptest::collection::vec(coord, dim);
        prop_oneof![
            4 => point.clone().prop_map(Op::Push),
            4 => (any::<usize>(), prop_oneof![Just(1.0), 0.0..0.2f64], point.clone())
                .prop_map(|(i, r, p)| Op::Move(i, r, p)),
            1 => any::<usize>().prop_map(Op::Remove),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Random insert, move and remove sequences: the index (a tree
        /// past `TREE_MIN_POINTS`) answers as its brute-force twin.
        #[test]
        fn random_walks_answer_as_the_scan(
            dim in TREE_MIN_DIM..=TREE_MAX_DIM,
            ops in proptest::collection::vec(arb_op(8), 150..400),
            queries in proptest::collection::vec(proptest::collection::vec(-2.5..2.5f64, 8), 4),
        ) {
            let mut fast = Index::new(dim);
            let mut slow = Index::brute_force(dim);
            for op in ops {
                match op {
                    Op::Push(p) => {
                        fast.push(&p[..dim]);
                        slow.push(&p[..dim]);
                    }
                    Op::Move(i, rate, p) if !fast.is_empty() => {
                        let id = i % fast.len();
                        let w = fast.point(id).to_vec();
                        let moved: Vec<f64> =
                            w.iter().zip(&p).map(|(w, x)| w + rate * (x - w)).collect();
                        fast.set(id, &moved);
                        slow.set(id, &moved);
                    }
                    Op::Remove(i) if !fast.is_empty() => {
                        let id = i % fast.len();
                        fast.swap_remove(id);
                        slow.swap_remove(id);
                    }
                    _ => {}
                }
                for q in &queries {
                    prop_assert_eq!(fast.nearest_two(&q[..dim]), slow.nearest_two(&q[..dim]));
                }
                // A node's own place: distance 0 to it, ties at the lattice.
                if fast.len() > 1 {
                    let own = fast.point(fast.len() / 2).to_vec();
                    prop_assert_eq!(fast.nearest_two(&own), slow.nearest_two(&own));
                }
            }
            prop_assert_eq!(fast.uses_tree(), fast.len() >= TREE_MIN_POINTS);
        }
    }
}
