//! The 2R exercises of the lecture notes (robots/examples/planar2r_exercises.rs prints
//! them): a₂ = 0 and a₂ = a₃ = 0, positive definiteness of M from the coefficients'
//! definitions, and two factorizations S of c = S q̇ (Christoffel: Ṁ − 2S skew; the
//! other not), checked against the generated functions at random states.

use dyngen_tests::*;
use nalgebra::{Matrix2, Vector2};
use robots::{Planar2R, Planar2RParams};

fn random_params(rng: &mut SplitMix64) -> Planar2RParams {
    let l1 = rng.uniform(0.1, 1.0);
    let l2 = rng.uniform(0.1, 1.0);
    Planar2RParams {
        l1,
        l2,
        d1: rng.uniform(0.0, l1),
        d2: rng.uniform(-l2, l2),
        m1: rng.uniform(0.1, 5.0),
        m2: rng.uniform(0.1, 5.0),
        Ixx1: rng.uniform(0.0, 0.1),
        Iyy1: rng.uniform(0.0, 0.1),
        Izz1: rng.uniform(0.001, 0.1),
        Ixx2: rng.uniform(0.0, 0.1),
        Iyy2: rng.uniform(0.0, 0.1),
        Izz2: rng.uniform(0.001, 0.1),
        g0: 9.81,
    }
}

#[test]
fn a2_vanishes_when_a_factor_of_m2_l1_d2_does() {
    let mut rng = SplitMix64(31);
    for which in 0..3 {
        let mut p = random_params(&mut rng);
        match which {
            0 => p.m2 = 0.0,
            1 => p.l1 = 0.0,
            _ => p.d2 = 0.0,
        }
        let a = Planar2R::coefficients(&p);
        assert_eq!(a[1], 0.0, "case {which}");
        // Then M is constant and c = C q̇ vanishes identically.
        let m0 = Planar2R::mass_matrix(&Vector2::zeros(), &a);
        for _ in 0..50 {
            let q = Vector2::new(rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
            let qd = Vector2::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
            assert_eq!((Planar2R::mass_matrix(&q, &a) - m0).amax(), 0.0);
            assert_eq!(Planar2R::coriolis_vector(&q, &qd, &a).amax(), 0.0);
        }
    }
    // Nonzero factors: a2 ≠ 0 and c ≠ 0 somewhere.
    let p = random_params(&mut rng);
    let a = Planar2R::coefficients(&p);
    assert!(a[1].abs() > 0.0);
    let c = Planar2R::coriolis_vector(&Vector2::new(0.0, 1.0), &Vector2::new(1.0, 0.0), &a);
    assert!(c[1].abs() > 1e-6);
}

#[test]
fn a2_and_a3_vanish_only_without_inertia_about_joint_2() {
    let mut rng = SplitMix64(32);
    let mut p = random_params(&mut rng);
    p.d2 = 0.0;
    p.Izz2 = 0.0;
    let a = Planar2R::coefficients(&p);
    assert_eq!((a[1], a[2]), (0.0, 0.0));
    let q = Vector2::new(0.4, -1.2);
    let m = Planar2R::mass_matrix(&q, &a);
    assert_eq!((m[(0, 1)], m[(1, 0)], m[(1, 1)]), (0.0, 0.0, 0.0));
    assert!(
        Planar2R::forward_dynamics(&q, &Vector2::zeros(), &Vector2::new(1.0, 1.0), &a).is_err()
    );
    // Either alone is not enough: d2 = 0 with Izz2 > 0 keeps a3 > 0.
    p.Izz2 = 0.01;
    assert!(Planar2R::coefficients(&p)[2] > 0.0);
}

#[test]
fn m_is_positive_definite_by_the_coefficient_bounds() {
    let mut rng = SplitMix64(33);
    for _ in 0..50 {
        let p = random_params(&mut rng);
        let a = Planar2R::coefficients(&p);
        // a1 − 2|a2| = Izz1 + m1 d1² + Izz2 + m2 (l1 − |d2|)²
        let m11 = p.Izz1 + p.m1 * p.d1 * p.d1 + p.Izz2 + p.m2 * (p.l1 - p.d2.abs()).powi(2);
        // a3 (a1 − a3) − a2² = Izz2 (Izz1 + m1 d1² + m2 l1²) + m2 d2² (Izz1 + m1 d1²)
        let det = p.Izz2 * (p.Izz1 + p.m1 * p.d1 * p.d1 + p.m2 * p.l1 * p.l1)
            + p.m2 * p.d2 * p.d2 * (p.Izz1 + p.m1 * p.d1 * p.d1);
        assert!((a[0] - 2.0 * a[1].abs() - m11).abs() <= 1e-12 * a[0]);
        assert!((a[2] * (a[0] - a[2]) - a[1] * a[1] - det).abs() <= 1e-12 * a[0] * a[0]);
        assert!(m11 > 0.0 && det > 0.0 && a[2] > 0.0);
        for _ in 0..20 {
            let q = Vector2::new(rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
            let m = Planar2R::mass_matrix(&q, &a);
            assert!(m[(0, 0)] >= m11 * (1.0 - 1e-12));
            assert!(m.determinant() >= det * (1.0 - 1e-9));
            assert!(m.symmetric_eigenvalues().min() > 0.0);
        }
    }
}

#[test]
fn two_factorizations_of_c_only_christoffel_is_skew() {
    let mut rng = SplitMix64(34);
    let p = random_params(&mut rng);
    let a = Planar2R::coefficients(&p);
    let mut worst_other_skew = 0.0f64;
    for _ in 0..100 {
        let q = Vector2::new(rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2));
        let qd = Vector2::new(rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0));
        let h = a[1] * q[1].sin();
        let s_c = Matrix2::new(-h * qd[1], -h * (qd[0] + qd[1]), h * qd[0], 0.0);
        let s_o = Matrix2::new(-2.0 * h * qd[1], -h * qd[1], h * qd[0], 0.0);
        let c = Planar2R::coriolis_vector(&q, &qd, &a);
        assert!(relative_error((s_c * qd).as_slice(), c.as_slice(), 1e-12) < 1e-12);
        assert!(relative_error((s_o * qd).as_slice(), c.as_slice(), 1e-12) < 1e-12);
        let cm = Planar2R::coriolis_matrix(&q, &qd, &a);
        assert!(relative_error(s_c.as_slice(), cm.as_slice(), 1e-12) < 1e-12);
        // Ṁ by central difference along q̇.
        let e = 1e-6;
        let md = (Planar2R::mass_matrix(&(q + qd * e), &a)
            - Planar2R::mass_matrix(&(q - qd * e), &a))
            / (2.0 * e);
        let scale = md.amax().max(1e-3);
        let n_c = md - 2.0 * s_c;
        let n_o = md - 2.0 * s_o;
        assert!((n_c + n_c.transpose()).amax() < 1e-7 * scale.max(1.0));
        worst_other_skew = worst_other_skew.max((n_o + n_o.transpose()).amax() / scale);
        // For the other S, N + Nᵀ = 2 (Ṁ − S − Sᵀ) has diagonal 4 a2 sin q2 q̇2.
        let diag = (n_o + n_o.transpose())[(0, 0)];
        assert!((diag - 4.0 * h * qd[1]).abs() < 1e-6 * (1.0 + diag.abs()));
    }
    assert!(worst_other_skew > 0.1, "{worst_other_skew}");
}
