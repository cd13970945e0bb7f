//! States and the generated dynamics of one robot, as CSV, for the side-by-side
//! comparison with Pinocchio in `tests/pinocchio/` (whose C++ program reads this file
//! and checks its own τ, M, g, C q̇ + g and their derivatives against these values
//! before timing anything). Two robots:
//!
//! - `Stanford` (the default): the Stanford arm with the Robotics Toolbox parameters
//!   (`stanford::rtb_params`), N = 6;
//! - `PandaUrdf`: the Franka Panda read from `tests/data/urdf/panda.urdf` up to
//!   `panda_joint7` (`robots::PandaUrdf`) with the URDF's own inertias
//!   (`PandaUrdfParams::default()`), N = 7.
//!
//! Run: `cargo run --release -p dyngen-tools --bin pinocchio_states -- [--robot
//! Stanford|PandaUrdf] [states.csv]` (without a path it writes to standard output).
//!
//! One header line, then one line per state with 6 N + 7 N² columns (Stanford: 288,
//! PandaUrdf: 385): `q1..qN, qd1..qdN, qdd1..qddN` (the state), then the generated
//! `tau1..tauN` (`inverse_dynamics`), `g1..gN` (`gravity`), `c1..cN`
//! (`coriolis_vector`, C(q, q̇) q̇ without gravity) and `M11, M12, …, MNN`
//! (`mass_matrix`, row-major), then the derivatives, each an N × N matrix written
//! row-major as `NAME{i}{j}` (i, j = 1..N, written one after the other without a
//! separator; entry ∂y_i/∂x_j):
//!
//! | columns | dyngen | meaning |
//! | --- | --- | --- |
//! | `dtau_dq11..dtau_dqNN` | `inverse_dynamics_derivatives(q, q̇, q̈).0` | ∂τ/∂q |
//! | `dtau_dqd11..dtau_dqdNN` | `inverse_dynamics_derivatives(q, q̇, q̈).1` | ∂τ/∂q̇ |
//! | `dqdd_dq11..dqdd_dqNN` | `forward_dynamics_derivatives(q, q̇, τ).dqdd_dq` | ∂q̈/∂q |
//! | `dqdd_dqd11..dqdd_dqdNN` | `forward_dynamics_derivatives(q, q̇, τ).dqdd_dqd` | ∂q̈/∂q̇ |
//! | `Minv11..MinvNN` | `forward_dynamics_derivatives(q, q̇, τ).dqdd_dtau` | ∂q̈/∂τ = M⁻¹ |
//! | `dg_dq11..dg_dqNN` | `gravity_derivative(q)` | ∂g/∂q |
//!
//! The `NAME{i}{j}` scheme is unambiguous only for N ≤ 9 (for N ≥ 10, `M111` could be
//! (1, 11) or (11, 1)); both robots here have N ≤ 7, and `main` refuses N ≥ 10.
//!
//! The forward derivatives are taken at (q, q̇, τ) with τ this state's `tau`, so their q̈
//! is the state's q̈ (checked here to 1e-9). Consumers should find columns by header
//! name. Numbers are printed in Rust's shortest round-trip form, so they are read back
//! exactly.
//!
//! The 64 states are the ring `robots/benches/dynamics.rs` times for the same robot
//! (`dyngen_tests::random_state` from `BENCHMARK_SEED`, the same ranges): revolute angles in [−π, π), prismatic
//! joints in the robot's stroke (Stanford's joint 3: [0.3, 1.3) m; the Panda has none),
//! rates and accelerations in [−2, 2).

use dyngen::Derivatives;
use dyngen_tests::{random_state, SplitMix64, BENCHMARK_SEED};
use robots::stanford::{rtb_params, Stanford};
use robots::{PandaUrdf, PandaUrdfParams};
use std::fmt::Write as _;

/// The size of `robots/benches/dynamics.rs`'s ring (its seed and generator are shared).
const STATES: usize = 64;
/// The prismatic strokes `robots/benches/dynamics.rs` gives these robots; keep in sync.
const STANFORD_STROKE: (f64, f64) = (0.3, 1.3);
const PANDA_URDF_STROKE: (f64, f64) = (0.0, 0.0);

/// The N × N matrices of a line, in order (see the table above).
const MATRICES: [&str; 7] = [
    "M", "dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd", "Minv", "dg_dq",
];

/// The CSV text (header and `STATES` lines) for robot `R`.
fn states<R: Derivatives<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    stroke: (f64, f64),
) -> String {
    assert!(
        N <= 9,
        "the NAME{{i}}{{j}} column names are ambiguous for N >= 10"
    );
    let model = R::model(params);
    let a = R::coefficients(params);
    assert_eq!(model.links.len(), N);

    let mut out = String::new();
    let mut header: Vec<String> = Vec::new();
    for prefix in ["q", "qd", "qdd", "tau", "g", "c"] {
        header.extend((1..=N).map(|i| format!("{prefix}{i}")));
    }
    for prefix in MATRICES {
        for i in 1..=N {
            header.extend((1..=N).map(|j| format!("{prefix}{i}{j}")));
        }
    }
    out += &header.join(",");
    out.push('\n');

    let mut rng = SplitMix64(BENCHMARK_SEED);
    for _ in 0..STATES {
        let (q, qd, qdd) = random_state::<N>(&model, &mut rng, stroke);
        let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
        let g = R::gravity(&q, &a);
        let c = R::coriolis_vector(&q, &qd, &a);
        let m = R::mass_matrix(&q, &a);
        let (dtau_dq, dtau_dqd) = R::inverse_dynamics_derivatives(&q, &qd, &qdd, &a);
        let fd = R::forward_dynamics_derivatives(&q, &qd, &tau, &a)
            .unwrap_or_else(|_| panic!("M is not positive definite on a state of {}", R::NAME));
        let dg_dq = R::gravity_derivative(&q, &a);
        let qdd_err = (fd.qdd - qdd).amax() / qdd.amax();
        assert!(
            qdd_err <= 1e-9,
            "forward_dynamics_derivatives(q, q̇, τ(q, q̇, q̈)).qdd differs from q̈ by {qdd_err:e}"
        );
        let mut row: Vec<f64> = Vec::with_capacity(header.len());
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
            for i in 0..N {
                row.extend((0..N).map(|j| mat[(i, j)]));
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
    out
}

fn main() {
    let mut robot = String::from("Stanford");
    let mut path = None;
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--robot" => robot = args.next().expect("--robot needs a name"),
            _ => path = Some(arg),
        }
    }
    let (name, out) = match robot.to_lowercase().as_str() {
        "stanford" => (
            "Stanford-arm",
            states::<Stanford, 6, { Stanford::K }>(&rtb_params(), STANFORD_STROKE),
        ),
        "pandaurdf" | "panda" => (
            "PandaUrdf",
            states::<PandaUrdf, 7, { PandaUrdf::K }>(
                &PandaUrdfParams::default(),
                PANDA_URDF_STROKE,
            ),
        ),
        other => {
            eprintln!("unknown robot {other:?}: Stanford or PandaUrdf");
            std::process::exit(2);
        }
    };
    match path {
        Some(path) => {
            std::fs::write(&path, out).unwrap_or_else(|e| panic!("writing {path}: {e}"));
            eprintln!("wrote {STATES} {name} states to {path}");
        }
        None => print!("{out}"),
    }
}
