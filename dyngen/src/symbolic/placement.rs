//! The joints of a [`Convention::General`](crate::model::Convention::General) model
//! (a URDF file's chain) in the engine's frames.
//!
//! A general joint is placed by a constant transform O_i in the previous link's frame
//! and moves about or along a unit axis u_i of its link frame. The engine's recursions
//! (kinematics, Newton–Euler, composite bodies) take every joint about or along z, as
//! modified DH does; so each link gets an engine frame, its link frame turned by a
//! constant rotation A_i with A_i z = u_i. Then the joint moves the engine frame by
//! ⁱ⁻¹R_i = P_R Rot_z(q_i), ⁱ⁻¹p_i = P_p + q_i P_R z (prismatic), with the placement
//! P_i = A_{i−1}ᵀ O_i A_i; and the link's centre of mass and inertia enter as A_iᵀ c and
//! A_iᵀ I A_i. For an axis ±x, ±y, ±z, A_i is a signed permutation, exactly; for any
//! other, it is Rot_z(γ) Rot_y(β) of the axis' polar angles, whose sines and cosines are
//! numbers like any other constant angle's.

use super::ring::{Layout, Poly, V3};
use super::spec::{Elementary, Expr, Ratio};

/// A 3×3 matrix of polynomials.
pub type M3 = [[Poly; 3]; 3];

/// A general joint's placement in the engine frame of the previous link:
/// ⁱ⁻¹R_i = `rot` Rot_z(θ_i) and ⁱ⁻¹p_i = `trans` + d_i `rot` z.
#[derive(Clone)]
pub struct Placement {
    /// P_R.
    pub rot: M3,
    /// P_p.
    pub trans: V3,
}

/// A_i: elementary rotations that turn z into the unit `axis`.
pub fn alignment(axis: [f64; 3]) -> Vec<Elementary> {
    let quarter = |k: i128| Expr::Mul(Box::new(num(Ratio::new(k, 2))), Box::new(Expr::Pi));
    match axis {
        [0.0, 0.0, 1.0] => Vec::new(),
        [0.0, 0.0, -1.0] => vec![Elementary::RotX(quarter(2))],
        [1.0, 0.0, 0.0] => vec![Elementary::RotY(quarter(1))],
        [-1.0, 0.0, 0.0] => vec![Elementary::RotY(quarter(-1))],
        [0.0, 1.0, 0.0] => vec![Elementary::RotX(quarter(-1))],
        [0.0, -1.0, 0.0] => vec![Elementary::RotX(quarter(1))],
        [x, y, z] => {
            // u = (sin β cos γ, sin β sin γ, cos β) = Rot_z(γ) Rot_y(β) z.
            let beta = z.clamp(-1.0, 1.0).acos();
            let gamma = y.atan2(x);
            vec![
                Elementary::RotZ(num(Ratio::near_f64(gamma))),
                Elementary::RotY(num(Ratio::near_f64(beta))),
            ]
        }
    }
}

fn num(r: Option<Ratio>) -> Expr {
    Expr::Num(r.unwrap_or(Ratio::ZERO))
}

/// The inverse of a product of rotations: the factors reversed, each angle negated.
pub fn inverse(rotations: &[Elementary]) -> Vec<Elementary> {
    let neg = |e: &Expr| Expr::Neg(Box::new(e.clone()));
    rotations
        .iter()
        .rev()
        .filter_map(|t| match t {
            Elementary::RotX(e) => Some(Elementary::RotX(neg(e))),
            Elementary::RotY(e) => Some(Elementary::RotY(neg(e))),
            Elementary::RotZ(e) => Some(Elementary::RotZ(neg(e))),
            Elementary::Trans(_) => None,
        })
        .collect()
}

/// The identity matrix.
pub fn identity(l: &Layout) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| if i == j { l.one() } else { l.zero() }))
}

/// a b.
pub fn mat_mul(l: &Layout, a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| {
        std::array::from_fn(|k| {
            l.reduce(&(&(&(&a[i][0] * &b[0][k]) + &(&a[i][1] * &b[1][k])) + &(&a[i][2] * &b[2][k])))
        })
    })
}

/// a v.
pub fn mat_vec(l: &Layout, a: &M3, v: &V3) -> V3 {
    std::array::from_fn(|i| {
        l.reduce(&(&(&(&a[i][0] * &v[0]) + &(&a[i][1] * &v[1])) + &(&a[i][2] * &v[2])))
    })
}

/// aᵀ.
pub fn transpose(a: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| a[j][i].clone()))
}

/// Aᵀ c and Aᵀ I A: a centre of mass and an inertia `[xx, yy, zz, xy, xz, yz]` given in
/// the link frame, in the engine frame turned by A from it.
pub fn turn_inertial(l: &Layout, a: &M3, com: &V3, inertia: &[Poly; 6]) -> (V3, [Poly; 6]) {
    let at = transpose(a);
    let com = mat_vec(l, &at, com);
    let [xx, yy, zz, xy, xz, yz] = inertia.clone();
    let full: M3 = [
        [xx, xy.clone(), xz.clone()],
        [xy, yy, yz.clone()],
        [xz, yz, zz],
    ];
    let t = mat_mul(l, &mat_mul(l, &at, &full), a);
    let inertia = [
        t[0][0].clone(),
        t[1][1].clone(),
        t[2][2].clone(),
        t[0][1].clone(),
        t[0][2].clone(),
        t[1][2].clone(),
    ];
    (com, inertia)
}
