//! The unrolled LDLᵀ factorisation of M inside `forward_dynamics` and the forward
//! derivatives: the solve of M q̈ = b, and M⁻¹. Entries of M that are zero whatever q
//! (the program never writes them: the SCARA's and the cylindrical arm's M have
//! several) are left out, with every term of L, L⁻¹ and M⁻¹ they make zero.

use super::super::optimize::{Program, Slot};
use super::super::Derivation;
use super::body::{matrix, vector};
use super::program::program_body;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

fn id(name: &str, i: usize, j: usize) -> Ident {
    format_ident!("{}{}_{}", name, i, j)
}

fn one(name: &str, i: usize) -> Ident {
    format_ident!("{}{}", name, i)
}

/// acc − Σ x·y over the pairs, fused where the target (or, at run time, the CPU) has FMA.
fn minus(acc: TokenStream, pairs: impl Iterator<Item = (TokenStream, TokenStream)>) -> TokenStream {
    pairs.fold(acc, |acc, (x, y)| quote!(cpu.neg_mul_add(#x, #y, #acc)))
}

fn pair(x: Ident, y: Ident) -> (TokenStream, TokenStream) {
    (quote!(#x), quote!(#y))
}

/// Which outputs of `prog` it writes (the others stay zero), in output order.
fn written(prog: &Program) -> Vec<bool> {
    let mut w = vec![false; prog.outputs];
    for ins in &prog.instrs {
        if let Slot::Out(i) = ins.out {
            w[i] = true;
        }
    }
    w
}

/// A forward-dynamics body: M (row-major) and `rhs` = τ − (C q̇ + g + friction), from
/// `forward_dynamics`'s one program where there is one, else from `mass_matrix` and
/// `inverse_dynamics` at q̈ = 0; then `tail(m, rhs)` with their entries' tokens.
pub(super) fn forward_inputs(
    d: &Derivation,
    model: &Ident,
    tail: impl Fn(&[TokenStream], &[TokenStream]) -> TokenStream,
) -> TokenStream {
    let n = d.joint_count();
    let rhs: Vec<TokenStream> = (0..n)
        .map(|i| {
            let i = Literal::usize_unsuffixed(i);
            quote!(rhs[#i])
        })
        .collect();
    match &d.programs.forward {
        Some(prog) => program_body(d, prog, &["q", "qd", "a"], |o, _| {
            let h = vector(&o[n * n..]);
            let rest = tail(&o[..n * n], &rhs);
            quote! {
                let rhs = tau - (#h + #model::friction(qd, a));
                #rest
            }
        }),
        None => {
            let m: Vec<TokenStream> = (0..n * n)
                .map(|k| {
                    let (i, j) = (
                        Literal::usize_unsuffixed(k / n),
                        Literal::usize_unsuffixed(k % n),
                    );
                    quote!(m[(#i, #j)])
                })
                .collect();
            let rest = tail(&m, &rhs);
            quote! {
                let zero = ::dyngen::nalgebra::SVector::<T, #n>::zeros();
                let rhs = tau - #model::__inverse_dynamics(cpu, q, qd, &zero, a);
                let m = #model::__mass_matrix(cpu, q, a);
                #rest
            }
        }
    }
}

/// The pattern of M as the forward solve gets it: from `forward_dynamics`'s program
/// (M then C q̇ + g) where there is one, else from `mass_matrix`'s.
pub(super) fn mass_pattern(d: &Derivation) -> Pattern {
    let n = d.joint_count();
    let m = match &d.programs.forward {
        Some(prog) => written(prog),
        None => written(&d.programs.mass),
    };
    Pattern::new(n, &m[..n * n])
}

/// Which entries of L, L⁻¹ and M⁻¹ can be nonzero, from those of M (row-major, N²).
pub(super) struct Pattern {
    n: usize,
    /// L_ij, i > j.
    l: Vec<bool>,
    /// (L⁻¹)_ij, i > j.
    x: Vec<bool>,
    /// (M⁻¹)_ij.
    inv: Vec<bool>,
}

impl Pattern {
    /// From M's possibly nonzero entries (the upper triangle is read).
    pub(super) fn new(n: usize, m: &[bool]) -> Pattern {
        let mut l = vec![false; n * n];
        for j in 0..n {
            for i in j + 1..n {
                // L_ij = (M_ij − Σ_{k<j} L_ik L_jk d_k)/d_j, M_ij read as m[j][i].
                l[i * n + j] = m[j * n + i] || (0..j).any(|k| l[i * n + k] && l[j * n + k]);
            }
        }
        let mut x = vec![false; n * n];
        for c in 0..n {
            for i in c + 1..n {
                // X_ic = −L_ic − Σ_{c<k<i} L_ik X_kc.
                x[i * n + c] = l[i * n + c] || (c + 1..i).any(|k| l[i * n + k] && x[k * n + c]);
            }
        }
        let mut p = Pattern {
            n,
            l,
            x,
            inv: vec![false; n * n],
        };
        for i in 0..n {
            for j in 0..n {
                // Σ_{k ≥ max(i, j)} X_ki X_kj / d_k.
                p.inv[i * n + j] = (i.max(j)..n).any(|k| p.x(k, i) && p.x(k, j));
            }
        }
        p
    }

    /// Whether L_ij (i > j) can be nonzero.
    pub(super) fn l(&self, i: usize, j: usize) -> bool {
        self.l[i * self.n + j]
    }

    /// Whether (L⁻¹)_kc can be nonzero, its unit diagonal included.
    fn x(&self, k: usize, c: usize) -> bool {
        k == c || (k > c && self.x[k * self.n + c])
    }

    /// Whether (M⁻¹)_ij can be nonzero.
    pub(super) fn inv(&self, i: usize, j: usize) -> bool {
        self.inv[i * self.n + j]
    }
}

/// M x = b solved by an unrolled LDLᵀ ([`ldlt_factor`], then [`ldlt_substitute`]);
/// evaluates to `Result<SVector, _>`.
pub(super) fn ldlt_solve(p: &Pattern, m: &[TokenStream], b: &[TokenStream]) -> TokenStream {
    let factor = ldlt_factor(p, m);
    let (subst, xs) = ldlt_substitute(p, b);
    let v = vector(&xs);
    quote!({ #factor #subst Ok(#v) })
}

/// The statements of M = L D Lᵀ unrolled (the algorithm of [`crate::linalg::Ldlt`],
/// straight-line for this N): with w_k = L_jk d_k, d_j = M_jj − Σ_{k<j} L_jk w_k,
/// L_ij = (M_ij − Σ_{k<j} L_ik w_k)/d_j, leaving out the zeros of `p`. `m` is row-major
/// (the upper triangle is read). They bind `ldlt_l{i}_{j}` (where L_ij can be nonzero)
/// and `ldlt_inv{j}` = 1/d_j, and return an error from the function at the first pivot
/// that is not positive (or not a number).
pub(super) fn ldlt_factor(p: &Pattern, m: &[TokenStream]) -> TokenStream {
    let n = p.n;
    let mut out = TokenStream::new();
    for j in 0..n {
        let row: Vec<usize> = (0..j).filter(|&k| p.l(j, k)).collect();
        for &k in &row {
            let (w, l, dk) = (id("ldlt_w", j, k), id("ldlt_l", j, k), one("ldlt_d", k));
            out.extend(quote!(let #w = #l * #dk;));
        }
        let mjj = &m[j * n + j];
        let pairs = row
            .iter()
            .map(|&k| pair(id("ldlt_l", j, k), id("ldlt_w", j, k)));
        let dj_expr = minus(quote!(#mjj), pairs);
        let (dj, inv) = (one("ldlt_d", j), one("ldlt_inv", j));
        let index = Literal::usize_unsuffixed(j);
        out.extend(quote! {
            let #dj = #dj_expr;
            // `!(d > 0)` also catches NaN.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            if !(#dj > T::zero()) {
                return Err(::dyngen::NotPositiveDefinite {
                    index: #index,
                    pivot: ::dyngen::nalgebra::try_convert::<T, f64>(#dj).unwrap_or(f64::NAN),
                });
            }
            let #inv = T::one() / #dj;
        });
        for i in (j + 1..n).filter(|&i| p.l(i, j)) {
            // M is symmetric: M_ij from the upper triangle, m[j][i].
            let mji = &m[j * n + i];
            let pairs = row
                .iter()
                .filter(|&&k| p.l(i, k))
                .map(|&k| pair(id("ldlt_l", i, k), id("ldlt_w", j, k)));
            let e = minus(quote!(#mji), pairs);
            let l = id("ldlt_l", i, j);
            out.extend(quote!(let #l = (#e) * #inv;));
        }
    }
    out
}

/// After [`ldlt_factor`]: L y = b, z = D⁻¹ y, Lᵀ x = z, as statements and the names of
/// x's entries.
pub(super) fn ldlt_substitute(p: &Pattern, b: &[TokenStream]) -> (TokenStream, Vec<TokenStream>) {
    let n = p.n;
    let mut out = TokenStream::new();
    for (i, bi) in b.iter().enumerate() {
        let pairs = (0..i)
            .filter(|&k| p.l(i, k))
            .map(|k| pair(id("ldlt_l", i, k), one("ldlt_y", k)));
        let e = minus(quote!(#bi), pairs);
        let y = one("ldlt_y", i);
        out.extend(quote!(let #y = #e;));
    }
    for i in (0..n).rev() {
        let (y, inv) = (one("ldlt_y", i), one("ldlt_inv", i));
        let pairs = (i + 1..n)
            .filter(|&k| p.l(k, i))
            .map(|k| pair(id("ldlt_l", k, i), one("ldlt_x", k)));
        let e = minus(quote!(#y * #inv), pairs);
        let x = one("ldlt_x", i);
        out.extend(quote!(let #x = #e;));
    }
    let xs = (0..n)
        .map(|i| {
            let x = one("ldlt_x", i);
            quote!(#x)
        })
        .collect();
    (out, xs)
}

/// After [`ldlt_factor`]: M⁻¹ = L⁻ᵀ D⁻¹ L⁻¹ unrolled, as statements (binding
/// `minv{i}_{j}`, i ≤ j, where it can be nonzero) and the matrix. X = L⁻¹ is unit lower
/// triangular, X_ic = −L_ic − Σ_{c<k<i} L_ik X_kc; then (M⁻¹)_ij = Σ_{k ≥ max(i, j)}
/// X_ki X_kj / d_k on the upper triangle, mirrored: about N³/3 multiply–adds for a
/// dense M.
pub(super) fn ldlt_inverse(p: &Pattern) -> (TokenStream, TokenStream) {
    let n = p.n;
    let x = |k: usize, c: usize| -> TokenStream {
        if k == c {
            quote!(T::one())
        } else {
            let v = id("linv", k, c);
            quote!(#v)
        }
    };
    let mut out = TokenStream::new();
    for c in 0..n {
        for i in (c + 1..n).filter(|&i| p.x(i, c)) {
            let pairs = (c + 1..i).filter(|&k| p.l(i, k) && p.x(k, c)).map(|k| {
                let lik = id("ldlt_l", i, k);
                (quote!(#lik), x(k, c))
            });
            let start = if p.l(i, c) {
                let l = id("ldlt_l", i, c);
                quote!(-#l)
            } else {
                quote!(T::zero())
            };
            let e = minus(start, pairs);
            let v = id("linv", i, c);
            out.extend(quote!(let #v = #e;));
        }
    }
    // X_kj / d_k, once for every (k ≥ j) that can be nonzero: for k = j it is 1/d_j.
    let scaled = |k: usize, j: usize| -> TokenStream {
        let v = if k == j {
            one("ldlt_inv", k)
        } else {
            id("linvd", k, j)
        };
        quote!(#v)
    };
    for j in 0..n {
        for k in (j + 1..n).filter(|&k| p.x(k, j)) {
            let (v, xkj, inv) = (id("linvd", k, j), id("linv", k, j), one("ldlt_inv", k));
            out.extend(quote!(let #v = #xkj * #inv;));
        }
    }
    let mut entries = vec![quote!(T::zero()); n * n];
    for i in 0..n {
        for j in (i..n).filter(|&j| p.inv(i, j)) {
            // Σ_{k ≥ j} X_ki (X_kj / d_k), the last term first.
            let ks: Vec<usize> = (j..n).filter(|&k| p.x(k, i) && p.x(k, j)).collect();
            let term = |k: usize| (x(k, i), scaled(k, j));
            let (&last, rest) = ks.split_last().expect("a nonzero entry has a term");
            let (x0, y0) = term(last);
            let e = rest.iter().rev().map(|&k| term(k)).fold(
                quote!(#x0 * #y0),
                |acc, (xk, yk)| quote!(cpu.mul_add(#xk, #yk, #acc)),
            );
            let v = id("minv", i, j);
            out.extend(quote!(let #v = #e;));
            entries[i * n + j] = quote!(#v);
            entries[j * n + i] = quote!(#v);
        }
    }
    (out, matrix(n, &entries))
}
