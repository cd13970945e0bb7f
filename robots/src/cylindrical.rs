//! The cylindrical RPP arm of Spong, Hutchinson and Vidyasagar (*Robot Modeling and
//! Control*, §3.3.2): a revolute base, a vertical and a radial prismatic joint;
//! standard DH, fully symbolic.

use dyngen_macros::dynamics;

dynamics! {
    /// The cylindrical arm: θ₁ about the vertical, then lift d₂ and reach d₃.
    pub robot Cylindrical {
        derivatives: true,
        gravity: [0, 0, -g0],
        joints: [
            revolute  { theta: q1, d: d1, a: 0, alpha: 0 },
            prismatic { theta: 0,  d: q2, a: 0, alpha: -90deg },
            prismatic { theta: 0,  d: q3, a: 0, alpha: 0 },
        ],
    }
}

/// Illustrative numbers chosen here (not a product's datasheet): d₁ = 0.3 m; a 20 kg
/// column, a 8 kg carriage and a 3 kg arm (centre 0.25 m behind its frame along z₃);
/// g₀ = 9.81.
pub fn sample_params() -> CylindricalParams {
    CylindricalParams {
        d1: 0.3,
        g0: 9.81,
        m1: 20.0,
        cz1: -0.15,
        Ixx1: 0.5,
        Iyy1: 0.5,
        Izz1: 0.2,
        m2: 8.0,
        cy2: 0.05,
        Ixx2: 0.06,
        Iyy2: 0.05,
        Izz2: 0.06,
        m3: 3.0,
        cz3: -0.25,
        Ixx3: 0.07,
        Iyy3: 0.07,
        Izz3: 0.004,
        ..Default::default()
    }
}
