//! The Stanford arm against the numeric reference and physics, with the Robotics
//! Toolbox's parameters and with random physically valid ones.

use dyngen_tests::*;
use robots::stanford::{rtb_params, Stanford, StanfordParams};

const STROKE: (f64, f64) = (0.3, 1.3);

#[test]
fn against_the_numeric_reference() {
    let w = against_numeric::<Stanford, 6, { Stanford::K }>(&rtb_params(), 200, 11, STROKE);
    eprintln!("Stanford vs numeric (RTB parameters): {w:?}");
    assert!(
        w.mass <= 1e-10 && w.gravity <= 1e-10 && w.coriolis <= 1e-10 && w.tau <= 1e-10,
        "{w:?}"
    );
}

#[test]
fn against_the_numeric_reference_random_parameters() {
    let mut rng = SplitMix64(2024);
    for seed in 0..10 {
        let p = StanfordParams::from_values(
            random_params(&Stanford::PARAMETER_NAMES, &mut rng)
                .try_into()
                .expect("length"),
        );
        let w = against_numeric::<Stanford, 6, { Stanford::K }>(&p, 20, seed, STROKE);
        assert!(
            w.mass <= 1e-10 && w.gravity <= 1e-10 && w.coriolis <= 1e-10 && w.tau <= 1e-10,
            "{w:?}"
        );
    }
}

#[test]
fn physical_properties() {
    let ph = physics::<Stanford, 6, { Stanford::K }>(&rtb_params(), 200, 5, STROKE);
    eprintln!("Stanford physics: {ph:?}");
    assert!(ph.asymmetry == 0.0, "{ph:?}");
    assert!(ph.min_eig_ratio > 0.0, "{ph:?}");
    assert!(ph.skew < 1e-7, "{ph:?}");
    assert!(ph.split < 1e-12 && ph.cqd < 1e-12, "{ph:?}");
}

#[test]
fn forward_dynamics_regressor_energies() {
    let ex = extended::<Stanford, 6, { Stanford::K }>(&rtb_params(), 100, 8, STROKE);
    eprintln!("Stanford extended: {ex:?}");
    assert!(ex.forward_inverse < 1e-9, "{ex:?}");
    assert!(ex.regressor < 1e-12, "{ex:?}");
    assert!(ex.friction == 0.0, "{ex:?}");
    assert!(ex.kinetic < 1e-12 && ex.potential < 1e-12, "{ex:?}");
    let q0 = nalgebra::SVector::<f64, 6>::from([0.2, -0.5, 0.8, 0.3, 0.9, -0.4]);
    let drift = energy_balance::<Stanford, 6, { Stanford::K }>(&rtb_params(), q0, 1e-3, 500);
    eprintln!("Stanford energy balance: {drift:e}");
    assert!(drift < 1e-8, "{drift}");
}
