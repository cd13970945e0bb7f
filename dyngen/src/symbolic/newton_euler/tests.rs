//! The composite-rigid-body programs against [`crate::numeric`], on small arms in
//! both DH conventions with symbolic lengths, masses and inertias: M against the
//! numeric CRBA, and the forward-dynamics program's M and C q̇ + g against the
//! numeric ones and, solved for q̈, against the q̈ that inverse dynamics was given.

use super::{forward_program, mass_program};
use crate::model::JointKind;
use crate::numeric;
use crate::symbolic::optimize::Program;
use crate::symbolic::ring::Poly;
use crate::symbolic::setup;
use crate::symbolic::spec::RobotSpec;
use crate::symbolic::verify::{coefficient_values, numeric_model};
use crate::symbolic::{derive, session, Budget, Derivation};
use nalgebra::{DMatrix, DVector};

/// Standard DH: an RPR arm with a twist, an offset on θ₁ and a rotor on joint 3.
const STANDARD: &str = "
    robot Standard {
        gravity: [0, -g0, 0],
        joints: [
            revolute { theta: q1 + 0.3, d: d1, a: l1, alpha: 55deg },
            prismatic { theta: 0, d: q2, a: 0, alpha: -90deg },
            revolute { theta: q3, d: 0, a: l3, alpha: 0, rotor: jm3 },
        ],
        links: [{}, {}, {}],
    }";

/// Modified DH: an RRPR arm with a constant θ on the prismatic joint and a rotor on
/// joint 1.
const MODIFIED: &str = "
    robot Modified {
        convention: modified,
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1, d: d1, a: 0, alpha: 0, rotor: jm1 },
            revolute { theta: q2, d: 0, a: l1, alpha: 90deg },
            prismatic { theta: 20deg, d: q3, a: l2, alpha: -90deg },
            revolute { theta: q4, d: d4, a: 0, alpha: 90deg },
        ],
    }";

/// Largest error allowed, relative to the largest entry compared.
const TOLERANCE: f64 = 1e-9;

/// The arm's derivation and its composite programs: M, and M then C q̇ + g.
fn composite_programs(source: &str) -> (Derivation, Program, Program) {
    let spec = crate::syntax::parse_str(source).expect("valid").spec;
    let d = derive(&spec, Budget::default()).expect("derives");
    let definitions = d.coefficients[..d.k_dynamics].to_vec();
    let a_start = d.a_start();
    let (mass, forward) = session::with_symbolica(move || {
        let setup = setup::setup(&spec).expect("sets up");
        let l = &setup.layout;
        // a_k = Σ c ν over the parameter ("tail") variables, which follow the joints'.
        let coefficients: Vec<Poly> = definitions
            .iter()
            .map(|a| {
                a.terms.iter().fold(l.zero(), |sum, t| {
                    let term = t
                        .vars
                        .iter()
                        .fold(l.rational(t.coeff.num, t.coeff.den), |product, &(v, e)| {
                            (0..e).fold(product, |p, _| &p * &l.var(l.tail + v))
                        });
                    &sum + &term
                })
            })
            .collect();
        (
            mass_program(&setup, &coefficients, a_start).expect("composite M"),
            forward_program(&setup, &coefficients, a_start).expect("forward program"),
        )
    })
    .expect("a Symbolica session");
    (d, mass, forward)
}

/// Parameter i's value: spread over [0.5, 1.5), deterministic.
fn parameter_values(spec: &RobotSpec) -> Vec<(String, f64)> {
    spec.parameters()
        .into_iter()
        .enumerate()
        .map(|(i, p)| (p, 0.5 + ((i + 1) as f64 * 0.618_034).fract()))
        .collect()
}

/// State k: q, q̇, q̈ spread over (−1.5, 1.5) (prismatic positions halved).
fn state(d: &Derivation, k: usize) -> [Vec<f64>; 3] {
    let n = d.joint_count();
    let spread = |i: usize| 3.0 * (((k * 3 * n + i) as f64 + 0.5) * 0.754_877_666).fract() - 1.5;
    let q = (0..n)
        .map(|i| match d.kinds[i] {
            JointKind::Revolute => spread(i),
            JointKind::Prismatic => 0.5 * spread(i),
        })
        .collect();
    [
        q,
        (0..n).map(|i| spread(n + i)).collect(),
        (0..n).map(|i| spread(2 * n + i)).collect(),
    ]
}

/// The stage-2 variables: s_i, c_i (of q_i plus an absorbed offset), q_i, q̇_i, q̈_i,
/// sign q̇_i, then a.
fn variables(d: &Derivation, [q, qd, qdd]: &[Vec<f64>; 3], a: &[f64]) -> Vec<f64> {
    let n = d.joint_count();
    let mut v = vec![0.0; d.a_start() + a.len()];
    for i in 0..n {
        let angle = q[i] + d.absorbed_offset(i).unwrap_or(0.0);
        v[i] = angle.sin();
        v[n + i] = angle.cos();
        v[2 * n + i] = q[i];
        v[3 * n + i] = qd[i];
        v[4 * n + i] = qdd[i];
        v[5 * n + i] = qd[i].signum();
    }
    v[d.a_start()..].copy_from_slice(a);
    v
}

/// Every entry of `got` within [`TOLERANCE`] of `expected`'s largest.
fn assert_close(what: &str, got: &[f64], expected: &[f64]) {
    assert_eq!(got.len(), expected.len(), "{what}");
    let scale = expected.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(scale > 1e-3, "{what}: a vanishing reference");
    for (k, (g, e)) in got.iter().zip(expected).enumerate() {
        assert!(
            (g - e).abs() <= TOLERANCE * scale,
            "{what}[{k}]: {g} against {e}"
        );
    }
}

/// The programs at four states against the numeric algorithms.
fn check_against_numeric(source: &str) {
    let (d, mass, forward) = composite_programs(source);
    let values = parameter_values(&d.spec);
    let value = |p: &str| {
        values
            .iter()
            .find(|(name, _)| name == p)
            .map_or(0.0, |v| v.1)
    };
    let model = numeric_model(&d.spec, &value);
    let a = coefficient_values(&d, &value);
    let n = d.joint_count();
    for k in 0..4 {
        let s = state(&d, k);
        let [q, qd, qdd] = &s;
        let vars = variables(&d, &s, &a);
        let mut m = numeric::mass_matrix_crba(&model, q).expect("CRBA");
        for (i, link) in model.links.iter().enumerate() {
            m[(i, i)] += link.rotor_inertia;
        }
        let m_rows: Vec<f64> = (0..n * n).map(|e| m[(e / n, e % n)]).collect();
        assert_close("M", &mass.eval(&vars), &m_rows);
        let out = forward.eval(&vars);
        assert_close("M (forward program)", &out[..n * n], &m_rows);
        let coriolis = numeric::coriolis_vector(&model, q, qd).expect("C q̇");
        let gravity = numeric::gravity(&model, q).expect("g");
        let bias: Vec<f64> = coriolis.iter().zip(&gravity).map(|(c, g)| c + g).collect();
        assert_close("C q̇ + g (forward program)", &out[n * n..], &bias);
        // q̈ = M⁻¹(τ − C q̇ − g) from the program's M and C q̇ + g, with τ that of q̈.
        let tau = numeric::inverse_dynamics(&model, q, qd, qdd).expect("τ");
        let tau = DVector::from_iterator(n, tau.iter().zip(&out[n * n..]).map(|(t, b)| t - b));
        let solved = DMatrix::from_row_slice(n, n, &out[..n * n])
            .lu()
            .solve(&tau)
            .expect("M invertible");
        assert_close("q̈ (forward dynamics)", solved.as_slice(), qdd);
    }
}

#[test]
fn composite_programs_match_numeric_in_standard_dh() {
    check_against_numeric(STANDARD);
}

#[test]
fn composite_programs_match_numeric_in_modified_dh() {
    check_against_numeric(MODIFIED);
}
