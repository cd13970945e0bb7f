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
pub(crate) mod test_models;

#[cfg(test)]
mod tests;
