//! Run-time robustness of the generated functions, for every robot in `robots`:
//!
//! - non-finite inputs (NaN, ±∞ in any q_i, q̇_i, q̈_i or a_k) never panic, and every
//!   output that depends on the input is non-finite: NaN for a NaN input and for an
//!   infinite revolute angle (sin ∞ is NaN); NaN or ±∞ for an infinite rate,
//!   acceleration, stroke or coefficient (IEEE arithmetic: ∞ times a finite number is
//!   ∞; turning those into NaN would need a test of every input in the generated code);
//! - `forward_dynamics` reports a mass matrix that is not positive definite (zero
//!   masses and inertias, or NaN in q) as an error;
//! - accuracy against `dyngen::numeric`: ≤ 1e-12 relative on well-conditioned states
//!   (the states of `tests/tests/robots.rs`), ≤ 1e-9 for joint angles up to ±1e3 rad
//!   and prismatic strokes up to ±1e3 m. Each test prints the figures it measured.

use dyngen::{Dynamics, JointKind, Model};
use dyngen_tests::*;
use nalgebra::SVector;

/// Every output of the generated functions at one state, flattened.
fn outputs<R: Dynamics<N, K>, const N: usize, const K: usize>(
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
    a: &SVector<f64, K>,
) -> Vec<f64> {
    let mut v = Vec::new();
    v.extend_from_slice(R::mass_matrix(q, a).as_slice());
    v.extend_from_slice(R::coriolis_matrix(q, qd, a).as_slice());
    v.extend_from_slice(R::coriolis_vector(q, qd, a).as_slice());
    v.extend_from_slice(R::gravity(q, a).as_slice());
    v.extend_from_slice(R::inverse_dynamics(q, qd, qdd, a).as_slice());
    v.extend_from_slice(R::friction(qd, a).as_slice());
    v.push(R::kinetic_energy(q, qd, a));
    v.push(R::potential_energy(q, a));
    v.extend_from_slice(R::regressor(q, qd, qdd).as_slice());
    v
}

/// What [`non_finite`] saw.
#[derive(Debug, Default)]
struct NonFinite {
    /// Inputs set to a non-finite value.
    cases: usize,
    /// Outputs that depend on the bad input (and so must not be finite).
    dependent: usize,
    /// Of those, NaN.
    nan: usize,
    /// Of those, ±∞ (only for an input of ±∞ that does not pass through sin/cos).
    infinite: usize,
    /// `forward_dynamics` calls that returned `Err(NotPositiveDefinite)`.
    fd_errors: usize,
}

/// Sets each of q_i, q̇_i, q̈_i, a_k in turn to NaN, +∞ and −∞ and checks every output
/// that depends on it (it changes when the input is perturbed) is NaN, or ±∞ for an
/// infinite prismatic stroke; `forward_dynamics` gives an error or a non-finite q̈.
fn non_finite<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    stroke: (f64, f64),
) -> NonFinite {
    let model = R::model(params);
    let a = R::coefficients(params);
    let mut rng = SplitMix64(3);
    let (q, qd, qdd) = random_state::<N>(&model, &mut rng, stroke);
    let base = outputs::<R, N, K>(&q, &qd, &qdd, &a);
    assert!(
        base.iter().all(|x| x.is_finite()),
        "finite state, finite outputs"
    );
    let mut seen = NonFinite::default();
    // (which input, index): 0 = q, 1 = q̇, 2 = q̈, 3 = a.
    let slots: Vec<(usize, usize)> = (0..3)
        .flat_map(|w| (0..N).map(move |i| (w, i)))
        .chain((0..K).map(|k| (3, k)))
        .collect();
    for (which, i) in slots {
        let with = |value: f64| {
            let (mut q, mut qd, mut qdd, mut a) = (q, qd, qdd, a);
            match which {
                0 => q[i] = value,
                1 => qd[i] = value,
                2 => qdd[i] = value,
                _ => a[i] = value,
            }
            (q, qd, qdd, a)
        };
        let current = match which {
            0 => q[i],
            1 => qd[i],
            2 => qdd[i],
            _ => a[i],
        };
        let depends: Vec<bool> = {
            let (q1, qd1, qdd1, a1) = with(current + 0.37);
            let (q2, qd2, qdd2, a2) = with(current - 1.1);
            let p1 = outputs::<R, N, K>(&q1, &qd1, &qdd1, &a1);
            let p2 = outputs::<R, N, K>(&q2, &qd2, &qdd2, &a2);
            (0..base.len())
                .map(|k| p1[k] != base[k] || p2[k] != base[k])
                .collect()
        };
        let prismatic_stroke = which == 0 && model.links[i].kind == JointKind::Prismatic;
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            seen.cases += 1;
            let (qb, qdb, qddb, ab) = with(bad);
            let out = outputs::<R, N, K>(&qb, &qdb, &qddb, &ab);
            for k in (0..out.len()).filter(|k| depends[*k]) {
                seen.dependent += 1;
                // NaN in: NaN out. ±∞ in: NaN where it reaches sin/cos (a revolute
                // angle), otherwise NaN or ±∞ (IEEE: ∞ times a finite number is ∞).
                let must_be_nan = bad.is_nan() || (which == 0 && !prismatic_stroke);
                if out[k].is_nan() {
                    seen.nan += 1;
                } else if out[k].is_infinite() && !must_be_nan {
                    seen.infinite += 1;
                } else {
                    panic!(
                        "input {which}/{i} = {bad}: output {k} is {} (base {}), expected {}",
                        out[k],
                        base[k],
                        if must_be_nan { "NaN" } else { "NaN or ±∞" }
                    );
                }
            }
            let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
            match R::forward_dynamics(&qb, &qdb, &tau, &ab) {
                Err(e) => {
                    assert!(
                        e.pivot.is_nan() || e.pivot <= 0.0,
                        "an error with a positive pivot: {e}"
                    );
                    seen.fd_errors += 1;
                }
                Ok(x) => {
                    // q̈ = M⁻¹(τ − C q̇ − g − friction): layout of `outputs`.
                    let (nn, n) = (N * N, N);
                    let used = depends[..nn].iter().any(|d| *d)
                        || depends[2 * nn..2 * nn + 2 * n].iter().any(|d| *d)
                        || depends[2 * nn + 3 * n..2 * nn + 4 * n].iter().any(|d| *d);
                    assert!(
                        !used || x.iter().any(|v| !v.is_finite()),
                        "input {which}/{i} = {bad}: forward dynamics {x:?} is finite"
                    );
                }
            }
        }
    }
    seen
}

/// Worst relative errors (normwise, as `against_numeric`) of M, g, C q̇, τ against
/// `dyngen::numeric` at states with revolute angles in ±`angle`, prismatic strokes in
/// ±`stroke`, and the corners (every joint at +extreme, every joint at −extreme).
fn large_values<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    count: usize,
    angle: f64,
    stroke: f64,
) -> Agreement {
    let model: Model = R::model(params);
    let a = R::coefficients(params);
    let mut rng = SplitMix64(1234);
    let extreme = |i: usize| match model.links[i].kind {
        JointKind::Revolute => angle,
        JointKind::Prismatic => stroke,
    };
    let mut w = Agreement::default();
    for s in 0..count + 2 {
        let q = SVector::<f64, N>::from_fn(|i, _| match s {
            0 => extreme(i),
            1 => -extreme(i),
            _ => rng.uniform(-extreme(i), extreme(i)),
        });
        let qd = SVector::<f64, N>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let qdd = SVector::<f64, N>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let m = R::mass_matrix(&q, &a);
        let m_ref = dyngen::numeric::mass_matrix(&model, q.as_slice()).expect("lengths");
        w.mass = w
            .mass
            .max(relative_error(m.as_slice(), m_ref.as_slice(), 1e-300));
        let g = R::gravity(&q, &a);
        let g_ref = dyngen::numeric::gravity(&model, q.as_slice()).expect("lengths");
        w.gravity = w.gravity.max(relative_error(g.as_slice(), &g_ref, 1e-300));
        let c = R::coriolis_vector(&q, &qd, &a);
        let c_ref =
            dyngen::numeric::coriolis_vector(&model, q.as_slice(), qd.as_slice()).expect("lengths");
        w.coriolis = w.coriolis.max(relative_error(c.as_slice(), &c_ref, 1e-300));
        let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
        let tau_ref =
            dyngen::numeric::inverse_dynamics(&model, q.as_slice(), qd.as_slice(), qdd.as_slice())
                .expect("lengths");
        w.tau = w.tau.max(relative_error(tau.as_slice(), &tau_ref, 1e-300));
    }
    w
}

fn worst(w: &Agreement) -> f64 {
    w.mass.max(w.gravity).max(w.coriolis).max(w.tau)
}

/// The parameters with every mass, first moment and inertia set to zero.
fn massless(names: &[&str], values: &[f64]) -> Vec<f64> {
    names
        .iter()
        .zip(values)
        .map(|(n, v)| {
            let inertial = [
                "m", "cx", "cy", "cz", "Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz",
            ]
            .iter()
            .any(|p| {
                n.strip_prefix(p)
                    .is_some_and(|d| !d.is_empty() && d.chars().all(|c| c.is_ascii_digit()))
            });
            if inertial {
                0.0
            } else {
                *v
            }
        })
        .collect()
}

macro_rules! robustness {
    ($module:ident, $robot:ty, $params:expr, $stroke:expr) => {
        mod $module {
            use super::*;
            type R = $robot;
            const N: usize = <$robot>::N;
            const K: usize = <$robot>::K;

            fn params() -> <R as Dynamics<N, K>>::Params {
                $params
            }

            #[test]
            fn non_finite_inputs_propagate_as_nan() {
                let seen = non_finite::<R, N, K>(&params(), $stroke);
                eprintln!("{} non-finite: {seen:?}", stringify!($module));
                assert!(seen.dependent > 0 && seen.nan > 0, "{seen:?}");
            }

            #[test]
            fn forward_dynamics_rejects_a_singular_mass_matrix() {
                let p = params();
                let values = massless(&<$robot>::PARAMETER_NAMES, &p.values());
                let p0 =
                    <R as Dynamics<N, K>>::Params::from_values(values.try_into().expect("length"));
                let a = R::coefficients(&p0);
                let mut rng = SplitMix64(8);
                let model = R::model(&p0);
                let (q, qd, _) = random_state::<N>(&model, &mut rng, $stroke);
                let tau = SVector::<f64, N>::from_element(1.0);
                // Without rotor inertia, a massless arm has M = 0.
                if R::mass_matrix(&q, &a).iter().all(|m| *m == 0.0) {
                    let e = R::forward_dynamics(&q, &qd, &tau, &a)
                        .expect_err("M = 0 is not positive definite");
                    assert_eq!(e.index, 0, "{e}");
                    assert!(e.pivot <= 0.0, "{e}");
                    eprintln!("{}: {e}", stringify!($module));
                }
                // NaN in q makes M NaN: an error too, not a NaN solution.
                let a = R::coefficients(&p);
                let mut qn = q;
                qn[N - 1] = f64::NAN;
                if R::mass_matrix(&qn, &a).iter().any(|m| m.is_nan()) {
                    assert!(R::forward_dynamics(&qn, &qd, &tau, &a).is_err());
                }
            }

            #[test]
            fn accuracy_on_well_conditioned_states() {
                let w = against_numeric::<R, N, K>(&params(), 200, 101, $stroke);
                eprintln!("{} well-conditioned: {w:?}", stringify!($module));
                assert!(worst(&w) <= 1e-12, "{w:?}");
            }

            #[test]
            fn accuracy_at_large_joint_values() {
                let w = large_values::<R, N, K>(&params(), 200, 1e3, 1e3);
                eprintln!("{} |q| ≤ 1e3: {w:?}", stringify!($module));
                assert!(worst(&w) <= 1e-9, "{w:?}");
            }
        }
    };
}

robustness!(
    planar2r,
    robots::Planar2R,
    {
        let mut rng = SplitMix64(5);
        let v = random_params(&robots::Planar2R::PARAMETER_NAMES, &mut rng);
        robots::Planar2RParams::from_values(v.try_into().expect("length"))
    },
    (0.0, 0.0)
);
robustness!(
    stanford,
    robots::Stanford,
    robots::stanford::rtb_params(),
    (0.2, 1.0)
);
robustness!(
    curved_wrist,
    robots::CurvedWrist,
    robots::curved_wrist::sample_params(),
    (0.0, 0.0)
);
robustness!(
    anthropomorphic,
    robots::Anthropomorphic3R,
    robots::anthropomorphic::sample_params(),
    (0.0, 0.0)
);
robustness!(
    scara,
    robots::Scara,
    robots::scara::sample_params(),
    (0.0, 0.3)
);
robustness!(
    cylindrical,
    robots::Cylindrical,
    robots::cylindrical::sample_params(),
    (0.2, 1.0)
);
robustness!(
    puma560,
    robots::Puma560,
    robots::puma560::rtb_params(),
    (0.0, 0.0)
);
robustness!(ur5, robots::Ur5, robots::ur5::rtb_params(), (0.0, 0.0));
robustness!(
    panda,
    robots::Panda,
    robots::panda::rtb_params(),
    (0.0, 0.0)
);
robustness!(
    ur5_urdf,
    robots::Ur5Urdf,
    robots::Ur5UrdfParams::default(),
    (0.0, 0.0)
);
robustness!(
    panda_urdf,
    robots::PandaUrdf,
    robots::PandaUrdfParams::default(),
    (0.0, 0.0)
);
robustness!(z1, robots::Z1, robots::Z1Params::default(), (0.0, 0.0));
