//! The generated functions with an interval scalar (`dyngen_tests::interval::Interval`):
//! evaluated over a box of joint values, M, g and τ of the Stanford arm enclose the
//! `f64` values at every sampled point of the box, and the enclosures shrink with the
//! box (they are not trivially wide).

use dyngen_tests::interval::Interval;
use dyngen_tests::SplitMix64;
use nalgebra::{SMatrix, SVector};
use robots::stanford::{rtb_params, Stanford};

const N: usize = 6;
type V = SVector<f64, N>;
type I = Interval;

fn centre(rng: &mut SplitMix64) -> (V, V, V) {
    let q = V::from_fn(|i, _| {
        if i == 2 {
            rng.uniform(0.3, 1.2)
        } else {
            rng.uniform(-3.0, 3.0)
        }
    });
    let qd = V::from_fn(|_, _| rng.uniform(-2.0, 2.0));
    let qdd = V::from_fn(|_, _| rng.uniform(-2.0, 2.0));
    (q, qd, qdd)
}

/// Every entry of `f64` values `x` inside the enclosure `e`.
fn inside<const R: usize, const C: usize>(
    e: &SMatrix<I, R, C>,
    x: &SMatrix<f64, R, C>,
) -> Option<(usize, f64, I)> {
    e.iter()
        .zip(x.iter())
        .enumerate()
        .find(|(_, (e, x))| !e.contains(**x))
        .map(|(k, (e, x))| (k, *x, *e))
}

fn widest<const R: usize, const C: usize>(e: &SMatrix<I, R, C>) -> f64 {
    e.iter().fold(0.0f64, |m, x| m.max(x.width()))
}

/// Enclosures over q ∈ q₀ ± r (q̇, q̈ as points) contain the values at the box's
/// corners and at random points inside it.
#[test]
fn interval_dynamics_enclose_the_values_over_a_box() {
    let a = Stanford::coefficients(&rtb_params());
    let ai = a.map(I::point);
    let mut rng = SplitMix64(51);
    for _ in 0..10 {
        let (q0, qd, qdd) = centre(&mut rng);
        for r in [1e-6, 1e-3, 0.05] {
            let qi = q0.map(|x| I::new(x - r, x + r));
            let (qdi, qddi) = (qd.map(I::point), qdd.map(I::point));
            let m = Stanford::mass_matrix(&qi, &ai);
            let g = Stanford::gravity(&qi, &ai);
            let tau = Stanford::inverse_dynamics(&qi, &qdi, &qddi, &ai);
            assert!(widest(&m).is_finite() && widest(&tau).is_finite());
            for s in 0..200 {
                // The 64 corners first, then random interior points.
                let q = V::from_fn(|i, _| {
                    if s < 64 {
                        q0[i] + if (s >> i) & 1 == 1 { r } else { -r }
                    } else {
                        q0[i] + rng.uniform(-r, r)
                    }
                });
                let checks = [
                    ("M", inside(&m, &Stanford::mass_matrix(&q, &a))),
                    ("g", inside(&g, &Stanford::gravity(&q, &a))),
                    (
                        "τ",
                        inside(&tau, &Stanford::inverse_dynamics(&q, &qd, &qdd, &a)),
                    ),
                ];
                for (what, miss) in checks {
                    assert!(miss.is_none(), "{what} at {q} (r = {r}) outside: {miss:?}");
                }
            }
        }
    }
}

/// The enclosures are tight: point intervals give the f64 result to within rounding,
/// and the width shrinks about linearly with the box.
#[test]
fn interval_enclosures_shrink_with_the_box() {
    let a = Stanford::coefficients(&rtb_params());
    let ai = a.map(I::point);
    let mut rng = SplitMix64(52);
    for _ in 0..10 {
        let (q0, qd, qdd) = centre(&mut rng);
        let (qdi, qddi) = (qd.map(I::point), qdd.map(I::point));
        let tau = Stanford::inverse_dynamics(&q0, &qd, &qdd, &a);
        let scale = tau.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        let point = Stanford::inverse_dynamics(&q0.map(I::point), &qdi, &qddi, &ai);
        assert!(inside(&point, &tau).is_none());
        let w0 = widest(&point);
        assert!(w0 < 1e-11 * scale, "point enclosure {w0:e} wide");
        let width = |r: f64| {
            let qi = q0.map(|x| I::new(x - r, x + r));
            widest(&Stanford::inverse_dynamics(&qi, &qdi, &qddi, &ai))
        };
        let (w3, w4) = (width(1e-3), width(1e-4));
        eprintln!("τ enclosure width: point {w0:.1e}, r = 1e-4: {w4:.1e}, r = 1e-3: {w3:.1e} (|τ| ≤ {scale:.1e})");
        assert!(
            w3 > 0.0 && w4 < 0.2 * w3,
            "width at r = 1e-4: {w4:e}, at 1e-3: {w3:e}"
        );
        // Measured: at most 1.2 % of the largest |τ_i| (2026-12-13).
        assert!(
            w3 < 0.05 * scale,
            "width at r = 1e-3: {w3:e} for |τ| ≤ {scale:e}"
        );
    }
}
