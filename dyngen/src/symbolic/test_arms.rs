//! Descriptions the symbolic modules' unit tests derive.

/// The planar 2R arm of docs/derivation.md (`robots::Planar2R`): gravity g₀ along −y₀,
/// the centre of mass of link i on its x axis at d_i from joint i.
pub(super) const PLANAR_2R: &str = "
    robot Planar2R {
        gravity: [0, -g0, 0],
        joints: [
            revolute { theta: q1, d: 0, a: l1, alpha: 0 },
            revolute { theta: q2, d: 0, a: l2, alpha: 0 },
        ],
        links: [
            { mass: m1, com: [d1 - l1, 0, 0], inertia: diag(Ixx1, Iyy1, Izz1) },
            { mass: m2, com: [d2 - l2, 0, 0], inertia: diag(Ixx2, Iyy2, Izz2) },
        ],
    }";
