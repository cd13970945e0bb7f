//! dyngen: closed-form rigid-body dynamics of serial arms, generated at compile time.
//!
//! This crate has two parts. The runtime part (always built, no Symbolica) holds the
//! numeric robot [`model`], the numeric reference algorithms in [`numeric`] and the
//! small [`Dynamics`] trait that generated code implements. The build-time part
//! (feature `symbolic`) is the engine behind `dyngen_macros::dynamics!`; a user's
//! binary never links it. With feature `parser`, `urdf` reads a robot's serial chain
//! out of a URDF file.
//!
//! Without the default feature `std` the runtime is `#![no_std]` (with `libm` for the
//! floating-point functions, and `alloc` for [`Model`] and [`numeric`]); so is the
//! code `dynamics!` generates.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!(
    "dyngen without its `std` feature needs the `libm` feature: nalgebra's `RealField` \
     for f64 takes sin/cos from libm when the standard library is off"
);

/// The `alloc` crate, for generated code (`model()` builds a `Vec` through
/// `::dyngen::alloc::vec!`, so a `#![no_std]` user crate needs no `extern crate alloc`).
#[cfg(any(feature = "std", feature = "alloc"))]
#[doc(hidden)]
pub extern crate alloc;

#[cfg(feature = "parser")]
pub mod cache;
pub mod cpu;
pub mod dynamics;
pub mod fma;
pub mod linalg;
pub mod model;
#[cfg(any(feature = "std", feature = "alloc"))]
pub mod numeric;
#[cfg(feature = "symbolic")]
pub mod symbolic;
#[cfg(feature = "parser")]
pub mod syntax;
#[doc(hidden)]
pub mod test_kit;
pub mod trig;
#[cfg(feature = "parser")]
pub mod urdf;

pub use dynamics::{Derivatives, Dynamics, ForwardDerivatives};
pub use linalg::{Ldlt, NotPositiveDefinite};
#[cfg(any(feature = "std", feature = "alloc"))]
pub use model::Model;
pub use model::{compose, Convention, JointKind, JointLimits, Link, Transform};
pub use nalgebra;

/// Generated code wraps the items that need allocation (`model()`) in this macro: it
/// passes them through when dyngen has `alloc` (or `std`) and drops them otherwise, so
/// the same expansion builds in a `#![no_std]` crate without an allocator.
#[cfg(any(feature = "std", feature = "alloc"))]
#[doc(hidden)]
#[macro_export]
macro_rules! __with_alloc {
    ($($item:tt)*) => { $($item)* };
}

/// Generated code wraps the items that need allocation (`model()`) in this macro: it
/// passes them through when dyngen has `alloc` (or `std`) and drops them otherwise, so
/// the same expansion builds in a `#![no_std]` crate without an allocator.
#[cfg(not(any(feature = "std", feature = "alloc")))]
#[doc(hidden)]
#[macro_export]
macro_rules! __with_alloc {
    ($($item:tt)*) => {};
}
