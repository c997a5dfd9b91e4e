//! stragen-core: growing self-organizing networks (GNG, GWR, STRAGEN) that
//! learn a robot's state space, and trajectory planning over what they learned.
//!
//! Pure Rust, no Python. The Python package `stragen` wraps this crate through
//! the `stragen-py` binding crate.

pub mod error;
pub mod index;
pub mod plan;

pub use error::{Result, StragenError};
