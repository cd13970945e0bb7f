//! Shared checks for the integration tests: every generated model against the
//! numeric reference (`dyngen::numeric`) and against physical properties. The seeded
//! generator and the relative error (`dyngen::test_kit`, re-exported here), the
//! states, the constant-angle arms and the dual numbers serve the benchmark of
//! `robots` and the programs in `tools/` too.

pub mod constant_angle_arms;
pub mod dual;
pub mod interval;

use dyngen::{Dynamics, JointKind, Model};
use nalgebra::{SMatrix, SVector};

pub use dyngen::test_kit::{random_inertia, relative_error, SplitMix64};

/// The seed of the benchmark's ring of states (`robots/benches/dynamics.rs`), which
/// `tools/src/bin/pinocchio_states.rs` draws again for the comparison with Pinocchio.
pub const BENCHMARK_SEED: u64 = 0x5EED_BE9C;

/// A random state (q, q̇, q̈) of `model` ([`SplitMix64::state`]): revolute angles in
/// [−π, π), prismatic strokes in `stroke`, rates and accelerations in [−2, 2).
pub fn random_state<const N: usize>(
    model: &Model,
    rng: &mut SplitMix64,
    stroke: (f64, f64),
) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
    let kinds: Vec<JointKind> = model.links.iter().map(|l| l.kind).collect();
    let [q, qd, qdd] = rng.state::<N>(&kinds, stroke);
    (q, qd, qdd)
}

/// Worst relative errors of the generated functions against `dyngen::numeric`.
#[derive(Debug, Default, Clone, Copy)]
pub struct Agreement {
    /// M(q).
    pub mass: f64,
    /// g(q).
    pub gravity: f64,
    /// C(q, q̇) q̇.
    pub coriolis: f64,
    /// τ.
    pub tau: f64,
}

/// Compares M, g, C q̇ and τ with the numeric RNEA/CRBA at `count` random states.
pub fn against_numeric<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    count: usize,
    seed: u64,
    stroke: (f64, f64),
) -> Agreement {
    let model = R::model(params);
    let a = R::coefficients(params);
    let mut rng = SplitMix64(seed);
    let mut worst = Agreement::default();
    for _ in 0..count {
        let (q, qd, qdd) = random_state::<N>(&model, &mut rng, stroke);
        let m = R::mass_matrix(&q, &a);
        let m_ref = dyngen::numeric::mass_matrix(&model, q.as_slice()).expect("lengths");
        worst.mass = worst
            .mass
            .max(relative_error(m.as_slice(), m_ref.as_slice(), 1e-300));
        let g = R::gravity(&q, &a);
        let g_ref = dyngen::numeric::gravity(&model, q.as_slice()).expect("lengths");
        worst.gravity = worst
            .gravity
            .max(relative_error(g.as_slice(), &g_ref, 1e-300));
        let c = R::coriolis_vector(&q, &qd, &a);
        let c_ref =
            dyngen::numeric::coriolis_vector(&model, q.as_slice(), qd.as_slice()).expect("lengths");
        worst.coriolis = worst
            .coriolis
            .max(relative_error(c.as_slice(), &c_ref, 1e-300));
        let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
        let tau_ref =
            dyngen::numeric::inverse_dynamics(&model, q.as_slice(), qd.as_slice(), qdd.as_slice())
                .expect("lengths");
        worst.tau = worst
            .tau
            .max(relative_error(tau.as_slice(), &tau_ref, 1e-300));
    }
    worst
}

/// Worst violations of the physical properties at `count` random states.
#[derive(Debug, Default, Clone, Copy)]
pub struct Physics {
    /// max |M − Mᵀ| / max |M|.
    pub asymmetry: f64,
    /// Smallest eigenvalue of M over its largest (must be > 0).
    pub min_eig_ratio: f64,
    /// max |N + Nᵀ| / max |Ṁ|, N = Ṁ − 2C, Ṁ by central difference along q̇.
    pub skew: f64,
    /// τ against M q̈ + C q̇ + g + friction.
    pub split: f64,
    /// C(q, q̇) q̇ against `coriolis_vector`.
    pub cqd: f64,
}

/// Checks symmetry and definiteness of M, skew-symmetry of Ṁ − 2C, and the split
/// τ = M q̈ + C q̇ + g + friction.
pub fn physics<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    count: usize,
    seed: u64,
    stroke: (f64, f64),
) -> Physics {
    let model = R::model(params);
    let a = R::coefficients(params);
    let mut rng = SplitMix64(seed);
    let mut out = Physics {
        min_eig_ratio: f64::INFINITY,
        ..Default::default()
    };
    for _ in 0..count {
        let (q, qd, qdd) = random_state::<N>(&model, &mut rng, stroke);
        let m = R::mass_matrix(&q, &a);
        let scale = m.amax();
        out.asymmetry = out.asymmetry.max((m - m.transpose()).amax() / scale);
        let md = nalgebra::DMatrix::from_column_slice(N, N, m.as_slice());
        assert!(
            md.clone().cholesky().is_some(),
            "M not positive definite at q = {q:?}"
        );
        let eig = md.symmetric_eigenvalues();
        out.min_eig_ratio = out.min_eig_ratio.min(eig.min() / eig.max());
        let h = 1e-5;
        let mdot: SMatrix<f64, N, N> =
            (R::mass_matrix(&(q + qd * h), &a) - R::mass_matrix(&(q - qd * h), &a)) / (2.0 * h);
        let c = R::coriolis_matrix(&q, &qd, &a);
        let nmat = mdot - c * 2.0;
        out.skew = out
            .skew
            .max((nmat + nmat.transpose()).amax() / mdot.amax().max(c.amax()).max(1e-300));
        let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
        let split = m * qdd + c * qd + R::gravity(&q, &a) + R::friction(&qd, &a);
        out.split = out
            .split
            .max(relative_error(tau.as_slice(), split.as_slice(), 1e-300));
        let cv = R::coriolis_vector(&q, &qd, &a);
        out.cqd = out
            .cqd
            .max(relative_error((c * qd).as_slice(), cv.as_slice(), 1e-300));
    }
    out
}

/// Random values for parameters named by dyngen's conventions: `m*` masses,
/// `cx*`/`cy*`/`cz*` centres of mass, `Ixx*`…`Iyz*` inertias (a valid tensor per
/// link), `g0` = 9.81, anything else a length in [0.1, 0.6].
pub fn random_params(names: &[&str], rng: &mut SplitMix64) -> Vec<f64> {
    let mut tensors: std::collections::HashMap<String, [f64; 6]> = Default::default();
    names
        .iter()
        .map(|name| {
            let comp = ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"];
            if let Some(k) = comp.iter().position(|c| name.starts_with(c)) {
                let link = name[3..].to_string();
                let t = *tensors.entry(link).or_insert_with(|| random_inertia(rng));
                return t[k];
            }
            if *name == "g0" {
                return 9.81;
            }
            if name.starts_with('m') && name[1..].chars().all(|c| c.is_ascii_digit()) {
                return rng.uniform(0.5, 5.0);
            }
            if name.starts_with("cx") || name.starts_with("cy") || name.starts_with("cz") {
                return rng.uniform(-0.3, 0.3);
            }
            rng.uniform(0.1, 0.6)
        })
        .collect()
}

/// Worst errors of the functions beyond M, C, g: forward ∘ inverse dynamics, Y a = τ,
/// friction and energies against the numeric reference.
#[derive(Debug, Default, Clone, Copy)]
pub struct Extended {
    /// |FD(ID(q̈)) − q̈| / max |q̈|.
    pub forward_inverse: f64,
    /// |Y a − τ| / max |τ|.
    pub regressor: f64,
    /// Friction against `dyngen::numeric::friction`.
    pub friction: f64,
    /// T against `dyngen::numeric::kinetic_energy`, relative.
    pub kinetic: f64,
    /// U(q) − U(q') against the numeric reference, relative to |U| scale.
    pub potential: f64,
}

/// Checks forward dynamics, the regressor, friction and the energies.
pub fn extended<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    count: usize,
    seed: u64,
    stroke: (f64, f64),
) -> Extended {
    let model = R::model(params);
    let a = R::coefficients(params);
    let mut rng = SplitMix64(seed);
    let mut out = Extended::default();
    let (q0, _, _) = random_state::<N>(&model, &mut rng, stroke);
    let u0 = R::potential_energy(&q0, &a);
    let u0_ref = dyngen::numeric::potential_energy(&model, q0.as_slice()).expect("lengths");
    for _ in 0..count {
        let (q, qd, qdd) = random_state::<N>(&model, &mut rng, stroke);
        let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
        let back = R::forward_dynamics(&q, &qd, &tau, &a).expect("M positive definite");
        out.forward_inverse =
            out.forward_inverse
                .max(relative_error(back.as_slice(), qdd.as_slice(), 1e-300));
        let ya = R::regressor(&q, &qd, &qdd) * a;
        out.regressor = out
            .regressor
            .max(relative_error(ya.as_slice(), tau.as_slice(), 1e-300));
        let f = R::friction(&qd, &a);
        let f_ref = dyngen::numeric::friction(&model, qd.as_slice()).expect("lengths");
        out.friction = out
            .friction
            .max(relative_error(f.as_slice(), &f_ref, 1e-12));
        let t = R::kinetic_energy(&q, &qd, &a);
        let t_ref =
            dyngen::numeric::kinetic_energy(&model, q.as_slice(), qd.as_slice()).expect("lengths");
        out.kinetic = out.kinetic.max((t - t_ref).abs() / t_ref.abs().max(1e-300));
        let du = R::potential_energy(&q, &a) - u0;
        let u_ref = dyngen::numeric::potential_energy(&model, q.as_slice()).expect("lengths");
        let du_ref = u_ref - u0_ref;
        out.potential = out
            .potential
            .max((du - du_ref).abs() / u_ref.abs().max(u0_ref.abs()).max(1e-9));
    }
    out
}

/// Energy balance along a simulated trajectory: integrates q̈ = FD(q, q̇, τ(t)) with
/// classical Runge–Kutta (step `h`, `steps` steps) under a smooth torque and returns
/// |Δ(T + U) − ∫ q̇ᵀ(τ − friction) dt| / max(|Δ(T+U)|, ∫|q̇ᵀτ| dt).
pub fn energy_balance<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    q0: SVector<f64, N>,
    h: f64,
    steps: usize,
) -> f64 {
    energy_balance_scaled::<R, N, K>(params, q0, h, steps, SVector::repeat(1.0))
}

/// [`energy_balance`] with joint i's torque scaled by `scale_i` (M_ii(q₀) keeps every
/// joint's acceleration of order 1 rad/s², so a fixed step integrates any arm).
pub fn energy_balance_scaled<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    q0: SVector<f64, N>,
    h: f64,
    steps: usize,
    scale: SVector<f64, N>,
) -> f64 {
    let a = R::coefficients(params);
    let torque =
        |t: f64| SVector::<f64, N>::from_fn(|i, _| 2.0 * scale[i] * (1.3 * t + i as f64).sin());
    let acc = |q: &SVector<f64, N>, qd: &SVector<f64, N>, t: f64| {
        R::forward_dynamics(q, qd, &torque(t), &a).expect("M positive definite")
    };
    let power = |q: &SVector<f64, N>, qd: &SVector<f64, N>, t: f64| {
        let _ = q;
        qd.dot(&(torque(t) - R::friction(qd, &a)))
    };
    let energy = |q: &SVector<f64, N>, qd: &SVector<f64, N>| {
        R::kinetic_energy(q, qd, &a) + R::potential_energy(q, &a)
    };
    let (mut q, mut qd) = (q0, SVector::<f64, N>::zeros());
    let e0 = energy(&q, &qd);
    let (mut work, mut scale) = (0.0, 0.0);
    for s in 0..steps {
        let t = s as f64 * h;
        // RK4 on (q, q̇, W) with Ẇ = q̇ᵀ(τ − friction).
        let k1q = qd;
        let k1v = acc(&q, &qd, t);
        let k1w = power(&q, &qd, t);
        let (q2, v2) = (q + k1q * (h / 2.0), qd + k1v * (h / 2.0));
        let k2q = v2;
        let k2v = acc(&q2, &v2, t + h / 2.0);
        let k2w = power(&q2, &v2, t + h / 2.0);
        let (q3, v3) = (q + k2q * (h / 2.0), qd + k2v * (h / 2.0));
        let k3q = v3;
        let k3v = acc(&q3, &v3, t + h / 2.0);
        let k3w = power(&q3, &v3, t + h / 2.0);
        let (q4, v4) = (q + k3q * h, qd + k3v * h);
        let k4q = v4;
        let k4v = acc(&q4, &v4, t + h);
        let k4w = power(&q4, &v4, t + h);
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
        qd += (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0);
        let dw = (k1w + 2.0 * k2w + 2.0 * k3w + k4w) * (h / 6.0);
        work += dw;
        scale += dw.abs();
    }
    let de = energy(&q, &qd) - e0;
    (de - work).abs() / de.abs().max(scale).max(1e-300)
}

/// Worst relative errors of a generated model against an outside fixture in the
/// `rtb-dh-oracle/1` schema (`tests/data/README.md`): τ, M, g, C q̇.
pub fn against_fixture<R: Dynamics<N, K>, const N: usize, const K: usize>(
    path: &str,
    params: &R::Params,
) -> Agreement {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let data: serde_json::Value = serde_json::from_str(&text).expect("json");
    let vecn = |v: &serde_json::Value| {
        SVector::<f64, N>::from_iterator(
            v.as_array()
                .expect("array")
                .iter()
                .map(|x| x.as_f64().expect("number")),
        )
    };
    let a = R::coefficients(params);
    let states = data["states"].as_array().expect("states");
    assert!(!states.is_empty());
    let mut w = Agreement::default();
    for s in states {
        let (q, qd, qdd) = (vecn(&s["q"]), vecn(&s["qd"]), vecn(&s["qdd"]));
        let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
        w.tau = w.tau.max(relative_error(
            tau.as_slice(),
            vecn(&s["tau"]).as_slice(),
            1e-12,
        ));
        let g = R::gravity(&q, &a);
        w.gravity = w.gravity.max(relative_error(
            g.as_slice(),
            vecn(&s["g"]).as_slice(),
            1e-12,
        ));
        let c = R::coriolis_vector(&q, &qd, &a);
        w.coriolis = w.coriolis.max(relative_error(
            c.as_slice(),
            vecn(&s["Cqd"]).as_slice(),
            1e-12,
        ));
        let m = R::mass_matrix(&q, &a);
        let m_ref: Vec<f64> = s["M"]
            .as_array()
            .expect("rows")
            .iter()
            .flat_map(|r| {
                r.as_array()
                    .expect("row")
                    .iter()
                    .map(|x| x.as_f64().expect("number"))
            })
            .collect();
        // Row-major reference against M's transpose in column-major storage.
        w.mass = w
            .mass
            .max(relative_error(m.transpose().as_slice(), &m_ref, 1e-12));
    }
    w
}

/// `tests/data/<arm>_pinocchio.json`, the values `tests/data/pinocchio_urdf.py` wrote
/// with Pinocchio (schema in tests/data/README.md).
pub fn pinocchio_fixture(arm: &str) -> serde_json::Value {
    let path = format!("{}/data/{arm}_pinocchio.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).expect("json")
}

/// `tests/data/<arm>_pinocchio_dh.json`, the derivatives `tests/data/pinocchio_dh.py`
/// computed with Pinocchio for a DH arm (schema in tests/data/README.md).
pub fn pinocchio_dh_fixture(arm: &str) -> serde_json::Value {
    let path = format!(
        "{}/data/{arm}_pinocchio_dh.json",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).expect("json")
}

/// A fixture's JSON array of numbers as a vector.
pub fn json_vector<const N: usize>(v: &serde_json::Value) -> SVector<f64, N> {
    let xs: Vec<f64> = v
        .as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect();
    SVector::from_column_slice(&xs)
}

/// One state of a Pinocchio URDF fixture (tests/data/README.md): the inputs q, q̇, q̈
/// and Pinocchio's τ, M, g and C q̇ there.
pub struct PinocchioState<const N: usize> {
    pub q: SVector<f64, N>,
    pub qd: SVector<f64, N>,
    pub qdd: SVector<f64, N>,
    pub tau: SVector<f64, N>,
    pub m: SMatrix<f64, N, N>,
    pub g: SVector<f64, N>,
    pub c: SVector<f64, N>,
}

impl<const N: usize> PinocchioState<N> {
    /// The state `s` of a fixture's `states` array.
    pub fn read(s: &serde_json::Value) -> Self {
        PinocchioState {
            q: json_vector(&s["q"]),
            qd: json_vector(&s["qd"]),
            qdd: json_vector(&s["qdd"]),
            tau: json_vector(&s["tau"]),
            m: json_matrix(&s["M"]),
            g: json_vector(&s["g"]),
            c: json_vector(&s["c"]),
        }
    }
}

/// A fixture's JSON array of rows as an N×N matrix.
pub fn json_matrix<const N: usize>(v: &serde_json::Value) -> SMatrix<f64, N, N> {
    let rows = v.as_array().expect("rows");
    SMatrix::from_fn(|i, j| rows[i][j].as_f64().expect("number"))
}
