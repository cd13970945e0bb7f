//! The joint-space inertia matrix M(q) by the composite-rigid-body algorithm
//! (Featherstone, *Rigid Body Dynamics Algorithms*, §6.2; Walker & Orin 1982, method 3).
//!
//! The algorithm is written in spatial-vector form with every quantity in **base
//! coordinates** (Plücker coordinates at the base origin O₀), which for a serial chain
//! needs no coordinate transforms between links:
//!
//! 1. Forward kinematics gives, for each link i, ⁰R_i, ⁰p_i and the centre of mass
//!    c_i = ⁰p_i + ⁰R_i·r_ci.
//! 2. The spatial inertia of link i about O₀ is held as its mass m_i, first moment of
//!    mass h_i = m_i·c_i and rotational inertia about O₀
//!    J_i = ⁰R_i·Ī_i·⁰R_iᵀ + m_i(|c_i|²·1 − c_i·c_iᵀ) (parallel-axis theorem); as a 6×6
//!    matrix on (ω, v_O) it is (J, S(h); S(h)ᵀ, m·1) (S(h) the cross-product matrix
//!    of h, S(h)·x = h × x): it maps a spatial velocity (ω, v) to the spatial momentum
//!    (L, p) = (J·ω + h × v, m·v − h × ω), and ½·(ω·L + v·p) is the kinetic energy.
//!    No division by a mass occurs, so massless links carrying inertia are fine.
//! 3. Composite inertias, tip to base: I^c_N = I_N, I^c_i = I_i + I^c_{i+1}
//!    (spatial inertias about the same point simply add).
//! 4. The motion subspace (joint axis) of joint i, which moves about/along the unit
//!    vector e_i = ⁰R_i·u_i through the point a_i = ⁰p_i − ⁰R_i·ℓ_i (u_i the axis and ℓ_i
//!    the lever from the axis to O_i, in frame {i}, as the [parent module](super)
//!    defines them: e_i = z_{i−1} and a_i = O_{i−1} in standard DH, e_i = z_i and
//!    a_i = O_i in modified DH, the frame's `axis` through O_i in the general model):
//!    S_i = (e_i, a_i × e_i) for a revolute joint (the velocity of the body-fixed point
//!    at O₀ for a unit rotation about that axis) and S_i = (0, e_i) for a prismatic one.
//! 5. For each j: F_j = I^c_j·S_j, and for i ≤ j
//!    M_ij = M_ji = S_iᵀ·F_j = ω_{S_i}·L_{F_j} + v_{S_i}·p_{F_j}.
//!
//! The cost is O(N²) (O(N) composite inertias plus N(N+1)/2 dot products), against the
//! O(N²) RNEA calls of [`mass_matrix_rnea_columns`], which is kept as a cross-check.

use super::{check_len, joints, link_frames, rnea::rnea, NumericError};
use crate::model::{JointKind, Model};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{DMatrix, Matrix3, Vector3};

/// A rigid body's spatial inertia about the base origin: mass, first moment of mass and
/// rotational inertia about the origin.
#[derive(Clone, Copy, Debug)]
struct SpatialInertia {
    mass: f64,
    first_moment: Vector3<f64>,
    rot: Matrix3<f64>,
}

impl SpatialInertia {
    /// Spatial momentum (L about O₀, p) of the body moving with spatial velocity (ω, v_O).
    fn momentum(&self, w: &Vector3<f64>, v: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
        let l = self.rot * w + self.first_moment.cross(v);
        let p = self.mass * v - self.first_moment.cross(w);
        (l, p)
    }

    fn add(&self, other: &SpatialInertia) -> SpatialInertia {
        SpatialInertia {
            mass: self.mass + other.mass,
            first_moment: self.first_moment + other.first_moment,
            rot: self.rot + other.rot,
        }
    }
}

/// The mass matrix M(q) by the composite-rigid-body algorithm (see the
/// [module documentation](self)), any convention, without the rotor inertias. The
/// result is exactly symmetric.
pub fn mass_matrix_crba(model: &Model, q: &[f64]) -> Result<DMatrix<f64>, NumericError> {
    let joints = joints(model, q)?;
    let frames = link_frames(&joints);
    let n = model.dof();

    // Link spatial inertias about the base origin, in base coordinates.
    let inertias: Vec<SpatialInertia> = model
        .links
        .iter()
        .zip(&frames)
        .map(|(link, t)| {
            let rot: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
            let p: Vector3<f64> = t.fixed_view::<3, 1>(0, 3).into_owned();
            let c = p + rot * Vector3::from(link.com);
            let i_c = rot * link.inertia_matrix() * rot.transpose();
            let parallel = link.mass * (Matrix3::identity() * c.dot(&c) - c * c.transpose());
            SpatialInertia {
                mass: link.mass,
                first_moment: link.mass * c,
                rot: i_c + parallel,
            }
        })
        .collect();

    // Composite inertias, tip to base.
    let mut composite = inertias.clone();
    for i in (0..n.saturating_sub(1)).rev() {
        composite[i] = inertias[i].add(&composite[i + 1]);
    }

    // Motion subspaces: joint i about/along e_i through a_i.
    let subspaces: Vec<(Vector3<f64>, Vector3<f64>)> = joints
        .iter()
        .zip(&frames)
        .map(|(j, t)| {
            let rot = t.fixed_view::<3, 3>(0, 0);
            let e = rot * j.axis;
            match j.kind {
                JointKind::Revolute => {
                    let a = t.fixed_view::<3, 1>(0, 3) - rot * j.lever;
                    (e, a.cross(&e))
                }
                JointKind::Prismatic => (Vector3::zeros(), e),
            }
        })
        .collect();

    let mut m = DMatrix::zeros(n, n);
    for j in 0..n {
        let (wj, vj) = &subspaces[j];
        let (l, p) = composite[j].momentum(wj, vj);
        for i in 0..=j {
            let (wi, vi) = &subspaces[i];
            let mij = wi.dot(&l) + vi.dot(&p);
            m[(i, j)] = mij;
            m[(j, i)] = mij;
        }
    }
    Ok(m)
}

/// The mass matrix assembled column by column from N RNEA calls: column j is
/// τ(q, q̇ = 0, q̈ = e_j) without gravity (any convention, without the rotor inertias).
/// Slower than [`mass_matrix_crba`]; meant as an independent cross-check. Symmetric
/// only up to rounding.
pub fn mass_matrix_rnea_columns(model: &Model, q: &[f64]) -> Result<DMatrix<f64>, NumericError> {
    check_len(model, "q", q)?;
    let n = model.dof();
    let zero = vec![0.0; n];
    let mut m = DMatrix::zeros(n, n);
    let mut e = vec![0.0; n];
    for j in 0..n {
        e[j] = 1.0;
        let col = rnea(model, q, &zero, &e, [0.0; 3])?;
        e[j] = 0.0;
        for (i, v) in col.into_iter().enumerate() {
            m[(i, j)] = v;
        }
    }
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::super::test_models::*;
    use super::*;

    /// CRBA against RNEA columns on a 6-joint arm with a prismatic joint and full
    /// inertias, at random states.
    #[test]
    fn crba_equals_rnea_columns() {
        let model = arm_6dof();
        let mut rng = SplitMix64(0xC4BA);
        for _ in 0..50 {
            let q = rng.vec(6, -3.0, 3.0);
            let a = mass_matrix_crba(&model, &q).unwrap();
            let b = mass_matrix_rnea_columns(&model, &q).unwrap();
            let scale = b.amax();
            assert!((&a - &b).amax() <= 1e-12 * scale, "\n{a}\n{b}");
        }
    }

    /// M(q) is symmetric positive definite (Cholesky succeeds, all eigenvalues > 0).
    #[test]
    fn mass_matrix_symmetric_positive_definite() {
        let mut rng = SplitMix64(0x5D);
        for model in [arm_6dof(), planar_2r()] {
            let n = model.dof();
            for _ in 0..30 {
                let q = rng.vec(n, -3.0, 3.0);
                let m = mass_matrix_crba(&model, &q).unwrap();
                assert_eq!(m, m.transpose());
                let r = mass_matrix_rnea_columns(&model, &q).unwrap();
                assert!((&r - r.transpose()).amax() <= 1e-12 * r.amax());
                assert!(m.clone().cholesky().is_some());
                let eig = m.symmetric_eigenvalues();
                assert!(eig.min() > 0.0, "{eig}");
            }
        }
    }

    /// A massless link that still carries rotational inertia (as the PUMA 560's first
    /// link does) contributes only its inertia about the joint axis.
    #[test]
    fn massless_link_with_inertia() {
        let mut model = planar_2r();
        model.links[0].mass = 0.0;
        model.links[0].inertia = [0.2, 0.35, 0.1, 0.0, 0.0, 0.0];
        let q = [0.3, -0.8];
        let a = mass_matrix_crba(&model, &q).unwrap();
        let b = mass_matrix_rnea_columns(&model, &q).unwrap();
        assert!((&a - &b).amax() <= 1e-13 * b.amax());
        let c2 = q[1].cos();
        let a1 = 0.1 + IZZ2 + M2 * D2 * D2 + M2 * L1 * L1;
        assert!(close(a[(0, 0)], a1 + 2.0 * M2 * L1 * D2 * c2, 1e-13));
    }
}
