//! Code emission: a [`Derivation`] → straight-line Rust, the last step of the pipeline.
//!
//! [`emit()`] writes, for a model `R` with parameter struct `RParams`:
//! - `params`: `struct RParams` (one `f64` per symbolic value) with `from_values`;
//! - `constants`: N, K, the coefficients' definitions, every entry's formula as text
//!   and LaTeX (`formulas`), the operation tables (`operations`);
//! - `coefficients`: `coefficients(p)`, the physical parameters → a;
//! - `functions`: M, C, c = C q̇, g, the nonlinear effects, τ, friction, the energies,
//!   the regressor Y and the forward dynamics (with the LDLᵀ solve of `solve`), each
//!   generic over the scalar and CPU-dispatched (`dispatch`); their bodies are
//!   optimised programs lowered by `program`, or `body`'s monomial-CSE bodies;
//! - `numeric_model`: `model(p)`, the same robot for `dyngen::numeric`;
//! - `derivatives`: with `derivatives: true`, ∂τ/∂(q, q̇), ∂g/∂q and ∂q̈/∂(q, q̇, τ),
//!   and `impl dyngen::Derivatives<N, K>`;
//! - `trait_impl`: `impl dyngen::Dynamics<N, K>`.

mod body;
mod coefficients;
mod constants;
mod derivatives;
mod dispatch;
mod formulas;
mod functions;
mod numeric_model;
mod operations;
mod params;
mod program;
mod solve;
mod trait_impl;

#[cfg(test)]
mod test_eval;
#[cfg(test)]
mod tests;

use super::{timing, Derivation};
use proc_macro2::{Ident, TokenStream};
use quote::quote;

/// Names and visibility of the generated items.
pub struct Names {
    /// The model type (a unit struct).
    pub model: Ident,
    /// The parameter struct.
    pub params: Ident,
    /// Visibility of both.
    pub vis: TokenStream,
    /// Attributes (doc comments) for the model type.
    pub attrs: TokenStream,
}

/// All generated items of one model.
pub fn emit(d: &Derivation, names: &Names) -> TokenStream {
    let _timed = timing::begin(timing::Phase::Emission);
    let Names {
        model,
        params,
        vis,
        attrs,
    } = names;
    let bodies = functions::bodies(d, model);
    timing::lap("regressor and energies");
    let formulas = formulas::Formulas::render(d);
    timing::lap("formulas (text and LaTeX)");
    let coefficients = coefficients::Coefficients::new(d);
    let functions::Functions {
        dynamics,
        more,
        dispatched,
    } = functions::items(d, model, &bodies, &formulas);
    let params_items = params::items(d, names);
    let constants = constants::items(d, &coefficients, &formulas, &dispatched);
    let coefficients_fn = coefficients.function(d, model, params);
    let model_fn = numeric_model::function(d, params);
    let trait_impl = trait_impl::items(d, names);
    let derivatives_impl = derivatives::trait_impl(d, names);
    let allow = quote!(#[allow(unused_variables, unused_parens, unused_mut, unused_assignments, non_snake_case, clippy::all, clippy::pedantic)]);
    quote! {
        #params_items

        #attrs
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        #vis struct #model;

        #allow
        impl #model {
            #constants
            #coefficients_fn
            #dynamics
            #model_fn
        }

        #allow
        impl #model {
            #more
        }

        #trait_impl
        #derivatives_impl
    }
}
