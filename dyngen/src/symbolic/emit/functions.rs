//! The bodies of the generated dynamics functions: M(q), C(q, q̇), c = C q̇, g(q), the
//! nonlinear effects, τ, friction, the energies, the regressor Y and the forward
//! dynamics. Each comes from its optimised program (Symbolica's evaluator or the
//! Newton–Euler form, lowered by [`super::program`]); `DYNGEN_EMITTER=monomial` asks for
//! the monomial-CSE bodies of [`super::body`] instead (kept for comparison). [`items`]
//! puts each body in its function, one row of a table per function.

use super::super::{Derivation, PolyData, Term};
use super::body::{
    by_coefficient, finish, matrix, rectangular, symmetric, tlit, var_ident, vector, Body,
};
use super::dispatch::{Dispatcher, Item};
use super::formulas::Formulas;
use super::program::program_body;
use super::solve::{forward_inputs, ldlt_solve, mass_pattern};
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeSet;

/// The body of every generated function.
pub(super) struct Bodies {
    pub mass: TokenStream,
    pub gravity: TokenStream,
    pub coriolis: TokenStream,
    pub coriolis_vector: TokenStream,
    pub inverse_dynamics: TokenStream,
    pub friction: TokenStream,
    pub kinetic: TokenStream,
    pub potential: TokenStream,
    pub nonlinear_effects: TokenStream,
    pub forward: TokenStream,
    pub regressor: TokenStream,
}

/// Whether `DYNGEN_EMITTER=monomial` asks for the monomial-CSE bodies. They are not
/// built otherwise: they cost seconds for a 7-joint arm.
pub(super) fn monomial_requested() -> bool {
    std::env::var("DYNGEN_EMITTER").is_ok_and(|v| v == "monomial")
}

/// The generated dynamics functions, each `name` over any scalar `T` with its `__name`
/// body ([`Dispatcher`]), and the names of those with an AVX2 and FMA copy.
pub(super) struct Functions {
    /// In the model's first `impl` block: M, C, c, g, the nonlinear effects, τ.
    pub dynamics: TokenStream,
    /// In the second: friction, the energies, the regressor, forward dynamics.
    pub more: TokenStream,
    /// The functions with a CPU-dispatched copy, in emission order.
    pub dispatched: Vec<String>,
}

/// The doc of `nonlinear_effects`.
const NONLINEAR_EFFECTS_DOC: &str = "The nonlinear effects C(q, q̇) q̇ + g(q), without \
     friction (τ at q̈ = 0 less friction; the bias term of computed-torque control), in \
     one program.";
/// The doc of `inverse_dynamics`.
const INVERSE_DYNAMICS_DOC: &str = "τ = M(q) q̈ + C(q, q̇) q̇ + g(q).";
/// The doc of `kinetic_energy`.
const KINETIC_ENERGY_DOC: &str = "Kinetic energy T = ½ q̇ᵀ M(q) q̇.";
/// The doc of `potential_energy`.
const POTENTIAL_ENERGY_DOC: &str = "Potential energy U(q) = −Σ m_i g₀ᵀ p_ci, up to a constant.";
/// The doc of `regressor`.
const REGRESSOR_DOC: &str = "The regressor Y(q, q̇, q̈): τ = Y a, column k the multiplier of a_k.";
/// The doc of `forward_dynamics`.
const FORWARD_DYNAMICS_DOC: &str = "Forward dynamics q̈ = M⁻¹ (τ − C q̇ − g − friction) by an \
     allocation-free LDLᵀ solve; an error when M is not positive definite for these numbers.";

/// Each function's signature and documentation around its body, one row of a table per
/// function, in emission order.
pub(super) fn items(d: &Derivation, model: &Ident, b: &Bodies, formulas: &Formulas) -> Functions {
    let (n, k) = (d.joint_count(), d.coefficient_count());
    let scalar = quote!(T);
    let vn = quote!(::dyngen::nalgebra::SVector<T, #n>);
    let vk = quote!(::dyngen::nalgebra::SVector<T, #k>);
    let mnn = quote!(::dyngen::nalgebra::SMatrix<T, #n, #n>);
    let mnk = quote!(::dyngen::nalgebra::SMatrix<T, #n, #k>);
    let fwd = quote!(::core::result::Result<::dyngen::nalgebra::SVector<T, #n>, ::dyngen::NotPositiveDefinite>);
    let (q, qd, qdd, tau, a) = (
        ("q", &vn),
        ("qd", &vn),
        ("qdd", &vn),
        ("tau", &vn),
        ("a", &vk),
    );
    let (mass_doc, coriolis_doc) = (formulas.mass_doc(n), formulas.coriolis_matrix_doc(n));
    let (vector_doc, gravity_doc) = (formulas.coriolis_vector_doc(), formulas.gravity_doc());
    // Without a program of its own, forward dynamics runs these two.
    let forward_calls: &[&str] = if d.programs.forward.is_none() {
        &["inverse_dynamics", "mass_matrix"]
    } else {
        &[]
    };
    let mut functions = Dispatcher::new(model);
    #[rustfmt::skip]
    let dynamics = functions.emit(&[
        Item::new("mass_matrix", &mass_doc, &[q, a], &mnn, &b.mass),
        Item::new("coriolis_matrix", &coriolis_doc, &[q, qd, a], &mnn, &b.coriolis),
        Item::new("coriolis_vector", &vector_doc, &[q, qd, a], &vn, &b.coriolis_vector),
        Item::new("gravity", &gravity_doc, &[q, a], &vn, &b.gravity),
        Item::new("nonlinear_effects", NONLINEAR_EFFECTS_DOC, &[q, qd, a], &vn, &b.nonlinear_effects),
        Item::new("inverse_dynamics", INVERSE_DYNAMICS_DOC, &[q, qd, qdd, a], &vn, &b.inverse_dynamics),
    ]);
    #[rustfmt::skip]
    let energies_to_forward = functions.emit(&[
        Item::new("kinetic_energy", KINETIC_ENERGY_DOC, &[q, qd, a], &scalar, &b.kinetic),
        Item::new("potential_energy", POTENTIAL_ENERGY_DOC, &[q, a], &scalar, &b.potential),
        Item::new("regressor", REGRESSOR_DOC, &[q, qd, qdd], &mnk, &b.regressor),
        Item::new("forward_dynamics", FORWARD_DYNAMICS_DOC, &[q, qd, tau, a], &fwd, &b.forward)
            .calls(forward_calls),
    ]);
    let mut more = friction_item(d, &b.friction);
    more.extend(energies_to_forward);
    more.extend(super::derivatives::items(d, model, &mut functions));
    Functions {
        dynamics,
        more,
        dispatched: functions.dispatched(),
    }
}

/// `friction(qd, a)`: always inlined, never dispatched (a few products).
fn friction_item(d: &Derivation, body: &TokenStream) -> TokenStream {
    let (n, k) = (d.joint_count(), d.coefficient_count());
    quote! {
        /// Joint friction F_v q̇ + F_c sign(q̇), sign(0) = 0 (zero where none is modelled).
        #[inline]
        pub fn friction<T: ::dyngen::nalgebra::RealField + Copy + 'static>(qd: &::dyngen::nalgebra::SVector<T, #n>, a: &::dyngen::nalgebra::SVector<T, #k>) -> ::dyngen::nalgebra::SVector<T, #n> {
            #body
        }
    }
}

/// Every body; the emission's step "function bodies" (`DYNGEN_TIMING`) ends before the
/// regressor's.
pub(super) fn bodies(d: &Derivation, model: &Ident) -> Bodies {
    let monomial = monomial_requested();
    let [mass, gravity, coriolis, coriolis_vector, inverse_dynamics] = if monomial {
        monomial_bodies(d)
    } else {
        program_bodies(d)
    };
    let (friction, kinetic, potential) = friction_and_energies(d);
    let nonlinear_effects = program_body(
        d,
        &d.programs.nonlinear_effects,
        &["q", "qd", "a"],
        |o, _| vector(o),
    );
    let forward = forward_body(d, model);
    super::super::timing::lap("function bodies");
    let regressor = match &d.programs.regressor {
        Some(prog) if !monomial => program_body(d, prog, &["q", "qd", "qdd"], |o, used| {
            regressor_with_friction(d, o, used)
        }),
        // No Newton–Euler regressor (parameters inside sin/cos), or asked for.
        _ => expanded_regressor(d),
    };
    Bodies {
        mass,
        gravity,
        coriolis,
        coriolis_vector,
        inverse_dynamics,
        friction,
        kinetic,
        potential,
        nonlinear_effects,
        forward,
        regressor,
    }
}

/// M, g, C, C q̇ and τ from their optimised programs.
fn program_bodies(d: &Derivation) -> [TokenStream; 5] {
    let n = d.joint_count();
    let pr = &d.programs;
    [
        program_body(d, &pr.mass, &["q", "a"], |o, _| matrix(n, o)),
        program_body(d, &pr.gravity, &["q", "a"], |o, _| vector(o)),
        program_body(d, &pr.coriolis, &["q", "qd", "a"], |o, _| matrix(n, o)),
        program_body(d, &pr.coriolis_vector, &["q", "qd", "a"], |o, _| vector(o)),
        program_body(
            d,
            pr.inverse_dynamics.program(),
            &["q", "qd", "qdd", "a"],
            |o, used| tau_from_program(d, o, used),
        ),
    ]
}

/// τ from the outputs `o` of the inverse-dynamics program: τ itself less friction (the
/// Newton–Euler form), or [M upper triangle, c, g] assembled as M q̈ + c + g; friction
/// added to both.
fn tau_from_program(d: &Derivation, o: &[TokenStream], used: &mut BTreeSet<usize>) -> TokenStream {
    let n = d.joint_count();
    let a_start = d.a_start();
    let vi = var_ident(d);
    // Friction entries are single terms F·q̇_i, F·sign q̇_i: no intermediates.
    let mut fb = Body::new(&vi);
    let fr: Vec<TokenStream> = d.friction.iter().map(|p| fb.linear(p, a_start)).collect();
    used.extend(fb.used.iter().copied());
    if let super::super::InverseDynamics::Direct(_) = d.programs.inverse_dynamics {
        let tau: Vec<TokenStream> = (0..n)
            .map(|i| {
                let t = &o[i];
                if d.friction[i].terms.is_empty() {
                    quote!(#t)
                } else {
                    let f = &fr[i];
                    quote!(#t + #f)
                }
            })
            .collect();
        return vector(&tau);
    }
    let mut idx = vec![0usize; n * n];
    let mut k = 0;
    for i in 0..n {
        for j in i..n {
            idx[i * n + j] = k;
            idx[j * n + i] = k;
            k += 1;
        }
    }
    let tri = k;
    let tau: Vec<TokenStream> = (0..n)
        .map(|i| {
            let (c, g) = (&o[tri + i], &o[tri + n + i]);
            let mut sum = quote!(#c + #g);
            if !d.friction[i].terms.is_empty() {
                let f = &fr[i];
                sum = quote!(#sum + #f);
            }
            for j in 0..n {
                let m = &o[idx[i * n + j]];
                let qdd = format_ident!("qdd{}", j + 1);
                used.insert(4 * n + j);
                sum = quote!(#sum + #m * #qdd);
            }
            sum
        })
        .collect();
    vector(&tau)
}

/// M, g, C, C q̇ and τ as monomial-CSE bodies of the expanded entries.
fn monomial_bodies(d: &Derivation) -> [TokenStream; 5] {
    let n = d.joint_count();
    let a_start = d.a_start();
    let vi = var_ident(d);
    let mut mb = Body::new(&vi);
    let m_entries: Vec<TokenStream> = (0..n * n)
        .map(|idx| {
            let (i, j) = (idx / n, idx % n);
            if j < i {
                quote!()
            } else {
                mb.linear(&d.mass[idx], a_start)
            }
        })
        .collect();
    let m_entries = symmetric(n, m_entries, &mut mb);
    let mass = finish(d, mb, &["q", "a"], matrix(n, &m_entries));
    let mut gb = Body::new(&vi);
    let g_entries: Vec<TokenStream> = d.gravity.iter().map(|p| gb.linear(p, a_start)).collect();
    let gravity = finish(d, gb, &["q", "a"], vector(&g_entries));
    let mut ccb = Body::new(&vi);
    let c_entries: Vec<TokenStream> = d.coriolis.iter().map(|p| ccb.linear(p, a_start)).collect();
    let coriolis = finish(d, ccb, &["q", "qd", "a"], matrix(n, &c_entries));
    let mut cvb = Body::new(&vi);
    let cv_entries: Vec<TokenStream> = d
        .coriolis_vector
        .iter()
        .map(|p| cvb.linear(p, a_start))
        .collect();
    let coriolis_vector = finish(d, cvb, &["q", "qd", "a"], vector(&cv_entries));
    let tau = monomial_tau(d);
    [mass, gravity, coriolis, coriolis_vector, tau]
}

/// τ = M q̈ + c + g + friction as one monomial-CSE body (sharing across all of them).
fn monomial_tau(d: &Derivation) -> TokenStream {
    let n = d.joint_count();
    let a_start = d.a_start();
    let vi = var_ident(d);
    let mut ib = Body::new(&vi);
    let mut m_ids = vec![quote!(T::zero()); n * n];
    for i in 0..n {
        for j in i..n {
            let e = ib.linear(&d.mass[i * n + j], a_start);
            let id = ib.bind(e);
            m_ids[i * n + j] = id.clone();
            m_ids[j * n + i] = id;
        }
    }
    let mut tau = Vec::new();
    for i in 0..n {
        let c = ib.linear(&d.coriolis_vector[i], a_start);
        let g = ib.linear(&d.gravity[i], a_start);
        let mut sum = quote!(#c + #g);
        if !d.friction[i].terms.is_empty() {
            let f = ib.linear(&d.friction[i], a_start);
            sum = quote!(#sum + #f);
        }
        for j in 0..n {
            let m = &m_ids[i * n + j];
            let qdd = format_ident!("qdd{}", j + 1);
            ib.used.insert(4 * n + j);
            sum = quote!(#sum + #m * #qdd);
        }
        tau.push(sum);
    }
    finish(d, ib, &["q", "qd", "qdd", "a"], vector(&tau))
}

/// Friction F_v q̇ + F_c sign q̇, kinetic energy T and potential energy U.
fn friction_and_energies(d: &Derivation) -> (TokenStream, TokenStream, TokenStream) {
    let a_start = d.a_start();
    let vi = var_ident(d);
    let mut fb = Body::new(&vi);
    let f_entries: Vec<TokenStream> = d.friction.iter().map(|p| fb.linear(p, a_start)).collect();
    let friction = finish(d, fb, &["qd", "a"], vector(&f_entries));
    let mut kb = Body::new(&vi);
    let k_expr = kb.linear(&d.kinetic, a_start);
    let kinetic = finish(d, kb, &["q", "qd", "a"], k_expr);
    let mut ub = Body::new(&vi);
    let u_expr = ub.linear(&d.potential, a_start);
    let potential = finish(d, ub, &["q", "a"], u_expr);
    (friction, kinetic, potential)
}

/// Forward dynamics: M and C q̇ + g from one program where that is smaller, else from
/// the two functions; then the unrolled LDLᵀ solve of M q̈ = τ − bias.
fn forward_body(d: &Derivation, model: &Ident) -> TokenStream {
    let pattern = mass_pattern(d);
    forward_inputs(d, model, |m, rhs| ldlt_solve(&pattern, m, rhs))
}

/// Y from the outputs `o` of the Newton–Euler regressor program (Y without friction,
/// row-major): the friction terms F·q̇_i, F·sign q̇_i are added to their
/// coefficient's column.
fn regressor_with_friction(
    d: &Derivation,
    o: &[TokenStream],
    used: &mut BTreeSet<usize>,
) -> TokenStream {
    let (n, k, a_start) = (d.joint_count(), d.coefficient_count(), d.a_start());
    let mut entries: Vec<TokenStream> = o.to_vec();
    for (i, f) in d.friction.iter().enumerate() {
        for t in &f.terms {
            let Some(&(av, _)) = t.vars.iter().find(|(v, _)| *v >= a_start) else {
                continue;
            };
            let mut factor = tlit(t.coeff.to_f64());
            for &(v, e) in t.vars.iter().filter(|(v, _)| *v < a_start) {
                used.insert(v);
                let id = format_ident!("{}", d.var_name(v));
                for _ in 0..e {
                    factor = quote!(#factor * #id);
                }
            }
            let idx = i * k + (av - a_start);
            let prev = &entries[idx];
            entries[idx] = quote!(#prev + #factor);
        }
    }
    rectangular(n, k, &entries)
}

/// The regressor from the expanded τ: Y_ik = ∂τ_i/∂a_k. Built only where it is
/// emitted: differentiating a large expanded τ costs seconds.
fn expanded_regressor(d: &Derivation) -> TokenStream {
    let (n, k, a_start) = (d.joint_count(), d.coefficient_count(), d.a_start());
    let vi = var_ident(d);
    let mut yb = Body::new(&vi);
    let mut y = vec![quote!(T::zero()); n * k];
    for (i, t) in d.tau.iter().enumerate() {
        // Terms without a coefficient (key usize::MAX) are not in Y.
        for (av, ts) in by_coefficient(t, a_start) {
            if av == usize::MAX {
                continue;
            }
            y[i * k + (av - a_start)] = yb.poly(&ts);
        }
    }
    let y_matrix = rectangular(n, k, &y);
    finish(d, yb, &["q", "qd", "qdd"], y_matrix)
}

/// The regressor's expanded entries Y_ik = ∂τ_i/∂a_k term by term (for the operation
/// counts).
pub(super) fn expanded_regressor_entries(d: &Derivation) -> Vec<PolyData> {
    let a0 = d.a_start();
    let mut entries: std::collections::HashMap<(usize, usize), Vec<Term>> =
        std::collections::HashMap::new();
    for (i, p) in d.tau.iter().enumerate() {
        for t in &p.terms {
            let Some(&(av, _)) = t.vars.iter().find(|(v, _)| *v >= a0) else {
                continue;
            };
            let vars = t.vars.iter().filter(|(v, _)| *v < a0).copied().collect();
            entries.entry((i, av)).or_default().push(Term {
                coeff: t.coeff,
                vars,
            });
        }
    }
    entries
        .into_values()
        .map(|terms| PolyData { terms })
        .collect()
}
