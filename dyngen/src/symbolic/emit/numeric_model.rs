//! `model(p)`: the same robot as a numeric [`crate::Model`] for `dyngen::numeric`, with
//! each value slot of the description evaluated from the parameter struct `p`.

use super::super::spec::{Elementary, Expr};
use super::super::Derivation;
use crate::model::JointKind;
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};

/// `pub fn model(p: &Params) -> Model`, only where dyngen has `alloc` (`Model` holds a
/// `Vec`).
pub(super) fn function(d: &Derivation, params: &proc_macro2::Ident) -> TokenStream {
    let links = links(d);
    let base = transforms(&d.spec.base);
    let tool = transforms(&d.spec.tool);
    let convention = match d.spec.convention {
        crate::model::Convention::Standard => quote!(::dyngen::Convention::Standard),
        crate::model::Convention::Modified => quote!(::dyngen::Convention::Modified),
        crate::model::Convention::General => quote!(::dyngen::Convention::General),
    };
    let grav: Vec<TokenStream> = d.spec.gravity.iter().map(expr_tokens).collect();
    quote! {
        ::dyngen::__with_alloc! {
            /// The same robot as a numeric [`::dyngen::Model`], for `dyngen::numeric`.
            pub fn model(p: &#params) -> ::dyngen::Model {
                ::dyngen::Model {
                    links: ::dyngen::alloc::vec![#(#links),*],
                    gravity: [#(#grav),*],
                    convention: #convention,
                    base: #base,
                    tool: #tool,
                }
            }
        }
    }
}

/// One `::dyngen::Link` per joint row.
fn links(d: &Derivation) -> Vec<TokenStream> {
    let opt = |e: &Option<Expr>| e.as_ref().map(expr_tokens).unwrap_or_else(|| quote!(0.0));
    d.spec
        .joints
        .iter()
        .map(|j| {
            let kind = match j.kind {
                JointKind::Revolute => quote!(::dyngen::JointKind::Revolute),
                JointKind::Prismatic => quote!(::dyngen::JointKind::Prismatic),
            };
            let (th, dd, aa, al, m) = (
                expr_tokens(&j.theta),
                expr_tokens(&j.d),
                expr_tokens(&j.a),
                expr_tokens(&j.alpha),
                expr_tokens(&j.mass),
            );
            let com: Vec<TokenStream> = j.com.iter().map(expr_tokens).collect();
            let inertia: Vec<TokenStream> = j.inertia.iter().map(expr_tokens).collect();
            let (fv, fc, jr) = (opt(&j.viscous), opt(&j.coulomb), opt(&j.rotor));
            let origin = transforms(&j.origin);
            let axis = j.axis.map(Literal::f64_suffixed);
            let limits = limits(&j.limits);
            quote!(::dyngen::Link {
                kind: #kind, theta: #th, d: #dd, a: #aa, alpha: #al, mass: #m,
                com: [#(#com),*], inertia: [#(#inertia),*],
                viscous: #fv, coulomb: #fc, rotor_inertia: #jr,
                origin: #origin, axis: [#(#axis),*], limits: #limits,
            })
        })
        .collect()
}

/// `::dyngen::JointLimits { .. }` (infinite bounds as `f64::INFINITY`).
fn limits(l: &crate::model::JointLimits) -> TokenStream {
    let f = |x: f64| {
        if x == f64::INFINITY {
            quote!(f64::INFINITY)
        } else if x == f64::NEG_INFINITY {
            quote!(f64::NEG_INFINITY)
        } else {
            let l = Literal::f64_suffixed(x);
            quote!(#l)
        }
    };
    let (lo, up, v, e) = (f(l.lower), f(l.upper), f(l.velocity), f(l.effort));
    quote!(::dyngen::JointLimits { lower: #lo, upper: #up, velocity: #v, effort: #e })
}

/// A base or tool transform as `::dyngen::compose(&[…])` of its elementary motions.
fn transforms(ts: &[Elementary]) -> TokenStream {
    let items: Vec<TokenStream> = ts
        .iter()
        .map(|t| match t {
            Elementary::RotX(e) => {
                let e = expr_tokens(e);
                quote!(::dyngen::Transform::RotX(#e))
            }
            Elementary::RotY(e) => {
                let e = expr_tokens(e);
                quote!(::dyngen::Transform::RotY(#e))
            }
            Elementary::RotZ(e) => {
                let e = expr_tokens(e);
                quote!(::dyngen::Transform::RotZ(#e))
            }
            Elementary::Trans(v) => {
                let v: Vec<TokenStream> = v.iter().map(expr_tokens).collect();
                quote!(::dyngen::Transform::Trans([#(#v),*]))
            }
        })
        .collect();
    quote!(::dyngen::compose(&[#(#items),*]))
}

/// A value slot as an `f64` expression over `p` (the parameter struct).
pub(super) fn expr_tokens(e: &Expr) -> TokenStream {
    match e {
        Expr::Num(r) => {
            // Suffixed, so `(0.5f64).sin()` has a type even without a parameter in it.
            let l = Literal::f64_suffixed(r.to_f64());
            quote!(#l)
        }
        Expr::Pi => quote!(::core::f64::consts::PI),
        Expr::Param(name) => {
            let id = format_ident!("{}", name);
            quote!(p.#id)
        }
        Expr::JointVar => quote!(0.0),
        Expr::Neg(x) => {
            let x = expr_tokens(x);
            quote!((-#x))
        }
        Expr::Add(x, y) => {
            let (x, y) = (expr_tokens(x), expr_tokens(y));
            quote!((#x + #y))
        }
        Expr::Sub(x, y) => {
            let (x, y) = (expr_tokens(x), expr_tokens(y));
            quote!((#x - #y))
        }
        Expr::Mul(x, y) => {
            let (x, y) = (expr_tokens(x), expr_tokens(y));
            quote!((#x * #y))
        }
        Expr::Div(x, y) => {
            let (x, y) = (expr_tokens(x), expr_tokens(y));
            quote!((#x / #y))
        }
        Expr::Pow(x, n) => {
            let x = expr_tokens(x);
            let n = *n as i32;
            quote!(<f64 as ::dyngen::nalgebra::ComplexField>::powi(#x, #n))
        }
    }
}
