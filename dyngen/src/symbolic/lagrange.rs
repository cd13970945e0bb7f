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
///
/// Reduction modulo s² + c² − 1 is linear, so it is applied to the small pieces that
/// need it (v·v, the components of v × ω, the products ω_a ω_b) before they are
/// multiplied by parameters, and once more to the sum, where it finds nothing left
/// to do (unless a parameter itself carries a sine or cosine). Reducing each link's
/// whole T_i instead would reduce products that are already large, several times the
/// work.
pub fn kinetic_energy(l: &Layout, joints: &[JointPolys], motion: &[LinkMotion]) -> Poly {
    let half = l.rational(1, 2);
    let two = l.rational(2, 1);
    let mut t = l.zero();
    for (j, m) in joints.iter().zip(motion) {
        let (w, v, c) = (&m.omega, &m.v, &j.com);
        let [xx, yy, zz, xy, xz, yz] = &j.inertia;
        // ω_a ω_b, reduced, a ≤ b.
        let ww_ab = |a: usize, b: usize| l.reduce(&(&w[a] * &w[b]));
        let (w00, w11, w22) = (ww_ab(0, 0), ww_ab(1, 1), ww_ab(2, 2));
        let (w01, w02, w12) = (ww_ab(0, 1), ww_ab(0, 2), ww_ab(1, 2));
        let ww = &(&w00 + &w11) + &w22;
        // ωᵀ I ω
        let wiw = &(&(&(xx * &w00) + &(yy * &w11)) + &(zz * &w22))
            + &(&(&(&(xy * &w01) + &(xz * &w02)) + &(yz * &w12)) * &two);
        // (r_c·ω)²
        let cw2 = &(&(&(&(&c[0] * &c[0]) * &w00) + &(&(&c[1] * &c[1]) * &w11))
            + &(&(&c[2] * &c[2]) * &w22))
            + &(&(&(&(&(&c[0] * &c[1]) * &w01) + &(&(&c[0] * &c[2]) * &w02))
                + &(&(&c[1] * &c[2]) * &w12))
                * &two);
        let parallel = &(&dot(c, c) * &ww) - &cw2;
        let vv = l.reduce(&dot(v, v));
        let vxw = cross(v, w).map(|x| l.reduce(&x));
        let twice =
            &(&(&j.mass * &(&vv + &parallel)) + &wiw) + &(&(&j.mass * &dot(c, &vxw)) * &two);
        t = &t + &(&half * &twice);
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
    let first: Vec<Poly> = (0..n).map(|j| t.derivative(l.velocity_index(j))).collect();
    let mut m = vec![l.zero(); n * n];
    for j in 0..n {
        for k in j..n {
            let e = first[j].derivative(l.velocity_index(k));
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
                    e = &e + &(&gamma * &l.var(l.velocity_index(i)));
                }
            }
            c[k * n + j] = &e * &half;
        }
    }
    c
}

#[cfg(test)]
#[path = "lagrange_tests.rs"]
mod tests;
