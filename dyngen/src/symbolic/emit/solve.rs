//! The unrolled LDLᵀ factorisation of M inside `forward_dynamics` and
//! `forward_dynamics_derivatives`: the solve of M q̈ = b, and M⁻¹.

use super::body::{matrix, vector};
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

/// M x = b solved by an unrolled LDLᵀ ([`ldlt_factor`], then [`ldlt_substitute`]);
/// evaluates to `Result<SVector, _>`.
pub(super) fn ldlt_solve(n: usize, m: &[TokenStream], b: &[TokenStream]) -> TokenStream {
    let factor = ldlt_factor(n, m);
    let (subst, xs) = ldlt_substitute(n, b);
    let v = vector(&xs);
    quote!({ #factor #subst Ok(#v) })
}

/// The statements of M = L D Lᵀ unrolled (the algorithm of [`crate::linalg::Ldlt`],
/// straight-line for this N): with w_k = L_jk d_k, d_j = M_jj − Σ_{k<j} L_jk w_k,
/// L_ij = (M_ij − Σ_{k<j} L_ik w_k)/d_j. `m` is row-major (the upper triangle is read).
/// They bind `ldlt_l{i}_{j}` (i > j) and `ldlt_inv{j}` = 1/d_j, and return an error
/// from the function at the first pivot that is not positive (or not a number).
pub(super) fn ldlt_factor(n: usize, m: &[TokenStream]) -> TokenStream {
    let mut out = TokenStream::new();
    for j in 0..n {
        for k in 0..j {
            let (w, l, dk) = (id("ldlt_w", j, k), id("ldlt_l", j, k), one("ldlt_d", k));
            out.extend(quote!(let #w = #l * #dk;));
        }
        let mjj = &m[j * n + j];
        let pairs = (0..j).map(|k| pair(id("ldlt_l", j, k), id("ldlt_w", j, k)));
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
        for i in j + 1..n {
            // M is symmetric: M_ij from the upper triangle, m[j][i].
            let mji = &m[j * n + i];
            let pairs = (0..j).map(|k| pair(id("ldlt_l", i, k), id("ldlt_w", j, k)));
            let e = minus(quote!(#mji), pairs);
            let l = id("ldlt_l", i, j);
            out.extend(quote!(let #l = (#e) * #inv;));
        }
    }
    out
}

/// After [`ldlt_factor`]: L y = b, z = D⁻¹ y, Lᵀ x = z, as statements and the names of
/// x's entries.
pub(super) fn ldlt_substitute(n: usize, b: &[TokenStream]) -> (TokenStream, Vec<TokenStream>) {
    let mut out = TokenStream::new();
    for (i, bi) in b.iter().enumerate() {
        let pairs = (0..i).map(|k| pair(id("ldlt_l", i, k), one("ldlt_y", k)));
        let e = minus(quote!(#bi), pairs);
        let y = one("ldlt_y", i);
        out.extend(quote!(let #y = #e;));
    }
    for i in (0..n).rev() {
        let (y, inv) = (one("ldlt_y", i), one("ldlt_inv", i));
        let pairs = (i + 1..n).map(|k| pair(id("ldlt_l", k, i), one("ldlt_x", k)));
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

/// After [`ldlt_factor`]: M⁻¹ = L⁻ᵀ D⁻¹ L⁻¹ unrolled, as statements and the matrix.
/// X = L⁻¹ is unit lower triangular, X_ic = −L_ic − Σ_{c<k<i} L_ik X_kc; then
/// (M⁻¹)_ij = Σ_{k ≥ max(i, j)} X_ki X_kj / d_k on the upper triangle, mirrored:
/// about N³/3 multiply–adds.
pub(super) fn ldlt_inverse(n: usize) -> (TokenStream, TokenStream) {
    let x = |k: usize, c: usize| -> Option<TokenStream> {
        match k.cmp(&c) {
            std::cmp::Ordering::Less => None,
            std::cmp::Ordering::Equal => Some(quote!(T::one())),
            std::cmp::Ordering::Greater => {
                let v = id("linv", k, c);
                Some(quote!(#v))
            }
        }
    };
    let mut out = TokenStream::new();
    for c in 0..n {
        for i in c + 1..n {
            let l = id("ldlt_l", i, c);
            let pairs = (c + 1..i).map(|k| {
                let lik = id("ldlt_l", i, k);
                (quote!(#lik), x(k, c).expect("k > c"))
            });
            let e = minus(quote!(-#l), pairs);
            let v = id("linv", i, c);
            out.extend(quote!(let #v = #e;));
        }
    }
    // X_kj / d_k, once for every (k ≥ j): the k = j one is 1/d_j itself.
    let scaled = |k: usize, j: usize| -> TokenStream {
        let v = if k == j {
            one("ldlt_inv", k)
        } else {
            id("linvd", k, j)
        };
        quote!(#v)
    };
    for j in 0..n {
        for k in j + 1..n {
            let (v, xkj, inv) = (id("linvd", k, j), id("linv", k, j), one("ldlt_inv", k));
            out.extend(quote!(let #v = #xkj * #inv;));
        }
    }
    let mut entries = vec![TokenStream::new(); n * n];
    for i in 0..n {
        for j in i..n {
            // Σ_{k ≥ j} X_ki (X_kj / d_k), the last term first.
            let term = |k: usize| (x(k, i).expect("k ≥ i"), scaled(k, j));
            let (x0, y0) = term(n - 1);
            let last = quote!(#x0 * #y0);
            let e = (j..n - 1)
                .rev()
                .map(term)
                .fold(last, |acc, (xk, yk)| quote!(cpu.mul_add(#xk, #yk, #acc)));
            let v = id("minv", i, j);
            out.extend(quote!(let #v = #e;));
            entries[i * n + j] = quote!(#v);
            entries[j * n + i] = quote!(#v);
        }
    }
    (out, matrix(n, &entries))
}
