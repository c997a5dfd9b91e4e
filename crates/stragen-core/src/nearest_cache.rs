//! The exact nearest node of each of a fixed set of queries, carried from one
//! snapshot of a moving point set to the next: the training history's
//! validation samples against the nodes of a network that learns between two
//! records (docs/design.md, "Determinism"; the naive twin is a fresh search
//! for every query, [`crate::metrics::mean_nearest_distance`]).
//!
//! Between two records most nodes move little and few are added. For each
//! query the cache keeps the node that was nearest and a lower bound `lb` on
//! the distance to every other node. At the next snapshot, a node `b` that
//! moved by `disp(b)` is still at least `lb - disp(b)` away (triangle
//! inequality), an unmoved node at least `lb`. So when the old nearest node
//! `a`, at its new place, is nearer than every such bound, by a relative
//! margin of 1e-9 that dwarfs the rounding of the squared distances, `a` is
//! still the node a fresh search returns (ties to the lower id cannot arise
//! inside the margin), and its squared distance is computed by the same
//! function on the same numbers: the answer is the fresh search's, bit for
//! bit. New nodes and the few nodes that moved the most are checked one by
//! one; when the bound still fails, the query is searched afresh.

use crate::geometry::{sq_dist, Metric};
use crate::index::{brute_nearest_two, brute_nearest_two_metric, Grid, NearestTwo};

/// Relative margin by which the old nearest node must win to be kept.
const MARGIN: f64 = 1e-9;
/// Relative slack of every bound, far above the rounding of a distance.
const SLACK: f64 = 1e-12;
/// Absolute slack, for distances near the bottom of the f64 range.
const TINY: f64 = 1e-150;
/// The nodes that moved the most, checked one by one before a fresh search
/// (more costs more than the searches it saves: measured by instruction
/// counts on the two-link STRAGEN and GNG runs, 1 to 64).
const CHECKED: usize = 3;
/// New points above which every query is searched afresh.
const ADDED: usize = 16;
/// Fresh searches per record above which a grid over the nodes pays.
const GRID_QUERIES: usize = 32;

/// An exact nearest-two search over the points given to an update.
pub type Search<'a> = &'a dyn Fn(&[f64]) -> Option<NearestTwo>;

/// Whether `x > y`, false when either is NaN (a bound that is NaN fails).
#[inline(always)]
fn above(x: f64, y: f64) -> bool {
    x.partial_cmp(&y) == Some(std::cmp::Ordering::Greater)
}

/// Per query: the nearest node (id and serial) and the bound on the others.
#[derive(Debug, Clone, Copy)]
struct Slot {
    node: u32,
    serial: u64,
    /// Lower bound on the distance to every other node; -inf: unknown.
    lb: f64,
}

const UNKNOWN: Slot = Slot {
    node: u32::MAX,
    serial: u64::MAX,
    lb: f64::NEG_INFINITY,
};

/// Counters of the work one [`NearestCache::update`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CacheStats {
    /// Queries answered by the kept node.
    pub kept: usize,
    /// Queries searched afresh.
    pub searched: usize,
}

/// The nearest node of each query across snapshots of a moving point set.
#[derive(Debug, Clone)]
pub struct NearestCache {
    k: usize,
    /// The distance when it is not Euclidean (a periodic column): every
    /// bound holds for it too, as it is a metric (the triangle inequality
    /// holds on a circle).
    metric: Option<Metric>,
    queries: Vec<f64>,
    slots: Vec<Slot>,
    /// The answer of the last update: per query, (node id, squared distance).
    answer: Vec<(u32, f64)>,
    prev_serial: Vec<u64>,
    prev_coords: Vec<f64>,
    // Scratch space, kept between updates.
    disp: Vec<f64>,
    moved: Vec<(f64, u32)>,
    added: Vec<u32>,
    by_serial: Vec<(u64, u32)>,
    pending: Vec<u32>,
    stats: CacheStats,
}

impl NearestCache {
    /// A cache for the queries `queries` (row-major, `k` columns), in the
    /// units of the point sets it will be given.
    pub fn new(queries: Vec<f64>, k: usize) -> NearestCache {
        let m = queries.len() / k.max(1);
        NearestCache {
            k,
            metric: None,
            queries,
            slots: vec![UNKNOWN; m],
            answer: vec![(u32::MAX, f64::NAN); m],
            prev_serial: Vec::new(),
            prev_coords: Vec::new(),
            disp: Vec::new(),
            moved: Vec::new(),
            added: Vec::new(),
            by_serial: Vec::new(),
            pending: Vec::new(),
            stats: CacheStats::default(),
        }
    }

    /// The same cache measuring with `metric` (over the `k` columns),
    /// for points searched under it; a Euclidean metric changes nothing.
    pub fn with_metric(mut self, metric: Option<Metric>) -> NearestCache {
        self.metric = metric.filter(|m| !m.is_euclidean() && m.dim() == self.k);
        self
    }

    /// Squared distance under the cache's metric.
    #[inline(always)]
    fn dist_sq(&self, a: &[f64], b: &[f64]) -> f64 {
        match &self.metric {
            Some(m) => m.sq_dist(a, b),
            None => sq_dist(a, b),
        }
    }

    /// Number of queries.
    pub fn len(&self) -> usize {
        self.slots.len()
    }

    /// Whether there is no query.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// Query `s`'s coordinates.
    pub fn query(&self, s: usize) -> &[f64] {
        &self.queries[s * self.k..(s + 1) * self.k]
    }

    /// A lower bound on the distance from query `s` to every point other
    /// than its answer, at the last update (-inf: none known).
    pub fn bound(&self, s: usize) -> f64 {
        self.slots[s].lb
    }

    /// What the last update did.
    pub fn stats(&self) -> CacheStats {
        self.stats
    }

    /// Per query, in order, `(id, squared distance)` of its nearest point at
    /// the last update: the answer of [`crate::index::Index::nearest`] over
    /// the same points, ties to the lower id.
    pub fn answer(&self) -> &[(u32, f64)] {
        &self.answer
    }

    /// Brings every answer up to date with the points `coords` (row-major,
    /// `k` columns, by id), whose identities are `serials` (see
    /// [`crate::graph::Network::serials`]). `search`, when given, is an exact
    /// nearest-two search over exactly these points (the network's own
    /// index); else the cache searches itself. With no point, every answer
    /// is `(u32::MAX, NaN)`.
    pub fn update(&mut self, coords: &[f64], serials: &[u64], search: Option<Search<'_>>) {
        let k = self.k;
        let n = serials.len();
        self.stats = CacheStats::default();
        if n == 0 || k == 0 {
            self.slots.fill(UNKNOWN);
            self.answer.fill((u32::MAX, f64::NAN));
            self.remember(coords, serials);
            return;
        }
        let rest = self.displacements(coords, serials);
        self.pending.clear();
        if self.added.len() > ADDED {
            // No slot can be kept (`keep` refuses them all): each query is
            // searched, without first measuring its old node.
            self.pending.extend(0..self.slots.len() as u32);
        } else {
            for s in 0..self.slots.len() {
                match self.keep(s, coords, serials, rest) {
                    Some((slot, sq)) => {
                        self.slots[s] = slot;
                        self.answer[s] = (slot.node, sq);
                    }
                    None => self.pending.push(s as u32),
                }
            }
        }
        self.stats.searched = self.pending.len();
        self.stats.kept = self.slots.len() - self.pending.len();
        self.search_pending(coords, serials, search);
        self.remember(coords, serials);
    }

    /// Each point's displacement since the last update (an upper bound;
    /// infinite for a new point); the new points in `self.added`, the
    /// `CHECKED` largest finite displacements, in decreasing order, in
    /// `self.moved`. Returns the largest of the others.
    fn displacements(&mut self, coords: &[f64], serials: &[u64]) -> f64 {
        let k = self.k;
        let n = serials.len();
        let prev_n = self.prev_serial.len();
        self.disp.clear();
        self.by_serial.clear();
        for (i, &serial) in serials.iter().enumerate() {
            let old = if i < prev_n && self.prev_serial[i] == serial {
                Some(i)
            } else {
                // Renamed by a removal, or new: look the serial up.
                if self.by_serial.is_empty() {
                    self.by_serial.extend(
                        self.prev_serial
                            .iter()
                            .enumerate()
                            .map(|(j, &s)| (s, j as u32)),
                    );
                    self.by_serial.sort_unstable();
                }
                self.by_serial
                    .binary_search_by_key(&serial, |&(s, _)| s)
                    .ok()
                    .map(|pos| self.by_serial[pos].1 as usize)
            };
            let d = match old {
                Some(j) => {
                    let sq = self.dist_sq(
                        &coords[i * k..(i + 1) * k],
                        &self.prev_coords[j * k..(j + 1) * k],
                    );
                    if sq == 0.0 {
                        0.0
                    } else if sq.is_nan() {
                        f64::INFINITY
                    } else {
                        sq.sqrt() * (1.0 + SLACK) + TINY
                    }
                }
                None => f64::INFINITY,
            };
            self.disp.push(d);
        }
        self.moved.clear();
        self.added.clear();
        for (i, &d) in self.disp.iter().enumerate() {
            if d == f64::INFINITY {
                self.added.push(i as u32);
            } else if d > 0.0 {
                self.moved.push((d, i as u32));
            }
        }
        let desc = |a: &(f64, u32), b: &(f64, u32)| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1));
        let mut rest = 0.0;
        if self.moved.len() > CHECKED {
            self.moved.select_nth_unstable_by(CHECKED, desc);
            rest = self.moved[CHECKED].0;
            self.moved.truncate(CHECKED);
        }
        self.moved.sort_unstable_by(desc);
        debug_assert!(self.disp.len() == n);
        rest
    }

    /// Query `s`'s slot when its old nearest node provably still is nearest,
    /// with the squared distance to it; `None` when it must be searched.
    fn keep(&self, s: usize, coords: &[f64], serials: &[u64], rest: f64) -> Option<(Slot, f64)> {
        let k = self.k;
        let slot = self.slots[s];
        let a = slot.node as usize;
        if a >= serials.len() || serials[a] != slot.serial {
            return None;
        }
        let q = &self.queries[s * k..(s + 1) * k];
        let sq = self.dist_sq(&coords[a * k..(a + 1) * k], q);
        let thresh = sq.sqrt() * (1.0 + MARGIN) + TINY;
        // Not `lb > thresh`: false for NaN as it should be. (More than
        // ADDED new points never get here: `update` searches them all.)
        if !above(slot.lb, thresh) {
            return None;
        }
        // Every unchecked node moved at most `rest`, every checked one at
        // least that: when even `rest` can bring a node near, the walk
        // below ends in a search whatever the checks find. Decided now,
        // before any of them.
        if !above((slot.lb - rest) * (1.0 - SLACK), thresh) {
            return None;
        }
        let mut lb = slot.lb;
        // Checked nodes compare squared distances: no root a check.
        let thresh_sq = thresh * thresh;
        let mut nearest_other_sq = f64::INFINITY;
        for &b in &self.added {
            let b = b as usize;
            let e_sq = self.dist_sq(&coords[b * k..(b + 1) * k], q) * (1.0 - SLACK);
            if !above(e_sq, thresh_sq) {
                return None;
            }
            nearest_other_sq = nearest_other_sq.min(e_sq);
        }
        // The common case: even the largest move cannot bring a node near.
        let most = self.moved.first().map_or(0.0, |m| m.0);
        let bound = (slot.lb - most) * (1.0 - SLACK);
        let mut unchecked = rest;
        let walk: &[(f64, u32)] = if bound > thresh {
            unchecked = most;
            &[]
        } else {
            &self.moved
        };
        for &(d, b) in walk {
            let b = b as usize;
            if b == a {
                continue;
            }
            let bound = (slot.lb - d) * (1.0 - SLACK);
            if bound > thresh {
                unchecked = d;
                break;
            }
            let e_sq = self.dist_sq(&coords[b * k..(b + 1) * k], q) * (1.0 - SLACK);
            if !above(e_sq, thresh_sq) {
                return None;
            }
            nearest_other_sq = nearest_other_sq.min(e_sq);
        }
        if nearest_other_sq.is_finite() {
            lb = lb.min(nearest_other_sq.sqrt() * (1.0 - SLACK));
        }
        if unchecked > 0.0 {
            let bound = (slot.lb - unchecked) * (1.0 - SLACK);
            if !above(bound, thresh) {
                return None;
            }
            lb = lb.min(bound);
        }
        Some((
            Slot {
                node: slot.node,
                serial: slot.serial,
                lb,
            },
            sq,
        ))
    }

    /// Searches the pending queries afresh.
    fn search_pending(&mut self, coords: &[f64], serials: &[u64], search: Option<Search<'_>>) {
        let k = self.k;
        let n = serials.len();
        if self.pending.is_empty() {
            return;
        }
        let grid = (search.is_none() && self.metric.is_none() && self.pending.len() > GRID_QUERIES)
            .then(|| Grid::build(coords, k));
        for &s in &self.pending {
            let s = s as usize;
            let q = &self.queries[s * k..(s + 1) * k];
            let found = if n == 1 {
                Some(NearestTwo {
                    first: 0,
                    first_sq: self.dist_sq(&coords[..k], q),
                    second: usize::MAX,
                    second_sq: f64::INFINITY,
                })
            } else if let Some(f) = search {
                f(q)
            } else if let Some(g) = &grid {
                g.nearest_two(coords, q)
            } else if let Some(m) = &self.metric {
                brute_nearest_two_metric(coords, m, q)
            } else {
                brute_nearest_two(coords, k, q)
            };
            let Some(nt) = found else {
                self.slots[s] = UNKNOWN;
                self.answer[s] = (u32::MAX, f64::NAN);
                continue;
            };
            let lb = if nt.second_sq.is_nan() {
                f64::NEG_INFINITY
            } else {
                nt.second_sq.sqrt() * (1.0 - SLACK) - TINY
            };
            self.slots[s] = Slot {
                node: nt.first as u32,
                serial: serials[nt.first],
                lb,
            };
            self.answer[s] = (nt.first as u32, nt.first_sq);
        }
    }

    fn remember(&mut self, coords: &[f64], serials: &[u64]) {
        self.prev_serial.clear();
        self.prev_serial.extend_from_slice(serials);
        self.prev_coords.clear();
        self.prev_coords.extend_from_slice(coords);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::graph::Network;
    use crate::index::Index;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// The naive twin: a fresh index over the points, every query searched.
    fn fresh(coords: &[f64], k: usize, queries: &[f64]) -> Vec<(u32, f64)> {
        let mut index = Index::new(k);
        for p in coords.chunks_exact(k) {
            index.push(p);
        }
        queries
            .chunks_exact(k)
            .map(|q| {
                index
                    .nearest(q)
                    .map_or((u32::MAX, f64::NAN), |(i, d)| (i as u32, d))
            })
            .collect()
    }

    fn same(a: &[(u32, f64)], b: &[(u32, f64)]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| x.0 == y.0 && x.1.to_bits() == y.1.to_bits())
    }

    /// A network whose nodes move (by steps of every size, some onto a
    /// lattice so that queries tie and sit on nodes), grow and shrink; the
    /// cache must give the fresh search's answer, bit for bit, every time.
    #[test]
    fn matches_a_fresh_search_on_a_moving_network() {
        for (k, seed, lattice) in [(2, 1, None), (2, 2, Some(0.25)), (3, 3, None), (1, 4, None)] {
            let mut r = Xoshiro256PlusPlus::seed_from_u64(seed);
            let snap = |v: f64| lattice.map_or(v, |s: f64| (v / s).round() * s);
            let mut net = Network::new(k, (0..k).collect());
            let point = |r: &mut Xoshiro256PlusPlus| -> Vec<f64> {
                (0..k).map(|_| snap(r.random_range(0.0..4.0))).collect()
            };
            for _ in 0..300 {
                let p = point(&mut r);
                net.add_node(&p, None);
            }
            // Queries: random points and copies of node positions.
            let mut queries: Vec<f64> = (0..300).flat_map(|_| point(&mut r)).collect();
            queries.extend_from_slice(&net.all_weights()[..20 * k]);
            let mut cache = NearestCache::new(queries.clone(), k);
            let (mut kept, mut searched) = (0, 0);
            for record in 0..60 {
                for _ in 0..20 {
                    let n = net.n_nodes();
                    let i = r.random_range(0..n);
                    match r.random_range(0..200) {
                        0 => {
                            let p = point(&mut r);
                            net.add_node(&p, None);
                        }
                        1 if n > 3 => net.remove_node(i),
                        2 => {
                            let p = point(&mut r);
                            net.set_weights(i, &p);
                        }
                        _ => {
                            let x = point(&mut r);
                            let rate = [1e-5, 1e-4, 1e-3][r.random_range(0..3)];
                            net.move_toward(i, &x, rate);
                        }
                    }
                }
                let search = |q: &[f64]| net.nearest_two(q);
                let own: Option<Search<'_>> = (record % 2 == 0).then_some(&search);
                cache.update(net.eta_coords(), net.serials(), own);
                let want = fresh(net.eta_coords(), k, &queries);
                assert!(same(cache.answer(), &want), "k {k}, record {record}");
                kept += cache.stats().kept;
                searched += cache.stats().searched;
            }
            // Both paths run: answers kept and answers searched afresh.
            assert!(
                4 * kept > kept + searched && searched > 0,
                "k {k}: kept {kept}, searched {searched}"
            );
        }
    }

    #[test]
    fn one_point_and_no_point() {
        let mut net = Network::new(2, vec![0, 1]);
        let mut cache = NearestCache::new(vec![1.0, 1.0, 3.0, 0.0], 2);
        cache.update(net.eta_coords(), net.serials(), None);
        assert!(cache
            .answer()
            .iter()
            .all(|&(i, d)| i == u32::MAX && d.is_nan()));
        net.add_node(&[0.0, 1.0], None);
        cache.update(net.eta_coords(), net.serials(), None);
        assert_eq!(cache.answer(), &[(0, 1.0), (0, 10.0)]);
        net.add_node(&[3.0, 0.5], None);
        cache.update(net.eta_coords(), net.serials(), None);
        assert_eq!(cache.answer(), &[(0, 1.0), (1, 0.25)]);
        net.remove_node(0);
        cache.update(net.eta_coords(), net.serials(), None);
        assert_eq!(cache.answer(), &[(0, 4.25), (0, 0.25)]);
    }
}
