//! The three-link anthropomorphic arm of Siciliano et al. (*Robotics*, §2.9.3): a
//! vertical shoulder joint and two parallel elbow joints, standard DH, fully symbolic.

use dyngen_macros::dynamics;

dynamics! {
    /// The anthropomorphic 3R arm: joint 1 about the vertical, joints 2 and 3 parallel.
    pub robot Anthropomorphic3R {
        derivatives: true,
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1, d: 0, a: 0,  alpha: 90deg },
            revolute { theta: q2, d: 0, a: l2, alpha: 0 },
            revolute { theta: q3, d: 0, a: l3, alpha: 0 },
        ],
    }
}

/// Illustrative numbers chosen here (not a product's datasheet): l₂ = 0.5 m,
/// l₃ = 0.4 m; links 2 and 3 uniform rods of 6 kg and 4 kg (centre of mass at
/// mid-length, i.e. x = −a/2 in frames 2 and 3, inertia m a²/12 across the rod and
/// 0.01 kg m² along it); link 1 a 10 kg column with I_yy = 0.2 kg m²; g₀ = 9.81.
pub fn sample_params() -> Anthropomorphic3RParams {
    Anthropomorphic3RParams {
        l2: 0.5,
        l3: 0.4,
        g0: 9.81,
        m1: 10.0,
        Ixx1: 0.15,
        Iyy1: 0.2,
        Izz1: 0.15,
        m2: 6.0,
        cx2: -0.25,
        Ixx2: 0.01,
        Iyy2: 0.125,
        Izz2: 0.125,
        m3: 4.0,
        cx3: -0.2,
        Ixx3: 0.01,
        Iyy3: 0.053_333_333_333_333_33,
        Izz3: 0.053_333_333_333_333_33,
        ..Default::default()
    }
}
