//! The emitted derivative functions (`derivatives: true`) of every robot in `robots`,
//! against three independent references: forward-mode dual numbers through the
//! generated generic τ, g and forward dynamics (one direction per call), central
//! differences of `dyngen::numeric` (which shares no code with the symbolic path), and
//! Pinocchio's analytical derivatives (`computeRNEADerivatives`,
//! `computeABADerivatives`, `computeGeneralizedGravityDerivatives`): for the URDF arms
//! from `tests/data/<arm>_pinocchio.json` (written by `tests/data/pinocchio_urdf.py`),
//! for the DH arms from `tests/data/<arm>_pinocchio_dh.json` (written by
//! `tests/data/pinocchio_dh.py` from Pinocchio models built from the DH tables).
//! Identities: ∂g/∂q symmetric (as the dual numbers compute it, column by column),
//! ∂τ/∂q̇ = 0 at q̇ = 0 without friction, M ∂q̈/∂τ = 1.

use dyngen::{Derivatives, Dynamics};
use dyngen_tests::dual::Dual;
use dyngen_tests::*;
use nalgebra::{SMatrix, SVector};

/// Worst |x − y| / max(1, max |y|) over the entries: the relative error with floor 1.
fn rel<const R: usize, const C: usize>(x: &SMatrix<f64, R, C>, y: &SMatrix<f64, R, C>) -> f64 {
    relative_error(x.as_slice(), y.as_slice(), 1.0)
}

/// v with direction `i` seeded (derivative 1 there) where `seed`, else constant.
fn seeded<const N: usize>(v: &SVector<f64, N>, seed: Option<usize>) -> SVector<Dual<1>, N> {
    SVector::from_fn(|k, _| {
        if Some(k) == seed {
            Dual::variable(v[k], 0)
        } else {
            Dual::constant(v[k])
        }
    })
}

/// The Jacobian whose column j is the dual part of `f` with input j seeded.
fn jacobian<const N: usize>(f: impl Fn(usize) -> SVector<Dual<1>, N>) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for c in 0..N {
        let y = f(c);
        for r in 0..N {
            j[(r, c)] = y[r].eps[0];
        }
    }
    j
}

/// Central difference of `f` (a `dyngen::numeric` function) along each coordinate.
fn central<const N: usize>(
    f: impl Fn(&SVector<f64, N>) -> Vec<f64>,
    x: &SVector<f64, N>,
    h: f64,
) -> SMatrix<f64, N, N> {
    let mut j = SMatrix::<f64, N, N>::zeros();
    for c in 0..N {
        let mut e = SVector::<f64, N>::zeros();
        e[c] = h;
        let (up, down) = (f(&(x + e)), f(&(x - e)));
        for r in 0..N {
            j[(r, c)] = (up[r] - down[r]) / (2.0 * h);
        }
    }
    j
}

/// Runs `f` on a thread with a large stack: the unoptimised generated functions (a
/// test build) on dual numbers hold thousands of locals, more than a test thread's
/// stack.
fn on_a_big_stack(f: fn()) {
    std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(f)
        .expect("spawn")
        .join()
        .expect("the check passes");
}

/// Exact references (dual numbers) agree to rounding; central differences to their
/// truncation and cancellation error (h = 1e-6: about 1e-9 relative).
const EXACT: f64 = 1e-12;
const DIFFERENCE: f64 = 1e-6;

macro_rules! derivative_tests {
    ($module:ident, $robot:ty, $params:expr, $stroke:expr) => {
        mod $module {
            use super::*;
            type R = $robot;
            const N: usize = <$robot>::N;
            const K: usize = <$robot>::K;
            type V = SVector<f64, N>;

            /// ∂τ/∂q, ∂τ/∂q̇ against dual numbers through the generic τ and against
            /// central differences of `dyngen::numeric::inverse_dynamics`; the function
            /// that also returns τ returns the same derivatives and τ itself.
            #[test]
            fn inverse_dynamics_derivatives() {
                on_a_big_stack(inverse_dynamics_derivatives_body);
            }

            fn inverse_dynamics_derivatives_body() {
                let p = $params;
                let model = <R as Dynamics<N, K>>::model(&p);
                let a = <R as Dynamics<N, K>>::coefficients(&p);
                let ad: SVector<Dual<1>, K> = a.map(Dual::constant);
                let mut rng = SplitMix64(61);
                let (mut dual, mut diff, mut same) = (0.0f64, 0.0f64, 0.0f64);
                for _ in 0..20 {
                    let (q, qd, qdd) = random_state::<N>(&model, &mut rng, $stroke);
                    let (dq, dqd) = R::inverse_dynamics_derivatives(&q, &qd, &qdd, &a);
                    let qddd = seeded(&qdd, None);
                    let jq = jacobian(|j| {
                        R::inverse_dynamics(&seeded(&q, Some(j)), &seeded(&qd, None), &qddd, &ad)
                    });
                    let jqd = jacobian(|j| {
                        R::inverse_dynamics(&seeded(&q, None), &seeded(&qd, Some(j)), &qddd, &ad)
                    });
                    dual = dual.max(rel(&dq, &jq)).max(rel(&dqd, &jqd));
                    let tau = |q: &V, qd: &V| {
                        dyngen::numeric::inverse_dynamics(
                            &model,
                            q.as_slice(),
                            qd.as_slice(),
                            qdd.as_slice(),
                        )
                        .expect("lengths")
                    };
                    let nq = central(|x| tau(x, &qd), &q, 1e-6);
                    let nqd = central(|x| tau(&q, x), &qd, 1e-6);
                    diff = diff.max(rel(&dq, &nq)).max(rel(&dqd, &nqd));
                    let (t, dq2, dqd2) = R::inverse_dynamics_with_derivatives(&q, &qd, &qdd, &a);
                    same = same
                        .max(rel(&t, &R::inverse_dynamics(&q, &qd, &qdd, &a)))
                        .max(rel(&dq2, &dq))
                        .max(rel(&dqd2, &dqd));
                }
                eprintln!(
                    "{}: dual {dual:e}, numeric differences {diff:e}, with τ {same:e}",
                    stringify!($module)
                );
                assert!(dual < EXACT && diff < DIFFERENCE && same < EXACT);
            }

            /// ∂g/∂q against dual numbers through the generic g (whose Jacobian is
            /// computed column by column, so its symmetry is a real check: g = ∂U/∂q)
            /// and central differences of `dyngen::numeric::gravity`.
            #[test]
            fn gravity_derivative_is_the_potential_hessian() {
                on_a_big_stack(gravity_derivative_is_the_potential_hessian_body);
            }

            fn gravity_derivative_is_the_potential_hessian_body() {
                let p = $params;
                let model = <R as Dynamics<N, K>>::model(&p);
                let a = <R as Dynamics<N, K>>::coefficients(&p);
                let ad: SVector<Dual<1>, K> = a.map(Dual::constant);
                let mut rng = SplitMix64(62);
                let (mut dual, mut asym, mut diff) = (0.0f64, 0.0f64, 0.0f64);
                for _ in 0..20 {
                    let (q, _, _) = random_state::<N>(&model, &mut rng, $stroke);
                    let dg = R::gravity_derivative(&q, &a);
                    let jg = jacobian(|j| R::gravity(&seeded(&q, Some(j)), &ad));
                    dual = dual.max(rel(&dg, &jg));
                    asym = asym.max(rel(&jg, &jg.transpose()));
                    let ng = central(
                        |x| dyngen::numeric::gravity(&model, x.as_slice()).expect("lengths"),
                        &q,
                        1e-6,
                    );
                    diff = diff.max(rel(&dg, &ng));
                }
                eprintln!(
                    "{}: dual {dual:e}, dual's asymmetry {asym:e}, numeric differences {diff:e}",
                    stringify!($module)
                );
                assert!(dual < EXACT && asym < EXACT && diff < DIFFERENCE);
            }

            /// τ's velocity terms are quadratic in q̇, so at rest ∂τ/∂q̇ is friction's
            /// slope alone: F_v on the diagonal (dual numbers through the generic
            /// friction; zero without friction).
            #[test]
            fn velocity_derivative_at_rest_is_friction() {
                on_a_big_stack(velocity_derivative_at_rest_is_friction_body);
            }

            fn velocity_derivative_at_rest_is_friction_body() {
                let p = $params;
                let model = <R as Dynamics<N, K>>::model(&p);
                let a = <R as Dynamics<N, K>>::coefficients(&p);
                let ad: SVector<Dual<1>, K> = a.map(Dual::constant);
                let slope = jacobian(|j| R::friction(&seeded(&V::zeros(), Some(j)), &ad));
                let mut rng = SplitMix64(63);
                for _ in 0..10 {
                    let (q, _, qdd) = random_state::<N>(&model, &mut rng, $stroke);
                    let (dq, dqd) = R::inverse_dynamics_derivatives(&q, &V::zeros(), &qdd, &a);
                    let scale = dq.iter().fold(1.0f64, |m, v| m.max(v.abs()));
                    let worst = (dqd - slope).iter().fold(0.0f64, |m, v| m.max(v.abs()));
                    assert!(worst <= 1e-15 * scale, "{worst:e}");
                }
            }

            /// q̈ and ∂q̈/∂(q, q̇, τ) against dual numbers through the generic forward
            /// dynamics; M ∂q̈/∂τ = 1; `forward_dynamics_factored`'s q̈ is
            /// `forward_dynamics`'s and its factors solve against M.
            #[test]
            fn forward_dynamics_derivatives() {
                on_a_big_stack(forward_dynamics_derivatives_body);
            }

            fn forward_dynamics_derivatives_body() {
                let p = $params;
                let model = <R as Dynamics<N, K>>::model(&p);
                let a = <R as Dynamics<N, K>>::coefficients(&p);
                let ad: SVector<Dual<1>, K> = a.map(Dual::constant);
                let mut rng = SplitMix64(64);
                let (mut dual, mut identity, mut factored) = (0.0f64, 0.0f64, 0.0f64);
                for _ in 0..20 {
                    let (q, qd, qdd0) = random_state::<N>(&model, &mut rng, $stroke);
                    let tau = R::inverse_dynamics(&q, &qd, &qdd0, &a);
                    let fd = R::forward_dynamics_derivatives(&q, &qd, &tau, &a).expect("M > 0");
                    let fwd = |q: SVector<Dual<1>, N>, qd, tau| {
                        R::forward_dynamics(&q, &qd, &tau, &ad).expect("M > 0")
                    };
                    let (qs, qds, taus) = (seeded(&q, None), seeded(&qd, None), seeded(&tau, None));
                    let jq = jacobian(|j| fwd(seeded(&q, Some(j)), qds, taus));
                    let jqd = jacobian(|j| fwd(qs, seeded(&qd, Some(j)), taus));
                    let jtau = jacobian(|j| fwd(qs, qds, seeded(&tau, Some(j))));
                    let value = R::forward_dynamics(&q, &qd, &tau, &a).expect("M > 0");
                    dual = dual
                        .max(rel(&fd.dqdd_dq, &jq))
                        .max(rel(&fd.dqdd_dqd, &jqd))
                        .max(rel(&fd.dqdd_dtau, &jtau))
                        .max(rel(&fd.qdd, &value));
                    let m = R::mass_matrix(&q, &a);
                    identity = identity.max(rel(&(m * fd.dqdd_dtau), &SMatrix::identity()));
                    // forward_dynamics_factored: the same q̈, and factors of M (L D Lᵀ
                    // solves M x = b).
                    let (qdd, f) = R::forward_dynamics_factored(&q, &qd, &tau, &a).expect("M > 0");
                    let b = SMatrix::<f64, N, 2>::from_columns(&[tau, qd]);
                    factored = factored
                        .max(rel(&qdd, &value))
                        .max(rel(&(m * f.solve_matrix(&b)), &b));
                }
                eprintln!(
                    "{}: dual {dual:e}, M M⁻¹ {identity:e}, factored {factored:e}",
                    stringify!($module)
                );
                assert!(dual < 1e-10 && identity < EXACT && factored < EXACT);
            }
        }
    };
}

derivative_tests!(
    planar2r,
    robots::Planar2R,
    robots::planar2r::sample_params(),
    (0.0, 0.0)
);

dyngen_macros::dynamics! {
    /// A parameter inside a twist (the Newton–Euler form does not apply: the derivative
    /// programs come from the expanded entries), friction on two joints and a rotor.
    robot Twisted {
        derivatives: true,
        gravity: [0, 0, -9.81],
        joints: [
            revolute  { theta: q1, d: 0.3, a: 0.1, alpha: t, viscous: fv1, coulomb: fc1, rotor: jr1 },
            prismatic { theta: 0, d: q2, a: 0, alpha: 90deg, viscous: fv2 },
            revolute  { theta: q3 + 0.4, d: 0, a: l3, alpha: -0.7 },
        ],
    }
}

fn twisted_params() -> TwistedParams {
    let mut rng = SplitMix64(65);
    let values = random_params(&Twisted::PARAMETER_NAMES, &mut rng);
    TwistedParams::from_values(values.try_into().expect("length"))
}

derivative_tests!(twisted, Twisted, twisted_params(), (0.2, 0.8));

/// With M not positive definite (here: NaN coefficients) the forward derivatives are
/// the typed error, as forward dynamics is.
#[test]
fn forward_derivatives_report_an_indefinite_mass_matrix() {
    let a = SVector::<f64, { Twisted::K }>::repeat(f64::NAN);
    let q = SVector::<f64, 3>::new(0.1, 0.5, -0.3);
    let e = Twisted::forward_dynamics_derivatives(&q, &q, &q, &a).unwrap_err();
    let plain = Twisted::forward_dynamics(&q, &q, &q, &a).unwrap_err();
    let factored = Twisted::forward_dynamics_factored(&q, &q, &q, &a).unwrap_err();
    assert_eq!(e.index, plain.index);
    assert_eq!(factored.index, plain.index);
    assert!(e.pivot.is_nan() && plain.pivot.is_nan(), "{e:?} {plain:?}");
}
derivative_tests!(
    anthropomorphic,
    robots::Anthropomorphic3R,
    robots::anthropomorphic::sample_params(),
    (0.0, 0.0)
);
derivative_tests!(
    cylindrical,
    robots::Cylindrical,
    robots::cylindrical::sample_params(),
    (0.2, 1.0)
);
derivative_tests!(
    scara,
    robots::Scara,
    robots::scara::sample_params(),
    (0.0, 0.3)
);
derivative_tests!(
    puma560,
    robots::Puma560,
    robots::puma560::rtb_params(),
    (0.0, 0.0)
);
derivative_tests!(ur5, robots::Ur5, robots::ur5::rtb_params(), (0.0, 0.0));
derivative_tests!(
    stanford,
    robots::Stanford,
    robots::stanford::rtb_params(),
    (0.3, 1.2)
);
derivative_tests!(
    curved_wrist,
    robots::CurvedWrist,
    robots::curved_wrist::sample_params(),
    (0.0, 0.0)
);
derivative_tests!(
    panda,
    robots::Panda,
    robots::panda::rtb_params(),
    (0.0, 0.0)
);
derivative_tests!(
    ur5_urdf,
    robots::Ur5Urdf,
    robots::Ur5UrdfParams::default(),
    (0.0, 0.0)
);
derivative_tests!(
    panda_urdf,
    robots::PandaUrdf,
    robots::PandaUrdfParams::default(),
    (0.0, 0.0)
);
derivative_tests!(z1, robots::Z1, robots::Z1Params::default(), (0.0, 0.0));

/// A robot's derivatives against Pinocchio's analytical ones at a fixture's 50 states:
/// ∂τ/∂q, ∂τ/∂q̇ (computeRNEADerivatives at q, q̇, q̈), q̈, ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹
/// (computeABADerivatives at the fixture's τ; q̈ against the state's) and ∂g/∂q
/// (computeGeneralizedGravityDerivatives). `data` is a `*_pinocchio.json` (URDF arms,
/// `tests/data/pinocchio_urdf.py`) or `*_pinocchio_dh.json` (DH arms,
/// `tests/data/pinocchio_dh.py`) fixture. Returns the worst relative difference
/// (`rel`) over every quantity and state; prints it per quantity.
fn against_pinocchio<R: Derivatives<N, K>, const N: usize, const K: usize>(
    arm: &str,
    data: &serde_json::Value,
    params: &R::Params,
) -> f64 {
    let (vector, matrix) = (json_vector::<N>, json_matrix::<N>);
    let a = R::coefficients(params);
    let names = [
        "dtau_dq", "dtau_dqd", "qdd", "dqdd_dq", "dqdd_dqd", "Minv", "dg_dq",
    ];
    let mut worst = [0.0f64; 7];
    let states = data["states"].as_array().expect("states");
    assert!(states.len() >= 50);
    for s in states {
        let (q, qd, qdd, tau) = (
            vector(&s["q"]),
            vector(&s["qd"]),
            vector(&s["qdd"]),
            vector(&s["tau"]),
        );
        let (dq, dqd) = R::inverse_dynamics_derivatives(&q, &qd, &qdd, &a);
        let fd = R::forward_dynamics_derivatives(&q, &qd, &tau, &a).expect("M > 0");
        let d = [
            rel(&dq, &matrix(&s["dtau_dq"])),
            rel(&dqd, &matrix(&s["dtau_dqd"])),
            rel(&fd.qdd, &qdd),
            rel(&fd.dqdd_dq, &matrix(&s["dqdd_dq"])),
            rel(&fd.dqdd_dqd, &matrix(&s["dqdd_dqd"])),
            rel(&fd.dqdd_dtau, &matrix(&s["Minv"])),
            rel(&R::gravity_derivative(&q, &a), &matrix(&s["dg_dq"])),
        ];
        for (w, x) in worst.iter_mut().zip(d) {
            // NaN counts as the worst (`f64::max` would drop it).
            *w = if x.is_nan() { f64::INFINITY } else { w.max(x) };
        }
    }
    let each: Vec<String> = names
        .iter()
        .zip(worst)
        .map(|(n, w)| format!("{n} {w:.1e}"))
        .collect();
    let all = worst.iter().fold(0.0f64, |m, w| m.max(*w));
    eprintln!(
        "{arm}: worst against Pinocchio's derivatives {all:e} ({})",
        each.join(", ")
    );
    all
}

#[test]
fn urdf_arms_match_pinocchios_derivatives() {
    let ur5 = against_pinocchio::<robots::Ur5Urdf, 6, { robots::Ur5Urdf::K }>(
        "ur5",
        &pinocchio_fixture("ur5"),
        &robots::Ur5UrdfParams::default(),
    );
    let panda = against_pinocchio::<robots::PandaUrdf, 7, { robots::PandaUrdf::K }>(
        "panda",
        &pinocchio_fixture("panda"),
        &robots::PandaUrdfParams::default(),
    );
    let z1 = against_pinocchio::<robots::Z1, 6, { robots::Z1::K }>(
        "z1",
        &pinocchio_fixture("z1"),
        &robots::Z1Params::default(),
    );
    assert!(
        ur5 < 1e-9 && panda < 1e-9 && z1 < 1e-9,
        "{ur5:e} {panda:e} {z1:e}"
    );
}

/// `tests/data/<arm>_pinocchio_dh.json`, after checking that its states are the ones of
/// the rtb-dh-oracle/1 file it was computed from (`input`): same q, q̇, q̈ and τ, bit for
/// bit, so a regenerated input cannot leave a stale Pinocchio fixture behind.
fn pinocchio_dh(arm: &str) -> serde_json::Value {
    let data = pinocchio_dh_fixture(arm);
    assert_eq!(data["schema"], "pinocchio-dh-oracle/1");
    let input = data["input"].as_str().expect("input");
    let path = format!("{}/data/{input}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let source: serde_json::Value = serde_json::from_str(&text).expect("json");
    let (ours, theirs) = (
        data["states"].as_array().expect("states"),
        source["states"].as_array().expect("states"),
    );
    assert_eq!(ours.len(), theirs.len(), "{arm}: states of {input}");
    for (s, t) in ours.iter().zip(theirs) {
        for k in ["q", "qd", "qdd", "tau"] {
            assert_eq!(s[k], t[k], "{arm}: {k} differs from {input}'s");
        }
    }
    data
}

/// The DH arms (derivatives: true) against Pinocchio models built from their DH tables
/// by `tests/data/pinocchio_dh.py`: the Robotics Toolbox parameter sets
/// (`rtb_params()`, states of the rtb fixtures) and the arms with sample parameters only
/// (`sample_params()`, states written by `tools/src/bin/dh_fixtures.rs`).
macro_rules! pinocchio_dh_tests {
    ($($test:ident: $robot:ty, $params:expr, $arm:literal;)*) => {$(
        #[test]
        fn $test() {
            fn body() {
                let w = against_pinocchio::<$robot, { <$robot>::N }, { <$robot>::K }>(
                    $arm,
                    &pinocchio_dh($arm),
                    &$params,
                );
                assert!(w < 1e-9, "{}: {w:e}", $arm);
            }
            on_a_big_stack(body);
        }
    )*};
}

pinocchio_dh_tests! {
    stanford_matches_pinocchios_derivatives:
        robots::Stanford, robots::stanford::rtb_params(), "stanford";
    puma560_matches_pinocchios_derivatives:
        robots::Puma560, robots::puma560::rtb_params(), "puma560";
    ur5_matches_pinocchios_derivatives:
        robots::Ur5, robots::ur5::rtb_params(), "ur5";
    panda_matches_pinocchios_derivatives:
        robots::Panda, robots::panda::rtb_params(), "panda";
    planar2r_matches_pinocchios_derivatives:
        robots::Planar2R, robots::planar2r::sample_params(), "planar2r";
    anthropomorphic_matches_pinocchios_derivatives:
        robots::Anthropomorphic3R, robots::anthropomorphic::sample_params(), "anthropomorphic";
    cylindrical_matches_pinocchios_derivatives:
        robots::Cylindrical, robots::cylindrical::sample_params(), "cylindrical";
    scara_matches_pinocchios_derivatives:
        robots::Scara, robots::scara::sample_params(), "scara";
    curved_wrist_matches_pinocchios_derivatives:
        robots::CurvedWrist, robots::curved_wrist::sample_params(), "curved_wrist";
}
