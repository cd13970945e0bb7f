//! Lagrangian terms: kinetic and potential energy, M(q) as the Hessian of T in q̇,
//! g(q) = ∂U/∂q, and C(q, q̇) from the Christoffel symbols of M.

use super::kinematics::LinkMotion;
use super::ring::{cross, dot, Layout, Poly, V3};
use super::setup::JointPolys;

/// T = Σ_i ½ m_i v_ciᵀ v_ci + ½ ω_iᵀ I_ci ω_i, computed from the origin velocity v_i
/// (v_ci = v_i + ω_i × r_ci) as
///
/// T_i = ½ m vᵀv + m r_c·(v × ω) + ½ ωᵀ I_c ω + ½ m (|r_c|² |ω|² − (r_c·ω)²):
/// the same polynomial, but the large products v·v and v × ω never carry r_c, so far
/// fewer terms are multiplied than in |v_c|² (Panda: most of the derivation time).
pub fn kinetic_energy(l: &Layout, joints: &[JointPolys], motion: &[LinkMotion]) -> Poly {
    let half = l.rational(1, 2);
    let mut t = l.zero();
    for (j, m) in joints.iter().zip(motion) {
        let (w, v, c) = (&m.omega, &m.v, &j.com);
        let [xx, yy, zz, xy, xz, yz] = &j.inertia;
        let iw: V3 = [
            &(&(xx * &w[0]) + &(xy * &w[1])) + &(xz * &w[2]),
            &(&(xy * &w[0]) + &(yy * &w[1])) + &(yz * &w[2]),
            &(&(xz * &w[0]) + &(yz * &w[1])) + &(zz * &w[2]),
        ];
        let vv = l.reduce(&dot(v, v));
        let vxw = cross(v, w);
        let ww = l.reduce(&dot(w, w));
        let cw = dot(c, w);
        let parallel = &(&dot(c, c) * &ww) - &(&cw * &cw);
        let twice = &(&(&j.mass * &(&vv + &parallel)) + &dot(w, &iw))
            + &(&(&j.mass * &dot(c, &vxw)) * &l.rational(2, 1));
        t = &t + &l.reduce(&(&half * &twice));
    }
    l.reduce(&t)
}

/// U = −Σ_i m_i g₀ᵀ p_ci.
pub fn potential_energy(
    l: &Layout,
    joints: &[JointPolys],
    motion: &[LinkMotion],
    gravity: &V3,
) -> Poly {
    let mut u = l.zero();
    for (j, m) in joints.iter().zip(motion) {
        u = &u - &(&j.mass * &dot(gravity, &m.p_com));
    }
    l.reduce(&u)
}

/// M_jk = ∂²T/∂q̇_j∂q̇_k, row-major N×N.
pub fn mass_matrix(l: &Layout, t: &Poly) -> Vec<Poly> {
    let n = l.n;
    let first: Vec<Poly> = (0..n).map(|j| t.derivative(l.qd(j))).collect();
    let mut m = vec![l.zero(); n * n];
    for j in 0..n {
        for k in j..n {
            let e = first[j].derivative(l.qd(k));
            m[j * n + k] = e.clone();
            m[k * n + j] = e;
        }
    }
    m
}

/// g_j = ∂U/∂q_j.
pub fn gravity(l: &Layout, u: &Poly) -> Vec<Poly> {
    (0..l.n).map(|j| l.d_dq(u, j)).collect()
}

/// C_kj = Σ_i ½ (∂M_kj/∂q_i + ∂M_ki/∂q_j − ∂M_ij/∂q_k) q̇_i, row-major.
pub fn christoffel_coriolis(l: &Layout, m: &[Poly]) -> Vec<Poly> {
    let n = l.n;
    // dm[i][a*n+b] = ∂M_ab/∂q_i
    let dm: Vec<Vec<Poly>> = (0..n)
        .map(|i| {
            let mut d = vec![l.zero(); n * n];
            for a in 0..n {
                for b in a..n {
                    let e = l.d_dq(&m[a * n + b], i);
                    d[a * n + b] = e.clone();
                    d[b * n + a] = e;
                }
            }
            d
        })
        .collect();
    let half = l.rational(1, 2);
    let mut c = vec![l.zero(); n * n];
    for k in 0..n {
        for j in 0..n {
            let mut e = l.zero();
            for i in 0..n {
                let gamma = &(&dm[i][k * n + j] + &dm[j][k * n + i]) - &dm[k][i * n + j];
                if !gamma.is_zero() {
                    e = &e + &(&gamma * &l.var(l.qd(i)));
                }
            }
            c[k * n + j] = &e * &half;
        }
    }
    c
}
