//! Operation counts per generated function, for the `OPERATIONS` and
//! `OPERATION_COUNTS` constants: the expanded entries evaluated term by term against
//! the emitted programs (τ: the joint M, c, g program plus the M q̈ assembly, unless
//! the Newton–Euler form gives τ directly).

use super::super::optimize::{Op, Program, Slot};
use super::super::{Derivation, InverseDynamics, PolyData, Term};
use super::derivatives::d_dvar;
use super::functions::expanded_regressor_entries;
use crate::model::JointKind;
use std::collections::BTreeSet;

/// One row: the function's name, then `[multiplications, additions, divisions,
/// sin_cos calls]` expanded and emitted.
pub(super) type Row = (&'static str, [usize; 4], [usize; 4]);

/// A function's name, its expanded (mul, add), its emitted program and the (mul, add)
/// it does outside that program.
type Measured<'p> = (&'static str, (usize, usize), &'p Program, (usize, usize));

/// The rows of `mass_matrix`, `coriolis_matrix`, `coriolis_vector`, `gravity`,
/// `inverse_dynamics`, `nonlinear_effects` and, in the Newton–Euler form, `regressor`.
pub(super) fn table(d: &Derivation) -> Vec<Row> {
    let n = d.joint_count();
    let pr = &d.programs;
    let direct = matches!(pr.inverse_dynamics, InverseDynamics::Direct(_));
    let tau_extra = if direct { (0, 0) } else { (n * n, n * n + n) };
    let friction_counts = {
        let (m, a) = naive_counts(&d.friction);
        let entries = d.friction.iter().filter(|f| !f.terms.is_empty()).count();
        (m, a + entries)
    };
    let mut rows: Vec<Measured> = vec![
        ("mass_matrix", naive_counts(&d.mass), &pr.mass, (0, 0)),
        (
            "coriolis_matrix",
            naive_counts(&d.coriolis),
            &pr.coriolis,
            (0, 0),
        ),
        (
            "coriolis_vector",
            naive_counts(&d.coriolis_vector),
            &pr.coriolis_vector,
            (0, 0),
        ),
        ("gravity", naive_counts(&d.gravity), &pr.gravity, (0, 0)),
        (
            "inverse_dynamics",
            naive_counts(&d.tau),
            pr.inverse_dynamics.program(),
            if direct { friction_counts } else { tau_extra },
        ),
    ];
    let nle_expanded = {
        let (cm, ca) = naive_counts(&d.coriolis_vector);
        let (gm, ga) = naive_counts(&d.gravity);
        (cm + gm, ca + ga + n)
    };
    rows.push((
        "nonlinear_effects",
        nle_expanded,
        &pr.nonlinear_effects,
        (0, 0),
    ));
    if let Some(reg) = &pr.regressor {
        let y = expanded_regressor_entries(d);
        rows.push(("regressor", naive_counts(&y), reg, friction_counts));
    }
    if let Some(dp) = &pr.derivatives {
        let (jac, hessian) = expanded_derivatives(d);
        rows.push((
            "inverse_dynamics_with_derivatives",
            naive_counts(&jac),
            &dp.inverse,
            friction_counts,
        ));
        rows.push((
            "gravity_derivative",
            naive_counts(&hessian),
            &dp.gravity,
            (0, 0),
        ));
    }
    rows.iter()
        .map(|(name, (bm, ba), prog, (em, ea))| {
            let c = prog.counts();
            let joints = sin_cos_joints(d, prog);
            let sc = joints.len();
            // q_i + offset before the sine and cosine of an absorbed offset's joint.
            let shifts = joints
                .iter()
                .filter(|&&j| d.absorbed_offset(j).is_some())
                .count();
            (
                *name,
                [*bm, *ba, 0, sc],
                [c.mul + em, c.add + ea + shifts, c.div, sc],
            )
        })
        .collect()
}

/// The expanded entries of (τ, ∂τ/∂q, ∂τ/∂q̇) and of ∂g/∂q, differentiated term by
/// term (before the reduction by s² + c² = 1, so a little longer than reduced).
fn expanded_derivatives(d: &Derivation) -> (Vec<PolyData>, Vec<PolyData>) {
    let n = d.joint_count();
    let along_q = |p: &PolyData, j: usize| -> PolyData {
        match d.kinds[j] {
            JointKind::Prismatic => d_dvar(p, 2 * n + j),
            JointKind::Revolute => {
                // ∂/∂q_j = c_j ∂/∂s_j − s_j ∂/∂c_j.
                let mut terms = times(d_dvar(p, j), n + j, false);
                terms.extend(times(d_dvar(p, n + j), j, true));
                PolyData { terms }
            }
        }
    };
    let mut jac = d.tau.clone();
    for t in &d.tau {
        jac.extend((0..n).map(|j| along_q(t, j)));
        jac.extend((0..n).map(|j| d_dvar(t, 3 * n + j)));
    }
    let hessian = d
        .gravity
        .iter()
        .flat_map(|g| (0..n).map(move |j| (g, j)))
        .map(|(g, j)| along_q(g, j))
        .collect();
    (jac, hessian)
}

/// The terms of `p`, each times x_v (negated if `minus`).
fn times(p: PolyData, v: usize, minus: bool) -> Vec<Term> {
    p.terms
        .into_iter()
        .map(|mut t| {
            match t.vars.iter().position(|(x, _)| *x >= v) {
                Some(at) if t.vars[at].0 == v => t.vars[at].1 += 1,
                Some(at) => t.vars.insert(at, (v, 1)),
                None => t.vars.push((v, 1)),
            }
            if minus {
                t.coeff = t.coeff.checked_neg().unwrap_or(t.coeff);
            }
            t
        })
        .collect()
}

/// The number of revolute joints (one `sin_cos` each).
pub(super) fn sin_cos_calls(d: &Derivation) -> usize {
    (0..d.joint_count())
        .filter(|&i| d.kinds[i] == JointKind::Revolute)
        .count()
}

/// The joints whose sine or cosine the program reads (the prologue evaluates exactly
/// those).
fn sin_cos_joints(d: &Derivation, prog: &Program) -> BTreeSet<usize> {
    let n = d.joint_count();
    let mut joints = BTreeSet::new();
    for ins in &prog.instrs {
        let mut look = |s: &Slot| {
            if let Slot::Var(v) = s {
                if *v < 2 * n {
                    joints.insert(v % n);
                }
            }
        };
        match &ins.op {
            Op::Add(v) | Op::Mul(v) => v.iter().for_each(&mut look),
            Op::Pow(a, _) | Op::Neg(a) | Op::Assign(a) => look(a),
            Op::Sub(a, b) => {
                look(a);
                look(b);
            }
        }
    }
    joints
}

/// Operation counts of evaluating `polys` term by term, with no sharing:
/// (multiplications, additions).
fn naive_counts(polys: &[PolyData]) -> (usize, usize) {
    let (mut mul, mut add) = (0, 0);
    for p in polys {
        add += p.terms.len().saturating_sub(1);
        for t in &p.terms {
            let deg: usize = t.vars.iter().map(|(_, e)| *e as usize).sum();
            let coeff = t.coeff.num.abs() != 1 || t.coeff.den != 1;
            mul += deg.saturating_sub(1) + usize::from(coeff && deg > 0);
        }
    }
    (mul, add)
}
