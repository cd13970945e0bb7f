//! The generated functions with a non-float scalar: forward-mode dual numbers
//! (`dyngen_tests::dual::Dual`), which give exact first derivatives of the generated
//! dynamics of the Stanford arm. Checked against independent references: central
//! differences (of the f64 functions and of `dyngen::numeric`), and identities of
//! mechanics (Ṁ − 2C skew-symmetric, ∂g/∂q a Hessian, g = ∂U/∂q, ∂T/∂q̇ = M q̇,
//! ∂τ/∂a = Y, ∂τ/∂q̈ = M, ∂q̈/∂τ = M⁻¹).

use dyngen_tests::dual::Dual;
use dyngen_tests::SplitMix64;
use nalgebra::{SMatrix, SVector};
use robots::stanford::{rtb_params, Stanford};

const N: usize = 6;
const K: usize = Stanford::K;
type V = SVector<f64, N>;

/// A random state of the Stanford arm (the prismatic joint 3 inside its stroke).
fn state(rng: &mut SplitMix64) -> (V, V, V) {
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

/// The value part of a dual-number result against the f64 result: the same operations,
/// so bit for bit; except where the f64 code fuses products into sums and the dual
/// numbers do not (the build has FMA, `dyngen::fma`, or the CPU has AVX2 and FMA and
/// the f64 calls take them at run time, `dyngen::cpu`): then to rounding.
fn assert_value_part<const R: usize, const C: usize>(
    dual: SMatrix<f64, R, C>,
    plain: SMatrix<f64, R, C>,
    what: &str,
) {
    let fused = cfg!(all(target_arch = "x86_64", target_feature = "fma"))
        || dyngen::cpu::AvxFma::detect().is_some();
    if fused {
        let e = max_abs(&(dual - plain)) / max_abs(&plain).max(1e-300);
        assert!(e < 1e-14, "{what}: {e:e}");
    } else {
        assert_eq!(dual, plain, "{what}");
    }
}

fn constants<const D: usize, const M: usize>(v: &SVector<f64, M>) -> SVector<Dual<D>, M> {
    v.map(Dual::constant)
}

/// The D = M variables v_i (derivative 1 along direction i).
fn variables<const M: usize>(v: &SVector<f64, M>) -> SVector<Dual<M>, M> {
    SVector::from_fn(|i, _| Dual::variable(v[i], i))
}

fn max_abs<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

/// Central difference of f at x along direction u.
fn central<const R: usize, const C: usize>(
    f: impl Fn(&V) -> SMatrix<f64, R, C>,
    x: &V,
    u: &V,
    h: f64,
) -> SMatrix<f64, R, C> {
    (f(&(x + u * h)) - f(&(x - u * h))) / (2.0 * h)
}

/// q(t) with q̇ as the dual part: M(q(t)) carries Ṁ = Σ_i ∂M/∂q_i q̇_i. Its value part is
/// the f64 result (bit for bit without FMA), Ṁ agrees with a central difference,
/// and Ṁ − 2C is skew-symmetric to rounding.
#[test]
fn mass_matrix_rate_from_dual_numbers_makes_mdot_minus_2c_skew() {
    let a = Stanford::coefficients(&rtb_params());
    let ad = constants::<1, K>(&a);
    let mut rng = SplitMix64(41);
    let (mut worst_fd, mut worst_skew) = (0.0f64, 0.0f64);
    for _ in 0..30 {
        let (q, qd, _) = state(&mut rng);
        let qdual = SVector::<Dual<1>, N>::from_fn(|i, _| Dual::new(q[i], [qd[i]]));
        let md = Stanford::mass_matrix(&qdual, &ad);
        let m = Stanford::mass_matrix(&q, &a);
        assert_value_part(md.map(|x| x.re), m, "value part of M in dual numbers");
        let mdot = md.map(|x| x.eps[0]);
        let fd = central(|x| Stanford::mass_matrix(x, &a), &q, &qd, 1e-5);
        let scale = max_abs(&mdot).max(1.0);
        let e_fd = max_abs(&(mdot - fd)) / scale;
        assert!(e_fd < 1e-7, "Ṁ dual vs central difference: {e_fd:e}");
        let c = Stanford::coriolis_matrix(&q, &qd, &a);
        let n = mdot - 2.0 * c;
        let e_skew = max_abs(&(n + n.transpose())) / scale.max(max_abs(&c));
        assert!(e_skew < 1e-13, "Ṁ − 2C not skew-symmetric: {e_skew:e}");
        worst_fd = worst_fd.max(e_fd);
        worst_skew = worst_skew.max(e_skew);
    }
    eprintln!("dual Ṁ: vs central difference ≤ {worst_fd:.1e}, |N + Nᵀ| ≤ {worst_skew:.1e}");
}

/// ∂g/∂q from six dual directions: symmetric (it is the Hessian of U), equal to
/// central differences of the numeric reference's g, and ∂U/∂q equals g.
#[test]
fn gravity_jacobian_from_dual_numbers() {
    let p = rtb_params();
    let a = Stanford::coefficients(&p);
    let ad = constants::<N, K>(&a);
    let model = Stanford::model(&p);
    let numeric_g = |x: &V| {
        V::from_column_slice(&dyngen::numeric::gravity(&model, x.as_slice()).expect("6 joints"))
    };
    let mut rng = SplitMix64(42);
    let (mut worst_sym, mut worst_fd, mut worst_u) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..30 {
        let (q, _, _) = state(&mut rng);
        let qv = variables(&q);
        let gd = Stanford::gravity(&qv, &ad);
        let g = Stanford::gravity(&q, &a);
        assert_value_part(gd.map(|x| x.re), g, "value part of g in dual numbers");
        let jac = SMatrix::<f64, N, N>::from_fn(|i, j| gd[i].eps[j]);
        let scale = max_abs(&jac).max(1.0);
        let e_sym = max_abs(&(jac - jac.transpose())) / scale;
        assert!(e_sym < 1e-13, "∂g/∂q not symmetric: {e_sym:e}");
        for j in 0..N {
            let fd = central(numeric_g, &q, &V::ith(j, 1.0), 1e-5);
            let e = max_abs(&(jac.column(j) - fd)) / scale;
            assert!(
                e < 1e-7,
                "∂g/∂q_{} vs numeric central difference: {e:e}",
                j + 1
            );
            worst_fd = worst_fd.max(e);
        }
        let u = Stanford::potential_energy(&qv, &ad);
        let du = V::from_fn(|j, _| u.eps[j]);
        let e_u = max_abs(&(du - g)) / max_abs(&g).max(1.0);
        assert!(e_u < 1e-13, "∂U/∂q vs g: {e_u:e}");
        worst_sym = worst_sym.max(e_sym);
        worst_u = worst_u.max(e_u);
    }
    eprintln!(
        "dual ∂g/∂q: asymmetry ≤ {worst_sym:.1e}, vs numeric central difference ≤ {worst_fd:.1e}; ∂U/∂q vs g ≤ {worst_u:.1e}"
    );
}

/// The full linearisation ∂τ/∂q (what a model-predictive controller needs) against
/// central differences of the numeric recursive Newton–Euler algorithm, and
/// ∂τ/∂q̈ = M, ∂T/∂q̇ = M q̇ exactly.
#[test]
fn inverse_dynamics_derivatives_from_dual_numbers() {
    let p = rtb_params();
    let a = Stanford::coefficients(&p);
    let ad = constants::<N, K>(&a);
    let model = Stanford::model(&p);
    let mut rng = SplitMix64(43);
    let mut worst_fd = 0.0f64;
    for _ in 0..20 {
        let (q, qd, qdd) = state(&mut rng);
        let (qdc, qddc) = (constants::<N, N>(&qd), constants::<N, N>(&qdd));
        // ∂τ/∂q.
        let tau_q = Stanford::inverse_dynamics(&variables(&q), &qdc, &qddc, &ad);
        let jac = SMatrix::<f64, N, N>::from_fn(|i, j| tau_q[i].eps[j]);
        let scale = max_abs(&jac).max(1.0);
        let rnea = |x: &V| {
            V::from_column_slice(
                &dyngen::numeric::inverse_dynamics(
                    &model,
                    x.as_slice(),
                    qd.as_slice(),
                    qdd.as_slice(),
                )
                .expect("6 joints"),
            )
        };
        for j in 0..N {
            let fd = central(rnea, &q, &V::ith(j, 1.0), 1e-5);
            let e = max_abs(&(jac.column(j) - fd)) / scale;
            assert!(
                e < 1e-7,
                "∂τ/∂q_{} vs numeric central difference: {e:e}",
                j + 1
            );
            worst_fd = worst_fd.max(e);
        }
        // ∂τ/∂q̈ = M.
        let qc = constants::<N, N>(&q);
        let tau_qdd = Stanford::inverse_dynamics(&qc, &qdc, &variables(&qdd), &ad);
        let m = Stanford::mass_matrix(&q, &a);
        let d = SMatrix::<f64, N, N>::from_fn(|i, j| tau_qdd[i].eps[j]);
        assert!(max_abs(&(d - m)) < 1e-13 * max_abs(&m), "∂τ/∂q̈ vs M");
        // ∂T/∂q̇ = M q̇.
        let t = Stanford::kinetic_energy(&qc, &variables(&qd), &ad);
        let p_mom = V::from_fn(|j, _| t.eps[j]);
        let mq = m * qd;
        assert!(
            max_abs(&(p_mom - mq)) < 1e-13 * max_abs(&mq).max(1.0),
            "∂T/∂q̇ vs M q̇"
        );
    }
    eprintln!("dual ∂τ/∂q vs numeric RNEA central difference ≤ {worst_fd:.1e}");
}

/// τ is linear in the coefficients, so its derivative along every a_k (46 dual
/// directions at once) is column k of the regressor Y.
#[test]
fn derivative_in_the_coefficients_is_the_regressor() {
    // A 47-number scalar times the thousands of locals of the unoptimised τ needs more
    // than a test thread's stack.
    std::thread::Builder::new()
        .stack_size(512 << 20)
        .spawn(regressor_from_duals)
        .expect("spawn")
        .join()
        .expect("the check passes");
}

fn regressor_from_duals() {
    let a = Stanford::coefficients(&rtb_params());
    let av = variables(&a);
    let mut rng = SplitMix64(44);
    let mut worst = 0.0f64;
    for _ in 0..10 {
        let (q, qd, qdd) = state(&mut rng);
        let tau = Stanford::inverse_dynamics(
            &constants::<K, N>(&q),
            &constants::<K, N>(&qd),
            &constants::<K, N>(&qdd),
            &av,
        );
        let y = Stanford::regressor(&q, &qd, &qdd);
        let dy = SMatrix::<f64, N, K>::from_fn(|i, k| tau[i].eps[k]);
        let e = max_abs(&(dy - y)) / max_abs(&y).max(1.0);
        assert!(e < 1e-13, "∂τ/∂a vs Y: {e:e}");
        worst = worst.max(e);
    }
    eprintln!("dual ∂τ/∂a vs regressor ≤ {worst:.1e}");
}

/// Forward dynamics (the generic LDLᵀ solve) in dual numbers: ∂q̈/∂τ = M⁻¹.
#[test]
fn forward_dynamics_derivative_in_torque_is_the_inverse_mass_matrix() {
    let a = Stanford::coefficients(&rtb_params());
    let ad = constants::<N, K>(&a);
    let mut rng = SplitMix64(45);
    for _ in 0..20 {
        let (q, qd, qdd) = state(&mut rng);
        let tau = Stanford::inverse_dynamics(&q, &qd, &qdd, &a);
        let acc = Stanford::forward_dynamics(
            &constants::<N, N>(&q),
            &constants::<N, N>(&qd),
            &variables(&tau),
            &ad,
        )
        .expect("M positive definite");
        let back = acc.map(|x| x.re);
        assert!(max_abs(&(back - qdd)) < 1e-9, "{back} vs {qdd}");
        let minv = SMatrix::<f64, N, N>::from_fn(|i, j| acc[i].eps[j]);
        let m = Stanford::mass_matrix(&q, &a);
        let e = max_abs(&(m * minv - SMatrix::<f64, N, N>::identity()));
        assert!(e < 1e-9, "M · ∂q̈/∂τ − I: {e:e}");
    }
}
