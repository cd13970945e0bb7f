//! dyngen: closed-form rigid-body dynamics of serial arms, generated at compile time.
//!
//! This crate has two parts. The runtime part (always built, no Symbolica) holds the
//! numeric robot [`model`], the numeric reference algorithms in [`numeric`] and the
//! small [`Dynamics`] trait that generated code implements. The build-time part
//! (feature `symbolic`) is the engine behind `dyngen_macros::dynamics!`; a user's
//! binary never links it.
#![warn(missing_docs)]

#[cfg(feature = "parser")]
pub mod cache;
pub mod dynamics;
pub mod linalg;
pub mod model;
pub mod numeric;
#[cfg(feature = "symbolic")]
pub mod symbolic;
#[cfg(feature = "parser")]
pub mod syntax;

pub use dynamics::Dynamics;
pub use linalg::NotPositiveDefinite;
pub use model::{compose, Convention, JointKind, Link, Model, Transform};
pub use nalgebra;
