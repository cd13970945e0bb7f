//! The lecture notes' exercises on the planar 2R arm, answered from what the macro
//! generated (coefficient definitions, printed formulas, functions) and checked
//! numerically:
//!
//! 1. Which physical situations make a₂ = 0, and a₂ = a₃ = 0?
//! 2. Why is M(q) positive definite for every q, from the coefficients' definitions?
//! 3. Two factorizations S of c(q, q̇) = S q̇: the Christoffel one (Ṁ − 2S
//!    skew-symmetric) and another one that is not.
//!
//! Run: `cargo run -p robots --example planar2r_exercises`

use dyngen::nalgebra::{Matrix2, Vector2};
use robots::{Planar2R, Planar2RParams};

/// A few states (q, q̇) spread over the joint space.
fn states() -> Vec<(Vector2<f64>, Vector2<f64>)> {
    (0..64)
        .map(|k| {
            let t = k as f64;
            (
                Vector2::new((0.37 * t).sin() * 3.1, (0.91 * t + 0.4).cos() * 3.1),
                Vector2::new((1.3 * t).cos() * 2.0, (0.7 * t + 1.0).sin() * 2.0),
            )
        })
        .collect()
}

/// The Christoffel factorization: C = a₂ sin q₂ [[−q̇₂, −(q̇₁+q̇₂)], [q̇₁, 0]].
fn s_christoffel(q: &Vector2<f64>, qd: &Vector2<f64>, a2: f64) -> Matrix2<f64> {
    let h = a2 * q[1].sin();
    Matrix2::new(-h * qd[1], -h * (qd[0] + qd[1]), h * qd[0], 0.0)
}

/// Another factorization: S = a₂ sin q₂ [[−2q̇₂, −q̇₂], [q̇₁, 0]], also S q̇ = c.
fn s_other(q: &Vector2<f64>, qd: &Vector2<f64>, a2: f64) -> Matrix2<f64> {
    let h = a2 * q[1].sin();
    Matrix2::new(-2.0 * h * qd[1], -h * qd[1], h * qd[0], 0.0)
}

/// Ṁ = ∂M/∂q₂ q̇₂ = −a₂ sin q₂ q̇₂ [[2, 1], [1, 0]].
fn m_dot(q: &Vector2<f64>, qd: &Vector2<f64>, a2: f64) -> Matrix2<f64> {
    let h = -a2 * q[1].sin() * qd[1];
    Matrix2::new(2.0 * h, h, h, 0.0)
}

fn main() {
    let names = Planar2R::COEFFICIENT_NAMES;
    println!(
        "The planar 2R arm: K = {} dynamic coefficients",
        Planar2R::K
    );
    for (n, e) in names.iter().zip(Planar2R::COEFFICIENT_EXPRESSIONS) {
        println!("  {n} = {e}");
    }
    println!("  M11 = {}", Planar2R::MASS_MATRIX_FORMULAS[0]);
    println!("  M12 = {}", Planar2R::MASS_MATRIX_FORMULAS[1]);
    println!("  M22 = {}", Planar2R::MASS_MATRIX_FORMULAS[3]);
    println!("  c1 = {}", Planar2R::CORIOLIS_VECTOR_FORMULAS[0]);
    println!("  c2 = {}", Planar2R::CORIOLIS_VECTOR_FORMULAS[1]);
    println!("  g1 = {}", Planar2R::GRAVITY_FORMULAS[0]);
    println!("  g2 = {}", Planar2R::GRAVITY_FORMULAS[1]);

    // 1. a2 = 0 and a2 = a3 = 0.
    println!("\n1. When is a2 = 0?");
    let a2_terms = Planar2R::COEFFICIENT_TERMS[1];
    assert_eq!(a2_terms.len(), 1, "a2 is a single product");
    let factors: Vec<&str> = a2_terms[0].2.iter().map(|(n, _)| *n).collect();
    println!(
        "   a2 = {} is one product, so a2 = 0 exactly when one factor is zero: {}.",
        Planar2R::COEFFICIENT_EXPRESSIONS[1],
        factors.join(", ")
    );
    println!(
        "   m2 = 0: link 2 is massless; l1 = 0: joint 2's axis lies on joint 1's;\n   \
         d2 = 0: link 2's centre of mass is on joint 2's axis (a balanced link 2)."
    );
    let balanced = Planar2RParams {
        d2: 0.0,
        ..robots::planar2r::sample_params()
    };
    let a = Planar2R::coefficients(&balanced);
    let mut worst_c = 0.0f64;
    let mut worst_dm = 0.0f64;
    let m0 = Planar2R::mass_matrix(&Vector2::zeros(), &a);
    for (q, qd) in states() {
        worst_c = worst_c.max(Planar2R::coriolis_vector(&q, &qd, &a).amax());
        worst_dm = worst_dm.max((Planar2R::mass_matrix(&q, &a) - m0).amax());
    }
    println!(
        "   With d2 = 0: a2 = {:e}; M is constant (max |M(q) - M(0)| = {worst_dm:e}) and \
         c = 0 (max |c| = {worst_c:e}).",
        a[1]
    );
    assert!(a[1] == 0.0 && worst_c == 0.0 && worst_dm == 0.0);

    let a3_terms = Planar2R::COEFFICIENT_TERMS[2];
    let nonnegative = a3_terms.iter().all(|(num, den, vs)| {
        *num > 0
            && *den > 0
            && vs
                .iter()
                .all(|(n, e)| n.starts_with('I') || n.starts_with('m') || e % 2 == 0)
    });
    assert!(nonnegative);
    println!(
        "   a3 = {} is a sum of terms that are each ≥ 0 (inertias, masses, even powers\n   \
         of lengths), so a2 = a3 = 0 means Izz2 = 0 and m2 d2² = 0: link 2 has no inertia\n   \
         about joint 2 (massless, or a point mass on joint 2's axis). Then the second row\n   \
         and column of M vanish: M is singular, joint 2 carries nothing.",
        Planar2R::COEFFICIENT_EXPRESSIONS[2]
    );
    let point = Planar2RParams {
        d2: 0.0,
        Izz2: 0.0,
        ..robots::planar2r::sample_params()
    };
    let a = Planar2R::coefficients(&point);
    let q = Vector2::new(0.3, 1.1);
    let m = Planar2R::mass_matrix(&q, &a);
    let fd = Planar2R::forward_dynamics(&q, &Vector2::zeros(), &Vector2::new(1.0, 0.0), &a);
    println!(
        "   With d2 = Izz2 = 0: a2 = {:e}, a3 = {:e}, M = [[{:.4}, {}], [{}, {}]]; forward dynamics: {}",
        a[1],
        a[2],
        m[(0, 0)],
        m[(0, 1)],
        m[(1, 0)],
        m[(1, 1)],
        match &fd {
            Ok(_) => "solved".to_string(),
            Err(e) => format!("error ({e})"),
        }
    );
    assert!(a[1] == 0.0 && a[2] == 0.0 && fd.is_err());

    // 2. M positive definite for every q.
    println!("\n2. Why is M(q) positive definite for every q?");
    let p = robots::planar2r::sample_params();
    let a = Planar2R::coefficients(&p);
    // From the definitions:
    //   M22 = a3 = Izz2 + m2 d2² > 0,
    //   M11 = a1 + 2 a2 cos q2 ≥ a1 − 2|a2| = Izz1 + m1 d1² + Izz2 + m2 (l1 − |d2|)² > 0,
    //   det M = a1 a3 − a3² − a2² cos² q2 ≥ a3 (a1 − a3) − a2²
    //         = Izz2 (Izz1 + m1 d1² + m2 l1²) + m2 d2² (Izz1 + m1 d1²) > 0.
    let m11_bound = p.Izz1 + p.m1 * p.d1 * p.d1 + p.Izz2 + p.m2 * (p.l1 - p.d2.abs()).powi(2);
    let det_bound = p.Izz2 * (p.Izz1 + p.m1 * p.d1 * p.d1 + p.m2 * p.l1 * p.l1)
        + p.m2 * p.d2 * p.d2 * (p.Izz1 + p.m1 * p.d1 * p.d1);
    println!(
        "   M22 = a3 = Izz2 + m2 d2^2 > 0 (a3 = {:.6})\n   \
         M11 = a1 + 2 a2 cos q2 >= a1 - 2|a2| = Izz1 + m1 d1^2 + Izz2 + m2 (l1 - |d2|)^2 > 0\n   \
         \x20     (a1 - 2|a2| = {:.6}; from the parameters: {:.6})\n   \
         det M = a1 a3 - a3^2 - a2^2 cos^2 q2 >= a3 (a1 - a3) - a2^2\n   \
         \x20     = Izz2 (Izz1 + m1 d1^2 + m2 l1^2) + m2 d2^2 (Izz1 + m1 d1^2) > 0\n   \
         \x20     (a3 (a1 - a3) - a2^2 = {:.6}; from the parameters: {:.6})\n   \
         A symmetric 2x2 matrix with M22 > 0 and det M > 0 is positive definite (Sylvester).",
        a[2],
        a[0] - 2.0 * a[1].abs(),
        m11_bound,
        a[2] * (a[0] - a[2]) - a[1] * a[1],
        det_bound
    );
    assert!((a[0] - 2.0 * a[1].abs() - m11_bound).abs() < 1e-12);
    assert!((a[2] * (a[0] - a[2]) - a[1] * a[1] - det_bound).abs() < 1e-12);
    let mut min_eig = f64::INFINITY;
    for k in 0..=360 {
        let q = Vector2::new(0.0, (k as f64).to_radians());
        let m = Planar2R::mass_matrix(&q, &a);
        min_eig = min_eig.min(m.symmetric_eigenvalues().min());
        assert!(m.determinant() >= det_bound * (1.0 - 1e-12));
    }
    println!("   Checked: det M(q) >= the bound for q2 in 0..360 deg; smallest eigenvalue {min_eig:.6} > 0.");
    assert!(min_eig > 0.0);

    // 3. Two factorizations of c.
    println!("\n3. Two factorizations S of c(q, qd) = S qd:");
    println!("   Christoffel: S = a2 sin q2 [[-qd2, -(qd1+qd2)], [qd1, 0]]   (the generated coriolis_matrix)");
    println!("   another:     S = a2 sin q2 [[-2 qd2, -qd2], [qd1, 0]]");
    let (mut e_c, mut e_sc, mut e_so, mut skew_c, mut skew_o) =
        (0.0f64, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    for (q, qd) in states() {
        let c = Planar2R::coriolis_vector(&q, &qd, &a);
        let sc = s_christoffel(&q, &qd, a[1]);
        let so = s_other(&q, &qd, a[1]);
        e_c = e_c.max((Planar2R::coriolis_matrix(&q, &qd, &a) - sc).amax());
        e_sc = e_sc.max((sc * qd - c).amax());
        e_so = e_so.max((so * qd - c).amax());
        let md = m_dot(&q, &qd, a[1]);
        // Ṁ by central difference along q̇, to check the closed form of Ṁ too.
        let h = 1e-6;
        let md_fd = (Planar2R::mass_matrix(&(q + qd * h), &a)
            - Planar2R::mass_matrix(&(q - qd * h), &a))
            / (2.0 * h);
        assert!((md - md_fd).amax() < 1e-8);
        let n_c = md - 2.0 * sc;
        let n_o = md - 2.0 * so;
        skew_c = skew_c.max((n_c + n_c.transpose()).amax());
        skew_o = skew_o.max((n_o + n_o.transpose()).amax());
    }
    println!(
        "   max |S_C - coriolis_matrix| = {e_c:.1e}; max |S qd - c|: {e_sc:.1e} (Christoffel), {e_so:.1e} (other)\n   \
         max |N + N^T| with N = Mdot - 2S: {skew_c:.1e} (Christoffel: skew-symmetric), {skew_o:.3} (other: not)"
    );
    assert!(e_c < 1e-12 && e_sc < 1e-12 && e_so < 1e-12);
    assert!(skew_c < 1e-12 && skew_o > 1e-3);
}
