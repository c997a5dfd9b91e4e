//! The block scan: exact nearest-two search by brute force over 1 to 4
//! columns ([`SCAN_MAX_DIM`]), on vectors, for the small maps where every
//! point is cheaper to measure than a grid's cells are to walk
//! (docs/design.md, "Maps in 1 to 4 dimensions").
//!
//! **Layout.** The points' coordinates are kept a second time in blocks of
//! [`LANES`] points, axis by axis inside a block (`x0..x7, y0..y7`, then the
//! next block), so that a block's squared distances are computed a column
//! at a time across its points. Padding lanes hold NaN, which every
//! comparison below refuses.
//!
//! **Search.** One pass with no data-dependent branch: each lane keeps the
//! two smallest distances of its points and the block of the smallest.
//! The second smallest of those, `cut`, is the answer's second distance;
//! the answer is the best two, under (distance, id), of the points no
//! farther than `cut`. When no lane's second distance is within `cut`,
//! every lane holds at most one such point, whose id is known, and only
//! those are offered; otherwise (an exact tie, or the best two in one
//! lane) a second pass offers every point within `cut`.
//!
//! **Exactness.** Each lane computes its point's sum as
//! [`crate::geometry::sq_dist`] does, `((0 + dx*dx) + dy*dy) + ...`, with
//! separate multiplies and adds in that order (Rust never fuses them, and
//! the intrinsics used are plain `mul` and `add`), so every lane holds the
//! scalar scan's bits; the rest only compares and selects. Offering a set
//! that holds the answer to [`BestTwo::offer`] gives the scalar scan's
//! answer, ties included, in any order.
//!
//! **Dispatch.** The per-lane pass is written twice, in plain Rust (the
//! baseline: SSE2 on x86-64, and every other target) and in AVX2
//! intrinsics, used when the CPU has AVX2 (`is_x86_feature_detected`, which
//! caches its answer), so the wheel stays portable. The baseline is slower,
//! so the index hands over to the grid sooner with it
//! ([`scan_max_points`]).

use super::{BestTwo, NearestTwo};

/// Most columns the block scan serves (the grid's range).
pub const SCAN_MAX_DIM: usize = 4;
/// Points a block holds: two AVX2 vectors a column.
pub const LANES: usize = 8;

/// A copy of a point set's coordinates in blocks of [`LANES`] points,
/// column by column inside each block, scanned on vectors. Ids are dense,
/// `0..len()`; removal is swap-with-last, as in [`super::Index`].
#[derive(Debug, Clone)]
pub struct BlockScan {
    dim: usize,
    len: usize,
    /// Block `b`, axis `a`, lane `j` at `(b * dim + a) * LANES + j`.
    blocks: Vec<f64>,
}

impl BlockScan {
    /// The rows of `coords` (`dim` columns, 1 to [`SCAN_MAX_DIM`]), id = row.
    pub fn build(coords: &[f64], dim: usize) -> BlockScan {
        let mut scan = BlockScan {
            dim,
            len: 0,
            blocks: Vec::with_capacity(coords.len().next_multiple_of(dim * LANES)),
        };
        for p in coords.chunks_exact(dim) {
            scan.push(p);
        }
        scan
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the scan holds no point.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Appends a point; its id is the previous `len()`.
    pub fn push(&mut self, p: &[f64]) {
        if self.len.is_multiple_of(LANES) {
            self.blocks
                .resize(self.blocks.len() + self.dim * LANES, f64::NAN);
        }
        self.len += 1;
        self.set(self.len - 1, p);
    }

    /// Point `id`'s coordinate on axis `a`'s slot.
    #[inline(always)]
    fn slot(&self, id: usize, a: usize) -> usize {
        (id / LANES * self.dim + a) * LANES + id % LANES
    }

    /// Moves point `id` to `p`.
    #[inline]
    pub fn set(&mut self, id: usize, p: &[f64]) {
        let first = self.slot(id, 0);
        for (a, &v) in p[..self.dim].iter().enumerate() {
            self.blocks[first + a * LANES] = v;
        }
    }

    /// [`BlockScan::set`] for a point of `K` (the scan's) columns.
    #[inline(always)]
    pub fn set_fixed<const K: usize>(&mut self, id: usize, p: [f64; K]) {
        let first = (id / LANES * K) * LANES + id % LANES;
        for (a, v) in p.into_iter().enumerate() {
            self.blocks[first + a * LANES] = v;
        }
    }

    /// Removes point `id`; the last point takes id `id`.
    pub fn swap_remove(&mut self, id: usize) {
        let last = self.len - 1;
        for a in 0..self.dim {
            let (to, from) = (self.slot(id, a), self.slot(last, a));
            self.blocks[to] = self.blocks[from];
            self.blocks[from] = f64::NAN;
        }
        self.len = last;
        if last.is_multiple_of(LANES) {
            self.blocks.truncate(last / LANES * self.dim * LANES);
        }
    }

    /// The nearest two points of `q` (ties to the lower id), the scalar
    /// scan's answer bit for bit; `None` with fewer than two points.
    pub fn nearest_two(&self, q: &[f64]) -> Option<NearestTwo> {
        self.nearest_two_with(q, Width::chosen())
    }

    /// [`BlockScan::nearest_two`] on vectors of the given width (tests and
    /// benches compare them; `Width::Avx2` falls back to the baseline on a
    /// CPU without AVX2).
    #[doc(hidden)]
    pub fn nearest_two_with(&self, q: &[f64], width: Width) -> Option<NearestTwo> {
        let mut best = BestTwo::EMPTY;
        match self.dim {
            1 => self.scan::<1>(q.first_chunk()?, &mut best, width),
            2 => self.scan::<2>(q.first_chunk()?, &mut best, width),
            3 => self.scan::<3>(q.first_chunk()?, &mut best, width),
            4 => self.scan::<4>(q.first_chunk()?, &mut best, width),
            _ => return None,
        }
        best.result()
    }

    #[inline(always)]
    fn scan<const K: usize>(&self, q: &[f64; K], best: &mut BestTwo, width: Width) {
        #[cfg(target_arch = "x86_64")]
        if width.runs_avx2() {
            // SAFETY: the CPU has AVX2 (`runs_avx2` checked it).
            return unsafe { self.scan_avx2::<K>(q, best) };
        }
        let _ = width;
        let lanes = self.lane_best::<K>(q);
        self.finish::<K>(&lanes, q, best)
    }

    /// The scan compiled for AVX2: the lanes' best in intrinsics, the rest
    /// the baseline code compiled for AVX2's vectors.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    fn scan_avx2<const K: usize>(&self, q: &[f64; K], best: &mut BestTwo) {
        let lanes = avx2::lane_best::<K>(&self.blocks, q);
        self.finish::<K>(&lanes, q, best)
    }

    /// Each lane's two smallest distances and the block of the smallest,
    /// by selects, free of data-dependent branches; a NaN (a padding lane)
    /// changes nothing. Which of two equal smallest `at` names does not
    /// matter: the lane's second then equals its smallest and sends the
    /// search to the second pass. The baseline version; `avx2::lane_best`
    /// computes the same values on AVX2.
    #[inline(always)]
    fn lane_best<const K: usize>(&self, q: &[f64; K]) -> LaneBest {
        let mut lanes = LaneBest::EMPTY;
        let mut block_no = 0.0f64;
        for block in self.blocks.chunks_exact(K * LANES) {
            let s = block_sq::<K, LANES>(block, q);
            let LaneBest { m1, m2, at } = &mut lanes;
            for j in 0..LANES {
                let d = s[j];
                let closer = d < m1[j];
                let up = if m1[j] > d { m1[j] } else { d };
                m2[j] = if up < m2[j] { up } else { m2[j] };
                m1[j] = if closer { d } else { m1[j] };
                at[j] = if closer { block_no } else { at[j] };
            }
            block_no += 1.0;
        }
        lanes
    }

    /// The answer from the lanes' best (the module's "Search"): the lanes'
    /// smallest within `cut`, or every point within `cut` by a second pass.
    #[inline(always)]
    fn finish<const K: usize>(&self, lanes: &LaneBest, q: &[f64; K], best: &mut BestTwo) {
        let LaneBest { m1, m2, at } = lanes;
        // The second smallest of all the lanes' pairs (smallest, second):
        // the least smallest when two lanes share it, else the least of
        // the other lanes' smallests and that lane's second (a lane's
        // second is no less than its smallest). Selections only, so the
        // value is one of the distances, bit for bit.
        let least = least_of(*m1);
        let mut others = [0.0f64; LANES];
        let mut sharing = 0u32;
        for j in 0..LANES {
            let at_least = m1[j] == least;
            sharing += u32::from(at_least);
            others[j] = if at_least { m2[j] } else { m1[j] };
        }
        let cut = if sharing > 1 { least } else { least_of(others) };
        if m2.iter().fold(false, |any, &d| any | (d <= cut)) {
            for (b, block) in self.blocks.chunks_exact(K * LANES).enumerate() {
                let s = block_sq::<K, LANES>(block, q);
                if s.iter().fold(false, |any, &d| any | (d <= cut)) {
                    for (j, &d) in s.iter().enumerate() {
                        if d <= cut {
                            best.offer(d, b * LANES + j);
                        }
                    }
                }
            }
        } else {
            let mut near = 0u32;
            for (j, &d) in m1.iter().enumerate() {
                near |= u32::from(d <= cut) << j;
            }
            while near != 0 {
                let j = near.trailing_zeros() as usize;
                near &= near - 1;
                // Block numbers are below 2^32: through u32, a cheaper cast.
                best.offer(m1[j], at[j] as u32 as usize * LANES + j);
            }
        }
    }
}

/// The least of `v`, by halves (selections, vector-wide).
#[inline(always)]
fn least_of(mut v: [f64; LANES]) -> f64 {
    let mut half = LANES;
    while half > 1 {
        half /= 2;
        for j in 0..half {
            v[j] = if v[j + half] < v[j] {
                v[j + half]
            } else {
                v[j]
            };
        }
    }
    v[0]
}

/// Per lane of the blocks: the two smallest squared distances and the
/// block of the smallest, as a float (exact below 2^53, and a select on
/// vectors of the distances' kind); -1 while the lane saw no point.
#[derive(Debug, Clone, Copy)]
struct LaneBest {
    m1: [f64; LANES],
    m2: [f64; LANES],
    at: [f64; LANES],
}

impl LaneBest {
    const EMPTY: LaneBest = LaneBest {
        m1: [f64::INFINITY; LANES],
        m2: [f64::INFINITY; LANES],
        at: [-1.0; LANES],
    };
}

/// The squared distances from `q` of a block's `N` points, laid out
/// column by column (`N` values a column), lane by lane: each the sum of
/// [`crate::geometry::sq_dist`], term for term in its order. Also the
/// grid's buckets' (`index/lanes.rs`).
#[inline(always)]
pub(super) fn block_sq<const K: usize, const N: usize>(block: &[f64], q: &[f64; K]) -> [f64; N] {
    let mut s = [0.0f64; N];
    for (a, &qa) in q.iter().enumerate() {
        if let Some(col) = block[a * N..].first_chunk::<N>() {
            for (s, &x) in s.iter_mut().zip(col) {
                let d = x - qa;
                *s += d * d;
            }
        }
    }
    s
}

/// [`BlockScan::lane_best`] in AVX2 intrinsics: the compiler's own
/// vectorisation of it shuffled its masks and spilled (46 instructions a
/// block of 2-D points against 25 here).
#[cfg(target_arch = "x86_64")]
mod avx2 {
    use super::{LaneBest, LANES};
    use std::arch::x86_64::*;

    /// The lanes' best over `blocks` (`K` columns a block), the values
    /// [`super::BlockScan::lane_best`] computes, bit for bit: the same
    /// subtractions, products and sums in the same order, and
    /// `min`/`max`/compare with the operand order that makes the selects
    /// there (`minpd(a, b)` is `a < b ? a : b`, `maxpd(a, b)` is
    /// `a > b ? a : b`, NaN giving `b`).
    ///
    #[target_feature(enable = "avx2")]
    pub(super) fn lane_best<const K: usize>(blocks: &[f64], q: &[f64; K]) -> LaneBest {
        let qv: [__m256d; K] = std::array::from_fn(|a| _mm256_set1_pd(q[a]));
        let inf = _mm256_set1_pd(f64::INFINITY);
        let (mut m1a, mut m1b, mut m2a, mut m2b) = (inf, inf, inf, inf);
        let none = _mm256_set1_pd(-1.0);
        let (mut ata, mut atb) = (none, none);
        let one = _mm256_set1_pd(1.0);
        let mut block_no = _mm256_setzero_pd();
        for block in blocks.chunks_exact(K * LANES) {
            let (mut sa, mut sb) = (_mm256_setzero_pd(), _mm256_setzero_pd());
            for (col, &qa) in block.chunks_exact(LANES).zip(&qv) {
                // SAFETY: `col` holds LANES = 8 values; the loads read 0..4
                // and 4..8.
                let (xa, xb) = unsafe {
                    (
                        _mm256_loadu_pd(col.as_ptr()),
                        _mm256_loadu_pd(col.as_ptr().add(4)),
                    )
                };
                let (da, db) = (_mm256_sub_pd(xa, qa), _mm256_sub_pd(xb, qa));
                sa = _mm256_add_pd(sa, _mm256_mul_pd(da, da));
                sb = _mm256_add_pd(sb, _mm256_mul_pd(db, db));
            }
            let closer_a = _mm256_cmp_pd::<_CMP_LT_OQ>(sa, m1a);
            let closer_b = _mm256_cmp_pd::<_CMP_LT_OQ>(sb, m1b);
            m2a = _mm256_min_pd(_mm256_max_pd(m1a, sa), m2a);
            m2b = _mm256_min_pd(_mm256_max_pd(m1b, sb), m2b);
            m1a = _mm256_min_pd(sa, m1a);
            m1b = _mm256_min_pd(sb, m1b);
            ata = _mm256_blendv_pd(ata, block_no, closer_a);
            atb = _mm256_blendv_pd(atb, block_no, closer_b);
            block_no = _mm256_add_pd(block_no, one);
        }
        let mut lanes = LaneBest::EMPTY;
        for (out, lo, hi) in [
            (&mut lanes.m1, m1a, m1b),
            (&mut lanes.m2, m2a, m2b),
            (&mut lanes.at, ata, atb),
        ] {
            // SAFETY: `out` holds 8 values, the two stores write 0..4 and 4..8.
            unsafe {
                _mm256_storeu_pd(out.as_mut_ptr(), lo);
                _mm256_storeu_pd(out.as_mut_ptr().add(4), hi);
            }
        }
        lanes
    }
}

/// Which compiled version of a vector scan runs.
#[doc(hidden)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Width {
    /// The baseline instruction set (SSE2 on x86-64).
    Baseline,
    /// AVX2 when the CPU has it, else the baseline.
    Avx2,
}

impl Width {
    /// The widest version this CPU runs (tests may force the baseline on
    /// their thread with [`force_baseline`]).
    #[inline(always)]
    pub fn chosen() -> Width {
        #[cfg(test)]
        if FORCE_BASELINE.get() {
            return Width::Baseline;
        }
        Width::Avx2
    }

    /// Whether this width runs the AVX2 version here: asked for, on a CPU
    /// that has it (`is_x86_feature_detected` caches the answer).
    #[inline(always)]
    pub(super) fn runs_avx2(self) -> bool {
        #[cfg(target_arch = "x86_64")]
        if self == Width::Avx2 {
            return std::arch::is_x86_feature_detected!("avx2");
        }
        false
    }
}

/// Where the block scan and the grid cost the same in a GNG step, by
/// column count (1 to 4), on AVX2 and on the baseline: maps of uniform
/// points capped at 32 to 2048 nodes (docs/design.md, "Maps in 1 to 4
/// dimensions"). A grid's query walks `3^d` cells a ring, so the scan
/// pays longer in more columns.
const SCAN_MAX_AVX2: [usize; SCAN_MAX_DIM] = [64, 384, 768, 1536];
const SCAN_MAX_BASELINE: [usize; SCAN_MAX_DIM] = [64, 96, 192, 320];

/// Below how many points a Euclidean index over `dim` columns (1 to
/// [`SCAN_MAX_DIM`]) answers with the block scan rather than the grid, for
/// the scan this CPU runs (0 for other `dim`).
pub fn scan_max_points(dim: usize) -> usize {
    let table = if Width::chosen().runs_avx2() {
        &SCAN_MAX_AVX2
    } else {
        &SCAN_MAX_BASELINE
    };
    dim.checked_sub(1)
        .and_then(|i| table.get(i))
        .copied()
        .unwrap_or(0)
}

#[cfg(test)]
thread_local! {
    static FORCE_BASELINE: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Tests: the scans of this thread run on the baseline instruction set
/// while `on` (whole fits compared across widths).
#[cfg(test)]
pub(crate) fn force_baseline(on: bool) {
    FORCE_BASELINE.set(on);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::index::brute_nearest_two;
    use crate::index::tests::random_points;

    /// Points with many exact ties: integer coordinates in a small range,
    /// every third point duplicated.
    fn tied_points(n: usize, dim: usize, seed: u64) -> Vec<f64> {
        let mut pts = random_points(n, dim, seed, Some(1.0));
        for i in (2..n).step_by(3) {
            let (from, to) = ((i - 2) * dim, i * dim);
            pts.copy_within(from..from + dim, to);
        }
        pts
    }

    #[test]
    fn block_scan_equals_the_scalar_scan_at_every_width() {
        let mut compared = 0;
        for dim in 1..=SCAN_MAX_DIM {
            for n in [
                0, 1, 2, 3, 4, 5, 7, 8, 9, 15, 16, 17, 31, 33, 100, 255, 256, 257, 600,
            ] {
                for (seed, tied) in [(1, true), (2, false)] {
                    let pts = if tied {
                        tied_points(n, dim, seed)
                    } else {
                        random_points(n, dim, seed, None)
                    };
                    let scan = BlockScan::build(&pts, dim);
                    let queries = tied_points(60, dim, seed + 10);
                    for q in queries.chunks_exact(dim).chain(pts.chunks_exact(dim)) {
                        let want = brute_nearest_two(&pts, dim, q);
                        let base = scan.nearest_two_with(q, Width::Baseline);
                        let wide = scan.nearest_two_with(q, Width::Avx2);
                        // Bits too: the distances are compared with ==.
                        assert_eq!(base, want, "dim {dim} n {n}");
                        assert_eq!(wide, want, "dim {dim} n {n}");
                        assert_eq!(
                            base.map(|t| (t.first_sq.to_bits(), t.second_sq.to_bits())),
                            want.map(|t| (t.first_sq.to_bits(), t.second_sq.to_bits()))
                        );
                        compared += 1;
                    }
                }
            }
        }
        assert!(compared > 20_000, "{compared}");
    }

    #[test]
    fn block_scan_follows_moves_and_removals() {
        let dim = 3;
        let mut pts = tied_points(40, dim, 5);
        let mut scan = BlockScan::build(&pts, dim);
        let moves = tied_points(200, dim, 6);
        for (step, p) in moves.chunks_exact(dim).enumerate() {
            let n = pts.len() / dim;
            match step % 4 {
                0 | 1 => {
                    let id = (step * 7) % n;
                    pts[id * dim..][..dim].copy_from_slice(p);
                    scan.set(id, p);
                }
                2 if n > 3 => {
                    let id = (step * 5) % n;
                    let last = n - 1;
                    pts.copy_within(last * dim..n * dim, id * dim);
                    pts.truncate(last * dim);
                    scan.swap_remove(id);
                }
                _ => {
                    pts.extend_from_slice(p);
                    scan.push(p);
                }
            }
            assert_eq!(scan.len(), pts.len() / dim);
            for q in moves.chunks_exact(dim).take(20) {
                assert_eq!(scan.nearest_two(q), brute_nearest_two(&pts, dim, q));
            }
        }
    }
}
