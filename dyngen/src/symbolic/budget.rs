//! The limits on a derivation ([`Budget`]): terms per polynomial, coefficients and
//! seconds, checked between the steps; and what a message says when one runs out,
//! including the constant angles that `snap` would make exact.

use super::ring::Poly;
use super::spec::{Elementary, Expr, RobotSpec};
use super::DeriveError;
use crate::model::{Convention, JointKind};
use std::sync::{Arc, Mutex};
use std::time::Instant;

/// Limits that keep a derivation bounded. The input sets them with
/// `budget: { terms: N, coefficients: N, seconds: S }`; the defaults pass every robot in
/// `robots` with a wide margin.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// Most terms any single polynomial (T, an entry of M, C, c or τ) may have.
    pub max_terms: usize,
    /// Most dynamic coefficients.
    pub max_coefficients: usize,
    /// Most seconds the derivation itself may take (waiting for the lock not counted).
    /// Checked between steps; a single step that runs on is stopped a little later
    /// (5 s or a tenth of the budget, whichever is more) by the session's watchdog.
    pub max_seconds: f64,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            max_terms: 2_000_000,
            max_coefficients: 4096,
            max_seconds: 120.0,
        }
    }
}

thread_local! {
    /// On the worker thread: when the running derivation started, and where [`check`]
    /// reports the last step it passed (read by `derive` when the watchdog fires).
    pub(super) static RUNNING: std::cell::RefCell<Option<(Instant, Arc<Mutex<String>>)>> =
        const { std::cell::RefCell::new(None) };
}

/// What to do when time runs out.
pub(super) const TIME_HINT: &str = "simplify the model (fewer symbolic parameters, numeric \
     values where known) or raise `budget: { seconds: N }`, and make sure the macro is built \
     optimised (`[profile.dev.build-override] opt-level = 3`)";

/// Stops the derivation when `p` (named `what`) has more terms than the budget allows
/// or the time budget has run out; records `what` as the last step passed.
pub(super) fn check(what: &str, p: &Poly, budget: &Budget) -> Result<(), DeriveError> {
    let terms = p.nterms();
    let elapsed = RUNNING.with(|r| {
        r.borrow().as_ref().map(|(start, progress)| {
            if let Ok(mut s) = progress.lock() {
                *s = format!("{what} ({terms} terms)");
            }
            start.elapsed()
        })
    });
    if terms > budget.max_terms {
        return Err(DeriveError::TooLarge(format!(
            "{what} has {terms} terms, over the budget of {} terms; simplify the model \
             (fewer symbolic parameters, numeric values where known) or raise \
             `budget: {{ terms: N }}`",
            budget.max_terms
        )));
    }
    if elapsed.is_some_and(|t| t.as_secs_f64() >= budget.max_seconds) {
        return Err(DeriveError::TooLarge(format!(
            "the time budget of {} s ran out at {what} ({terms} terms); {TIME_HINT}",
            budget.max_seconds
        )));
    }
    Ok(())
}

/// How far from a multiple of π/2 a constant angle may be for [`snap_advice`] to name
/// it (rad): what a file's `1.5708` or `3.14159` is off.
const NEAR: f64 = 1e-4;

/// Where constant angles lie within [`NEAR`] of a multiple of π/2 without being one
/// (each such angle makes every rotation through it a product of generic numbers, and
/// the expanded derivation grows with their product): the advice that names them and
/// the `snap` tolerance (URDF) or the exact form (DH) that would make them right angles.
/// Empty when there are none.
pub(super) fn snap_advice(spec: &RobotSpec) -> String {
    let mut near: Vec<(String, f64, f64)> = Vec::new();
    let mut look = |what: String, e: &Expr| {
        let Some((r, p)) = e.as_rational_plus_pi() else {
            return;
        };
        let x = p.to_f64().mul_add(std::f64::consts::PI, r.to_f64());
        let off =
            (x - (x / std::f64::consts::FRAC_PI_2).round() * std::f64::consts::FRAC_PI_2).abs();
        if off > 0.0 && off <= NEAR {
            near.push((what, x, off));
        }
    };
    for (i, j) in spec.joints.iter().enumerate() {
        if spec.convention == Convention::General {
            for t in &j.origin {
                if let Elementary::RotX(e) | Elementary::RotY(e) | Elementary::RotZ(e) = t {
                    look(format!("joint {}'s origin", i + 1), e);
                }
            }
        } else {
            look(format!("alpha of joint {}", i + 1), &j.alpha);
            if j.kind == JointKind::Prismatic {
                look(format!("theta of joint {}", i + 1), &j.theta);
            }
        }
    }
    if near.is_empty() {
        return String::new();
    }
    let largest = near.iter().map(|n| n.2).fold(0.0, f64::max);
    let listed: Vec<String> = near
        .iter()
        .take(6)
        .map(|(what, x, off)| format!("{what}: {x} ({off:.1e} rad off)"))
        .collect();
    let more = match near.len() {
        n if n > 6 => format!(" and {} more", n - 6),
        _ => String::new(),
    };
    let angles = format!(
        "{} constant angles lie within {NEAR:e} rad of a multiple of π/2 without being one \
         ({}{more}), which makes the derivation much larger",
        near.len(),
        listed.join("; ")
    );
    if spec.convention == Convention::General {
        format!(
            "; {angles}: `snap: {}` makes them exact right angles, turning each of these \
             frames by at most that angle (the model then differs from the file's by that \
             much)",
            round_up(largest)
        )
    } else {
        format!("; {angles}: write them exactly (`90deg`, `pi/2`) if that is what they are")
    }
}

/// `x` rounded up to one significant digit, past `x` (so a tolerance covers it).
fn round_up(x: f64) -> String {
    let e = x.log10().floor();
    let unit = 10f64.powf(e);
    let digit = (x / unit * (1.0 + 1e-9)).ceil();
    let (digit, e) = if digit >= 10.0 {
        (1.0, e + 1.0)
    } else {
        (digit, e)
    };
    format!("{digit}e{e}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angles_near_right_angles_are_named() {
        let spec = crate::syntax::parse_str(
            "robot Arm {
                joints: [
                    revolute { theta: q1, d: 0.1, a: 0, alpha: 1.5708 },
                    revolute { theta: q2, d: 0, a: 0.3, alpha: -90deg },
                    prismatic { theta: 3.14159, d: q3, a: 0, alpha: 0.3 },
                ],
                links: [{}, {}, {}],
            }",
        )
        .expect("valid")
        .spec;
        let advice = snap_advice(&spec);
        assert!(advice.contains("2 constant angles"), "{advice}");
        assert!(
            advice.contains("alpha of joint 1: 1.5708 (3.7e-6 rad off)"),
            "{advice}"
        );
        assert!(
            advice.contains("theta of joint 3: 3.14159 (2.7e-6 rad off)"),
            "{advice}"
        );
        assert!(advice.contains("write them exactly"), "{advice}");
        // Exact right angles and generic ones (0.3 rad) are not named.
        assert!(
            !advice.contains("joint 2") && !advice.contains("0.3"),
            "{advice}"
        );
        let exact = crate::syntax::parse_str(
            "robot Arm { joints: [revolute { theta: q1, d: 0, a: 1, alpha: 90deg }], links: [{}] }",
        )
        .expect("valid")
        .spec;
        assert_eq!(snap_advice(&exact), "");
    }

    #[test]
    fn tolerances_cover_the_angles() {
        assert_eq!(round_up(7.3e-6), "8e-6");
        assert_eq!(round_up(2.65e-6), "3e-6");
        assert_eq!(round_up(9.7e-5), "1e-4");
        assert_eq!(round_up(1e-5), "2e-5");
    }
}
