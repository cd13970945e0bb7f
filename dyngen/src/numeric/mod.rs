//! Numeric reference algorithms for the dynamics of a serial chain.
//!
//! Everything here works on a [`Model`] with plain `f64` arithmetic, straight from the
//! textbooks (Siciliano, Sciavicco, Villani, Oriolo, *Robotics: Modelling, Planning and
//! Control*, ch. 7; Craig, *Introduction to Robotics*, ch. 6; Featherstone, *Rigid Body
//! Dynamics Algorithms*, ch. 5–6). It shares no code with the symbolic engine, so it can
//! serve as an independent oracle for generated code.
//!
//! Conventions (standard DH, see [`crate::model`]):
//! - frame {i} in {i−1}: ⁱ⁻¹A_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i); joint i moves about or
//!   along z_{i−1}; revolute θ_i = q_i + `theta`, prismatic d_i = q_i + `d`;
//! - the centre of mass and the inertia tensor (about the centre of mass) of link i are
//!   expressed in frame {i};
//! - `Model::gravity` is the gravitational acceleration g₀ in the base frame;
//! - τ = M(q)·q̈ + C(q, q̇)·q̇ + g(q) is the generalised force applied by the actuators
//!   (g(q) holds the arm static against gravity).
//!
//! The two algorithms are in [`rnea`](mod@rnea) (recursive Newton–Euler, inverse dynamics) and
//! [`crba`] (composite-rigid-body algorithm, mass matrix); the functions below are
//! convenient entry points built on them, plus kinematics and energies.
//!
//! Every function takes joint vectors as slices and returns [`NumericError`] if a slice's
//! length differs from [`Model::dof`].

pub mod crba;
pub mod rnea;

pub use crba::{mass_matrix_crba, mass_matrix_rnea_columns};
pub use rnea::rnea;

use crate::model::{Convention, JointKind, Link, Model, IDENTITY};
use alloc::borrow::Cow;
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

/// The joint's DH transform ⁱ⁻¹A_i(q_i) split into its rotation ⁱ⁻¹R_i and the position
/// ⁱ⁻¹p_i of the origin O_i in frame {i−1}.
///
/// With θ, d the joint's (offset-added) values:
/// R = Rz(θ)·Rx(α) = [[cθ, −sθ·cα, sθ·sα], [sθ, cθ·cα, −cθ·sα], [0, sα, cα]] and
/// p = (a·cθ, a·sθ, d).
pub(crate) fn link_transform(link: &Link, q: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let (theta, d) = match link.kind {
        JointKind::Revolute => (q + link.theta, link.d),
        JointKind::Prismatic => (link.theta, q + link.d),
    };
    let (st, ct) = ComplexField::sin_cos(theta);
    let (sa, ca) = ComplexField::sin_cos(link.alpha);
    let r = Matrix3::new(ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0.0, sa, ca);
    let p = Vector3::new(link.a * ct, link.a * st, d);
    (r, p)
}

/// ⁱr_{i−1,i}: the vector from O_{i−1} to O_i expressed in frame {i},
/// i.e. ⁱ⁻¹R_iᵀ·ⁱ⁻¹p_i = (a_i, d_i·sin α_i, d_i·cos α_i).
pub(crate) fn origin_offset_in_link(link: &Link, q: f64) -> Vector3<f64> {
    let d = match link.kind {
        JointKind::Revolute => link.d,
        JointKind::Prismatic => q + link.d,
    };
    let (sa, ca) = ComplexField::sin_cos(link.alpha);
    Vector3::new(link.a, d * sa, d * ca)
}

/// Forward kinematics: the homogeneous transforms ⁰T_i = ⁰A_1·…·ⁱ⁻¹A_i of every link
/// frame {i} (i = 1…N) in the base frame, in link order.
pub fn forward_kinematics(model: &Model, q: &[f64]) -> Result<Vec<Matrix4<f64>>, NumericError> {
    check_len(model, "q", q)?;
    let mut out = Vec::with_capacity(model.dof());
    let mut t = Matrix4::identity();
    for (link, &qi) in model.links.iter().zip(q) {
        let (r, p) = link_transform(link, qi);
        let mut a = Matrix4::identity();
        a.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
        a.fixed_view_mut::<3, 1>(0, 3).copy_from(&p);
        t *= a;
        out.push(t);
    }
    Ok(out)
}

/// The pose of the tool frame in the world frame: base · T₁(q₁) ⋯ T_N(q_N) · tool, with
/// T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i) in standard DH and
/// T_i = Rx(α_{i−1}) Tx(a_{i−1}) Rz(θ_i) Tz(d_i) in modified DH (a link's `a`, `alpha`
/// are then those of its preceding axis). This is where `base` and `tool` of a
/// description act; the dynamics depend on the base's rotation only.
pub fn tool_pose(model: &Model, q: &[f64]) -> Result<Matrix4<f64>, NumericError> {
    check_len(model, "q", q)?;
    let hom = |m: &[[f64; 4]; 4]| Matrix4::from_fn(|i, j| m[i][j]);
    let mut t = hom(&model.base);
    for (link, &qi) in model.links.iter().zip(q) {
        let (theta, d) = match link.kind {
            JointKind::Revolute => (qi + link.theta, link.d),
            JointKind::Prismatic => (link.theta, qi + link.d),
        };
        let (st, ct) = ComplexField::sin_cos(theta);
        let (sa, ca) = ComplexField::sin_cos(link.alpha);
        #[rustfmt::skip]
        let a = match model.convention {
            Convention::Standard => Matrix4::new(
                ct, -st * ca, st * sa, link.a * ct,
                st, ct * ca, -ct * sa, link.a * st,
                0.0, sa, ca, d,
                0.0, 0.0, 0.0, 1.0,
            ),
            Convention::Modified => Matrix4::new(
                ct, -st, 0.0, link.a,
                st * ca, ct * ca, -sa, -d * sa,
                st * sa, ct * sa, ca, d * ca,
                0.0, 0.0, 0.0, 1.0,
            ),
        };
        t *= a;
    }
    Ok(t * hom(&model.tool))
}

/// The model in the form the algorithms work on: standard DH, gravity in frame {0}
/// (borrowed when it already is).
pub(crate) fn standard(model: &Model) -> Cow<'_, Model> {
    if model.convention == Convention::Standard && model.base == IDENTITY {
        Cow::Borrowed(model)
    } else {
        Cow::Owned(model.standard_form())
    }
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
    let model = standard(model);
    let mut tau = rnea(&model, q, qd, qdd, model.gravity)?;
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
    let model = standard(model);
    let zero = vec![0.0; model.dof()];
    rnea(&model, q, &zero, &zero, model.gravity)
}

/// The Coriolis/centrifugal vector C(q, q̇)·q̇, computed as RNEA with q̈ = 0 and no
/// gravity (which equals RNEA(q, q̇, 0) − g(q)).
pub fn coriolis_vector(model: &Model, q: &[f64], qd: &[f64]) -> Result<Vec<f64>, NumericError> {
    check_len(model, "q", q)?;
    check_len(model, "qd", qd)?;
    let model = standard(model);
    let zero = vec![0.0; model.dof()];
    rnea(&model, q, qd, &zero, [0.0; 3])
}

/// The joint-space inertia (mass) matrix M(q), by the composite-rigid-body algorithm
/// ([`crba::mass_matrix_crba`]).
pub fn mass_matrix(model: &Model, q: &[f64]) -> Result<DMatrix<f64>, NumericError> {
    let model = standard(model);
    let mut m = mass_matrix_crba(&model, q)?;
    for (i, l) in model.links.iter().enumerate() {
        m[(i, i)] += l.rotor_inertia;
    }
    Ok(m)
}

/// Kinetic energy T = Σ_i ½·m_i·v_ciᵀv_ci + ½·ω_iᵀ·I_i·ω_i.
///
/// Link velocities come from a forward recursion in link frames (ω₀ = v₀ = 0,
/// z = (0, 0, 1), r = ⁱr_{i−1,i}, R = ⁱ⁻¹R_i):
/// - revolute: ω_i = Rᵀ(ω_{i−1} + q̇_i·z), v_i = Rᵀ·v_{i−1} + ω_i × r;
/// - prismatic: ω_i = Rᵀ·ω_{i−1}, v_i = Rᵀ(v_{i−1} + q̇_i·z) + ω_i × r;
/// - centre of mass: v_ci = v_i + ω_i × r_ci.
pub fn kinetic_energy(model: &Model, q: &[f64], qd: &[f64]) -> Result<f64, NumericError> {
    check_len(model, "q", q)?;
    check_len(model, "qd", qd)?;
    let model = standard(model);
    let z = Vector3::z();
    let mut w = Vector3::zeros();
    let mut v = Vector3::zeros();
    let mut t = 0.0;
    for (i, link) in model.links.iter().enumerate() {
        let (rot, _) = link_transform(link, q[i]);
        let rt = rot.transpose();
        let r = origin_offset_in_link(link, q[i]);
        match link.kind {
            JointKind::Revolute => {
                w = rt * (w + qd[i] * z);
                v = rt * v + w.cross(&r);
            }
            JointKind::Prismatic => {
                w = rt * w;
                v = rt * (v + qd[i] * z) + w.cross(&r);
            }
        }
        let rc = Vector3::from(link.com);
        let vc = v + w.cross(&rc);
        t += 0.5 * link.mass * vc.dot(&vc) + 0.5 * w.dot(&(link.inertia_matrix() * w));
        t += 0.5 * link.rotor_inertia * qd[i] * qd[i];
    }
    Ok(t)
}

/// Potential energy U = Σ_i −m_i·g₀ᵀ·p_ci, with p_ci = ⁰p_i + ⁰R_i·r_ci the centre of mass
/// of link i in the base frame (zero at the base origin).
pub fn potential_energy(model: &Model, q: &[f64]) -> Result<f64, NumericError> {
    let model = standard(model);
    let model = model.as_ref();
    let frames = forward_kinematics(model, q)?;
    let g0 = Vector3::from(model.gravity);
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
    use crate::model::{JointKind, Link, Model};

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
    fn random_inertia(rng: &mut SplitMix64) -> [f64; 6] {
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
        [
            i[(0, 0)],
            i[(1, 1)],
            i[(2, 2)],
            i[(0, 1)],
            i[(0, 2)],
            i[(1, 2)],
        ]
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

    /// Kinetic energy from link velocities equals ½·q̇ᵀ·M(q)·q̇.
    #[test]
    fn kinetic_energy_matches_mass_matrix() {
        let model = arm_6dof();
        for (q, qd, _) in states(6, 30, 3) {
            let m = mass_matrix(&model, &q).unwrap();
            let v = nalgebra::DVector::from_column_slice(&qd);
            let t_ref = 0.5 * v.dot(&(&m * &v));
            let t = kinetic_energy(&model, &q, &qd).unwrap();
            assert!(close(t, t_ref, 1e-12), "{t} vs {t_ref}");
        }
    }

    /// Power balance along a smooth trajectory: d/dt (T + U) = q̇ᵀ·τ, with τ from RNEA
    /// (with gravity) and the time derivative by a central difference.
    #[test]
    fn power_balance_along_trajectory() {
        let model = arm_6dof();
        let mut rng = SplitMix64(4);
        let amp = rng.vec(6, 0.3, 1.5);
        let freq = rng.vec(6, 0.5, 2.0);
        let phase = rng.vec(6, 0.0, 6.0);
        let traj = |t: f64| {
            let q: Vec<f64> = (0..6)
                .map(|i| amp[i] * (freq[i] * t + phase[i]).sin())
                .collect();
            let qd: Vec<f64> = (0..6)
                .map(|i| amp[i] * freq[i] * (freq[i] * t + phase[i]).cos())
                .collect();
            let qdd: Vec<f64> = (0..6)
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
            let power: f64 = qd.iter().zip(&tau).map(|(a, b)| a * b).sum();
            let de = (energy(t + h) - energy(t - h)) / (2.0 * h);
            assert!(
                (de - power).abs() < 1e-6 * power.abs().max(1.0),
                "{de} vs {power}"
            );
        }
    }

    /// g(q) = ∂U/∂q, by central differences.
    #[test]
    fn gravity_is_potential_gradient() {
        let model = arm_6dof();
        let h = 1e-5;
        for (q, _, _) in states(6, 10, 5) {
            let g = gravity(&model, &q).unwrap();
            for i in 0..6 {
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

    /// C(q, q̇)·q̇ from RNEA equals the Christoffel form
    /// c_i = Σ_jk (∂M_ij/∂q_k − ½·∂M_jk/∂q_i)·q̇_j·q̇_k with ∂M by central differences of
    /// the CRBA.
    #[test]
    fn coriolis_matches_christoffel_symbols() {
        let model = arm_6dof();
        let n = 6;
        let h = 1e-5;
        for (q, qd, _) in states(n, 8, 6) {
            let dm: Vec<DMatrix<f64>> = (0..n)
                .map(|k| {
                    let mut qp = q.clone();
                    let mut qm = q.clone();
                    qp[k] += h;
                    qm[k] -= h;
                    (mass_matrix(&model, &qp).unwrap() - mass_matrix(&model, &qm).unwrap())
                        / (2.0 * h)
                })
                .collect();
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

    /// τ = M·q̈ + C·q̇ + g, each piece computed separately.
    #[test]
    fn inverse_dynamics_decomposes() {
        let model = arm_6dof();
        for (q, qd, qdd) in states(6, 20, 7) {
            let tau = inverse_dynamics(&model, &q, &qd, &qdd).unwrap();
            let m = mass_matrix(&model, &q).unwrap();
            let c = coriolis_vector(&model, &q, &qd).unwrap();
            let g = gravity(&model, &q).unwrap();
            let mqdd = &m * nalgebra::DVector::from_column_slice(&qdd);
            let full = rnea(&model, &q, &qd, &[0.0; 6], model.gravity).unwrap();
            for i in 0..6 {
                let sum = mqdd[i] + c[i] + g[i];
                assert!(close(tau[i], sum, 1e-12), "{} vs {sum}", tau[i]);
                assert!(close(full[i] - g[i], c[i], 1e-12));
            }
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
