//! The unrolled LDLᵀ solve of M q̈ = b inside `forward_dynamics`.

use super::body::vector;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

/// M x = b solved by an unrolled LDLᵀ (the algorithm of [`crate::linalg::solve_ldlt`],
/// straight-line for this N): with w_k = L_jk d_k, d_j = M_jj − Σ_{k<j} L_jk w_k,
/// L_ij = (M_ij − Σ_{k<j} L_ik w_k)/d_j; then L y = b, z = D⁻¹ y, Lᵀ x = z. `m` is
/// row-major (the upper triangle is read); evaluates to `Result<SVector, _>`, an error
/// at the first pivot that is not positive (or not a number).
pub(super) fn ldlt_solve(n: usize, m: &[TokenStream], b: &[TokenStream]) -> TokenStream {
    let id = |name: &str, i: usize, j: usize| format_ident!("{}{}_{}", name, i, j);
    let one = |name: &str, i: usize| format_ident!("{}{}", name, i);
    // acc − Σ x·y over the pairs, fused where the target (or, at run time, the CPU) has FMA.
    let minus = |acc: TokenStream, pairs: Vec<(Ident, Ident)>| {
        pairs
            .into_iter()
            .fold(acc, |acc, (x, y)| quote!(cpu.neg_mul_add(#x, #y, #acc)))
    };
    let mut out = TokenStream::new();
    for j in 0..n {
        for k in 0..j {
            let (w, l, dk) = (id("ldlt_w", j, k), id("ldlt_l", j, k), one("ldlt_d", k));
            out.extend(quote!(let #w = #l * #dk;));
        }
        let mjj = &m[j * n + j];
        let pairs = (0..j).map(|k| (id("ldlt_l", j, k), id("ldlt_w", j, k)));
        let dj_expr = minus(quote!(#mjj), pairs.collect());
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
            let pairs = (0..j).map(|k| (id("ldlt_l", i, k), id("ldlt_w", j, k)));
            let e = minus(quote!(#mji), pairs.collect());
            let l = id("ldlt_l", i, j);
            out.extend(quote!(let #l = (#e) * #inv;));
        }
    }
    for (i, bi) in b.iter().enumerate() {
        let pairs = (0..i).map(|k| (id("ldlt_l", i, k), one("ldlt_y", k)));
        let e = minus(quote!(#bi), pairs.collect());
        let y = one("ldlt_y", i);
        out.extend(quote!(let #y = #e;));
    }
    for i in (0..n).rev() {
        let (y, inv) = (one("ldlt_y", i), one("ldlt_inv", i));
        let pairs = (i + 1..n).map(|k| (id("ldlt_l", k, i), one("ldlt_x", k)));
        let e = minus(quote!(#y * #inv), pairs.collect());
        let x = one("ldlt_x", i);
        out.extend(quote!(let #x = #e;));
    }
    let xs: Vec<TokenStream> = (0..n)
        .map(|i| {
            let x = one("ldlt_x", i);
            quote!(#x)
        })
        .collect();
    let v = vector(&xs);
    quote!({ #out Ok(#v) })
}
