//! From the [`RobotSpec`] to polynomials: assigns the stage-1 variables and lowers
//! every value slot. Constant angles that are multiples of π/2 get exact sines and
//! cosines (0, ±1); any other constant angle (`0.3`, `55deg`, `pi/6`) gets a rational
//! point of the unit circle within 2·10⁻¹⁶ of (cos, sin) ([`unit_circle_point`]), so its
//! sine and cosine are numbers that the coefficients absorb, and s² + c² = 1 holds
//! exactly. Only an angle with a parameter in it gets a (sin, cos) pair of tail
//! variables, evaluated numerically in `coefficients()`.
//!
//! A revolute joint's constant offset that is not a multiple of π/2 is not expanded at
//! all: it is absorbed into the joint's angle ([`absorbed_offset`]), so the derivation's
//! s_i, c_i are sin and cos of q_i + offset, and the generated code computes them so.

use super::placement::{self, Placement, M3};
use super::ring::{Layout, Poly, V3};
use super::spec::{Elementary, Expr, Ratio, RobotSpec};
use super::DeriveError;
use crate::model::{Convention, JointKind};

/// A tail variable: a physical parameter of the model, π, or sin/cos of a constant angle.
/// What a tail variable of stage 1 stands for.
#[derive(Clone, Debug, PartialEq)]
pub enum TailVar {
    /// A user parameter.
    Param(String),
    /// sin of an angle with a parameter in it.
    Sin(Expr),
    /// cos of an angle with a parameter in it.
    Cos(Expr),
    /// π where it enters a length or an inertial value.
    Pi,
}

/// Every slot of one joint as polynomials.
pub struct JointPolys {
    /// Joint kind.
    pub kind: JointKind,
    /// cos θ_i and sin θ_i (in s_i, c_i for a revolute joint).
    pub cos_theta: Poly,
    /// sin θ_i.
    pub sin_theta: Poly,
    /// d_i (with q_i for a prismatic joint).
    pub d: Poly,
    /// a_i.
    pub a: Poly,
    /// cos α_i.
    pub cos_alpha: Poly,
    /// sin α_i.
    pub sin_alpha: Poly,
    /// m_i.
    pub mass: Poly,
    /// r_ci.
    pub com: V3,
    /// I_ci as `[xx, yy, zz, xy, xz, yz]`.
    pub inertia: [Poly; 6],
    /// F_v, when modelled.
    pub viscous: Option<Poly>,
    /// F_c, when modelled.
    pub coulomb: Option<Poly>,
    /// G² J_m, when modelled.
    pub rotor: Option<Poly>,
    /// A general joint's placement, which the recursions use instead of α_i and a_i
    /// (and which makes frame i the link frame turned by the axis alignment, see
    /// [`placement`](super::placement)).
    pub placement: Option<Placement>,
}

/// Stage 1: layout, what its tail variables mean, the lowered joints and gravity.
pub struct Setup {
    /// The ring.
    pub layout: Layout,
    /// Meaning of each tail variable.
    pub tail: Vec<TailVar>,
    /// Joints.
    pub joints: Vec<JointPolys>,
    /// g₀ in frame {0}: R_baseᵀ g₀(world).
    pub gravity: V3,
    /// The recursion: standard DH, or modified DH, which general joints use too (with
    /// their [`JointPolys::placement`]).
    pub convention: crate::model::Convention,
    /// Whether the derivative programs are wanted (`derivatives: true`).
    pub derivatives: bool,
}

/// A constant angle: `Some(k)` when it equals k·π/2 exactly.
fn quarter_turns(e: &Expr) -> Option<i64> {
    let (r, p) = e.as_rational_plus_pi()?;
    if !r.is_zero() {
        return None;
    }
    // p·π = k·π/2  ⇔  k = 2p integer.
    let k = p.checked_mul(Ratio::int(2))?;
    if k.den == 1 {
        Some((k.num.rem_euclid(4)) as i64)
    } else {
        None
    }
}

fn exact_cos_sin(k: i64) -> (i128, i128) {
    match k.rem_euclid(4) {
        0 => (1, 0),
        1 => (0, 1),
        2 => (-1, 0),
        _ => (0, -1),
    }
}

/// A rational point (c, s) of the unit circle, c² + s² = 1 exactly, within about
/// 2·10⁻¹⁶ of (cos θ, sin θ) for θ = r + p·π: θ less its nearest multiple k·π/2 is
/// φ ∈ [−π/4, π/4]; t = tan(φ/2) is replaced by its first continued-fraction
/// convergent u/v within 2⁻⁵⁵ (v < 2⁶²); then (c, s) = ((v² − u²), 2uv)/(v² + u²),
/// turned by the k quarter turns exactly. `None` if an intermediate overflows.
pub fn unit_circle_point(r: Ratio, p: Ratio) -> Option<(Ratio, Ratio)> {
    use std::f64::consts::PI;
    // k from the exact p (θ/(π/2) = 2p + 2r/π); φ = r + (p − k/2)·π, with the
    // multiple of π exact until the last product.
    let k = (2.0 * p.to_f64() + 2.0 * r.to_f64() / PI).round();
    let rest = p.checked_add(Ratio::new(-(k as i128), 2)?)?;
    // π = PI + PI_LO: one rounding in the fused r + rest·PI, then the rest of π.
    const PI_LO: f64 = 1.224_646_799_147_353_2e-16;
    let phi = rest.to_f64().mul_add(PI, r.to_f64()) + rest.to_f64() * PI_LO;
    let (u, v) = convergent((phi / 2.0).tan(), 2f64.powi(-55))?;
    let (u2, v2) = (u.checked_mul(u)?, v.checked_mul(v)?);
    let d = u2.checked_add(v2)?;
    let c = Ratio::new(v2 - u2, d)?;
    let s = Ratio::new(u.checked_mul(2 * v)?, d)?;
    let neg = |x: Ratio| x.checked_neg();
    Some(match (k as i64).rem_euclid(4) {
        0 => (c, s),
        1 => (neg(s)?, c),
        2 => (neg(c)?, neg(s)?),
        _ => (s, neg(c)?),
    })
}

/// The first convergent u/v of x's continued fraction with |x − u/v| ≤ tol (or the
/// last one before v exceeds 2⁶²; a tiny x needs v ≈ 1/x, and 0 is within tol of any
/// |x| < 2⁻⁶²), for |x| ≤ 1.
fn convergent(x: f64, tol: f64) -> Option<(i128, i128)> {
    let r = Ratio::from_f64(x)?;
    let (mut num, mut den) = (r.num, r.den);
    // h/k: the convergents' numerators and denominators, two at a time.
    let (mut h0, mut h1, mut k0, mut k1) = (0i128, 1i128, 1i128, 0i128);
    loop {
        let a = num.div_euclid(den);
        let (h2, k2) = (a.checked_mul(h1)? + h0, a.checked_mul(k1)? + k0);
        if k2 > 1 << 62 {
            return Some((h1, k1));
        }
        (h0, h1, k0, k1) = (h1, h2, k1, k2);
        let rem = num - a * den;
        let err = match (r.num.checked_mul(k1), r.den.checked_mul(h1)) {
            (Some(x), Some(y)) => (x - y).abs() as f64 / (r.den as f64 * k1 as f64),
            // Only for a tiny x (v ≈ 1/x), where the quotient is accurate enough.
            _ => (x - h1 as f64 / k1 as f64).abs(),
        };
        if rem == 0 || err <= tol {
            return Some((h1, k1));
        }
        (num, den) = (den, rem);
    }
}

struct Builder {
    tail: Vec<TailVar>,
    pairs: Vec<(usize, usize)>,
}

impl Builder {
    fn tail_index(&mut self, v: TailVar) -> usize {
        if let Some(i) = self.tail.iter().position(|t| *t == v) {
            return i;
        }
        self.tail.push(v);
        self.tail.len() - 1
    }
    /// Registers the angle's (sin, cos) pair unless it is a constant.
    fn angle(&mut self, e: &Expr) {
        if constant_trig(e).is_none() {
            let s = self.tail_index(TailVar::Sin(e.clone()));
            let c = self.tail_index(TailVar::Cos(e.clone()));
            if !self.pairs.contains(&(s, c)) {
                self.pairs.push((s, c));
            }
        }
    }
    fn value(&mut self, e: &Expr) {
        let mut names = Vec::new();
        e.for_each_param(&mut |p| names.push(p.to_string()));
        for p in names {
            self.tail_index(TailVar::Param(p));
        }
        if contains_pi(e) {
            self.tail_index(TailVar::Pi);
        }
    }
}

fn contains_pi(e: &Expr) -> bool {
    match e {
        Expr::Pi => true,
        Expr::Num(_) | Expr::Param(_) | Expr::JointVar => false,
        Expr::Neg(x) | Expr::Pow(x, _) => contains_pi(x),
        Expr::Add(x, y) | Expr::Sub(x, y) | Expr::Mul(x, y) | Expr::Div(x, y) => {
            contains_pi(x) || contains_pi(y)
        }
    }
}

/// Joint `i`'s constant offset o in radians, where it is absorbed into the joint angle:
/// a revolute DH joint whose θ_i = q_i + o has o without a parameter and not a
/// multiple of π/2. The dynamics in θ_i are those of the arm without the offset (θ̇_i =
/// q̇_i), so the derivation uses s_i = sin θ_i, c_i = cos θ_i, and sin o, cos o never
/// multiply the polynomials: expanded, cos(q + o) = c cos o − s sin o would carry
/// rational cos o, sin o with denominators near 2⁵⁵ into every product of the kinetic
/// energy. Multiples of π/2 stay exact (they only swap and negate s_i, c_i).
pub fn absorbed_offset(spec: &RobotSpec, i: usize) -> Option<f64> {
    let j = &spec.joints[i];
    if spec.convention == Convention::General
        || j.kind != JointKind::Revolute
        || quarter_turns(&j.theta).is_some()
    {
        return None;
    }
    let (r, p) = j.theta.as_rational_plus_pi()?;
    Some(p.to_f64().mul_add(std::f64::consts::PI, r.to_f64()))
}

/// Builds stage 1 from the spec.
pub fn setup(spec: &RobotSpec) -> Result<Setup, DeriveError> {
    let kinds: Vec<JointKind> = spec.joints.iter().map(|j| j.kind).collect();
    let b = register_tail(spec);
    let names: Vec<String> = b.tail.iter().map(tail_var_name).collect();
    let layout = Layout::new(&kinds, &names, &b.pairs, "s1");
    let tail = b.tail;
    let general = spec.convention == Convention::General;
    let joints = spec
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            if general {
                let previous = i.checked_sub(1).map(|k| spec.joints[k].axis);
                lower_general(&layout, &tail, i, j, previous)
            } else {
                lower_joint(&layout, &tail, i, j, absorbed_offset(spec, i).is_some())
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let gravity = base_gravity(&layout, &tail, spec)?;
    let convention = if general {
        Convention::Modified
    } else {
        spec.convention
    };
    Ok(Setup {
        layout,
        tail,
        joints,
        gravity,
        convention,
        derivatives: spec.derivatives,
    })
}

/// The tail variables, in order: the parameters in the spec's order, then what the
/// joints, gravity and the base need besides (π, and the (sin, cos) pair of every
/// angle that is not a multiple of π/2).
fn register_tail(spec: &RobotSpec) -> Builder {
    let mut b = Builder {
        tail: Vec::new(),
        pairs: Vec::new(),
    };
    // Parameters first, in the spec's order, so the tail reads naturally.
    for p in spec.parameters() {
        b.tail_index(TailVar::Param(p));
    }
    for j in &spec.joints {
        match j.kind {
            JointKind::Revolute => {
                b.angle(&j.theta);
                b.value(&j.d);
            }
            JointKind::Prismatic => {
                b.angle(&j.theta);
                b.value(&j.d);
            }
        }
        b.angle(&j.alpha);
        b.value(&j.a);
        for t in &j.origin {
            match t {
                Elementary::RotX(e) | Elementary::RotY(e) | Elementary::RotZ(e) => b.angle(e),
                Elementary::Trans(v) => v.iter().for_each(|e| b.value(e)),
            }
        }
        b.value(&j.mass);
        j.com
            .iter()
            .chain(j.inertia.iter())
            .chain(j.viscous.iter())
            .chain(j.coulomb.iter())
            .chain(j.rotor.iter())
            .for_each(|e| b.value(e));
    }
    spec.gravity.iter().for_each(|e| b.value(e));
    for t in &spec.base {
        match t {
            Elementary::RotX(e) | Elementary::RotY(e) | Elementary::RotZ(e) => b.angle(e),
            Elementary::Trans(_) => {}
        }
    }
    b
}

/// The ring's display name of a tail variable: the parameter, `sin(…)`, `cos(…)`, `pi`.
fn tail_var_name(t: &TailVar) -> String {
    match t {
        TailVar::Param(p) => p.clone(),
        TailVar::Sin(e) => format!("sin({e})"),
        TailVar::Cos(e) => format!("cos({e})"),
        TailVar::Pi => "pi".into(),
    }
}

/// Joint `i`'s slots as polynomials: θ_i = q_i + offset (revolute; the offset left out
/// where it is `absorbed`, see [`absorbed_offset`]) or d_i + q_i (prismatic), α_i, a_i,
/// and its inertial and friction values.
fn lower_joint(
    layout: &Layout,
    tail: &[TailVar],
    i: usize,
    j: &super::spec::JointSpec,
    absorbed: bool,
) -> Result<JointPolys, DeriveError> {
    let lower = |e: &Expr| lower(layout, tail, e);
    // The same (cos, sin) the base rotation uses.
    let trig = |e: &Expr| trig_of(layout, tail, e);
    let (cos_theta, sin_theta, d) = match j.kind {
        JointKind::Revolute if absorbed => (
            layout.var(layout.cos_index(i)),
            layout.var(layout.sin_index(i)),
            lower(&j.d)?,
        ),
        JointKind::Revolute => {
            // θ = q + offset: cos θ = c·cos o − s·sin o, sin θ = s·cos o + c·sin o.
            let (co, so) = trig(&j.theta);
            let (c, s) = (
                layout.var(layout.cos_index(i)),
                layout.var(layout.sin_index(i)),
            );
            (
                &(&c * &co) - &(&s * &so),
                &(&s * &co) + &(&c * &so),
                lower(&j.d)?,
            )
        }
        JointKind::Prismatic => {
            let (c, s) = trig(&j.theta);
            (c, s, &layout.var(layout.position_index(i)) + &lower(&j.d)?)
        }
    };
    let (cos_alpha, sin_alpha) = trig(&j.alpha);
    let (com, inertia) = inertial(layout, tail, j)?;
    let opt = |e: &Option<Expr>| e.as_ref().map(&lower).transpose();
    Ok(JointPolys {
        kind: j.kind,
        cos_theta,
        sin_theta,
        d,
        a: lower(&j.a)?,
        cos_alpha,
        sin_alpha,
        mass: lower(&j.mass)?,
        com,
        inertia,
        viscous: opt(&j.viscous)?,
        coulomb: opt(&j.coulomb)?,
        rotor: opt(&j.rotor)?,
        placement: None,
    })
}

/// A general joint `i` (see [`placement`](super::placement)): θ_i = q_i or d_i = q_i,
/// its placement A_{i−1}ᵀ O_i A_i in the previous engine frame (`previous` is joint
/// i − 1's axis), and its link's centre of mass and inertia turned into its engine
/// frame.
fn lower_general(
    layout: &Layout,
    tail: &[TailVar],
    i: usize,
    j: &super::spec::JointSpec,
    previous: Option<[f64; 3]>,
) -> Result<JointPolys, DeriveError> {
    // Its DH slots are zero (θ_i = q_i or d_i = q_i, α = a = 0), so the DH lowering
    // gives its joint motion, mass and friction; the placement and the turned inertial
    // data are what a general joint adds.
    let mut lowered = lower_joint(layout, tail, i, j, false)?;
    let align = placement::alignment(j.axis);
    let mut chain = previous
        .map(|u| placement::inverse(&placement::alignment(u)))
        .unwrap_or_default();
    chain.extend(j.origin.iter().cloned());
    chain.extend(align.iter().cloned());
    let (rot, trans) = transform(layout, tail, &chain)?;
    let (a, _) = transform(layout, tail, &align)?;
    let (com, inertia) = placement::turn_inertial(layout, &a, &lowered.com, &lowered.inertia);
    lowered.com = com;
    lowered.inertia = inertia;
    lowered.placement = Some(Placement { rot, trans });
    Ok(lowered)
}

/// A link's centre of mass and inertia `[xx, yy, zz, xy, xz, yz]` as polynomials.
fn inertial(
    layout: &Layout,
    tail: &[TailVar],
    j: &super::spec::JointSpec,
) -> Result<(V3, [Poly; 6]), DeriveError> {
    let lower = |e: &Expr| lower(layout, tail, e);
    let com = [lower(&j.com[0])?, lower(&j.com[1])?, lower(&j.com[2])?];
    let inertia = [
        lower(&j.inertia[0])?,
        lower(&j.inertia[1])?,
        lower(&j.inertia[2])?,
        lower(&j.inertia[3])?,
        lower(&j.inertia[4])?,
        lower(&j.inertia[5])?,
    ];
    Ok((com, inertia))
}

/// A product of elementary transforms, left to right, as its rotation and translation.
fn transform(
    layout: &Layout,
    tail: &[TailVar],
    ts: &[Elementary],
) -> Result<(M3, V3), DeriveError> {
    let mut r = placement::identity(layout);
    let mut p: V3 = [layout.zero(), layout.zero(), layout.zero()];
    for t in ts {
        let (axis, e) = match t {
            Elementary::RotX(e) => (0, e),
            Elementary::RotY(e) => (1, e),
            Elementary::RotZ(e) => (2, e),
            Elementary::Trans(v) => {
                let v = [
                    lower(layout, tail, &v[0])?,
                    lower(layout, tail, &v[1])?,
                    lower(layout, tail, &v[2])?,
                ];
                let step = placement::mat_vec(layout, &r, &v);
                p = std::array::from_fn(|k| layout.reduce(&(&p[k] + &step[k])));
                continue;
            }
        };
        let (c, s) = trig_of(layout, tail, e);
        r = placement::mat_mul(layout, &r, &elementary_rotation(layout, axis, c, s));
    }
    Ok((r, p))
}

/// g₀ in frame {0}: R_baseᵀ g₀(world), through the base's rotations.
fn base_gravity(layout: &Layout, tail: &[TailVar], spec: &RobotSpec) -> Result<V3, DeriveError> {
    let world = [
        lower(layout, tail, &spec.gravity[0])?,
        lower(layout, tail, &spec.gravity[1])?,
        lower(layout, tail, &spec.gravity[2])?,
    ];
    // R_base: the base's rotations (its translations do not turn gravity).
    let rotations: Vec<Elementary> = spec
        .base
        .iter()
        .filter(|t| !matches!(t, Elementary::Trans(_)))
        .cloned()
        .collect();
    let (r, _) = transform(layout, tail, &rotations)?;
    // g in frame {0} = R_baseᵀ g(world).
    let col = |k: usize| {
        layout.reduce(
            &(&(&(&r[0][k] * &world[0]) + &(&r[1][k] * &world[1])) + &(&r[2][k] * &world[2])),
        )
    };
    Ok([col(0), col(1), col(2)])
}

/// Rot_x, Rot_y or Rot_z (axis 0, 1, 2) of the angle with cosine `c` and sine `s`.
fn elementary_rotation(layout: &Layout, axis: usize, c: Poly, s: Poly) -> [[Poly; 3]; 3] {
    let one = layout.one();
    let zero = layout.zero();
    let ns = &zero - &s;
    match axis {
        0 => [
            [one.clone(), zero.clone(), zero.clone()],
            [zero.clone(), c.clone(), ns],
            [zero.clone(), s, c],
        ],
        1 => [
            [c.clone(), zero.clone(), s],
            [zero.clone(), one.clone(), zero.clone()],
            [ns, zero.clone(), c],
        ],
        _ => [
            [c.clone(), ns, zero.clone()],
            [s, c, zero.clone()],
            [zero.clone(), zero.clone(), one.clone()],
        ],
    }
}

/// (cos, sin) of an angle without a parameter: exact for multiples of π/2, else a
/// rational point of the unit circle; `None` for an angle with a parameter.
fn constant_trig(e: &Expr) -> Option<(Ratio, Ratio)> {
    if let Some(k) = quarter_turns(e) {
        let (c, s) = exact_cos_sin(k);
        return Some((Ratio::int(c), Ratio::int(s)));
    }
    let (r, p) = e.as_rational_plus_pi()?;
    unit_circle_point(r, p)
}

/// (cos, sin) of an angle: numbers for a constant one ([`constant_trig`]), else tail
/// variables.
fn trig_of(layout: &Layout, tail: &[TailVar], e: &Expr) -> (Poly, Poly) {
    match constant_trig(e) {
        Some((c, s)) => (layout.rational(c.num, c.den), layout.rational(s.num, s.den)),
        None => {
            let c = tail
                .iter()
                .position(|t| *t == TailVar::Cos(e.clone()))
                .expect("registered");
            let s = tail
                .iter()
                .position(|t| *t == TailVar::Sin(e.clone()))
                .expect("registered");
            (layout.var(layout.tail + c), layout.var(layout.tail + s))
        }
    }
}

/// A value slot as a polynomial in the tail variables.
fn lower(layout: &Layout, tail: &[TailVar], e: &Expr) -> Result<Poly, DeriveError> {
    Ok(match e {
        Expr::Num(r) => layout.rational(r.num, r.den),
        Expr::Pi => layout.var(
            layout.tail
                + tail
                    .iter()
                    .position(|t| *t == TailVar::Pi)
                    .expect("registered"),
        ),
        Expr::Param(p) => {
            let i = tail
                .iter()
                .position(|t| *t == TailVar::Param(p.clone()))
                .expect("registered");
            layout.var(layout.tail + i)
        }
        Expr::JointVar => {
            return Err(DeriveError::Invalid(
                "the joint variable may only appear in its own slot".into(),
            ))
        }
        Expr::Neg(x) => layout.zero() - lower(layout, tail, x)?,
        Expr::Add(x, y) => &lower(layout, tail, x)? + &lower(layout, tail, y)?,
        Expr::Sub(x, y) => &lower(layout, tail, x)? - &lower(layout, tail, y)?,
        Expr::Mul(x, y) => &lower(layout, tail, x)? * &lower(layout, tail, y)?,
        Expr::Div(x, y) => match y.as_rational_plus_pi() {
            Some((r, p)) if p.is_zero() && !r.is_zero() => {
                &lower(layout, tail, x)? * &layout.rational(r.den, r.num)
            }
            _ => {
                return Err(DeriveError::Invalid(format!(
                    "cannot divide by `{y}`: divide only by nonzero numbers"
                )))
            }
        },
        Expr::Pow(x, k) => lower(layout, tail, x)?.pow(*k as usize),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// (c, s) lies on the unit circle exactly and within 3·10⁻¹⁶ of (cos θ, sin θ),
    /// for angles given as numbers, as degrees (multiples of π) and around every
    /// quarter turn.
    #[test]
    fn unit_circle_points_are_exact_and_close() {
        // Angles whose f64 value is exact (r = k/32, up to 12.5 rad) or small (p·π up
        // to 45°), so that libm's cos and sin are a reference to half an ulp.
        let mut cases: Vec<(Ratio, Ratio)> = Vec::new();
        for k in -400..=400 {
            cases.push((Ratio::new(k, 32).unwrap(), Ratio::ZERO));
        }
        for k in -180..=180 {
            cases.push((Ratio::ZERO, Ratio::new(k, 720).unwrap()));
        }
        cases.push((Ratio::new(1, 1_000_000_000).unwrap(), Ratio::ZERO));
        // Tiny angles and near misses of a quarter turn (a URDF file's `1.57079632679`):
        // the convergent needs v ≈ 1/t there, beyond 2³⁶.
        for (num, den) in [
            (1, 1_000_000_000_000i128),
            (-49, 10_000_000_000_000),
            (1, 1_000_000_000_000_000),
            (157_079_632_679, 100_000_000_000),
            (-314_159_265_359, 100_000_000_000),
        ] {
            cases.push((Ratio::new(num, den).unwrap(), Ratio::ZERO));
        }
        for (r, p) in cases {
            let theta = r.to_f64() + p.to_f64() * std::f64::consts::PI;
            let (c, s) = unit_circle_point(r, p).expect("fits");
            // c² + s² − 1 = 0, i.e. cₙ² s_d² + sₙ² c_d² − c_d² s_d² = 0: too long for
            // i128, so checked modulo three primes near 2⁶¹.
            for m in [
                2_305_843_009_213_693_951i128,
                2_305_843_009_213_693_921,
                2_305_843_009_213_693_907,
            ] {
                let sq = |x: i128| (x.rem_euclid(m) * x.rem_euclid(m)) % m;
                let (cn, cd, sn, sd) = (sq(c.num), sq(c.den), sq(s.num), sq(s.den));
                let lhs = (cn * sd % m + sn * cd % m) % m;
                assert_eq!(lhs, cd * sd % m, "{r:?} + {p:?}π: not on the circle");
            }
            let err = (c.to_f64() - theta.cos())
                .abs()
                .max((s.to_f64() - theta.sin()).abs());
            assert!(err <= 3e-16, "θ = {theta}: {err:e}");
        }
        // A quarter turn more turns the point exactly: (c, s) → (−s, c).
        for k in [-7, 1, 25, 90] {
            let p = Ratio::new(k, 180).unwrap();
            let (c, s) = unit_circle_point(Ratio::ZERO, p).unwrap();
            let turned = p.checked_add(Ratio::new(1, 2).unwrap()).unwrap();
            let (c2, s2) = unit_circle_point(Ratio::ZERO, turned).unwrap();
            assert_eq!((c2, s2), (s.checked_neg().unwrap(), c), "{k} degrees");
        }
        // A quarter turn itself is exact (constant_trig takes quarter_turns first).
        let q = Expr::Mul(
            Box::new(Expr::Num(Ratio::new(1, 2).unwrap())),
            Box::new(Expr::Pi),
        );
        assert_eq!(constant_trig(&q), Some((Ratio::ZERO, Ratio::ONE)));
        assert_eq!(constant_trig(&Expr::Param("t".into())), None);
    }
}
