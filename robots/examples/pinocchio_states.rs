//! States and the generated dynamics of the Stanford arm (Robotics Toolbox
//! parameters, `stanford::rtb_params`), as CSV, for the side-by-side comparison with
//! Pinocchio in `tests/pinocchio/` (whose C++ program reads this file and checks its
//! own τ, M, g, C q̇ + g and their derivatives against these values before timing
//! anything).
//!
//! Run: `cargo run --release -p robots --example pinocchio_states -- states.csv`
//! (without a path it writes to standard output).
//!
//! One header line, then one line per state with 6 × 6 + 7 × 36 = 288 columns:
//! `q1..q6, qd1..qd6, qdd1..qdd6` (the state), then the generated
//! `tau1..tau6` (`inverse_dynamics`), `g1..g6` (`gravity`), `c1..c6`
//! (`coriolis_vector`, C(q, q̇) q̇ without gravity) and `M11, M12, …, M66` (`mass_matrix`,
//! row-major), then the derivatives, each a 6 × 6 matrix written row-major as
//! `NAME{i}{j}` (i, j = 1..6; entry ∂y_i/∂x_j):
//!
//! | columns | dyngen | meaning |
//! | --- | --- | --- |
//! | `dtau_dq11..dtau_dq66` | `inverse_dynamics_derivatives(q, q̇, q̈).0` | ∂τ/∂q |
//! | `dtau_dqd11..dtau_dqd66` | `inverse_dynamics_derivatives(q, q̇, q̈).1` | ∂τ/∂q̇ |
//! | `dqdd_dq11..dqdd_dq66` | `forward_dynamics_derivatives(q, q̇, τ).dqdd_dq` | ∂q̈/∂q |
//! | `dqdd_dqd11..dqdd_dqd66` | `forward_dynamics_derivatives(q, q̇, τ).dqdd_dqd` | ∂q̈/∂q̇ |
//! | `Minv11..Minv66` | `forward_dynamics_derivatives(q, q̇, τ).dqdd_dtau` | ∂q̈/∂τ = M⁻¹ |
//! | `dg_dq11..dg_dq66` | `gravity_derivative(q)` | ∂g/∂q |
//!
//! The forward derivatives are taken at (q, q̇, τ) with τ this state's `tau`, so their q̈
//! is the state's q̈ (checked here to 1e-9). Consumers should find columns by header
//! name. Numbers are printed in Rust's shortest round-trip form, so they are read back
//! exactly.
//!
//! The 64 states are the ring of `benches/dynamics.rs` for the Stanford arm (same
//! generator, seed and ranges): revolute angles in [−π, π), the prismatic joint 3 in
//! [0.3, 1.3) m, rates and accelerations in [−2, 2).

use dyngen::nalgebra::SVector;
use dyngen::JointKind;
use robots::stanford::{rtb_params, Stanford};
use std::fmt::Write as _;

/// The seed and size of `benches/dynamics.rs`'s ring; keep in sync with it.
const SEED: u64 = 0x5EED_BE9C;
const STATES: usize = 64;
const STROKE: (f64, f64) = (0.3, 1.3);

/// The 6 × 6 matrices of a line, in order (see the table above).
const MATRICES: [&str; 7] = [
    "M", "dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd", "Minv", "dg_dq",
];

/// SplitMix64, as in `benches/dynamics.rs` and the tests.
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }
}

fn main() {
    let params = rtb_params();
    let model = Stanford::model(&params);
    let a = Stanford::coefficients(&params);
    let kinds: Vec<JointKind> = model.links.iter().map(|l| l.kind).collect();

    let mut out = String::new();
    let mut header: Vec<String> = Vec::new();
    for prefix in ["q", "qd", "qdd", "tau", "g", "c"] {
        header.extend((1..=6).map(|i| format!("{prefix}{i}")));
    }
    for prefix in MATRICES {
        for i in 1..=6 {
            header.extend((1..=6).map(|j| format!("{prefix}{i}{j}")));
        }
    }
    out += &header.join(",");
    out.push('\n');

    let mut rng = Rng(SEED);
    for _ in 0..STATES {
        let q = SVector::<f64, 6>::from_fn(|i, _| match kinds[i] {
            JointKind::Revolute => rng.range(-std::f64::consts::PI, std::f64::consts::PI),
            JointKind::Prismatic => rng.range(STROKE.0, STROKE.1),
        });
        let qd = SVector::<f64, 6>::from_fn(|_, _| rng.range(-2.0, 2.0));
        let qdd = SVector::<f64, 6>::from_fn(|_, _| rng.range(-2.0, 2.0));
        let tau = Stanford::inverse_dynamics(&q, &qd, &qdd, &a);
        let g = Stanford::gravity(&q, &a);
        let c = Stanford::coriolis_vector(&q, &qd, &a);
        let m = Stanford::mass_matrix(&q, &a);
        let (dtau_dq, dtau_dqd) = Stanford::inverse_dynamics_derivatives(&q, &qd, &qdd, &a);
        let fd = Stanford::forward_dynamics_derivatives(&q, &qd, &tau, &a)
            .expect("M is positive definite on the Stanford arm's states");
        let dg_dq = Stanford::gravity_derivative(&q, &a);
        let qdd_err = (fd.qdd - qdd).amax() / qdd.amax();
        assert!(
            qdd_err <= 1e-9,
            "forward_dynamics_derivatives(q, q̇, τ(q, q̇, q̈)).qdd differs from q̈ by {qdd_err:e}"
        );
        let mut row: Vec<f64> = Vec::with_capacity(288);
        for v in [&q, &qd, &qdd, &tau, &g, &c] {
            row.extend(v.iter());
        }
        for mat in [
            &m,
            &dtau_dq,
            &dtau_dqd,
            &fd.dqdd_dq,
            &fd.dqdd_dqd,
            &fd.dqdd_dtau,
            &dg_dq,
        ] {
            for i in 0..6 {
                row.extend((0..6).map(|j| mat[(i, j)]));
            }
        }
        debug_assert_eq!(row.len(), header.len());
        let mut line = String::new();
        for (k, x) in row.iter().enumerate() {
            if k > 0 {
                line.push(',');
            }
            write!(line, "{x:e}").expect("writing to a String");
        }
        out += &line;
        out.push('\n');
    }

    match std::env::args().nth(1) {
        Some(path) => {
            std::fs::write(&path, out).unwrap_or_else(|e| panic!("writing {path}: {e}"));
            eprintln!("wrote {STATES} Stanford-arm states to {path}");
        }
        None => print!("{out}"),
    }
}
