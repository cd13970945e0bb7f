//! The Universal Robots UR5, standard DH, fully symbolic. The DH table, masses and
//! centres of mass are those of Corke's Robotics Toolbox (`models.DH.UR5()`, after
//! Universal Robots' published DH parameters).

use dyngen_macros::dynamics;

dynamics! {
    /// The UR5: six revolute joints, shoulder and elbow parallel, three-axis wrist.
    pub robot Ur5 {
        derivatives: true,
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1, d: d1, a: 0,  alpha: 90deg },
            revolute { theta: q2, d: 0,  a: l2, alpha: 0 },
            revolute { theta: q3, d: 0,  a: l3, alpha: 0 },
            revolute { theta: q4, d: d4, a: 0,  alpha: 90deg },
            revolute { theta: q5, d: d5, a: 0,  alpha: -90deg },
            revolute { theta: q6, d: d6, a: 0,  alpha: 0 },
        ],
    }
}

/// Solid-cylinder inertia `[xx, yy, zz]` of mass `m`, radius `r`, length `l`, with its
/// axis along coordinate `axis` (0 = x, 2 = z): m r²/2 along, m (3r² + l²)/12 across.
fn cylinder(m: f64, r: f64, l: f64, axis: usize) -> [f64; 3] {
    let along = m * r * r / 2.0;
    let across = m * (3.0 * r * r + l * l) / 12.0;
    let mut i = [across; 3];
    i[axis] = along;
    i
}

/// The Robotics Toolbox for Python 1.5.0 numbers of `models.DH.UR5()` (d₁ = 0.089459,
/// l₂ = −0.425, l₃ = −0.39225, d₄ = 0.10915, d₅ = 0.09465, d₆ = 0.0823 m; masses 3.7,
/// 8.393, 2.33, 1.219, 1.219, 0.1897 kg and their centres of mass). The toolbox gives no
/// inertia tensors, so each link here gets that of a solid cylinder of radius 0.06 m
/// (an approximation chosen here): length 0.15 m along z₁, 0.425 m and 0.392 m along
/// x₂, x₃ (the links' length), 0.12 m along z₄, z₅, and a 0.04 m disc along z₆.
pub fn rtb_params() -> Ur5Params {
    let i1 = cylinder(3.7, 0.06, 0.15, 2);
    let i2 = cylinder(8.393, 0.06, 0.425, 0);
    let i3 = cylinder(2.33, 0.06, 0.392, 0);
    let i4 = cylinder(1.219, 0.06, 0.12, 2);
    let i5 = cylinder(1.219, 0.06, 0.12, 2);
    let i6 = cylinder(0.1897, 0.06, 0.04, 2);
    Ur5Params {
        d1: 0.089459,
        l2: -0.425,
        l3: -0.39225,
        d4: 0.10915,
        d5: 0.09465,
        d6: 0.0823,
        g0: 9.81,
        m1: 3.7,
        cy1: -0.02561,
        cz1: 0.00193,
        Ixx1: i1[0],
        Iyy1: i1[1],
        Izz1: i1[2],
        m2: 8.393,
        cx2: 0.2125,
        cz2: 0.11336,
        Ixx2: i2[0],
        Iyy2: i2[1],
        Izz2: i2[2],
        m3: 2.33,
        cx3: 0.15,
        cz3: 0.0265,
        Ixx3: i3[0],
        Iyy3: i3[1],
        Izz3: i3[2],
        m4: 1.219,
        cy4: -0.0018,
        cz4: 0.01634,
        Ixx4: i4[0],
        Iyy4: i4[1],
        Izz4: i4[2],
        m5: 1.219,
        cy5: -0.0018,
        cz5: 0.01634,
        Ixx5: i5[0],
        Iyy5: i5[1],
        Izz5: i5[2],
        m6: 0.1897,
        cz6: -0.001159,
        Ixx6: i6[0],
        Iyy6: i6[1],
        Izz6: i6[2],
        ..Default::default()
    }
}
