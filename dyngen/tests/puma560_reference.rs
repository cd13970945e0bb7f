//! The numeric reference algorithms against outside data: the PUMA 560 as computed by
//! Peter Corke's Robotics Toolbox for Python (`rtb.models.DH.Puma560()`, motor inertia,
//! gearing and friction switched off), at 50 states.
//!
//! The data file is `tests/data/puma560.json` in this repository (schema
//! `rtb-dh-oracle/1`, see `tests/data/README.md`). Its conventions are the ones of
//! [`dyngen::Model`]: standard DH, centres of mass and inertias (about the centre of
//! mass) in the link frame, gravity as an acceleration in the base frame, τ = M·q̈ + C·q̇ + g.
//! The same arm written in the general joint model (`Model::general_form`) is checked
//! against the same data.

use dyngen::nalgebra::DMatrix;
use dyngen::numeric::{coriolis_vector, gravity, inverse_dynamics, mass_matrix};
use dyngen::{Convention, JointKind, Link, Model};
use serde_json::Value;

const REFERENCE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/puma560.json");

/// Relative tolerance, relative to the largest entry of the reference quantity.
const REL_TOL: f64 = 1e-9;
/// Absolute floor for quantities that are (nearly) zero.
const ABS_FLOOR: f64 = 1e-12;

fn load() -> Value {
    let text = std::fs::read_to_string(REFERENCE)
        .unwrap_or_else(|e| panic!("cannot read the reference data {REFERENCE}: {e}"));
    serde_json::from_str(&text).expect("reference data is valid JSON")
}

fn num(v: &Value) -> f64 {
    v.as_f64()
        .unwrap_or_else(|| panic!("expected a number, got {v}"))
}

fn vector(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("expected an array, got {v}"))
        .iter()
        .map(num)
        .collect()
}

fn matrix(v: &Value) -> Vec<Vec<f64>> {
    v.as_array()
        .unwrap_or_else(|| panic!("expected an array of rows, got {v}"))
        .iter()
        .map(vector)
        .collect()
}

/// Builds the numeric model from the JSON's links.
///
/// The toolbox computes a revolute link's transform with θ = q + offset and the stored d
/// (its stored θ is not used), and a prismatic link's with d = q + offset and the stored
/// θ. In [`Link`] the offset lives in `theta` (revolute) or `d` (prismatic). The unused
/// field is zero in this data set, which is asserted, so the mapping is unambiguous.
fn build_model(data: &Value) -> Model {
    let links = data["links"]
        .as_array()
        .expect("links")
        .iter()
        .enumerate()
        .map(|(i, l)| {
            // Motor and friction terms must be off: the numeric model has none.
            assert_eq!(num(&l["Jm"]), 0.0, "link {i}: Jm");
            assert_eq!(num(&l["G"]), 1.0, "link {i}: G");
            assert_eq!(num(&l["B"]), 0.0, "link {i}: B");
            assert_eq!(vector(&l["Tc"]), [0.0, 0.0], "link {i}: Tc");
            let (theta, d, offset) = (num(&l["theta"]), num(&l["d"]), num(&l["offset"]));
            let (kind, theta, d) = match l["joint_type"].as_str() {
                Some("R") => {
                    assert_eq!(
                        theta, 0.0,
                        "link {i}: a revolute joint's stored theta is unused"
                    );
                    (JointKind::Revolute, offset, d)
                }
                Some("P") => {
                    assert_eq!(d, 0.0, "link {i}: a prismatic joint's stored d is unused");
                    (JointKind::Prismatic, theta, offset)
                }
                other => panic!("link {i}: unknown joint_type {other:?}"),
            };
            let r = vector(&l["r"]);
            let inertia = matrix(&l["I"]);
            assert_eq!(r.len(), 3);
            assert_eq!(inertia.len(), 3);
            let symmetric = (0..3).all(|a| (0..3).all(|b| inertia[a][b] == inertia[b][a]));
            assert!(symmetric, "link {i}: I is symmetric");
            Link {
                kind,
                theta,
                d,
                a: num(&l["a"]),
                alpha: num(&l["alpha"]),
                mass: num(&l["m"]),
                com: [r[0], r[1], r[2]],
                inertia: [
                    inertia[0][0],
                    inertia[1][1],
                    inertia[2][2],
                    inertia[0][1],
                    inertia[0][2],
                    inertia[1][2],
                ],
                ..Default::default()
            }
        })
        .collect();
    let g = vector(&data["gravity"]);
    Model {
        links,
        gravity: [g[0], g[1], g[2]],
        ..Default::default()
    }
}

/// Worst error of `got` against `want`, as a fraction of the allowed tolerance
/// max(REL_TOL·max|want|, ABS_FLOOR); panics above 1.
fn check(what: &str, state: usize, got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len(), "state {state}: {what} length");
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let tol = (REL_TOL * scale).max(ABS_FLOOR);
    let err = got
        .iter()
        .zip(want)
        .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(
        err <= tol,
        "state {state}: {what} differs by {err:e} (tolerance {tol:e})\n got:  {got:?}\n want: {want:?}"
    );
    if scale > 0.0 {
        err / scale
    } else {
        0.0
    }
}

fn flatten(m: &DMatrix<f64>) -> Vec<f64> {
    // Row-major, to match the JSON's rows.
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| m[(i, j)]))
        .collect()
}

#[test]
fn puma560_matches_robotics_toolbox() {
    let data = load();
    assert_eq!(data["schema"], "rtb-dh-oracle/1");
    assert_eq!(data["convention"], "standard_DH");
    let identity = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    for key in ["base", "tool"] {
        let t = matrix(&data[key]);
        assert_eq!(
            t,
            identity.map(|r| r.to_vec()).to_vec(),
            "{key} is the identity"
        );
    }
    let dh = build_model(&data);
    let n = data["n"].as_u64().expect("n") as usize;
    assert_eq!(dh.dof(), n);
    // The same arm in the general joint model (origins and axes, moved link frames).
    let general = dh.general_form();
    assert_eq!(general.convention, Convention::General);

    let states = data["states"].as_array().expect("states");
    assert_eq!(states.len(), 50);
    for model in [&dh, &general] {
        check_states(model, states, n);
    }
}

fn check_states(model: &Model, states: &[Value], n: usize) {
    let mut worst = [0.0f64; 4];
    for (k, s) in states.iter().enumerate() {
        let q = vector(&s["q"]);
        let qd = vector(&s["qd"]);
        let qdd = vector(&s["qdd"]);
        let m_ref: Vec<f64> = matrix(&s["M"]).concat();
        assert_eq!(m_ref.len(), n * n);

        let tau = inverse_dynamics(model, &q, &qd, &qdd).unwrap();
        let m = mass_matrix(model, &q).unwrap();
        let g = gravity(model, &q).unwrap();
        let cqd = coriolis_vector(model, &q, &qd).unwrap();

        worst[0] = worst[0].max(check("tau", k, &tau, &vector(&s["tau"])));
        worst[1] = worst[1].max(check("M", k, &flatten(&m), &m_ref));
        worst[2] = worst[2].max(check("g", k, &g, &vector(&s["g"])));
        worst[3] = worst[3].max(check("Cqd", k, &cqd, &vector(&s["Cqd"])));
    }
    eprintln!(
        "PUMA 560 ({:?}) worst relative errors: tau {:.2e}, M {:.2e}, g {:.2e}, Cqd {:.2e}",
        model.convention, worst[0], worst[1], worst[2], worst[3]
    );
}
