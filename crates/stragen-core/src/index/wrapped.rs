//! The uniform grid under a metric with periodic axes (a full-circle joint):
//! along a periodic axis the period is cut into equal cells that ring
//! around, a point's cell comes from its value wrapped into the grid's
//! range, and the search's rings wrap modulo the cell count.
//!
//! Exact, as the Euclidean grid: every candidate is measured with the
//! metric's own [`Metric::sq_dist`] (the brute-force scan's numbers, so the
//! answer is the scan's bit for bit, ties to the lower id), and the search
//! stops only when the second-nearest is nearer than every cell not yet
//! visited. On a periodic axis a block of `2r + 1` cells around the query's
//! is an arc of the circle; a point off the arc is at least the distance
//! from the query to the nearer end of the arc away, the other way round
//! being longer. The bound is lowered by a slack far above the rounding of
//! wrapping a value, so that a point that rounding put in the next cell
//! cannot be missed.

use super::cells::Cells;
use super::{
    periods_of, ring_offsets, sq_dist_wrapped, BestTwo, Grid, NearestTwo, FAST_RINGS, MAX_CELLS,
    TARGET_PER_CELL,
};
use crate::geometry::{bounding_box, wrap_into, Metric};

/// A periodic axis of a grid: the period and the edge of its cells (the
/// period divided into `shape[a]` equal cells).
#[derive(Debug, Clone, Copy)]
pub(super) struct Ring {
    period: f64,
    cell: f64,
}

/// Relative slack of the stopping bound (rounding of wrapping is a few
/// ulps of the values' magnitude).
const SLACK: f64 = 1e-12;

impl Grid {
    /// A grid sized for the rows of `coords` (the metric's columns) that
    /// searches under `metric`: cells of about one point each,
    /// every row inserted with id = row. A periodic axis starts at the
    /// rows' smallest value and is cut into equal cells over one period.
    pub fn build_wrapped(coords: &[f64], metric: &Metric) -> Grid {
        let dim = metric.dim();
        let n = coords.len() / dim.max(1);
        let (lo, hi) = bounding_box(coords, dim);
        let periods: Vec<Option<f64>> = metric.topologies().iter().map(|t| t.period()).collect();
        // A periodic axis spans at most one period, whatever the values.
        let spread: Vec<f64> = (0..dim)
            .map(|a| {
                let e = hi[a] - lo[a];
                periods[a].map_or(e, |p| e.min(p))
            })
            .collect();
        let live: Vec<f64> = spread.iter().copied().filter(|e| *e > 0.0).collect();
        let cell = if live.is_empty() {
            1.0
        } else {
            let vol: f64 = live.iter().product();
            let cells_wanted = (n as f64 / TARGET_PER_CELL).max(1.0);
            (vol / cells_wanted).powf(1.0 / live.len() as f64)
        };
        let mut grid = Grid::new_wrapped(&lo, &hi, cell, metric);
        for (i, p) in coords.chunks_exact(dim.max(1)).enumerate() {
            grid.insert(i, p);
        }
        grid
    }

    /// An empty grid over the box `[lo, hi]` with cells of edge about
    /// `cell`, searching under `metric`: a linear axis as [`Grid::new`], a
    /// periodic axis `[lo, lo + period)` cut into `floor(period / cell)`
    /// equal cells (at least one). The cell is enlarged when the grid would
    /// need more than `MAX_CELLS`.
    pub fn new_wrapped(lo: &[f64], hi: &[f64], cell: f64, metric: &Metric) -> Grid {
        let dim = lo.len();
        let periods: Vec<Option<f64>> = metric.topologies().iter().map(|t| t.period()).collect();
        let extent: Vec<f64> = lo.iter().zip(hi).map(|(a, b)| (b - a).max(0.0)).collect();
        let mut cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            1.0
        };
        let linear_infinite = (0..dim).any(|a| periods[a].is_none() && !extent[a].is_finite());
        if linear_infinite || !lo.iter().all(|v| v.is_finite()) {
            // A box wider than f64 can measure: one cell, a plain scan.
            cell = f64::INFINITY;
        }
        let count = |a: usize, cell: f64| -> f64 {
            match periods[a] {
                Some(p) => (p / cell).floor().max(1.0),
                None => (extent[a] / cell).floor() + 1.0,
            }
        };
        while cell.is_finite() {
            let total: f64 = (0..dim).map(|a| count(a, cell)).product();
            if total <= MAX_CELLS as f64 {
                break;
            }
            cell *= 1.5;
        }
        let shape: Vec<usize> = (0..dim)
            .map(|a| {
                if cell.is_finite() {
                    count(a, cell) as usize
                } else {
                    1
                }
            })
            .collect();
        let rings = (0..dim)
            .map(|a| {
                periods[a].map(|period| Ring {
                    period,
                    cell: period / shape[a] as f64,
                })
            })
            .collect();
        let n_cells = shape.iter().product();
        Grid {
            dim,
            lo: lo.to_vec(),
            cell,
            cells: Cells::new(n_cells, dim),
            slot: Vec::new(),
            // For rings that wrap nowhere (the common case); the others
            // are walked by `for_wrapped_ring`.
            ring_offsets: ring_offsets(&shape),
            shape,
            rings,
            metric: Some(metric.clone()),
        }
    }

    /// The cell coordinate of value `x` on axis `a`, and the value the
    /// bounds measure from: on a periodic axis `x` wrapped into
    /// `[lo, lo + period)`, on a linear one `x` (clamped into the border
    /// cells, as [`Grid::new`]).
    #[inline(always)]
    fn wrapped_coord(&self, x: f64, a: usize) -> (usize, f64) {
        match self.rings[a] {
            Some(Ring { period, cell }) => {
                let w = wrap_into(x, self.lo[a], period);
                // w >= lo: truncation is floor (NaN casts to 0).
                let c = ((w - self.lo[a]) / cell) as usize;
                (c.min(self.shape[a] - 1), w)
            }
            None => {
                let c = (x - self.lo[a]) / self.cell;
                let c = if c <= 0.0 {
                    0
                } else {
                    (c as usize).min(self.shape[a] - 1)
                };
                (c, x)
            }
        }
    }

    /// The flat cell of point `p`.
    #[inline(never)]
    pub(super) fn wrapped_cell_of(&self, p: &[f64]) -> usize {
        let mut flat = 0;
        for (a, &x) in p.iter().enumerate().take(self.dim) {
            flat = flat * self.shape[a] + self.wrapped_coord(x, a).0;
        }
        flat
    }

    /// The cell `o` cells from cell `c` along axis `a` (modulo the cell
    /// count on a periodic axis, where `|o| < n`; `c + o` is in the grid on
    /// a linear one).
    #[inline(always)]
    fn step(&self, a: usize, c: usize, o: isize) -> usize {
        let v = c as isize + o;
        let n = self.shape[a] as isize;
        if v < 0 {
            (v + n) as usize
        } else if v >= n {
            (v - n) as usize
        } else {
            v as usize
        }
    }

    /// Calls `f(id)` for every id in the cells at ring `r` around cell
    /// `center`: the cells whose offset from it, taken per axis in the
    /// grid (on a periodic axis, the offset of least size, each cell once),
    /// has largest size `r`. Returns false when no cell is at ring `r`
    /// (every cell was at a smaller ring).
    #[inline(always)]
    fn for_wrapped_ring<const K: usize>(
        &self,
        center: &[usize; K],
        r: usize,
        mut f: impl FnMut(usize),
    ) -> bool {
        let ri = r as isize;
        let mut lo = [0isize; K];
        let mut hi = [0isize; K];
        let mut any = r == 0;
        for a in 0..K {
            let (n, c) = (self.shape[a], center[a]);
            let (l, h) = match self.rings[a] {
                // n cells: offsets -(n - 1) / 2 ..= n / 2 name each once.
                Some(_) => (r.min((n - 1) / 2), r.min(n / 2)),
                None => (r.min(c), r.min(n - 1 - c)),
            };
            lo[a] = -(l as isize);
            hi[a] = h as isize;
            any |= l == r || h == r;
        }
        if !any {
            return false;
        }
        let last = K - 1;
        let row_len = self.shape[last];
        let mut cur = lo;
        loop {
            let mut base = 0;
            let mut outer_on_ring = false;
            for a in 0..last {
                base = base * self.shape[a] + self.step(a, center[a], cur[a]);
                outer_on_ring |= cur[a].abs() == ri;
            }
            base *= row_len;
            let c = center[last];
            if r == 0 || outer_on_ring {
                for o in lo[last]..=hi[last] {
                    self.cells.for_each_id(base + self.step(last, c, o), &mut f);
                }
            } else {
                // Only the ends of the run are on the ring; they are
                // distinct cells (the offsets name each cell once).
                if lo[last] == -ri {
                    self.cells
                        .for_each_id(base + self.step(last, c, -ri), &mut f);
                }
                if hi[last] == ri {
                    self.cells
                        .for_each_id(base + self.step(last, c, ri), &mut f);
                }
            }
            let mut a = last;
            loop {
                if a == 0 {
                    return true;
                }
                a -= 1;
                if cur[a] < hi[a] {
                    cur[a] += 1;
                    break;
                }
                cur[a] = lo[a];
            }
        }
    }

    /// A lower bound on the distance from the query (`x`: its values as
    /// [`Grid::wrapped_coord`] gives them) to every point outside the block
    /// of cells within ring `r` of `center`; infinite when the block covers
    /// the grid.
    #[inline(always)]
    fn wrapped_gap<const K: usize>(
        &self,
        x: &[f64; K],
        center: &[usize; K],
        r: usize,
        slack: f64,
    ) -> f64 {
        let mut gap = f64::INFINITY;
        for a in 0..K {
            let (n, c) = (self.shape[a], center[a]);
            match self.rings[a] {
                Some(Ring { cell, .. }) => {
                    if 2 * r + 1 < n {
                        let lower = self.lo[a] + (c as f64 - r as f64) * cell;
                        let upper = self.lo[a] + (c + r + 1) as f64 * cell;
                        gap = gap.min(x[a] - lower).min(upper - x[a]);
                    }
                }
                None => {
                    if c > r {
                        let lower = self.lo[a] + (c - r) as f64 * self.cell;
                        gap = gap.min(x[a] - lower);
                    }
                    if c + r < n - 1 {
                        let upper = self.lo[a] + (c + r + 1) as f64 * self.cell;
                        gap = gap.min(upper - x[a]);
                    }
                }
            }
        }
        (gap - slack).max(0.0)
    }

    /// Exact nearest two of `q` under `metric` (the grid's).
    pub(super) fn nearest_two_wrapped(
        &self,
        coords: &[f64],
        q: &[f64],
        metric: &Metric,
    ) -> Option<NearestTwo> {
        match self.dim {
            1 => self.nearest_two_wrapped_k::<1>(coords, q, metric),
            2 => self.nearest_two_wrapped_k::<2>(coords, q, metric),
            3 => self.nearest_two_wrapped_k::<3>(coords, q, metric),
            4 => self.nearest_two_wrapped_k::<4>(coords, q, metric),
            _ => super::brute_nearest_two_metric(coords, metric, q),
        }
    }

    fn nearest_two_wrapped_k<const K: usize>(
        &self,
        coords: &[f64],
        q: &[f64],
        metric: &Metric,
    ) -> Option<NearestTwo> {
        let q: &[f64; K] = q.first_chunk()?;
        let mut center = [0usize; K];
        let mut x = [0.0; K];
        // The magnitude of the values the bounds are computed from.
        let mut scale = 0.0f64;
        for a in 0..K {
            (center[a], x[a]) = self.wrapped_coord(q[a], a);
            let span = self.rings[a].map_or(self.cell, |ring| ring.period);
            scale = scale.max(self.lo[a].abs() + q[a].abs() + span);
        }
        let slack = SLACK * scale;
        let periods = periods_of::<K>(metric);
        let sq_dist = |p: &[f64; K]| sq_dist_wrapped(p, q, &periods);
        let mut best = BestTwo::EMPTY;
        let flat = center
            .iter()
            .zip(&self.shape)
            .fold(0, |f, (&c, &n)| f * n + c);
        let mut r = 0;
        loop {
            if r <= FAST_RINGS && (0..K).all(|a| center[a] >= r && center[a] + r < self.shape[a]) {
                // The ring wraps nowhere and lies inside the grid: its cells
                // are the unwrapped ring's, walked by precomputed offsets.
                for &off in &self.ring_offsets[r] {
                    self.cells
                        .for_each_id((flat as isize + off) as usize, |id| {
                            if let Some(p) = coords[id * K..].first_chunk::<K>() {
                                best.offer(sq_dist(p), id);
                            }
                        });
                }
            } else {
                let any = self.for_wrapped_ring(&center, r, |id| {
                    if let Some(p) = coords[id * K..].first_chunk::<K>() {
                        best.offer(sq_dist(p), id);
                    }
                });
                if !any {
                    return best.result();
                }
            }
            let gap = self.wrapped_gap(&x, &center, r, slack);
            // Unseen points are at least `gap` away; the margin keeps
            // rounding from hiding an exact tie with a lower id.
            if gap.is_infinite() || best.d2 < gap * gap * (1.0 - 1e-9) {
                return best.result();
            }
            r += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Topology;
    use crate::index::{brute_nearest_two_metric, Index, GRID_MIN_POINTS};
    use rand::{Rng as _, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;
    use std::f64::consts::TAU;

    /// A metric over `periods.len()` columns, periodic where given.
    fn metric_of(periods: &[Option<f64>]) -> Metric {
        Metric::new(
            periods
                .iter()
                .map(|p| p.map_or(Topology::Linear, |t| Topology::periodic(t).unwrap()))
                .collect(),
        )
    }

    /// Random rows over `periods`: a periodic column in `[lo, lo + period)`
    /// with some rows exactly at `lo` and just below `lo + period`; a linear
    /// one in `[-3, 5)`; values snapped to a lattice when `step` is given
    /// (many exact ties).
    fn rows(
        n: usize,
        periods: &[Option<f64>],
        lo: f64,
        step: Option<f64>,
        r: &mut Xoshiro256PlusPlus,
    ) -> Vec<f64> {
        let mut out = Vec::with_capacity(n * periods.len());
        for i in 0..n {
            for p in periods {
                let v = match p {
                    Some(t) => match i % 17 {
                        0 => lo,
                        1 => (lo + t).next_down(),
                        _ => lo + r.random_range(0.0..*t),
                    },
                    None => r.random_range(-3.0..5.0),
                };
                out.push(step.map_or(v, |s| (v / s).round() * s));
            }
        }
        out
    }

    fn cases() -> Vec<Vec<Option<f64>>> {
        vec![
            vec![Some(TAU)],
            vec![Some(0.7)],
            vec![None, Some(TAU)],
            vec![Some(TAU), Some(TAU)],
            vec![Some(2.5), None, Some(1.3)],
            vec![Some(TAU), Some(TAU), Some(TAU), None],
            vec![Some(0.3), Some(5.0), None, None],
        ]
    }

    #[test]
    fn the_wrapped_grid_matches_the_brute_force_scan() {
        let mut r = Xoshiro256PlusPlus::seed_from_u64(17);
        for periods in cases() {
            let metric = metric_of(&periods);
            for (n, lo, step) in [
                (300, -std::f64::consts::PI, None),
                (2000, 0.0, None),
                (500, 1.0, Some(0.25)),
                (40, -1.0, None),
            ] {
                let pts = rows(n, &periods, lo, step, &mut r);
                let grid = Grid::build_wrapped(&pts, &metric);
                // Periods that are no multiple of the cells: the ring's cells
                // are the period cut in equal parts, not the linear edge.
                for (a, ring) in grid.rings.iter().enumerate() {
                    if let (Some(ring), Some(p)) = (ring, periods[a]) {
                        assert!((ring.cell * grid.shape[a] as f64 - p).abs() < 1e-12 * p);
                    }
                }
                let mut queries = rows(400, &periods, lo, step, &mut r);
                // Queries a few periods away from the range, and far out.
                for (k, v) in queries.iter_mut().enumerate() {
                    if let Some(t) = periods[k % periods.len()] {
                        *v += t * [0.0, 1.0, -1.0, 3.0, -7.0][k % 5];
                    }
                }
                queries.extend(vec![1e3; periods.len()]);
                queries.extend(vec![-40.0; periods.len()]);
                let k = periods.len();
                for q in queries.chunks_exact(k) {
                    let want = brute_nearest_two_metric(&pts, &metric, q).unwrap();
                    assert_eq!(
                        grid.nearest_two(&pts, q),
                        Some(want),
                        "periods {periods:?}, n {n}, q {q:?}"
                    );
                    // The scan's numbers are the metric's own.
                    let at = |i: usize| &pts[i * k..(i + 1) * k];
                    assert_eq!(
                        want.first_sq.to_bits(),
                        metric.sq_dist(at(want.first), q).to_bits()
                    );
                    assert_eq!(
                        want.second_sq.to_bits(),
                        metric.sq_dist(at(want.second), q).to_bits()
                    );
                }
            }
        }
    }

    #[test]
    fn a_wrapped_index_follows_moves_inserts_and_removals() {
        let mut r = Xoshiro256PlusPlus::seed_from_u64(23);
        for periods in cases() {
            let metric = metric_of(&periods);
            let mut fast = Index::with_metric(metric.clone());
            let mut slow = Index::with_metric(metric.clone()).without_grid();
            for step in 0..3000 {
                let p = rows(1, &periods, -1.0, None, &mut r);
                match r.random_range(0..10) {
                    0..=4 => {
                        fast.push(&p);
                        slow.push(&p);
                    }
                    5..=7 if !fast.is_empty() => {
                        let id = r.random_range(0..fast.len());
                        fast.set(id, &p);
                        slow.set(id, &p);
                    }
                    8 if !fast.is_empty() => {
                        let id = r.random_range(0..fast.len());
                        fast.swap_remove(id);
                        slow.swap_remove(id);
                    }
                    _ => {}
                }
                let q = rows(1, &periods, -1.0, None, &mut r);
                assert_eq!(
                    fast.nearest_two(&q),
                    slow.nearest_two(&q),
                    "{periods:?}, step {step}"
                );
            }
            assert!(fast.len() > GRID_MIN_POINTS && fast.uses_grid() && !slow.uses_grid());
        }
    }

    #[test]
    fn degenerate_wrapped_grids_stay_exact() {
        let metric = metric_of(&[Some(TAU), None]);
        // Every point on one spot, a period of one cell, a huge linear box.
        let same = vec![0.5; 2 * 100];
        let far = [0.0, -1.7e308, 1.0, 1.7e308, 2.0, 0.0];
        let few = [0.0, 0.0, 3.0, 0.0, -3.0, 0.0];
        for pts in [&same[..], &far[..], &few[..]] {
            let grid = Grid::build_wrapped(pts, &metric);
            for q in [[0.5, 0.5], [3.1, 0.0], [-3.1, 1e10], [100.0, -5.0]] {
                assert_eq!(
                    grid.nearest_two(pts, &q),
                    brute_nearest_two_metric(pts, &metric, &q),
                    "{q:?}"
                );
            }
        }
        let tiny = Grid::new_wrapped(&[0.0, 0.0], &[1.0, 1.0], 10.0, &metric);
        assert_eq!(tiny.shape, vec![1, 1]);
    }
}
