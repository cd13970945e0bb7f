//! The model type's associated constants: sizes (N, K), the coefficients' names and
//! definitions, every entry's formula as text and LaTeX, the operation tables and the
//! CPU-dispatched functions.

use super::super::Derivation;
use super::coefficients::Coefficients;
use super::formulas::Formulas;
use super::operations;
use proc_macro2::TokenStream;
use quote::quote;

/// The `pub const` items of the model's first `impl` block.
pub(super) fn items(
    d: &Derivation,
    coefficients: &Coefficients,
    formulas: &Formulas,
    dispatched: &[String],
) -> TokenStream {
    let mut out = sizes_and_coefficients(d, coefficients);
    out.extend(latex(d, coefficients, formulas));
    out.extend(operation_tables(d, dispatched));
    out.extend(formula_text(d, formulas));
    let np = d.params.len();
    let param_names: Vec<&String> = d.params.iter().collect();
    out.extend(quote! {
        /// The parameter names, in the order of the fields of the parameter struct.
        pub const PARAMETER_NAMES: [&'static str; #np] = [#(#param_names),*];
    });
    out
}

/// N, K, K_DYNAMICS and the coefficients' names and definitions (text and exact terms).
fn sizes_and_coefficients(d: &Derivation, coefficients: &Coefficients) -> TokenStream {
    let (n, k, k_dyn) = (d.joint_count(), d.coefficient_count(), d.k_dynamics);
    let Coefficients {
        names, text, terms, ..
    } = coefficients;
    quote! {
        /// Number of joints N.
        pub const N: usize = #n;
        /// Number of dynamic coefficients K.
        pub const K: usize = #k;
        /// How many of the K coefficients enter τ (a_1 … a_K_DYNAMICS); any further
        /// ones enter only the potential energy.
        pub const K_DYNAMICS: usize = #k_dyn;
        /// The coefficient names a1 … aK.
        pub const COEFFICIENT_NAMES: [&'static str; #k] = [#(#names),*];
        /// Each coefficient's defining expression in the physical parameters.
        pub const COEFFICIENT_EXPRESSIONS: [&'static str; #k] = [#(#text),*];
        /// Each coefficient as exact terms `(numerator, denominator, [(name, power)])`.
        pub const COEFFICIENT_TERMS: [&'static [(i128, i128, &'static [(&'static str, u32)])]; #k] = [#(#terms),*];
    }
}

/// The entries of M, c, C and g, and the coefficients' definitions, as LaTeX.
fn latex(d: &Derivation, coefficients: &Coefficients, formulas: &Formulas) -> TokenStream {
    let (n, k) = (d.joint_count(), d.coefficient_count());
    let nn = n * n;
    let Formulas {
        m_latex,
        c_latex,
        g_latex,
        cm_latex,
        ..
    } = formulas;
    let coeff_latex = &coefficients.latex;
    quote! {
        /// M(q) entries as LaTeX (row-major).
        pub const MASS_MATRIX_LATEX: [&'static str; #nn] = [#(#m_latex),*];
        /// c(q, q̇) entries as LaTeX.
        pub const CORIOLIS_VECTOR_LATEX: [&'static str; #n] = [#(#c_latex),*];
        /// C(q, q̇) entries (Christoffel form) as LaTeX (row-major).
        pub const CORIOLIS_MATRIX_LATEX: [&'static str; #nn] = [#(#cm_latex),*];
        /// g(q) entries as LaTeX.
        pub const GRAVITY_LATEX: [&'static str; #n] = [#(#g_latex),*];
        /// The coefficients' definitions as LaTeX.
        pub const COEFFICIENT_LATEX: [&'static str; #k] = [#(#coeff_latex),*];
    }
}

/// OPERATION_COUNTS, OPERATIONS, SIN_COS_CALLS and CPU_DISPATCHED.
fn operation_tables(d: &Derivation, dispatched: &[String]) -> TokenStream {
    let table = operations::table(d);
    let full_table: Vec<TokenStream> = table
        .iter()
        .map(|(name, e, m)| quote!((#name, [#(#e),*], [#(#m),*])))
        .collect();
    let n_full = full_table.len();
    // OPERATION_COUNTS: the multiplications and additions of the first five rows.
    let op_rows: Vec<TokenStream> = table[..5]
        .iter()
        .map(|(name, e, m)| {
            let (bm, ba, am, aa) = (e[0], e[1], m[0], m[1]);
            quote!((#name, #bm, #ba, #am, #aa))
        })
        .collect();
    let sincos = operations::sin_cos_calls(d);
    let n_copy = dispatched.len();
    quote! {
        /// Operation counts per generated function:
        /// `(name, mul, add)` of the expanded entries evaluated term by term, then
        /// `(mul, add)` of the emitted code; plus one `sin_cos` per revolute joint.
        pub const OPERATION_COUNTS: [(&'static str, usize, usize, usize, usize); 5] = [#(#op_rows),*];
        /// Operation counts per generated function (`mass_matrix`, `coriolis_matrix`,
        /// `coriolis_vector`, `gravity`, `inverse_dynamics`, `nonlinear_effects` and,
        /// in the Newton–Euler form, `regressor`; with `derivatives: true`,
        /// `inverse_dynamics_with_derivatives` and `gravity_derivative`),
        /// `(name, expanded, emitted)`, each
        /// `[multiplications, additions, divisions, sin_cos calls]`: `expanded` evaluates
        /// the expanded entries term by term, `emitted` is the generated code after
        /// common subexpressions (negations count as additions; friction terms are
        /// counted term by term).
        pub const OPERATIONS: [(&'static str, [usize; 4], [usize; 4]); #n_full] = [#(#full_table),*];
        /// Number of `sin_cos` evaluations (one per revolute joint).
        pub const SIN_COS_CALLS: usize = #sincos;
        /// The functions with a copy compiled for AVX2 and FMA, taken for `f64` at
        /// run time where the build's target lacks them and the CPU has them
        /// (`dyngen::cpu`): those that compute sines and cosines of several joints
        /// or have enough multiply–adds to repay the call.
        pub const CPU_DISPATCHED: [&'static str; #n_copy] = [#(#dispatched),*];
    }
}

/// The entries of M, c, C and g as text.
fn formula_text(d: &Derivation, formulas: &Formulas) -> TokenStream {
    let n = d.joint_count();
    let nn = n * n;
    let Formulas {
        m_text,
        c_text,
        g_text,
        cm_text,
        ..
    } = formulas;
    quote! {
        /// M(q) entry by entry (row-major), in the a_k and sin/cos of the joint angles
        /// (angle sums folded where that is shorter: `cos(q1+q2)`).
        pub const MASS_MATRIX_FORMULAS: [&'static str; #nn] = [#(#m_text),*];
        /// c(q, q̇) = C(q, q̇) q̇ entry by entry, in the a_k, the joint angles and q̇_i (`qd`).
        pub const CORIOLIS_VECTOR_FORMULAS: [&'static str; #n] = [#(#c_text),*];
        /// C(q, q̇) (Christoffel form) entry by entry, row-major, in the a_k, the joint
        /// angles and q̇_i (`qd`).
        pub const CORIOLIS_MATRIX_FORMULAS: [&'static str; #nn] = [#(#cm_text),*];
        /// g(q) entry by entry.
        pub const GRAVITY_FORMULAS: [&'static str; #n] = [#(#g_text),*];
    }
}
