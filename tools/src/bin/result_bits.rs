//! Hashes of the bits of the generated functions' results, per robot, at 200 seeded
//! states (the dynamics and, every robot here having `derivatives: true`, their
//! derivatives): one over the functions with a run-time AVX2 and FMA copy
//! (`CPU_DISPATCHED`, `dyngen::cpu`), one over the others. Builds that compute with
//! the same operations print the same. CI checks, on a CPU with AVX2 and FMA, that the
//! default (x86_64 baseline) build prints the copies' hash of an `x86-64-v3` build and
//! the others' hash of its own run under `DYNGEN_CPU=baseline`, and that the copies'
//! hash differs from that run's where a robot has copies.
//!
//!     cargo run -p dyngen-tools --bin result_bits

use dyngen::nalgebra::SVector;
use dyngen::test_kit::SplitMix64;
use dyngen::Derivatives;
use std::collections::BTreeSet;

/// FNV-1a over the results' bits: (the functions in `copies`, the others), and the
/// names of the functions hashed.
fn hash<R: Derivatives<N, K>, const N: usize, const K: usize>(
    p: &R::Params,
    copies: &[&str],
) -> (u64, u64, BTreeSet<&'static str>) {
    let a = R::coefficients(p);
    // Every entry of q, q̇ and q̈ uniform in [−3, 3), the same states for every build.
    let mut rng = SplitMix64(1);
    let mut next = || rng.uniform(-3.0, 3.0);
    let mut h = [0xcbf2_9ce4_8422_2325u64; 2];
    let mut hashed = BTreeSet::new();
    let mut eat = |name: &'static str, xs: &[f64]| {
        hashed.insert(name);
        let h = &mut h[usize::from(!copies.contains(&name))];
        for x in xs {
            *h ^= x.to_bits();
            *h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    for _ in 0..200 {
        let q = SVector::<f64, N>::from_fn(|_, _| next());
        let qd = SVector::<f64, N>::from_fn(|_, _| next());
        let qdd = SVector::<f64, N>::from_fn(|_, _| next());
        let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
        eat("inverse_dynamics", tau.as_slice());
        eat("mass_matrix", R::mass_matrix(&q, &a).as_slice());
        eat(
            "coriolis_matrix",
            R::coriolis_matrix(&q, &qd, &a).as_slice(),
        );
        eat(
            "coriolis_vector",
            R::coriolis_vector(&q, &qd, &a).as_slice(),
        );
        eat("gravity", R::gravity(&q, &a).as_slice());
        eat(
            "nonlinear_effects",
            R::nonlinear_effects(&q, &qd, &a).as_slice(),
        );
        eat("regressor", R::regressor(&q, &qd, &qdd).as_slice());
        eat("kinetic_energy", &[R::kinetic_energy(&q, &qd, &a)]);
        eat("potential_energy", &[R::potential_energy(&q, &a)]);
        match R::forward_dynamics(&q, &qd, &tau, &a) {
            Ok(v) => eat("forward_dynamics", v.as_slice()),
            Err(_) => eat("forward_dynamics", &[f64::NAN]),
        }
        let (dq, dqd) = R::inverse_dynamics_derivatives(&q, &qd, &qdd, &a);
        eat("inverse_dynamics_derivatives", dq.as_slice());
        eat("inverse_dynamics_derivatives", dqd.as_slice());
        let (t, dq, dqd) = R::inverse_dynamics_with_derivatives(&q, &qd, &qdd, &a);
        for x in [t.as_slice(), dq.as_slice(), dqd.as_slice()] {
            eat("inverse_dynamics_with_derivatives", x);
        }
        eat(
            "gravity_derivative",
            R::gravity_derivative(&q, &a).as_slice(),
        );
        match R::forward_dynamics_derivatives(&q, &qd, &tau, &a) {
            Ok(f) => {
                for x in [
                    f.qdd.as_slice(),
                    f.dqdd_dq.as_slice(),
                    f.dqdd_dqd.as_slice(),
                    f.dqdd_dtau.as_slice(),
                ] {
                    eat("forward_dynamics_derivatives", x);
                }
            }
            Err(_) => eat("forward_dynamics_derivatives", &[f64::NAN]),
        }
    }
    (h[0], h[1], hashed)
}

macro_rules! show {
    ($robot:ident, $n:literal, $k:literal, $params:expr) => {{
        let copies = &robots::$robot::CPU_DISPATCHED;
        let (c, r, hashed) = hash::<robots::$robot, $n, $k>(&$params, copies);
        // Copies among the hashed functions (`forward_dynamics_factored` may have one
        // where none of these has).
        let c = if !hashed.iter().any(|f| copies.contains(f)) {
            "none".to_string()
        } else {
            format!("{c:016x}")
        };
        println!("{} copies {c} others {r:016x}", stringify!($robot));
    }};
}

fn main() {
    let planar =
        robots::Planar2RParams::from_values(core::array::from_fn(|i| 0.2 + 0.1 * i as f64));
    show!(Planar2R, 2, 5, planar);
    show!(
        Anthropomorphic3R,
        3,
        17,
        robots::anthropomorphic::sample_params()
    );
    show!(Cylindrical, 3, 6, robots::cylindrical::sample_params());
    show!(Scara, 4, 11, robots::scara::sample_params());
    show!(Puma560, 6, 60, robots::puma560::rtb_params());
    show!(Ur5, 6, 56, robots::ur5::rtb_params());
    show!(Stanford, 6, 46, robots::stanford::rtb_params());
    show!(CurvedWrist, 6, 44, robots::curved_wrist::sample_params());
    show!(Panda, 7, 71, robots::panda::rtb_params());
    show!(Ur5Urdf, 6, 36, robots::Ur5UrdfParams::default());
    show!(PandaUrdf, 7, 43, robots::PandaUrdfParams::default());
    show!(Z1, 6, 36, robots::Z1Params::default());
}
