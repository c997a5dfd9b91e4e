//! Robots: kinematic chains from Denavit-Hartenberg rows or URDF files,
//! batched forward kinematics, and collision of the links (capsules)
//! against a scene of primitive shapes. See `docs/robots.md`.
//!
//! - [`kinematics`]: what every kinematic model offers ([`Kinematics`]:
//!   joint limits, a walk over the frames, batched FK);
//! - [`dh`]: one table row ([`DhRow`]), the joint type and the convention;
//! - [`pose`]: a rigid pose and the exact per-row update the chain applies;
//!   `pose4` holds four at once for the chain's AVX2 `fk`;
//! - [`chain`]: the validated DH chain ([`Chain`]) and its batched kinematics;
//! - [`urdf`]: a URDF description read with `urdf-rs` and validated
//!   ([`UrdfModel`]);
//! - [`tree`]: a URDF robot's kinematics between a base and a tip link
//!   ([`TreeChain`]);
//! - [`jacobian`]: the effector's geometric Jacobian of either chain
//!   ([`jacobian::JointAxes`]);
//! - [`ik`]: the effector-position IK of a DH chain (the motion planner's),
//!   and [`pose_ik`]: the effector-pose IK of either chain, with restarts;
//! - [`shape`]: obstacle primitives ([`Shape`]) and their segment queries,
//!   with [`ball`] and [`aabb`] holding the closed-form tests;
//! - [`scene`]: the shapes and a padding distance ([`Scene`]);
//! - [`links`]: the arm's link geometry ([`LinkGeometry`]), capsules between
//!   consecutive frame origins;
//! - [`collision`]: the batched queries (does `q` collide, how far is it).
//! - [`mesh`]: collision mesh files (OBJ, STL) read into parts;
//! - [`solid`]: a posed convex parry shape ([`Solid`]);
//! - [`scene_solid`]: scene obstacles made of solids (rotated box,
//!   cylinder, plane, mesh);
//! - [`body`]: a URDF robot's collision body ([`RobotBody`]): self and
//!   scene collision;
//! - [`disabled`]: the link pairs self-collision skips, found by sampling;
//! - [`srdf`]: those pairs read from and written to SRDF.

pub mod aabb;
pub mod ball;
pub mod body;
pub mod chain;
pub mod collision;
pub mod dh;
pub mod disabled;
pub mod ik;
pub mod jacobian;
pub mod kinematics;
pub mod links;
pub mod mesh;
pub mod pose;
#[cfg(target_arch = "x86_64")]
mod pose4;
pub mod pose_ik;
pub mod scene;
pub mod scene_solid;
pub mod shape;
pub mod solid;
pub mod srdf;
pub mod tree;
pub mod urdf;

mod batch;

pub use body::RobotBody;
pub use chain::Chain;
pub use collision::{clearance, collides, nearest_obstacle};
pub use dh::{Convention, DhRow, Joint};
pub use disabled::{compute_disabled_pairs, DisableOptions, DisabledPair};
pub use kinematics::Kinematics;
pub use links::{LinkGeometry, DEFAULT_LINK_RADIUS};
pub use pose::Pose;
pub use scene::Scene;
pub use scene_solid::{SceneSolid, SolidKind};
pub use shape::Shape;
pub use solid::Solid;
pub use srdf::{read_srdf, write_srdf};
pub use tree::{TreeChain, TreeOptions};
pub use urdf::{
    MeshRef, Mimic, UrdfCollision, UrdfGeometry, UrdfJoint, UrdfJointKind, UrdfLink, UrdfModel,
};
