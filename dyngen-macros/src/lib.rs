//! `dynamics!`: closed-form rigid-body dynamics of a serial arm, derived at compile
//! time from its Denavit–Hartenberg table.
//!
//! Parse and validate with `dyngen::syntax` (the same code a command-line tool uses on
//! text) → expand (`expand`, which derives with `dyngen::symbolic`). See the README for
//! the input language.

mod expand;

use proc_macro::TokenStream;

/// Generates a model type with `coefficients`, `mass_matrix`, `coriolis_matrix`,
/// `coriolis_vector`, `gravity`, `inverse_dynamics` and `model`, plus a parameter
/// struct `<Name>Params`.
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
