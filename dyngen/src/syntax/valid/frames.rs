//! Validate, after the joints: where the chain is in the world — `gravity`,
//! `convention`, and the `base` and `tool` transforms.

use super::names::{Quantity, Uses};
use super::values::{check_constant, no_angle};
use super::ErrorList;
use crate::model::Convention;
use crate::syntax::ast::{TransformAst, Value};
use crate::syntax::spec::{Elementary, Expr};
use proc_macro2::Span;

/// `gravity: [x, y, z]`; omitted, it is `[0, 0, -g0]`.
pub(super) fn gravity(
    gravity: Option<&(Vec<Value>, Span)>,
    errs: &mut ErrorList,
    uses: &mut Uses,
) -> [Expr; 3] {
    let Some((vs, span)) = gravity else {
        uses.implied(
            "g0",
            Quantity::Gravity,
            "gravity's magnitude (`gravity` is omitted, so it is [0, 0, -g0])",
        );
        return [
            Expr::zero(),
            Expr::zero(),
            Expr::Neg(Box::new(Expr::Param("g0".into()))),
        ];
    };
    if vs.len() != 3 {
        errs.push(
            *span,
            format!(
                "`gravity` takes 3 values [x, y, z] (the gravitational acceleration in the base frame), got {}",
                vs.len()
            ),
        );
        return [Expr::zero(), Expr::zero(), Expr::zero()];
    }
    for (k, v) in vs.iter().enumerate() {
        check_constant(v, errs);
        uses.note(
            v,
            &v.expr,
            Quantity::Gravity,
            format!("gravity {}", ["x", "y", "z"][k]),
            None,
        );
    }
    [vs[0].expr.clone(), vs[1].expr.clone(), vs[2].expr.clone()]
}

/// `convention: modified`, or the standard (distal) one. The parser has checked the word.
pub(super) fn convention(convention: Option<&syn::Ident>) -> Convention {
    match convention {
        Some(c) if c == "modified" => Convention::Modified,
        _ => Convention::Standard,
    }
}

/// `base: [..]` or `tool: [..]` (`which`), each transform with as many values as it takes;
/// the ones without are left out (and reported).
pub(super) fn transforms(
    which: &str,
    transforms: Option<&(Vec<TransformAst>, Span)>,
    errs: &mut ErrorList,
    uses: &mut Uses,
) -> Vec<Elementary> {
    let Some((ts, _)) = transforms else {
        return Vec::new();
    };
    ts.iter()
        .filter_map(|t| transform(which, t, errs, uses))
        .collect()
}

/// One elementary transform of `base` or `tool` (`which`).
fn transform(
    which: &str,
    t: &TransformAst,
    errs: &mut ErrorList,
    uses: &mut Uses,
) -> Option<Elementary> {
    let kind = t.kind.to_string();
    let want = if kind == "trans" { 3 } else { 1 };
    if t.args.len() != want {
        errs.push(
            t.span,
            format!(
                "`{kind}` takes {want} value{}, got {}",
                if want == 1 { "" } else { "s" },
                t.args.len()
            ),
        );
        return None;
    }
    for v in &t.args {
        check_constant(v, errs);
        let quantity = if want == 3 {
            no_angle(v, &format!("`trans` of `{which}`"), errs);
            Quantity::Length
        } else {
            Quantity::Angle
        };
        let slot = format!("`{kind}` of `{which}`");
        uses.note(v, &v.expr, quantity, slot, None);
    }
    let arg = |i: usize| t.args[i].expr.clone();
    Some(match kind.as_str() {
        "rotx" => Elementary::RotX(arg(0)),
        "roty" => Elementary::RotY(arg(0)),
        "rotz" => Elementary::RotZ(arg(0)),
        _ => Elementary::Trans([arg(0), arg(1), arg(2)]),
    })
}
