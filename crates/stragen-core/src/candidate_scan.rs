//! The nearest of one Motor Babbling draw's candidates over 2 to 4 eta
//! columns (thesis 6.1.1, docs/thesis-readings.md, reading 6), four
//! candidates at a time on AVX2 when this CPU has it.
//!
//! A draw looks at `q` (100) random candidates and keeps the one nearest
//! the last sample, the first on ties. Here four candidates share a
//! vector: lane by lane the scan keeps the first nearest of its lane's
//! candidates, and the lanes' winners are merged by distance and then by
//! candidate order, which is the candidate the one-by-one scan keeps. The
//! candidates are drawn from the generator exactly as
//! `sampling::candidates` draws them (two from each 64-bit number, low
//! half first), and each distance keeps the scalar operations of
//! [`sq_dist`] in their order (no fused multiply-add): the same stream and
//! the same bits (docs/design.md, "Motor Babbling on vectors").

#[cfg(target_arch = "x86_64")]
use crate::sampling::Rng;

/// Most candidates a draw scans four at a time (a larger `q` is scanned
/// one by one): the size of the scratch the caller keeps.
pub(crate) const MAX_Q: usize = 4096;

/// The pool position of the first candidate nearest `p` among `q` (at most
/// [`MAX_Q`]) drawn from `pool` (more than `q` points, at most `u32::MAX`)
/// as `sampling::candidates` draws them paired; `at` is scratch of at
/// least `q` entries. `None` when this CPU has no AVX2 (the caller scans
/// one by one).
#[inline]
pub(crate) fn nearest_on_vectors<const K: usize>(
    pool: &[[f64; K]],
    p: &[f64; K],
    q: usize,
    rng: &mut crate::sampling::Rng,
    at: &mut [u32],
) -> Option<usize> {
    #[cfg(target_arch = "x86_64")]
    {
        let fits = (2..=4).contains(&K)
            && q <= at.len()
            && pool.len() > q
            && pool.len() <= u32::MAX as usize;
        if fits && std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU has AVX2, checked just above, and the sizes
            // are those nearest_avx2 asks for.
            return Some(unsafe { nearest_avx2::<K>(pool, p, q, rng, at) });
        }
    }
    let _ = (pool, p, q, rng, at);
    None
}

/// Position `(r32 * m) >> 32` of a 32-bit half `r32` in a pool of `m`:
/// `sampling::candidates`'s multiply-shift, always below `m`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn position(r32: u64, m: u64) -> usize {
    ((r32 * m) >> 32) as usize
}

/// [`nearest_on_vectors`] on AVX2.
///
/// # Safety
/// The CPU has AVX2; `2 <= K <= 4`, `q < pool.len() <= u32::MAX` and
/// `q <= at.len()`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn nearest_avx2<const K: usize>(
    pool: &[[f64; K]],
    p: &[f64; K],
    q: usize,
    rng: &mut Rng,
    at: &mut [u32],
) -> usize {
    use rand::RngCore;
    use std::arch::x86_64::*;
    let m = pool.len() as u64;
    let lo = |r: u64| position(r & 0xFFFF_FFFF, m);
    let hi = |r: u64| position(r >> 32, m);
    // Lanes hold candidates (4g, 4g + 2, 4g + 1, 4g + 3) of group g: the
    // order the unpacks below leave them in. `order` counts candidates in
    // doubles (exact up to 2^53), `at` keeps their positions.
    let px = _mm256_set1_pd(p[0]);
    let py = _mm256_set1_pd(p[1]);
    let pz = _mm256_set1_pd(p[2 % K]);
    let pw = _mm256_set1_pd(p[3 % K]);
    let mut best = _mm256_set1_pd(f64::INFINITY);
    let mut best_order = _mm256_setzero_pd();
    let mut order = _mm256_setr_pd(0.0, 2.0, 1.0, 3.0);
    let four = _mm256_set1_pd(4.0);
    let pairs = q / 2;
    let base = pool.as_ptr();
    for g in 0..pairs / 2 {
        let (r0, r1) = (rng.next_u64(), rng.next_u64());
        let (c0, c1, c2, c3) = (lo(r0), hi(r0), lo(r1), hi(r1));
        // SAFETY: 4g + 3 < q <= at.len(); every position is below
        // m = pool.len() (`position`), so each pointer is to an [f64; K]
        // of the pool (K >= 2), read as two doubles from its start and,
        // for K = 4, two from its third.
        let (a, b, c, d) = unsafe {
            *at.get_unchecked_mut(4 * g) = c0 as u32;
            *at.get_unchecked_mut(4 * g + 1) = c1 as u32;
            *at.get_unchecked_mut(4 * g + 2) = c2 as u32;
            *at.get_unchecked_mut(4 * g + 3) = c3 as u32;
            (base.add(c0), base.add(c1), base.add(c2), base.add(c3))
        };
        // SAFETY: as above.
        let (xy01, xy23) = unsafe {
            (
                _mm256_loadu2_m128d(b.cast(), a.cast()),
                _mm256_loadu2_m128d(d.cast(), c.cast()),
            )
        };
        let x = _mm256_unpacklo_pd(xy01, xy23); // x0 x2 x1 x3
        let y = _mm256_unpackhi_pd(xy01, xy23);
        let dx = _mm256_sub_pd(x, px);
        let dy = _mm256_sub_pd(y, py);
        // sq_dist's sum, column by column: (0 + dx * dx) + dy * dy + ...,
        // the first addition exact.
        let mut sq = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
        if K == 3 {
            // SAFETY: as above; element 2 of an [f64; 3].
            let z = unsafe {
                let z = |p: *const [f64; K]| *p.cast::<f64>().add(2);
                _mm256_setr_pd(z(a), z(c), z(b), z(d))
            };
            let dz = _mm256_sub_pd(z, pz);
            sq = _mm256_add_pd(sq, _mm256_mul_pd(dz, dz));
        } else if K == 4 {
            // SAFETY: as above; elements 2 and 3 of an [f64; 4].
            let (zw01, zw23) = unsafe {
                let zw = |p: *const [f64; K]| p.cast::<f64>().add(2);
                (
                    _mm256_loadu2_m128d(zw(b), zw(a)),
                    _mm256_loadu2_m128d(zw(d), zw(c)),
                )
            };
            let dz = _mm256_sub_pd(_mm256_unpacklo_pd(zw01, zw23), pz);
            let dw = _mm256_sub_pd(_mm256_unpackhi_pd(zw01, zw23), pw);
            sq = _mm256_add_pd(sq, _mm256_mul_pd(dz, dz));
            sq = _mm256_add_pd(sq, _mm256_mul_pd(dw, dw));
        }
        let nearer = _mm256_cmp_pd::<_CMP_LT_OQ>(sq, best);
        best = _mm256_blendv_pd(best, sq, nearer);
        best_order = _mm256_blendv_pd(best_order, order, nearer);
        order = _mm256_add_pd(order, four);
    }
    let mut sq = [0.0; 4];
    let mut ord = [0.0; 4];
    // SAFETY: each array holds four doubles.
    unsafe {
        _mm256_storeu_pd(sq.as_mut_ptr(), best);
        _mm256_storeu_pd(ord.as_mut_ptr(), best_order);
    }
    // The lanes' winners by distance, then by candidate order.
    let mut win = 0;
    for l in 1..4 {
        if sq[l] < sq[win] || (sq[l] == sq[win] && ord[l] < ord[win]) {
            win = l;
        }
    }
    let mut best_sq = sq[win];
    let mut best_at = if best_sq.is_finite() {
        // A candidate number, below MAX_Q: through u32, a cheaper cast.
        at[ord[win] as u32 as usize] as usize
    } else {
        0
    };
    // The candidates after the last whole group, in order.
    let mut offer = |pos: usize| {
        let d = crate::geometry::sq_dist(&pool[pos], p);
        if d < best_sq {
            (best_sq, best_at) = (d, pos);
        }
    };
    if pairs % 2 == 1 {
        let r = rng.next_u64();
        offer(lo(r));
        offer(hi(r));
    }
    if q % 2 == 1 {
        offer(lo(rng.next_u64()));
    }
    best_at
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::sq_dist;
    use crate::sampling::{below, rng};
    use rand::RngCore;

    /// The one-by-one scan over `sampling::candidates`'s paired draws: the
    /// first candidate at the smallest distance.
    fn one_by_one<const K: usize>(
        pool: &[[f64; K]],
        p: &[f64; K],
        q: usize,
        r: &mut crate::sampling::Rng,
    ) -> usize {
        let m = pool.len() as u64;
        let mut order = Vec::new();
        for _ in 0..q / 2 {
            let x = r.next_u64();
            order.push((((x & 0xFFFF_FFFF) * m) >> 32) as usize);
            order.push((((x >> 32) * m) >> 32) as usize);
        }
        if q % 2 == 1 {
            let x = r.next_u64();
            order.push((((x & 0xFFFF_FFFF) * m) >> 32) as usize);
        }
        let (mut best, mut best_sq) = (0, f64::INFINITY);
        for pos in order {
            let d = sq_dist(&pool[pos], p);
            if d < best_sq {
                (best, best_sq) = (pos, d);
            }
        }
        best
    }

    /// Points on a coarse lattice, repeated: many exact ties between
    /// distinct positions, for every count of candidates around the lanes.
    fn check<const K: usize>() {
        let mut r = rng(K as u64);
        let pool: Vec<[f64; K]> = (0..300)
            .map(|_| std::array::from_fn(|_| below(&mut r, 5) as f64 * 0.5))
            .collect();
        let mut at = vec![0; MAX_Q];
        for q in (1..=13).chain([99, 100, 101, 250]) {
            for seed in 0..200 {
                let p: [f64; K] = std::array::from_fn(|_| below(&mut r, 5) as f64 * 0.5);
                let (mut a, mut b) = (rng(seed), rng(seed));
                let Some(got) = nearest_on_vectors(&pool, &p, q, &mut a, &mut at) else {
                    return; // no AVX2 here: the callers scan one by one
                };
                assert_eq!(
                    got,
                    one_by_one(&pool, &p, q, &mut b),
                    "K {K}, q {q}, seed {seed}"
                );
                assert_eq!(a.next_u64(), b.next_u64(), "the stream after the draw");
            }
        }
    }

    #[test]
    fn four_lanes_keep_the_first_nearest_candidate_and_the_stream() {
        check::<2>();
        check::<3>();
        check::<4>();
    }
}
