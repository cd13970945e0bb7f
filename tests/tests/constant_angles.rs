//! Constant angles that are not multiples of 90°: twists, joint offsets and a prismatic
//! joint's θ. Their sines and cosines are numbers in the derivation (rational points of
//! the unit circle), so the dynamic coefficients absorb them: an arm with every number
//! inline gets K = 1, as a right-angle arm does; with symbolic inertia K is the
//! regressor's rank. Checked against the Robotics Toolbox (`tests/data/rtb_angles.py`
//! writes the fixtures), against `dyngen::numeric`, and against physical properties.
//! The arms are in `tests/src/constant_angle_arms.rs`, which the benchmark shares.

use dyngen::Dynamics;
use dyngen_tests::constant_angle_arms::*;
use dyngen_tests::*;

const TOL: f64 = 1e-12;

fn fixture(name: &str) -> String {
    format!("{}/data/{name}_rtb.json", env!("CARGO_MANIFEST_DIR"))
}

/// A symbolic model's parameters from a fixture's links: `m<i>`, `cx<i>`…`cz<i>`,
/// `Ixx<i>`…`Iyz<i>` (1-based), and `g0` from its gravity.
fn params_from_fixture(names: &[&str], path: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let data: serde_json::Value = serde_json::from_str(&text).expect("json");
    let links = data["links"].as_array().expect("links");
    names
        .iter()
        .map(|name| {
            if *name == "g0" {
                return -data["gravity"][2].as_f64().expect("gravity");
            }
            let split = name.find(|c: char| c.is_ascii_digit()).expect("indexed");
            let (stem, index) = name.split_at(split);
            let link = &links[index.parse::<usize>().expect("index") - 1];
            let inertia = |r: usize, c: usize| link["I"][r][c].as_f64().expect("I");
            match stem {
                "m" => link["m"].as_f64().expect("m"),
                "cx" => link["r"][0].as_f64().expect("r"),
                "cy" => link["r"][1].as_f64().expect("r"),
                "cz" => link["r"][2].as_f64().expect("r"),
                "Ixx" => inertia(0, 0),
                "Iyy" => inertia(1, 1),
                "Izz" => inertia(2, 2),
                "Ixy" => inertia(0, 1),
                "Ixz" => inertia(0, 2),
                "Iyz" => inertia(1, 2),
                other => panic!("no fixture value for {other}"),
            }
        })
        .collect()
}

fn check(w: Agreement, what: &str) {
    eprintln!("{what}: {w:?}");
    assert!(
        w.mass <= TOL && w.gravity <= TOL && w.coriolis <= TOL && w.tau <= TOL,
        "{what}: {w:?}"
    );
}

/// τ's emitted multiplications plus additions.
fn tau_operations(ops: &[(&str, [usize; 4], [usize; 4])]) -> usize {
    let (_, _, emitted) = ops
        .iter()
        .find(|(name, _, _)| *name == "inverse_dynamics")
        .expect("row");
    emitted[0] + emitted[1]
}

/// The rank of the regressor Y stacked over `states` random states (singular values
/// above 1e-9 of the largest): K when no coefficient is a combination of the others.
fn regressor_rank<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    states: usize,
    stroke: (f64, f64),
) -> usize {
    let model = R::model(params);
    let mut rng = SplitMix64(4);
    let mut rows = Vec::new();
    for _ in 0..states {
        let (q, qd, qdd) = random_state::<N>(&model, &mut rng, stroke);
        let y = R::regressor(&q, &qd, &qdd);
        for i in 0..N {
            rows.extend((0..K).map(|k| y[(i, k)]));
        }
    }
    let y = nalgebra::DMatrix::from_row_slice(states * N, K, &rows);
    let sv = y.singular_values();
    let top = sv.max();
    sv.iter().filter(|s| **s > 1e-9 * top).count()
}

#[test]
fn numbers_inline_give_one_coefficient_as_right_angles_do() {
    assert_eq!((Odd5::K, Odd5Right::K, Seven::K), (1, 1, 1));
}

#[test]
fn twists_cost_at_most_twice_the_operations_of_right_angles() {
    let (odd, right) = (
        tau_operations(&Odd5::OPERATIONS),
        tau_operations(&Odd5Right::OPERATIONS),
    );
    eprintln!("tau: {odd} operations with the twists, {right} with right angles");
    assert!(odd <= 2 * right, "{odd} > 2 × {right}");
}

#[test]
fn symbolic_inertia_gets_the_regressor_rank() {
    let p = Odd5InertiaParams::from_values(
        params_from_fixture(&Odd5Inertia::PARAMETER_NAMES, &fixture("odd5"))
            .try_into()
            .expect("length"),
    );
    let rank = regressor_rank::<Odd5Inertia, 5, { Odd5Inertia::K }>(&p, 40, (0.0, 0.5));
    eprintln!("Odd5Inertia: K = {}, rank {rank}", Odd5Inertia::K);
    assert_eq!(rank, Odd5Inertia::K);
    let q = Mod4Params::from_values(
        params_from_fixture(&Mod4::PARAMETER_NAMES, &fixture("mod4"))
            .try_into()
            .expect("length"),
    );
    let rank = regressor_rank::<Mod4, 4, { Mod4::K }>(&q, 40, (0.0, 0.5));
    eprintln!("Mod4: K = {}, rank {rank}", Mod4::K);
    assert_eq!(rank, Mod4::K);
}

#[test]
fn against_the_robotics_toolbox() {
    check(
        against_fixture::<Odd5, 5, { Odd5::K }>(&fixture("odd5"), &Odd5Params::default()),
        "Odd5 vs RTB",
    );
    let p = params_from_fixture(&Odd5Inertia::PARAMETER_NAMES, &fixture("odd5"));
    check(
        against_fixture::<Odd5Inertia, 5, { Odd5Inertia::K }>(
            &fixture("odd5"),
            &Odd5InertiaParams::from_values(p.try_into().expect("length")),
        ),
        "Odd5Inertia vs RTB",
    );
    let p = params_from_fixture(&Mod4::PARAMETER_NAMES, &fixture("mod4"));
    check(
        against_fixture::<Mod4, 4, { Mod4::K }>(
            &fixture("mod4"),
            &Mod4Params::from_values(p.try_into().expect("length")),
        ),
        "Mod4 vs RTB",
    );
    check(
        against_fixture::<Seven, 7, { Seven::K }>(&fixture("seven"), &SevenParams::default()),
        "Seven vs RTB",
    );
}

macro_rules! numeric_and_physics {
    ($name:ident, $robot:ty, $params:expr, $stroke:expr) => {
        #[test]
        fn $name() {
            type R = $robot;
            const N: usize = <$robot>::N;
            const K: usize = <$robot>::K;
            let p = $params;
            check(
                against_numeric::<R, N, K>(&p, 50, 3, $stroke),
                stringify!($name),
            );
            let mut rng = SplitMix64(8);
            for seed in 0..3 {
                let values = random_params(&<$robot>::PARAMETER_NAMES, &mut rng);
                let p = <<R as Dynamics<N, K>>::Params>::from_values(
                    values.try_into().expect("length"),
                );
                check(
                    against_numeric::<R, N, K>(&p, 20, seed, $stroke),
                    "random parameters",
                );
            }
            let ph = physics::<R, N, K>(&p, 50, 5, $stroke);
            eprintln!("{}: {ph:?}", stringify!($name));
            assert!(ph.asymmetry == 0.0 && ph.min_eig_ratio > 0.0, "{ph:?}");
            assert!(
                ph.skew < 1e-7 && ph.split < 1e-12 && ph.cqd < 1e-12,
                "{ph:?}"
            );
            let ex = extended::<R, N, K>(&p, 30, 9, $stroke);
            eprintln!("{}: {ex:?}", stringify!($name));
            assert!(ex.forward_inverse < 1e-9 && ex.regressor < 1e-12, "{ex:?}");
            assert!(ex.kinetic < 1e-12 && ex.potential < 1e-11, "{ex:?}");
        }
    };
}

numeric_and_physics!(odd5, Odd5, Odd5Params::default(), (0.0, 0.5));
numeric_and_physics!(
    odd5_inertia,
    Odd5Inertia,
    Odd5InertiaParams::from_values(
        params_from_fixture(&Odd5Inertia::PARAMETER_NAMES, &fixture("odd5"))
            .try_into()
            .expect("length")
    ),
    (0.0, 0.5)
);
numeric_and_physics!(
    mod4,
    Mod4,
    Mod4Params::from_values(
        params_from_fixture(&Mod4::PARAMETER_NAMES, &fixture("mod4"))
            .try_into()
            .expect("length")
    ),
    (0.0, 0.5)
);
numeric_and_physics!(seven, Seven, SevenParams::default(), (0.0, 0.0));
