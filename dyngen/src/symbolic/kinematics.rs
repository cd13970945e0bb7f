//! Moving frames: angular velocity ω_i and centre-of-mass velocity v_ci of every link
//! in its own frame i, and the centre of mass p_ci in the base frame.
//!
//! With R = ⁱ⁻¹R_i = Rot_z(θ_i) Rot_x(α_i) and ⁱr_{i−1,i} = (a_i, d_i sin α_i, d_i cos α_i):
//!
//! ω_i = Rᵀ (ω_{i−1} + (1 − σ_i) q̇_i z),
//! v_i = Rᵀ (v_{i−1} + σ_i q̇_i z) + ω_i × ⁱr_{i−1,i},
//! v_ci = v_i + ω_i × r_ci,  ω_0 = v_0 = 0;
//!
//! p_i = p_{i−1} + ⁰R_{i−1} (a_i cos θ_i, a_i sin θ_i, d_i),  ⁰R_i = ⁰R_{i−1} R,
//! p_ci = p_i + ⁰R_i r_ci.
//!
//! Modified DH (Craig), with R = Rot_x(α_{i−1}) Rot_z(θ_i) and
//! ⁱ⁻¹p_i = (a_{i−1}, −d_i sin α_{i−1}, d_i cos α_{i−1}) in frame i−1, the joint acting
//! about/along z_i:
//!
//! ω_i = Rᵀ ω_{i−1} + (1 − σ_i) q̇_i z,
//! v_i = Rᵀ (v_{i−1} + ω_{i−1} × ⁱ⁻¹p_i) + σ_i q̇_i z,
//! p_i = p_{i−1} + ⁰R_{i−1} ⁱ⁻¹p_i.

use super::ring::{add, cross, Layout, Poly, V3};
use super::setup::JointPolys;
use crate::model::{Convention, JointKind};

/// The kinematic quantities of one link.
pub struct LinkMotion {
    /// ω_i in frame i.
    pub omega: V3,
    /// v_i (the origin of frame i) in frame i.
    pub v: V3,
    /// p_ci in the base frame.
    pub p_com: V3,
}

type M3 = [[Poly; 3]; 3];

/// Modified DH: ⁱ⁻¹R_i = Rot_x(α_{i−1}) Rot_z(θ_i) and ⁱ⁻¹p_i = (a_{i−1}, −d_i sin α_{i−1},
/// d_i cos α_{i−1}); a general joint: P_R Rot_z(θ_i) and P_p + d_i P_R z.
fn transform_modified(j: &JointPolys, l: &Layout) -> (M3, V3) {
    let (ct, st, ca, sa) = (&j.cos_theta, &j.sin_theta, &j.cos_alpha, &j.sin_alpha);
    let neg = |p: Poly| l.zero() - p;
    if let Some(p) = &j.placement {
        let rz: M3 = [
            [ct.clone(), neg(st.clone()), l.zero()],
            [st.clone(), ct.clone(), l.zero()],
            [l.zero(), l.zero(), l.one()],
        ];
        let offset = std::array::from_fn(|k| l.reduce(&(&p.trans[k] + &(&j.d * &p.rot[k][2]))));
        return (mat_mul(&p.rot, &rz, l), offset);
    }
    let r = [
        [ct.clone(), neg(st.clone()), l.zero()],
        [st * ca, ct * ca, neg(sa.clone())],
        [st * sa, ct * sa, ca.clone()],
    ];
    let offset = [
        j.a.clone(),
        l.zero() - &j.d * &j.sin_alpha,
        &j.d * &j.cos_alpha,
    ];
    (r, offset)
}

fn rotation(j: &JointPolys, l: &Layout) -> M3 {
    let (ct, st, ca, sa) = (&j.cos_theta, &j.sin_theta, &j.cos_alpha, &j.sin_alpha);
    let neg = |p: Poly| l.zero() - p;
    [
        [ct.clone(), neg(st * ca), st * sa],
        [st.clone(), ct * ca, neg(ct * sa)],
        [l.zero(), sa.clone(), ca.clone()],
    ]
}

fn mul_t(r: &M3, v: &V3, l: &Layout) -> V3 {
    // Rᵀ v
    let col =
        |k: usize| l.reduce(&(&(&(&r[0][k] * &v[0]) + &(&r[1][k] * &v[1])) + &(&r[2][k] * &v[2])));
    [col(0), col(1), col(2)]
}

fn mul(r: &M3, v: &V3, l: &Layout) -> V3 {
    let row =
        |k: usize| l.reduce(&(&(&(&r[k][0] * &v[0]) + &(&r[k][1] * &v[1])) + &(&r[k][2] * &v[2])));
    [row(0), row(1), row(2)]
}

fn mat_mul(a: &M3, b: &M3, l: &Layout) -> M3 {
    let e = |i: usize, k: usize| {
        l.reduce(&(&(&(&a[i][0] * &b[0][k]) + &(&a[i][1] * &b[1][k])) + &(&a[i][2] * &b[2][k])))
    };
    [
        [e(0, 0), e(0, 1), e(0, 2)],
        [e(1, 0), e(1, 1), e(1, 2)],
        [e(2, 0), e(2, 1), e(2, 2)],
    ]
}

fn reduce3(v: V3, l: &Layout) -> V3 {
    let [a, b, c] = v;
    [l.reduce(&a), l.reduce(&b), l.reduce(&c)]
}

/// Runs the moving-frames recursion base to tip.
pub fn moving_frames(
    layout: &Layout,
    joints: &[JointPolys],
    convention: Convention,
) -> Vec<LinkMotion> {
    match convention {
        Convention::Standard => moving_frames_standard(layout, joints),
        Convention::Modified | Convention::General => moving_frames_modified(layout, joints),
    }
}

fn moving_frames_modified(l: &Layout, joints: &[JointPolys]) -> Vec<LinkMotion> {
    let mut omega: V3 = [l.zero(), l.zero(), l.zero()];
    let mut v: V3 = [l.zero(), l.zero(), l.zero()];
    let mut r0: M3 = [
        [l.one(), l.zero(), l.zero()],
        [l.zero(), l.one(), l.zero()],
        [l.zero(), l.zero(), l.one()],
    ];
    let mut p: V3 = [l.zero(), l.zero(), l.zero()];
    let mut out = Vec::new();
    for (i, j) in joints.iter().enumerate() {
        let (r, offset) = transform_modified(j, l);
        let qd = l.var(l.velocity_index(i));
        let v_in = add(&v, &cross(&omega, &offset));
        let mut w_new = mul_t(&r, &omega, l);
        let mut v_new = mul_t(&r, &v_in, l);
        match j.kind {
            JointKind::Revolute => w_new[2] = &w_new[2] + &qd,
            JointKind::Prismatic => v_new[2] = &v_new[2] + &qd,
        }
        omega = w_new;
        v = v_new;
        p = reduce3(add(&p, &mul(&r0, &offset, l)), l);
        r0 = mat_mul(&r0, &r, l);
        let p_com = reduce3(add(&p, &mul(&r0, &j.com, l)), l);
        out.push(LinkMotion {
            omega: omega.clone(),
            v: v.clone(),
            p_com,
        });
    }
    out
}

fn moving_frames_standard(layout: &Layout, joints: &[JointPolys]) -> Vec<LinkMotion> {
    let l = layout;
    let mut omega: V3 = [l.zero(), l.zero(), l.zero()];
    let mut v: V3 = [l.zero(), l.zero(), l.zero()];
    let mut r0: M3 = [
        [l.one(), l.zero(), l.zero()],
        [l.zero(), l.one(), l.zero()],
        [l.zero(), l.zero(), l.one()],
    ];
    let mut p: V3 = [l.zero(), l.zero(), l.zero()];
    let mut out = Vec::new();
    for (i, j) in joints.iter().enumerate() {
        let r = rotation(j, l);
        let qd = l.var(l.velocity_index(i));
        let mut w_in = omega.clone();
        let mut v_in = v.clone();
        match j.kind {
            JointKind::Revolute => w_in[2] = &w_in[2] + &qd,
            JointKind::Prismatic => v_in[2] = &v_in[2] + &qd,
        }
        omega = mul_t(&r, &w_in, l);
        let r_link: V3 = [j.a.clone(), &j.d * &j.sin_alpha, &j.d * &j.cos_alpha];
        v = reduce3(add(&mul_t(&r, &v_in, l), &cross(&omega, &r_link)), l);

        let step: V3 = [&j.a * &j.cos_theta, &j.a * &j.sin_theta, j.d.clone()];
        p = reduce3(add(&p, &mul(&r0, &step, l)), l);
        r0 = mat_mul(&r0, &r, l);
        let p_com = reduce3(add(&p, &mul(&r0, &j.com, l)), l);
        out.push(LinkMotion {
            omega: omega.clone(),
            v: v.clone(),
            p_com,
        });
    }
    out
}
