//! The committed standalone file `dyngen-cli/generated/planar2r.rs` (written by
//! `dyngen dyngen-cli/examples/planar2r.dyn --emit-rs ...`) builds here, in a crate
//! that depends on the dyngen runtime only (no Symbolica anywhere in this test
//! binary's dependencies), and agrees with the macro's `robots::Planar2R` and with
//! `dyngen::numeric` at random states.

#[allow(dead_code)] // the test uses part of the generated API
mod generated {
    include!("../../dyngen-cli/generated/planar2r.rs");
}

use dyngen_tests::*;
use generated::{Planar2R, Planar2RParams};

#[test]
fn the_committed_standalone_file_agrees() {
    let mut rng = SplitMix64(77);
    let values = random_params(&Planar2R::PARAMETER_NAMES, &mut rng);
    let p = Planar2RParams::from_values(values.clone().try_into().expect("length"));
    let pm = robots::Planar2RParams::from_values(values.try_into().expect("length"));
    assert_eq!(Planar2R::PARAMETER_NAMES, robots::Planar2R::PARAMETER_NAMES);
    let a = Planar2R::coefficients(&p);
    assert_eq!(a, robots::Planar2R::coefficients(&pm));
    let w = against_numeric::<Planar2R, 2, 5>(&p, 200, 5, (0.0, 0.0));
    assert!(
        w.mass <= 1e-12 && w.gravity <= 1e-12 && w.coriolis <= 1e-12 && w.tau <= 1e-12,
        "{w:?}"
    );
    let model = Planar2R::model(&p);
    for _ in 0..50 {
        let (q, qd, qdd) = random_state::<2>(&model, &mut rng, (0.0, 0.0));
        let t = Planar2R::inverse_dynamics(&q, &qd, &qdd, &a);
        let t_macro = robots::Planar2R::inverse_dynamics(&q, &qd, &qdd, &a);
        assert!(relative_error(t.as_slice(), t_macro.as_slice(), 1e-300) < 1e-14);
        let y = Planar2R::regressor(&q, &qd, &qdd) * a;
        assert!(relative_error(y.as_slice(), t_macro.as_slice(), 1e-300) < 1e-12);
    }
    assert_eq!(Planar2R::GRAVITY_FORMULAS[0], "a4*cos(q1) + a5*cos(q1+q2)");
}
