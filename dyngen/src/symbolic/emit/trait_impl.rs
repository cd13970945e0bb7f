//! `impl dyngen::Dynamics<N, K>` for the model type: the trait's `f64` methods call the
//! generic inherent functions, so code written against the trait works for every model.

use super::super::Derivation;
use super::Names;
use proc_macro2::TokenStream;
use quote::quote;

/// The trait impl.
pub(super) fn items(d: &Derivation, names: &Names) -> TokenStream {
    let (n, k) = (d.joint_count(), d.coefficient_count());
    let Names { model, params, .. } = names;
    let name_str = model.to_string();
    quote! {
        impl ::dyngen::Dynamics<#n, #k> for #model {
            type Params = #params;
            const NAME: &'static str = #name_str;
            const COEFFICIENT_NAMES: [&'static str; #k] = #model::COEFFICIENT_NAMES;
            const COEFFICIENT_EXPRESSIONS: [&'static str; #k] = #model::COEFFICIENT_EXPRESSIONS;
            fn coefficients(p: &#params) -> ::dyngen::nalgebra::SVector<f64, #k> { #model::coefficients(p) }
            fn mass_matrix(q: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SMatrix<f64, #n, #n> { #model::mass_matrix(q, a) }
            fn coriolis_matrix(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SMatrix<f64, #n, #n> { #model::coriolis_matrix(q, qd, a) }
            fn coriolis_vector(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::coriolis_vector(q, qd, a) }
            fn gravity(q: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::gravity(q, a) }
            fn nonlinear_effects(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::nonlinear_effects(q, qd, a) }
            fn forward_dynamics(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, tau: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::core::result::Result<::dyngen::nalgebra::SVector<f64, #n>, ::dyngen::NotPositiveDefinite> { #model::forward_dynamics(q, qd, tau, a) }
            fn inverse_dynamics(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, qdd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::inverse_dynamics(q, qd, qdd, a) }
            ::dyngen::__with_alloc! { fn model(p: &#params) -> ::dyngen::Model { #model::model(p) } }
            fn friction(qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::friction(qd, a) }
            fn kinetic_energy(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> f64 { #model::kinetic_energy(q, qd, a) }
            fn potential_energy(q: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> f64 { #model::potential_energy(q, a) }
            fn regressor(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, qdd: &::dyngen::nalgebra::SVector<f64, #n>) -> ::dyngen::nalgebra::SMatrix<f64, #n, #k> { #model::regressor(q, qd, qdd) }
        }
    }
}
