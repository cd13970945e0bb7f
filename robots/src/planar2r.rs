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
