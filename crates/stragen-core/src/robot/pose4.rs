//! Four poses at once in structure-of-arrays form (one AVX register per
//! pose element), with the chain's per-row updates of [`Pose`] on them:
//! batched `fk` of a DH chain poses four configurations a step.
//!
//! Each update is the scalar one lane by lane, in the same operation order
//! (products, then sums; no fused multiply-add, as the scalar code has
//! none), so every lane holds the bits of the scalar pose. Only code that
//! has checked for AVX2 at run time may call these methods; see
//! `docs/design.md`, "Robots".

use super::pose::Pose;
use std::arch::x86_64::{
    __m256d, _mm256_add_pd, _mm256_loadu_pd, _mm256_mul_pd, _mm256_permute2f128_pd, _mm256_set1_pd,
    _mm256_setr_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm256_unpackhi_pd, _mm256_unpacklo_pd,
};

/// Four poses: `x[r]` holds row `r` of the first rotation column of each,
/// and so on for `y`, `z` and the origin `p`.
#[derive(Clone, Copy)]
pub(crate) struct Pose4 {
    x: [__m256d; 3],
    y: [__m256d; 3],
    z: [__m256d; 3],
    p: [__m256d; 3],
}

// SAFETY (every `unsafe` block below): the intrinsics need AVX, which the
// callers have detected (AVX2 implies it); memory is only touched through
// slices whose length is checked.

/// Four lanes from an array.
#[inline(always)]
pub(crate) fn lanes(v: [f64; 4]) -> __m256d {
    unsafe { _mm256_loadu_pd(v.as_ptr()) }
}

#[inline(always)]
fn splat(v: f64) -> __m256d {
    unsafe { _mm256_set1_pd(v) }
}

/// `a * b + c * d`, products first, as the scalar `a * b + c * d`.
#[inline(always)]
fn mul_add_mul(a: __m256d, b: __m256d, c: __m256d, d: __m256d) -> __m256d {
    unsafe { _mm256_add_pd(_mm256_mul_pd(a, b), _mm256_mul_pd(c, d)) }
}

/// `a * b - c * d`, as the scalar `a * b - c * d`.
#[inline(always)]
fn mul_sub_mul(a: __m256d, b: __m256d, c: __m256d, d: __m256d) -> __m256d {
    unsafe { _mm256_sub_pd(_mm256_mul_pd(a, b), _mm256_mul_pd(c, d)) }
}

/// `a + b * c`, as the scalar `a + b * c`.
#[inline(always)]
fn add_mul(a: __m256d, b: __m256d, c: __m256d) -> __m256d {
    unsafe { _mm256_add_pd(a, _mm256_mul_pd(b, c)) }
}

impl Pose4 {
    /// Four copies of `pose`.
    #[inline(always)]
    pub(crate) fn splat(pose: &Pose) -> Self {
        let col = |v: &nalgebra::Vector3<f64>| [splat(v[0]), splat(v[1]), splat(v[2])];
        Pose4 {
            x: col(&pose.x),
            y: col(&pose.y),
            z: col(&pose.z),
            p: col(&pose.p),
        }
    }

    /// [`Pose::rotate_z`] with one angle a lane.
    #[inline(always)]
    pub(crate) fn rotate_z(&mut self, c: __m256d, s: __m256d) {
        for r in 0..3 {
            let u = mul_add_mul(self.x[r], c, self.y[r], s);
            let v = mul_sub_mul(self.y[r], c, self.x[r], s);
            self.x[r] = u;
            self.y[r] = v;
        }
    }

    /// [`Pose::rotate_x`] by one angle for every lane, skipped for a zero
    /// twist as there.
    #[inline(always)]
    pub(crate) fn rotate_x(&mut self, c: f64, s: f64) {
        if s == 0.0 && c == 1.0 {
            return;
        }
        let (c, s) = (splat(c), splat(s));
        for r in 0..3 {
            let u = mul_add_mul(self.y[r], c, self.z[r], s);
            let w = mul_sub_mul(self.z[r], c, self.y[r], s);
            self.y[r] = u;
            self.z[r] = w;
        }
    }

    /// [`Pose::advance`] along x by one length for every lane.
    #[inline(always)]
    pub(crate) fn advance_x(&mut self, a: f64) {
        let a = splat(a);
        for r in 0..3 {
            self.p[r] = add_mul(self.p[r], self.x[r], a);
        }
    }

    /// [`Pose::advance`] along z by one length a lane.
    #[inline(always)]
    pub(crate) fn advance_z(&mut self, d: __m256d) {
        for r in 0..3 {
            self.p[r] = add_mul(self.p[r], self.z[r], d);
        }
    }

    /// [`Pose::then`]: `self @ tool` for every lane.
    #[inline(always)]
    pub(crate) fn then(&mut self, tool: &Pose) {
        let cols = [tool.x, tool.y, tool.z, tool.p];
        // ((x * t0) + (y * t1)) + (z * t2), the scalar's order.
        let col = |j: usize, r: usize| {
            let t = cols[j];
            let xy = mul_add_mul(self.x[r], splat(t[0]), self.y[r], splat(t[1]));
            add_mul(xy, self.z[r], splat(t[2]))
        };
        let mut new = *self;
        for r in 0..3 {
            new.x[r] = col(0, r);
            new.y[r] = col(1, r);
            new.z[r] = col(2, r);
            new.p[r] = unsafe { _mm256_add_pd(self.p[r], col(3, r)) };
        }
        *self = new;
    }

    /// [`Pose::write_row_major`] for each lane: `out` holds four poses of
    /// 16 values, lane 0 first. Each matrix row is one 4x4 transpose away
    /// from the columns' registers.
    #[inline(always)]
    pub(crate) fn write_row_major(&self, out: &mut [f64]) {
        let out = &mut out[..64];
        for r in 0..3 {
            unsafe {
                let ab_even = _mm256_unpacklo_pd(self.x[r], self.y[r]); // x0 y0 x2 y2
                let ab_odd = _mm256_unpackhi_pd(self.x[r], self.y[r]); // x1 y1 x3 y3
                let cd_even = _mm256_unpacklo_pd(self.z[r], self.p[r]);
                let cd_odd = _mm256_unpackhi_pd(self.z[r], self.p[r]);
                let rows = [
                    _mm256_permute2f128_pd::<0x20>(ab_even, cd_even),
                    _mm256_permute2f128_pd::<0x20>(ab_odd, cd_odd),
                    _mm256_permute2f128_pd::<0x31>(ab_even, cd_even),
                    _mm256_permute2f128_pd::<0x31>(ab_odd, cd_odd),
                ];
                for (k, row) in rows.into_iter().enumerate() {
                    _mm256_storeu_pd(out[16 * k + 4 * r..][..4].as_mut_ptr(), row);
                }
            }
        }
        let last = unsafe { _mm256_setr_pd(0.0, 0.0, 0.0, 1.0) };
        for k in 0..4 {
            unsafe { _mm256_storeu_pd(out[16 * k + 12..][..4].as_mut_ptr(), last) };
        }
    }
}
