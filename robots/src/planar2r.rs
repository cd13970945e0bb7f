//! The planar 2R arm of the lecture notes: two revolute joints in a vertical plane,
//! gravity along −y₀, the centre of mass of link i on its x axis at distance d_i from
//! joint i (so r_ci = (d_i − l_i, 0, 0) in frame i, whose origin is at the link's end).

dyngen_macros::dynamics! {
    /// The planar 2R arm (vertical plane, gravity g₀ along −y₀), fully symbolic.
    pub robot Planar2R {
        derivatives: true,
        gravity: [0, -g0, 0],
        joints: [
            revolute { theta: q1, d: 0, a: l1, alpha: 0 },
            revolute { theta: q2, d: 0, a: l2, alpha: 0 },
        ],
        links: [
            { mass: m1, com: [d1 - l1, 0, 0], inertia: diag(Ixx1, Iyy1, Izz1) },
            { mass: m2, com: [d2 - l2, 0, 0], inertia: diag(Ixx2, Iyy2, Izz2) },
        ],
    }
}

/// The lecture notes' numbers: links of 0.7 and 0.5 m with their centres of mass 0.3 and
/// 0.2 m from the joints, 3 and 2 kg, inertias about the centres of mass, g₀ = 9.81 m/s².
pub fn sample_params() -> Planar2RParams {
    Planar2RParams {
        l1: 0.7,
        l2: 0.5,
        d1: 0.3,
        d2: 0.2,
        m1: 3.0,
        m2: 2.0,
        Ixx1: 0.02,
        Iyy1: 0.09,
        Izz1: 0.1,
        Ixx2: 0.01,
        Iyy2: 0.045,
        Izz2: 0.05,
        g0: 9.81,
    }
}
