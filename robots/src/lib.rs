//! Ready models built with `dyngen_macros::dynamics!`, symbolic (all but `CurvedWrist`'s
//! and the URDF arms' geometry), with numeric parameter sets documented with their
//! source; the URDF arms (`urdf_arms`) take theirs from their files.
//!
//! Your own arm is one macro call away; this one (a pendulum: a point mass m at
//! length l, under gravity g along −y₀) is derived when the doctest compiles:
//!
//! ```
//! dyngen_macros::dynamics! {
//!     /// A pendulum swinging in the x–y plane.
//!     pub robot Pendulum {
//!         gravity: [0, -g, 0],
//!         joints: [revolute { theta: q1, d: 0, a: l, alpha: 0 }],
//!         links: [{ mass: m, com: [0, 0, 0], inertia: diag(0, 0, 0) }],
//!     }
//! }
//! let p = PendulumParams { l: 2.0, m: 3.0, g: 9.81 };
//! let a = Pendulum::coefficients(&p);
//! let q = dyngen::nalgebra::SVector::<f64, 1>::new(0.5);
//! // M = m l², g(q) = m g l cos q
//! assert!((Pendulum::mass_matrix(&q, &a)[(0, 0)] - 12.0).abs() < 1e-12);
//! assert!((Pendulum::gravity(&q, &a)[0] - 3.0 * 9.81 * 2.0 * 0.5f64.cos()).abs() < 1e-12);
//! ```
//!
//! A prismatic joint, also derived in its own doctest (so `cargo test` runs two
//! derivations in parallel rustdoc processes, serialised by dyngen's lock):
//!
//! ```
//! dyngen_macros::dynamics! {
//!     robot Slider {
//!         gravity: [0, 0, -9.81],
//!         joints: [prismatic { theta: 0, d: q1, a: 0, alpha: 0 }],
//!         links: [{ mass: 2, com: [0, 0, 0], inertia: diag(0, 0, 0) }],
//!     }
//! }
//! let a = Slider::coefficients(&SliderParams {});
//! let q = dyngen::nalgebra::SVector::<f64, 1>::new(0.3);
//! assert!((Slider::gravity(&q, &a)[0] - 2.0 * 9.81).abs() < 1e-12);
//! ```
// The generated code needs no `unsafe` (its run-time AVX2 and FMA copies go through
// `dyngen::cpu::dispatch`), so crates that forbid it can use the macro.
#![forbid(unsafe_code)]

pub mod anthropomorphic;
pub mod curved_wrist;
pub mod cylindrical;
pub mod panda;
pub mod planar2r;
pub mod puma560;
pub mod scara;
pub mod stanford;
pub mod ur5;
pub mod urdf_arms;

pub use anthropomorphic::{Anthropomorphic3R, Anthropomorphic3RParams};
pub use curved_wrist::{CurvedWrist, CurvedWristParams};
pub use cylindrical::{Cylindrical, CylindricalParams};
pub use panda::{Panda, PandaParams};
pub use planar2r::{Planar2R, Planar2RParams};
pub use puma560::{Puma560, Puma560Params};
pub use scara::{Scara, ScaraParams};
pub use stanford::{Stanford, StanfordParams};
pub use ur5::{Ur5, Ur5Params};
pub use urdf_arms::{PandaUrdf, PandaUrdfParams, Ur5Urdf, Ur5UrdfParams, Z1Params, Z1};
