//! Validate, per link: a numeric inertia tensor must be one a rigid body can have —
//! positive semidefinite, and each diagonal entry at most the sum of the other two.
//! Each check needs the one before it to pass; the first that fails is reported.

use super::values::{as_number, show};
use super::ErrorList;
use crate::syntax::diagnostics::range_error;
use crate::syntax::spec::{Expr, Ratio};
use proc_macro2::Span;

/// The tensor's components in the order of `inertia: [..]`.
const COMPONENTS: [&str; 6] = ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"];
const AXES: [&str; 3] = ["x", "y", "z"];
const OPT_OUT: &str = "if the data set really is like this, add `unchecked: inertia` to the link (to the robot, for a URDF file)";

/// Checks link `n`'s tensor as far as its entries are numbers. `at` is where each
/// component is written, `whole` the whole tensor.
pub(super) fn check_inertia(
    n: usize,
    inertia: &[Expr; 6],
    at: &[(Span, Span); 6],
    whole: Span,
    errs: &mut ErrorList,
) {
    let exact: Vec<Option<Ratio>> = inertia.iter().map(as_number).collect();
    if negative_moments(n, &exact, at, errs) {
        return;
    }
    let (Some(xx), Some(yy), Some(zz)) = (exact[0], exact[1], exact[2]) else {
        return;
    };
    if triangle_violated(n, [xx, yy, zz], at, errs) {
        return;
    }
    let (Some(xy), Some(xz), Some(yz)) = (exact[3], exact[4], exact[5]) else {
        return;
    };
    let tensor = [xx, yy, zz, xy, xz, yz];
    if negative_minor(n, tensor, at, errs) {
        return;
    }
    negative_determinant(n, tensor, whole, errs);
}

/// Reports every negative moment on the diagonal; whether there was one.
fn negative_moments(
    n: usize,
    exact: &[Option<Ratio>],
    at: &[(Span, Span); 6],
    errs: &mut ErrorList,
) -> bool {
    let mut negative = false;
    for k in 0..3 {
        if let Some(r) = exact[k].filter(|r| r.num < 0) {
            negative = true;
            errs.add(range_error(
                at[k].0,
                at[k].1,
                format!(
                    "the inertia tensor of link {n} is not positive semidefinite: {} = {} < 0 \
                     (a moment of inertia cannot be negative); {OPT_OUT}",
                    COMPONENTS[k],
                    show(r)
                ),
            ));
        }
    }
    negative
}

/// Reports the first diagonal entry larger than the sum of the other two; whether
/// there was one.
fn triangle_violated(
    n: usize,
    diagonal: [Ratio; 3],
    at: &[(Span, Span); 6],
    errs: &mut ErrorList,
) -> bool {
    for (k, i, j) in [(0, 1, 2), (1, 0, 2), (2, 0, 1)] {
        let (lhs, a, b) = (diagonal[k], diagonal[i], diagonal[j]);
        let violated = match a.checked_add(b) {
            Some(s) => compare(lhs, s) == std::cmp::Ordering::Greater,
            None => lhs.to_f64() > a.to_f64() + b.to_f64(),
        };
        if violated {
            errs.add(range_error(
                at[k].0,
                at[k].1,
                format!(
                    "the inertia tensor of link {n} violates the triangle inequality {} ≤ {} + {}: \
                     {} > {} + {} (in a rigid body, {} = ∫({}² + {}²) dm never exceeds {} + {} = \
                     ∫({}² + 2{}² + {}²) dm); {OPT_OUT}",
                    COMPONENTS[k],
                    COMPONENTS[i],
                    COMPONENTS[j],
                    show(lhs),
                    show(a),
                    show(b),
                    COMPONENTS[k],
                    AXES[i],
                    AXES[j],
                    COMPONENTS[i],
                    COMPONENTS[j],
                    AXES[i],
                    AXES[k],
                    AXES[j]
                ),
            ));
            return true;
        }
    }
    false
}

/// Reports the first negative 2×2 principal minor (all of a positive-semidefinite
/// matrix's are non-negative); whether there was one.
fn negative_minor(
    n: usize,
    [xx, yy, zz, xy, xz, yz]: [Ratio; 6],
    at: &[(Span, Span); 6],
    errs: &mut ErrorList,
) -> bool {
    for (d1, d2, off, k) in [(xx, yy, xy, 3), (xx, zz, xz, 4), (yy, zz, yz, 5)] {
        let minor = minor2(d1, d2, off);
        if minor.is_some_and(|m| m.num < 0)
            || (minor.is_none() && d1.to_f64() * d2.to_f64() < off.to_f64().powi(2))
        {
            let (a, b) = match k {
                3 => ("Ixx", "Iyy"),
                4 => ("Ixx", "Izz"),
                _ => ("Iyy", "Izz"),
            };
            errs.add(range_error(
                at[k].0,
                at[k].1,
                format!(
                    "the inertia tensor of link {n} is not positive semidefinite: \
                     {a}·{b} − {}² = {}·{} − {}² = {} < 0; {OPT_OUT}",
                    COMPONENTS[k],
                    show(d1),
                    show(d2),
                    show(off),
                    minor.map(show).unwrap_or_else(|| format!(
                        "{}",
                        d1.to_f64() * d2.to_f64() - off.to_f64().powi(2)
                    ))
                ),
            ));
            return true;
        }
    }
    false
}

/// Reports a negative determinant (exact, or from the eigenvalues on overflow).
fn negative_determinant(n: usize, tensor: [Ratio; 6], whole: Span, errs: &mut ErrorList) {
    let [xx, yy, zz, xy, xz, yz] = tensor;
    let det = determinant(tensor);
    let negative = match det {
        Some(d) => d.num < 0,
        None => {
            let m = nalgebra::Matrix3::new(
                xx.to_f64(),
                xy.to_f64(),
                xz.to_f64(),
                xy.to_f64(),
                yy.to_f64(),
                yz.to_f64(),
                xz.to_f64(),
                yz.to_f64(),
                zz.to_f64(),
            );
            m.symmetric_eigenvalues().min() < -1e-12 * m.amax()
        }
    };
    if negative {
        errs.push(
            whole,
            format!(
                "the inertia tensor of link {n} is not positive semidefinite: its determinant is {} < 0; {OPT_OUT}",
                det.map(show).unwrap_or_else(|| "negative".into())
            ),
        );
    }
}

/// a against b, exactly unless the cross products overflow.
fn compare(a: Ratio, b: Ratio) -> std::cmp::Ordering {
    match (a.num.checked_mul(b.den), b.num.checked_mul(a.den)) {
        (Some(x), Some(y)) => x.cmp(&y),
        _ => a.to_f64().total_cmp(&b.to_f64()),
    }
}

/// d1·d2 − off², exactly (`None` on overflow).
fn minor2(d1: Ratio, d2: Ratio, off: Ratio) -> Option<Ratio> {
    d1.checked_mul(d2)?
        .checked_add(off.checked_mul(off)?.checked_neg()?)
}

/// det [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], exactly (`None` on overflow).
fn determinant([xx, yy, zz, xy, xz, yz]: [Ratio; 6]) -> Option<Ratio> {
    let m = |a: Ratio, b: Ratio| a.checked_mul(b);
    let t1 = m(xx, minor2(yy, zz, yz)?)?;
    let t2 = m(xy, m(xy, zz)?.checked_add(m(yz, xz)?.checked_neg()?)?)?;
    let t3 = m(xz, m(xy, yz)?.checked_add(m(yy, xz)?.checked_neg()?)?)?;
    t1.checked_add(t2.checked_neg()?)?.checked_add(t3)
}
