//! Numeric reference algorithms for the dynamics of a serial chain.
//!
//! Everything here works on a [`Model`] with plain `f64` arithmetic, straight from the
//! textbooks (Siciliano, Sciavicco, Villani, Oriolo, *Robotics: Modelling, Planning and
//! Control*, ch. 7; Craig, *Introduction to Robotics*, ch. 6; Featherstone, *Rigid Body
//! Dynamics Algorithms*, ch. 4–6). It shares no code with the symbolic engine, so it can
//! serve as an independent oracle for generated code.
//!
//! Every function takes a model in any of the three conventions of [`crate::model`]
//! and works in the model's own link frames (no conversion). Each algorithm first
//! describes joint i at q_i by the same four things, whatever the convention
//! (`Joint` inside this module):
//!
//! - the pose of link frame {i} in frame {i−1}: rotation R_i = ⁱ⁻¹R_i(q_i) and origin
//!   p_i = ⁱ⁻¹p_i(q_i) (the vector from O_{i−1} to O_i, in frame {i−1});
//! - the unit joint axis u_i in frame {i} (fixed in both links the joint connects);
//! - the lever ℓ_i from a point A_i of the axis line to O_i, in frame {i};
//! - the kind (revolute or prismatic).
//!
//! Per convention (θ_i = q_i + `theta` or d_i = q_i + `d` for the DH ones):
//!
//! | convention | R_i | p_i | u_i | ℓ_i |
//! |---|---|---|---|---|
//! | standard DH | Rz(θ_i)·Rx(α_i) | (a_i·cθ_i, a_i·sθ_i, d_i) | R_iᵀ·z = (0, sα_i, cα_i) | R_iᵀ·p_i = (a_i, d_i·sα_i, d_i·cα_i) (A_i = O_{i−1}) |
//! | modified DH | Rx(α_{i−1})·Rz(θ_i) | (a_{i−1}, −d_i·sα_{i−1}, d_i·cα_{i−1}) | z | 0 (O_i on z_i) |
//! | general, revolute | R_O·Rot(u, q_i) | t_O | `axis` | 0 |
//! | general, prismatic | R_O | t_O + q_i·R_O·u | `axis` | 0 |
//!
//! where `origin` = (R_O, t_O) and Rot(u, q) = cos q·1 + sin q·\[u\]× + (1 − cos q)·u·uᵀ
//! (Rodrigues). The general rows are ⁱ⁻¹T_i(q_i) = origin_i·Rot(u_i, q_i) and
//! origin_i·Trans(q_i·u_i) of [`crate::model::Convention::General`].
//!
//! Further conventions:
//! - the centre of mass and the inertia tensor (about the centre of mass) of link i are
//!   expressed in frame {i};
//! - `Model::gravity` is the gravitational acceleration in the world frame; the
//!   algorithms use g₀ = R_baseᵀ·`gravity` in frame {0} (only the base's rotation
//!   matters), and the `gravity` argument of [`rnea()`] is already in frame {0};
//! - τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) is the generalised force applied by the actuators
//!   (g(q) holds the arm static against gravity).
//!
//! The two algorithms are in [`rnea`](mod@rnea) (recursive Newton–Euler, inverse dynamics) and
//! [`crba`] (composite-rigid-body algorithm, mass matrix); the functions below are
//! convenient entry points built on them, plus kinematics and energies. The CRBA works
//! from the link poses in frame {0} only and shares no recursion with the RNEA, so
//! [`mass_matrix_crba`] and [`mass_matrix_rnea_columns`] are two independent ways to
//! get M.
//!
//! Every function takes joint vectors as slices and returns [`NumericError`] if a slice's
//! length differs from [`Model::dof`].

pub mod crba;
pub mod rnea;

pub use crba::{mass_matrix_crba, mass_matrix_rnea_columns};
pub use rnea::rnea;

use crate::model::{Convention, JointKind, Link, Model};
use alloc::vec;
use alloc::vec::Vec;
use core::fmt;
use nalgebra::{ComplexField, DMatrix, Matrix3, Matrix4, Vector3};

/// Errors reported by the numeric algorithms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum NumericError {
    /// A joint-space argument does not have one entry per joint.
    LengthMismatch {
        /// Which argument (`"q"`, `"qd"` or `"qdd"`).
        argument: &'static str,
        /// The model's number of joints.
        expected: usize,
        /// The slice's length.
        found: usize,
    },
}

impl fmt::Display for NumericError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NumericError::LengthMismatch {
                argument,
                expected,
                found,
            } => write!(
                f,
                "`{argument}` has {found} entries but the model has {expected} joints"
            ),
        }
    }
}

impl core::error::Error for NumericError {}

/// Checks that a joint-space argument has one entry per joint.
pub(crate) fn check_len(
    model: &Model,
    argument: &'static str,
    v: &[f64],
) -> Result<(), NumericError> {
    if v.len() == model.dof() {
        Ok(())
    } else {
        Err(NumericError::LengthMismatch {
            argument,
            expected: model.dof(),
            found: v.len(),
        })
    }
}

/// Joint i at q_i in the form every algorithm uses (see the
/// [module documentation](self) for the table per convention).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// R_i = ⁱ⁻¹R_i(q_i): the orientation of frame {i} in frame {i−1}.
    pub rot: Matrix3<f64>,
    /// p_i = ⁱ⁻¹p_i(q_i): from O_{i−1} to O_i, in frame {i−1}.
    pub pos: Vector3<f64>,
    /// u_i: the unit joint axis, in frame {i}.
    pub axis: Vector3<f64>,
    /// ℓ_i: from a point A_i of the joint axis to O_i, in frame {i}.
    pub lever: Vector3<f64>,
}

/// A row-major homogeneous transform as a matrix.
pub(crate) fn hom(m: &[[f64; 4]; 4]) -> Matrix4<f64> {
    Matrix4::from_fn(|i, j| m[i][j])
}

/// Rodrigues' formula: the rotation by `q` about the unit vector `u`,
/// cos q·1 + sin q·\[u\]× + (1 − cos q)·u·uᵀ.
fn rot_axis(u: &Vector3<f64>, q: f64) -> Matrix3<f64> {
    let (s, c) = ComplexField::sin_cos(q);
    Matrix3::identity() * c + u.cross_matrix() * s + u * u.transpose() * (1.0 - c)
}

/// The standard-DH transform ⁱ⁻¹A_i(q_i) split into its rotation ⁱ⁻¹R_i and the position
/// ⁱ⁻¹p_i of the origin O_i in frame {i−1}.
///
/// With θ, d the joint's (offset-added) values:
/// R = Rz(θ)·Rx(α) = [[cθ, −sθ·cα, sθ·sα], [sθ, cθ·cα, −cθ·sα], [0, sα, cα]] and
/// p = (a·cθ, a·sθ, d).
fn standard_transform(link: &Link, theta: f64, d: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let (st, ct) = ComplexField::sin_cos(theta);
    let (sa, ca) = ComplexField::sin_cos(link.alpha);
    let r = Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca);
    let p = Vector3::new(link.a * ct, link.a * st, d);
    (r, p)
}

/// The modified-DH transform ⁱ⁻¹T_i(q_i) = Rx(α_{i−1})·Tx(a_{i−1})·Rz(θ)·Tz(d):
/// R = Rx(α)·Rz(θ) = [[cθ, −sθ, 0], [sθ·cα, cθ·cα, −sα], [sθ·sα, cθ·sα, cα]] and
/// p = (a, −d·sα, d·cα).
fn modified_transform(link: &Link, theta: f64, d: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let (st, ct) = ComplexField::sin_cos(theta);
    let (sa, ca) = ComplexField::sin_cos(link.alpha);
    let r = Matrix3::new(ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca);
    let p = Vector3::new(link.a, -d * sa, d * ca);
    (r, p)
}

/// The joint of `link` at `q` (its joint variable), in `convention`.
fn joint(convention: Convention, link: &Link, q: f64) -> Joint {
    let kind = link.kind;
    let (theta, d) = match kind {
        JointKind::Revolute => (q + link.theta, link.d),
        JointKind::Prismatic => (link.theta, q + link.d),
    };
    match convention {
        Convention::Standard => {
            let (rot, pos) = standard_transform(link, theta, d);
            // Joint i moves about/along z_{i−1} through O_{i−1}.
            Joint {
                kind,
                rot,
                pos,
                axis: rot.transpose() * Vector3::z(),
                lever: rot.transpose() * pos,
            }
        }
        Convention::Modified => {
            let (rot, pos) = modified_transform(link, theta, d);
            Joint {
                kind,
                rot,
                pos,
                axis: Vector3::z(),
                lever: Vector3::zeros(),
            }
        }
        Convention::General => {
            let o = hom(&link.origin);
            let ro: Matrix3<f64> = o.fixed_view::<3, 3>(0, 0).into_owned();
            let to: Vector3<f64> = o.fixed_view::<3, 1>(0, 3).into_owned();
            let u = Vector3::from(link.axis);
            let (rot, pos) = match kind {
                JointKind::Revolute => (ro * rot_axis(&u, q), to),
                JointKind::Prismatic => (ro, to + ro * u * q),
            };
            Joint {
                kind,
                rot,
                pos,
                axis: u,
                lever: Vector3::zeros(),
            }
        }
    }
}

/// Every joint of `model` at `q` (checks the length of `q`).
pub(crate) fn joints(model: &Model, q: &[f64]) -> Result<Vec<Joint>, NumericError> {
    check_len(model, "q", q)?;
    Ok(model
        .links
        .iter()
        .zip(q)
        .map(|(link, &qi)| joint(model.convention, link, qi))
        .collect())
}

/// ⁰T_i = ⁰T_1·…·ⁱ⁻¹T_i of every link frame, in link order.
pub(crate) fn link_frames(joints: &[Joint]) -> Vec<Matrix4<f64>> {
    let mut t = Matrix4::identity();
    joints
        .iter()
        .map(|j| {
            let mut a = Matrix4::identity();
            a.fixed_view_mut::<3, 3>(0, 0).copy_from(&j.rot);
            a.fixed_view_mut::<3, 1>(0, 3).copy_from(&j.pos);
            t *= a;
            t
        })
        .collect()
}

/// The gravitational acceleration in frame {0}: R_baseᵀ·`gravity`.
pub fn base_gravity(model: &Model) -> [f64; 3] {
    let rb = Matrix3::from_fn(|i, j| model.base[i][j]);
    let g = rb.transpose() * Vector3::from(model.gravity);
    [g[0], g[1], g[2]]
}

/// Forward kinematics: the homogeneous transforms ⁰T_i = ⁰T_1·…·ⁱ⁻¹T_i(q_i) of every
/// link frame {i} (i = 1…N) in the base frame {0}, in link order, in the model's own
/// convention (see the [module documentation](self)).
pub fn forward_kinematics(model: &Model, q: &[f64]) -> Result<Vec<Matrix4<f64>>, NumericError> {
    Ok(link_frames(&joints(model, q)?))
}

/// The pose of the tool frame in the world frame: base · T₁(q₁) ⋯ T_N(q_N) · tool, with
/// T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i) in standard DH,
/// T_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i) in modified DH (a link's `a`, `alpha`
/// are then those of its preceding axis) and T_i = origin_i·Rot(axis_i, q_i) or
/// origin_i·Trans(q_i·axis_i) in the general model. This is where `base` and `tool`
/// of a description act; the dynamics depend on the base's rotation only.
pub fn tool_pose(model: &Model, q: &[f64]) -> Result<Matrix4<f64>, NumericError> {
    let flange = forward_kinematics(model, q)?
        .pop()
        .unwrap_or_else(Matrix4::identity);
    Ok(hom(&model.base) * flange * hom(&model.tool))
}

/// sign(x) with sign(0) = 0 (NaN stays NaN).
fn sign(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.signum()
    }
}

/// Inverse dynamics with gravity, rotor inertia and friction:
/// τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) + F_v q̇ + F_c sign(q̇), by [`rnea()`] (M includes the
/// reflected rotor inertias G² J_m on its diagonal).
pub fn inverse_dynamics(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<Vec<f64>, NumericError> {
    let mut tau = rnea(model, q, qd, qdd, base_gravity(model))?;
    for (i, l) in model.links.iter().enumerate() {
        tau[i] += l.rotor_inertia * qdd[i] + l.viscous * qd[i] + l.coulomb * sign(qd[i]);
    }
    Ok(tau)
}

/// Joint friction F_v q̇ + F_c sign(q̇) (sign(0) = 0).
pub fn friction(model: &Model, qd: &[f64]) -> Result<Vec<f64>, NumericError> {
    check_len(model, "qd", qd)?;
    Ok(model
        .links
        .iter()
        .zip(qd)
        .map(|(l, v)| l.viscous * v + l.coulomb * sign(*v))
        .collect())
}

/// The gravity vector g(q): the joint forces that hold the arm static,
/// RNEA with q̇ = q̈ = 0.
pub fn gravity(model: &Model, q: &[f64]) -> Result<Vec<f64>, NumericError> {
    check_len(model, "q", q)?;
    let zero = vec![0.0; model.dof()];
    rnea(model, q, &zero, &zero, base_gravity(model))
}

/// The Coriolis/centrifugal vector C(q, q̇)·q̇, computed as RNEA with q̈ = 0 and no
/// gravity (which equals RNEA(q, q̇, 0) − g(q)).
pub fn coriolis_vector(model: &Model, q: &[f64], qd: &[f64]) -> Result<Vec<f64>, NumericError> {
    check_len(model, "q", q)?;
    check_len(model, "qd", qd)?;
    let zero = vec![0.0; model.dof()];
    rnea(model, q, qd, &zero, [0.0; 3])
}

/// The joint-space inertia (mass) matrix M(q), by the composite-rigid-body algorithm
/// ([`crba::mass_matrix_crba`]), with the reflected rotor inertias on the diagonal.
pub fn mass_matrix(model: &Model, q: &[f64]) -> Result<DMatrix<f64>, NumericError> {
    let mut m = mass_matrix_crba(model, q)?;
    for (i, l) in model.links.iter().enumerate() {
        m[(i, i)] += l.rotor_inertia;
    }
    Ok(m)
}

/// Kinetic energy T = Σ_i ½·m_i·v_ciᵀv_ci + ½·ω_iᵀ·I_i·ω_i + ½·G²J_m,i·q̇_i².
///
/// Link velocities ω_i and v_i (of O_i), in frame {i}, come from the forward recursion
/// of [`rnea`](mod@rnea) (the one that also gives the accelerations); the centre of
/// mass moves with v_ci = v_i + ω_i × r_ci.
pub fn kinetic_energy(model: &Model, q: &[f64], qd: &[f64]) -> Result<f64, NumericError> {
    let joints = joints(model, q)?;
    check_len(model, "qd", qd)?;
    let zero = vec![0.0; model.dof()];
    let motion = rnea::forward_pass(&joints, qd, &zero, Vector3::zeros());
    let t = model
        .links
        .iter()
        .zip(&motion)
        .zip(qd)
        .map(|((link, m), qdi)| {
            let vc = m.v + m.w.cross(&Vector3::from(link.com));
            0.5 * link.mass * vc.dot(&vc)
                + 0.5 * m.w.dot(&(link.inertia_matrix() * m.w))
                + 0.5 * link.rotor_inertia * qdi * qdi
        })
        .sum();
    Ok(t)
}

/// Potential energy U = Σ_i −m_i·g₀ᵀ·p_ci, with g₀ the gravity in frame {0} and
/// p_ci = ⁰p_i + ⁰R_i·r_ci the centre of mass of link i in frame {0} (zero at the origin
/// of frame {0}).
pub fn potential_energy(model: &Model, q: &[f64]) -> Result<f64, NumericError> {
    let frames = forward_kinematics(model, q)?;
    let g0 = Vector3::from(base_gravity(model));
    let u = model
        .links
        .iter()
        .zip(&frames)
        .map(|(link, t)| {
            let rot = t.fixed_view::<3, 3>(0, 0);
            let p = t.fixed_view::<3, 1>(0, 3);
            let pc = p + rot * Vector3::from(link.com);
            -link.mass * g0.dot(&pc)
        })
        .sum();
    Ok(u)
}

#[cfg(test)]
pub(crate) mod test_models {
    //! Models and helpers shared by the unit tests of this module.
    use crate::model::{Convention, JointKind, Link, Model};

    /// splitmix64: a tiny deterministic PRNG.
    pub struct SplitMix64(pub u64);

    impl SplitMix64 {
        pub fn next_u64(&mut self) -> u64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^ (z >> 31)
        }
        /// Uniform in [0, 1).
        pub fn unit(&mut self) -> f64 {
            (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
        }
        /// Uniform in [lo, hi).
        pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
        pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
            (0..n).map(|_| self.range(lo, hi)).collect()
        }
    }

    pub const L1: f64 = 0.7;
    pub const L2: f64 = 0.5;
    pub const D1: f64 = 0.3;
    pub const D2: f64 = 0.2;
    pub const M1: f64 = 3.0;
    pub const M2: f64 = 2.0;
    pub const IZZ1: f64 = 0.1;
    pub const IZZ2: f64 = 0.05;
    pub const G0: f64 = 9.81;

    /// The planar two-link arm of Siciliano et al. §7.3.2, in the x–y plane with gravity
    /// along −y.
    pub fn planar_2r() -> Model {
        let link = |l: f64, dc: f64, m: f64, izz: f64| Link {
            kind: JointKind::Revolute,
            theta: 0.0,
            d: 0.0,
            a: l,
            alpha: 0.0,
            mass: m,
            com: [dc - l, 0.0, 0.0],
            inertia: [0.0, 0.0, izz, 0.0, 0.0, 0.0],
            ..Default::default()
        };
        Model {
            links: vec![link(L1, D1, M1, IZZ1), link(L2, D2, M2, IZZ2)],
            gravity: [0.0, -G0, 0.0],
            ..Default::default()
        }
    }

    /// A random symmetric positive-definite inertia tensor satisfying the triangle
    /// inequalities: R·diag(principal)·Rᵀ with a random rotation.
    pub fn random_inertia(rng: &mut SplitMix64) -> [f64; 6] {
        use nalgebra::{Matrix3, Rotation3, Vector3};
        let a = rng.range(0.01, 0.2);
        let b = rng.range(0.01, 0.2);
        let c = rng.range(0.3, 1.0) * (a + b).min(0.2); // c < a + b keeps it physical
        let axis = Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(0.1, 1.0),
        );
        let rot = Rotation3::from_scaled_axis(axis.normalize() * rng.range(0.2, 3.0));
        let i = rot.matrix()
            * Matrix3::from_diagonal(&Vector3::new(a, b, c))
            * rot.matrix().transpose();
        crate::model::inertia_entries(&i)
    }

    /// A six-joint spatial arm with a prismatic third joint, non-zero offsets everywhere,
    /// off-centre centres of mass and full inertia tensors, with tilted gravity.
    pub fn arm_6dof() -> Model {
        let mut rng = SplitMix64(0x5EED_D1A6);
        let kinds = [
            JointKind::Revolute,
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute,
            JointKind::Revolute,
            JointKind::Revolute,
        ];
        let alphas = [
            std::f64::consts::FRAC_PI_2,
            0.3,
            -std::f64::consts::FRAC_PI_2,
            1.1,
            -0.7,
            0.0,
        ];
        let links = kinds
            .iter()
            .zip(alphas)
            .map(|(&kind, alpha)| Link {
                kind,
                theta: rng.range(-0.5, 0.5),
                d: rng.range(0.05, 0.4),
                a: rng.range(-0.3, 0.4),
                alpha,
                mass: rng.range(0.5, 5.0),
                com: [
                    rng.range(-0.2, 0.2),
                    rng.range(-0.2, 0.2),
                    rng.range(-0.2, 0.2),
                ],
                inertia: random_inertia(&mut rng),
                ..Default::default()
            })
            .collect();
        Model {
            links,
            gravity: [0.8, -1.3, -9.6],
            ..Default::default()
        }
    }

    /// A random DH arm of `n` joints (about a third prismatic) in `convention`, with
    /// offsets everywhere, off-centre centres of mass, full inertia tensors, friction,
    /// rotor inertias, a turned and shifted base, a tool and tilted gravity.
    pub fn random_dh_arm(seed: u64, n: usize, convention: Convention) -> Model {
        use crate::model::{compose, Transform};
        let mut rng = SplitMix64(seed);
        let links = (0..n)
            .map(|_| Link {
                kind: if rng.unit() < 0.35 {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                theta: rng.range(-3.0, 3.0),
                d: rng.range(-0.4, 0.4),
                a: rng.range(-0.4, 0.4),
                alpha: rng.range(-3.0, 3.0),
                mass: rng.range(0.5, 5.0),
                com: [
                    rng.range(-0.2, 0.2),
                    rng.range(-0.2, 0.2),
                    rng.range(-0.2, 0.2),
                ],
                inertia: random_inertia(&mut rng),
                viscous: rng.range(0.0, 0.5),
                coulomb: rng.range(0.0, 0.3),
                rotor_inertia: rng.range(0.0, 0.2),
                ..Default::default()
            })
            .collect();
        let base = compose(&[
            Transform::Trans([rng.range(-1.0, 1.0), rng.range(-1.0, 1.0), 0.5]),
            Transform::RotX(rng.range(-1.0, 1.0)),
            Transform::RotZ(rng.range(-3.0, 3.0)),
        ]);
        let tool = compose(&[
            Transform::Trans([0.05, rng.range(-0.1, 0.1), 0.12]),
            Transform::RotY(rng.range(-1.0, 1.0)),
        ]);
        Model {
            links,
            gravity: [0.4, -0.7, -9.7],
            convention,
            base,
            tool,
        }
    }

    /// A hand-built general arm of six joints: revolute about x, about −y, prismatic
    /// along a tilted axis, revolute about a tilted axis (1, 2, −2)/3, prismatic along
    /// −y, revolute about z; every origin shifted and turned; with friction, rotor
    /// inertias, a turned base, a tool and tilted gravity. Its DH fields are garbage
    /// (the general model ignores them).
    pub fn general_arm() -> Model {
        use crate::model::{compose, Transform::*};
        let mut rng = SplitMix64(0x06E4_E2A1);
        let r = JointKind::Revolute;
        let p = JointKind::Prismatic;
        let joints: [(JointKind, [f64; 3], [[f64; 4]; 4]); 6] = [
            (
                r,
                [1.0, 0.0, 0.0],
                compose(&[Trans([0.1, -0.05, 0.3]), RotZ(0.4)]),
            ),
            (
                r,
                [0.0, -1.0, 0.0],
                compose(&[Trans([0.25, 0.02, 0.1]), RotX(-0.7), RotY(0.3)]),
            ),
            (
                p,
                [0.6, 0.0, 0.8],
                compose(&[Trans([0.0, 0.3, -0.05]), RotY(1.2)]),
            ),
            (
                r,
                [1.0 / 3.0, 2.0 / 3.0, -2.0 / 3.0],
                compose(&[Trans([-0.1, 0.15, 0.2]), RotX(2.1), RotZ(-0.5)]),
            ),
            (
                p,
                [0.0, -1.0, 0.0],
                compose(&[RotZ(0.9), Trans([0.2, 0.0, 0.05])]),
            ),
            (
                r,
                [0.0, 0.0, 1.0],
                compose(&[RotX(std::f64::consts::FRAC_PI_2), Trans([0.0, 0.08, 0.12])]),
            ),
        ];
        let links = joints
            .iter()
            .map(|&(kind, axis, origin)| Link {
                kind,
                theta: 0.7,
                d: -0.3,
                a: 0.2,
                alpha: 1.1,
                origin,
                axis,
                mass: rng.range(0.5, 4.0),
                com: [
                    rng.range(-0.2, 0.2),
                    rng.range(-0.2, 0.2),
                    rng.range(-0.2, 0.2),
                ],
                inertia: random_inertia(&mut rng),
                viscous: rng.range(0.0, 0.5),
                coulomb: rng.range(0.0, 0.3),
                rotor_inertia: rng.range(0.0, 0.2),
                limits: crate::model::JointLimits {
                    lower: -2.0,
                    upper: 2.0,
                    velocity: 3.0,
                    effort: 100.0,
                },
            })
            .collect();
        Model {
            links,
            gravity: [0.3, -0.2, -9.81],
            convention: Convention::General,
            base: compose(&[Trans([0.5, -0.2, 1.0]), RotY(0.3), RotZ(-0.8)]),
            tool: compose(&[Trans([0.0, 0.0, 0.1]), RotX(0.4)]),
        }
    }

    /// Relative closeness: |a − b| ≤ tol·max(1, |b|).
    pub fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::test_models::*;
    use super::*;

    fn states(n: usize, count: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
        let mut rng = SplitMix64(seed);
        (0..count)
            .map(|_| {
                (
                    rng.vec(n, -3.0, 3.0),
                    rng.vec(n, -2.0, 2.0),
                    rng.vec(n, -5.0, 5.0),
                )
            })
            .collect()
    }

    /// The tool pose of the planar 2R arm, mounted turned and raised, with a tool
    /// offset, in standard and in modified DH, against the closed form
    /// base · (l₁c₁ + (l₂ + t)c₁₂, l₁s₁ + (l₂ + t)s₁₂, 0), orientation Rz(q₁ + q₂).
    #[test]
    fn tool_pose_of_the_planar_2r_arm() {
        use crate::model::{compose, Transform};
        let base = compose(&[Transform::Trans([0.0, 0.0, 1.0]), Transform::RotZ(0.5)]);
        let tool = compose(&[Transform::Trans([0.1, 0.0, 0.0])]);
        let standard = Model {
            base,
            tool,
            ..planar_2r()
        };
        // Modified DH: row i carries the preceding axis' a (a₀ = 0, a₁ = l₁); the last
        // length l₂ goes into the tool.
        let mut modified = planar_2r();
        modified.convention = Convention::Modified;
        modified.links[0].a = 0.0;
        modified.links[1].a = L1;
        modified.base = base;
        modified.tool = compose(&[Transform::Trans([L2 + 0.1, 0.0, 0.0])]);
        for (q, _, _) in states(2, 10, 3) {
            let (x, y) = (
                L1 * q[0].cos() + (L2 + 0.1) * (q[0] + q[1]).cos(),
                L1 * q[0].sin() + (L2 + 0.1) * (q[0] + q[1]).sin(),
            );
            let (c, s) = (0.5f64.cos(), 0.5f64.sin());
            let want = [c * x - s * y, s * x + c * y, 1.0];
            let phi = 0.5 + q[0] + q[1];
            for model in [&standard, &modified] {
                let t = tool_pose(model, &q).unwrap();
                for k in 0..3 {
                    assert!(close(t[(k, 3)], want[k], 1e-14), "{t}");
                }
                assert!(close(t[(0, 0)], phi.cos(), 1e-14) && close(t[(1, 0)], phi.sin(), 1e-14));
                assert!(close(t[(2, 2)], 1.0, 1e-15) && t[(3, 3)] == 1.0);
            }
        }
        assert!(tool_pose(&standard, &[0.0]).is_err());
    }

    #[test]
    fn planar_2r_forward_kinematics() {
        let model = planar_2r();
        for (q, _, _) in states(2, 10, 1) {
            let t = forward_kinematics(&model, &q).unwrap();
            let x = L1 * q[0].cos() + L2 * (q[0] + q[1]).cos();
            let y = L1 * q[0].sin() + L2 * (q[0] + q[1]).sin();
            assert!(close(t[1][(0, 3)], x, 1e-14) && close(t[1][(1, 3)], y, 1e-14));
            assert!(close(t[1][(0, 0)], (q[0] + q[1]).cos(), 1e-14));
        }
    }

    /// Planar 2R arm against the textbook closed forms (Siciliano et al. eq. 7.82).
    #[test]
    fn planar_2r_closed_forms() {
        let model = planar_2r();
        let a1 = IZZ1 + M1 * D1 * D1 + IZZ2 + M2 * D2 * D2 + M2 * L1 * L1;
        let a2 = M2 * L1 * D2;
        let a3 = IZZ2 + M2 * D2 * D2;
        let a4 = G0 * (M1 * D1 + M2 * L1);
        let a5 = G0 * M2 * D2;
        let mut st = states(2, 20, 2);
        st.push((vec![0.0, 0.0], vec![0.0, 0.0], vec![0.0, 0.0]));
        st.push((vec![0.4, -1.2], vec![1.5, -0.7], vec![0.3, 2.0]));
        for (q, qd, qdd) in st {
            let (s2, c2) = q[1].sin_cos();
            let m = [[a1 + 2.0 * a2 * c2, a3 + a2 * c2], [a3 + a2 * c2, a3]];
            let c = [
                -a2 * s2 * (qd[1] * qd[1] + 2.0 * qd[0] * qd[1]),
                a2 * s2 * qd[0] * qd[0],
            ];
            let g = [
                a4 * q[0].cos() + a5 * (q[0] + q[1]).cos(),
                a5 * (q[0] + q[1]).cos(),
            ];
            let tol = 1e-12;
            let mm = mass_matrix(&model, &q).unwrap();
            let mr = mass_matrix_rnea_columns(&model, &q).unwrap();
            let gg = gravity(&model, &q).unwrap();
            let cc = coriolis_vector(&model, &q, &qd).unwrap();
            let tau = inverse_dynamics(&model, &q, &qd, &qdd).unwrap();
            for i in 0..2 {
                for j in 0..2 {
                    assert!(
                        close(mm[(i, j)], m[i][j], tol),
                        "M{i}{j}: {} vs {}",
                        mm[(i, j)],
                        m[i][j]
                    );
                    assert!(close(mr[(i, j)], m[i][j], tol), "M{i}{j} (rnea)");
                }
                assert!(close(gg[i], g[i], tol), "g{i}: {} vs {}", gg[i], g[i]);
                assert!(close(cc[i], c[i], tol), "c{i}: {} vs {}", cc[i], c[i]);
                let t = m[i][0] * qdd[0] + m[i][1] * qdd[1] + c[i] + g[i];
                assert!(close(tau[i], t, tol), "tau{i}: {} vs {}", tau[i], t);
            }
            let t = kinetic_energy(&model, &q, &qd).unwrap();
            let t_ref = 0.5
                * (m[0][0] * qd[0] * qd[0]
                    + 2.0 * m[0][1] * qd[0] * qd[1]
                    + m[1][1] * qd[1] * qd[1]);
            assert!(close(t, t_ref, tol));
            let u = potential_energy(&model, &q).unwrap();
            let u_ref = G0 * ((M1 * D1 + M2 * L1) * q[0].sin() + M2 * D2 * (q[0] + q[1]).sin());
            assert!(close(u, u_ref, tol), "U: {u} vs {u_ref}");
        }
    }

    /// The models the physics checks below run on: the 6-joint standard arm, the
    /// hand-built general arm, and a random modified-DH arm (turned base, friction).
    fn physics_models() -> Vec<Model> {
        vec![
            arm_6dof(),
            general_arm(),
            random_dh_arm(0xF00D, 5, Convention::Modified),
        ]
    }

    /// Kinetic energy from link velocities equals ½·q̇ᵀ·M(q)·q̇.
    #[test]
    fn kinetic_energy_matches_mass_matrix() {
        for model in physics_models() {
            let n = model.dof();
            for (q, qd, _) in states(n, 30, 3) {
                let m = mass_matrix(&model, &q).unwrap();
                let v = nalgebra::DVector::from_column_slice(&qd);
                let t_ref = 0.5 * v.dot(&(&m * &v));
                let t = kinetic_energy(&model, &q, &qd).unwrap();
                assert!(close(t, t_ref, 1e-12), "{t} vs {t_ref}");
            }
        }
    }

    /// Power balance along a smooth trajectory: d/dt (T + U) = q̇ᵀ·(τ − friction), with τ
    /// from RNEA (with gravity and rotor inertia) and the time derivative by a central
    /// difference.
    #[test]
    fn power_balance_along_trajectory() {
        for model in physics_models() {
            let n = model.dof();
            let mut rng = SplitMix64(4);
            let amp = rng.vec(n, 0.3, 1.5);
            let freq = rng.vec(n, 0.5, 2.0);
            let phase = rng.vec(n, 0.0, 6.0);
            let traj = |t: f64| {
                let q: Vec<f64> = (0..n)
                    .map(|i| amp[i] * (freq[i] * t + phase[i]).sin())
                    .collect();
                let qd: Vec<f64> = (0..n)
                    .map(|i| amp[i] * freq[i] * (freq[i] * t + phase[i]).cos())
                    .collect();
                let qdd: Vec<f64> = (0..n)
                    .map(|i| -amp[i] * freq[i] * freq[i] * (freq[i] * t + phase[i]).sin())
                    .collect();
                (q, qd, qdd)
            };
            let energy = |t: f64| {
                let (q, qd, _) = traj(t);
                kinetic_energy(&model, &q, &qd).unwrap() + potential_energy(&model, &q).unwrap()
            };
            let h = 1e-4;
            for k in 0..20 {
                let t = 0.37 * k as f64;
                let (q, qd, qdd) = traj(t);
                let tau = inverse_dynamics(&model, &q, &qd, &qdd).unwrap();
                let fr = friction(&model, &qd).unwrap();
                let power: f64 = (0..n).map(|i| qd[i] * (tau[i] - fr[i])).sum();
                let de = (energy(t + h) - energy(t - h)) / (2.0 * h);
                assert!(
                    (de - power).abs() < 1e-6 * power.abs().max(1.0),
                    "{de} vs {power}"
                );
            }
        }
    }

    /// g(q) = ∂U/∂q, by central differences.
    #[test]
    fn gravity_is_potential_gradient() {
        let h = 1e-5;
        for model in physics_models() {
            let n = model.dof();
            for (q, _, _) in states(n, 10, 5) {
                let g = gravity(&model, &q).unwrap();
                for i in 0..n {
                    let mut qp = q.clone();
                    let mut qm = q.clone();
                    qp[i] += h;
                    qm[i] -= h;
                    let du = (potential_energy(&model, &qp).unwrap()
                        - potential_energy(&model, &qm).unwrap())
                        / (2.0 * h);
                    assert!(
                        (du - g[i]).abs() < 1e-7 * g[i].abs().max(1.0),
                        "{du} vs {}",
                        g[i]
                    );
                }
            }
        }
    }

    /// ∂M/∂q_k by central differences of the CRBA.
    fn mass_matrix_derivatives(model: &Model, q: &[f64], h: f64) -> Vec<DMatrix<f64>> {
        (0..q.len())
            .map(|k| {
                let mut qp = q.to_vec();
                let mut qm = q.to_vec();
                qp[k] += h;
                qm[k] -= h;
                (mass_matrix(model, &qp).unwrap() - mass_matrix(model, &qm).unwrap()) / (2.0 * h)
            })
            .collect()
    }

    /// C(q, q̇)·q̇ from RNEA equals the Christoffel form
    /// c_i = Σ_jk (∂M_ij/∂q_k − ½·∂M_jk/∂q_i)·q̇_j·q̇_k with ∂M by central differences of
    /// the CRBA.
    #[test]
    fn coriolis_matches_christoffel_symbols() {
        for model in physics_models() {
            let n = model.dof();
            for (q, qd, _) in states(n, 8, 6) {
                let dm = mass_matrix_derivatives(&model, &q, 1e-5);
                let c = coriolis_vector(&model, &q, &qd).unwrap();
                for i in 0..n {
                    let mut ci = 0.0;
                    for j in 0..n {
                        for k in 0..n {
                            ci += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
                        }
                    }
                    assert!(
                        (ci - c[i]).abs() < 1e-7 * c[i].abs().max(1.0),
                        "{ci} vs {}",
                        c[i]
                    );
                }
            }
        }
    }

    /// q̇ᵀ(Ṁ − 2C)q̇ = 0, i.e. q̇ᵀṀq̇ = 2·q̇ᵀ(C q̇), with Ṁ = (M(q + h·q̇) − M(q − h·q̇))/2h.
    #[test]
    fn mdot_minus_2c_is_skew_along_the_velocity() {
        let h = 1e-6;
        for model in physics_models() {
            let n = model.dof();
            for (q, qd, _) in states(n, 10, 12) {
                let at = |s: f64| -> Vec<f64> { (0..n).map(|i| q[i] + s * qd[i]).collect() };
                let mdot = (mass_matrix(&model, &at(h)).unwrap()
                    - mass_matrix(&model, &at(-h)).unwrap())
                    / (2.0 * h);
                let v = nalgebra::DVector::from_column_slice(&qd);
                let lhs = v.dot(&(&mdot * &v));
                let c = coriolis_vector(&model, &q, &qd).unwrap();
                let rhs = 2.0 * v.dot(&nalgebra::DVector::from_column_slice(&c));
                assert!(
                    (lhs - rhs).abs() < 1e-7 * rhs.abs().max(1.0),
                    "{lhs} vs {rhs}"
                );
            }
        }
    }

    /// τ = M·q̈ + C·q̇ + g + friction, each piece computed separately.
    #[test]
    fn inverse_dynamics_decomposes() {
        for model in physics_models() {
            let n = model.dof();
            for (q, qd, qdd) in states(n, 20, 7) {
                let tau = inverse_dynamics(&model, &q, &qd, &qdd).unwrap();
                let m = mass_matrix(&model, &q).unwrap();
                let c = coriolis_vector(&model, &q, &qd).unwrap();
                let g = gravity(&model, &q).unwrap();
                let fr = friction(&model, &qd).unwrap();
                let mqdd = &m * nalgebra::DVector::from_column_slice(&qdd);
                let zero = vec![0.0; n];
                let full = rnea(&model, &q, &qd, &zero, base_gravity(&model)).unwrap();
                for i in 0..n {
                    let sum = mqdd[i] + c[i] + g[i] + fr[i];
                    assert!(close(tau[i], sum, 1e-12), "{} vs {sum}", tau[i]);
                    assert!(close(full[i] - g[i], c[i], 1e-12));
                }
            }
        }
    }

    /// Worst |a − b| over max |b| (0 when both are zero).
    fn rel(a: &[f64], b: &[f64]) -> f64 {
        assert_eq!(a.len(), b.len());
        let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let err = a
            .iter()
            .zip(b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        if err == 0.0 {
            0.0
        } else {
            err / scale
        }
    }

    /// Random DH arms (3–7 joints, mixed revolute and prismatic, turned bases, tools,
    /// friction, rotor inertias), each read as standard and as modified DH, give the
    /// same τ, RNEA, M (both algorithms), g, C·q̇, friction, energies and tool pose as
    /// their `general_form` (whose link frames, origins and, for standard DH, centres of
    /// mass and inertias differ).
    #[test]
    fn general_form_gives_the_dh_dynamics() {
        let tol = 1e-12;
        let mut worst = 0.0f64;
        for (k, n) in [3, 4, 5, 6, 7, 4, 6].into_iter().enumerate() {
            for convention in [Convention::Standard, Convention::Modified] {
                let dh = random_dh_arm(0xA11 + k as u64, n, convention);
                let gen = dh.general_form();
                assert_eq!(gen.convention, Convention::General);
                for (q, qd, qdd) in states(n, 5, 40 + k as u64) {
                    let mut check = |what: &str, a: &[f64], b: &[f64]| {
                        let e = rel(a, b);
                        worst = worst.max(e);
                        assert!(
                            e <= tol,
                            "{convention:?} n = {n}, {what}: {e:e}\n{a:?}\n{b:?}"
                        );
                    };
                    let flat = |m: DMatrix<f64>| m.as_slice().to_vec();
                    let g0 = base_gravity(&dh);
                    check(
                        "tau",
                        &inverse_dynamics(&gen, &q, &qd, &qdd).unwrap(),
                        &inverse_dynamics(&dh, &q, &qd, &qdd).unwrap(),
                    );
                    check(
                        "rnea",
                        &rnea(&gen, &q, &qd, &qdd, g0).unwrap(),
                        &rnea(&dh, &q, &qd, &qdd, g0).unwrap(),
                    );
                    check(
                        "M",
                        &flat(mass_matrix(&gen, &q).unwrap()),
                        &flat(mass_matrix(&dh, &q).unwrap()),
                    );
                    check(
                        "M (rnea columns)",
                        &flat(mass_matrix_rnea_columns(&gen, &q).unwrap()),
                        &flat(mass_matrix_crba(&dh, &q).unwrap()),
                    );
                    check("g", &gravity(&gen, &q).unwrap(), &gravity(&dh, &q).unwrap());
                    check(
                        "C qd",
                        &coriolis_vector(&gen, &q, &qd).unwrap(),
                        &coriolis_vector(&dh, &q, &qd).unwrap(),
                    );
                    check(
                        "friction",
                        &friction(&gen, &qd).unwrap(),
                        &friction(&dh, &qd).unwrap(),
                    );
                    check(
                        "T",
                        &[kinetic_energy(&gen, &q, &qd).unwrap()],
                        &[kinetic_energy(&dh, &q, &qd).unwrap()],
                    );
                    check(
                        "tool pose",
                        tool_pose(&gen, &q).unwrap().as_slice(),
                        tool_pose(&dh, &q).unwrap().as_slice(),
                    );
                    // U may cross zero: compared on the scale of the weight times 1 m.
                    let u = |m: &Model| potential_energy(m, &q).unwrap();
                    let weight: f64 = dh.links.iter().map(|l| l.mass * 9.8).sum();
                    let e = (u(&gen) - u(&dh)).abs() / weight;
                    worst = worst.max(e);
                    assert!(e <= tol, "{convention:?} n = {n}, U: {e:e}");
                }
            }
        }
        eprintln!("general form against DH: worst relative difference {worst:.1e}");
    }

    /// Link frames of a general model multiplied out directly, independently of
    /// [`joints`]: ⁰T_i = Π origin_k·Rot(axis_k, q_k) (nalgebra's axis–angle rotation) or
    /// Π origin_k·Trans(q_k·axis_k).
    fn direct_general_frames(m: &Model, q: &[f64]) -> Vec<Matrix4<f64>> {
        use nalgebra::{Rotation3, Translation3, Unit};
        assert_eq!(m.convention, Convention::General);
        let mut t = Matrix4::identity();
        m.links
            .iter()
            .zip(q)
            .map(|(l, &qi)| {
                let u = Vector3::from(l.axis);
                let motion = match l.kind {
                    JointKind::Revolute => {
                        Rotation3::from_axis_angle(&Unit::new_unchecked(u), qi).to_homogeneous()
                    }
                    JointKind::Prismatic => Translation3::from(u * qi).to_homogeneous(),
                };
                t = t * hom(&l.origin) * motion;
                t
            })
            .collect()
    }

    /// Centre of mass (in frame {0}) and rotation of every link, from the direct frames.
    fn bodies(m: &Model, q: &[f64]) -> Vec<(Vector3<f64>, Matrix3<f64>)> {
        direct_general_frames(m, q)
            .iter()
            .zip(&m.links)
            .map(|(t, l)| {
                let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
                let p: Vector3<f64> = t.fixed_view::<3, 1>(0, 3).into_owned();
                (p + r * Vector3::from(l.com), r)
            })
            .collect()
    }

    /// The angular velocity ω from Ṙ·Rᵀ = [ω]× (its skew part, against rounding).
    fn vee(rdot: &Matrix3<f64>, r: &Matrix3<f64>) -> Vector3<f64> {
        let w = rdot * r.transpose();
        0.5 * Vector3::new(
            w[(2, 1)] - w[(1, 2)],
            w[(0, 2)] - w[(2, 0)],
            w[(1, 0)] - w[(0, 1)],
        )
    }

    /// Forward kinematics and the tool pose of the general arm against the direct
    /// product of its origins and axis–angle motions.
    #[test]
    fn general_arm_kinematics() {
        let model = general_arm();
        for (q, _, _) in states(6, 10, 20) {
            let direct = direct_general_frames(&model, &q);
            let fk = forward_kinematics(&model, &q).unwrap();
            for (a, b) in fk.iter().zip(&direct) {
                assert!((a - b).amax() < 1e-14, "{a}{b}");
            }
            let tool = hom(&model.base) * direct[5] * hom(&model.tool);
            assert!((tool_pose(&model, &q).unwrap() - tool).amax() < 1e-14);
        }
        assert!(forward_kinematics(&model, &[0.0; 5]).is_err());
    }

    /// M(q) of the general arm against M = Σ m·Jvᵀ·Jv + Jωᵀ·(R Ī Rᵀ)·Jω + diag(G²J_m),
    /// with the Jacobians ∂p_ci/∂q_k and ω from ∂R_i/∂q_k by central differences of the
    /// direct frames; both the CRBA and the RNEA columns; M symmetric positive definite.
    #[test]
    fn general_arm_mass_matrix_from_differentiated_poses() {
        let model = general_arm();
        let n = 6;
        let h = 1e-6;
        for (q, _, _) in states(n, 10, 21) {
            let at = bodies(&model, &q);
            let plus_minus: Vec<_> = (0..n)
                .map(|k| {
                    let mut qp = q.clone();
                    let mut qm = q.clone();
                    qp[k] += h;
                    qm[k] -= h;
                    (bodies(&model, &qp), bodies(&model, &qm))
                })
                .collect();
            let mut m_ref = DMatrix::<f64>::zeros(n, n);
            for (i, link) in model.links.iter().enumerate() {
                let r = at[i].1;
                let i_world = r * link.inertia_matrix() * r.transpose();
                let jac: Vec<(Vector3<f64>, Vector3<f64>)> = plus_minus
                    .iter()
                    .map(|(p, m)| {
                        let jv = (p[i].0 - m[i].0) / (2.0 * h);
                        let jw = vee(&((p[i].1 - m[i].1) / (2.0 * h)), &r);
                        (jv, jw)
                    })
                    .collect();
                for a in 0..n {
                    for b in 0..n {
                        m_ref[(a, b)] += link.mass * jac[a].0.dot(&jac[b].0)
                            + jac[a].1.dot(&(i_world * jac[b].1));
                    }
                }
                m_ref[(i, i)] += link.rotor_inertia;
            }
            let m = mass_matrix(&model, &q).unwrap();
            let mut mr = mass_matrix_rnea_columns(&model, &q).unwrap();
            for (i, l) in model.links.iter().enumerate() {
                mr[(i, i)] += l.rotor_inertia;
            }
            let scale = m_ref.amax();
            assert!((&m - &m_ref).amax() < 1e-8 * scale, "\n{m}{m_ref}");
            assert!((&mr - &m).amax() < 1e-12 * scale, "\n{mr}{m}");
            assert_eq!(m, m.transpose());
            assert!(m.clone().cholesky().is_some());
            assert!(m.symmetric_eigenvalues().min() > 0.0);
        }
    }

    /// The kinetic energy of the general arm against Σ ½·m·|v_c|² + ½·ωᵀ(R Ī Rᵀ)ω + ½·G²J_m·q̇²
    /// with the body velocities from poses differentiated along the motion,
    /// (pose(q + h·q̇) − pose(q − h·q̇))/2h.
    #[test]
    fn general_arm_kinetic_energy_from_differentiated_poses() {
        let model = general_arm();
        let h = 1e-6;
        for (q, qd, _) in states(6, 10, 22) {
            let shifted = |s: f64| -> Vec<f64> { (0..6).map(|i| q[i] + s * qd[i]).collect() };
            let (at, p, m) = (
                bodies(&model, &q),
                bodies(&model, &shifted(h)),
                bodies(&model, &shifted(-h)),
            );
            let t_ref: f64 = model
                .links
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    let r = at[i].1;
                    let v = (p[i].0 - m[i].0) / (2.0 * h);
                    let w = vee(&((p[i].1 - m[i].1) / (2.0 * h)), &r);
                    let iw = r * l.inertia_matrix() * r.transpose();
                    0.5 * l.mass * v.dot(&v)
                        + 0.5 * w.dot(&(iw * w))
                        + 0.5 * l.rotor_inertia * qd[i] * qd[i]
                })
                .sum();
            let t = kinetic_energy(&model, &q, &qd).unwrap();
            assert!(close(t, t_ref, 1e-8), "{t} vs {t_ref}");
        }
    }

    /// U of the general arm against −Σ m·g₀ᵀ·p_c from the direct frames, and g(q) against
    /// the central differences of that U.
    #[test]
    fn general_arm_gravity_from_direct_potential() {
        let model = general_arm();
        let g0 =
            Matrix3::from_fn(|i, j| model.base[i][j]).transpose() * Vector3::from(model.gravity);
        let u_ref = |q: &[f64]| -> f64 {
            bodies(&model, q)
                .iter()
                .zip(&model.links)
                .map(|((c, _), l)| -l.mass * g0.dot(c))
                .sum()
        };
        let h = 1e-5;
        for (q, _, _) in states(6, 10, 23) {
            let u = potential_energy(&model, &q).unwrap();
            assert!(close(u, u_ref(&q), 1e-13), "{u} vs {}", u_ref(&q));
            let g = gravity(&model, &q).unwrap();
            for i in 0..6 {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[i] += h;
                qm[i] -= h;
                let du = (u_ref(&qp) - u_ref(&qm)) / (2.0 * h);
                assert!(
                    (du - g[i]).abs() < 1e-7 * g[i].abs().max(1.0),
                    "{du} vs {}",
                    g[i]
                );
            }
        }
    }

    /// A general model ignores the DH fields: zeroing them changes nothing; and the
    /// limits are not enforced.
    #[test]
    fn general_model_ignores_dh_fields_and_limits() {
        let model = general_arm();
        let mut clean = model.clone();
        for l in &mut clean.links {
            (l.theta, l.d, l.a, l.alpha) = (0.0, 0.0, 0.0, 0.0);
            l.limits = crate::model::JointLimits::UNLIMITED;
        }
        assert_eq!(model.general_form(), model);
        // Outside the limits on purpose.
        for (q, qd, qdd) in states(6, 5, 24) {
            assert_eq!(
                inverse_dynamics(&model, &q, &qd, &qdd).unwrap(),
                inverse_dynamics(&clean, &q, &qd, &qdd).unwrap()
            );
            assert_eq!(
                mass_matrix(&model, &q).unwrap(),
                mass_matrix(&clean, &q).unwrap()
            );
            assert_eq!(
                tool_pose(&model, &q).unwrap(),
                tool_pose(&clean, &q).unwrap()
            );
        }
    }
    #[test]
    fn wrong_lengths_are_errors() {
        let model = arm_6dof();
        let ok = [0.1; 6];
        let short = [0.1; 5];
        let long = [0.1; 7];
        let err = |argument, found| NumericError::LengthMismatch {
            argument,
            expected: 6,
            found,
        };
        assert_eq!(inverse_dynamics(&model, &short, &ok, &ok), Err(err("q", 5)));
        assert_eq!(inverse_dynamics(&model, &ok, &long, &ok), Err(err("qd", 7)));
        assert_eq!(
            inverse_dynamics(&model, &ok, &ok, &short),
            Err(err("qdd", 5))
        );
        assert_eq!(gravity(&model, &long), Err(err("q", 7)));
        assert_eq!(coriolis_vector(&model, &ok, &short), Err(err("qd", 5)));
        assert_eq!(mass_matrix(&model, &short), Err(err("q", 5)));
        assert_eq!(mass_matrix_rnea_columns(&model, &long), Err(err("q", 7)));
        assert_eq!(kinetic_energy(&model, &ok, &long), Err(err("qd", 7)));
        assert_eq!(potential_energy(&model, &short), Err(err("q", 5)));
        assert_eq!(forward_kinematics(&model, &[]).unwrap_err(), err("q", 0));
        let msg = err("q", 5).to_string();
        assert!(
            msg.contains("`q`") && msg.contains('5') && msg.contains('6'),
            "{msg}"
        );
        let _: &dyn std::error::Error = &err("q", 5);
    }

    #[test]
    fn empty_model() {
        let model = Model {
            links: vec![],
            gravity: [0.0, 0.0, -9.81],
            ..Default::default()
        };
        assert!(inverse_dynamics(&model, &[], &[], &[]).unwrap().is_empty());
        assert_eq!(mass_matrix(&model, &[]).unwrap().shape(), (0, 0));
        assert_eq!(kinetic_energy(&model, &[], &[]).unwrap(), 0.0);
    }
}
