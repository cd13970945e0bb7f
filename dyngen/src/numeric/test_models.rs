//! Models and helpers shared by the unit tests of this module.
use crate::model::{Convention, JointKind, Link, Model};

pub use crate::test_kit::SplitMix64;

pub const L1: f64 = 0.7;
pub const L2: f64 = 0.5;
pub const D1: f64 = 0.3;
pub const D2: f64 = 0.2;
pub const M1: f64 = 3.0;
pub const M2: f64 = 2.0;
pub const IZZ1: f64 = 0.1;
pub const IZZ2: f64 = 0.05;
pub const G0: f64 = 9.81;

/// The planar two-link arm of Siciliano et al. §7.3.2, in the x–y plane with gravity
/// along −y.
pub fn planar_2r() -> Model {
    let link = |l: f64, dc: f64, m: f64, izz: f64| Link {
        kind: JointKind::Revolute,
        theta: 0.0,
        d: 0.0,
        a: l,
        alpha: 0.0,
        mass: m,
        com: [dc - l, 0.0, 0.0],
        inertia: [0.0, 0.0, izz, 0.0, 0.0, 0.0],
        ..Default::default()
    };
    Model {
        links: vec![link(L1, D1, M1, IZZ1), link(L2, D2, M2, IZZ2)],
        gravity: [0.0, -G0, 0.0],
        ..Default::default()
    }
}

/// A random symmetric positive-definite inertia tensor satisfying the triangle
/// inequalities: R·diag(principal)·Rᵀ with a random rotation.
pub fn random_inertia(rng: &mut SplitMix64) -> [f64; 6] {
    use nalgebra::{Matrix3, Rotation3, Vector3};
    let a = rng.uniform(0.01, 0.2);
    let b = rng.uniform(0.01, 0.2);
    let c = rng.uniform(0.3, 1.0) * (a + b).min(0.2); // c < a + b keeps it physical
    let axis = Vector3::new(
        rng.uniform(-1.0, 1.0),
        rng.uniform(-1.0, 1.0),
        rng.uniform(0.1, 1.0),
    );
    let rot = Rotation3::from_scaled_axis(axis.normalize() * rng.uniform(0.2, 3.0));
    let i =
        rot.matrix() * Matrix3::from_diagonal(&Vector3::new(a, b, c)) * rot.matrix().transpose();
    crate::model::inertia_entries(&i)
}

/// A six-joint spatial arm with a prismatic third joint, non-zero offsets everywhere,
/// off-centre centres of mass and full inertia tensors, with tilted gravity.
pub fn arm_6dof() -> Model {
    let mut rng = SplitMix64(0x5EED_D1A6);
    let kinds = [
        JointKind::Revolute,
        JointKind::Revolute,
        JointKind::Prismatic,
        JointKind::Revolute,
        JointKind::Revolute,
        JointKind::Revolute,
    ];
    let alphas = [
        std::f64::consts::FRAC_PI_2,
        0.3,
        -std::f64::consts::FRAC_PI_2,
        1.1,
        -0.7,
        0.0,
    ];
    let links = kinds
        .iter()
        .zip(alphas)
        .map(|(&kind, alpha)| Link {
            kind,
            theta: rng.uniform(-0.5, 0.5),
            d: rng.uniform(0.05, 0.4),
            a: rng.uniform(-0.3, 0.4),
            alpha,
            mass: rng.uniform(0.5, 5.0),
            com: [
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
            ],
            inertia: random_inertia(&mut rng),
            ..Default::default()
        })
        .collect();
    Model {
        links,
        gravity: [0.8, -1.3, -9.6],
        ..Default::default()
    }
}

/// A random DH arm of `n` joints (about a third prismatic) in `convention`, with
/// offsets everywhere, off-centre centres of mass, full inertia tensors, friction,
/// rotor inertias, a turned and shifted base, a tool and tilted gravity.
pub fn random_dh_arm(seed: u64, n: usize, convention: Convention) -> Model {
    use crate::model::{compose, Transform};
    let mut rng = SplitMix64(seed);
    let links = (0..n)
        .map(|_| Link {
            kind: if rng.unit() < 0.35 {
                JointKind::Prismatic
            } else {
                JointKind::Revolute
            },
            theta: rng.uniform(-3.0, 3.0),
            d: rng.uniform(-0.4, 0.4),
            a: rng.uniform(-0.4, 0.4),
            alpha: rng.uniform(-3.0, 3.0),
            mass: rng.uniform(0.5, 5.0),
            com: [
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
            ],
            inertia: random_inertia(&mut rng),
            viscous: rng.uniform(0.0, 0.5),
            coulomb: rng.uniform(0.0, 0.3),
            rotor_inertia: rng.uniform(0.0, 0.2),
            ..Default::default()
        })
        .collect();
    let base = compose(&[
        Transform::Trans([rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), 0.5]),
        Transform::RotX(rng.uniform(-1.0, 1.0)),
        Transform::RotZ(rng.uniform(-3.0, 3.0)),
    ]);
    let tool = compose(&[
        Transform::Trans([0.05, rng.uniform(-0.1, 0.1), 0.12]),
        Transform::RotY(rng.uniform(-1.0, 1.0)),
    ]);
    Model {
        links,
        gravity: [0.4, -0.7, -9.7],
        convention,
        base,
        tool,
    }
}

/// A hand-built general arm of six joints: revolute about x, about −y, prismatic
/// along a tilted axis, revolute about a tilted axis (1, 2, −2)/3, prismatic along
/// −y, revolute about z; every origin shifted and turned; with friction, rotor
/// inertias, a turned base, a tool and tilted gravity. Its DH fields are garbage
/// (the general model ignores them).
pub fn general_arm() -> Model {
    use crate::model::{compose, Transform::*};
    let mut rng = SplitMix64(0x06E4_E2A1);
    let r = JointKind::Revolute;
    let p = JointKind::Prismatic;
    let joints: [(JointKind, [f64; 3], [[f64; 4]; 4]); 6] = [
        (
            r,
            [1.0, 0.0, 0.0],
            compose(&[Trans([0.1, -0.05, 0.3]), RotZ(0.4)]),
        ),
        (
            r,
            [0.0, -1.0, 0.0],
            compose(&[Trans([0.25, 0.02, 0.1]), RotX(-0.7), RotY(0.3)]),
        ),
        (
            p,
            [0.6, 0.0, 0.8],
            compose(&[Trans([0.0, 0.3, -0.05]), RotY(1.2)]),
        ),
        (
            r,
            [1.0 / 3.0, 2.0 / 3.0, -2.0 / 3.0],
            compose(&[Trans([-0.1, 0.15, 0.2]), RotX(2.1), RotZ(-0.5)]),
        ),
        (
            p,
            [0.0, -1.0, 0.0],
            compose(&[RotZ(0.9), Trans([0.2, 0.0, 0.05])]),
        ),
        (
            r,
            [0.0, 0.0, 1.0],
            compose(&[RotX(std::f64::consts::FRAC_PI_2), Trans([0.0, 0.08, 0.12])]),
        ),
    ];
    let links = joints
        .iter()
        .map(|&(kind, axis, origin)| Link {
            kind,
            theta: 0.7,
            d: -0.3,
            a: 0.2,
            alpha: 1.1,
            origin,
            axis,
            mass: rng.uniform(0.5, 4.0),
            com: [
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
                rng.uniform(-0.2, 0.2),
            ],
            inertia: random_inertia(&mut rng),
            viscous: rng.uniform(0.0, 0.5),
            coulomb: rng.uniform(0.0, 0.3),
            rotor_inertia: rng.uniform(0.0, 0.2),
            limits: crate::model::JointLimits {
                lower: -2.0,
                upper: 2.0,
                velocity: 3.0,
                effort: 100.0,
            },
        })
        .collect();
    Model {
        links,
        gravity: [0.3, -0.2, -9.81],
        convention: Convention::General,
        base: compose(&[Trans([0.5, -0.2, 1.0]), RotY(0.3), RotZ(-0.8)]),
        tool: compose(&[Trans([0.0, 0.0, 0.1]), RotX(0.4)]),
    }
}

/// Relative closeness: |a − b| ≤ tol·max(1, |b|), the relative error
/// ([`crate::test_kit::relative_error`]) of one number with floor 1.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    crate::test_kit::relative_error(&[a], &[b], 1.0) <= tol
}
