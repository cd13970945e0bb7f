//! The derivative functions of a model with `derivatives: true`: ∂τ/∂q and ∂τ/∂q̇
//! (with τ, or without), ∂g/∂q, the forward dynamics' q̈ with M's factors and with
//! ∂q̈/∂(q, q̇, τ), and their `impl dyngen::Derivatives<N, K>`.

use super::super::optimize::Program;
use super::super::{Derivation, DerivativePrograms, PolyData, Term};
use super::body::{matrix, var_ident, vector, Body};
use super::dispatch::{worth_dispatching, Dispatcher, Item};
use super::program::program_body;
use super::solve::{
    forward_inputs, ldlt_factor, ldlt_inverse, ldlt_substitute, mass_pattern, Pattern,
};
use super::Names;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;
use std::collections::BTreeSet;

/// The doc of `inverse_dynamics_with_derivatives`.
const WITH_DERIVATIVES_DOC: &str = "(τ, ∂τ/∂q, ∂τ/∂q̇) at (q, q̇, q̈) in one program: the \
     derivatives share the Newton–Euler recursion's work with τ.";
/// The doc of `inverse_dynamics_derivatives`.
const INVERSE_DERIVATIVES_DOC: &str = "(∂τ/∂q, ∂τ/∂q̇) at (q, q̇, q̈), entry (i, j) = \
     ∂τ_i/∂x_j (∂τ/∂q̈ is M(q)); friction's ∂/∂q̇ is F_v on the diagonal.";
/// The doc of `gravity_derivative`.
const GRAVITY_DERIVATIVE_DOC: &str = "∂g/∂q, the Hessian of the potential energy \
     (symmetric): the static torque's stiffness, for gravity compensation and static \
     calibration.";
/// The doc of `forward_dynamics_factored`.
const FACTORED_DOC: &str = "q̈ as `forward_dynamics` computes it, with M's LDLᵀ \
     factorisation (`dyngen::Ldlt`: `solve`, `solve_matrix`, `inverse`) for further solves \
     against the same M; an error when M is not positive definite for these numbers.";
/// The doc of `forward_dynamics_derivatives`.
const FORWARD_DERIVATIVES_DOC: &str = "q̈ = M⁻¹ (τ − C q̇ − g − friction) with ∂q̈/∂q = \
     −M⁻¹ ∂τ/∂q, ∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇ (at that q̈) and ∂q̈/∂τ = M⁻¹, M factored once (an \
     unrolled LDLᵀ); an error when M is not positive definite for these numbers.";

/// The derivative functions, where the derivation has their programs, one row of a
/// table per function, in emission order.
///
/// One body holds the derivative program, `inverse_dynamics_with_derivatives`: the
/// others call that public (dispatched) function, which LLVM does not inline, so the
/// program, most of a large model's build time, is compiled twice (baseline and AVX2
/// copy) instead of once more for every caller. The τ it computes besides costs a few
/// per cent of its time.
pub(super) fn items(d: &Derivation, model: &Ident, functions: &mut Dispatcher) -> TokenStream {
    let Some(pr) = &d.programs.derivatives else {
        return TokenStream::new();
    };
    let (n, k) = (d.joint_count(), d.coefficient_count());
    let vn = quote!(::dyngen::nalgebra::SVector<T, #n>);
    let vk = quote!(::dyngen::nalgebra::SVector<T, #k>);
    let mnn = quote!(::dyngen::nalgebra::SMatrix<T, #n, #n>);
    let pair = quote!((#mnn, #mnn));
    let triple = quote!((#vn, #mnn, #mnn));
    let factored =
        quote!(::core::result::Result<(#vn, ::dyngen::Ldlt<T, #n>), ::dyngen::NotPositiveDefinite>);
    let fwd = quote!(::core::result::Result<::dyngen::ForwardDerivatives<T, #n>, ::dyngen::NotPositiveDefinite>);
    let (q, qd, qdd, tau, a) = (
        ("q", &vn),
        ("qd", &vn),
        ("qdd", &vn),
        ("tau", &vn),
        ("a", &vk),
    );
    let inverse = inverse_body(d, &pr.inverse);
    let factored_fn = factored_body(d, model);
    let forward = forward_body(d, model);
    let derivatives = quote! {
        let (_, dq, dqd) = #model::inverse_dynamics_with_derivatives(q, qd, qdd, a);
        (dq, dqd)
    };
    let gravity = gravity_body(d, pr);
    // `forward_dynamics_derivatives` computes with its own body and the results of
    // `forward_dynamics_factored` and `inverse_dynamics_with_derivatives`: the three
    // have a copy or none, so its results come from one instruction set (what an
    // x86-64-v3 build computes, or what the baseline does), not a mixture. The two
    // programs decide: they hold most of the work, and where they are small a copy's
    // call costs more than it saves, even where the third's own products alone would
    // be worth one.
    let group = worth_dispatching(&inverse) || worth_dispatching(&factored_fn);
    // What `forward_dynamics_factored` calls without a forward program of its own: the
    // group has a copy where those functions have one.
    let factored_calls: &[&str] = if d.programs.forward.is_none() {
        &["inverse_dynamics", "mass_matrix"]
    } else {
        &[]
    };
    #[rustfmt::skip]
    let emitted = functions.emit(&[
        Item::new("inverse_dynamics_with_derivatives", WITH_DERIVATIVES_DOC, &[q, qd, qdd, a], &triple, &inverse)
            .calls(factored_calls).group(group),
        // Its results are that function's: it has a copy where that one has.
        Item::new("inverse_dynamics_derivatives", INVERSE_DERIVATIVES_DOC, &[q, qd, qdd, a], &pair, &derivatives)
            .calls(&["inverse_dynamics_with_derivatives"]),
        Item::new("gravity_derivative", GRAVITY_DERIVATIVE_DOC, &[q, a], &mnn, &gravity),
        Item::new("forward_dynamics_factored", FACTORED_DOC, &[q, qd, tau, a], &factored, &factored_fn)
            .calls(factored_calls).group(group),
        Item::new("forward_dynamics_derivatives", FORWARD_DERIVATIVES_DOC, &[q, qd, tau, a], &fwd, &forward)
            .calls(&["forward_dynamics_factored", "inverse_dynamics_with_derivatives"]).group(group),
    ]);
    emitted
}

/// The outputs of the inverse program (∂τ/∂q, ∂τ/∂q̇, τ, without friction) as the
/// triple (τ, ∂τ/∂q, ∂τ/∂q̇), friction added: F_v on ∂τ/∂q̇'s diagonal, F to τ.
fn inverse_body(d: &Derivation, prog: &Program) -> TokenStream {
    let n = d.joint_count();
    program_body(d, prog, &["q", "qd", "qdd", "a"], |o, used| {
        let dq = matrix(n, &o[..n * n]);
        let mut dqd: Vec<TokenStream> = o[n * n..2 * n * n].to_vec();
        for (i, f) in d.friction.iter().enumerate() {
            if let Some(df) = friction_rate(d, f, i, used) {
                let e = &dqd[i * n + i];
                dqd[i * n + i] = quote!(#e + #df);
            }
        }
        let dqd = matrix(n, &dqd);
        let tau: Vec<TokenStream> = (0..n)
            .map(|i| {
                let t = &o[2 * n * n + i];
                match friction_value(d, i, used) {
                    Some(f) => quote!(#t + #f),
                    None => quote!(#t),
                }
            })
            .collect();
        let tau = vector(&tau);
        quote!((#tau, #dq, #dqd))
    })
}

/// F_i (friction of joint i) as an expression, `None` where none is modelled.
fn friction_value(d: &Derivation, i: usize, used: &mut BTreeSet<usize>) -> Option<TokenStream> {
    let f = &d.friction[i];
    if f.terms.is_empty() {
        return None;
    }
    let vi = var_ident(d);
    // Friction entries are single terms F·q̇_i, F·sign q̇_i: no intermediates.
    let mut fb = Body::new(&vi);
    let e = fb.linear(f, d.a_start());
    used.extend(fb.used.iter().copied());
    Some(e)
}

/// ∂F_i/∂q̇_i = F_v (sign q̇'s derivative taken as 0), `None` where it vanishes.
fn friction_rate(
    d: &Derivation,
    f: &PolyData,
    i: usize,
    used: &mut BTreeSet<usize>,
) -> Option<TokenStream> {
    let rate = d_dvar(f, 3 * d.joint_count() + i);
    if rate.terms.is_empty() {
        return None;
    }
    let vi = var_ident(d);
    let mut fb = Body::new(&vi);
    let e = fb.linear(&rate, d.a_start());
    used.extend(fb.used.iter().copied());
    Some(e)
}

/// ∂p/∂x_v of a polynomial, term by term.
pub(super) fn d_dvar(p: &PolyData, v: usize) -> PolyData {
    let terms = p
        .terms
        .iter()
        .filter_map(|t| {
            let at = t.vars.iter().position(|(x, _)| *x == v)?;
            let e = t.vars[at].1;
            let mut vars = t.vars.clone();
            if e == 1 {
                vars.remove(at);
            } else {
                vars[at].1 = e - 1;
            }
            let coeff = t
                .coeff
                .checked_mul(super::super::spec::Ratio::int(e as i128))?;
            Some(Term { coeff, vars })
        })
        .collect();
    PolyData { terms }
}

/// ∂g/∂q from its program.
fn gravity_body(d: &Derivation, pr: &DerivativePrograms) -> TokenStream {
    let n = d.joint_count();
    program_body(d, &pr.gravity, &["q", "a"], |o, _| matrix(n, o))
}

/// `forward_dynamics_factored`: q̈ by the unrolled LDLᵀ of M against τ − (C q̇ + g +
/// friction), M and C q̇ + g from `forward_dynamics`'s one program where there is one,
/// with the factors as a `dyngen::Ldlt`.
fn factored_body(d: &Derivation, model: &Ident) -> TokenStream {
    let n = d.joint_count();
    let pattern = mass_pattern(d);
    // L (zero on and above the diagonal and where M's zeros make it so) and the
    // reciprocal pivots.
    let l: Vec<TokenStream> = (0..n * n)
        .map(|e| {
            let (i, j) = (e / n, e % n);
            if i > j && pattern.l(i, j) {
                let v = quote::format_ident!("ldlt_l{}_{}", i, j);
                quote!(#v)
            } else {
                quote!(T::zero())
            }
        })
        .collect();
    let inv: Vec<TokenStream> = (0..n)
        .map(|j| {
            let v = quote::format_ident!("ldlt_inv{}", j);
            quote!(#v)
        })
        .collect();
    let (l, inv) = (matrix(n, &l), vector(&inv));
    forward_inputs(d, model, |m, rhs| {
        let factor = ldlt_factor(&pattern, m);
        let (subst, xs) = ldlt_substitute(&pattern, rhs);
        let qdd = vector(&xs);
        quote! {
            #factor
            #subst
            Ok((#qdd, ::dyngen::Ldlt::from_factors(#l, #inv)))
        }
    })
}

/// q̈ and M's factors from `forward_dynamics_factored`, then ∂τ/∂(q, q̇) at that q̈, and
/// M⁻¹ from the factors (unrolled, N³/3 multiply–adds), ∂q̈/∂x = −M⁻¹ ∂τ/∂x (N³ each).
/// Both are calls of the public (dispatched) functions: each has its own AVX2 and FMA
/// copy, and in an unoptimised build, where every intermediate has a stack slot, the
/// first one's frame is gone before the large one of the second is pushed.
fn forward_body(d: &Derivation, model: &Ident) -> TokenStream {
    let (n, pattern) = (d.joint_count(), mass_pattern(d));
    let mut back = TokenStream::new();
    for i in 0..n {
        for j in (0..i).filter(|&j| pattern.l(i, j)) {
            let v = quote::format_ident!("ldlt_l{}_{}", i, j);
            let (li, lj) = (Literal::usize_unsuffixed(i), Literal::usize_unsuffixed(j));
            back.extend(quote!(let #v = factors[(#li, #lj)];));
        }
    }
    for j in 0..n {
        let v = quote::format_ident!("ldlt_inv{}", j);
        let lj = Literal::usize_unsuffixed(j);
        back.extend(quote!(let #v = pivots[#lj];));
    }
    let (inverse, minv) = ldlt_inverse(&pattern);
    let (dqdd_dq, dqdd_dqd) = (
        minus_product(&pattern, n, "dq"),
        minus_product(&pattern, n, "dqd"),
    );
    quote! {
        let (qdd, m) = #model::forward_dynamics_factored(q, qd, tau, a)?;
        let (_, dq, dqd) = #model::inverse_dynamics_with_derivatives(q, qd, &qdd, a);
        let (factors, pivots) = (m.factor(), m.inv_pivots());
        #back
        #inverse
        Ok(::dyngen::ForwardDerivatives {
            qdd,
            dqdd_dq: #dqdd_dq,
            dqdd_dqd: #dqdd_dqd,
            dqdd_dtau: #minv,
        })
    }
}

/// −M⁻¹ X for the matrix named `x`, unrolled from [`ldlt_inverse`]'s `minv{i}_{j}`
/// (i ≤ j; M⁻¹ is symmetric): entry (i, j) = −Σ_k (M⁻¹)_ik X_kj over the (M⁻¹)_ik that
/// can be nonzero, N³ fused multiply–adds at most in straight-line code, where
/// nalgebra's generic product loops.
fn minus_product(p: &Pattern, n: usize, x: &str) -> TokenStream {
    let x = quote::format_ident!("{}", x);
    let minv = |i: usize, k: usize| quote::format_ident!("minv{}_{}", i.min(k), i.max(k));
    let entries: Vec<TokenStream> = (0..n * n)
        .map(|e| {
            let (i, j) = (e / n, e % n);
            let at = |k: usize| {
                let (k, j) = (Literal::usize_unsuffixed(k), Literal::usize_unsuffixed(j));
                quote!(#x[(#k, #j)])
            };
            // The terms where (M⁻¹)_ik can be nonzero (every diagonal one can).
            let ks: Vec<usize> = (0..n).filter(|&k| p.inv(i, k)).collect();
            let (m0, x0) = (minv(i, ks[0]), at(ks[0]));
            ks[1..].iter().fold(quote!(-(#m0 * #x0)), |acc, &k| {
                let (mk, xk) = (minv(i, k), at(k));
                quote!(cpu.neg_mul_add(#mk, #xk, #acc))
            })
        })
        .collect();
    matrix(n, &entries)
}

/// `impl dyngen::Derivatives<N, K>`, where the model has the derivative functions.
pub(super) fn trait_impl(d: &Derivation, names: &Names) -> TokenStream {
    if d.programs.derivatives.is_none() {
        return TokenStream::new();
    }
    let (n, k) = (d.joint_count(), d.coefficient_count());
    let model = &names.model;
    let vn = quote!(::dyngen::nalgebra::SVector<f64, #n>);
    let vk = quote!(::dyngen::nalgebra::SVector<f64, #k>);
    let mnn = quote!(::dyngen::nalgebra::SMatrix<f64, #n, #n>);
    quote! {
        impl ::dyngen::Derivatives<#n, #k> for #model {
            fn inverse_dynamics_derivatives(q: &#vn, qd: &#vn, qdd: &#vn, a: &#vk) -> (#mnn, #mnn) { #model::inverse_dynamics_derivatives(q, qd, qdd, a) }
            fn inverse_dynamics_with_derivatives(q: &#vn, qd: &#vn, qdd: &#vn, a: &#vk) -> (#vn, #mnn, #mnn) { #model::inverse_dynamics_with_derivatives(q, qd, qdd, a) }
            fn gravity_derivative(q: &#vn, a: &#vk) -> #mnn { #model::gravity_derivative(q, a) }
            fn forward_dynamics_derivatives(q: &#vn, qd: &#vn, tau: &#vn, a: &#vk) -> ::core::result::Result<::dyngen::ForwardDerivatives<f64, #n>, ::dyngen::NotPositiveDefinite> { #model::forward_dynamics_derivatives(q, qd, tau, a) }
        }
    }
}
