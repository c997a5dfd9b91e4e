//! What every kinematic model of an arm offers: joint variables with
//! limits, a walk that poses every frame for one configuration, and the
//! batched forward kinematics built on it.
//!
//! Two models implement [`Kinematics`]: the DH [`super::Chain`] (frames
//! `0..=dof`, the effector with the tool applied) and the URDF
//! [`super::TreeChain`] (every link below the base, the effector at the tip
//! link). Code that only needs the joint space and the frames (limits,
//! periodic joints, batched FK) is written once against the trait; see
//! `docs/robots.md`, "URDF chains".

use super::batch::{per_block, per_row};
use super::dh::Joint;
use super::pose::Pose;
use crate::error::{check_finite, Result, StragenError};
use std::sync::atomic::{AtomicBool, Ordering};

/// Checks that `q` holds whole configurations of `dof` values.
fn check_shape(what: &str, q: &[f64], dof: usize) -> Result<()> {
    if !q.len().is_multiple_of(dof) {
        return Err(StragenError::Shape {
            what: what.into(),
            got: format!("{} values", q.len()),
            expected: format!("(N, {dof}): a multiple of {dof} joint values"),
        });
    }
    Ok(())
}

/// Configurations per [`Kinematics::effectors`] call in batched `fk`: the
/// AVX2 lanes of a DH chain.
pub const FK_BLOCK: usize = 4;

/// A kinematic model of an arm: `dof` joint variables, `n_frames` poses per
/// configuration, one of which (with a fixed offset) is the effector.
pub trait Kinematics: Sync {
    /// Number of joint variables.
    fn dof(&self) -> usize;

    /// Limits `(low, high)` of each joint variable.
    fn qlim(&self) -> &[(f64, f64)];

    /// Whether joint variable `i` turns (revolute) or slides (prismatic).
    fn joint(&self, i: usize) -> Joint;

    /// Number of frames a walk poses.
    fn n_frames(&self) -> usize;

    /// Poses of every frame for one configuration (`dof` values, unchecked),
    /// written into `out` (`n_frames` poses).
    fn walk(&self, q: &[f64], out: &mut [Pose]);

    /// The effector pose of a walked configuration.
    fn tip(&self, frames: &[Pose]) -> Pose;

    /// Effector pose of one configuration (`dof` values, unchecked);
    /// `scratch` holds `n_frames` poses. A model may pose only the frames
    /// the effector depends on.
    fn effector(&self, q: &[f64], scratch: &mut [Pose]) -> Pose {
        self.walk(q, scratch);
        self.tip(scratch)
    }

    /// The same pose, `scratch` left in any state (a model may then skip
    /// storing the frames): what batched [`Kinematics::fk`] computes.
    fn effector_only(&self, q: &[f64], scratch: &mut [Pose]) -> Pose {
        self.effector(q, scratch)
    }

    /// Effector poses of up to [`FK_BLOCK`] configurations (`q` row-major,
    /// `dof` values each, unchecked), written row-major into `out` (16
    /// values each): a model may pose a full block at once (SIMD lanes).
    fn effectors(&self, q: &[f64], scratch: &mut [Pose], out: &mut [f64]) {
        for (row, o) in q.chunks_exact(self.dof()).zip(out.chunks_exact_mut(16)) {
            self.effector_only(row, scratch).write_row_major(o);
        }
    }

    /// Checks row-major configurations `q` (`dof` values per row, all
    /// finite); returns the number of rows. `what` names the input.
    ///
    /// # Errors
    /// [`StragenError::Shape`] when the length is not a multiple of `dof`;
    /// [`StragenError::NonFinite`] naming the first bad row and joint.
    fn check_q(&self, what: &str, q: &[f64]) -> Result<usize> {
        check_shape(what, q, self.dof())?;
        check_finite(what, q, self.dof())?;
        Ok(q.len() / self.dof())
    }

    /// Checks that every configuration lies within the joint limits
    /// (inclusive at both ends).
    ///
    /// # Errors
    /// As [`Kinematics::check_q`], and [`StragenError::InvalidParameter`]
    /// naming the first row and joint outside its limits.
    fn check_within_limits(&self, what: &str, q: &[f64]) -> Result<()> {
        self.check_q(what, q)?;
        let dof = self.dof();
        let qlim = self.qlim();
        for (i, v) in q.iter().enumerate() {
            let (lo, hi) = qlim[i % dof];
            if !(lo..=hi).contains(v) {
                return Err(StragenError::param(
                    &format!("{what}[{}, {}]", i / dof, i % dof),
                    v,
                    &format!("a value within joint {}'s limits [{lo}, {hi}]", i % dof + 1),
                ));
            }
        }
        Ok(())
    }

    /// Poses of every frame for every configuration of the row-major `q`:
    /// `(N, n_frames, 4, 4)` row-major, in parallel (the result does not
    /// depend on the number of threads).
    ///
    /// # Errors
    /// As [`Kinematics::check_q`].
    fn frames(&self, q: &[f64]) -> Result<Vec<f64>> {
        self.check_q("q", q)?;
        let k = self.n_frames();
        let init = || vec![Pose::identity(); k];
        Ok(per_row(
            q,
            self.dof(),
            16 * k,
            0.0,
            init,
            |poses, row, out| {
                self.walk(row, poses);
                for (pose, o) in poses.iter().zip(out.chunks_exact_mut(16)) {
                    pose.write_row_major(o);
                }
            },
        ))
    }

    /// Effector poses for every configuration: `(N, 4, 4)` row-major, in
    /// parallel.
    ///
    /// # Errors
    /// As [`Kinematics::check_q`].
    fn fk(&self, q: &[f64]) -> Result<Vec<f64>> {
        check_shape("q", q, self.dof())?;
        let k = self.n_frames();
        let init = || vec![Pose::identity(); k];
        // Finiteness is checked where each block is read anyway: a pass of
        // its own over q was a serial 3% of `fk`. Non-finite values only
        // make non-finite poses, which the error then discards.
        let finite = AtomicBool::new(true);
        let out = per_block(
            q,
            self.dof(),
            16,
            FK_BLOCK,
            0.0,
            init,
            |poses, rows, out| {
                if !rows.iter().fold(true, |ok, v| ok & v.is_finite()) {
                    finite.store(false, Ordering::Relaxed);
                }
                self.effectors(rows, poses, out)
            },
        );
        if !finite.into_inner() {
            self.check_q("q", q)?; // names the first bad row and joint
        }
        Ok(out)
    }
}
