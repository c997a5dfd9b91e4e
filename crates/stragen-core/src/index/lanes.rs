//! The grid's nearest-two search over buckets of [`SLOTS`] points
//! (`index/cells.rs`), lane by lane: the block scan's method
//! (`index/scan.rs`) over the cells a query visits (docs/design.md, "Maps
//! in 1 to 4 dimensions").
//!
//! Each lane keeps the three smallest squared distances of the points in
//! its slot of the buckets visited, and the buckets of the two smallest,
//! by selects with no data-dependent branch; a free slot (NaN) changes
//! nothing. The second smallest of all the lanes' and of the spilled
//! points' best two is the second distance so far, which the grid's
//! stopping rule reads. The answer is then the best two, under (distance,
//! id), of the points within it: while no lane's third is within it, each
//! lane's such points are among its two smallest, whose ids are known;
//! otherwise (three exact ties in one lane) the caller offers every visited
//! point within it. Keeping the second's bucket too matters: with four
//! lanes the best two share one in a query of four.
//! Each lane's sum is [`crate::geometry::sq_dist`]'s, term for term, so
//! the answer is the scalar search's bit for bit, ties included.

use super::cells::{Cells, SLOTS};
use super::scan::block_sq;
use super::BestTwo;

/// The lanes' state while a query visits cells: [`Lanes`] itself on the
/// baseline, [`avx2::Lanes`] in AVX2 registers; both compute the same
/// values, bit for bit.
pub(super) trait LaneSet: Copy {
    /// No point seen.
    const EMPTY: Self;
    /// Takes in the points of bucket `b` (its `slots`, `K` columns).
    fn visit<const K: usize>(&mut self, slots: &[f64], q: &[f64; K], b: usize);
    /// The state as plain values.
    fn values(&self) -> Lanes;
}

impl LaneSet for Lanes {
    const EMPTY: Lanes = Lanes::EMPTY;

    #[inline(always)]
    fn visit<const K: usize>(&mut self, slots: &[f64], q: &[f64; K], b: usize) {
        Lanes::visit(self, slots, q, b);
    }

    #[inline(always)]
    fn values(&self) -> Lanes {
        *self
    }
}

/// Per lane: the three smallest squared distances and the buckets of the
/// two smallest, as floats (exact below 2^53; -1 while unset).
#[derive(Debug, Clone, Copy)]
pub(super) struct Lanes {
    m1: [f64; SLOTS],
    m2: [f64; SLOTS],
    m3: [f64; SLOTS],
    at1: [f64; SLOTS],
    at2: [f64; SLOTS],
}

impl Lanes {
    pub(super) const EMPTY: Lanes = Lanes {
        m1: [f64::INFINITY; SLOTS],
        m2: [f64::INFINITY; SLOTS],
        m3: [f64::INFINITY; SLOTS],
        at1: [-1.0; SLOTS],
        at2: [-1.0; SLOTS],
    };

    /// Takes in the points of bucket `b` (its `slots`, `K` columns).
    #[inline(always)]
    pub(super) fn visit<const K: usize>(&mut self, slots: &[f64], q: &[f64; K], b: usize) {
        let s = block_sq::<K, SLOTS>(slots, q);
        let b = b as f64;
        for (j, &d) in s.iter().enumerate() {
            let (m1, m2) = (self.m1[j], self.m2[j]);
            let (first, second) = (d < m1, d < m2);
            // A sorting network: `max(a, b)` is `a > b ? a : b`, `min(a, b)`
            // is `a < b ? a : b`, so a NaN `d` falls out at every stage.
            let up = if m1 > d { m1 } else { d };
            let up2 = if m2 > up { m2 } else { up };
            self.m3[j] = if up2 < self.m3[j] { up2 } else { self.m3[j] };
            self.m2[j] = if up < m2 { up } else { m2 };
            self.m1[j] = if first { d } else { m1 };
            let at2 = if second { b } else { self.at2[j] };
            self.at2[j] = if first { self.at1[j] } else { at2 };
            self.at1[j] = if first { b } else { self.at1[j] };
        }
    }

    /// The second smallest distance of the lanes' points and `spill`'s:
    /// one of the distances, bit for bit (selections only).
    #[inline(always)]
    pub(super) fn second(&self, spill: &BestTwo) -> f64 {
        let (mut lo, mut sec) = (spill.d1, spill.d2);
        for j in 0..SLOTS {
            let (a, b) = (lo, self.m1[j]);
            let hi = if a > b { a } else { b };
            let s = if sec < self.m2[j] { sec } else { self.m2[j] };
            sec = if hi < s { hi } else { s };
            lo = if a < b { a } else { b };
        }
        sec
    }

    /// Whether the lanes alone name the points within `cut`: no lane holds
    /// three of them.
    #[inline(always)]
    pub(super) fn names_all(&self, cut: f64) -> bool {
        !self.m3.iter().fold(false, |any, &d| any | (d <= cut))
    }

    /// Offers to `best` each lane's two smallest within `cut` (when
    /// [`Lanes::names_all`]), with their ids from `cells`.
    #[inline(always)]
    pub(super) fn offer_smallest(&self, cut: f64, cells: &Cells, best: &mut BestTwo) {
        // A bucket number is below 2^32 (ids are u32): the cast through u32
        // is a few instructions fewer than a saturating one to usize.
        for j in 0..SLOTS {
            if self.m1[j] <= cut {
                best.offer(self.m1[j], cells.slot_id(self.at1[j] as u32 as usize, j));
            }
            if self.m2[j] <= cut {
                best.offer(self.m2[j], cells.slot_id(self.at2[j] as u32 as usize, j));
            }
        }
    }
}

/// Offers to `best` every point of bucket `b` within `cut` (the search's
/// second pass).
#[inline(always)]
pub(super) fn offer_within<const K: usize>(
    cells: &Cells,
    b: usize,
    q: &[f64; K],
    cut: f64,
    best: &mut BestTwo,
) {
    let s = block_sq::<K, SLOTS>(cells.slots_of::<K>(b), q);
    for (j, &d) in s.iter().enumerate() {
        if d <= cut {
            best.offer(d, cells.slot_id(b, j));
        }
    }
}

/// [`Lanes`] in AVX2 registers.
#[cfg(target_arch = "x86_64")]
pub(super) mod avx2 {
    use super::{LaneSet, SLOTS};
    use std::arch::x86_64::*;

    /// The lanes' three smallest and the buckets of the two smallest, one
    /// vector each.
    #[derive(Debug, Clone, Copy)]
    pub(in super::super) struct Lanes {
        m1: __m256d,
        m2: __m256d,
        m3: __m256d,
        at1: __m256d,
        at2: __m256d,
    }

    impl LaneSet for Lanes {
        // SAFETY (transmute): four f64 are the bits of one __m256d.
        const EMPTY: Lanes = unsafe {
            Lanes {
                m1: std::mem::transmute::<[f64; 4], __m256d>([f64::INFINITY; 4]),
                m2: std::mem::transmute::<[f64; 4], __m256d>([f64::INFINITY; 4]),
                m3: std::mem::transmute::<[f64; 4], __m256d>([f64::INFINITY; 4]),
                at1: std::mem::transmute::<[f64; 4], __m256d>([-1.0; 4]),
                at2: std::mem::transmute::<[f64; 4], __m256d>([-1.0; 4]),
            }
        };

        /// [`super::Lanes::visit`]'s values with the same operations:
        /// `minpd(a, b)` is `a < b ? a : b`, `maxpd(a, b)` is
        /// `a > b ? a : b` (NaN giving `b`). Only called from code compiled
        /// for AVX2 on a CPU that has it.
        #[inline(always)]
        fn visit<const K: usize>(&mut self, slots: &[f64], q: &[f64; K], b: usize) {
            // SAFETY: the caller runs on AVX2 (the grid's `nearest_two_avx2`);
            // each load reads SLOTS = 4 values of one column of `slots`.
            unsafe {
                let mut s = _mm256_setzero_pd();
                for (a, &qa) in q.iter().enumerate() {
                    if let Some(col) = slots[a * SLOTS..].first_chunk::<SLOTS>() {
                        let d = _mm256_sub_pd(_mm256_loadu_pd(col.as_ptr()), _mm256_set1_pd(qa));
                        s = _mm256_add_pd(s, _mm256_mul_pd(d, d));
                    }
                }
                let first = _mm256_cmp_pd::<_CMP_LT_OQ>(s, self.m1);
                let second = _mm256_cmp_pd::<_CMP_LT_OQ>(s, self.m2);
                let up = _mm256_max_pd(self.m1, s);
                self.m3 = _mm256_min_pd(_mm256_max_pd(self.m2, up), self.m3);
                self.m2 = _mm256_min_pd(up, self.m2);
                self.m1 = _mm256_min_pd(s, self.m1);
                let b = _mm256_set1_pd(b as f64);
                let at2 = _mm256_blendv_pd(self.at2, b, second);
                self.at2 = _mm256_blendv_pd(at2, self.at1, first);
                self.at1 = _mm256_blendv_pd(self.at1, b, first);
            }
        }

        #[inline(always)]
        fn values(&self) -> super::Lanes {
            let mut out = super::Lanes::EMPTY;
            // SAFETY: each store writes the 4 values of one array.
            unsafe {
                _mm256_storeu_pd(out.m1.as_mut_ptr(), self.m1);
                _mm256_storeu_pd(out.m2.as_mut_ptr(), self.m2);
                _mm256_storeu_pd(out.m3.as_mut_ptr(), self.m3);
                _mm256_storeu_pd(out.at1.as_mut_ptr(), self.at1);
                _mm256_storeu_pd(out.at2.as_mut_ptr(), self.at2);
            }
            out
        }
    }
}
