//! The generated functions are generic over `nalgebra::RealField + Copy`: f32 gives
//! the f64 results to single precision.

use dyngen_tests::{relative_error, SplitMix64};
use nalgebra::SVector;
use robots::stanford::{rtb_params, Stanford};

#[test]
fn f32_matches_f64_to_single_precision() {
    let a = Stanford::coefficients(&rtb_params());
    let a32: SVector<f32, { Stanford::K }> = a.map(|x| x as f32);
    let mut rng = SplitMix64(5);
    for _ in 0..50 {
        let q = SVector::<f64, 6>::from_fn(|i, _| {
            if i == 2 {
                rng.uniform(0.3, 1.2)
            } else {
                rng.uniform(-3.0, 3.0)
            }
        });
        let qd = SVector::<f64, 6>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let qdd = SVector::<f64, 6>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let tau = Stanford::inverse_dynamics(&q, &qd, &qdd, &a);
        let tau32 = Stanford::inverse_dynamics(
            &q.map(|x| x as f32),
            &qd.map(|x| x as f32),
            &qdd.map(|x| x as f32),
            &a32,
        );
        let back: Vec<f64> = tau32.iter().map(|x| *x as f64).collect();
        assert!(
            relative_error(&back, tau.as_slice(), 1e-6) < 1e-4,
            "{tau32:?} vs {tau:?}"
        );
        let m = Stanford::mass_matrix(&q, &a);
        let m32 = Stanford::mass_matrix(&q.map(|x| x as f32), &a32);
        let back: Vec<f64> = m32.iter().map(|x| *x as f64).collect();
        assert!(relative_error(&back, m.as_slice(), 1e-6) < 1e-4);
        let y32 = Stanford::regressor(
            &q.map(|x| x as f32),
            &qd.map(|x| x as f32),
            &qdd.map(|x| x as f32),
        );
        let back: Vec<f64> = (y32 * a32).iter().map(|x| *x as f64).collect();
        assert!(relative_error(&back, tau.as_slice(), 1e-6) < 1e-3);
        let qdd32 =
            Stanford::forward_dynamics(&q.map(|x| x as f32), &qd.map(|x| x as f32), &tau32, &a32)
                .expect("PD");
        let back: Vec<f64> = qdd32.iter().map(|x| *x as f64).collect();
        assert!(
            relative_error(&back, qdd.as_slice(), 1e-6) < 1e-2,
            "{qdd32:?} vs {qdd:?}"
        );
    }
}
