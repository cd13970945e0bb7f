//! URDF arms against Pinocchio: the UR5, the Franka Panda and the Unitree Z1 read from
//! their URDF files (example-robot-data 6.0.0, `tests/data/urdf/`), with τ, M, g and
//! C q̇ at 50 states each as Pinocchio 4.1 computes them (`tests/data/pinocchio_urdf.py`
//! writes `tests/data/<arm>_pinocchio.json`); and the same against `dyngen::numeric`
//! on the generated `model()`.

use dyngen::{numeric, Convention, Dynamics};
use dyngen_macros::dynamics;
use dyngen_tests::{pinocchio_fixture, relative_error, PinocchioState};
use nalgebra::{SMatrix, SVector};

dynamics! {
    /// The UR5 from its URDF file, inertial data as parameters (the file's defaults).
    robot Ur5Urdf { urdf: "data/urdf/ur5_robot.urdf" }
}

dynamics! {
    /// The Panda: the fingers are off the chain to joint 7, so held at 0 and merged
    /// into link 7 with the hand.
    robot PandaUrdf { urdf: "data/urdf/panda.urdf", last_joint: panda_joint7 }
}

dynamics! {
    /// The Z1 (axes y and x among z), its gripper held, inertial data as numbers.
    robot Z1Urdf {
        urdf: "data/urdf/z1.urdf",
        last_joint: joint6,
        lock: { jointGripper: 0 },
        inertial: numbers,
    }
}

const TOL: f64 = 1e-12;

/// The largest difference of an entry relative to max(1, |its reference|): the
/// relative error with floor 1 of each entry alone, so that a small entry is held to
/// its own size and not to the matrix's largest.
fn rel<const R: usize, const C: usize>(x: &SMatrix<f64, R, C>, y: &SMatrix<f64, R, C>) -> f64 {
    x.iter()
        .zip(y.iter())
        .map(|(a, b)| relative_error(&[*a], &[*b], 1.0))
        .fold(0.0, f64::max)
}

/// The generated functions and `dyngen::numeric` on `model()` against every state of
/// the fixture: the worst relative differences (generated, numeric).
fn against_pinocchio<R: Dynamics<N, K>, const N: usize, const K: usize>(
    arm: &str,
    params: &R::Params,
) -> (f64, f64) {
    let data = pinocchio_fixture(arm);
    let a = R::coefficients(params);
    let model = R::model(params);
    assert_eq!(model.convention, Convention::General);
    let states = data["states"].as_array().expect("states");
    assert!(states.len() >= 50);
    let (mut worst, mut worst_numeric) = (0.0f64, 0.0f64);
    for s in states {
        let PinocchioState {
            q,
            qd,
            qdd,
            tau,
            m,
            g,
            c,
        } = PinocchioState::<N>::read(s);
        worst = worst
            .max(rel(&R::inverse_dynamics(&q, &qd, &qdd, &a), &tau))
            .max(rel(&R::mass_matrix(&q, &a), &m))
            .max(rel(&R::gravity(&q, &a), &g))
            .max(rel(&R::coriolis_vector(&q, &qd, &a), &c))
            .max(rel(&(R::coriolis_matrix(&q, &qd, &a) * qd), &c));
        let nt = numeric::inverse_dynamics(&model, q.as_slice(), qd.as_slice(), qdd.as_slice())
            .expect("τ");
        let nm = numeric::mass_matrix(&model, q.as_slice()).expect("M");
        let ng = numeric::gravity(&model, q.as_slice()).expect("g");
        worst_numeric = worst_numeric
            .max(rel(&SVector::<f64, N>::from_column_slice(&nt), &tau))
            .max(rel(
                &SMatrix::<f64, N, N>::from_column_slice(nm.as_slice()),
                &m,
            ))
            .max(rel(&SVector::<f64, N>::from_column_slice(&ng), &g));
    }
    eprintln!("{arm}: generated {worst:e}, numeric {worst_numeric:e} (K = {K})");
    (worst, worst_numeric)
}

#[test]
fn ur5_matches_pinocchio() {
    let (w, n) = against_pinocchio::<Ur5Urdf, 6, { Ur5Urdf::K }>("ur5", &Ur5UrdfParams::default());
    assert!(w <= TOL && n <= TOL, "{w:e} {n:e}");
}

#[test]
fn panda_matches_pinocchio() {
    let (w, n) =
        against_pinocchio::<PandaUrdf, 7, { PandaUrdf::K }>("panda", &PandaUrdfParams::default());
    assert!(w <= TOL && n <= TOL, "{w:e} {n:e}");
}

#[test]
fn z1_matches_pinocchio() {
    let (w, n) = against_pinocchio::<Z1Urdf, 6, { Z1Urdf::K }>("z1", &Z1UrdfParams::default());
    assert!(w <= TOL && n <= TOL, "{w:e} {n:e}");
}

/// With the file's numbers as constants the coefficients are the base parameters:
/// far fewer than with the inertial data as parameters.
#[test]
fn numbers_give_few_coefficients() {
    eprintln!(
        "K: UR5 {} (parameters), Panda {} (parameters), Z1 {} (numbers)",
        Ur5Urdf::K,
        PandaUrdf::K,
        Z1Urdf::K
    );
    assert_eq!(Z1Urdf::K, 1);
}

/// The chain's joints, limits and merged masses as Pinocchio reads them.
#[test]
fn joints_and_masses_as_pinocchio_reads_them() {
    for (arm, model) in [
        ("ur5", Ur5Urdf::model(&Ur5UrdfParams::default())),
        ("panda", PandaUrdf::model(&PandaUrdfParams::default())),
        ("z1", Z1Urdf::model(&Z1UrdfParams::default())),
    ] {
        let data = pinocchio_fixture(arm);
        let joints = data["joints"].as_array().expect("joints");
        assert_eq!(joints.len(), model.dof(), "{arm}");
        let total: f64 = model.links.iter().map(|l| l.mass).sum();
        let expected = data["total_mass"].as_f64().expect("total mass");
        assert!(
            (total - expected).abs() <= 1e-12 * expected,
            "{arm}: {total} vs {expected}"
        );
        for (j, link) in joints.iter().zip(&model.links) {
            let near = |x: f64, y: &serde_json::Value| {
                let y = y.as_f64().expect("number");
                assert!(
                    (x - y).abs() <= 1e-12 * y.abs().max(1.0),
                    "{arm} {}: {x} vs {y}",
                    j["name"]
                );
            };
            near(link.limits.lower, &j["lower"]);
            near(link.limits.upper, &j["upper"]);
            near(link.limits.velocity, &j["velocity"]);
            near(link.limits.effort, &j["effort"]);
            for k in 0..3 {
                near(link.axis[k], &j["axis"][k]);
            }
            // The merged body in the link frame: mass, centre of mass, inertia about it.
            let body = &j["body"];
            near(link.mass, &body["mass"]);
            for k in 0..3 {
                near(link.com[k], &body["lever"][k]);
            }
            let i = link.inertia_matrix();
            for r in 0..3 {
                for c in 0..3 {
                    near(i[(r, c)], &body["inertia"][r][c]);
                }
            }
        }
    }
}

/// The same arm written both ways: the Panda's URDF link frames are the frames of its
/// modified-DH table (`robots::Panda`), except that the table's frame 7 sits at the
/// flange, d₇ = 0.107 m further along z₇. With the URDF's merged inertial data moved
/// there, the DH model gives the URDF model's τ, M and g to rounding.
#[test]
fn panda_from_urdf_and_from_dh_agree() {
    use robots::panda::Panda;
    let urdf = PandaUrdf::model(&PandaUrdfParams::default());
    let d7 = 0.107;
    let value = |name: &str| -> f64 {
        let (stem, i) = name.split_at(
            name.find(|c: char| c.is_ascii_digit())
                .unwrap_or(name.len()),
        );
        let link = i
            .parse::<usize>()
            .ok()
            .filter(|&i| i > 0)
            .map(|i| &urdf.links[i - 1]);
        let inertia = |k: usize| link.expect("link").inertia[k];
        match (stem, i) {
            ("d", "1") => 0.333,
            ("d", "3") => 0.316,
            ("l", "4") => 0.0825,
            ("l", "5") => -0.0825,
            ("d", "5") => 0.384,
            ("l", "7") => 0.088,
            ("d", "7") => d7,
            ("g", "0") => 9.81,
            ("m", _) => link.expect("link").mass,
            ("cx", _) => link.expect("link").com[0],
            ("cy", _) => link.expect("link").com[1],
            ("cz", "7") => link.expect("link").com[2] - d7,
            ("cz", _) => link.expect("link").com[2],
            ("Ixx", _) => inertia(0),
            ("Iyy", _) => inertia(1),
            ("Izz", _) => inertia(2),
            ("Ixy", _) => inertia(3),
            ("Ixz", _) => inertia(4),
            ("Iyz", _) => inertia(5),
            _ => panic!("no value for {name}"),
        }
    };
    let values: Vec<f64> = Panda::PARAMETER_NAMES.iter().map(|n| value(n)).collect();
    let dh = robots::panda::PandaParams::from_values(values.try_into().expect("length"));
    let (a_dh, a_urdf) = (
        Panda::coefficients(&dh),
        PandaUrdf::coefficients(&PandaUrdfParams::default()),
    );
    let mut worst = 0.0f64;
    let mut x = 0.37f64;
    let mut next = || {
        // A fixed sequence in [−2, 2] (no random-number dependency).
        x = (x * 7919.0 + 0.123).fract();
        4.0 * x - 2.0
    };
    for _ in 0..50 {
        let q = SVector::<f64, 7>::from_fn(|_, _| next());
        let qd = SVector::<f64, 7>::from_fn(|_, _| next());
        let qdd = SVector::<f64, 7>::from_fn(|_, _| next());
        let tau = PandaUrdf::inverse_dynamics(&q, &qd, &qdd, &a_urdf);
        worst = worst
            .max(rel(&Panda::inverse_dynamics(&q, &qd, &qdd, &a_dh), &tau))
            .max(rel(
                &Panda::mass_matrix(&q, &a_dh),
                &PandaUrdf::mass_matrix(&q, &a_urdf),
            ))
            .max(rel(
                &Panda::gravity(&q, &a_dh),
                &PandaUrdf::gravity(&q, &a_urdf),
            ));
    }
    eprintln!("Panda, DH against URDF: {worst:e}");
    assert!(worst <= TOL, "{worst:e}");
}
