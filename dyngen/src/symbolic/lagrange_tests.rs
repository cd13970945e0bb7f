//! Unit tests of the Lagrangian terms: the planar 2R arm's M and g against the
//! textbook closed forms (docs/derivation.md), a pendulum's g, T = ½ q̇ᵀ M q̇, the
//! skew symmetry of Ṁ − 2C, and M, g and C q̇ of a spatial arm with numbers against
//! `dyngen::numeric` at random states.

use super::*;
use crate::model::{JointKind, Link, Model};
use crate::numeric;
use crate::symbolic::setup::{setup, Setup, TailVar};
use crate::symbolic::test_arms::PLANAR_2R;
use crate::symbolic::{kinematics, session};
use crate::test_kit::{random_inertia, relative_error, SplitMix64};

/// Symbolica allows one thread at a time: each test runs inside the session.
fn in_session(f: impl FnOnce() + Send + 'static) {
    session::with_symbolica(f).expect("the Symbolica session");
}

/// The stage-1 setup of a description, with its T, U, M (row-major) and g.
struct Terms {
    setup: Setup,
    kinetic: Poly,
    mass: Vec<Poly>,
    gravity: Vec<Poly>,
}

fn terms(text: &str) -> Terms {
    let spec = crate::syntax::parse_str(text)
        .expect("a valid description")
        .spec;
    let setup = setup(&spec).expect("the setup");
    let l = &setup.layout;
    let motion = kinematics::moving_frames(l, &setup.joints, setup.convention);
    let kinetic = kinetic_energy(l, &setup.joints, &motion);
    let potential = potential_energy(l, &setup.joints, &motion, &setup.gravity);
    let mass = mass_matrix(l, &kinetic);
    let gravity = gravity(l, &potential);
    Terms {
        setup,
        kinetic,
        mass,
        gravity,
    }
}

/// The tail variable of parameter `name`.
fn parameter(s: &Setup, name: &str) -> Poly {
    let k = s
        .tail
        .iter()
        .position(|t| *t == TailVar::Param(name.into()))
        .unwrap_or_else(|| panic!("no parameter {name}"));
    s.layout.var(s.layout.tail + k)
}

/// M₁₁ = I_zz1 + m₁d₁² + I_zz2 + m₂(l₁² + d₂² + 2l₁d₂c₂), M₁₂ = M₂₁ = I_zz2 +
/// m₂(d₂² + l₁d₂c₂), M₂₂ = I_zz2 + m₂d₂²: the textbook's M, polynomial for polynomial.
#[test]
fn planar_2r_mass_matrix_is_the_textbook_closed_form() {
    in_session(|| {
        let t = terms(PLANAR_2R);
        let (s, l) = (&t.setup, &t.setup.layout);
        let p = |name: &str| parameter(s, name);
        let (l1, d1, d2, m1, m2) = (p("l1"), p("d1"), p("d2"), p("m1"), p("m2"));
        let (izz1, izz2) = (p("Izz1"), p("Izz2"));
        let c2 = l.var(l.cos_index(1));
        let two = l.rational(2, 1);
        let m22 = &izz2 + &(&m2 * &(&d2 * &d2));
        let m12 = &m22 + &(&(&(&m2 * &l1) * &d2) * &c2);
        let m11 = &(&(&(&izz1 + &(&m1 * &(&d1 * &d1))) + &m22) + &(&m2 * &(&l1 * &l1)))
            + &(&(&(&(&two * &m2) * &l1) * &d2) * &c2);
        assert_eq!(t.mass, vec![m11, m12.clone(), m12, m22]);
    });
}

/// g₁ = g₀(m₁d₁ + m₂l₁) c₁ + g₀m₂d₂ c₁₂ and g₂ = g₀m₂d₂ c₁₂, c₁₂ = c₁c₂ − s₁s₂.
#[test]
fn planar_2r_gravity_is_the_textbook_closed_form() {
    in_session(|| {
        let t = terms(PLANAR_2R);
        let (s, l) = (&t.setup, &t.setup.layout);
        let p = |name: &str| parameter(s, name);
        let (g0, l1, d1, d2, m1, m2) = (p("g0"), p("l1"), p("d1"), p("d2"), p("m1"), p("m2"));
        let (s1, c1, s2, c2) = (
            l.var(l.sin_index(0)),
            l.var(l.cos_index(0)),
            l.var(l.sin_index(1)),
            l.var(l.cos_index(1)),
        );
        let c12 = &(&c1 * &c2) - &(&s1 * &s2);
        let g2 = &(&(&g0 * &m2) * &d2) * &c12;
        let g1 = &(&(&g0 * &(&(&m1 * &d1) + &(&m2 * &l1))) * &c1) + &g2;
        assert_eq!(t.gravity, vec![g1, g2]);
    });
}

/// A pendulum, a point mass m at the end of a link of length l under gravity g along
/// −y₀: M = m l², g(q) = m g l c₁.
#[test]
fn pendulum_gravity_is_m_g_l_cos_q() {
    in_session(|| {
        let t = terms(
            "robot Pendulum {
                gravity: [0, -g, 0],
                joints: [revolute { theta: q1, d: 0, a: l, alpha: 0 }],
                links: [{ mass: m, com: [0, 0, 0], inertia: diag(0, 0, 0) }],
            }",
        );
        let (s, l) = (&t.setup, &t.setup.layout);
        let (g, len, m) = (parameter(s, "g"), parameter(s, "l"), parameter(s, "m"));
        assert_eq!(t.mass, vec![&m * &(&len * &len)]);
        assert_eq!(
            t.gravity,
            vec![&(&(&m * &g) * &len) * &l.var(l.cos_index(0))]
        );
    });
}

/// A spatial arm R P R with twists, a joint offset, off-axis centres of mass and full
/// symbolic inertia tensors.
const SPATIAL_RPR: &str = "
    robot Rpr {
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1, d: d1, a: a1, alpha: 90deg },
            prismatic { theta: 0.4, d: q2, a: a2, alpha: -90deg },
            revolute { theta: q3 + 0.2, d: 0, a: a3, alpha: 0.3 },
        ],
        links: [{}, {}, {}],
    }";

/// T = ½ q̇ᵀ M q̇ exactly (T is a quadratic form in q̇), M is symmetric and free of q̇,
/// and Ṁ − 2C is skew-symmetric (C from the Christoffel symbols), as polynomials.
#[test]
fn the_kinetic_energy_is_the_quadratic_form_of_m_and_m_dot_minus_2c_is_skew() {
    in_session(|| {
        for text in [PLANAR_2R, SPATIAL_RPR] {
            let t = terms(text);
            let l = &t.setup.layout;
            let n = l.n;
            let qd = |i: usize| l.var(l.velocity_index(i));
            let mut quadratic = l.zero();
            for j in 0..n {
                for k in 0..n {
                    let m = &t.mass[j * n + k];
                    assert_eq!(*m, t.mass[k * n + j], "M symmetric");
                    assert!(
                        (0..n).all(|i| m.derivative(l.velocity_index(i)).is_zero()),
                        "M free of q̇"
                    );
                    quadratic = &quadratic + &(&(m * &qd(j)) * &qd(k));
                }
            }
            assert_eq!(l.reduce(&(&quadratic * &l.rational(1, 2))), t.kinetic);
            let c = christoffel_coriolis(l, &t.mass);
            let m_dot = |a: usize, b: usize| {
                (0..n).fold(l.zero(), |sum, i| {
                    &sum + &(&l.d_dq(&t.mass[a * n + b], i) * &qd(i))
                })
            };
            let two = l.rational(2, 1);
            for j in 0..n {
                for k in 0..n {
                    let njk = &m_dot(j, k) - &(&two * &c[j * n + k]);
                    let nkj = &m_dot(k, j) - &(&two * &c[k * n + j]);
                    assert!(l.reduce(&(&njk + &nkj)).is_zero(), "N + Nᵀ at ({j}, {k})");
                }
            }
        }
    });
}

/// The value of `p` at joint positions `q` and rates `qd` (sin and cos of revolute
/// joints, prismatic q), for a layout with no tail (a description with numbers only).
fn evaluate(p: &Poly, l: &Layout, q: &[f64], qd: &[f64]) -> f64 {
    assert_eq!(l.tail, l.nvars(), "a description with numbers only");
    let mut values = vec![0.0; l.nvars()];
    for i in 0..l.n {
        values[l.sin_index(i)] = q[i].sin();
        values[l.cos_index(i)] = q[i].cos();
        values[l.position_index(i)] = q[i];
        values[l.velocity_index(i)] = qd[i];
    }
    p.into_iter()
        .map(|t| {
            t.exponents
                .iter()
                .zip(&values)
                .fold(t.coefficient.to_f64(), |x, (e, v)| {
                    x * v.powi(i32::from(*e))
                })
        })
        .sum()
}

/// A random arm R P R R with numbers (twists, a prismatic joint's constant angle,
/// off-axis centres of mass, full inertia tensors, tilted gravity): its description
/// and the same arm as a [`Model`].
fn random_arm(rng: &mut SplitMix64) -> (String, Model) {
    let kinds = [
        JointKind::Revolute,
        JointKind::Prismatic,
        JointKind::Revolute,
        JointKind::Revolute,
    ];
    let mut joints = Vec::new();
    let mut rows = Vec::new();
    let mut links = Vec::new();
    let number = |x: f64| format!("{x:.17}");
    for kind in kinds {
        let (theta, d, a, alpha) = (
            rng.uniform(-1.5, 1.5),
            rng.uniform(0.05, 0.4),
            rng.uniform(-0.3, 0.3),
            rng.uniform(-3.0, 3.0),
        );
        let (mass, com, inertia) = (
            rng.uniform(0.5, 3.0),
            [0; 3].map(|_| rng.uniform(-0.2, 0.2)),
            random_inertia(rng),
        );
        // A revolute joint's angle is q_i alone (an offset would be absorbed into
        // s_i, c_i); a prismatic joint's length is q_i + d.
        let i = joints.len() + 1;
        let (keyword, theta_slot, d_slot) = match kind {
            JointKind::Revolute => ("revolute", format!("q{i}"), number(d)),
            JointKind::Prismatic => ("prismatic", number(theta), format!("q{i} + {}", number(d))),
        };
        let theta = if kind == JointKind::Revolute {
            0.0
        } else {
            theta
        };
        joints.push(format!(
            "{keyword} {{ theta: {theta_slot}, d: {d_slot}, a: {}, alpha: {} }}",
            number(a),
            number(alpha)
        ));
        rows.push(format!(
            "{{ mass: {}, com: [{}], inertia: [{}] }}",
            number(mass),
            com.map(number).join(", "),
            inertia.map(number).join(", ")
        ));
        links.push(Link {
            kind,
            theta,
            d,
            a,
            alpha,
            mass,
            com,
            inertia,
            ..Default::default()
        });
    }
    let text = format!(
        "robot Random {{ gravity: [0.3, -0.2, -9.81], joints: [{}], links: [{}] }}",
        joints.join(", "),
        rows.join(", ")
    );
    let model = Model {
        links,
        gravity: [0.3, -0.2, -9.81],
        ..Default::default()
    };
    (text, model)
}

/// M, g and C q̇ of random spatial arms with numbers, evaluated at random states,
/// against `dyngen::numeric` (CRBA for M, RNEA for g and C q̇) to 1e-12 of the
/// largest entry.
#[test]
fn m_g_and_c_agree_with_the_numeric_reference_at_random_states() {
    in_session(|| {
        let mut rng = SplitMix64(0x1A6_4A76E);
        for _ in 0..3 {
            let (text, model) = random_arm(&mut rng);
            let t = terms(&text);
            let l = &t.setup.layout;
            let n = l.n;
            let c = christoffel_coriolis(l, &t.mass);
            for _ in 0..10 {
                let kinds: Vec<JointKind> = model.links.iter().map(|k| k.kind).collect();
                let [q, qd, _] = rng.state::<4>(&kinds, (-0.5, 0.5));
                let (q, qd) = (q.as_slice(), qd.as_slice());
                let m: Vec<f64> = t.mass.iter().map(|e| evaluate(e, l, q, qd)).collect();
                let m_ref = numeric::mass_matrix(&model, q)
                    .expect("lengths")
                    .transpose();
                assert!(
                    relative_error(&m, m_ref.as_slice(), 0.0) <= 1e-12,
                    "M of {text}"
                );
                let g: Vec<f64> = t.gravity.iter().map(|e| evaluate(e, l, q, qd)).collect();
                let g_ref = numeric::gravity(&model, q).expect("lengths");
                assert!(relative_error(&g, &g_ref, 0.0) <= 1e-12, "g of {text}");
                let cqd: Vec<f64> = (0..n)
                    .map(|k| {
                        (0..n)
                            .map(|j| evaluate(&c[k * n + j], l, q, qd) * qd[j])
                            .sum()
                    })
                    .collect();
                let cqd_ref = numeric::coriolis_vector(&model, q, qd).expect("lengths");
                assert!(
                    relative_error(&cqd, &cqd_ref, 0.0) <= 1e-12,
                    "C q̇ of {text}"
                );
            }
        }
    });
}
