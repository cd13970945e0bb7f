//! The Stanford arm (Scheinman, 1969): RRPRRR, standard DH, spherical wrist.
//!
//! The DH table is the one of Corke's Robotics Toolbox (`Stanford()`), with the
//! prismatic joint 3 at θ₃ = −90°. The model is fully symbolic: lengths d₁, d₂, l₃,
//! d₆ and every link's mass, centre of mass and inertia tensor are parameters
//! (masses `m1`…`m6`, centres `cx1`…`cz6`, inertias `Ixx1`…`Iyz6`, gravity `g0`
//! along −z₀), so one build serves every parameter set.
//! [`rtb_params`] gives the numeric parameters of the Robotics Toolbox model.

use dyngen_macros::dynamics;

dynamics! {
    /// The Stanford arm: revolute, revolute, prismatic, and a spherical wrist of
    /// three revolute joints. Gravity g₀ acts along −z₀.
    pub robot Stanford {
        derivatives: true,
        gravity: [0, 0, -g0],
        joints: [
            revolute  { theta: q1,        d: d1, a: 0,  alpha: -90deg },
            revolute  { theta: q2,        d: d2, a: 0,  alpha: 90deg },
            prismatic { theta: -90deg,    d: q3, a: l3, alpha: 0 },
            revolute  { theta: q4,        d: 0,  a: 0,  alpha: -90deg },
            revolute  { theta: q5,        d: 0,  a: 0,  alpha: 90deg },
            revolute  { theta: q6,        d: d6, a: 0,  alpha: 0 },
        ],
    }
}

/// The numeric parameters of the Stanford arm in Peter Corke's Robotics Toolbox for
/// Python (`roboticstoolbox.models.DH.Stanford()`, version 1.5.0): lengths
/// d₁ = 0.412, d₂ = 0.154, l₃ = 0.0203 m, and d₆ = 0 (the toolbox puts no tool
/// length on the flange); masses, centres of mass and diagonal inertias as listed
/// there; g₀ = 9.81 m/s². The toolbox's motor inertias (Jm) are not part of the
/// rigid-body model. As published, link 5's inertia (0.003, 0.0004, 0) violates the
/// triangle inequality I_xx ≤ I_yy + I_zz; it is kept as published, so the numbers
/// match the toolbox's.
pub fn rtb_params() -> StanfordParams {
    StanfordParams {
        d1: 0.412,
        d2: 0.154,
        l3: 0.0203,
        d6: 0.0,
        g0: 9.81,
        m1: 9.29,
        cx1: 0.0,
        cy1: 0.0175,
        cz1: -0.1105,
        Ixx1: 0.276,
        Iyy1: 0.255,
        Izz1: 0.071,
        m2: 5.01,
        cx2: 0.0,
        cy2: -1.054,
        cz2: 0.0,
        Ixx2: 0.108,
        Iyy2: 0.018,
        Izz2: 0.100,
        m3: 4.25,
        cx3: 0.0,
        cy3: 0.0,
        cz3: -6.447,
        Ixx3: 2.51,
        Iyy3: 2.51,
        Izz3: 0.006,
        m4: 1.08,
        cx4: 0.0,
        cy4: 0.092,
        cz4: -0.054,
        Ixx4: 0.002,
        Iyy4: 0.001,
        Izz4: 0.001,
        m5: 0.630,
        cx5: 0.0,
        cy5: 0.566,
        cz5: 0.003,
        Ixx5: 0.003,
        Iyy5: 0.0004,
        Izz5: 0.0,
        m6: 0.51,
        cx6: 0.0,
        cy6: 0.0,
        cz6: 1.554,
        Ixx6: 0.013,
        Iyy6: 0.013,
        Izz6: 0.0003,
        ..Default::default()
    }
}
