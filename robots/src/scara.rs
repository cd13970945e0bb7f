//! A SCARA arm (RRPR), standard DH as in Spong, Hutchinson and Vidyasagar (*Robot
//! Modeling and Control*, §3.3.3): two revolute joints about vertical axes, a vertical
//! prismatic joint, and a revolute wrist; fully symbolic.

use dyngen_macros::dynamics;

dynamics! {
    /// The SCARA: RRPR, all joint axes vertical; α₂ = 180° flips z for the quill.
    pub robot Scara {
        derivatives: true,
        gravity: [0, 0, -g0],
        joints: [
            revolute  { theta: q1, d: d1, a: l1, alpha: 0 },
            revolute  { theta: q2, d: 0,  a: l2, alpha: 180deg },
            prismatic { theta: 0,  d: q3, a: 0,  alpha: 0 },
            revolute  { theta: q4, d: d4, a: 0,  alpha: 0 },
        ],
    }
}

/// Illustrative numbers chosen here, of the size of a 600 mm-reach SCARA (not a
/// product's datasheet): d₁ = 0.4, l₁ = 0.325, l₂ = 0.275, d₄ = 0.05 m; arm links of
/// 8 kg and 5 kg as uniform rods (centre at −a/2 along x_i), a 1.5 kg quill and a
/// 0.5 kg tool flange; g₀ = 9.81.
pub fn sample_params() -> ScaraParams {
    ScaraParams {
        d1: 0.4,
        l1: 0.325,
        l2: 0.275,
        d4: 0.05,
        g0: 9.81,
        m1: 8.0,
        cx1: -0.1625,
        Ixx1: 0.02,
        Iyy1: 0.0804,
        Izz1: 0.0804,
        m2: 5.0,
        cx2: -0.1375,
        Ixx2: 0.01,
        Iyy2: 0.0365,
        Izz2: 0.0365,
        m3: 1.5,
        cz3: -0.1,
        Ixx3: 0.008,
        Iyy3: 0.008,
        Izz3: 0.0005,
        m4: 0.5,
        cz4: 0.02,
        Ixx4: 0.0004,
        Iyy4: 0.0004,
        Izz4: 0.0003,
        ..Default::default()
    }
}
