//! The numeric robot model: a serial chain of links, each with its joint, its inertial
//! data and its limits, with every value a plain `f64`.
//!
//! A [`Model`] places its link frames in one of three ways ([`Convention`]), with
//! q_i the joint variable, ⁱ⁻¹T_i(q_i) the pose of link frame {i} in frame {i−1} and
//! {0} the base frame:
//!
//! - **standard (distal) DH**: ⁱ⁻¹T_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i), joint i about or
//!   along z_{i−1};
//! - **modified (proximal) DH** (Craig, Khalil–Kleinfinger):
//!   ⁱ⁻¹T_i = Rx(α_{i−1})·Tx(a_{i−1})·Rz(θ_i)·Tz(d_i), joint i about or along z_i;
//! - **the general joint model** (Featherstone's tree transform and joint transform, as
//!   in Pinocchio and as URDF files describe arms): each link carries a constant
//!   `origin` O_i (a homogeneous transform from frame {i−1} to the joint frame) and a
//!   unit `axis` u_i in the joint frame, and
//!
//!   ⁱ⁻¹T_i(q_i) = O_i·Rot(u_i, q_i) (revolute) or ⁱ⁻¹T_i(q_i) = O_i·Trans(q_i·u_i)
//!   (prismatic),
//!
//!   so link frame {i} is the joint frame after the joint's motion. The DH fields
//!   `theta`, `d`, `a`, `alpha` are ignored.
//!
//! In every convention a link's centre of mass and inertia are expressed in its own
//! frame {i}, `Model::gravity` is in the world frame, `Model::base` places frame {0} in
//! the world and `Model::tool` is a pose in the last link frame. [`Model::general_form`]
//! writes a DH chain in the general form; [`Model::standard_form`] writes a modified
//! chain in standard DH.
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
    /// Rotation by q_i: about z_{i−1} with θ_i = q_i + offset (standard DH), about z_i
    /// with θ_i = q_i + offset (modified DH), or about the link's `axis` (general).
    Revolute,
    /// Translation by q_i: along z_{i−1} with d_i = q_i + offset (standard DH), along z_i
    /// with d_i = q_i + offset (modified DH), or along the link's `axis` (general).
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
    /// The general joint model: each link's joint is placed by the link's `origin`, a
    /// constant homogeneous transform O_i from the previous link's frame (the base frame
    /// {0} for the first) to the joint frame; joint i then rotates about (revolute) or
    /// translates along (prismatic) the unit vector u_i = `axis` of that frame:
    /// ⁱ⁻¹T_i(q_i) = O_i·Rot(u_i, q_i) or ⁱ⁻¹T_i(q_i) = O_i·Trans(q_i·u_i). Link frame i is
    /// the joint frame after the motion; the link's `com` and `inertia` are expressed in
    /// it. The DH fields `theta`, `d`, `a` and `alpha` are ignored (offsets belong in
    /// `origin`).
    General,
}

/// A joint's limits, as a URDF `<limit>` lists them. Informative only: nothing in
/// [`crate::numeric`] enforces them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// Lowest position q_i (rad or m).
    pub lower: f64,
    /// Highest position q_i (rad or m).
    pub upper: f64,
    /// Largest speed |q̇_i| (rad/s or m/s).
    pub velocity: f64,
    /// Largest actuator effort |τ_i| (N·m or N).
    pub effort: f64,
}

impl JointLimits {
    /// No limits: positions in (−∞, +∞), speed and effort up to +∞.
    pub const UNLIMITED: JointLimits = JointLimits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };
}

impl Default for JointLimits {
    /// [`JointLimits::UNLIMITED`].
    fn default() -> Self {
        JointLimits::UNLIMITED
    }
}

/// One row of the table: joint i and the link it moves (link i, frame i).
///
/// Standard DH: ⁱ⁻¹A_i = Rot_z(θ_i)·Trans_z(d_i)·Trans_x(a_i)·Rot_x(α_i).
/// For a revolute joint `theta` is the constant offset added to q_i; for a prismatic
/// joint `d` is the constant offset added to q_i. Modified DH reads the same fields
/// (see [`Convention::Modified`]); the general joint model reads `origin` and `axis`
/// instead (see [`Convention::General`]).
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
    /// [`Convention::General`] only: the constant pose O_i of the joint frame in the
    /// previous link's frame (row-major homogeneous transform; default [`IDENTITY`]).
    pub origin: [[f64; 4]; 4],
    /// [`Convention::General`] only: the joint axis u_i in the joint frame, a unit
    /// vector (default `[0.0, 0.0, 1.0]`).
    pub axis: [f64; 3],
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
    /// Position, speed and effort limits (every convention; default unlimited).
    pub limits: JointLimits,
}

impl Default for Link {
    /// A massless revolute link with all DH values zero, the identity `origin`, the
    /// `axis` z and no limits.
    fn default() -> Self {
        Link {
            kind: JointKind::Revolute,
            theta: 0.0,
            d: 0.0,
            a: 0.0,
            alpha: 0.0,
            origin: IDENTITY,
            axis: [0.0, 0.0, 1.0],
            mass: 0.0,
            com: [0.0; 3],
            inertia: [0.0; 6],
            viscous: 0.0,
            coulomb: 0.0,
            rotor_inertia: 0.0,
            limits: JointLimits::UNLIMITED,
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

/// A symmetric 3×3 inertia tensor's entries `[xx, yy, zz, xy, xz, yz]`, the layout of
/// [`Link::inertia`] (the inverse of [`Link::inertia_matrix`]).
pub fn inertia_entries(i: &nalgebra::Matrix3<f64>) -> [f64; 6] {
    [
        i[(0, 0)],
        i[(1, 1)],
        i[(2, 2)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 2)],
    ]
}

/// The 4×4 identity, for [`Model::base`], [`Model::tool`] and [`Link::origin`].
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
    /// Standard DH, modified DH or the general joint model.
    pub convention: Convention,
    /// Pose of the base frame {0} in the world frame (row-major homogeneous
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
    /// frame {0}.
    ///
    /// A modified-DH chain T₁⋯T_N with T_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i) equals
    /// Rx(α₀) Tx(a₀) · A₁⋯A_N with standard rows A_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i),
    /// where (a_i, α_i) come from row i + 1 (zero for the last), because Rx and Tx
    /// commute. Standard frame i is modified frame i moved by P_i = Tx(a_i) Rx(α_i), so
    /// link i's centre of mass becomes P_i⁻¹ r_c and its inertia R_Pᵀ I R_P; the
    /// leading Rx(α₀) turns gravity.
    ///
    /// `None` if the model is [`Convention::General`]: a general chain has no DH form
    /// in general (its axes need not meet the DH conditions). Use
    /// [`Model::general_form`] to bring models to one form; every function of
    /// [`crate::numeric`] takes all three conventions.
    pub fn standard_form(&self) -> Option<Model> {
        let rb = nalgebra::Matrix3::from_fn(|i, j| self.base[i][j]);
        let mut g = rb.transpose() * nalgebra::Vector3::from(self.gravity);
        let links = match self.convention {
            Convention::Standard => self.links.clone(),
            Convention::General => return None,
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
                            inertia: inertia_entries(&i_std),
                            ..l.clone()
                        }
                    })
                    .collect()
            }
        };
        // Modified DH's a₀ translates the base only: no effect on the dynamics.
        Some(Model {
            links,
            gravity: [g[0], g[1], g[2]],
            convention: Convention::Standard,
            base: IDENTITY,
            tool: self.tool,
        })
    }
}

/// The row-major product a·b of two homogeneous transforms.
#[cfg(any(feature = "std", feature = "alloc"))]
fn mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    core::array::from_fn(|i| core::array::from_fn(|j| (0..4).map(|k| a[i][k] * b[k][j]).sum()))
}

#[cfg(any(feature = "std", feature = "alloc"))]
impl Model {
    /// The same arm as a [`Convention::General`] model, with the same `base` and
    /// `gravity`, in which the bodies move exactly as in `self` (a general model is
    /// returned as it is). The DH fields of the result are zero; kinds, masses,
    /// friction, rotor inertias and limits are kept.
    ///
    /// - **Modified DH**: ⁱ⁻¹T_i = Rx(α_{i−1})·Tx(a_{i−1})·Rz(θ_i)·Tz(d_i), and Rz, Tz
    ///   commute, so with the joint's motion split off (θ_i = q_i + `theta` or
    ///   d_i = q_i + `d`) origin_i = Rx(α_{i−1})·Tx(a_{i−1})·Rz(`theta`)·Tz(`d`) and
    ///   axis_i = z. The link frames are the same; centres of mass, inertias and the
    ///   tool are unchanged.
    /// - **Standard DH**: the product A₁⋯A_N with A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i)
    ///   regroups as T'₁⋯T'_N·P_N with P_i = Tx(a_i)·Rx(α_i) (P₀ = 1) and
    ///   T'_i = P_{i−1}·Rz(θ_i)·Tz(d_i): origin_i = P_{i−1}·Rz(`theta`)·Tz(`d`),
    ///   axis_i = z. General link frame i is the joint frame on z_{i−1} after the
    ///   motion, i.e. standard frame i = general frame i · P_i: link i's centre of mass
    ///   becomes P_i·r_c = Rx(α_i)·r_c + (a_i, 0, 0), its inertia Rx(α_i)·I·Rx(α_i)ᵀ, and
    ///   the tool P_N·tool.
    pub fn general_form(&self) -> Model {
        use Transform::{RotX, RotZ, Trans};
        let joint = |l: &Link| [RotZ(l.theta), Trans([0.0, 0.0, l.d])];
        let general = |l: &Link, origin, com, inertia| Link {
            theta: 0.0,
            d: 0.0,
            a: 0.0,
            alpha: 0.0,
            origin,
            axis: [0.0, 0.0, 1.0],
            com,
            inertia,
            ..l.clone()
        };
        let (links, tool) = match self.convention {
            Convention::General => return self.clone(),
            Convention::Modified => {
                let links = self
                    .links
                    .iter()
                    .map(|l| {
                        let [rz, tz] = joint(l);
                        let origin = compose(&[RotX(l.alpha), Trans([l.a, 0.0, 0.0]), rz, tz]);
                        general(l, origin, l.com, l.inertia)
                    })
                    .collect();
                (links, self.tool)
            }
            Convention::Standard => {
                let p = |l: &Link| compose(&[Trans([l.a, 0.0, 0.0]), RotX(l.alpha)]);
                let mut prev = IDENTITY;
                let links = self
                    .links
                    .iter()
                    .map(|l| {
                        let origin = mul(&prev, &compose(&joint(l)));
                        prev = p(l);
                        let rp = nalgebra::Matrix3::from_fn(|i, j| prev[i][j]);
                        let c = rp * nalgebra::Vector3::from(l.com)
                            + nalgebra::Vector3::new(l.a, 0.0, 0.0);
                        let i = rp * l.inertia_matrix() * rp.transpose();
                        let inertia = inertia_entries(&i);
                        general(l, origin, [c[0], c[1], c[2]], inertia)
                    })
                    .collect();
                (links, mul(&prev, &self.tool))
            }
        };
        Model {
            links,
            gravity: self.gravity,
            convention: Convention::General,
            base: self.base,
            tool,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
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
        let std = m.standard_form().expect("a DH chain");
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

    /// The standard chain multiplied out directly: every link frame in frame {0}.
    fn standard_frames(m: &Model, q: &[f64]) -> Vec<Matrix4<f64>> {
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
                    * homogeneous(rot_z(theta), Vector3::new(0.0, 0.0, d))
                    * homogeneous(rot_x(l.alpha), Vector3::new(l.a, 0.0, 0.0));
                t
            })
            .collect()
    }

    /// The link frames of a general model multiplied out directly, independently of
    /// the joint transforms under test: ⁰T_i = Π origin_k·Rot(axis_k, q_k) (nalgebra's
    /// axis–angle rotation) or Π origin_k·Trans(q_k·axis_k).
    pub(crate) fn general_frames(m: &Model, q: &[f64]) -> Vec<Matrix4<f64>> {
        assert_eq!(m.convention, Convention::General);
        let mut t = Matrix4::identity();
        m.links
            .iter()
            .zip(q)
            .map(|(l, &qi)| {
                let u = Vector3::from(l.axis);
                let motion = match l.kind {
                    JointKind::Revolute => {
                        nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(u), qi)
                            .to_homogeneous()
                    }
                    JointKind::Prismatic => nalgebra::Translation3::from(u * qi).to_homogeneous(),
                };
                t = t * Matrix4::from_fn(|i, j| l.origin[i][j]) * motion;
                t
            })
            .collect()
    }

    fn test_chain(convention: Convention) -> Model {
        let kinds = [
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute,
        ];
        let links = kinds
            .iter()
            .enumerate()
            .map(|(i, &kind)| Link {
                kind,
                theta: 0.3 - 0.2 * i as f64,
                d: 0.05 + 0.03 * i as f64,
                a: 0.3 - 0.12 * i as f64,
                alpha: [0.4, -1.2, 0.7, std::f64::consts::FRAC_PI_2, -2.5][i],
                mass: 1.0 + i as f64,
                com: [0.1, -0.05 * i as f64, 0.02],
                inertia: [0.3, 0.25, 0.2, 0.01, -0.02, 0.015],
                viscous: 0.1 * i as f64,
                coulomb: 0.2,
                rotor_inertia: 0.05 * i as f64,
                limits: JointLimits {
                    lower: -1.0 - i as f64,
                    upper: 2.0,
                    velocity: 3.0,
                    effort: 40.0,
                },
                ..Default::default()
            })
            .collect();
        Model {
            links,
            gravity: [0.2, -0.4, -9.81],
            convention,
            base: compose(&[Transform::Trans([0.3, -0.1, 0.8]), Transform::RotY(0.6)]),
            tool: compose(&[Transform::Trans([0.0, 0.1, 0.2]), Transform::RotZ(-0.3)]),
        }
    }

    /// A standard and a modified chain and their general forms put every body at the
    /// same place in the world, with the same inertia tensor there, and the tool too;
    /// everything but the geometry is kept.
    #[test]
    fn general_form_of_dh_chains_moves_the_same_bodies() {
        for convention in [Convention::Standard, Convention::Modified] {
            let m = test_chain(convention);
            let g = m.general_form();
            assert_eq!(g.convention, Convention::General);
            assert_eq!((g.gravity, g.base), (m.gravity, m.base));
            for (a, b) in g.links.iter().zip(&m.links) {
                assert_eq!([a.theta, a.d, a.a, a.alpha], [0.0; 4]);
                assert_eq!(a.axis, [0.0, 0.0, 1.0]);
                assert_eq!((a.kind, a.mass, a.limits), (b.kind, b.mass, b.limits));
                assert_eq!(
                    (a.viscous, a.coulomb, a.rotor_inertia),
                    (b.viscous, b.coulomb, b.rotor_inertia)
                );
            }
            let base = Matrix4::from_fn(|i, j| m.base[i][j]);
            let tool = |m: &Model| Matrix4::from_fn(|i, j| m.tool[i][j]);
            for q in [[0.3, 0.2, -1.1, 0.4, 2.0], [-2.0, -0.1, 0.5, 0.0, -0.7]] {
                let dh = match convention {
                    Convention::Standard => standard_frames(&m, &q),
                    _ => modified_frames(&m, &q),
                };
                let gf = general_frames(&g, &q);
                for i in 0..5 {
                    let com = |t: Matrix4<f64>, l: &Link| {
                        base * t * Vector4::new(l.com[0], l.com[1], l.com[2], 1.0)
                    };
                    let (cd, cg) = (com(dh[i], &m.links[i]), com(gf[i], &g.links[i]));
                    assert!((cd - cg).norm() < 1e-14, "{convention:?}: com of link {i}");
                    let inertia = |t: Matrix4<f64>, l: &Link| {
                        let r = (base * t).fixed_view::<3, 3>(0, 0).into_owned();
                        r * l.inertia_matrix() * r.transpose()
                    };
                    let (id, ig) = (inertia(dh[i], &m.links[i]), inertia(gf[i], &g.links[i]));
                    assert!(
                        (id - ig).norm() < 1e-14,
                        "{convention:?}: inertia of link {i}"
                    );
                }
                let (td, tg) = (dh[4] * tool(&m), gf[4] * tool(&g));
                assert!((td - tg).norm() < 1e-14, "{convention:?}: tool");
                // The general link frames are the modified ones.
                if convention == Convention::Modified {
                    for i in 0..5 {
                        assert!((dh[i] - gf[i]).norm() < 1e-14);
                    }
                }
            }
            // A general model is already in general form.
            assert_eq!(g.general_form(), g);
        }
    }

    #[test]
    fn a_general_chain_has_no_standard_form() {
        let general = test_chain(Convention::Standard).general_form();
        assert_eq!(general.standard_form(), None);
    }

    #[test]
    fn joint_limits_and_general_fields_default() {
        let u = JointLimits::UNLIMITED;
        assert_eq!(JointLimits::default(), u);
        assert_eq!(
            (u.lower, u.upper, u.velocity, u.effort),
            (
                f64::NEG_INFINITY,
                f64::INFINITY,
                f64::INFINITY,
                f64::INFINITY
            )
        );
        let l = Link::default();
        assert_eq!((l.origin, l.axis, l.limits), (IDENTITY, [0.0, 0.0, 1.0], u));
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
