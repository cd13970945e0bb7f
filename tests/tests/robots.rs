//! Every robot in `robots`: generated M, g, C q̇, τ against `dyngen::numeric` with its
//! documented parameters and with random physically valid ones; physics; forward
//! dynamics, regressor and energies; and outside fixtures where they exist.

use dyngen::Dynamics;
use dyngen_tests::*;

const TOL: f64 = 1e-10;

fn check_agreement(w: Agreement, what: &str) {
    eprintln!("{what}: {w:?}");
    assert!(
        w.mass <= TOL && w.gravity <= TOL && w.coriolis <= TOL && w.tau <= TOL,
        "{what}: {w:?}"
    );
}

macro_rules! robot_tests {
    ($module:ident, $robot:ty, $params:expr, $stroke:expr) => {
        mod $module {
            use super::*;
            type R = $robot;
            const N: usize = <$robot>::N;
            const K: usize = <$robot>::K;

            #[test]
            fn against_the_numeric_reference() {
                let p = $params;
                check_agreement(
                    against_numeric::<R, N, K>(&p, 100, 21, $stroke),
                    stringify!($module),
                );
                let mut rng = SplitMix64(77);
                for seed in 0..5 {
                    let values = random_params(&<$robot>::PARAMETER_NAMES, &mut rng);
                    let p = <<R as Dynamics<N, K>>::Params>::from_values(
                        values.try_into().expect("length"),
                    );
                    check_agreement(
                        against_numeric::<R, N, K>(&p, 20, seed, $stroke),
                        "random parameters",
                    );
                }
            }

            /// `nonlinear_effects` (one program) against `dyngen::numeric`'s C q̇ + g and
            /// against the generated `coriolis_vector` + `gravity`.
            #[test]
            fn nonlinear_effects_are_c_plus_g() {
                let p = $params;
                let model = R::model(&p);
                let a = R::coefficients(&p);
                let mut rng = SplitMix64(55);
                let mut worst = (0.0f64, 0.0f64);
                for _ in 0..100 {
                    let (q, qd, _) = random_state::<N>(&model, &mut rng, $stroke);
                    let h = R::nonlinear_effects(&q, &qd, &a);
                    let c = dyngen::numeric::coriolis_vector(&model, q.as_slice(), qd.as_slice())
                        .expect("lengths");
                    let g = dyngen::numeric::gravity(&model, q.as_slice()).expect("lengths");
                    let want: Vec<f64> = c.iter().zip(&g).map(|(c, g)| c + g).collect();
                    let two = R::coriolis_vector(&q, &qd, &a) + R::gravity(&q, &a);
                    worst.0 = worst.0.max(relative_error(h.as_slice(), &want, 1e-300));
                    worst.1 = worst.1.max(relative_error(h.as_slice(), two.as_slice(), 1e-300));
                }
                assert!(worst.0 < 1e-10 && worst.1 < 1e-12, "{worst:?}");
            }

            /// Every function against its body run with `cpu::Baseline` (the build's
            /// own instruction set): those without an AVX2 and FMA copy bit for bit,
            /// the others to rounding; and where the build lacks FMA but the CPU has
            /// AVX2 and FMA, the calls of the copies really took the fused path (some
            /// bits differ).
            #[test]
            fn dispatched_and_baseline_agree() {
                use dyngen::cpu::Baseline as B;
                type V = nalgebra::SVector<f64, N>;
                type A = nalgebra::SVector<f64, K>;
                // Each body behind a call of its own: `__name` is always inlined, and
                // ten of them inlined into this test took more than a thread's stack
                // in an unoptimised build (every temporary its own slot).
                #[inline(never)]
                fn m(q: &V, a: &A) -> Vec<f64> {
                    R::__mass_matrix(B, q, a).as_slice().to_vec()
                }
                #[inline(never)]
                fn cm(q: &V, qd: &V, a: &A) -> Vec<f64> {
                    R::__coriolis_matrix(B, q, qd, a).as_slice().to_vec()
                }
                #[inline(never)]
                fn c(q: &V, qd: &V, a: &A) -> Vec<f64> {
                    R::__coriolis_vector(B, q, qd, a).as_slice().to_vec()
                }
                #[inline(never)]
                fn g(q: &V, a: &A) -> Vec<f64> {
                    R::__gravity(B, q, a).as_slice().to_vec()
                }
                #[inline(never)]
                fn h(q: &V, qd: &V, a: &A) -> Vec<f64> {
                    R::__nonlinear_effects(B, q, qd, a).as_slice().to_vec()
                }
                #[inline(never)]
                fn id(q: &V, qd: &V, qdd: &V, a: &A) -> V {
                    R::__inverse_dynamics(B, q, qd, qdd, a)
                }
                #[inline(never)]
                fn y(q: &V, qd: &V, qdd: &V) -> Vec<f64> {
                    R::__regressor(B, q, qd, qdd).as_slice().to_vec()
                }
                #[inline(never)]
                fn t(q: &V, qd: &V, a: &A) -> f64 {
                    R::__kinetic_energy(B, q, qd, a)
                }
                #[inline(never)]
                fn u(q: &V, a: &A) -> f64 {
                    R::__potential_energy(B, q, a)
                }
                #[inline(never)]
                fn fwd(q: &V, qd: &V, tau: &V, a: &A) -> Vec<f64> {
                    let f = R::__forward_dynamics(B, q, qd, tau, a).expect("M positive definite");
                    f.as_slice().to_vec()
                }
                fn base(q: &V, qd: &V, qdd: &V, a: &A) -> Vec<Vec<f64>> {
                    let tau = id(q, qd, qdd, a);
                    vec![
                        m(q, a),
                        cm(q, qd, a),
                        c(q, qd, a),
                        g(q, a),
                        h(q, qd, a),
                        tau.as_slice().to_vec(),
                        y(q, qd, qdd),
                        vec![t(q, qd, a)],
                        vec![u(q, a)],
                        fwd(q, qd, &tau, a),
                    ]
                }
                #[inline(never)]
                fn dispatched(q: &V, qd: &V, qdd: &V, a: &A) -> Vec<Vec<f64>> {
                    let tau = R::inverse_dynamics(q, qd, qdd, a);
                    let f = R::forward_dynamics(q, qd, &id(q, qd, qdd, a), a)
                        .expect("M positive definite");
                    vec![
                        R::mass_matrix(q, a).as_slice().to_vec(),
                        R::coriolis_matrix(q, qd, a).as_slice().to_vec(),
                        R::coriolis_vector(q, qd, a).as_slice().to_vec(),
                        R::gravity(q, a).as_slice().to_vec(),
                        R::nonlinear_effects(q, qd, a).as_slice().to_vec(),
                        tau.as_slice().to_vec(),
                        R::regressor(q, qd, qdd).as_slice().to_vec(),
                        vec![R::kinetic_energy(q, qd, a)],
                        vec![R::potential_energy(q, a)],
                        f.as_slice().to_vec(),
                    ]
                }
                const NAMES: [&str; 10] = [
                    "mass_matrix",
                    "coriolis_matrix",
                    "coriolis_vector",
                    "gravity",
                    "nonlinear_effects",
                    "inverse_dynamics",
                    "regressor",
                    "kinetic_energy",
                    "potential_energy",
                    "forward_dynamics",
                ];
                let p = $params;
                let model = R::model(&p);
                let a = R::coefficients(&p);
                let mut rng = SplitMix64(91);
                let (mut worst, mut differ) = (0.0f64, 0usize);
                for _ in 0..50 {
                    let (q, qd, qdd) = random_state::<N>(&model, &mut rng, $stroke);
                    let (x, y) = (dispatched(&q, &qd, &qdd, &a), base(&q, &qd, &qdd, &a));
                    for ((name, x), y) in NAMES.iter().zip(&x).zip(&y) {
                        let bits = x.iter().zip(y).filter(|(a, b)| a.to_bits() != b.to_bits()).count();
                        if R::CPU_DISPATCHED.contains(name) {
                            worst = worst.max(relative_error(x, y, 1e-300));
                            differ += bits;
                        } else {
                            assert_eq!(bits, 0, "{name} has no copy, yet its bits differ");
                        }
                    }
                }
                // Copies among the functions compared here (a derivative function may
                // have one where none of these has).
                let fused = dyngen::cpu::AvxFma::detect().is_some()
                    && cfg!(all(target_arch = "x86_64", not(target_feature = "fma")))
                    && NAMES.iter().any(|n| R::CPU_DISPATCHED.contains(n));
                eprintln!(
                    "{}: copies for {:?}; worst {worst:e}, {differ} values differ in bits, fused path: {fused}",
                    stringify!($module),
                    R::CPU_DISPATCHED
                );
                assert!(worst < 1e-9, "{worst:e}");
                assert_eq!(differ > 0, fused, "{differ} values differ in bits");
            }

            #[test]
            fn physical_properties() {
                let ph = physics::<R, N, K>(&$params, 100, 5, $stroke);
                eprintln!("{}: {ph:?}", stringify!($module));
                assert!(ph.asymmetry == 0.0 && ph.min_eig_ratio > 0.0, "{ph:?}");
                assert!(
                    ph.skew < 1e-7 && ph.split < 1e-12 && ph.cqd < 1e-12,
                    "{ph:?}"
                );
            }

            /// d/dt(T + U) = q̇ᵀ(τ − friction) along 0.5 s of RK4 (h = 1 ms) under a smooth
            /// torque scaled by M_ii(q₀), from a random state: the energy change matches the
            /// work done to integration accuracy (below 1e-8, or converging at RK4's order).
            #[test]
            fn energy_balance_along_a_trajectory() {
                let model = R::model(&$params);
                let mut rng = SplitMix64(31);
                let (q0, _, _) = random_state::<N>(&model, &mut rng, $stroke);
                let a = R::coefficients(&$params);
                let m = R::mass_matrix(&q0, &a);
                let scale = nalgebra::SVector::<f64, N>::from_fn(|i, _| m[(i, i)]);
                let drift = energy_balance_scaled::<R, N, K>(&$params, q0, 1e-3, 500, scale);
                // Integration accuracy: small, or shrinking like h⁴ when h is halved.
                let half = energy_balance_scaled::<R, N, K>(&$params, q0, 5e-4, 1000, scale);
                eprintln!(
                    "{}: energy balance {drift:e} (h = 1 ms), {half:e} (h = 0.5 ms)",
                    stringify!($module)
                );
                assert!(
                    drift < 1e-8 || (half < drift / 8.0 && half < 1e-7),
                    "{drift:e} {half:e}"
                );
            }

            #[test]
            fn forward_dynamics_regressor_energies() {
                let ex = extended::<R, N, K>(&$params, 50, 9, $stroke);
                eprintln!("{}: {ex:?}", stringify!($module));
                assert!(ex.forward_inverse < 1e-9 && ex.regressor < 1e-12, "{ex:?}");
                assert!(
                    ex.kinetic < 1e-12 && ex.potential < 1e-11 && ex.friction < 1e-12,
                    "{ex:?}"
                );
            }
        }
    };
}

robot_tests!(
    anthropomorphic,
    robots::Anthropomorphic3R,
    robots::anthropomorphic::sample_params(),
    (0.0, 0.0)
);
robot_tests!(
    scara,
    robots::Scara,
    robots::scara::sample_params(),
    (0.0, 0.3)
);
robot_tests!(
    cylindrical,
    robots::Cylindrical,
    robots::cylindrical::sample_params(),
    (0.2, 1.0)
);
robot_tests!(
    puma560,
    robots::Puma560,
    robots::puma560::rtb_params(),
    (0.0, 0.0)
);
robot_tests!(ur5, robots::Ur5, robots::ur5::rtb_params(), (0.0, 0.0));
robot_tests!(
    curved_wrist,
    robots::CurvedWrist,
    robots::curved_wrist::sample_params(),
    (0.0, 0.0)
);
robot_tests!(
    panda,
    robots::Panda,
    robots::panda::rtb_params(),
    (0.0, 0.0)
);
// The URDF arms, with their files' inertial data.
robot_tests!(
    ur5_urdf,
    robots::Ur5Urdf,
    robots::Ur5UrdfParams::default(),
    (0.0, 0.0)
);
robot_tests!(
    panda_urdf,
    robots::PandaUrdf,
    robots::PandaUrdfParams::default(),
    (0.0, 0.0)
);
robot_tests!(z1, robots::Z1, robots::Z1Params::default(), (0.0, 0.0));

#[test]
fn puma560_matches_the_toolbox_reference() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/puma560.json");
    let w = against_fixture::<robots::Puma560, 6, { robots::Puma560::K }>(
        path,
        &robots::puma560::rtb_params(),
    );
    eprintln!("PUMA 560 vs tests/data/puma560.json: {w:?}");
    assert!(
        w.mass <= 1e-9 && w.gravity <= 1e-9 && w.coriolis <= 1e-9 && w.tau <= 1e-9,
        "{w:?}"
    );
}

#[test]
fn panda_matches_the_robotics_toolbox() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/panda_rtb.json");
    let w = against_fixture::<robots::Panda, 7, { robots::Panda::K }>(
        path,
        &robots::panda::rtb_params(),
    );
    eprintln!("Panda vs RTB: {w:?}");
    assert!(
        w.mass <= 1e-9 && w.gravity <= 1e-9 && w.coriolis <= 1e-9 && w.tau <= 1e-9,
        "{w:?}"
    );
}

#[test]
fn ur5_matches_the_robotics_toolbox() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/data/ur5_rtb.json");
    let w = against_fixture::<robots::Ur5, 6, { robots::Ur5::K }>(path, &robots::ur5::rtb_params());
    eprintln!("UR5 vs RTB: {w:?}");
    assert!(
        w.mass <= 1e-9 && w.gravity <= 1e-9 && w.coriolis <= 1e-9 && w.tau <= 1e-9,
        "{w:?}"
    );
}
