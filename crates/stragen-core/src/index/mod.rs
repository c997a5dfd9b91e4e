//! Exact nearest-two search over a few columns (the eta group), for a set of
//! points that grows, shrinks and moves: the nodes of a growing network.
//!
//! [`Index`] keeps the points' coordinates in one row-major buffer. Over 1
//! to [`GRID_MAX_DIM`] Euclidean columns it answers, while the set is small,
//! with a vector brute-force scan ([`BlockScan`], `index/scan.rs`: a second
//! copy of the coordinates in blocks, AVX2 when the CPU has it), and from
//! [`scan_max_points`] on (64 to 1536 points by column count and vector
//! width; docs/design.md, "Maps in 1 to 4 dimensions") it maintains
//! instead a uniform [`Grid`], whose cells hold their points in place
//! (`index/cells.rs`), and searches it ring by ring, four points at a time
//! (`index/lanes.rs`), with an exact stopping radius. Over
//! [`TREE_MIN_DIM`] to [`TREE_MAX_DIM`] Euclidean columns (a 7-joint arm's
//! angles), where a grid pays `3^d` cells a ring, it maintains instead a
//! loose k-d tree ([`BoxTree`], `index/tree.rs`) past [`TREE_MIN_POINTS`]
//! points: boxes that only grow as points move, so that a move inside its
//! leaf's box costs a copy (docs/design.md, "Maps in 5 to 8 dimensions").
//! All answer with the same winner and second: ties go to the lower id, and
//! distances are computed by the one function [`crate::geometry::sq_dist`]
//! (or its sum term for term).
//!
//! Under a metric with a periodic column ([`Index::with_metric`]) distances
//! are [`Metric::sq_dist`] (the shorter arc), and the grid's cells ring
//! around each periodic axis (`index/wrapped.rs`): still exact, the brute-force
//! scan's answer bit for bit. Such an index scans (scalar) below
//! [`GRID_MIN_POINTS`], and over more than [`GRID_MAX_DIM`] columns.

mod cells;
mod lanes;
pub(crate) mod scan;
mod tree;
mod wrapped;

pub use scan::{scan_max_points, BlockScan, Width, SCAN_MAX_DIM};
pub use tree::{BoxTree, TREE_MAX_DIM, TREE_MIN_DIM};

/// Below this many points a wrapped index (a periodic column) scans rather
/// than keep a grid (measured with `cargo bench --bench index`; see the
/// README); a Euclidean one hands over at [`scan_max_points`] instead.
pub const GRID_MIN_POINTS: usize = 64;
/// Above this many columns a grid pays 3^d cells a ring; the loose k-d
/// tree (`index/tree.rs`) or the scan instead.
pub const GRID_MAX_DIM: usize = 4;
/// Below this many points the scan beats the loose k-d tree (measured with
/// `cargo bench --bench index -- nearest_two_high`).
pub const TREE_MIN_POINTS: usize = 32;
use crate::geometry::{bounding_box, sq_dist, Metric};
use cells::Cells;
use lanes::{LaneSet, Lanes};

/// Target number of points per grid cell (1 measured fastest on the two-link
/// run, `cargo bench --bench stragen`).
const TARGET_PER_CELL: f64 = 1.0;
/// Upper bound on the number of cells of one grid.
const MAX_CELLS: usize = 1 << 22;

/// The nearest and second-nearest points of a query, with squared distances.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NearestTwo {
    /// Id of the nearest point.
    pub first: usize,
    /// Squared distance to it.
    pub first_sq: f64,
    /// Id of the second-nearest point.
    pub second: usize,
    /// Squared distance to it.
    pub second_sq: f64,
}

/// Running best two under the order (distance, id).
#[derive(Debug, Clone, Copy)]
struct BestTwo {
    d1: f64,
    i1: usize,
    d2: f64,
    i2: usize,
}

impl BestTwo {
    const EMPTY: BestTwo = BestTwo {
        d1: f64::INFINITY,
        i1: usize::MAX,
        d2: f64::INFINITY,
        i2: usize::MAX,
    };

    #[inline(always)]
    fn offer(&mut self, d: f64, i: usize) {
        if d < self.d2 || (d == self.d2 && i < self.i2) {
            if d < self.d1 || (d == self.d1 && i < self.i1) {
                self.d2 = self.d1;
                self.i2 = self.i1;
                self.d1 = d;
                self.i1 = i;
            } else {
                self.d2 = d;
                self.i2 = i;
            }
        }
    }

    fn result(self) -> Option<NearestTwo> {
        (self.i2 != usize::MAX).then_some(NearestTwo {
            first: self.i1,
            first_sq: self.d1,
            second: self.i2,
            second_sq: self.d2,
        })
    }
}

/// Brute-force nearest two of `q` among the rows of `coords` (`dim` columns).
/// The naive twin of the grid search. `None` with fewer than two points.
pub fn brute_nearest_two(coords: &[f64], dim: usize, q: &[f64]) -> Option<NearestTwo> {
    fn scan<const K: usize>(coords: &[f64], q: &[f64]) -> Option<NearestTwo> {
        let q: &[f64; K] = q.first_chunk()?;
        let mut best = BestTwo::EMPTY;
        for (i, p) in coords.chunks_exact(K).enumerate() {
            if let Some(p) = p.first_chunk::<K>() {
                best.offer(sq_dist(p, q), i);
            }
        }
        best.result()
    }
    match dim {
        1 => scan::<1>(coords, q),
        2 => scan::<2>(coords, q),
        3 => scan::<3>(coords, q),
        4 => scan::<4>(coords, q),
        _ => {
            let mut best = BestTwo::EMPTY;
            for (i, p) in coords.chunks_exact(dim).enumerate() {
                best.offer(sq_dist(p, q), i);
            }
            best.result()
        }
    }
}

/// Brute-force nearest two of `q` under `metric` (ties to the lower id):
/// the search of a non-Euclidean [`Index`]. `None` with fewer than two points.
pub fn brute_nearest_two_metric(coords: &[f64], metric: &Metric, q: &[f64]) -> Option<NearestTwo> {
    fn scan<const K: usize>(coords: &[f64], metric: &Metric, q: &[f64]) -> Option<NearestTwo> {
        let q: &[f64; K] = q.first_chunk()?;
        let periods = periods_of::<K>(metric);
        let mut best = BestTwo::EMPTY;
        for (i, p) in coords.chunks_exact(K).enumerate() {
            if let Some(p) = p.first_chunk::<K>() {
                best.offer(sq_dist_wrapped(p, q, &periods), i);
            }
        }
        best.result()
    }
    let dim = metric.dim();
    match dim {
        0 => None,
        1 => scan::<1>(coords, metric, q),
        2 => scan::<2>(coords, metric, q),
        3 => scan::<3>(coords, metric, q),
        4 => scan::<4>(coords, metric, q),
        _ => {
            let mut best = BestTwo::EMPTY;
            for (i, p) in coords.chunks_exact(dim).enumerate() {
                best.offer(metric.sq_dist(p, q), i);
            }
            best.result()
        }
    }
}

/// The metric's periods (0 on a line) in an array, for
/// [`sq_dist_wrapped`]; `K` is the metric's dimension.
#[inline(always)]
fn periods_of<const K: usize>(metric: &Metric) -> [f64; K] {
    let mut periods = [0.0; K];
    for (slot, t) in periods.iter_mut().zip(metric.topologies()) {
        *slot = t.period().unwrap_or(0.0);
    }
    periods
}

/// [`Metric::sq_dist`] with the periods in an array (0 on a line): the same
/// sum, term for term, without the lookups (checked in the tests).
#[inline(always)]
fn sq_dist_wrapped<const K: usize>(p: &[f64; K], q: &[f64; K], periods: &[f64; K]) -> f64 {
    let mut s = 0.0;
    for a in 0..K {
        let d = p[a] - q[a];
        let d = if periods[a] > 0.0 {
            crate::geometry::wrap(d, periods[a])
        } else {
            d
        };
        s += d * d;
    }
    s
}

/// Brute-force nearest point of `q`: `(id, squared distance)`.
pub fn brute_nearest(coords: &[f64], dim: usize, q: &[f64]) -> Option<(usize, f64)> {
    let mut best: Option<(usize, f64)> = None;
    for (i, p) in coords.chunks_exact(dim).enumerate() {
        let d = sq_dist(p, q);
        if best.is_none_or(|(_, bd)| d < bd) {
            best = Some((i, d));
        }
    }
    best
}

/// What a grid query has seen: its lanes' best over the cells' buckets,
/// and the best two of the points spilled past them.
struct Seen<'a, const K: usize, L> {
    cells: &'a Cells,
    q: &'a [f64; K],
    any_spill: bool,
    lanes: L,
    spilled: BestTwo,
}

impl<'a, const K: usize, L: LaneSet> Seen<'a, K, L> {
    #[inline(always)]
    fn new(cells: &'a Cells, q: &'a [f64; K]) -> Self {
        Seen {
            cells,
            q,
            any_spill: cells.any_spill(),
            lanes: L::EMPTY,
            spilled: BestTwo::EMPTY,
        }
    }

    /// Takes in the points of cell `c`.
    #[inline(always)]
    fn cell(&mut self, c: usize) {
        let b = self.cells.bucket(c);
        self.lanes
            .visit::<K>(self.cells.slots_of::<K>(b), self.q, b);
        if self.any_spill {
            let (q, spilled) = (self.q, &mut self.spilled);
            self.cells
                .for_spilled(c, |id, p| spilled.offer(sq_dist(p, q), id));
        }
    }
}

/// A uniform grid of cells over a box, each holding its points' ids and a
/// copy of their coordinates (`index/cells.rs`).
/// Points outside the box are clamped into its border cells, which keeps the
/// search exact (the stopping bound treats border cells as unbounded).
#[derive(Debug, Clone)]
pub struct Grid {
    dim: usize,
    lo: Vec<f64>,
    cell: f64,
    shape: Vec<usize>,
    cells: Cells,
    /// For each id: its cell and its position in that cell.
    slot: Vec<(u32, u32)>,
    /// Flat-index offsets of the cells of rings 0..=FAST_RINGS, for queries
    /// whose ring lies wholly inside the grid (no bounds checks needed).
    ring_offsets: Vec<Vec<isize>>,
    /// Per axis: `Some` on a periodic axis of the grid's metric, whose cells
    /// ring around (`index/wrapped.rs`); `None` on a linear one.
    rings: Vec<Option<wrapped::Ring>>,
    /// The search's metric when an axis is periodic; `None`: Euclidean.
    metric: Option<Metric>,
}

/// Rings searched through precomputed offsets.
const FAST_RINGS: usize = 2;

/// Flat offsets of every cell at each Chebyshev ring 0..=FAST_RINGS.
fn ring_offsets(shape: &[usize]) -> Vec<Vec<isize>> {
    let dim = shape.len();
    let mut rings = vec![Vec::new(); FAST_RINGS + 1];
    if dim == 0 || dim > GRID_MAX_DIM {
        return rings;
    }
    let span = 2 * FAST_RINGS + 1;
    for code in 0..span.pow(dim as u32) {
        let mut rest = code;
        let (mut flat, mut ring) = (0isize, 0usize);
        for &extent in shape {
            let o = (rest % span) as isize - FAST_RINGS as isize;
            rest /= span;
            flat = flat * extent as isize + o;
            ring = ring.max(o.unsigned_abs());
        }
        rings[ring].push(flat);
    }
    rings
}

impl Grid {
    /// An empty grid over the box `[lo, hi]` with cells of edge `cell`.
    /// The cell is enlarged when the box would need more than `MAX_CELLS`.
    pub fn new(lo: &[f64], hi: &[f64], cell: f64) -> Grid {
        let dim = lo.len();
        let extent: Vec<f64> = lo.iter().zip(hi).map(|(a, b)| (b - a).max(0.0)).collect();
        let mut cell = if cell.is_finite() && cell > 0.0 {
            cell
        } else {
            1.0
        };
        if extent.iter().any(|e| !e.is_finite()) {
            // A box wider than f64 can measure: one cell, a plain scan.
            cell = f64::INFINITY;
        }
        while cell.is_finite() {
            let total = extent
                .iter()
                .map(|e| (e / cell).floor() + 1.0)
                .product::<f64>();
            if total <= MAX_CELLS as f64 {
                break;
            }
            cell *= 1.5;
        }
        let shape: Vec<usize> = extent
            .iter()
            .map(|e| (e / cell).floor() as usize + 1)
            .collect();
        let n_cells = shape.iter().product();
        Grid {
            dim,
            lo: lo.to_vec(),
            cell,
            cells: Cells::new(n_cells, dim),
            slot: Vec::new(),
            ring_offsets: ring_offsets(&shape),
            shape,
            rings: vec![None; dim],
            metric: None,
        }
    }

    /// A grid sized for the rows of `coords`: their bounding box, cells
    /// holding about two points each, every row inserted with id = row.
    pub fn build(coords: &[f64], dim: usize) -> Grid {
        let n = coords.len() / dim.max(1);
        let (lo, hi) = bounding_box(coords, dim);
        // Volume over the axes with extent; constant axes get one cell.
        let spread: Vec<f64> = lo.iter().zip(&hi).map(|(a, b)| b - a).collect();
        let live: Vec<f64> = spread.iter().copied().filter(|e| *e > 0.0).collect();
        let cell = if live.is_empty() {
            1.0
        } else {
            let vol: f64 = live.iter().product();
            let cells_wanted = (n as f64 / TARGET_PER_CELL).max(1.0);
            (vol / cells_wanted).powf(1.0 / live.len() as f64)
        };
        let mut grid = Grid::new(&lo, &hi, cell);
        for (i, p) in coords.chunks_exact(dim).enumerate() {
            grid.insert(i, p);
        }
        grid
    }

    /// Edge length of a cell.
    pub fn cell_size(&self) -> f64 {
        self.cell
    }

    #[inline(always)]
    fn cell_coord(&self, p: &[f64], axis: usize) -> usize {
        cell_index(p[axis], self.lo[axis], self.cell, self.shape[axis])
    }

    #[inline]
    fn cell_of(&self, p: &[f64]) -> usize {
        if self.metric.is_some() {
            return self.wrapped_cell_of(p);
        }
        let mut flat = 0;
        for a in 0..self.dim {
            flat = flat * self.shape[a] + self.cell_coord(p, a);
        }
        flat
    }

    /// [`Grid::cell_of`] for a point of the grid's `K` columns.
    #[inline(always)]
    fn cell_of_fixed<const K: usize>(&self, p: &[f64; K]) -> usize {
        if self.metric.is_some() {
            return self.wrapped_cell_of(p);
        }
        let (Some(lo), Some(shape)) = (self.lo.first_chunk::<K>(), self.shape.first_chunk::<K>())
        else {
            return self.cell_of(p);
        };
        let mut flat = 0;
        for a in 0..K {
            flat = flat * shape[a] + cell_index(p[a], lo[a], self.cell, shape[a]);
        }
        flat
    }

    /// Adds id `id` (ids must be added as 0, 1, 2, ... or re-added after
    /// removal) at position `p`.
    pub fn insert(&mut self, id: usize, p: &[f64]) {
        let c = self.cell_of(p);
        if self.slot.len() <= id {
            self.slot.resize(id + 1, (u32::MAX, u32::MAX));
        }
        let pos = self.cells.push(c, id, p);
        self.slot[id] = (c as u32, pos as u32);
    }

    /// Takes id `id` out of its cell.
    pub fn remove(&mut self, id: usize) {
        let (c, pos) = self.slot[id];
        if let Some(moved) = self.cells.remove(c as usize, pos as usize) {
            self.slot[moved].1 = pos;
        }
        self.slot[id] = (u32::MAX, u32::MAX);
    }

    /// Records that id `id` now sits at `p`: its copy in its cell, or a
    /// move to another cell.
    #[inline]
    pub fn update(&mut self, id: usize, p: &[f64]) {
        let (c, pos) = self.slot[id];
        if self.cell_of(p) as u32 != c {
            self.remove(id);
            self.insert(id, p);
        } else {
            self.cells.set(c as usize, pos as usize, p);
        }
    }

    /// [`Grid::update`] for a point of the grid's `K` columns.
    #[inline(always)]
    pub fn update_fixed<const K: usize>(&mut self, id: usize, p: &[f64; K]) {
        let (c, pos) = self.slot[id];
        if self.cell_of_fixed(p) as u32 != c {
            self.remove(id);
            self.insert(id, p);
        } else {
            self.cells.set_fixed(c as usize, pos as usize, p);
        }
    }

    /// Asks the CPU for what a move of point `id` reads: where it lies.
    #[inline]
    pub fn prefetch_point(&self, id: usize) {
        if let Some(at) = self.slot.get(id) {
            crate::prefetch::prefetch(at);
        }
    }

    /// Renames id `from` to `to` (`to` must be free): the swap-remove fix-up.
    pub fn rename(&mut self, from: usize, to: usize) {
        let (c, pos) = self.slot[from];
        self.cells.rename(c as usize, pos as usize, to);
        self.slot[to] = (c, pos);
        self.slot[from] = (u32::MAX, u32::MAX);
    }

    /// Drops the slot table to `n` ids (after the last id was removed).
    pub fn truncate(&mut self, n: usize) {
        self.slot.truncate(n);
    }

    /// Calls `f(cell)` for every cell at Chebyshev ring `r` around cell
    /// `center`. Returns false when the ring lies wholly outside the
    /// grid. The last axis is walked as a run of consecutive cells: the whole
    /// run when another axis sits on the ring, else only its two ends.
    #[inline(always)]
    fn for_ring<const K: usize>(
        &self,
        center: &[usize; K],
        r: usize,
        mut f: impl FnMut(usize),
    ) -> bool {
        let mut lo = [0usize; K];
        let mut hi = [0usize; K];
        let mut any = r == 0;
        for a in 0..K {
            lo[a] = center[a].saturating_sub(r);
            hi[a] = (center[a] + r).min(self.shape[a] - 1);
            any |= center[a] >= r || center[a] + r < self.shape[a];
        }
        if !any {
            return false;
        }
        let last = K - 1;
        let row_len = self.shape[last];
        let mut cur = lo;
        loop {
            // Flat index of the start of this run along the last axis.
            let mut base = 0;
            let mut outer_on_ring = false;
            for a in 0..last {
                base = base * self.shape[a] + cur[a];
                outer_on_ring |= center[a].abs_diff(cur[a]) == r;
            }
            base *= row_len;
            // The whole run, or its two ends; one call of `f`, which the
            // compiler then inlines.
            let c = center[last];
            let (start, step, count) = if r == 0 || outer_on_ring {
                (lo[last], 1, hi[last] + 1 - lo[last])
            } else if c < r {
                (c + r, 1, usize::from(c + r < row_len))
            } else {
                (c - r, 2 * r, 1 + usize::from(c + r < row_len))
            };
            for k in 0..count {
                f(base + start + k * step);
            }
            // Advance the odometer over the outer axes.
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

    /// Distance from `q` to the outside of the block of cells within ring `r`
    /// of `center`; infinite when the block covers the whole grid.
    #[inline(always)]
    fn covered_gap<const K: usize>(&self, q: &[f64; K], center: &[usize; K], r: usize) -> f64 {
        let mut gap = f64::INFINITY;
        // Cell numbers through i64, as in `cell_index`: the same values, one
        // conversion each.
        for a in 0..K {
            if center[a] > r {
                let lower = self.lo[a] + (center[a] - r) as i64 as f64 * self.cell;
                gap = gap.min(q[a] - lower);
            }
            if center[a] + r < self.shape[a] - 1 {
                let upper = self.lo[a] + (center[a] + r + 1) as i64 as f64 * self.cell;
                gap = gap.min(upper - q[a]);
            }
        }
        gap.max(0.0)
    }

    #[inline(always)]
    fn center<const K: usize>(&self, q: &[f64; K]) -> [usize; K] {
        let mut c = [0usize; K];
        for (a, slot) in c.iter_mut().enumerate() {
            *slot = self.cell_coord(q, a);
        }
        c
    }

    /// The flat-index offsets of ring `r`'s cells around `center` when the
    /// ring lies inside the grid and they were precomputed.
    #[inline(always)]
    fn inner_ring<const K: usize>(&self, center: &[usize; K], r: usize) -> Option<&[isize]> {
        (r <= FAST_RINGS && (0..K).all(|a| center[a] >= r && center[a] + r < self.shape[a]))
            .then(|| self.ring_offsets[r].as_slice())
    }

    fn nearest_two_k<const K: usize>(&self, q: &[f64]) -> Option<NearestTwo> {
        #[cfg(target_arch = "x86_64")]
        if Width::chosen().runs_avx2() {
            // SAFETY: the CPU has AVX2 (`runs_avx2` checked it).
            return unsafe { self.nearest_two_avx2::<K>(q) };
        }
        self.nearest_two_lanes::<K, Lanes>(q)
    }

    /// [`Grid::nearest_two_lanes`] on AVX2 registers.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn nearest_two_avx2<const K: usize>(&self, q: &[f64]) -> Option<NearestTwo> {
        self.nearest_two_lanes::<K, lanes::avx2::Lanes>(q)
    }

    /// Ring by ring around the query's cell, each cell's bucket taken in
    /// lane by lane (`index/lanes.rs`), until no unseen point can be within
    /// the second distance so far.
    #[inline(always)]
    fn nearest_two_lanes<const K: usize, L: LaneSet>(&self, q: &[f64]) -> Option<NearestTwo> {
        let q: &[f64; K] = q.first_chunk()?;
        let center = self.center(q);
        let flat = center
            .iter()
            .zip(&self.shape)
            .fold(0, |f, (&c, &n)| f * n + c) as isize;
        let mut seen = Seen::<K, L>::new(&self.cells, q);
        let mut r = 0;
        loop {
            // The ring's cells by their offsets when it lies inside the grid
            // (no closure there: the lanes stay in registers).
            let inside = match self.inner_ring(&center, r) {
                Some(offsets) => {
                    for &off in offsets {
                        seen.cell((flat + off) as usize);
                    }
                    true
                }
                None => self.for_ring(&center, r, |c| seen.cell(c)),
            };
            if r == 0 && inside {
                // About one point a cell: the query's cell alone seldom
                // decides, and a later stop is as exact.
                r = 1;
                continue;
            }
            let lanes = seen.lanes.values();
            let cut = lanes.second(&seen.spilled);
            let gap = self.covered_gap(q, &center, r);
            // Unseen points are at least `gap` away; the margin keeps rounding
            // from hiding an exact tie with a lower id.
            if !inside || gap.is_infinite() || cut < gap * gap * (1.0 - 1e-9) {
                let mut best = seen.spilled;
                if lanes.names_all(cut) {
                    lanes.offer_smallest(cut, &self.cells, &mut best);
                } else {
                    for ring in 0..=r {
                        let mut offer = |c: usize| {
                            lanes::offer_within::<K>(
                                &self.cells,
                                self.cells.bucket(c),
                                q,
                                cut,
                                &mut best,
                            );
                        };
                        match self.inner_ring(&center, ring) {
                            Some(offsets) => {
                                offsets.iter().for_each(|&off| offer((flat + off) as usize))
                            }
                            None => {
                                self.for_ring(&center, ring, offer);
                            }
                        }
                    }
                }
                return best.result();
            }
            r += 1;
        }
    }

    fn any_within_k<const K: usize>(&self, coords: &[f64], q: &[f64], radius: f64) -> bool {
        let Some(q) = q.first_chunk::<K>() else {
            return false;
        };
        let center = self.center(q);
        let r2 = radius * radius;
        let mut r = 0;
        loop {
            let mut hit = false;
            let inside = self.for_ring(&center, r, |c| {
                self.cells.for_each_id(c, |id| {
                    if let Some(p) = coords[id * K..].first_chunk::<K>() {
                        hit |= sq_dist(p, q) <= r2;
                    }
                });
            });
            if hit {
                return true;
            }
            let gap = self.covered_gap(q, &center, r);
            if !inside || gap.is_infinite() || gap > radius * (1.0 + 1e-9) {
                return false;
            }
            r += 1;
        }
    }

    /// Exact nearest two of `q`; `coords` holds the points by id.
    pub fn nearest_two(&self, coords: &[f64], q: &[f64]) -> Option<NearestTwo> {
        if let Some(m) = &self.metric {
            return self.nearest_two_wrapped(coords, q, m);
        }
        match self.dim {
            1 => self.nearest_two_k::<1>(q),
            2 => self.nearest_two_k::<2>(q),
            3 => self.nearest_two_k::<3>(q),
            4 => self.nearest_two_k::<4>(q),
            _ => brute_nearest_two(coords, self.dim, q),
        }
    }

    /// Whether some point lies within distance `radius` of `q` (inclusive).
    pub fn any_within(&self, coords: &[f64], q: &[f64], radius: f64) -> bool {
        let r2 = radius * radius;
        if let Some(m) = &self.metric {
            // Not needed by any wrapped search yet: a plain scan.
            return coords.chunks_exact(self.dim).any(|p| m.sq_dist(p, q) <= r2);
        }
        match self.dim {
            1 => self.any_within_k::<1>(coords, q, radius),
            2 => self.any_within_k::<2>(coords, q, radius),
            3 => self.any_within_k::<3>(coords, q, radius),
            4 => self.any_within_k::<4>(coords, q, radius),
            d => coords.chunks_exact(d).any(|p| sq_dist(p, q) <= r2),
        }
    }
}

/// The cell, along an axis of `extent` cells from `lo`, of coordinate `v`:
/// the floor of `(v - lo) / cell`, clamped into `0..extent` (NaN to 0).
#[inline(always)]
fn cell_index(v: f64, lo: f64, cell: f64, extent: usize) -> usize {
    let c = (v - lo) / cell;
    let last = extent - 1;
    // Through i64: a grid has far fewer than 2^53 cells a side, and the
    // conversion is then one instruction each way.
    let last_f = last as i64 as f64;
    if c <= 0.0 {
        0
    } else if c < last_f {
        // SAFETY: 0 < c < last, so c is a number whose truncation fits an
        // i64 (the saturating cast spent a few instructions on what it
        // cannot be).
        unsafe { c.to_int_unchecked::<i64>() as usize }
    } else if c >= last_f {
        last
    } else {
        // NaN.
        0
    }
}

/// `dst.copy_from_slice(src)` with fixed-size copies for 1 to 4 values,
/// which the compiler inlines: a move's copy of a few eta coordinates was a
/// call of `memmove` (a tenth of a GNG fit on the two-link effector).
#[inline(always)]
fn copy_point(dst: &mut [f64], src: &[f64]) {
    fn copy<const K: usize>(dst: &mut [f64], src: &[f64]) {
        if let (Some(d), Some(s)) = (dst.first_chunk_mut::<K>(), src.first_chunk::<K>()) {
            *d = *s;
        }
    }
    match dst.len() {
        1 => copy::<1>(dst, src),
        2 => copy::<2>(dst, src),
        3 => copy::<3>(dst, src),
        4 => copy::<4>(dst, src),
        _ => dst.copy_from_slice(src),
    }
}

/// A moving point set with exact nearest-two search: brute force while small,
/// a uniform grid once it is large. Ids are dense, `0..len()`; removal is
/// swap-with-last, mirroring the network's node store.
#[derive(Debug, Clone)]
pub struct Index {
    dim: usize,
    coords: Vec<f64>,
    grid: Option<Grid>,
    grid_built_at: usize,
    /// The loose k-d tree over 5 to 8 Euclidean columns (`index/tree.rs`).
    tree: Option<BoxTree>,
    /// The vector scan of a small Euclidean index over 1 to 4 columns
    /// (`index/scan.rs`); the grid takes over from [`scan_max_points`].
    scan: Option<BlockScan>,
    /// Whether a grid (or tree) may be used at all (tests force brute force with false).
    allow_grid: bool,
    /// A metric with a periodic column; `None` is Euclidean (the fast path).
    metric: Option<Metric>,
}

impl Index {
    /// An empty index over `dim` columns.
    pub fn new(dim: usize) -> Index {
        Index {
            dim,
            coords: Vec::new(),
            grid: None,
            grid_built_at: 0,
            tree: None,
            scan: None,
            allow_grid: true,
            metric: None,
        }
    }

    /// An empty index over the columns of `metric`, searching with its
    /// distance: the plain [`Index::new`] when the metric is Euclidean, else
    /// exact under wrap-around, with a grid whose cells ring around the
    /// periodic axes once it is large (`index/wrapped.rs`).
    pub fn with_metric(metric: Metric) -> Index {
        let dim = metric.dim();
        Index {
            metric: (!metric.is_euclidean()).then_some(metric),
            ..Index::new(dim)
        }
    }

    /// The metric the index searches with, when it is not Euclidean.
    pub fn metric(&self) -> Option<&Metric> {
        self.metric.as_ref()
    }

    /// Squared distance between two points under the index's metric.
    #[inline]
    pub fn sq_dist(&self, a: &[f64], b: &[f64]) -> f64 {
        match &self.metric {
            Some(m) => m.sq_dist(a, b),
            None => sq_dist(a, b),
        }
    }

    /// An index that always scans (the naive twin, for tests and benches).
    pub fn brute_force(dim: usize) -> Index {
        Index {
            allow_grid: false,
            ..Index::new(dim)
        }
    }

    /// Whether a grid may back the search (false for the naive twin).
    pub fn allows_grid(&self) -> bool {
        self.allow_grid
    }

    /// The same index, always scanning (the naive twin of any metric).
    pub fn without_grid(mut self) -> Index {
        self.allow_grid = false;
        self.grid = None;
        self.tree = None;
        self.scan = None;
        self
    }

    /// An empty index of the same kind (grid allowed or not).
    pub fn cleared(&self) -> Index {
        Index {
            allow_grid: self.allow_grid,
            metric: self.metric.clone(),
            ..Index::new(self.dim)
        }
    }

    /// Number of columns.
    pub fn dim(&self) -> usize {
        self.dim
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.coords.len() / self.dim.max(1)
    }

    /// Whether the index holds no point.
    pub fn is_empty(&self) -> bool {
        self.coords.is_empty()
    }

    /// Coordinates of point `id`.
    pub fn point(&self, id: usize) -> &[f64] {
        &self.coords[id * self.dim..(id + 1) * self.dim]
    }

    /// All coordinates, row-major.
    pub fn coords(&self) -> &[f64] {
        &self.coords
    }

    /// Whether a grid currently backs the search.
    pub fn uses_grid(&self) -> bool {
        self.grid.is_some()
    }

    /// Whether the loose k-d tree currently backs the search.
    pub fn uses_tree(&self) -> bool {
        self.tree.is_some()
    }

    /// Whether the vector block scan currently backs the search.
    pub fn uses_block_scan(&self) -> bool {
        self.scan.is_some()
    }

    /// Builds, rebuilds or drops the loose k-d tree as the point count
    /// asks (columns 5 to 8, Euclidean, at least `TREE_MIN_POINTS`).
    fn maybe_retree(&mut self) {
        let n = self.len();
        let wants = self.allow_grid
            && self.metric.is_none()
            && (TREE_MIN_DIM..=TREE_MAX_DIM).contains(&self.dim)
            && n >= TREE_MIN_POINTS;
        if !wants {
            self.tree = None;
        } else if self.tree.as_ref().is_none_or(|t| t.is_stale(n)) {
            self.tree = Some(BoxTree::build(&self.coords, self.dim));
        }
    }

    fn maybe_regrid(&mut self) {
        let n = self.len();
        if self.dim > GRID_MAX_DIM {
            self.maybe_retree();
            return;
        }
        // A small Euclidean index scans on vectors; a wrapped one scans
        // below GRID_MIN_POINTS (brute_nearest_two_metric).
        let euclidean = self.allow_grid && self.dim > 0 && self.metric.is_none();
        let scans = euclidean && n < scan_max_points(self.dim);
        if !scans {
            self.scan = None;
        } else if self.scan.is_none() {
            self.scan = Some(BlockScan::build(&self.coords, self.dim));
        }
        let wants = self.allow_grid
            && self.dim <= GRID_MAX_DIM
            && self.dim > 0
            && n >= GRID_MIN_POINTS
            && !scans;
        if !wants {
            self.grid = None;
            return;
        }
        let stale = match self.grid {
            None => true,
            Some(_) => n > 2 * self.grid_built_at || 4 * n < self.grid_built_at,
        };
        if stale {
            self.grid = Some(match &self.metric {
                Some(m) => Grid::build_wrapped(&self.coords, m),
                None => Grid::build(&self.coords, self.dim),
            });
            self.grid_built_at = n;
        }
    }

    /// Appends a point; its id is the previous `len()`.
    pub fn push(&mut self, p: &[f64]) -> usize {
        let id = self.len();
        self.coords.extend_from_slice(&p[..self.dim]);
        if let Some(g) = &mut self.grid {
            g.insert(id, p);
        }
        if let Some(t) = &mut self.tree {
            t.insert(id, p);
        }
        if let Some(s) = &mut self.scan {
            s.push(p);
        }
        self.maybe_regrid();
        id
    }

    /// Moves point `id` to `p`.
    #[inline]
    pub fn set(&mut self, id: usize, p: &[f64]) {
        let dim = self.dim;
        copy_point(&mut self.coords[id * dim..(id + 1) * dim], &p[..dim]);
        // The block scan serves alone; a move it follows stays small enough
        // to inline into every learner's step.
        if let Some(s) = &mut self.scan {
            s.set(id, p);
        } else if self.grid.is_some() || self.tree.is_some() {
            self.follow_move(id, p);
        }
    }

    /// [`Index::set`] for a point of `K` (the index's) columns, with the
    /// copies of fixed size.
    #[inline(always)]
    pub fn set_fixed<const K: usize>(&mut self, id: usize, p: [f64; K]) {
        debug_assert_eq!(K, self.dim);
        // By value and value by value: a copy of `p` from memory would wait
        // for the stores that just wrote it there (a failed store-to-load
        // forward, a quarter of GNG's step on this machine).
        let to: &mut [f64; K] = (&mut self.coords[id * K..(id + 1) * K])
            .try_into()
            .expect("K coordinates");
        for (to, v) in to.iter_mut().zip(p) {
            *to = v;
        }
        if let Some(s) = &mut self.scan {
            s.set_fixed(id, p);
        } else if self.grid.is_some() || self.tree.is_some() {
            self.follow_move_fixed::<K>(id);
        }
    }

    /// [`Index::follow_move`] for a point of `K` columns, read back from
    /// the copy just written: the grid's cell found and the copy written
    /// without loops of run-time length (on a map past the scan they were
    /// half of a move's instructions). Reading the point here rather than
    /// taking it keeps the caller's point out of memory: handed over, it
    /// was stored for this call, and the hot copy above read it back from
    /// that store in one wide load, which a store cannot forward.
    #[inline(never)]
    fn follow_move_fixed<const K: usize>(&mut self, id: usize) {
        let p: [f64; K] = self.coords[id * K..(id + 1) * K]
            .try_into()
            .expect("K coordinates");
        match &mut self.grid {
            Some(g) if self.tree.is_none() => g.update_fixed(id, &p),
            _ => self.follow_move(id, &p),
        }
    }

    /// Asks the CPU for what a move of point `id` reads (its copy, and
    /// where the grid holds it), ahead of the move.
    #[inline]
    pub fn prefetch_point(&self, id: usize) {
        if let Some(x) = self.coords.get(id * self.dim) {
            crate::prefetch::prefetch(x);
        }
        if let Some(g) = &self.grid {
            g.prefetch_point(id);
        }
    }

    /// The grid's or the tree's part of [`Index::set`].
    #[inline(never)]
    fn follow_move(&mut self, id: usize, p: &[f64]) {
        let dim = self.dim;
        if let Some(g) = &mut self.grid {
            g.update(id, p);
        }
        if let Some(t) = &mut self.tree {
            t.update(id, p);
            if t.is_stale(self.coords.len() / dim) {
                self.maybe_retree();
            }
        }
    }

    /// Removes point `id`; the last point takes id `id`.
    pub fn swap_remove(&mut self, id: usize) {
        let dim = self.dim;
        let last = self.len() - 1;
        if let Some(g) = &mut self.grid {
            g.remove(id);
            if id != last {
                g.rename(last, id);
            }
            g.truncate(last);
        }
        if let Some(t) = &mut self.tree {
            t.remove(id);
            if id != last {
                t.rename(last, id);
            }
            t.truncate(last);
        }
        if let Some(s) = &mut self.scan {
            s.swap_remove(id);
        }
        if id != last {
            self.coords
                .copy_within(last * dim..(last + 1) * dim, id * dim);
        }
        self.coords.truncate(last * dim);
        self.maybe_regrid();
    }

    /// The nearest two points of `q` (ties to the lower id); `None` with
    /// fewer than two points.
    pub fn nearest_two(&self, q: &[f64]) -> Option<NearestTwo> {
        if let Some(t) = &self.tree {
            return t.nearest_two(q);
        }
        if let Some(s) = &self.scan {
            return s.nearest_two(q);
        }
        match (&self.grid, &self.metric) {
            (Some(g), _) => g.nearest_two(&self.coords, q),
            (None, Some(m)) => brute_nearest_two_metric(&self.coords, m, q),
            (None, None) => brute_nearest_two(&self.coords, self.dim, q),
        }
    }

    /// The nearest point of `q` and its squared distance (ties to the lower
    /// id); `None` when empty.
    pub fn nearest(&self, q: &[f64]) -> Option<(usize, f64)> {
        if self.len() == 1 {
            return Some((0, self.sq_dist(self.point(0), q)));
        }
        self.nearest_two(q).map(|n| (n.first, n.first_sq))
    }
}

/// Nearest and second-nearest point of each query row: a flat
/// `[first, second, first, second, ...]` list of point rows. Queries run in
/// parallel; the answer does not depend on the thread count.
pub fn batch_nearest_two(
    points: &[f64],
    dim: usize,
    queries: &[f64],
    query_dim: usize,
) -> crate::Result<Vec<usize>> {
    use rayon::prelude::*;
    if dim == 0 || query_dim != dim {
        return Err(crate::StragenError::Shape {
            what: "queries".into(),
            got: format!("{query_dim} columns"),
            expected: format!("{dim} columns, as the points (at least 1)"),
        });
    }
    crate::error::check_finite("points", points, dim)?;
    crate::error::check_finite("queries", queries, dim)?;
    if points.len() < 2 * dim {
        return Err(crate::StragenError::EmptyData(
            "nearest_two needs at least 2 points".into(),
        ));
    }
    let mut index = Index::new(dim);
    for p in points.chunks_exact(dim) {
        index.push(p);
    }
    Ok(queries
        .par_chunks_exact(dim)
        .flat_map_iter(|q| {
            let n = index.nearest_two(q).expect("at least two points");
            [n.first, n.second]
        })
        .collect())
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    pub(crate) fn random_points(
        n: usize,
        dim: usize,
        seed: u64,
        grid_step: Option<f64>,
    ) -> Vec<f64> {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        (0..n * dim)
            .map(|_| {
                let v: f64 = rng.random_range(-3.0..5.0);
                // Snapping to a lattice produces many exact ties.
                grid_step.map_or(v, |s| (v / s).round() * s)
            })
            .collect()
    }

    #[test]
    fn grid_matches_brute_force_with_ties() {
        for dim in 1..=4 {
            for (seed, step) in [(1, None), (2, Some(0.5)), (3, Some(1.0))] {
                let pts = random_points(500, dim, seed, step);
                let grid = Grid::build(&pts, dim);
                let queries = random_points(300, dim, seed + 100, step);
                for q in queries.chunks_exact(dim) {
                    assert_eq!(grid.nearest_two(&pts, q), brute_nearest_two(&pts, dim, q));
                }
                // Far outside the box too.
                let far = vec![40.0; dim];
                assert_eq!(
                    grid.nearest_two(&pts, &far),
                    brute_nearest_two(&pts, dim, &far)
                );
            }
        }
    }

    #[test]
    fn index_follows_moves_inserts_and_removals() {
        let dim = 3;
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(7);
        let mut fast = Index::new(dim);
        let mut slow = Index::brute_force(dim);
        for step in 0..4000 {
            let p: Vec<f64> = (0..dim).map(|_| rng.random_range(0.0..1.0)).collect();
            match rng.random_range(0..10) {
                0..=4 => {
                    fast.push(&p);
                    slow.push(&p);
                }
                5..=7 if !fast.is_empty() => {
                    let id = rng.random_range(0..fast.len());
                    fast.set(id, &p);
                    slow.set(id, &p);
                }
                8 if !fast.is_empty() => {
                    let id = rng.random_range(0..fast.len());
                    fast.swap_remove(id);
                    slow.swap_remove(id);
                }
                _ => {}
            }
            assert_eq!(fast.coords(), slow.coords());
            assert_eq!(fast.nearest_two(&p), slow.nearest_two(&p), "step {step}");
        }
        assert!(fast.uses_grid());
    }

    /// The flat grid (`index/cells.rs`, `index/lanes.rs`) on both vector
    /// widths against brute force, 1 to 4 columns: lattice points full of
    /// exact ties and duplicates, a cluster that spills cells past their
    /// slots, then random moves (within and across cells), removals and
    /// inserts, with queries near the points, on the lattice and outside.
    #[test]
    fn the_flat_grid_answers_as_brute_force_at_both_widths() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(21);
        for dim in 1..=4 {
            for baseline in [false, true] {
                scan::force_baseline(baseline);
                let mut pts = random_points(400, dim, dim as u64, Some(1.0));
                // A tight cluster: far more points than slots in a few cells.
                pts.extend(
                    random_points(200, dim, 50 + dim as u64, None)
                        .iter()
                        .map(|v| v * 1e-3),
                );
                let mut grid = Grid::build(&pts, dim);
                let mut spilled = 0;
                for step in 0..3000 {
                    let n = pts.len() / dim;
                    let id = rng.random_range(0..n);
                    let p: Vec<f64> = match rng.random_range(0..3) {
                        0 => (0..dim)
                            .map(|_| rng.random_range(-3i32..6) as f64)
                            .collect(),
                        1 => pts[id * dim..(id + 1) * dim]
                            .iter()
                            .map(|v| v + rng.random_range(-0.3..0.3))
                            .collect(),
                        _ => (0..dim).map(|_| rng.random_range(-0.002..0.002)).collect(),
                    };
                    match rng.random_range(0..6) {
                        0 if n > 3 => {
                            // Swap-remove, as the index does.
                            let last = n - 1;
                            grid.remove(id);
                            if id != last {
                                grid.rename(last, id);
                                pts.copy_within(last * dim..(last + 1) * dim, id * dim);
                            }
                            grid.truncate(last);
                            pts.truncate(last * dim);
                        }
                        1 => {
                            grid.insert(n, &p);
                            pts.extend_from_slice(&p);
                        }
                        _ => {
                            grid.update(id, &p);
                            pts[id * dim..(id + 1) * dim].copy_from_slice(&p);
                        }
                    }
                    spilled += usize::from(grid.cells.any_spill());
                    let far: Vec<f64> = p.iter().map(|v| v * 7.0 + 30.0).collect();
                    for q in [&p, &far] {
                        assert_eq!(
                            grid.nearest_two(&pts, q),
                            brute_nearest_two(&pts, dim, q),
                            "dim {dim}, baseline {baseline}, step {step}"
                        );
                    }
                }
                assert!(
                    spilled > 1000,
                    "dim {dim}: cells spilled in {spilled} steps"
                );
            }
        }
        scan::force_baseline(false);
    }

    #[test]
    fn extreme_coordinates_do_not_hang() {
        // The box's extent overflows to infinity: one cell, still exact.
        let pts = [-1.7e308, 0.0, 1.7e308, 0.0, 0.0, 1.0];
        let grid = Grid::build(&pts, 2);
        assert_eq!(
            grid.nearest_two(&pts, &[1.0, 1.0]),
            brute_nearest_two(&pts, 2, &[1.0, 1.0])
        );
    }

    /// `cell_index` is the floor of `(v - lo) / cell` clamped into the
    /// axis, as the saturating casts it replaced computed it: at cell
    /// boundaries, just inside and outside the box, and for infinite and
    /// NaN coordinates.
    #[test]
    fn a_cell_index_is_the_clamped_floor() {
        fn clamped_floor(v: f64, lo: f64, cell: f64, extent: usize) -> usize {
            let c = (v - lo) / cell;
            if c <= 0.0 {
                0
            } else {
                (c as usize).min(extent - 1)
            }
        }
        let (lo, cell) = (-1.5, 0.25);
        for extent in [1, 2, 7, 1 << 20] {
            let mut values = vec![
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::MAX,
                -f64::MAX,
            ];
            for k in -3..(extent.min(40) as i64 + 3) {
                let edge = lo + k as f64 * cell;
                values.extend([edge, edge.next_down(), edge.next_up(), edge + 0.5 * cell]);
            }
            for v in values {
                assert_eq!(
                    cell_index(v, lo, cell, extent),
                    clamped_floor(v, lo, cell, extent),
                    "v {v}, extent {extent}"
                );
            }
        }
    }

    #[test]
    fn fewer_than_two_points_gives_none() {
        let mut idx = Index::new(2);
        assert_eq!(idx.nearest_two(&[0.0, 0.0]), None);
        assert_eq!(idx.nearest(&[0.0, 0.0]), None);
        idx.push(&[1.0, 1.0]);
        assert_eq!(idx.nearest_two(&[0.0, 0.0]), None);
        assert_eq!(idx.nearest(&[0.0, 0.0]), Some((0, 2.0)));
    }

    /// Nearest two by an independent definition of the wrapped distance: the
    /// least squared difference over shifts by whole periods, ids sorted.
    fn wrapped_oracle(coords: &[f64], periods: &[Option<f64>], q: &[f64]) -> (usize, usize) {
        let dim = periods.len();
        let mut d: Vec<(f64, usize)> = coords
            .chunks_exact(dim)
            .enumerate()
            .map(|(i, p)| {
                let s: f64 = (0..dim)
                    .map(|k| match periods[k] {
                        None => (p[k] - q[k]).powi(2),
                        Some(t) => (-2..=2)
                            .map(|n| (p[k] - q[k] + n as f64 * t).powi(2))
                            .fold(f64::INFINITY, f64::min),
                    })
                    .sum();
                (s, i)
            })
            .collect();
        d.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        (d[0].1, d[1].1)
    }

    #[test]
    fn wrapped_index_matches_a_brute_force_oracle_at_the_seam() {
        use crate::geometry::Topology;
        use std::f64::consts::{PI, TAU};
        let periods = [None, Some(TAU), Some(TAU)];
        let metric = Metric::new(
            periods
                .iter()
                .map(|p| p.map_or(Topology::Linear, |t| Topology::periodic(t).unwrap()))
                .collect(),
        );
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(11);
        // Angles crowd the seam at +-pi: within 0.05 of it on either side.
        let sample = |rng: &mut Xoshiro256PlusPlus| -> Vec<f64> {
            let seam = |rng: &mut Xoshiro256PlusPlus| {
                if rng.random::<bool>() {
                    PI - rng.random_range(0.0..0.05)
                } else {
                    -PI + rng.random_range(0.0..0.05)
                }
            };
            vec![rng.random_range(0.0..0.2), seam(rng), seam(rng)]
        };
        let mut idx = Index::with_metric(metric.clone());
        let mut seen_across = 0;
        for step in 0..3000 {
            let p = sample(&mut rng);
            match rng.random_range(0..10) {
                0..=4 => {
                    idx.push(&p);
                }
                5..=7 if !idx.is_empty() => {
                    let id = rng.random_range(0..idx.len());
                    idx.set(id, &p);
                }
                8 if !idx.is_empty() => {
                    let id = rng.random_range(0..idx.len());
                    idx.swap_remove(id);
                }
                _ => {}
            }
            if idx.len() < 2 {
                continue;
            }
            let q = sample(&mut rng);
            let got = idx.nearest_two(&q).unwrap();
            let want = wrapped_oracle(idx.coords(), &periods, &q);
            assert_eq!((got.first, got.second), want, "step {step}");
            assert_eq!(got.first_sq, metric.sq_dist(idx.point(got.first), &q));
            let p1 = idx.point(got.first);
            seen_across += usize::from((p1[1] - q[1]).abs() > PI || (p1[2] - q[2]).abs() > PI);
        }
        // The seam mattered: many winners sit on the other side of it.
        assert!(seen_across > 100, "{seen_across}");
        assert!(idx.len() > GRID_MIN_POINTS && idx.uses_grid());
        assert_eq!(idx.cleared().metric(), Some(&metric));
        // A Euclidean metric keeps the plain index and its grid.
        let mut plain = Index::with_metric(Metric::euclidean(3));
        for p in idx.coords().chunks_exact(3) {
            plain.push(p);
        }
        assert!(plain.uses_grid() && plain.metric().is_none());
    }
}
