//! The dynamic coefficients a(π): the `coefficients(p)` function that maps the physical
//! parameters to a₁ … a_K, and each a_k's definition as text, exact terms and LaTeX.
//!
//! A coefficient is a polynomial in the tail variables ([`TailVar`]: the physical
//! parameters, and sin/cos of angles that contain a parameter), evaluated in `f64`.

use super::super::setup::TailVar;
use super::super::text::{latexify, poly_text, tail_name};
use super::super::Derivation;
use super::body::{declare_temps, vector, Body};
use super::numeric_model::expr_tokens;
use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

/// The coefficients' definitions, in the forms the generated constants carry.
pub(super) struct Coefficients {
    /// `a1` … `aK`.
    pub names: Vec<String>,
    /// Each a_k as text: `Izz2 + m2*d2^2`.
    pub text: Vec<String>,
    /// Each a_k as exact terms `(num, den, &[(name, power)])`.
    pub terms: Vec<TokenStream>,
    /// Each a_k as LaTeX.
    pub latex: Vec<String>,
}

impl Coefficients {
    pub(super) fn new(d: &Derivation) -> Coefficients {
        let tname = |v: usize| tail_name(&d.tail[v]);
        let text: Vec<String> = d
            .coefficients
            .iter()
            .map(|c| poly_text(c, &tname))
            .collect();
        let names = (1..=d.coefficient_count())
            .map(|i| format!("a{i}"))
            .collect();
        let terms = d
            .coefficients
            .iter()
            .map(|c| {
                let ts: Vec<TokenStream> = c
                    .terms
                    .iter()
                    .map(|t| {
                        let (num, den) = (t.coeff.num, t.coeff.den);
                        let vs: Vec<TokenStream> = t
                            .vars
                            .iter()
                            .map(|(v, e)| {
                                let nm = tname(*v);
                                let e = *e as u32;
                                quote!((#nm, #e))
                            })
                            .collect();
                        quote!((#num, #den, &[#(#vs),*]))
                    })
                    .collect();
                quote!(&[#(#ts),*])
            })
            .collect();
        let latex = text.iter().map(|t| latexify(t)).collect();
        Coefficients {
            names,
            text,
            terms,
            latex,
        }
    }

    /// `pub fn coefficients(p: &Params) -> SVector<f64, K>`, documented with the table
    /// of definitions.
    pub(super) fn function(&self, d: &Derivation, model: &Ident, params: &Ident) -> TokenStream {
        let k = d.coefficient_count();
        let table: String = self
            .names
            .iter()
            .zip(&self.text)
            .map(|(n, t)| format!("- {n} = `{t}`\n"))
            .collect();
        let doc = format!("The dynamic coefficients a(π) of {model}:\n\n{table}");
        let body = body(d);
        quote! {
            #[doc = #doc]
            pub fn coefficients(p: &#params) -> ::dyngen::nalgebra::SVector<f64, #k> {
                #body
            }
        }
    }
}

/// The body of `coefficients()`: the tail variables it reads, then each a_k.
fn body(d: &Derivation) -> TokenStream {
    let tail_ident = |i: usize| format_ident!("t{}", i);
    let mut cb = Body::with_scalar(&tail_ident, false);
    let a_exprs: Vec<TokenStream> = d.coefficients.iter().map(|c| cb.poly(&c.terms)).collect();
    let mut tail_lets = TokenStream::new();
    for (i, t) in d.tail.iter().enumerate() {
        if !cb.used.contains(&i) {
            continue;
        }
        let id = tail_ident(i);
        let value = match t {
            TailVar::Param(p) => {
                let f = format_ident!("{}", p);
                quote!(p.#f)
            }
            TailVar::Sin(e) => {
                let e = expr_tokens(e);
                quote!(<f64 as ::dyngen::nalgebra::ComplexField>::sin(#e))
            }
            TailVar::Cos(e) => {
                let e = expr_tokens(e);
                quote!(<f64 as ::dyngen::nalgebra::ComplexField>::cos(#e))
            }
            TailVar::Pi => quote!(::core::f64::consts::PI),
        };
        tail_lets.extend(quote!(let #id = #value;));
    }
    let coeff_lets = &cb.lets;
    let v = vector(&a_exprs);
    let decl = declare_temps(cb.next, quote!(f64));
    quote!(#tail_lets #decl #(#coeff_lets)* #v)
}
