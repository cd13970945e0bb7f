//! The PUMA 560 (Unimation), standard DH, as in Corke's Robotics Toolbox
//! (`models.DH.Puma560()`), fully symbolic: lengths d₁, l₂, d₃, l₃, d₄ and every
//! link's mass, centre of mass and inertia tensor are parameters.
//! [`rtb_params`] gives the toolbox's numbers, which `tests/data/puma560.json`
//! was computed with.

use dyngen_macros::dynamics;

dynamics! {
    /// The PUMA 560: six revolute joints, spherical wrist; gravity g₀ along −z₀.
    pub robot Puma560 {
        derivatives: true,
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1, d: d1, a: 0,  alpha: 90deg },
            revolute { theta: q2, d: 0,  a: l2, alpha: 0 },
            revolute { theta: q3, d: d3, a: l3, alpha: -90deg },
            revolute { theta: q4, d: d4, a: 0,  alpha: 90deg },
            revolute { theta: q5, d: 0,  a: 0,  alpha: -90deg },
            revolute { theta: q6, d: 0,  a: 0,  alpha: 0 },
        ],
    }
}

/// The Robotics Toolbox for Python 1.5.0 parameters of `models.DH.Puma560()` (Armstrong,
/// Khatib and Burdick's data as the toolbox lists them), motor inertia, gearing and
/// friction left out. As published, link 1 has m = 0 and an inertia (0, 0.35, 0) that
/// violates the triangle inequality I_yy ≤ I_xx + I_zz; it is kept, to match the
/// toolbox's values.
pub fn rtb_params() -> Puma560Params {
    Puma560Params {
        d1: 0.67183,
        l2: 0.4318,
        d3: 0.15005,
        l3: 0.0203,
        d4: 0.4318,
        g0: 9.81,
        Iyy1: 0.35,
        m2: 17.4,
        cx2: -0.3638,
        cy2: 0.006,
        cz2: 0.2275,
        Ixx2: 0.13,
        Iyy2: 0.524,
        Izz2: 0.539,
        m3: 4.8,
        cx3: -0.0203,
        cy3: -0.0141,
        cz3: 0.07,
        Ixx3: 0.066,
        Iyy3: 0.086,
        Izz3: 0.0125,
        m4: 0.82,
        cy4: 0.019,
        Ixx4: 0.0018,
        Iyy4: 0.0013,
        Izz4: 0.0018,
        m5: 0.34,
        Ixx5: 0.0003,
        Iyy5: 0.0004,
        Izz5: 0.0003,
        m6: 0.09,
        cz6: 0.032,
        Ixx6: 0.00015,
        Iyy6: 0.00015,
        Izz6: 0.00004,
        ..Default::default()
    }
}
