//! A serial kinematic chain from DH rows, with base and tool transforms and
//! joint limits, and its batched forward kinematics.

use super::dh::{check_limits, Convention, DhRow, Joint};
use super::kinematics::Kinematics;
use super::pose::Pose;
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
        self.walk_with(q, |i, pose| out[i] = *pose);
    }

    /// The walk of [`Chain::walk`], calling `frame(i, pose)` for frames
    /// `0..=dof` in order; returns the last frame.
    #[inline(always)]
    fn walk_with(&self, q: &[f64], mut frame: impl FnMut(usize, &Pose)) -> Pose {
        let mut pose = self.base;
        frame(0, &pose);
        let standard = self.convention == Convention::Standard;
        for (i, row) in self.rows.iter().enumerate() {
            let (ca, sa) = self.twist[i];
            let (ct, st, d) = match row.joint {
                Joint::Revolute => {
                    let (st, ct) = sin_cos(q[i] + row.theta_offset);
                    (ct, st, row.d)
                }
                Joint::Prismatic => (row.theta_offset.cos(), row.theta_offset.sin(), q[i] + row.d),
            };
            if !standard {
                // T @ Rx(alpha) Tx(a).
                pose.rotate_x(ca, sa);
                if row.a != 0.0 {
                    pose.advance(pose.x, row.a);
                }
            }
            // T @ Rz(theta) Tz(d); a fixed zero offset is skipped, as before.
            pose.rotate_z(ct, st);
            if row.joint == Joint::Prismatic || d != 0.0 {
                pose.advance(pose.z, d);
            }
            if standard {
                // T @ Tx(a) Rx(alpha).
                if row.a != 0.0 {
                    pose.advance(pose.x, row.a);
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
        let mut pose = self.walk_with(q, |_, _| {});
        self.apply_tool(&mut pose);
        pose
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
}
