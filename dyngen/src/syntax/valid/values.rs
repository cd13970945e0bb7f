//! Validate, in every step: the checks of one value (a polynomial in its parameters;
//! no joint variable where a constant belongs) and how numbers read in messages.

use super::ErrorList;
use crate::syntax::ast::Value;
use crate::syntax::spec::{Expr, Ratio};

/// The value as an exact rational, when it is a plain number (no parameter, no π).
pub(super) fn as_number(e: &Expr) -> Option<Ratio> {
    match e.as_rational_plus_pi() {
        Some((r, p)) if p.is_zero() => Some(r),
        _ => None,
    }
}

/// A number in a message: an integer as such, anything else as a decimal.
pub(super) fn show(r: Ratio) -> String {
    if r.den == 1 {
        r.num.to_string()
    } else {
        format!("{}", r.to_f64())
    }
}

/// A value that must not move with the joints (inertial data, friction, gravity, the
/// base and tool transforms): a polynomial without a joint variable.
pub(super) fn check_constant(v: &Value, errs: &mut ErrorList) {
    check_value(v, errs);
    no_joint_var(v, errs);
}

/// A value in a length slot (`slot`, e.g. "`d` of joint 2"): no angle literal, which
/// would otherwise be taken silently as that many metres.
pub(super) fn no_angle(v: &Value, slot: &str, errs: &mut ErrorList) {
    if let Some((literal, span)) = v.angles.first() {
        errs.push(
            *span,
            format!(
                "`{literal}` is an angle, but {slot} is a length: write it in metres, \
                 without `deg`, `rad` or `pi`"
            ),
        );
    }
}

fn no_joint_var(v: &Value, errs: &mut ErrorList) {
    if let Some((spelled, span)) = v.joint_vars.first() {
        errs.push(
            *span,
            format!("`{spelled}` is a joint variable; inertial data, friction, gravity and the base and tool transforms are constant"),
        );
    }
}

/// Checks that a value is a polynomial in its parameters (division only by nonzero
/// constants).
pub(super) fn check_value(v: &Value, errs: &mut ErrorList) {
    fn walk(e: &Expr, v: &Value, errs: &mut ErrorList) {
        match e {
            Expr::Div(x, y) => {
                walk(x, v, errs);
                match y.as_rational_plus_pi() {
                    Some((r, p)) if p.is_zero() && r.is_zero() => {
                        errs.on_value(v, "division by zero")
                    }
                    Some((_, p)) if p.is_zero() => {}
                    _ => errs.on_value(
                        v,
                        format!("cannot divide by `{y}`: divide only by a nonzero number (not by a parameter or by pi)"),
                    ),
                }
            }
            Expr::Neg(x) | Expr::Pow(x, _) => walk(x, v, errs),
            Expr::Add(x, y) | Expr::Sub(x, y) | Expr::Mul(x, y) => {
                walk(x, v, errs);
                walk(y, v, errs);
            }
            Expr::Num(_) | Expr::Pi | Expr::Param(_) | Expr::JointVar => {}
        }
    }
    walk(&v.expr, v, errs);
}
