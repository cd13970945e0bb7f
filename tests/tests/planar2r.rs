//! The planar 2R arm against the textbook (docs/derivation.md), the numeric reference and
//! physics.

use dyngen_tests::*;
use robots::{Planar2R, Planar2RParams};
use std::collections::BTreeMap;

type Poly = BTreeMap<Vec<(String, u32)>, (i128, i128)>;

/// An expanded polynomial from (coefficient, [(name, power)]) terms.
fn poly(terms: &[(i128, &[(&str, u32)])]) -> Poly {
    terms
        .iter()
        .map(|(c, vs)| {
            let mut k: Vec<(String, u32)> = vs.iter().map(|(n, e)| (n.to_string(), *e)).collect();
            k.sort();
            (k, (*c, 1))
        })
        .collect()
}

fn generated(k: usize) -> Poly {
    Planar2R::COEFFICIENT_TERMS[k]
        .iter()
        .map(|(num, den, vs)| {
            let mut key: Vec<(String, u32)> = vs.iter().map(|(n, e)| (n.to_string(), *e)).collect();
            key.sort();
            (key, (*num, *den))
        })
        .collect()
}

#[test]
fn coefficients_are_the_textbook_groups() {
    assert_eq!(Planar2R::K, 5);
    // a1 = Izz1 + m1 d1² + Izz2 + m2 d2² + m2 l1²
    let a1 = poly(&[
        (1, &[("Izz1", 1)]),
        (1, &[("m1", 1), ("d1", 2)]),
        (1, &[("Izz2", 1)]),
        (1, &[("m2", 1), ("d2", 2)]),
        (1, &[("m2", 1), ("l1", 2)]),
    ]);
    let a2 = poly(&[(1, &[("m2", 1), ("l1", 1), ("d2", 1)])]);
    let a3 = poly(&[(1, &[("Izz2", 1)]), (1, &[("m2", 1), ("d2", 2)])]);
    let a4 = poly(&[
        (1, &[("g0", 1), ("m1", 1), ("d1", 1)]),
        (1, &[("g0", 1), ("m2", 1), ("l1", 1)]),
    ]);
    let a5 = poly(&[(1, &[("g0", 1), ("m2", 1), ("d2", 1)])]);
    for (k, want) in [a1, a2, a3, a4, a5].into_iter().enumerate() {
        assert_eq!(
            generated(k),
            want,
            "a{} = {}",
            k + 1,
            Planar2R::COEFFICIENT_EXPRESSIONS[k]
        );
    }
}

#[test]
fn closed_forms_of_the_textbook() {
    let p = robots::planar2r::sample_params();
    let a = Planar2R::coefficients(&p);
    let mut rng = SplitMix64(7);
    for _ in 0..100 {
        let q = nalgebra::Vector2::new(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
        let qd = nalgebra::Vector2::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let (c2, s2) = (q[1].cos(), q[1].sin());
        let m = Planar2R::mass_matrix(&q, &a);
        let want = [
            a[0] + 2.0 * a[1] * c2,
            a[2] + a[1] * c2,
            a[2] + a[1] * c2,
            a[2],
        ];
        assert!(relative_error(m.as_slice(), &want, 1e-300) < 1e-14);
        let c = Planar2R::coriolis_vector(&q, &qd, &a);
        let want = [
            -a[1] * s2 * (qd[1] * qd[1] + 2.0 * qd[0] * qd[1]),
            a[1] * s2 * qd[0] * qd[0],
        ];
        assert!(relative_error(c.as_slice(), &want, 1e-300) < 1e-13);
        let g = Planar2R::gravity(&q, &a);
        let c12 = (q[0] + q[1]).cos();
        let want = [a[3] * q[0].cos() + a[4] * c12, a[4] * c12];
        assert!(relative_error(g.as_slice(), &want, 1e-300) < 1e-13);
    }
}

#[test]
fn against_the_numeric_reference() {
    let w =
        against_numeric::<Planar2R, 2, 5>(&robots::planar2r::sample_params(), 200, 1, (0.0, 0.0));
    assert!(
        w.mass <= 1e-10 && w.gravity <= 1e-10 && w.coriolis <= 1e-10 && w.tau <= 1e-10,
        "{w:?}"
    );
    let mut rng = SplitMix64(99);
    for seed in 0..10 {
        let p = Planar2RParams::from_values(
            random_params(&Planar2R::PARAMETER_NAMES, &mut rng)
                .try_into()
                .expect("length"),
        );
        let w = against_numeric::<Planar2R, 2, 5>(&p, 20, seed, (0.0, 0.0));
        assert!(
            w.mass <= 1e-10 && w.gravity <= 1e-10 && w.coriolis <= 1e-10 && w.tau <= 1e-10,
            "{w:?}"
        );
    }
}

#[test]
fn physical_properties() {
    let ph = physics::<Planar2R, 2, 5>(&robots::planar2r::sample_params(), 200, 3, (0.0, 0.0));
    assert!(ph.asymmetry == 0.0, "{ph:?}");
    assert!(ph.min_eig_ratio > 0.0, "{ph:?}");
    assert!(ph.skew < 1e-7, "{ph:?}");
    assert!(ph.split < 1e-12 && ph.cqd < 1e-12, "{ph:?}");
}

#[test]
fn forward_dynamics_regressor_energies() {
    let ex = extended::<Planar2R, 2, 5>(&robots::planar2r::sample_params(), 100, 4, (0.0, 0.0));
    assert!(ex.forward_inverse < 1e-9 && ex.regressor < 1e-12, "{ex:?}");
    assert!(ex.kinetic < 1e-12 && ex.potential < 1e-12, "{ex:?}");
    let drift = energy_balance::<Planar2R, 2, 5>(
        &robots::planar2r::sample_params(),
        nalgebra::Vector2::new(0.3, -0.2),
        1e-3,
        1000,
    );
    assert!(drift < 1e-8, "{drift}");
}
