//! The joint transforms of the forward pass: ⁱ⁻¹R_i and the offset between the
//! frames' origins, as graded values, from a joint's DH parameters (standard or
//! modified) or its general placement.

use super::engine::Engine;
use super::graded::{Graded, GradedMatrix, GradedVector};
use crate::symbolic::setup::JointPolys;

/// A joint's DH parameters as graded values.
pub(super) struct DhParameters {
    /// cos θ_i (in s_i, c_i for a revolute joint).
    cos_theta: Graded,
    /// sin θ_i.
    sin_theta: Graded,
    /// cos α_i.
    cos_alpha: Graded,
    /// sin α_i.
    sin_alpha: Graded,
    /// a_i.
    a: Graded,
    /// d_i (with q_i for a prismatic joint).
    d: Graded,
    /// A general joint's placement (P_R, P_p).
    placement: Option<(GradedMatrix, GradedVector)>,
}

/// Joint `j`'s θ, α, a and d as graded values.
pub(super) fn dh_parameters(engine: &mut Engine, j: &JointPolys) -> DhParameters {
    DhParameters {
        cos_theta: engine.lift(&j.cos_theta),
        sin_theta: engine.lift(&j.sin_theta),
        cos_alpha: engine.lift(&j.cos_alpha),
        sin_alpha: engine.lift(&j.sin_alpha),
        a: engine.lift(&j.a),
        d: engine.lift(&j.d),
        placement: j.placement.as_ref().map(|p| {
            let rotation =
                std::array::from_fn(|i| std::array::from_fn(|k| engine.lift(&p.rot[i][k])));
            let translation = std::array::from_fn(|k| engine.lift(&p.trans[k]));
            (rotation, translation)
        }),
    }
}

/// Standard DH: ⁱ⁻¹R_i = Rot_z(θ) Rot_x(α) and r_i = (a_i, d_i sin α_i, d_i cos α_i),
/// the origin of frame i from that of i − 1, in frame i.
pub(super) fn standard_transform(
    engine: &mut Engine,
    dh: &DhParameters,
) -> (GradedMatrix, GradedVector) {
    let DhParameters {
        cos_theta: ct,
        sin_theta: st,
        cos_alpha: ca,
        sin_alpha: sa,
        a,
        d,
        ..
    } = dh;
    let stca = engine.product(st, ca);
    let stsa = engine.product(st, sa);
    let ctca = engine.product(ct, ca);
    let ctsa = engine.product(ct, sa);
    let r = [
        [ct.clone(), engine.negative(&stca), stsa],
        [st.clone(), ctca, engine.negative(&ctsa)],
        [Graded::new(), sa.clone(), ca.clone()],
    ];
    let dsa = engine.product(d, sa);
    let dca = engine.product(d, ca);
    (r, [a.clone(), dsa, dca])
}

/// Modified DH: ⁱ⁻¹R_i = Rot_x(α) Rot_z(θ) and ⁱ⁻¹p_i = (a_i, −d_i sin α_i,
/// d_i cos α_i) in frame i − 1; a general joint: [`placed_transform`].
pub(super) fn modified_transform(
    engine: &mut Engine,
    dh: &DhParameters,
) -> (GradedMatrix, GradedVector) {
    let DhParameters {
        cos_theta: ct,
        sin_theta: st,
        cos_alpha: ca,
        sin_alpha: sa,
        a,
        d,
        placement,
    } = dh;
    if let Some((rotation, translation)) = placement {
        return placed_transform(engine, ct, st, d, rotation, translation);
    }
    let stca = engine.product(st, ca);
    let ctca = engine.product(ct, ca);
    let stsa = engine.product(st, sa);
    let ctsa = engine.product(ct, sa);
    let r = [
        [ct.clone(), engine.negative(st), Graded::new()],
        [stca, ctca, engine.negative(sa)],
        [stsa, ctsa, ca.clone()],
    ];
    let dsa = engine.product(d, sa);
    let dca = engine.product(d, ca);
    (r, [a.clone(), engine.negative(&dsa), dca])
}

/// A general joint: ⁱ⁻¹R_i = P_R Rot_z(θ), whose columns are (cθ P₀ + sθ P₁,
/// cθ P₁ − sθ P₀, P₂), and ⁱ⁻¹p_i = P_p + d_i P₂.
fn placed_transform(
    engine: &mut Engine,
    ct: &Graded,
    st: &Graded,
    d: &Graded,
    rotation: &GradedMatrix,
    translation: &GradedVector,
) -> (GradedMatrix, GradedVector) {
    let mut r: GradedMatrix = Default::default();
    let mut offset: GradedVector = Default::default();
    for i in 0..3 {
        let a = engine.product(ct, &rotation[i][0]);
        let b = engine.product(st, &rotation[i][1]);
        r[i][0] = engine.sum(&a, &b);
        let a = engine.product(ct, &rotation[i][1]);
        let b = engine.product(st, &rotation[i][0]);
        r[i][1] = engine.difference(&a, &b);
        r[i][2] = rotation[i][2].clone();
        let t = engine.product(d, &rotation[i][2]);
        offset[i] = engine.sum(&translation[i], &t);
    }
    (r, offset)
}
