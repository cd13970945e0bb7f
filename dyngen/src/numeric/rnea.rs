//! Recursive Newton–Euler inverse dynamics in link frames
//! (Siciliano et al., *Robotics*, §7.5; Craig, *Introduction to Robotics*, §6.5).
//!
//! Notation, everything of link i expressed in its own frame {i}:
//! R_i = ⁱ⁻¹R_i (rotation of the DH transform), z = (0, 0, 1) (the joint axis z_{i−1}
//! in frame {i−1}; Rᵢᵀ·z is the same axis seen from frame {i}), r_i = ⁱr_{i−1,i} =
//! R_iᵀ·ⁱ⁻¹p_i (from O_{i−1} to O_i), r_ci (from O_i to the centre of mass C_i), m_i, Ī_i
//! (inertia about C_i).
//!
//! **Forward recursion** (i = 1…N), started with ω₀ = ω̇₀ = 0 and the base "acceleration"
//! p̈₀ = −g₀ (gravity enters as a fictitious upward acceleration of the base):
//!
//! - revolute:
//!   ω_i = R_iᵀ(ω_{i−1} + q̇_i·z),
//!   ω̇_i = R_iᵀ(ω̇_{i−1} + q̈_i·z + q̇_i·ω_{i−1} × z),
//!   p̈_i = R_iᵀ·p̈_{i−1} + ω̇_i × r_i + ω_i × (ω_i × r_i);
//! - prismatic:
//!   ω_i = R_iᵀ·ω_{i−1}, ω̇_i = R_iᵀ·ω̇_{i−1},
//!   p̈_i = R_iᵀ(p̈_{i−1} + q̈_i·z) + 2·q̇_i·ω_i × (R_iᵀ·z) + ω̇_i × r_i + ω_i × (ω_i × r_i);
//! - centre of mass: p̈_ci = p̈_i + ω̇_i × r_ci + ω_i × (ω_i × r_ci).
//!
//! **Backward recursion** (i = N…1), with f_{N+1} = μ_{N+1} = 0; f_i and μ_i are the force
//! and the moment (about O_{i−1}) that link i−1 exerts on link i, and R_{i+1}·f_{i+1},
//! R_{i+1}·μ_{i+1} bring the next link's quantities into frame {i}:
//!
//! - f_i = R_{i+1}·f_{i+1} + m_i·p̈_ci,
//! - μ_i = −f_i × (r_i + r_ci) + R_{i+1}·μ_{i+1} + (R_{i+1}·f_{i+1}) × r_ci
//!   + Ī_i·ω̇_i + ω_i × (Ī_i·ω_i).
//!
//! **Joint forces**: τ_i = μ_iᵀ(R_iᵀ·z) (revolute) or τ_i = f_iᵀ(R_iᵀ·z) (prismatic).
//! Since μ_i is taken about O_{i−1}, which lies on the joint axis, this is the torque
//! about the axis.

use super::{check_len, link_transform, origin_offset_in_link, NumericError};
use crate::model::{JointKind, Model};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::{Matrix3, Vector3};

/// Recursive Newton–Euler: the joint forces τ for joint positions `q`, velocities `qd`
/// and accelerations `qdd`, with the gravitational acceleration `gravity` (base frame)
/// given explicitly (pass `[0.0; 3]` for none, `model.gravity` for the model's own).
///
/// See the [module documentation](self) for the formulas.
pub fn rnea(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: [f64; 3],
) -> Result<Vec<f64>, NumericError> {
    check_len(model, "q", q)?;
    check_len(model, "qd", qd)?;
    check_len(model, "qdd", qdd)?;
    let n = model.dof();
    let z = Vector3::z();

    // Per-link kinematic data kept for the backward pass.
    let mut rots: Vec<Matrix3<f64>> = Vec::with_capacity(n);
    let mut offsets: Vec<Vector3<f64>> = Vec::with_capacity(n);
    let mut omegas: Vec<Vector3<f64>> = Vec::with_capacity(n);
    let mut omega_dots: Vec<Vector3<f64>> = Vec::with_capacity(n);
    let mut acc_coms: Vec<Vector3<f64>> = Vec::with_capacity(n);

    let mut w = Vector3::zeros();
    let mut wd = Vector3::zeros();
    let mut acc = -Vector3::from(gravity);

    for (i, link) in model.links.iter().enumerate() {
        let (rot, _) = link_transform(link, q[i]);
        let rt = rot.transpose();
        let r = origin_offset_in_link(link, q[i]);
        match link.kind {
            JointKind::Revolute => {
                let w_new = rt * (w + qd[i] * z);
                wd = rt * (wd + qdd[i] * z + qd[i] * w.cross(&z));
                w = w_new;
                acc = rt * acc + wd.cross(&r) + w.cross(&w.cross(&r));
            }
            JointKind::Prismatic => {
                w = rt * w;
                wd = rt * wd;
                acc = rt * (acc + qdd[i] * z)
                    + 2.0 * qd[i] * w.cross(&(rt * z))
                    + wd.cross(&r)
                    + w.cross(&w.cross(&r));
            }
        }
        let rc = Vector3::from(link.com);
        let acc_c = acc + wd.cross(&rc) + w.cross(&w.cross(&rc));
        rots.push(rot);
        offsets.push(r);
        omegas.push(w);
        omega_dots.push(wd);
        acc_coms.push(acc_c);
    }

    let mut tau = vec![0.0; n];
    // Force and moment of link i+1 on link i... carried as the next link's f, μ
    // already rotated into the current frame.
    let mut f_next = Vector3::zeros();
    let mut mu_next = Vector3::zeros();
    for i in (0..n).rev() {
        let link = &model.links[i];
        let rc = Vector3::from(link.com);
        let inertia = link.inertia_matrix();
        let (w, wd) = (omegas[i], omega_dots[i]);
        let f = f_next + link.mass * acc_coms[i];
        let mu = -f.cross(&(offsets[i] + rc))
            + mu_next
            + f_next.cross(&rc)
            + inertia * wd
            + w.cross(&(inertia * w));
        let axis = rots[i].transpose() * z;
        tau[i] = match link.kind {
            JointKind::Revolute => mu.dot(&axis),
            JointKind::Prismatic => f.dot(&axis),
        };
        // Into frame {i−1} for the next step: R_i·f_i, R_i·μ_i.
        f_next = rots[i] * f;
        mu_next = rots[i] * mu;
    }
    Ok(tau)
}

#[cfg(test)]
mod tests {
    use super::super::test_models::*;
    use super::*;
    use crate::model::Link;

    /// A single free-hanging pendulum: τ = (I_zz + m·l²)·q̈ + m·g·l·sin q.
    #[test]
    fn pendulum() {
        let (m, l, izz, g0) = (1.7, 0.6, 0.02, 9.81);
        let model = Model {
            links: vec![Link {
                kind: JointKind::Revolute,
                theta: 0.0,
                d: 0.0,
                a: l,
                alpha: 0.0,
                mass: m,
                com: [0.0, 0.0, 0.0],
                inertia: [0.0, 0.0, izz, 0.0, 0.0, 0.0],
                ..Default::default()
            }],
            gravity: [g0, 0.0, 0.0], // hangs along +x at q = 0
            ..Default::default()
        };
        for &(q, qd, qdd) in &[(0.3, 1.0, -2.0), (-1.2, 0.0, 0.5), (2.5, -3.0, 4.0)] {
            let tau = rnea(&model, &[q], &[qd], &[qdd], model.gravity).unwrap()[0];
            let reference = (izz + m * l * l) * qdd + m * g0 * l * f64::sin(q);
            assert!(close(tau, reference, 1e-13), "{tau} vs {reference}");
        }
    }

    /// A single vertical prismatic joint: τ = m·(q̈ + g), whatever the link's offsets.
    #[test]
    fn vertical_slider() {
        let model = Model {
            links: vec![Link {
                kind: JointKind::Prismatic,
                theta: 0.4,
                d: 0.2,
                a: 0.3,
                alpha: 0.9,
                mass: 2.5,
                com: [0.1, -0.2, 0.05],
                inertia: [0.1, 0.2, 0.15, 0.01, -0.02, 0.03],
                ..Default::default()
            }],
            gravity: [0.0, 0.0, -9.81],
            ..Default::default()
        };
        let tau = rnea(&model, &[0.7], &[1.3], &[-0.4], model.gravity).unwrap()[0];
        assert!(close(tau, 2.5 * (-0.4 + 9.81), 1e-13), "{tau}");
    }

    /// Gravity can be passed explicitly and enters linearly.
    #[test]
    fn gravity_is_linear() {
        let model = arm_6dof();
        let mut rng = SplitMix64(11);
        let q = rng.vec(6, -2.0, 2.0);
        let zero = [0.0; 6];
        let gx = rnea(&model, &q, &zero, &zero, [1.0, 0.0, 0.0]).unwrap();
        let gy = rnea(&model, &q, &zero, &zero, [0.0, 1.0, 0.0]).unwrap();
        let gz = rnea(&model, &q, &zero, &zero, [0.0, 0.0, 1.0]).unwrap();
        let [a, b, c] = model.gravity;
        let g = rnea(&model, &q, &zero, &zero, model.gravity).unwrap();
        for i in 0..6 {
            assert!(close(g[i], a * gx[i] + b * gy[i] + c * gz[i], 1e-13));
        }
    }
}
