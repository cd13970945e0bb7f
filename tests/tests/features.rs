//! Description features beyond the DH basics, each against the numeric reference:
//! modified and standard DH with angles that are not multiples of 90°, joint offsets,
//! a tilted and translated base, viscous and Coulomb friction, rotor inertia, and
//! values written as expressions.

use dyngen_macros::dynamics;
use dyngen_tests::*;

dynamics! {
    /// Modified DH, a tilted base, friction and rotor inertia on some joints.
    robot TiltedModified {
        convention: modified,
        base: [rotx(180deg), trans(0, 0, 1.2), roty(30deg)],
        gravity: [0, 0, -g0],
        joints: [
            revolute  { theta: q1 + 0.3, d: 0.2, a: 0, alpha: 0, viscous: fv1, coulomb: fc1, rotor: jm1*gr1^2 },
            prismatic { theta: 20deg, d: q2 - 0.1, a: 0.1, alpha: -70deg, viscous: fv2 },
            revolute  { theta: q3 - pi/3, d: 0, a: l3, alpha: 0.5, rotor: jr3 },
            revolute  { theta: q4, d: 0.05, a: 0.02, alpha: 90deg, coulomb: fc4 },
        ],
    }
}

dynamics! {
    /// The same features in standard DH, with radius-of-gyration inertias.
    robot TiltedStandard {
        base: [rotz(45deg), roty(-100deg)],
        gravity: [0.1, -0.2, -g0],
        joints: [
            revolute  { theta: q1, d: d1, a: 0.1, alpha: 1.1, viscous: fv1 },
            revolute  { theta: q2 + 10deg, d: 0, a: a2, alpha: -90deg, rotor: jr2 },
            prismatic { theta: -35deg, d: q3, a: 0, alpha: 0.2, coulomb: fc3, viscous: fv3 },
        ],
        links: [
            { mass: m1, com: [0, 0, -d1/2], inertia: diag(m1*k1^2, m1*k1^2, m1*k1^2/2) },
            _,
            { mass: 1.5, com: [0.01, 0, -0.2], inertia: [0.04, 0.04, 0.002, 0.001, 0, 0] },
        ],
    }
}

fn random(names: &[&str], seed: u64) -> Vec<f64> {
    let mut rng = SplitMix64(seed);
    let mut v = random_params(names, &mut rng);
    // Friction, rotor and gyration parameters: positive and of sensible size.
    for (x, name) in v.iter_mut().zip(names) {
        if name.starts_with("fv")
            || name.starts_with("fc")
            || name.starts_with("jm")
            || name.starts_with("jr")
        {
            *x = rng.uniform(0.05, 0.5);
        }
        if name.starts_with("gr") {
            *x = rng.uniform(2.0, 10.0);
        }
        if name.starts_with('k') {
            *x = rng.uniform(0.05, 0.2);
        }
    }
    v
}

#[test]
fn modified_dh_base_friction_rotor() {
    for seed in 0..5 {
        let p = TiltedModifiedParams::from_values(
            random(&TiltedModified::PARAMETER_NAMES, seed)
                .try_into()
                .expect("length"),
        );
        let w =
            against_numeric::<TiltedModified, 4, { TiltedModified::K }>(&p, 40, seed, (0.1, 0.6));
        assert!(
            w.mass <= 1e-10 && w.gravity <= 1e-10 && w.coriolis <= 1e-10 && w.tau <= 1e-10,
            "{w:?}"
        );
        let ph = physics::<TiltedModified, 4, { TiltedModified::K }>(&p, 40, seed, (0.1, 0.6));
        assert!(
            ph.min_eig_ratio > 0.0 && ph.skew < 1e-7 && ph.split < 1e-12,
            "{ph:?}"
        );
        let ex = extended::<TiltedModified, 4, { TiltedModified::K }>(&p, 40, seed, (0.1, 0.6));
        assert!(
            ex.forward_inverse < 1e-9 && ex.regressor < 1e-12 && ex.friction < 1e-12,
            "{ex:?}"
        );
        assert!(ex.kinetic < 1e-12 && ex.potential < 1e-11, "{ex:?}");
    }
}

#[test]
fn standard_dh_base_friction_rotor_expressions() {
    for seed in 10..15 {
        let p = TiltedStandardParams::from_values(
            random(&TiltedStandard::PARAMETER_NAMES, seed)
                .try_into()
                .expect("length"),
        );
        let w =
            against_numeric::<TiltedStandard, 3, { TiltedStandard::K }>(&p, 40, seed, (0.1, 0.6));
        assert!(
            w.mass <= 1e-10 && w.gravity <= 1e-10 && w.coriolis <= 1e-10 && w.tau <= 1e-10,
            "{w:?}"
        );
        let ex = extended::<TiltedStandard, 3, { TiltedStandard::K }>(&p, 40, seed, (0.1, 0.6));
        assert!(
            ex.forward_inverse < 1e-9 && ex.regressor < 1e-12 && ex.friction < 1e-12,
            "{ex:?}"
        );
    }
}

#[test]
fn friction_and_rotor_are_separate_coefficients() {
    // Viscous and Coulomb friction enter τ through their own coefficients a_k = F.
    let names: Vec<&str> = TiltedModified::COEFFICIENT_EXPRESSIONS.to_vec();
    for f in ["fv1", "fc1", "fv2", "fc4"] {
        assert!(names.contains(&f), "{f} is not a coefficient: {names:?}");
    }
    // The rotor inertia G²J_m joins the diagonal of M: some coefficient contains it.
    assert!(names.iter().any(|e| e.contains("jm1*gr1^2")), "{names:?}");
    // Coulomb friction is zero at rest and odd in q̇.
    let p = TiltedModifiedParams::from_values(
        random(&TiltedModified::PARAMETER_NAMES, 3)
            .try_into()
            .expect("length"),
    );
    let a = TiltedModified::coefficients(&p);
    let zero = nalgebra::SVector::<f64, 4>::zeros();
    assert_eq!(TiltedModified::friction(&zero, &a), zero);
    let qd = nalgebra::SVector::<f64, 4>::from([0.3, -0.2, 0.5, -1.0]);
    let f = TiltedModified::friction(&qd, &a);
    assert!((f + TiltedModified::friction(&(-qd), &a)).norm() < 1e-15);
}

#[test]
fn energy_balance_with_viscous_friction() {
    let p = TiltedStandardParams::from_values(
        random(&TiltedStandard::PARAMETER_NAMES, 12)
            .try_into()
            .expect("length"),
    );
    let p = TiltedStandardParams { fc3: 0.0, ..p }; // Coulomb's jump would spoil RK4's order.
    let drift = energy_balance::<TiltedStandard, 3, { TiltedStandard::K }>(
        &p,
        nalgebra::Vector3::new(0.2, -0.4, 0.5),
        1e-3,
        800,
    );
    assert!(drift < 1e-8, "{drift}");
}

dynamics! {
    /// The planar 2R arm with numeric lengths and gravity, as base-parameter counts in
    /// the identification literature assume.
    robot Planar2RNumeric {
        gravity: [0, -9.81, 0],
        joints: [
            revolute { theta: q1, d: 0, a: 0.7, alpha: 0 },
            revolute { theta: q2, d: 0, a: 0.5, alpha: 0 },
        ],
        links: [
            { mass: m1, com: [cx1, 0, 0], inertia: diag(Ixx1, Iyy1, Izz1) },
            { mass: m2, com: [cx2, 0, 0], inertia: diag(Ixx2, Iyy2, Izz2) },
        ],
    }
}

dynamics! {
    /// The PUMA 560's DH table (Robotics Toolbox, standard DH) with numeric lengths and
    /// gravity, every inertial parameter symbolic (all 60 standard ones).
    robot PumaNumeric {
        gravity: [0, 0, -9.81],
        joints: [
            revolute { theta: q1, d: 0, a: 0, alpha: 90deg },
            revolute { theta: q2, d: 0, a: 0.4318, alpha: 0 },
            revolute { theta: q3, d: 0.15005, a: 0.0203, alpha: -90deg },
            revolute { theta: q4, d: 0.4318, a: 0, alpha: 90deg },
            revolute { theta: q5, d: 0, a: 0, alpha: -90deg },
            revolute { theta: q6, d: 0, a: 0, alpha: 0 },
        ],
    }
}

#[test]
fn numeric_lengths_give_the_base_parameter_count() {
    // The PUMA 560: 36 base parameters out of its 60 standard ones, the count the
    // identification literature reports for it (rotor inertia and friction apart).
    assert_eq!(PumaNumeric::PARAMETER_NAMES.len(), 60);
    assert_eq!(PumaNumeric::K, 36);
    let p = PumaNumericParams::from_values(
        random(&PumaNumeric::PARAMETER_NAMES, 8)
            .try_into()
            .expect("length"),
    );
    let w = against_numeric::<PumaNumeric, 6, { PumaNumeric::K }>(&p, 20, 8, (0.0, 0.0));
    assert!(w.mass <= 1e-10 && w.tau <= 1e-10, "{w:?}");
    // With l₁ and g numeric, m₂l₁d₂ and g m₂d₂ are proportional: the four classical
    // base parameters (ZZ₁ + ZZ₂ + m₂l₁² grouped, ZZ₂ grouped, MX₁ + l₁m₂, MX₂).
    assert_eq!(
        Planar2RNumeric::K,
        4,
        "{:?}",
        Planar2RNumeric::COEFFICIENT_EXPRESSIONS
    );
    // And the symbolic arm keeps them apart: the textbook's five.
    assert_eq!(robots::Planar2R::K, 5);
}

/// Parameter names that are also names in scope where the macro expands: a user's
/// constant, a prelude variant (`None`), the robot's own name. The generated code
/// never binds a parameter name in a pattern, so these still build and are right.
mod names_in_scope {
    #![allow(non_upper_case_globals, dead_code)]
    use super::*;

    const l1: f64 = 123.0;

    dynamics! {
        robot Clash {
            gravity: [0, 0, -g0],
            joints: [
                revolute { theta: q1, d: 0, a: l1, alpha: 90deg },
                revolute { theta: q2, d: None, a: Clash, alpha: 0 },
            ],
        }
    }

    #[test]
    fn parameters_named_like_items_in_scope() {
        for name in ["l1", "None", "Clash"] {
            assert!(
                Clash::PARAMETER_NAMES.contains(&name),
                "{:?}",
                Clash::PARAMETER_NAMES
            );
        }
        let values = random(&Clash::PARAMETER_NAMES, 5);
        let p = ClashParams::from_values(values.clone().try_into().expect("length"));
        assert_eq!(p.values().to_vec(), values);
        let w = against_numeric::<Clash, 2, { Clash::K }>(&p, 40, 5, (0.0, 0.0));
        assert!(
            w.mass <= 1e-10 && w.gravity <= 1e-10 && w.coriolis <= 1e-10 && w.tau <= 1e-10,
            "{w:?}"
        );
    }
}

dynamics! {
    /// A tool offset (and a turned base): kept in `model()` for `numeric::tool_pose`.
    robot WithTool {
        base: [rotx(180deg), trans(0, 0, 1.2)],
        tool: [trans(0, 0, 0.15), rotz(90deg)],
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1, d: 0.3, a: 0, alpha: 90deg },
            revolute { theta: q2, d: 0, a: 0.4, alpha: 0 },
        ],
    }
}

/// The description's base and tool reach `model()`, and `tool_pose` places the tool
/// 0.15 along the flange's z axis, turned 90° about it.
#[test]
fn tool_offset_reaches_the_model_and_the_pose() {
    use dyngen::{compose, Transform};
    let p = WithToolParams::from_values(
        random(&WithTool::PARAMETER_NAMES, 3)
            .try_into()
            .expect("length"),
    );
    let mut model = WithTool::model(&p);
    assert_eq!(
        model.tool,
        compose(&[
            Transform::Trans([0.0, 0.0, 0.15]),
            Transform::RotZ(std::f64::consts::FRAC_PI_2)
        ])
    );
    let mut rng = SplitMix64(4);
    for _ in 0..10 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let t = dyngen::numeric::tool_pose(&model, &q).expect("2 joints");
        let tool = model.tool;
        model.tool = compose(&[]);
        let flange = dyngen::numeric::tool_pose(&model, &q).expect("2 joints");
        model.tool = tool;
        for k in 0..3 {
            let want = flange[(k, 3)] + 0.15 * flange[(k, 2)];
            assert!((t[(k, 3)] - want).abs() < 1e-14, "{t} {flange}");
            // x of the tool = y of the flange (Rz(90°)).
            assert!((t[(k, 0)] - flange[(k, 1)]).abs() < 1e-14);
        }
    }
}

dynamics! {
    /// A twist angle and a joint offset given as parameters: they sit inside sines and
    /// cosines, so the Newton–Euler form does not apply and the expanded forms are used.
    robot SymbolicTwist {
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1, d: d1, a: a1, alpha: al1 },
            revolute { theta: q2 + th2, d: 0, a: a2, alpha: 90deg },
            prismatic { theta: 0, d: q3, a: 0, alpha: 0 },
        ],
    }
}

dynamics! {
    /// One joint (the scalar sin/cos path) and a purely prismatic arm (none at all).
    robot Pendulum {
        gravity: [0, -g0, 0],
        joints: [revolute { theta: q1, d: 0, a: l1, alpha: 0 }],
    }
}

dynamics! {
    robot Gantry {
        gravity: [0, 0, -g0],
        joints: [
            prismatic { theta: 0, d: q1, a: 0, alpha: -90deg },
            prismatic { theta: -90deg, d: q2, a: 0, alpha: -90deg },
            prismatic { theta: 0, d: q3, a: 0, alpha: 0 },
        ],
    }
}

/// The general paths against the numeric reference: parameters inside trigonometric
/// functions (expanded forms), one joint, no revolute joint.
#[test]
fn symbolic_twist_one_joint_and_no_revolute_joint() {
    for seed in 40..43 {
        let p = SymbolicTwistParams::from_values(
            random(&SymbolicTwist::PARAMETER_NAMES, seed)
                .try_into()
                .expect("length"),
        );
        let w = against_numeric::<SymbolicTwist, 3, { SymbolicTwist::K }>(&p, 40, seed, (0.1, 0.8));
        assert!(
            w.mass <= 1e-10 && w.gravity <= 1e-10 && w.coriolis <= 1e-10 && w.tau <= 1e-10,
            "{w:?}"
        );
        let ex = extended::<SymbolicTwist, 3, { SymbolicTwist::K }>(&p, 40, seed, (0.1, 0.8));
        assert!(ex.forward_inverse < 1e-9 && ex.regressor < 1e-12, "{ex:?}");
        // The expanded form of C q̇ + g (Newton–Euler does not apply here).
        let a = SymbolicTwist::coefficients(&p);
        let model = SymbolicTwist::model(&p);
        let mut rng = SplitMix64(seed);
        for _ in 0..20 {
            let (q, qd, _) = random_state::<3>(&model, &mut rng, (0.1, 0.8));
            let h = SymbolicTwist::nonlinear_effects(&q, &qd, &a);
            let two = SymbolicTwist::coriolis_vector(&q, &qd, &a) + SymbolicTwist::gravity(&q, &a);
            assert!(relative_error(h.as_slice(), two.as_slice(), 1e-300) < 1e-12);
        }
        let p = PendulumParams::from_values(
            random(&Pendulum::PARAMETER_NAMES, seed)
                .try_into()
                .expect("length"),
        );
        let w = against_numeric::<Pendulum, 1, { Pendulum::K }>(&p, 40, seed, (0.0, 0.0));
        // One revolute joint: M is constant, so C = 0 exactly (the numeric reference's
        // c is rounding residue, so its relative comparison means nothing).
        assert!(
            w.mass <= 1e-12 && w.gravity <= 1e-12 && w.tau <= 1e-12,
            "{w:?}"
        );
        let a = Pendulum::coefficients(&p);
        let q = nalgebra::SVector::<f64, 1>::new(0.7);
        let qd = nalgebra::SVector::<f64, 1>::new(-1.3);
        assert_eq!(Pendulum::coriolis_vector(&q, &qd, &a)[0], 0.0);
        assert_eq!(Pendulum::coriolis_matrix(&q, &qd, &a)[(0, 0)], 0.0);
        let p = GantryParams::from_values(
            random(&Gantry::PARAMETER_NAMES, seed)
                .try_into()
                .expect("length"),
        );
        let w = against_numeric::<Gantry, 3, { Gantry::K }>(&p, 40, seed, (0.1, 1.0));
        assert!(
            w.mass <= 1e-12 && w.gravity <= 1e-12 && w.coriolis <= 1e-12 && w.tau <= 1e-12,
            "{w:?}"
        );
        let ex = extended::<Gantry, 3, { Gantry::K }>(&p, 40, seed, (0.1, 1.0));
        assert!(ex.forward_inverse < 1e-9 && ex.regressor < 1e-12, "{ex:?}");
    }
}
