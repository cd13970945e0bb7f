//! Validate, per joint: its row of the DH table — the four parameters, the joint's
//! variable in its own one (`theta` of a revolute joint, `d` of a prismatic one) and
//! constants in the others — and its optional friction and rotor inertia.

use super::names::{Quantity, Uses};
use super::values::{check_constant, check_value, no_angle};
use super::ErrorList;
use crate::model::JointKind;
use crate::syntax::ast::{Field, JointRow, Value, JOINT_FIELDS};
use crate::syntax::diagnostics::suggest;
use crate::syntax::spec::Expr;

/// The DH parameters, in the order of [`Row::dh`].
const DH: [&str; 4] = ["theta", "d", "a", "alpha"];
/// The optional fields, in the order of [`Row::friction`], and what they hold.
const FRICTION: [(&str, Quantity); 3] = [
    ("viscous", Quantity::Viscous),
    ("coulomb", Quantity::Coulomb),
    ("rotor", Quantity::Rotor),
];

/// A joint's row, checked.
pub(super) struct Row {
    /// `theta`, `d`, `a`, `alpha` (0 for one that is missing or wrong, and reported).
    pub(super) dh: [Expr; 4],
    /// `viscous`, `coulomb`, `rotor`, where given.
    pub(super) friction: [Option<Expr>; 3],
}

/// The fields of a row sorted into their slots (the first of each; repeats reported).
struct Slots<'a> {
    dh: [Option<&'a Value>; 4],
    friction: [Option<&'a Value>; 3],
}

/// Checks joint `n`'s row.
pub(super) fn joint_row(n: usize, row: &JointRow, errs: &mut ErrorList, uses: &mut Uses) -> Row {
    let slots = sort_fields(n, &row.fields, errs, uses);
    let missing: Vec<String> = (0..4)
        .filter(|k| slots.dh[*k].is_none())
        .map(|k| format!("`{}`", DH[k]))
        .collect();
    if !missing.is_empty() {
        errs.push(
            row.span,
            format!(
                "joint {n} is missing {}: a joint has all four of `theta`, `d`, `a`, `alpha`",
                missing.join(", ")
            ),
        );
    }
    let own = variable_slot(row.kind);
    // The variable written in another slot: reported there, once.
    let var_elsewhere = slots
        .dh
        .iter()
        .enumerate()
        .any(|(k, s)| k != own && s.is_some_and(|v| !v.joint_vars.is_empty()));
    let mut dh = [Expr::zero(), Expr::zero(), Expr::zero(), Expr::zero()];
    for (k, slot) in slots.dh.iter().enumerate() {
        if let Some(v) = slot {
            dh[k] = dh_value(n, row.kind, k, v, var_elsewhere, errs, uses);
        }
    }
    Row {
        dh,
        friction: slots.friction.map(|v| v.map(|v| v.expr.clone())),
    }
}

/// Sorts the fields into their slots; checks the friction values on the way.
fn sort_fields<'a>(
    n: usize,
    fields: &'a [Field<Value>],
    errs: &mut ErrorList,
    uses: &mut Uses,
) -> Slots<'a> {
    let mut slots = Slots {
        dh: [None; 4],
        friction: [None; 3],
    };
    for f in fields {
        let key = f.name.to_string();
        if let Some(k) = FRICTION.iter().position(|(name, _)| *name == key) {
            if slots.friction[k].is_some() {
                errs.push(f.name.span(), format!("`{key}` given twice in joint {n}"));
            } else {
                check_constant(&f.value, errs);
                let slot = format!("`{key}` of joint {n}");
                uses.note(&f.value, &f.value.expr, FRICTION[k].1, slot, None);
                slots.friction[k] = Some(&f.value);
            }
            continue;
        }
        match DH.iter().position(|k| *k == key) {
            Some(k) if slots.dh[k].is_some() => {
                errs.push(f.name.span(), format!("`{key}` given twice in joint {n}"))
            }
            Some(k) => slots.dh[k] = Some(&f.value),
            None => errs.push(
                f.name.span(),
                format!(
                    "unknown field `{key}` in joint {n}: a joint has `theta`, `d`, `a`, `alpha` \
                     and optionally `viscous`, `coulomb`, `rotor`{}",
                    suggest(&key, JOINT_FIELDS)
                ),
            ),
        }
    }
    slots
}

/// The slot of [`DH`] that holds the joint's variable.
fn variable_slot(kind: JointKind) -> usize {
    match kind {
        JointKind::Revolute => 0,
        JointKind::Prismatic => 1,
    }
}

fn kind_name(kind: JointKind) -> &'static str {
    match kind {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}

/// DH parameter `k` of joint `n`, written `v`: the joint's variable plus a constant
/// offset in its own slot (the offset is returned), a constant elsewhere.
fn dh_value(
    n: usize,
    kind: JointKind,
    k: usize,
    v: &Value,
    var_elsewhere: bool,
    errs: &mut ErrorList,
    uses: &mut Uses,
) -> Expr {
    for (spelled, span) in &v.joint_vars {
        if spelled != "q" && *spelled != format!("q{n}") {
            errs.push(
                *span,
                format!(
                    "`{spelled}` is not joint {n}'s variable: write `q{n}` (or `q`) in joint {n}"
                ),
            );
        }
    }
    check_value(v, errs);
    let quantity = if k == 0 || k == 3 {
        Quantity::Angle
    } else {
        no_angle(v, &format!("`{}` of joint {n}", DH[k]), errs);
        Quantity::Length
    };
    let (own, kind_name) = (variable_slot(kind), kind_name(kind));
    if k != own {
        if let Some((_, span)) = v.joint_vars.first() {
            errs.push(
                *span,
                format!(
                    "the joint variable of a {kind_name} joint belongs in `{}`, not in `{}`: \
                     write `{}: q{n}` and a constant `{}`",
                    DH[own], DH[k], DH[own], DH[k]
                ),
            );
        }
        uses.note(
            v,
            &v.expr,
            quantity,
            format!("`{}` of joint {n}", DH[k]),
            None,
        );
        return v.expr.clone();
    }
    match v.expr.joint_offset() {
        Some(offset) => {
            let slot = format!("the offset in `{}` of joint {n}", DH[k]);
            uses.note(v, &offset, quantity, slot, None);
            offset
        }
        None if v.joint_vars.is_empty() => {
            if !var_elsewhere {
                errs.on_value(
                    v,
                    format!(
                        "`{}` of {kind_name} joint {n} must contain its variable: write `q{n}` \
                         (plus a constant offset if any, e.g. `q{n} - 90deg`)",
                        DH[k],
                    ),
                );
            }
            Expr::zero()
        }
        None => {
            errs.on_value(
                v,
                format!(
                    "`{}` of {kind_name} joint {n} must be its variable plus a constant offset, \
                     e.g. `q{n}` or `q{n} - 90deg`",
                    DH[k],
                ),
            );
            Expr::zero()
        }
    }
}
