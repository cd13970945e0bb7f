//! The arms with constant angles that are not multiples of 90° (twists, joint offsets,
//! a prismatic joint's θ) of `tests/tests/constant_angles.rs`, which checks them, and
//! of the benchmark (`robots/benches/dynamics.rs`).

use dyngen_macros::dynamics;

// Five joints R P R R P, standard DH: twists 0.3, −1.1 and 0.6 rad, offsets 0.2 and
// −0.7 rad, the first prismatic joint at θ = 0.4 rad; every number inline.
dynamics! {
    pub robot Odd5 {
        gravity: [0, 0, -9.81],
        joints: [
            revolute  { theta: q1,       d: 0.35, a: 0.05, alpha: 0.3 },
            prismatic { theta: 0.4,      d: q2,   a: 0.1,  alpha: -1.1 },
            revolute  { theta: q3 + 0.2, d: 0.05, a: 0.25, alpha: 0.6 },
            revolute  { theta: q4 - 0.7, d: 0.1,  a: 0,    alpha: 90deg },
            prismatic { theta: 0,        d: q5,   a: 0.02, alpha: 0 },
        ],
        links: [
            { mass: 3.2, com: [0.01, 0.02, -0.1], inertia: [0.04, 0.05, 0.03, 0.001, -0.002, 0.0015] },
            { mass: 2.1, com: [-0.02, 0, 0.05], inertia: [0.02, 0.025, 0.015, 0, 0.001, 0] },
            { mass: 1.7, com: [0.1, 0.01, 0], inertia: [0.01, 0.02, 0.018, 0.0005, 0, -0.001] },
            { mass: 0.9, com: [0, 0.03, 0.02], inertia: diag(0.004, 0.005, 0.003) },
            { mass: 0.5, com: [0, 0, 0.04], inertia: diag(0.001, 0.0012, 0.0008) },
        ],
    }
}

// The same arm with its angles rounded to multiples of 90°.
dynamics! {
    pub robot Odd5Right {
        gravity: [0, 0, -9.81],
        joints: [
            revolute  { theta: q1,         d: 0.35, a: 0.05, alpha: 0 },
            prismatic { theta: 0,          d: q2,   a: 0.1,  alpha: -90deg },
            revolute  { theta: q3,         d: 0.05, a: 0.25, alpha: 0 },
            revolute  { theta: q4 - 90deg, d: 0.1,  a: 0,    alpha: 90deg },
            prismatic { theta: 0,          d: q5,   a: 0.02, alpha: 0 },
        ],
        links: [
            { mass: 3.2, com: [0.01, 0.02, -0.1], inertia: [0.04, 0.05, 0.03, 0.001, -0.002, 0.0015] },
            { mass: 2.1, com: [-0.02, 0, 0.05], inertia: [0.02, 0.025, 0.015, 0, 0.001, 0] },
            { mass: 1.7, com: [0.1, 0.01, 0], inertia: [0.01, 0.02, 0.018, 0.0005, 0, -0.001] },
            { mass: 0.9, com: [0, 0.03, 0.02], inertia: diag(0.004, 0.005, 0.003) },
            { mass: 0.5, com: [0, 0, 0.04], inertia: diag(0.001, 0.0012, 0.0008) },
        ],
    }
}

// Odd5's geometry with every link's mass, centre of mass and inertia symbolic.
dynamics! {
    pub robot Odd5Inertia {
        gravity: [0, 0, -9.81],
        joints: [
            revolute  { theta: q1,       d: 0.35, a: 0.05, alpha: 0.3 },
            prismatic { theta: 0.4,      d: q2,   a: 0.1,  alpha: -1.1 },
            revolute  { theta: q3 + 0.2, d: 0.05, a: 0.25, alpha: 0.6 },
            revolute  { theta: q4 - 0.7, d: 0.1,  a: 0,    alpha: 90deg },
            prismatic { theta: 0,        d: q5,   a: 0.02, alpha: 0 },
        ],
    }
}

// Four joints R R P R, modified DH: one 0.7 rad twist and a 30° offset; symbolic
// inertia, symbolic gravity.
dynamics! {
    pub robot Mod4 {
        convention: modified,
        gravity: [0, 0, -g0],
        joints: [
            revolute  { theta: q1,         d: 0.3,  a: 0,   alpha: 0 },
            revolute  { theta: q2 + 30deg, d: 0,    a: 0.1, alpha: 0.7 },
            prismatic { theta: 0,          d: q3,   a: 0.4, alpha: -90deg },
            revolute  { theta: q4,         d: 0.05, a: 0,   alpha: 90deg },
        ],
    }
}

// Seven revolute joints, standard DH, a wrist with 55° and 60° twists; numbers inline.
dynamics! {
    pub robot Seven {
        gravity: [0, 0, -9.81],
        joints: [
            revolute { theta: q1,        d: 0.28, a: 0,     alpha: 90deg },
            revolute { theta: q2,        d: 0,    a: 0,     alpha: -90deg },
            revolute { theta: q3,        d: 0.4,  a: 0.02,  alpha: 90deg },
            revolute { theta: q4 + 0.15, d: 0,    a: -0.02, alpha: -90deg },
            revolute { theta: q5,        d: 0.3,  a: 0,     alpha: 55deg },
            revolute { theta: q6 - 0.4,  d: 0.1,  a: 0,     alpha: 60deg },
            revolute { theta: q7,        d: 0.12, a: 0,     alpha: 0 },
        ],
        links: [
            { mass: 4.0, com: [0, -0.03, -0.05], inertia: diag(0.05, 0.04, 0.03) },
            { mass: 3.5, com: [0, 0.06, 0.01], inertia: diag(0.04, 0.01, 0.04) },
            { mass: 2.8, com: [0.01, 0, -0.12], inertia: diag(0.03, 0.03, 0.006) },
            { mass: 2.0, com: [0, 0.04, 0], inertia: diag(0.01, 0.004, 0.01) },
            { mass: 1.2, com: [0, 0, -0.08], inertia: [0.008, 0.008, 0.002, 0.0003, 0, 0] },
            { mass: 0.8, com: [0, 0.02, 0.01], inertia: diag(0.002, 0.002, 0.001) },
            { mass: 0.4, com: [0, 0, 0.03], inertia: diag(0.0005, 0.0005, 0.0003) },
        ],
    }
}
