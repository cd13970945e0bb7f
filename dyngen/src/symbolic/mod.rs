//! The build-time engine: from a [`spec::RobotSpec`] to closed-form M, C, g, the
//! dynamic coefficients and a straight-line program for every generated function, with
//! Symbolica. Only the build tools (`dyngen-macros`, a host dependency, and the
//! command-line tool) enable this; generated code never needs it.
//!
//! The data flow, one module a step:
//! 1. the description is parsed and validated into a [`spec::RobotSpec`]
//!    ([`crate::syntax`], before this module); [`derive()`] (`pipeline`) runs the rest;
//! 2. `setup`: the polynomial `ring` (s_i, c_i, q_i, q̇_i, q̈_i, sign q̇_i, then the
//!    model's parameters) and every joint's values in it, constant angles made exact;
//! 3. `kinematics`: the moving frames (ω_i, v_i, p_ci), general (URDF) joints placed by
//!    `placement`;
//! 4. `expansion`, stage 1: T and U, M = ∂²T/∂q̇², g = ∂U/∂q and friction by
//!    `lagrange`, in the parameters, every product reduced modulo s_i² + c_i² − 1;
//! 5. `regroup`: the dynamic coefficients a_k, in which every entry is linear;
//!    `expansion`, stage 2: M, g, U in the a_k, C by Christoffel symbols, c = C q̇, τ, T;
//! 6. `newton_euler`: customised Newton–Euler programs in the a_k (τ, c, g, c + g, M
//!    by composite rigid bodies, C, forward dynamics, the regressor, the derivatives);
//! 7. `optimize`: programs of the expanded closed forms; `programs` chooses one
//!    program for each function (the smaller, where both forms are built);
//! 8. `verify`: every program and closed form against [`crate::numeric`] on the same
//!    robot: nothing unchecked is emitted;
//! 9. [`emit`], which the macro and the command-line tool call on the [`Derivation`]:
//!    straight-line Rust; [`readable`] and [`text`] write the formulas for people.
//!
//! The result is plain data ([`Derivation`], no Symbolica types). `budget` bounds the
//! steps, `timing` reports their times (`DYNGEN_TIMING`); all Symbolica work runs inside
//! [`session::with_symbolica`].

mod budget;
mod derivation;
pub mod emit;
mod expansion;
mod kinematics;
mod lagrange;
mod newton_euler;
mod optimize;
mod pipeline;
mod placement;
mod programs;
pub mod readable;
mod regroup;
mod ring;
pub mod session;
mod setup;
#[cfg(test)]
mod test_arms;
pub mod text;
mod timing;
mod verify;
pub use crate::syntax::spec;
pub use budget::Budget;
pub use derivation::{Derivation, DeriveError, PolyData, Term};
pub(crate) use derivation::{DerivativePrograms, InverseDynamics, Programs};
pub use pipeline::derive;
pub use setup::TailVar;
