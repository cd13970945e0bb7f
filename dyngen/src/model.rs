//! The numeric robot model: a serial chain described by a standard Denavit–Hartenberg
//! table and each link's inertial data, with every value a plain `f64`.
//!
//! This is what [`crate::numeric`] consumes and what generated code hands out through
//! its `model(&params)` function, so a user can cross-check a generated model against
//! the reference algorithms in one line.
//!
//! [`Model`] holds a `Vec` of links, so it needs `std` or `alloc`; the other types do
//! not.

#[cfg(any(feature = "std", feature = "alloc"))]
use alloc::vec::Vec;
use nalgebra::ComplexField;

/// The kind of a joint: σ = 0 (revolute) or σ = 1 (prismatic).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about z_{i−1}: θ_i = q_i + offset.
    Revolute,
    /// Translation along z_{i−1}: d_i = q_i + offset.
    Prismatic,
}

/// How the table's rows place the link frames.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Convention {
    /// Standard (distal) DH: ⁱ⁻¹A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i);
    /// joint i moves about/along z_{i−1}.
    #[default]
    Standard,
    /// Modified (proximal) DH of Craig and Khalil–Kleinfinger:
    /// ⁱ⁻¹T_i = Rot_x(α_{i−1})·Trans_x(a_{i−1})·Rot_z(θ_i)·Trans_z(d_i), where row i holds
    /// α_{i−1} and a_{i−1} in its `alpha` and `a`; joint i moves about/along z_i.
    Modified,
}

/// One row of the table: joint i and the link it moves (link i, frame i).
///
/// Standard DH: ⁱ⁻¹A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i).
/// For a revolute joint `theta` is the constant offset added to q_i; for a prismatic
/// joint `d` is the constant offset added to q_i.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// θ_i (revolute: offset on q_i), rad.
    pub theta: f64,
    /// d_i (prismatic: offset on q_i), m.
    pub d: f64,
    /// a_i, m.
    pub a: f64,
    /// α_i, rad.
    pub alpha: f64,
    /// Mass m_i, kg.
    pub mass: f64,
    /// Centre of mass r_ci in frame i, m.
    pub com: [f64; 3],
    /// Inertia tensor about the centre of mass, in frame i, kg·m²:
    /// `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (the tensor's entries, not products of inertia
    /// with a sign flipped: I = [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]).
    pub inertia: [f64; 6],
    /// Viscous friction coefficient F_v: τ_f = F_v q̇ (0 for none).
    pub viscous: f64,
    /// Coulomb friction F_c: τ_f = F_c sign(q̇) (0 for none).
    pub coulomb: f64,
    /// Reflected rotor inertia G² J_m, added to M_ii (0 for none).
    pub rotor_inertia: f64,
}

impl Default for Link {
    /// A massless revolute link with all DH values zero.
    fn default() -> Self {
        Link {
            kind: JointKind::Revolute,
            theta: 0.0,
            d: 0.0,
            a: 0.0,
            alpha: 0.0,
            mass: 0.0,
            com: [0.0; 3],
            inertia: [0.0; 6],
            viscous: 0.0,
            coulomb: 0.0,
            rotor_inertia: 0.0,
        }
    }
}

impl Link {
    /// The inertia tensor as a symmetric 3×3 matrix.
    pub fn inertia_matrix(&self) -> nalgebra::Matrix3<f64> {
        let [xx, yy, zz, xy, xz, yz] = self.inertia;
        nalgebra::Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
    }
}

/// The 4×4 identity, for [`Model::base`].
pub const IDENTITY: [[f64; 4]; 4] = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// A serial chain of links with gravity (with `std` or `alloc`).
#[cfg(any(feature = "std", feature = "alloc"))]
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The links, base to tip; link i is moved by joint i.
    pub links: Vec<Link>,
    /// Gravitational acceleration g₀ in the world frame, m/s² (e.g. `[0, 0, -9.81]`).
    pub gravity: [f64; 3],
    /// Standard or modified DH.
    pub convention: Convention,
    /// Pose of the DH base frame {0} in the world frame (row-major homogeneous
    /// transform; only its rotation affects the dynamics, by turning gravity).
    pub base: [[f64; 4]; 4],
    /// Tool point in the last link frame (row-major homogeneous transform; no effect on
    /// the dynamics).
    pub tool: [[f64; 4]; 4],
}

#[cfg(any(feature = "std", feature = "alloc"))]
impl Default for Model {
    fn default() -> Self {
        Model {
            links: Vec::new(),
            gravity: [0.0, 0.0, -9.81],
            convention: Convention::Standard,
            base: IDENTITY,
            tool: IDENTITY,
        }
    }
}

#[cfg(any(feature = "std", feature = "alloc"))]
impl Model {
    /// Number of joints N.
    pub fn dof(&self) -> usize {
        self.links.len()
    }
}

#[cfg(any(feature = "std", feature = "alloc"))]
fn rot_x(alpha: f64) -> nalgebra::Matrix3<f64> {
    let (s, c) = ComplexField::sin_cos(alpha);
    nalgebra::Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

#[cfg(any(feature = "std", feature = "alloc"))]
impl Model {
    /// The same chain as a standard-DH model with the identity base and gravity in
    /// frame {0}: what the numeric algorithms work on.
    ///
    /// A modified-DH chain T₁⋯T_N with T_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i) equals
    /// Rx(α₀) Tx(a₀) · A₁⋯A_N with standard rows A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i),
    /// where (a_i, α_i) come from row i + 1 (zero for the last), because Rx and Tx
    /// commute. Standard frame i is modified frame i moved by P_i = Tx(a_i) Rx(α_i), so
    /// link i's centre of mass becomes P_i⁻¹ r_c and its inertia R_Pᵀ I R_P; the
    /// leading Rx(α₀) turns gravity.
    pub fn standard_form(&self) -> Model {
        let rb = nalgebra::Matrix3::from_fn(|i, j| self.base[i][j]);
        let mut g = rb.transpose() * nalgebra::Vector3::from(self.gravity);
        let links = match self.convention {
            Convention::Standard => self.links.clone(),
            Convention::Modified => {
                let n = self.links.len();
                if let Some(first) = self.links.first() {
                    g = rot_x(first.alpha).transpose() * g;
                }
                (0..n)
                    .map(|i| {
                        let l = &self.links[i];
                        let (a, alpha) = self
                            .links
                            .get(i + 1)
                            .map(|x| (x.a, x.alpha))
                            .unwrap_or((0.0, 0.0));
                        let rp = rot_x(alpha);
                        let rc = rp.transpose()
                            * (nalgebra::Vector3::from(l.com)
                                - nalgebra::Vector3::new(a, 0.0, 0.0));
                        let i_std = rp.transpose() * l.inertia_matrix() * rp;
                        Link {
                            a,
                            alpha,
                            com: [rc[0], rc[1], rc[2]],
                            inertia: [
                                i_std[(0, 0)],
                                i_std[(1, 1)],
                                i_std[(2, 2)],
                                i_std[(0, 1)],
                                i_std[(0, 2)],
                                i_std[(1, 2)],
                            ],
                            ..l.clone()
                        }
                    })
                    .collect()
            }
        };
        // Modified DH's a₀ translates the base only: no effect on the dynamics.
        Model {
            links,
            gravity: [g[0], g[1], g[2]],
            convention: Convention::Standard,
            base: IDENTITY,
            tool: self.tool,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, Vector3, Vector4};

    fn homogeneous(r: nalgebra::Matrix3<f64>, p: Vector3<f64>) -> Matrix4<f64> {
        let mut t = Matrix4::identity();
        t.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        t.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
        t
    }

    fn rot_z(t: f64) -> nalgebra::Matrix3<f64> {
        let (s, c) = t.sin_cos();
        nalgebra::Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    }

    /// Craig's chain multiplied out directly: every link frame in frame {0}.
    fn modified_frames(m: &Model, q: &[f64]) -> Vec<Matrix4<f64>> {
        let mut t = Matrix4::identity();
        m.links
            .iter()
            .zip(q)
            .map(|(l, &qi)| {
                let (theta, d) = match l.kind {
                    JointKind::Revolute => (qi + l.theta, l.d),
                    JointKind::Prismatic => (l.theta, qi + l.d),
                };
                t = t
                    * homogeneous(rot_x(l.alpha), Vector3::zeros())
                    * homogeneous(nalgebra::Matrix3::identity(), Vector3::new(l.a, 0.0, 0.0))
                    * homogeneous(rot_z(theta), Vector3::new(0.0, 0.0, d));
                t
            })
            .collect()
    }

    #[test]
    fn standard_form_of_a_modified_chain_moves_the_same_bodies() {
        let kinds = [
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute,
            JointKind::Revolute,
        ];
        let links: Vec<Link> = kinds
            .iter()
            .enumerate()
            .map(|(i, &kind)| Link {
                kind,
                theta: 0.1 * i as f64,
                d: 0.05 + 0.02 * i as f64,
                a: 0.3 - 0.1 * i as f64,
                alpha: [0.4, -1.2, 0.7, std::f64::consts::FRAC_PI_2][i],
                mass: 1.0 + i as f64,
                com: [0.1, -0.05 * i as f64, 0.02],
                inertia: [0.3, 0.25, 0.2, 0.01, -0.02, 0.015],
                ..Default::default()
            })
            .collect();
        let m = Model {
            links,
            convention: Convention::Modified,
            ..Default::default()
        };
        let std = m.standard_form();
        assert_eq!(std.convention, Convention::Standard);
        let q = [0.3, 0.2, -1.1, 2.0];
        let fm = modified_frames(&m, &q);
        let fs = crate::numeric::forward_kinematics(&std, &q).unwrap();
        // The standard chain starts after Rx(α₀)·Tx(a₀).
        let pre = homogeneous(
            rot_x(m.links[0].alpha),
            Vector3::new(m.links[0].a, 0.0, 0.0),
        );
        for i in 0..4 {
            let cm =
                fm[i] * Vector4::new(m.links[i].com[0], m.links[i].com[1], m.links[i].com[2], 1.0);
            let cs = pre
                * fs[i]
                * Vector4::new(
                    std.links[i].com[0],
                    std.links[i].com[1],
                    std.links[i].com[2],
                    1.0,
                );
            assert!((cm - cs).norm() < 1e-12, "centre of mass of link {i}");
            // Same inertia tensor in the world frame.
            let rm = fm[i].fixed_view::<3, 3>(0, 0).into_owned();
            let rs = (pre * fs[i]).fixed_view::<3, 3>(0, 0).into_owned();
            let im = rm * m.links[i].inertia_matrix() * rm.transpose();
            let is = rs * std.links[i].inertia_matrix() * rs.transpose();
            assert!((im - is).norm() < 1e-12, "inertia of link {i}");
        }
        // Gravity turned by Rx(α₀).
        let g = rot_x(m.links[0].alpha).transpose() * Vector3::from(m.gravity);
        assert!((Vector3::from(std.gravity) - g).norm() < 1e-15);
    }
}

/// An elementary rigid transform, as the `base` and `tool` of a description list them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Transform {
    /// Rotation about x (rad).
    RotX(f64),
    /// Rotation about y (rad).
    RotY(f64),
    /// Rotation about z (rad).
    RotZ(f64),
    /// Translation (m).
    Trans([f64; 3]),
}

/// The product T₁·T₂⋯ of elementary transforms as a row-major homogeneous matrix.
pub fn compose(ts: &[Transform]) -> [[f64; 4]; 4] {
    let mut m = nalgebra::Matrix4::<f64>::identity();
    for t in ts {
        let mut e = nalgebra::Matrix4::<f64>::identity();
        match *t {
            Transform::RotX(a) | Transform::RotY(a) | Transform::RotZ(a) => {
                let (s, c) = ComplexField::sin_cos(a);
                let (i, j) = match t {
                    Transform::RotX(_) => (1, 2),
                    Transform::RotY(_) => (2, 0),
                    _ => (0, 1),
                };
                e[(i, i)] = c;
                e[(j, j)] = c;
                e[(i, j)] = -s;
                e[(j, i)] = s;
            }
            Transform::Trans(p) => {
                e[(0, 3)] = p[0];
                e[(1, 3)] = p[1];
                e[(2, 3)] = p[2];
            }
        }
        m *= e;
    }
    core::array::from_fn(|i| core::array::from_fn(|j| m[(i, j)]))
}
