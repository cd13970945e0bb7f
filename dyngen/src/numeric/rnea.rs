//! Recursive Newton–Euler inverse dynamics in link frames
//! (Siciliano et al., *Robotics*, §7.5; Craig, *Introduction to Robotics*, §6.5;
//! Featherstone, *Rigid Body Dynamics Algorithms*, §5.3).
//!
//! Notation, everything of link i expressed in its own frame {i} (see the
//! [parent module](super) for how each convention gives these): R_i = ⁱ⁻¹R_i(q_i),
//! p_i = ⁱ⁻¹p_i(q_i) (from O_{i−1} to O_i, in frame {i−1}), the unit joint axis u_i, the
//! lever ℓ_i from a point A_i of the axis to O_i, s_i = p_i − R_i·ℓ_i (from O_{i−1} to
//! A_i, in frame {i−1}), r_ci (from O_i to the centre of mass C_i), m_i, Ī_i (inertia
//! about C_i). ω_i, ω̇_i are the angular velocity and acceleration of link i, v_i and
//! p̈_i the velocity and acceleration of its origin O_i.
//!
//! **Forward recursion** (i = 1…N), started with ω₀ = ω̇₀ = v₀ = 0 and the base
//! "acceleration" p̈₀ = −g₀ (gravity enters as a fictitious upward acceleration of the
//! base):
//!
//! - revolute (A_i is a point of both links, so it moves with link i−1; then O_i moves
//!   with link i):
//!   ω_i = R_iᵀ·ω_{i−1} + q̇_i·u_i,
//!   ω̇_i = R_iᵀ·ω̇_{i−1} + q̈_i·u_i + ω_i × q̇_i·u_i,
//!   v_i = R_iᵀ(v_{i−1} + ω_{i−1} × s_i) + ω_i × ℓ_i,
//!   p̈_i = R_iᵀ(p̈_{i−1} + ω̇_{i−1} × s_i + ω_{i−1} × (ω_{i−1} × s_i))
//!   + ω̇_i × ℓ_i + ω_i × (ω_i × ℓ_i);
//! - prismatic (O_i slides along u_i relative to link i−1):
//!   ω_i = R_iᵀ·ω_{i−1}, ω̇_i = R_iᵀ·ω̇_{i−1},
//!   v_i = R_iᵀ(v_{i−1} + ω_{i−1} × p_i) + q̇_i·u_i,
//!   p̈_i = R_iᵀ(p̈_{i−1} + ω̇_{i−1} × p_i + ω_{i−1} × (ω_{i−1} × p_i))
//!   + 2·ω_i × q̇_i·u_i + q̈_i·u_i;
//! - centre of mass: p̈_ci = p̈_i + ω̇_i × r_ci + ω_i × (ω_i × r_ci).
//!
//! (In standard DH A_i = O_{i−1}, s_i = 0 and ℓ_i = ⁱr_{i−1,i}; in modified DH and the
//! general model A_i = O_i, ℓ_i = 0 and s_i = p_i.)
//!
//! **Backward recursion** (i = N…1), with f_{N+1} = n_{N+1} = 0; f_i and n_i are the force
//! and the moment about O_i that link i−1 exerts on link i, and R_{i+1}·f_{i+1},
//! R_{i+1}·n_{i+1} bring the next link's quantities into frame {i}:
//!
//! - f_i = R_{i+1}·f_{i+1} + m_i·p̈_ci,
//! - n_i = R_{i+1}·n_{i+1} + p_{i+1} × (R_{i+1}·f_{i+1}) + r_ci × m_i·p̈_ci
//!   + Ī_i·ω̇_i + ω_i × (Ī_i·ω_i).
//!
//! **Joint forces**: τ_i = u_iᵀ(n_i + ℓ_i × f_i) (revolute: the moment about A_i, a point
//! of the axis, along the axis) or τ_i = u_iᵀ·f_i (prismatic).

use super::{check_len, joints, Joint, NumericError};
use crate::model::{JointKind, Model};
use alloc::vec;
use alloc::vec::Vec;
use nalgebra::Vector3;

/// The motion of link i, in frame {i}.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LinkMotion {
    /// Angular velocity ω_i.
    pub w: Vector3<f64>,
    /// Angular acceleration ω̇_i.
    pub wd: Vector3<f64>,
    /// Velocity v_i of the origin O_i.
    pub v: Vector3<f64>,
    /// Acceleration p̈_i of the origin O_i (including the base's `base_acc`).
    pub acc: Vector3<f64>,
}

/// The forward recursion of the [module documentation](self), from a base at rest
/// with acceleration `base_acc` (−g₀ for gravity).
pub(crate) fn forward_pass(
    joints: &[Joint],
    qd: &[f64],
    qdd: &[f64],
    base_acc: Vector3<f64>,
) -> Vec<LinkMotion> {
    let mut prev = LinkMotion {
        w: Vector3::zeros(),
        wd: Vector3::zeros(),
        v: Vector3::zeros(),
        acc: base_acc,
    };
    joints
        .iter()
        .zip(qd.iter().zip(qdd))
        .map(|(j, (&qd, &qdd))| {
            let rt = j.rot.transpose();
            let u = j.axis;
            let (w0, wd0) = (prev.w, prev.wd);
            // A point at `s` (frame {i−1}) of link i−1: its velocity and acceleration.
            let carried = |s: &Vector3<f64>| {
                (
                    prev.v + w0.cross(s),
                    prev.acc + wd0.cross(s) + w0.cross(&w0.cross(s)),
                )
            };
            let next = match j.kind {
                JointKind::Revolute => {
                    let (va, aa) = carried(&(j.pos - j.rot * j.lever));
                    let w = rt * w0 + qd * u;
                    let wd = rt * wd0 + qdd * u + w.cross(&(qd * u));
                    let l = &j.lever;
                    LinkMotion {
                        w,
                        wd,
                        v: rt * va + w.cross(l),
                        acc: rt * aa + wd.cross(l) + w.cross(&w.cross(l)),
                    }
                }
                JointKind::Prismatic => {
                    let (vp, ap) = carried(&j.pos);
                    let w = rt * w0;
                    LinkMotion {
                        w,
                        wd: rt * wd0,
                        v: rt * vp + qd * u,
                        acc: rt * ap + 2.0 * w.cross(&(qd * u)) + qdd * u,
                    }
                }
            };
            prev = next;
            next
        })
        .collect()
}

/// Recursive Newton–Euler: the joint forces τ for joint positions `q`, velocities `qd`
/// and accelerations `qdd`, with the gravitational acceleration `gravity` in the base
/// frame {0} given explicitly (pass `[0.0; 3]` for none,
/// [`base_gravity(model)`](super::base_gravity) for the model's own). No rotor inertia
/// or friction (see [`inverse_dynamics`](super::inverse_dynamics)).
///
/// Any convention; see the [module documentation](self) for the formulas.
pub fn rnea(
    model: &Model,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    gravity: [f64; 3],
) -> Result<Vec<f64>, NumericError> {
    let joints = joints(model, q)?;
    check_len(model, "qd", qd)?;
    check_len(model, "qdd", qdd)?;
    let n = model.dof();
    let motion = forward_pass(&joints, qd, qdd, -Vector3::from(gravity));

    let mut tau = vec![0.0; n];
    // What link i exerts on link i+1 (f_{i+1}, and n_{i+1} about O_{i+1}), rotated into
    // frame {i}, and p_{i+1} (from O_i to O_{i+1}); zero past the tip.
    let mut f_next = Vector3::zeros();
    let mut n_next = Vector3::zeros();
    let mut p_next = Vector3::zeros();
    for i in (0..n).rev() {
        let (link, j, m) = (&model.links[i], &joints[i], &motion[i]);
        let rc = Vector3::from(link.com);
        let inertia = link.inertia_matrix();
        let acc_c = m.acc + m.wd.cross(&rc) + m.w.cross(&m.w.cross(&rc));
        let force = link.mass * acc_c;
        let f = f_next + force;
        let moment = n_next
            + p_next.cross(&f_next)
            + rc.cross(&force)
            + inertia * m.wd
            + m.w.cross(&(inertia * m.w));
        tau[i] = match j.kind {
            JointKind::Revolute => j.axis.dot(&(moment + j.lever.cross(&f))),
            JointKind::Prismatic => j.axis.dot(&f),
        };
        // Into frame {i−1} for the next step: R_i·f_i, R_i·n_i.
        f_next = j.rot * f;
        n_next = j.rot * moment;
        p_next = j.pos;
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
