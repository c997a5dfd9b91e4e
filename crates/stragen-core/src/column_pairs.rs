//! A node's move two columns at a time, in SSE2 registers: x86_64's
//! baseline, so no detection and no other path on that CPU. Each lane
//! takes the scalar move's operations in the scalar order (no fused
//! multiply-add), so the values are the same bits
//! ([`crate::geometry::move_linear`], [`crate::geometry::ColumnSpace::move_toward`]).
//! A GNG fit moves some 200 000 nodes, and the compiler left these moves
//! one column at a time (docs/design.md, "Maps in 1 to 4 dimensions").

#[cfg(target_arch = "x86_64")]
use std::arch::x86_64::{
    __m128d, _mm_add_pd, _mm_and_pd, _mm_cmpge_pd, _mm_cmplt_pd, _mm_cvtsd_f64, _mm_loadu_pd,
    _mm_movemask_pd, _mm_mul_pd, _mm_set1_pd, _mm_set_pd, _mm_storeu_pd, _mm_sub_pd,
    _mm_unpackhi_pd,
};

/// `w += rate (x - w)` over `D` columns, two at a time.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn move_linear<const D: usize>(w: &mut [f64; D], x: &[f64; D], rate: f64) {
    let mut j = 0;
    while j + 2 <= D {
        // SAFETY: SSE2 is in every x86_64 CPU; j + 2 <= D, so both loads
        // and the store stay within the two arrays of D values, and
        // unaligned access is allowed.
        unsafe {
            let wv = _mm_loadu_pd(w.as_ptr().add(j));
            let xv = _mm_loadu_pd(x.as_ptr().add(j));
            let step = _mm_mul_pd(_mm_set1_pd(rate), _mm_sub_pd(xv, wv));
            _mm_storeu_pd(w.as_mut_ptr().add(j), _mm_add_pd(wv, step));
        }
        j += 2;
    }
    if j < D {
        w[j] += rate * (x[j] - w[j]);
    }
}

/// The scalar loop where there is no SSE2.
#[cfg(not(target_arch = "x86_64"))]
#[inline(always)]
pub(crate) fn move_linear<const D: usize>(w: &mut [f64; D], x: &[f64; D], rate: f64) {
    for (w, &xv) in w.iter_mut().zip(x) {
        *w += rate * (xv - *w);
    }
}

/// Two periodic columns, each `[lo, hi)` of circumference `period` (and
/// `half` of it): `value` moved a fraction `rate` of the shorter arc to
/// `target`, in the common case only (each difference one turn off at
/// most, each move within its range): `None` otherwise, for the column by
/// column path. The lanes of [`crate::geometry::ColumnSpace`]'s common
/// case.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(crate) fn toward_on_two_circles(
    value: [f64; 2],
    target: [f64; 2],
    rate: f64,
    [period, half, lo, hi]: [[f64; 2]; 4],
) -> Option<[f64; 2]> {
    // SAFETY: SSE2 is in every x86_64 CPU; nothing here reads memory.
    unsafe {
        let pair = |a: [f64; 2]| _mm_set_pd(a[1], a[0]);
        let (v, t) = (pair(value), pair(target));
        let (p, h, l, u) = (pair(period), pair(half), pair(lo), pair(hi));
        let minus_h = pair([-half[0], -half[1]]);
        let one = _mm_set1_pd(1.0);
        let d = _mm_sub_pd(t, v);
        // 1.0 where d >= half, less 1.0 where d < -half: the scalar's
        // turns.
        let turns = _mm_sub_pd(
            _mm_and_pd(_mm_cmpge_pd(d, h), one),
            _mm_and_pd(_mm_cmplt_pd(d, minus_h), one),
        );
        let once = _mm_sub_pd(d, _mm_mul_pd(p, turns));
        let m = _mm_add_pd(v, _mm_mul_pd(_mm_set1_pd(rate), once));
        let within = |a: __m128d, from: __m128d, to: __m128d| {
            _mm_and_pd(_mm_cmpge_pd(a, from), _mm_cmplt_pd(a, to))
        };
        let common = _mm_and_pd(within(once, minus_h, h), within(m, l, u));
        let high = _mm_cvtsd_f64(_mm_unpackhi_pd(m, m));
        (_mm_movemask_pd(common) == 0b11).then(|| [_mm_cvtsd_f64(m), high])
    }
}
