//! The order in which training samples are presented: uniform random order
//! (GNG, GWR) and Motor Babbling (STRAGEN, thesis 6.1.1).
//!
//! This file names the one random generator of the crate.

use crate::{candidate_scan, Result, StragenError};
use rand::{RngCore, SeedableRng};

/// The crate's random generator: xoshiro256++, fast and seedable.
pub type Rng = rand_xoshiro::Xoshiro256PlusPlus;

/// A generator from a seed.
pub fn rng(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

/// A uniform integer in `0..n` (`n > 0`) by one multiply (Lemire's method
/// without the rejection step: the bias is below n / 2^64).
#[inline(always)]
pub fn below(rng: &mut Rng, n: usize) -> usize {
    ((rng.next_u64() as u128 * n as u128) >> 64) as usize
}

/// A uniform float in `[0, 1)`.
#[inline(always)]
pub fn unit(rng: &mut Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// `k` distinct indices out of `0..n` in random order (at most `n`), by a
/// partial Fisher-Yates shuffle: where CHL's centres and GCS's first
/// simplex start.
pub fn distinct(rng: &mut Rng, n: usize, k: usize) -> Vec<usize> {
    let k = k.min(n);
    let mut all: Vec<usize> = (0..n).collect();
    for i in 0..k {
        let j = i + below(rng, n - i);
        all.swap(i, j);
    }
    all.truncate(k);
    all
}

/// Samples presented in uniform random order, with replacement.
#[derive(Debug, Clone)]
pub struct RandomOrder {
    n: usize,
}

impl RandomOrder {
    /// A sampler over `n > 0` rows.
    pub fn new(n: usize) -> RandomOrder {
        RandomOrder { n }
    }

    /// The next row.
    #[inline]
    pub fn next(&mut self, rng: &mut Rng) -> usize {
        below(rng, self.n)
    }

    /// The row [`RandomOrder::next`] gives next, leaving `rng` as it is:
    /// what a run prefetches a step ahead.
    #[inline]
    pub fn peek(&self, rng: &Rng) -> usize {
        below(&mut rng.clone(), self.n)
    }
}

/// Motor Babbling (thesis 6.1.1, docs/thesis-readings.md, reading 6): samples are drawn without
/// replacement; after the first (random) one, each draw takes `q` random
/// candidates from the pool of samples not yet presented and returns the one
/// nearest the previous sample on the eta columns (the first on ties). When
/// the pool is empty it is refilled and babbling goes on from the last sample.
///
/// The pool keeps each sample's eta coordinates next to its row number, the
/// unpresented ones first, so a candidate costs one memory access; a drawn
/// sample is swapped to the end of the unpresented ones (the order
/// swap-remove leaves). The presented ones stay behind them, so when a pass
/// ends the pool is put back in row order from its own entries: the data's
/// eta columns are held once (for a moment twice, up to 2^20 rows). Rows
/// streamed in later ([`MotorBabbling::add_rows`]) join the pool of the
/// current pass at the end of its unpresented rows: nothing else indexes
/// the pool, so nothing needs rebuilding.
///
/// A sampler made by [`MotorBabbling::in_place`] holds no coordinates: its
/// draws ([`MotorBabbling::next_reading`]) read each candidate's from the
/// rows where they are, for data too large to copy columns of; it draws the
/// same rows.
#[derive(Debug, Clone)]
pub struct MotorBabbling {
    k: usize,
    n: usize,
    q: usize,
    /// Every row, the `left` unpresented ones first, and their eta
    /// coordinates in the same order (`k` a row; empty when `in_place`).
    pool: Vec<u32>,
    pool_eta: Vec<f64>,
    /// Whether the coordinates are read from the rows at each draw.
    in_place: bool,
    left: usize,
    last: Option<usize>,
    /// The eta coordinates of the last sample.
    last_eta: Vec<f64>,
    /// Whether draws over 2 to 4 columns may use vectors (tests turn it off
    /// to compare with the one-by-one scan), and their scratch: a draw's
    /// candidate positions.
    vectors: bool,
    candidate_positions: Vec<u32>,
}

impl MotorBabbling {
    /// A sampler over the rows of `eta` (row-major, `k` columns, at least
    /// one row) with `q >= 1` candidates a draw.
    pub fn new(eta: Vec<f64>, k: usize, q: usize) -> MotorBabbling {
        let n = eta.len() / k.max(1);
        MotorBabbling {
            pool: (0..n as u32).collect(),
            pool_eta: eta,
            in_place: false,
            left: n,
            k,
            n,
            q: q.max(1),
            last: None,
            last_eta: vec![0.0; k],
            vectors: (2..=4).contains(&k),
            candidate_positions: if (2..=4).contains(&k) {
                vec![0; q.clamp(1, candidate_scan::MAX_Q)]
            } else {
                Vec::new()
            },
        }
    }

    /// A sampler over `n` rows (at least one) of `k` eta columns that it
    /// does not hold: [`MotorBabbling::next_reading`] reads the
    /// candidates' coordinates from the rows. It draws the rows
    /// [`MotorBabbling::new`] draws over the same coordinates, without the
    /// copy of the columns (docs/design.md, "Data model").
    pub fn in_place(n: usize, k: usize, q: usize) -> MotorBabbling {
        MotorBabbling {
            pool: (0..n as u32).collect(),
            pool_eta: Vec::new(),
            in_place: true,
            left: n,
            k,
            n,
            q: q.max(1),
            last: None,
            last_eta: vec![0.0; k],
            vectors: false,
            candidate_positions: Vec::new(),
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether there is no row.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Streaming: adds the rows of `eta` (row-major, the same `k` columns)
    /// after the existing ones, numbered on from [`MotorBabbling::len`].
    /// They are not yet presented, so they join the current pass (candidates
    /// from the next draw on) and every pass after; babbling goes on from
    /// the last sample. Rows added before the first draw give the sampler of
    /// all the rows, bit for bit.
    ///
    /// # Errors
    /// [`StragenError::InvalidParameter`] when `eta` is not whole rows, or
    /// when the rows would number more than `u32::MAX` (the pool's row
    /// type); the sampler is then unchanged.
    pub fn add_rows(&mut self, eta: &[f64]) -> Result<()> {
        let k = self.k.max(1);
        let added = eta.len() / k;
        if !eta.len().is_multiple_of(k) {
            return Err(StragenError::param(
                "data",
                format!("{} eta values", eta.len()),
                &format!("rows of {k} eta columns"),
            ));
        }
        let n = self.n + added;
        if n > u32::MAX as usize {
            return Err(StragenError::param(
                "data",
                format!("{added} more rows after {}", self.n),
                "at most 4294967295 rows in all (Motor Babbling numbers rows in 32 bits)",
            ));
        }
        let (left, k) = (self.left, self.k);
        self.pool.splice(left..left, self.n as u32..n as u32);
        if !self.in_place {
            self.pool_eta
                .splice(left * k..left * k, eta.iter().copied());
        }
        self.left += added;
        self.n = n;
        Ok(())
    }

    /// The next row, of a sampler that holds its coordinates
    /// ([`MotorBabbling::new`]; one made by [`MotorBabbling::in_place`]
    /// draws with [`MotorBabbling::next_reading`]).
    pub fn next(&mut self, rng: &mut Rng) -> usize {
        debug_assert!(
            !self.in_place,
            "an in-place sampler draws with next_reading"
        );
        self.next_reading(rng, |_, _| {})
    }

    /// The next row; `eta_of(row, out)` writes a row's eta coordinates
    /// when the sampler reads them in place (a sampler that holds them
    /// never calls it).
    pub fn next_reading(
        &mut self,
        rng: &mut Rng,
        mut eta_of: impl FnMut(usize, &mut [f64]),
    ) -> usize {
        if self.left == 0 {
            self.restore_row_order();
            self.left = self.n;
        }
        let pos = match self.last {
            None => below(rng, self.left),
            Some(_) if self.in_place => self.pick_reading(rng, &mut eta_of),
            Some(_) => match self.k {
                1 => self.pick::<1>(rng),
                2 => self.pick_vectors::<2>(rng),
                3 => self.pick_vectors::<3>(rng),
                4 => self.pick_vectors::<4>(rng),
                _ => self.pick_any(rng),
            },
        };
        let k = self.k;
        let row = self.pool[pos] as usize;
        if self.in_place {
            eta_of(row, &mut self.last_eta);
        } else {
            self.last_eta
                .copy_from_slice(&self.pool_eta[pos * k..pos * k + k]);
        }
        let end = self.left - 1;
        self.swap(pos, end);
        self.left = end;
        self.last = Some(row);
        row
    }

    /// Swaps pool entries `a` and `b` with their coordinates (a draw
    /// takes its row out of the pass this way), as rows of a fixed size
    /// for 1 to 4 columns.
    #[inline]
    fn swap(&mut self, a: usize, b: usize) {
        if a == b {
            return;
        }
        self.pool.swap(a, b);
        if self.in_place {
            return;
        }
        match self.k {
            1 => self.pool_eta.swap(a, b),
            2 => self.pool_eta.as_chunks_mut::<2>().0.swap(a, b),
            3 => self.pool_eta.as_chunks_mut::<3>().0.swap(a, b),
            4 => self.pool_eta.as_chunks_mut::<4>().0.swap(a, b),
            k => {
                for j in 0..k {
                    self.pool_eta.swap(a * k + j, b * k + j);
                }
            }
        }
    }

    /// Where the sampler stands, to come back to with
    /// [`MotorBabbling::restore`]: the pool's order and the pass (4 bytes a
    /// row, where a clone copies the eta columns as well). The off-line
    /// pruning draws from the run's own sampler between the two.
    pub fn mark(&self) -> BabblingMark {
        BabblingMark {
            pool: self.pool.clone(),
            left: self.left,
            last: self.last,
            last_eta: self.last_eta.clone(),
        }
    }

    /// Puts the sampler back where [`MotorBabbling::mark`] found it: the
    /// draws after it are the draws of a clone made then. The pool is
    /// reordered in place (rows added since the mark are refused: the
    /// sampler is then left as it is).
    ///
    /// # Errors
    /// [`StragenError::InvalidParameter`] when the mark holds another
    /// number of rows.
    pub fn restore(&mut self, mark: BabblingMark) -> Result<()> {
        if mark.pool.len() != self.n {
            return Err(StragenError::param(
                "mark",
                format!("{} rows", mark.pool.len()),
                &format!("a mark of this sampler's {} rows", self.n),
            ));
        }
        // Held coordinates: row r at position r, then each position i
        // takes row mark.pool[i].
        if !self.in_place {
            self.restore_row_order();
            self.permute_coordinates(&mark.pool);
        }
        self.pool = mark.pool;
        self.left = mark.left;
        self.last = mark.last;
        self.last_eta = mark.last_eta;
        Ok(())
    }

    /// Moves the coordinates held in row order to the pool order `order`
    /// (position `i` takes row `order[i]`), cycle by cycle, in place.
    fn permute_coordinates(&mut self, order: &[u32]) {
        let k = self.k;
        let mut placed = vec![false; self.n];
        let mut held = vec![0.0; k];
        for start in 0..self.n {
            if placed[start] {
                continue;
            }
            held.copy_from_slice(&self.pool_eta[start * k..start * k + k]);
            let mut i = start;
            loop {
                placed[i] = true;
                let from = order[i] as usize;
                if from == start {
                    self.pool_eta[i * k..i * k + k].copy_from_slice(&held);
                    break;
                }
                self.pool_eta.copy_within(from * k..from * k + k, i * k);
                i = from;
            }
        }
    }

    /// Puts every row back at its own position (a pass is over): the pool
    /// of a new pass, as at the start. Up to [`SCATTER_MAX_ROWS`] held rows
    /// are written to their places in a new copy of the columns, larger
    /// pools swapped cycle by cycle in place (no second copy).
    fn restore_row_order(&mut self) {
        if !self.in_place && self.n <= SCATTER_MAX_ROWS {
            let k = self.k;
            let mut eta = vec![0.0; self.pool_eta.len()];
            for (from, &row) in self.pool_eta.chunks_exact(k.max(1)).zip(&self.pool) {
                let at = row as usize * k;
                eta[at..at + k].copy_from_slice(from);
            }
            self.pool_eta = eta;
            for (i, row) in self.pool.iter_mut().enumerate() {
                *row = i as u32;
            }
            return;
        }
        for i in 0..self.pool.len() {
            while self.pool[i] as usize != i {
                let j = self.pool[i] as usize;
                self.swap(i, j);
            }
        }
    }

    /// Pool position of the candidate nearest the last sample (K eta
    /// columns).
    #[inline(always)]
    fn pick<const K: usize>(&self, rng: &mut Rng) -> usize {
        let Some(&p) = self.last_eta.first_chunk::<K>() else {
            return 0;
        };
        let (pool, _) = self.pool_eta[..self.left * K].as_chunks::<K>();
        let mut best = Best::default();
        candidates(self.q, pool.len(), true, rng, |pos| {
            best.offer(pos, crate::geometry::sq_dist(&pool[pos], &p));
        });
        best.pos
    }

    /// [`MotorBabbling::pick`] over 2 to 4 columns, four candidates at a
    /// time where the CPU allows (`candidate_scan.rs`): the same row.
    fn pick_vectors<const K: usize>(&mut self, rng: &mut Rng) -> usize {
        let (pool, _) = self.pool_eta[..self.left * K].as_chunks::<K>();
        if let (true, Some(p)) = (self.vectors, self.last_eta.first_chunk::<K>()) {
            let at = &mut self.candidate_positions;
            if let Some(pos) = candidate_scan::nearest_on_vectors(pool, p, self.q, rng, at) {
                return pos;
            }
        }
        self.pick::<K>(rng)
    }

    /// [`MotorBabbling::pick`] and [`MotorBabbling::pick_any`] over
    /// coordinates read from the rows: the same candidates (paired for 1 to
    /// 4 columns), the same nearest.
    fn pick_reading(&self, rng: &mut Rng, eta_of: &mut impl FnMut(usize, &mut [f64])) -> usize {
        let mut c = vec![0.0; self.k];
        let mut best = Best::default();
        candidates(self.q, self.left, self.k <= 4, rng, |pos| {
            eta_of(self.pool[pos] as usize, &mut c);
            best.offer(pos, crate::geometry::sq_dist(&c, &self.last_eta));
        });
        best.pos
    }

    /// [`MotorBabbling::pick`] for any number of columns.
    fn pick_any(&self, rng: &mut Rng) -> usize {
        let k = self.k;
        let p = &self.last_eta;
        let mut best = Best::default();
        candidates(self.q, self.left, false, rng, |pos| {
            best.offer(
                pos,
                crate::geometry::sq_dist(&self.pool_eta[pos * k..pos * k + k], p),
            );
        });
        best.pos
    }
}

/// The most held rows a pass's end puts back in order through a second
/// copy of their columns (16 MiB at two columns): faster than swapping
/// cycle by cycle, where the copy is small beside the data.
const SCATTER_MAX_ROWS: usize = 1 << 20;

/// Where a [`MotorBabbling`] stood ([`MotorBabbling::mark`]).
#[derive(Debug, Clone)]
pub struct BabblingMark {
    pool: Vec<u32>,
    left: usize,
    last: Option<usize>,
    last_eta: Vec<f64>,
}

/// The nearest candidate so far, the first on ties.
struct Best {
    pos: usize,
    sq: f64,
}

impl Default for Best {
    fn default() -> Best {
        Best {
            pos: 0,
            sq: f64::INFINITY,
        }
    }
}

impl Best {
    #[inline(always)]
    fn offer(&mut self, pos: usize, sq: f64) {
        if sq < self.sq {
            (self.pos, self.sq) = (pos, sq);
        }
    }
}

/// Calls `offer(pos)` for the candidate positions of one draw from a pool
/// of `m`: every position when `m <= q`, else `q` uniform ones; `paired`
/// (1 to 4 columns) takes two from each 64-bit draw, low half first
/// (32-bit multiply-shift; the bias is below m / 2^32), else one
/// [`below`] a candidate. This order is the babbling stream.
#[inline(always)]
fn candidates(q: usize, m: usize, paired: bool, rng: &mut Rng, mut offer: impl FnMut(usize)) {
    if m <= q {
        // Fewer left than candidates: consider them all.
        (0..m).for_each(offer);
    } else if paired && m <= u32::MAX as usize {
        let m64 = m as u64;
        for _ in 0..q / 2 {
            let r = rng.next_u64();
            offer((((r & 0xFFFF_FFFF) * m64) >> 32) as usize);
            offer((((r >> 32) * m64) >> 32) as usize);
        }
        if q % 2 == 1 {
            let r = rng.next_u64();
            offer((((r & 0xFFFF_FFFF) * m64) >> 32) as usize);
        }
    } else {
        for _ in 0..q {
            offer(below(rng, m));
        }
    }
}

/// Motor Babbling over the rows of a data set read in place: the rows
/// [`MotorBabbling`] draws over the same columns, with the same seed, one
/// for one, without copying the columns (its pool holds row numbers only).
/// For the few draws of validation samples out of a large data set, where
/// [`MotorBabbling`]'s two copies of the columns were a large part of a
/// fit's memory.
pub struct BabblingInPlace<'a> {
    data: &'a [f64],
    dim: usize,
    cols: &'a [usize],
    n: usize,
    q: usize,
    pool: Vec<u32>,
    last: Option<usize>,
}

impl<'a> BabblingInPlace<'a> {
    /// A sampler over the rows of `data` (row-major, `dim` columns, at
    /// least one row), measured on columns `cols`, with `q >= 1`
    /// candidates a draw.
    pub fn new(data: &'a [f64], dim: usize, cols: &'a [usize], q: usize) -> BabblingInPlace<'a> {
        let n = data.len() / dim.max(1);
        BabblingInPlace {
            data,
            dim,
            cols,
            n,
            q: q.max(1),
            pool: Vec::new(),
            last: None,
        }
    }

    /// Row `row` on the columns, as `[f64; K]`.
    #[inline(always)]
    fn point<const K: usize>(&self, row: usize) -> [f64; K] {
        std::array::from_fn(|j| self.data[row * self.dim + self.cols[j]])
    }

    /// The next row: [`MotorBabbling::next`]'s.
    pub fn next(&mut self, rng: &mut Rng) -> usize {
        if self.pool.is_empty() {
            self.pool.extend(0..self.n as u32);
        }
        let pos = match self.last {
            None => below(rng, self.pool.len()),
            Some(prev) => match self.cols.len() {
                1 => self.pick::<1>(prev, rng),
                2 => self.pick::<2>(prev, rng),
                3 => self.pick::<3>(prev, rng),
                4 => self.pick::<4>(prev, rng),
                _ => self.pick_any(prev, rng),
            },
        };
        let row = self.pool.swap_remove(pos) as usize;
        self.last = Some(row);
        row
    }

    #[inline(always)]
    fn pick<const K: usize>(&self, prev: usize, rng: &mut Rng) -> usize {
        let p: [f64; K] = self.point(prev);
        let mut best = Best::default();
        candidates(self.q, self.pool.len(), true, rng, |pos| {
            let c: [f64; K] = self.point(self.pool[pos] as usize);
            best.offer(pos, crate::geometry::sq_dist(&c, &p));
        });
        best.pos
    }

    fn pick_any(&self, prev: usize, rng: &mut Rng) -> usize {
        let at = |row: usize| -> Vec<f64> {
            self.cols
                .iter()
                .map(|&c| self.data[row * self.dim + c])
                .collect()
        };
        let p = at(prev);
        let mut c = vec![0.0; self.cols.len()];
        let mut best = Best::default();
        candidates(self.q, self.pool.len(), false, rng, |pos| {
            let row = self.pool[pos] as usize;
            for (slot, &col) in c.iter_mut().zip(self.cols) {
                *slot = self.data[row * self.dim + col];
            }
            best.offer(pos, crate::geometry::sq_dist(&c, &p));
        });
        best.pos
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_peek_is_the_next_row_and_moves_nothing() {
        let mut order = RandomOrder::new(1_000_003);
        let mut r = rng(7);
        for _ in 0..100 {
            let ahead = order.peek(&r);
            assert_eq!(order.peek(&r), ahead);
            assert_eq!(order.next(&mut r), ahead);
        }
    }

    #[test]
    fn babbling_presents_every_sample_once_per_pass() {
        let eta: Vec<f64> = (0..500).map(|i| (i as f64).sin()).collect();
        let mut mb = MotorBabbling::new(eta, 2, 10);
        let mut r = rng(1);
        for _pass in 0..3 {
            let mut seen: Vec<usize> = (0..250).map(|_| mb.next(&mut r)).collect();
            seen.sort_unstable();
            assert_eq!(seen, (0..250).collect::<Vec<_>>());
        }
    }

    #[test]
    fn rows_added_before_any_draw_give_the_sampler_of_all_rows() {
        let eta: Vec<f64> = (0..600).map(|i| (i as f64 * 0.7).sin()).collect();
        let mut whole = MotorBabbling::new(eta.clone(), 2, 10);
        let mut grown = MotorBabbling::new(eta[..200].to_vec(), 2, 10);
        grown.add_rows(&eta[200..]).unwrap();
        let (mut a, mut b) = (rng(4), rng(4));
        for _ in 0..900 {
            assert_eq!(whole.next(&mut a), grown.next(&mut b));
        }
    }

    #[test]
    fn rows_added_mid_pass_join_it_and_every_pass_after() {
        let eta: Vec<f64> = (0..200).map(|i| (i as f64).cos()).collect();
        let mut mb = MotorBabbling::new(eta[..100].to_vec(), 1, 7);
        let mut r = rng(5);
        let mut first: Vec<usize> = (0..40).map(|_| mb.next(&mut r)).collect();
        mb.add_rows(&eta[100..]).unwrap();
        assert_eq!(mb.len(), 200);
        // The rest of the pass: the 60 left of the first rows, the 100 new.
        first.extend((0..160).map(|_| mb.next(&mut r)));
        first.sort_unstable();
        assert_eq!(first, (0..200).collect::<Vec<_>>());
        let mut second: Vec<usize> = (0..200).map(|_| mb.next(&mut r)).collect();
        second.sort_unstable();
        assert_eq!(second, (0..200).collect::<Vec<_>>());
        // Not whole rows: refused, the sampler unchanged.
        let mut two = MotorBabbling::new(eta[..10].to_vec(), 2, 3);
        assert!(two.add_rows(&[1.0, 2.0, 3.0]).is_err());
        assert_eq!(two.len(), 5);
    }

    /// The in-place sampler draws the rows of the sampler over copied
    /// columns, one for one, over several passes, for 1 to 7 columns.
    #[test]
    fn babbling_in_place_draws_the_same_rows() {
        let dim = 9;
        let data: Vec<f64> = (0..300 * dim)
            .map(|i| ((i * 7919) % 1000) as f64 / 37.0)
            .collect();
        for cols in [
            &[4][..],
            &[1, 7],
            &[8, 0, 3],
            &[2, 3, 4, 5],
            &[0, 1, 2, 3, 4, 5, 6],
        ] {
            for q in [1, 5, 100, 400] {
                let eta = crate::layout::select_cols(&data, dim, cols);
                let mut copied = MotorBabbling::new(eta, cols.len(), q);
                let mut in_place = BabblingInPlace::new(&data, dim, cols, q);
                let (mut a, mut b) = (rng(6), rng(6));
                for draw in 0..700 {
                    assert_eq!(
                        copied.next(&mut a),
                        in_place.next(&mut b),
                        "{cols:?}, q {q}, draw {draw}"
                    );
                }
            }
        }
    }

    /// Over 2 to 4 columns with many exact ties (a coarse lattice, each
    /// point repeated), draws four candidates at a time give the rows of
    /// the one-by-one scan over several passes, for q around the lanes.
    #[test]
    fn vector_draws_give_the_rows_of_the_one_by_one_scan() {
        for k in 2..=4 {
            let eta: Vec<f64> = (0..k * 500).map(|i| ((i * 37) % 7) as f64 * 0.25).collect();
            for q in [1, 2, 3, 4, 5, 6, 7, 8, 9, 99, 100, 101, 600] {
                let mut vectors = MotorBabbling::new(eta.clone(), k, q);
                let mut scalar = MotorBabbling::new(eta.clone(), k, q);
                scalar.vectors = false;
                let (mut a, mut b) = (rng(8), rng(8));
                for draw in 0..1600 {
                    let (x, y) = (vectors.next(&mut a), scalar.next(&mut b));
                    assert_eq!(x, y, "k {k}, q {q}, draw {draw}");
                }
            }
        }
    }

    /// A sampler reading its coordinates in place draws the rows of one
    /// holding them, for 1 to 7 columns, across passes, rows streamed in
    /// mid-pass and a mark restored.
    #[test]
    fn an_in_place_sampler_draws_the_rows_of_one_holding_the_columns() {
        for k in 1..=7 {
            let eta: Vec<f64> = (0..k * 300).map(|i| ((i * 37) % 11) as f64 * 0.5).collect();
            for q in [1, 5, 100, 400] {
                let mut held = MotorBabbling::new(eta[..200 * k].to_vec(), k, q);
                let mut read = MotorBabbling::in_place(200, k, q);
                let at =
                    |row: usize, out: &mut [f64]| out.copy_from_slice(&eta[row * k..row * k + k]);
                let (mut a, mut b) = (rng(3), rng(3));
                let mut both =
                    |held: &mut MotorBabbling, read: &mut MotorBabbling, draws: usize| {
                        for draw in 0..draws {
                            let want = held.next(&mut a);
                            assert_eq!(
                                read.next_reading(&mut b, at),
                                want,
                                "k {k}, q {q}, draw {draw}"
                            );
                        }
                    };
                both(&mut held, &mut read, 250);
                held.add_rows(&eta[200 * k..]).unwrap();
                read.add_rows(&eta[200 * k..]).unwrap();
                let (mark_held, mark_read) = (held.mark(), read.mark());
                both(&mut held, &mut read, 100);
                held.restore(mark_held).unwrap();
                read.restore(mark_read).unwrap();
                both(&mut held, &mut read, 500);
            }
        }
    }

    /// Draws after a restore are the draws of a clone made at the mark,
    /// across the end of a pass in between and after it.
    #[test]
    fn a_restored_sampler_draws_what_a_clone_from_the_mark_draws() {
        let eta: Vec<f64> = (0..3 * 120).map(|i| ((i * 7919) % 97) as f64).collect();
        for (before, between) in [(0, 50), (30, 200), (119, 1), (60, 360)] {
            let mut mb = MotorBabbling::new(eta.clone(), 3, 9);
            let mut r = rng(11);
            for _ in 0..before {
                mb.next(&mut r);
            }
            let (mut clone, mark, mut r_clone) = (mb.clone(), mb.mark(), r.clone());
            for _ in 0..between {
                mb.next(&mut r);
            }
            mb.restore(mark).unwrap();
            r = r_clone.clone();
            for draw in 0..400 {
                assert_eq!(
                    mb.next(&mut r),
                    clone.next(&mut r_clone),
                    "{before}+{between}, draw {draw}"
                );
            }
        }
        let mut other = MotorBabbling::new(eta[..30].to_vec(), 3, 9);
        let mark = MotorBabbling::new(eta, 3, 9).mark();
        assert!(other.restore(mark).is_err());
    }

    #[test]
    fn babbling_walks_to_near_samples() {
        // A line of points: with many candidates each step is short.
        let eta: Vec<f64> = (0..1000).map(|i| i as f64).collect();
        let mut mb = MotorBabbling::new(eta, 1, 200);
        let mut r = rng(2);
        let mut prev = mb.next(&mut r) as f64;
        let mut total = 0.0;
        for _ in 0..500 {
            let x = mb.next(&mut r) as f64;
            total += (x - prev).abs();
            prev = x;
        }
        // Uniform random order would average ~333 a step.
        assert!(total / 500.0 < 20.0, "mean step {}", total / 500.0);
    }

    #[test]
    fn below_is_in_range_and_uniformish() {
        let mut r = rng(3);
        let mut counts = [0usize; 7];
        for _ in 0..70_000 {
            counts[below(&mut r, 7)] += 1;
        }
        assert!(counts.iter().all(|&c| (9_000..11_000).contains(&c)));
        assert!((0..1000).all(|_| (0.0..1.0).contains(&unit(&mut r))));
    }
}
