//! Validate a robot given as `urdf: "file"`: read the file with [`crate::urdf`] and
//! lower its chain to a [`Convention::General`] spec.
//!
//! Every number of the file is taken as the shortest decimal that reads back as the
//! same `f64` (`0.333` is 333/1000 exactly), and an angle within rounding of a
//! multiple of π/2 (`1.5707963267948966`), or within `snap` of one, is that multiple
//! exactly. With `inertial: parameters` (the default) each link's mass, centre of mass
//! and inertia are parameters `m<i>`, `cx<i>`…, `Ixx<i>`… whose defaults are the
//! file's values; with `inertial: numbers` they are constants.

use super::inertia::check_inertia;
use super::names::Uses;
use super::values::check_constant;
use super::{finish, Body, ErrorList, Validated, MAX_JOINTS};
use crate::model::{Convention, JointLimits, Transform};
use crate::syntax::ast::{JointName, Robot, Value};
use crate::syntax::spec::{Elementary, Expr, JointSpec, Ratio};
use crate::urdf;
use std::path::Path;

/// Validates `robot`, whose `urdf:` is `lit`, with the file's path relative to `dir`.
pub(super) fn validate(robot: &Robot, lit: &syn::LitStr, dir: &Path) -> syn::Result<Validated> {
    let mut errs = ErrorList::default();
    not_with_urdf(robot, &mut errs);
    let path = dir.join(lit.value());
    let text = std::fs::read_to_string(&path).map_err(|e| {
        syn::Error::new(
            lit.span(),
            format!("cannot read the URDF file `{}`: {e}", path.display()),
        )
    })?;
    let lock = held_values(robot, &mut errs);
    let snap = snap_tolerance(robot.snap.as_ref(), &mut errs);
    errs.finish()?;
    let mut errs = ErrorList::default();
    let options = urdf::Options {
        last_joint: robot.last_joint.as_ref().map(|n| n.name.as_str()),
        lock: &lock,
        unchecked_inertia: robot.unchecked.is_some(),
    };
    let chain = urdf::read(&text, &options).map_err(|e| {
        let span = e
            .user_name()
            .and_then(|name| user_span(robot, name))
            .unwrap_or(lit.span());
        syn::Error::new(span, format!("{}: {e}", lit.value()))
    })?;
    if chain.joints.len() > MAX_JOINTS {
        return Err(syn::Error::new(
            lit.span(),
            format!(
                "the chain of `{}` has {} moving joints; dyngen derives chains of 1 to \
                 {MAX_JOINTS} joints (hold some with `lock: {{ .. }}` or end it earlier \
                 with `last_joint`)",
                lit.value(),
                chain.joints.len()
            ),
        ));
    }
    let numbers = robot.inertial.as_ref().is_some_and(|w| w == "numbers");
    let mut defaults = Vec::new();
    let mut joints = Vec::new();
    for (i, j) in chain.joints.iter().enumerate() {
        let spec = joint(i + 1, j, numbers, snap, &mut defaults);
        if robot.unchecked.is_none() {
            let numeric = inertia_numbers(&j.inertial);
            let at = [(lit.span(), lit.span()); 6];
            check_inertia(i + 1, &numeric, &at, lit.span(), &mut errs);
        }
        joints.push(spec);
    }
    let body = Body {
        joints,
        convention: Convention::General,
        // Pinocchio's and most URDF tools' default: z up.
        default_gravity: Some([
            Expr::zero(),
            Expr::zero(),
            Expr::Num(Ratio::new(-981, 100).unwrap_or(Ratio::ZERO)),
        ]),
        defaults,
        files: vec![path],
    };
    finish(robot, body, errs, Uses::default())
}

/// The items a URDF robot gets from its file, and a DH robot's.
fn not_with_urdf(robot: &Robot, errs: &mut ErrorList) {
    let why =
        "comes from the URDF file: a robot with `urdf:` takes no `joints`, `links` or `convention`";
    if let Some((_, span)) = &robot.joints {
        errs.push(*span, format!("`joints` {why}"));
    }
    if let Some((_, span)) = &robot.links {
        errs.push(*span, format!("`links` {why}"));
    }
    if let Some(c) = &robot.convention {
        errs.push(c.span(), format!("`convention` {why}"));
    }
}

/// `lock: { name: value }` as numbers (rad or m).
fn held_values(robot: &Robot, errs: &mut ErrorList) -> Vec<(String, f64)> {
    let Some((entries, _)) = &robot.lock else {
        return Vec::new();
    };
    entries
        .iter()
        .filter_map(|(name, v)| {
            number(v, "a held joint's value", errs).map(|x| (name.name.clone(), x))
        })
        .collect()
}

/// A constant value as an `f64` (π allowed: `lock: { j: 90deg }`).
fn number(v: &Value, what: &str, errs: &mut ErrorList) -> Option<f64> {
    check_constant(v, errs);
    match v.expr.as_rational_plus_pi() {
        Some((r, p)) => Some(r.to_f64() + p.to_f64() * std::f64::consts::PI),
        None => {
            errs.on_value(v, format!("{what} must be a number"));
            None
        }
    }
}

/// `snap: tol`: 0 ≤ tol < π/8.
fn snap_tolerance(v: Option<&Value>, errs: &mut ErrorList) -> f64 {
    let Some(v) = v else { return 0.0 };
    let Some(x) = number(v, "`snap`", errs) else {
        return 0.0;
    };
    if !(0.0..std::f64::consts::PI / 8.0).contains(&x) {
        errs.on_value(
            v,
            format!("`snap` is a tolerance in radians from 0 to below π/8, got {x}"),
        );
        return 0.0;
    }
    x
}

/// Where the user wrote the joint `name` (`last_joint` or a `lock` entry).
fn user_span(robot: &Robot, name: &str) -> Option<proc_macro2::Span> {
    let named = |n: &JointName| (n.name == name).then_some(n.span);
    robot.last_joint.as_ref().and_then(named).or_else(|| {
        robot
            .lock
            .as_ref()
            .and_then(|(entries, _)| entries.iter().find_map(|(n, _)| named(n)))
    })
}

/// Moving joint `n` (1-based) as a general joint of the spec.
fn joint(
    n: usize,
    j: &urdf::Joint,
    numbers: bool,
    snap: f64,
    defaults: &mut Vec<(String, f64)>,
) -> JointSpec {
    // The joint-variable slot holds the offset on q_i, which `origin` carries.
    let (theta, d) = (Expr::zero(), Expr::zero());
    let mut value = |name: String, x: f64| {
        if numbers {
            decimal(x)
        } else {
            defaults.push((name.clone(), x));
            Expr::Param(name)
        }
    };
    let inertial = &j.inertial;
    let mass = value(format!("m{n}"), inertial.mass);
    let com =
        std::array::from_fn(|k| value(format!("c{}{n}", ["x", "y", "z"][k]), inertial.com[k]));
    let inertia = std::array::from_fn(|k| {
        let name = ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"][k];
        value(format!("{name}{n}"), inertial.inertia[k])
    });
    let origin = j
        .origin
        .iter()
        .map(|t| match *t {
            Transform::RotX(x) => Elementary::RotX(angle(x, snap)),
            Transform::RotY(x) => Elementary::RotY(angle(x, snap)),
            Transform::RotZ(x) => Elementary::RotZ(angle(x, snap)),
            Transform::Trans(p) => Elementary::Trans(p.map(decimal)),
        })
        .collect();
    JointSpec {
        kind: j.kind,
        theta,
        d,
        a: Expr::zero(),
        alpha: Expr::zero(),
        mass,
        com,
        inertia,
        viscous: None,
        coulomb: None,
        rotor: None,
        origin,
        axis: j.axis,
        limits: JointLimits {
            lower: j.limits.lower,
            upper: j.limits.upper,
            velocity: j.limits.velocity,
            effort: j.limits.effort,
        },
    }
}

/// The link's inertia entries as numbers, for the physical checks.
fn inertia_numbers(i: &urdf::Inertial) -> [Expr; 6] {
    i.inertia.map(decimal)
}

/// A number of the file as the shortest decimal that reads back as it (exactly the
/// `f64` where that decimal is too long for a ratio of `i128`).
pub(crate) fn decimal(x: f64) -> Expr {
    // `parse_decimal` reads unsigned decimals.
    let magnitude = Ratio::parse_decimal(&format!("{:e}", x.abs()));
    let r = magnitude
        .and_then(|r| if x < 0.0 { r.checked_neg() } else { Some(r) })
        .filter(|r| r.to_f64() == x)
        .or_else(|| Ratio::near_f64(x))
        .unwrap_or(Ratio::ZERO);
    Expr::Num(r)
}

/// An angle of the file: k·π/2 exactly when within rounding (4 ulp) or `snap` of it,
/// else the number.
pub(crate) fn angle(x: f64, snap: f64) -> Expr {
    let k = (x / std::f64::consts::FRAC_PI_2).round();
    let near = k * std::f64::consts::FRAC_PI_2;
    let rounding = 4.0 * f64::EPSILON * x.abs().max(1.0);
    if (x - near).abs() <= rounding.max(snap) && k.abs() < 1e6 {
        if k == 0.0 {
            return Expr::zero();
        }
        let half = Ratio::new(k as i128, 2).unwrap_or(Ratio::ZERO);
        return Expr::Mul(Box::new(Expr::Num(half)), Box::new(Expr::Pi));
    }
    decimal(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_their_shortest_decimals() {
        assert_eq!(decimal(0.333), Expr::Num(Ratio::new(333, 1000).unwrap()));
        assert_eq!(
            decimal(-1e-7),
            Expr::Num(Ratio::new(-1, 10_000_000).unwrap())
        );
        assert_eq!(decimal(0.0), Expr::zero());
    }

    #[test]
    // The literals are what files write, not stand-ins for the constants.
    #[allow(clippy::approx_constant)]
    fn right_angles_are_exact_within_rounding_or_snap() {
        let half_pi = |k: i128| {
            Expr::Mul(
                Box::new(Expr::Num(Ratio::new(k, 2).unwrap())),
                Box::new(Expr::Pi),
            )
        };
        assert_eq!(angle(1.5707963267948966, 0.0), half_pi(1));
        assert_eq!(angle(-3.141592653589793, 0.0), half_pi(-2));
        assert_eq!(angle(1.5708, 0.0), decimal(1.5708));
        assert_eq!(angle(1.5708, 1e-4), half_pi(1));
        assert_eq!(angle(1e-17, 0.0), Expr::zero());
        assert_eq!(angle(0.3, 0.0), decimal(0.3));
    }
}
