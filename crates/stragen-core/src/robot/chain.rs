//! A serial kinematic chain from DH rows, with base and tool transforms and
//! joint limits, and its batched forward kinematics.

use super::dh::{check_limits, Convention, DhRow, Joint};
use super::kinematics::Kinematics;
use super::pose::Pose;
#[cfg(target_arch = "x86_64")]
use super::pose4::{lanes, Pose4};
use crate::error::{Result, StragenError};
use nalgebra::Matrix4;

/// A validated serial chain. Frame 0 is the base; frame `i` is
/// `base @ A_1 @ ... @ A_i`; the effector is frame `dof` times the tool.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    rows: Vec<DhRow>,
    convention: Convention,
    base: Pose,
    tool: Pose,
    tool_is_identity: bool,
    qlim: Vec<(f64, f64)>,
    /// `cos`, `sin` of each row's twist, computed once.
    twist: Vec<(f64, f64)>,
}

impl Chain {
    /// A chain from its rows, base to tip.
    ///
    /// `base` is the pose of frame 0 in the world, `tool` the effector in the
    /// last frame (identity when `None`); `qlim` overrides every row's limits
    /// (one `(low, high)` per joint; a row without limits gets
    /// [`DhRow::default_limits`]).
    ///
    /// # Errors
    /// [`StragenError::EmptyData`] without rows; [`StragenError::InvalidParameter`]
    /// for a non-finite row value, limits with `low >= high` or NaN, or a base
    /// or tool that is not a rigid transform; [`StragenError::NonFinite`] for a
    /// non-finite base or tool; [`StragenError::Shape`] for `qlim` of the wrong
    /// length.
    pub fn new(
        rows: Vec<DhRow>,
        convention: Convention,
        base: Option<Matrix4<f64>>,
        tool: Option<Matrix4<f64>>,
        qlim: Option<Vec<(f64, f64)>>,
    ) -> Result<Self> {
        if rows.is_empty() {
            return Err(StragenError::EmptyData(
                "a robot needs at least one DH row".into(),
            ));
        }
        for (i, row) in rows.iter().enumerate() {
            row.validate(i)?;
        }
        let qlim = match qlim {
            Some(q) => {
                if q.len() != rows.len() {
                    return Err(StragenError::Shape {
                        what: "qlim".into(),
                        got: format!("({}, 2)", q.len()),
                        expected: format!("({}, 2), one (low, high) per joint", rows.len()),
                    });
                }
                for (i, &lim) in q.iter().enumerate() {
                    check_limits(&format!("qlim[{i}]"), lim)?;
                }
                q
            }
            None => rows
                .iter()
                .map(|r| r.qlim.unwrap_or(DhRow::default_limits(r.joint)))
                .collect(),
        };
        let pose = |what: &str, m: Option<Matrix4<f64>>| match m {
            Some(m) => Pose::from_matrix(what, &m),
            None => Ok(Pose::identity()),
        };
        let base = pose("base", base)?;
        let tool = pose("tool", tool)?;
        let twist = rows
            .iter()
            .map(|r| (r.alpha.cos(), r.alpha.sin()))
            .collect();
        Ok(Chain {
            tool_is_identity: tool == Pose::identity(),
            rows,
            convention,
            base,
            tool,
            qlim,
            twist,
        })
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.rows.len()
    }

    /// The rows, base to tip.
    pub fn rows(&self) -> &[DhRow] {
        &self.rows
    }

    /// The convention the rows are read in.
    pub fn convention(&self) -> Convention {
        self.convention
    }

    /// Joint limits, one `(low, high)` per joint.
    pub fn qlim(&self) -> &[(f64, f64)] {
        &self.qlim
    }

    /// The base pose (frame 0 in the world).
    pub fn base(&self) -> &Pose {
        &self.base
    }

    /// The tool pose (effector in the last frame).
    pub fn tool(&self) -> &Pose {
        &self.tool
    }

    /// Checks row-major configurations `q` (`dof` values per row, all
    /// finite); returns the number of rows. `what` names the input.
    ///
    /// # Errors
    /// [`StragenError::Shape`] when the length is not a multiple of `dof`;
    /// [`StragenError::NonFinite`] naming the first bad row and joint.
    pub fn check_q(&self, what: &str, q: &[f64]) -> Result<usize> {
        Kinematics::check_q(self, what, q)
    }

    /// Checks that every configuration lies within the joint limits
    /// (inclusive at both ends).
    ///
    /// # Errors
    /// As [`Chain::check_q`], and [`StragenError::InvalidParameter`] naming the
    /// first row and joint outside its limits.
    pub fn check_within_limits(&self, what: &str, q: &[f64]) -> Result<()> {
        Kinematics::check_within_limits(self, what, q)
    }

    /// Poses of frames `0..=dof` for one configuration, written into
    /// `out` (`dof + 1` poses); the tool is not applied.
    pub fn walk(&self, q: &[f64], out: &mut [Pose]) {
        self.walk_with(
            self.base,
            |i, row| joint_trig(row, q[i]),
            |i, pose| out[i] = *pose,
        );
    }

    /// The walk of [`Chain::walk`] from `pose` (the base), one
    /// configuration ([`Pose`]) or four ([`Pose4`]) at once: `joint(i, row)`
    /// gives `(cos theta, sin theta, d)` of row `i`, and `frame(i, pose)` is
    /// called for frames `0..=dof` in order; returns the last frame. One
    /// walk for both keeps the lanes' updates those of the scalar pose.
    #[inline(always)]
    fn walk_with<P: Walk>(
        &self,
        mut pose: P,
        joint: impl Fn(usize, &DhRow) -> (P::Lanes, P::Lanes, P::Lanes),
        mut frame: impl FnMut(usize, &P),
    ) -> P {
        frame(0, &pose);
        let standard = self.convention == Convention::Standard;
        for (i, row) in self.rows.iter().enumerate() {
            let (ca, sa) = self.twist[i];
            let (ct, st, d) = joint(i, row);
            if !standard {
                // T @ Rx(alpha) Tx(a).
                pose.rotate_x(ca, sa);
                if row.a != 0.0 {
                    pose.advance_x(row.a);
                }
            }
            // T @ Rz(theta) Tz(d); a fixed zero offset is skipped, as before
            // (a revolute joint's `d` is `row.d`).
            pose.rotate_z(ct, st);
            if row.joint == Joint::Prismatic || row.d != 0.0 {
                pose.advance_z(d);
            }
            if standard {
                // T @ Tx(a) Rx(alpha).
                if row.a != 0.0 {
                    pose.advance_x(row.a);
                }
                pose.rotate_x(ca, sa);
            }
            frame(i + 1, &pose);
        }
        pose
    }

    /// `pose @ tool`: the effector pose of the last frame.
    pub fn apply_tool(&self, pose: &mut Pose) {
        if !self.tool_is_identity {
            pose.then(&self.tool);
        }
    }

    /// Effector pose of one configuration (no checks: `q` has `dof` values).
    pub fn effector(&self, q: &[f64], scratch: &mut [Pose]) -> Pose {
        self.walk(q, scratch);
        let mut pose = scratch[self.dof()];
        self.apply_tool(&mut pose);
        pose
    }

    /// [`Chain::effector`] without storing the frames (batched `fk`: a
    /// PUMA pose was 7 pose copies).
    pub fn effector_only(&self, q: &[f64]) -> Pose {
        let mut pose = self.walk_with(self.base, |i, row| joint_trig(row, q[i]), |_, _| {});
        self.apply_tool(&mut pose);
        pose
    }

    /// [`Chain::effector_only`] of four configurations (`q` holds `4 * dof`
    /// values, `dof <= LANE_ROWS`), written row-major into `out` (64
    /// values): the same bits, with one AVX register per pose element for
    /// the four. The trigonometry stays [`sin_cos`], once a lane.
    ///
    /// # Safety
    /// The CPU has AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn effectors4_avx2(&self, q: &[f64], out: &mut [f64]) {
        let dof = self.dof();
        // Every row's trigonometry before the pose updates: the calls back
        // to back overlap (a tenth off `fk`, against calling each row's
        // four within its update).
        let mut trig = [[[0.0; 4]; 3]; LANE_ROWS];
        for ((i, row), t) in self.rows.iter().enumerate().zip(&mut trig) {
            for k in 0..4 {
                (t[0][k], t[1][k], t[2][k]) = joint_trig(row, q[k * dof + i]);
            }
        }
        let joint = |i: usize, _: &DhRow| {
            let [c, s, d] = trig[i];
            (lanes(c), lanes(s), lanes(d))
        };
        let mut pose = self.walk_with(Pose4::splat(&self.base), joint, |_, _| {});
        if !self.tool_is_identity {
            pose.then(&self.tool);
        }
        pose.write_row_major(out);
    }

    /// Poses of every frame for every configuration of the row-major `q`:
    /// `(N, dof + 1, 4, 4)` row-major, in parallel (the result does not depend
    /// on the number of threads). The tool is not applied.
    ///
    /// # Errors
    /// As [`Chain::check_q`].
    pub fn frames(&self, q: &[f64]) -> Result<Vec<f64>> {
        Kinematics::frames(self, q)
    }

    /// Effector poses `base @ A_1 @ ... @ A_n @ tool` for every configuration:
    /// `(N, 4, 4)` row-major, in parallel.
    ///
    /// # Errors
    /// As [`Chain::check_q`].
    pub fn fk(&self, q: &[f64]) -> Result<Vec<f64>> {
        Kinematics::fk(self, q)
    }
}

/// Most rows the AVX2 `fk` poses (every arm shipped has 6 or 7): their
/// trigonometry fits on the stack. Longer chains take the plain path.
#[cfg(target_arch = "x86_64")]
const LANE_ROWS: usize = 8;

/// `(cos theta, sin theta, d)` of `row` at joint value `v`.
#[inline(always)]
fn joint_trig(row: &DhRow, v: f64) -> (f64, f64, f64) {
    match row.joint {
        Joint::Revolute => {
            let (st, ct) = sin_cos(v + row.theta_offset);
            (ct, st, row.d)
        }
        Joint::Prismatic => (row.theta_offset.cos(), row.theta_offset.sin(), v + row.d),
    }
}

/// The updates a walk applies to its pose: one configuration's [`Pose`],
/// or four configurations' [`Pose4`] at once; `Lanes` is a joint value
/// (one `f64`, or one a lane).
trait Walk {
    type Lanes: Copy;
    fn rotate_z(&mut self, c: Self::Lanes, s: Self::Lanes);
    fn rotate_x(&mut self, c: f64, s: f64);
    fn advance_x(&mut self, a: f64);
    fn advance_z(&mut self, d: Self::Lanes);
}

impl Walk for Pose {
    type Lanes = f64;
    #[inline(always)]
    fn rotate_z(&mut self, c: f64, s: f64) {
        Pose::rotate_z(self, c, s);
    }
    #[inline(always)]
    fn rotate_x(&mut self, c: f64, s: f64) {
        Pose::rotate_x(self, c, s);
    }
    #[inline(always)]
    fn advance_x(&mut self, a: f64) {
        self.advance(self.x, a);
    }
    #[inline(always)]
    fn advance_z(&mut self, d: f64) {
        self.advance(self.z, d);
    }
}

#[cfg(target_arch = "x86_64")]
impl Walk for Pose4 {
    type Lanes = std::arch::x86_64::__m256d;
    #[inline(always)]
    fn rotate_z(&mut self, c: Self::Lanes, s: Self::Lanes) {
        Pose4::rotate_z(self, c, s);
    }
    #[inline(always)]
    fn rotate_x(&mut self, c: f64, s: f64) {
        Pose4::rotate_x(self, c, s);
    }
    #[inline(always)]
    fn advance_x(&mut self, a: f64) {
        Pose4::advance_x(self, a);
    }
    #[inline(always)]
    fn advance_z(&mut self, d: Self::Lanes) {
        Pose4::advance_z(self, d);
    }
}

/// `(x.sin(), x.cos())`: with glibc in one call of its `sincos`, which
/// computes both with the same code as `sin` and `cos`, so with the same
/// bits (tested); elsewhere two calls. The trigonometry is most of a pose's
/// cost.
#[inline(always)]
fn sin_cos(x: f64) -> (f64, f64) {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        extern "C" {
            fn sincos(x: f64, sin: *mut f64, cos: *mut f64);
        }
        let (mut s, mut c) = (0.0, 0.0);
        // SAFETY: sincos writes one f64 through each valid pointer.
        unsafe { sincos(x, &mut s, &mut c) };
        (s, c)
    }
    #[cfg(not(all(target_os = "linux", target_env = "gnu")))]
    {
        (x.sin(), x.cos())
    }
}

/// Frames `0..=dof`; the effector is the last frame times the tool.
impl Kinematics for Chain {
    fn dof(&self) -> usize {
        self.rows.len()
    }

    fn qlim(&self) -> &[(f64, f64)] {
        &self.qlim
    }

    fn joint(&self, i: usize) -> Joint {
        self.rows[i].joint
    }

    fn n_frames(&self) -> usize {
        self.rows.len() + 1
    }

    fn walk(&self, q: &[f64], out: &mut [Pose]) {
        Chain::walk(self, q, out);
    }

    fn tip(&self, frames: &[Pose]) -> Pose {
        let mut pose = frames[self.rows.len()];
        self.apply_tool(&mut pose);
        pose
    }

    fn effector_only(&self, q: &[f64], _scratch: &mut [Pose]) -> Pose {
        Chain::effector_only(self, q)
    }

    /// A full block through the AVX2 lanes where the CPU has them (the
    /// wheel runs anywhere: detected at run time), else one by one.
    fn effectors(&self, q: &[f64], _scratch: &mut [Pose], out: &mut [f64]) {
        #[cfg(target_arch = "x86_64")]
        if q.len() == 4 * self.dof()
            && self.dof() <= LANE_ROWS
            && std::arch::is_x86_feature_detected!("avx2")
        {
            // SAFETY: AVX2 was detected just above.
            return unsafe { self.effectors4_avx2(q, out) };
        }
        for (row, o) in q.chunks_exact(self.dof()).zip(out.chunks_exact_mut(16)) {
            self.effector_only(row).write_row_major(o);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    #[test]
    fn sin_cos_gives_the_bits_of_sin_and_cos() {
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(9);
        for i in 0..200_000 {
            // Joint angles, and the far range where argument reduction works.
            let x: f64 = match i % 4 {
                0 => r.random_range(-7.0..7.0),
                1 => r.random_range(-1e-8..1e-8),
                2 => r.random_range(-1e6..1e6),
                _ => r.random_range(-1e300..1e300),
            };
            let (s, c) = sin_cos(x);
            assert_eq!(
                (s.to_bits(), c.to_bits()),
                (x.sin().to_bits(), x.cos().to_bits()),
                "{x}"
            );
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
    }

    /// `fk` (which stores no frame) gives the bits of the last frame of
    /// `frames` times the tool, in both conventions, prismatic joints and a
    /// base and tool included.
    #[test]
    fn effector_equals_the_last_frame_with_the_tool() {
        use nalgebra::{Matrix4, Rotation3, Vector3};
        let rows = vec![
            DhRow::revolute(0.1, 0.5, 0.3, 0.2),
            DhRow::prismatic(0.2, -0.7, 0.1, 0.4),
            DhRow::revolute(0.4, 0.0, -0.2, -0.3),
            DhRow::revolute(0.0, std::f64::consts::FRAC_PI_2, 0.0, 0.0),
        ];
        let base = Rotation3::from_euler_angles(0.3, -0.2, 0.9).to_homogeneous()
            * Matrix4::new_translation(&Vector3::new(0.5, -0.1, 0.2));
        let tool = Matrix4::new_translation(&Vector3::new(0.02, 0.03, 0.15));
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(10);
        let q: Vec<f64> = (0..4 * 50).map(|_| r.random_range(-3.0..3.0)).collect();
        for convention in [Convention::Standard, Convention::Modified] {
            let chain = Chain::new(rows.clone(), convention, Some(base), Some(tool), None).unwrap();
            let fk = chain.fk(&q).unwrap();
            let mut poses = vec![Pose::identity(); 5];
            for (k, (pose, row)) in fk.chunks_exact(16).zip(q.chunks_exact(4)).enumerate() {
                chain.walk(row, &mut poses);
                let mut last = poses[4];
                chain.apply_tool(&mut last);
                assert_eq!(chain.effector(row, &mut poses), chain.effector_only(row));
                let mut want = [0.0; 16];
                last.write_row_major(&mut want);
                assert_eq!(pose, want, "{convention:?}, configuration {k}");
            }
        }
    }

    /// A random chain of `dof` rows: revolute and prismatic joints, zero
    /// and non-zero lengths, zero twists (skipped rotations) and others, a
    /// random base and a tool that is random or the identity.
    fn random_chain(r: &mut impl Rng, dof: usize, convention: Convention, tool: bool) -> Chain {
        use nalgebra::{Rotation3, Translation3};
        let mut pick = |zero_one_in: u32| {
            if r.random_range(0..zero_one_in) == 0 {
                0.0
            } else {
                r.random_range(-1.5..1.5)
            }
        };
        let rows = (0..dof)
            .map(|i| {
                let (a, alpha, d, offset) = (pick(3), pick(3), pick(3), pick(2));
                if i % 3 == 1 {
                    DhRow::prismatic(a, alpha, d, offset)
                } else {
                    DhRow::revolute(a, alpha, d, offset)
                }
            })
            .collect();
        let mut pose = || {
            let angles = [pick(4), pick(4), pick(4)];
            Rotation3::from_euler_angles(angles[0], angles[1], angles[2]).to_homogeneous()
                * Translation3::new(pick(4), pick(4), pick(4)).to_homogeneous()
        };
        let base = pose();
        let tool = if tool { Some(pose()) } else { None };
        Chain::new(rows, convention, Some(base), tool, None).unwrap()
    }

    /// The plain path: one configuration at a time, row-major.
    fn plain_fk(chain: &Chain, q: &[f64]) -> Vec<u64> {
        let mut out = vec![0.0; q.len() / chain.dof() * 16];
        for (row, o) in q.chunks_exact(chain.dof()).zip(out.chunks_exact_mut(16)) {
            chain.effector_only(row).write_row_major(o);
        }
        out.iter().map(|v| v.to_bits()).collect()
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|v| v.to_bits()).collect()
    }

    /// The AVX2 lanes give the plain path's bits, lane by lane, for random
    /// chains and configurations in both conventions.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_lanes_give_the_bits_of_the_plain_path() {
        if !std::arch::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: only the plain path runs");
            return;
        }
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(11);
        for case in 0..400 {
            let dof = 1 + case % LANE_ROWS;
            let convention = [Convention::Standard, Convention::Modified][case / 2 % 2];
            let chain = random_chain(&mut r, dof, convention, case % 4 != 0);
            let q: Vec<f64> = (0..4 * dof).map(|_| r.random_range(-7.0..7.0)).collect();
            let mut out = vec![0.0; 64];
            // SAFETY: AVX2 was detected above.
            unsafe { chain.effectors4_avx2(&q, &mut out) };
            assert_eq!(
                bits(&out),
                plain_fk(&chain, &q),
                "case {case}: {chain:?}, q {q:?}"
            );
        }
    }

    /// Batched `fk` gives the plain path's bits for any number of
    /// configurations (blocks of four and a shorter last one), chains
    /// longer than the lanes take, and any number of threads.
    #[test]
    fn fk_gives_the_bits_of_the_plain_path() {
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(12);
        let pool = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
        };
        let (one, three) = (pool(1), pool(3));
        for (case, dof) in [6, 1, 7, 9, 12].into_iter().enumerate() {
            for convention in [Convention::Standard, Convention::Modified] {
                let chain = random_chain(&mut r, dof, convention, case % 2 == 0);
                for n in [0, 1, 3, 4, 5, 2001] {
                    let q: Vec<f64> = (0..n * dof).map(|_| r.random_range(-4.0..4.0)).collect();
                    let want = plain_fk(&chain, &q);
                    for pool in [&one, &three] {
                        let fk = pool.install(|| chain.fk(&q)).unwrap();
                        assert_eq!(bits(&fk), want, "dof {dof}, {convention:?}, n {n}");
                    }
                }
            }
        }
    }

    /// `fk` checks finiteness while it poses: the error names the first
    /// non-finite value (row and joint) wherever it lies, in a full block or
    /// the short last one, at any number of threads.
    #[test]
    fn fk_names_the_first_non_finite_value() {
        let mut r = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(13);
        let chain = random_chain(&mut r, 6, Convention::Standard, true);
        let pool = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
        };
        for (row, col) in [(0, 0), (517, 4), (1002, 5)] {
            let mut q: Vec<f64> = (0..1003 * 6).map(|_| r.random_range(-3.0..3.0)).collect();
            q[row * 6 + col] = f64::NAN;
            q[1001 * 6 + 2] = f64::INFINITY; // later: not the one named
            let want = StragenError::NonFinite {
                what: "q".into(),
                row: row.min(1001),
                col: if row < 1001 { col } else { 2 },
            };
            for threads in [1, 3] {
                assert_eq!(pool(threads).install(|| chain.fk(&q)), Err(want.clone()));
            }
        }
    }
}
