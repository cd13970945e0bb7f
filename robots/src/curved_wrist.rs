//! A six-joint arm with a curved wrist: two wrist twists of 55° and a 100° offset on
//! the last joint, as curved-wrist arms have, so its rotations are dense rather than
//! made of 0 and ±1. Standard DH; the geometry is numeric (illustrative numbers chosen
//! here, not a product's datasheet), every link's mass, centre of mass and inertia
//! tensor and g₀ are parameters.

use dyngen_macros::dynamics;

dynamics! {
    /// A curved-wrist 6R arm: shoulder, elbow and three wrist joints whose axes meet at
    /// 55° instead of 90°. Gravity g₀ acts along −z₀.
    pub robot CurvedWrist {
        derivatives: true,
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1,          d: 0.2755,  a: 0,    alpha: 90deg },
            revolute { theta: q2 - 90deg,  d: 0,       a: 0.41, alpha: 180deg },
            revolute { theta: q3 + 90deg,  d: -0.0098, a: 0,    alpha: 90deg },
            revolute { theta: q4,          d: -0.25,   a: 0,    alpha: 55deg },
            revolute { theta: q5 + 180deg, d: -0.086,  a: 0,    alpha: 55deg },
            revolute { theta: q6 - 100deg, d: -0.2,    a: 0,    alpha: 180deg },
        ],
    }
}

/// Illustrative numbers: links of 1.5, 2.0, 1.0, 0.6, 0.6 and 0.5 kg with their centres
/// of mass off the joint axes and full inertia tensors (positive definite, triangle
/// inequality held); g₀ = 9.81 m/s².
pub fn sample_params() -> CurvedWristParams {
    CurvedWristParams {
        g0: 9.81,
        m1: 1.5,
        cx1: 0.0,
        cy1: -0.02,
        cz1: -0.12,
        Ixx1: 0.010,
        Iyy1: 0.009,
        Izz1: 0.004,
        Ixy1: 0.0002,
        m2: 2.0,
        cx2: -0.2,
        cy2: 0.0,
        cz2: 0.02,
        Ixx2: 0.003,
        Iyy2: 0.030,
        Izz2: 0.030,
        Ixz2: -0.0005,
        m3: 1.0,
        cx3: 0.0,
        cy3: -0.06,
        cz3: -0.01,
        Ixx3: 0.006,
        Iyy3: 0.002,
        Izz3: 0.006,
        Iyz3: 0.0003,
        m4: 0.6,
        cx4: 0.0,
        cy4: 0.03,
        cz4: -0.05,
        Ixx4: 0.0015,
        Iyy4: 0.0012,
        Izz4: 0.0008,
        m5: 0.6,
        cx5: 0.0,
        cy5: 0.02,
        cz5: -0.03,
        Ixx5: 0.0012,
        Iyy5: 0.0010,
        Izz5: 0.0007,
        Ixy5: 0.0001,
        m6: 0.5,
        cx6: 0.0,
        cy6: 0.0,
        cz6: -0.06,
        Ixx6: 0.0009,
        Iyy6: 0.0009,
        Izz6: 0.0004,
        ..Default::default()
    }
}
