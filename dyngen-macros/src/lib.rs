//! `dynamics!`: closed-form rigid-body dynamics of a serial arm, derived at compile
//! time from its description: a Denavit–Hartenberg table (standard or modified,
//! Craig's, convention) with its links' inertial data, or a URDF file
//! (`urdf: "arm.urdf"`, relative to the crate's root).
//!
//! Parse and validate with `dyngen::syntax` (the same code the command-line tool runs
//! on a description file) → expand (`expand`: derive with `dyngen::symbolic` or read
//! the derivation cache, then emit). The input language is described in
//! `docs/input-language.md`, the generated items in `docs/generated-code.md`.

mod expand;

use proc_macro::TokenStream;

/// Generates, for `robot Name`, a parameter struct `NameParams` (one `f64` per
/// symbolic value; for a URDF robot its `Default` holds the file's values) and a unit
/// struct `Name` with
///
/// - `coefficients(&params)`: the dynamic coefficients a, once per parameter set;
/// - generic over the scalar: `mass_matrix`, `coriolis_matrix`, `coriolis_vector`,
///   `gravity`, `nonlinear_effects`, `inverse_dynamics`, `friction`, `kinetic_energy`,
///   `potential_energy`, `regressor` (τ = Y a) and `forward_dynamics`;
/// - `model(&params)`: the same arm as a `dyngen::Model`, for `dyngen::numeric`;
/// - constants: `N`, `K`, the coefficients' names and definitions, the parameters'
///   names, every entry of M, C, c and g as text and LaTeX, operation counts and
///   `CPU_DISPATCHED`;
/// - `impl dyngen::Dynamics<N, K>`;
/// - with `derivatives: true`, `inverse_dynamics_derivatives`,
///   `inverse_dynamics_with_derivatives`, `gravity_derivative`,
///   `forward_dynamics_factored`, `forward_dynamics_derivatives` and
///   `impl dyngen::Derivatives<N, K>`.
///
/// ```ignore
/// dyngen_macros::dynamics! {
///     /// A planar 2R arm in a vertical plane.
///     pub robot Planar2R {
///         gravity: [0, -g0, 0],
///         joints: [
///             revolute { theta: q1, d: 0, a: l1, alpha: 0 },
///             revolute { theta: q2, d: 0, a: l2, alpha: 0 },
///         ],
///         links: [
///             { mass: m1, com: [d1 - l1, 0, 0], inertia: diag(Ixx1, Iyy1, Izz1) },
///             { mass: m2, com: [d2 - l2, 0, 0], inertia: diag(Ixx2, Iyy2, Izz2) },
///         ],
///     }
/// }
/// dyngen_macros::dynamics! {
///     /// The Franka Panda from its URDF file.
///     pub robot Panda { urdf: "urdf/panda.urdf", last_joint: panda_joint7 }
/// }
/// ```
#[proc_macro]
pub fn dynamics(input: TokenStream) -> TokenStream {
    let out = dyngen::syntax::parse::parse_tokens(input.into()).and_then(|robot| {
        // A `urdf:` path is relative to the crate being built.
        let dir = std::env::var_os("CARGO_MANIFEST_DIR").unwrap_or_default();
        dyngen::syntax::validate_in(&robot, std::path::Path::new(&dir))
            .and_then(|v| expand::expand(&robot, &v))
    });
    match out {
        Ok(ts) => ts.into(),
        Err(e) => e.to_compile_error().into(),
    }
}
