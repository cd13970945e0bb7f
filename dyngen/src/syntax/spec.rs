//! The robot description as plain data: what the `dynamics!` parser produces and the
//! derivation consumes. No spans, no syntax: [`super::ast`] keeps those for errors.

use crate::model::{Convention, JointKind, JointLimits};

/// An exact rational number `num/den` (den > 0, in lowest terms).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Ratio {
    /// Numerator.
    pub num: i128,
    /// Denominator, always positive.
    pub den: i128,
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    // Most coefficients are small: 64-bit division is several times faster.
    if let (Ok(mut x), Ok(mut y)) = (u64::try_from(a), u64::try_from(b)) {
        while y != 0 {
            (x, y) = (y, x % y);
        }
        return x as i128;
    }
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Ratio {
    /// Zero.
    pub const ZERO: Ratio = Ratio { num: 0, den: 1 };
    /// One.
    pub const ONE: Ratio = Ratio { num: 1, den: 1 };

    /// `num/den` in lowest terms; `None` when `den` is zero or either is `i128::MIN`
    /// (whose magnitude has no `i128`).
    pub fn new(num: i128, den: i128) -> Option<Ratio> {
        if den == 0 || num == i128::MIN || den == i128::MIN {
            return None;
        }
        if den == 1 {
            return Some(Ratio { num, den });
        }
        let g = gcd(num, den).max(1);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = n.checked_neg()?;
            d = d.checked_neg()?;
        }
        Some(Ratio { num: n, den: d })
    }

    /// An integer.
    pub fn int(n: i128) -> Ratio {
        Ratio { num: n, den: 1 }
    }

    /// Parses a decimal literal exactly: `"0.412"` → 103/250, `"1e-3"` → 1/1000;
    /// `None` when it is not a decimal or does not fit (numerator and denominator are
    /// `i128`).
    pub fn parse_decimal(text: &str) -> Option<Ratio> {
        let text = text.replace('_', "");
        let (mantissa, exp) = match text.find(['e', 'E']) {
            Some(i) => (&text[..i], text[i + 1..].parse::<i64>().ok()?),
            None => (&text[..], 0),
        };
        let (int_part, frac_part) = match mantissa.find('.') {
            Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
            None => (mantissa, ""),
        };
        if int_part.is_empty() && frac_part.is_empty() {
            return None;
        }
        if !int_part
            .chars()
            .chain(frac_part.chars())
            .all(|c| c.is_ascii_digit())
        {
            return None;
        }
        // Trailing zeros of the fraction and leading zeros change nothing.
        let frac_part = frac_part.trim_end_matches('0');
        let digits = format!("{int_part}{frac_part}");
        let digits = digits.trim_start_matches('0');
        if digits.is_empty() {
            return Some(Ratio::ZERO);
        }
        let mut num: i128 = digits.parse().ok()?;
        let mut den: i128 = 1;
        let scale = exp.checked_sub(i64::try_from(frac_part.len()).ok()?)?;
        // 10^39 exceeds i128: a larger scale cannot fit (num ≥ 1 here).
        if scale.unsigned_abs() > 38 {
            return None;
        }
        for _ in 0..scale.unsigned_abs() {
            if scale > 0 {
                num = num.checked_mul(10)?;
            } else {
                den = den.checked_mul(10)?;
            }
        }
        Ratio::new(num, den)
    }

    /// `self^n`, `None` on overflow.
    pub fn checked_pow(self, mut n: u32) -> Option<Ratio> {
        let (mut base, mut out) = (self, Ratio::ONE);
        while n > 0 {
            if n & 1 == 1 {
                out = out.checked_mul(base)?;
            }
            n >>= 1;
            if n > 0 {
                base = base.checked_mul(base)?;
            }
        }
        Some(out)
    }

    /// Sum, `None` on overflow.
    pub fn checked_add(self, o: Ratio) -> Option<Ratio> {
        if self.den == 1 && o.den == 1 {
            return Ratio::new(self.num.checked_add(o.num)?, 1);
        }
        let n = self
            .num
            .checked_mul(o.den)?
            .checked_add(o.num.checked_mul(self.den)?)?;
        Ratio::new(n, self.den.checked_mul(o.den)?)
    }
    /// Product, `None` on overflow.
    pub fn checked_mul(self, o: Ratio) -> Option<Ratio> {
        Ratio::new(self.num.checked_mul(o.num)?, self.den.checked_mul(o.den)?)
    }
    /// Negation.
    pub fn checked_neg(self) -> Option<Ratio> {
        Some(Ratio {
            num: self.num.checked_neg()?,
            den: self.den,
        })
    }
    /// Quotient, `None` on overflow or division by zero.
    pub fn checked_div(self, o: Ratio) -> Option<Ratio> {
        Ratio::new(self.num.checked_mul(o.den)?, self.den.checked_mul(o.num)?)
    }
    /// Whether this is zero.
    pub fn is_zero(self) -> bool {
        self.num == 0
    }
    /// The nearest `f64`.
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// The exact value of a finite `f64`, m·2^e as `num/den` with a power-of-two
    /// denominator; `None` for NaN, ±∞, or when it does not fit `i128` (|x| ≥ 2^74
    /// or a denominator over 2^126).
    pub fn from_f64(x: f64) -> Option<Ratio> {
        if !x.is_finite() {
            return None;
        }
        if x == 0.0 {
            return Some(Ratio::ZERO);
        }
        let bits = x.to_bits();
        let biased = ((bits >> 52) & 0x7ff) as i32;
        let fraction = bits & ((1u64 << 52) - 1);
        let (mut m, mut e) = if biased == 0 {
            (fraction, -1074)
        } else {
            (fraction | (1u64 << 52), biased - 1075)
        };
        let zeros = m.trailing_zeros() as i32;
        m >>= zeros;
        e += zeros;
        let m = i128::from(m);
        let (num, den) = if e >= 0 {
            (
                m.checked_mul(1i128.checked_shl(e as u32).filter(|_| e < 74)?)?,
                1,
            )
        } else if -e <= 126 {
            (m, 1i128 << -e)
        } else {
            return None;
        };
        Some(Ratio {
            num: if x < 0.0 { -num } else { num },
            den,
        })
    }

    /// `x` as a ratio: exactly where [`Ratio::from_f64`] can, else (|x| below about
    /// 2⁻⁷³) rounded to a multiple of 2⁻¹²⁶; `None` for NaN, ±∞ and |x| ≥ 2⁷⁴.
    pub fn near_f64(x: f64) -> Option<Ratio> {
        if let Some(r) = Ratio::from_f64(x) {
            return Some(r);
        }
        if !x.is_finite() || x.abs() >= 2f64.powi(74) {
            return None;
        }
        // Scaling by a power of two is exact; the product is below 2⁵³.
        Ratio::new((x * 2f64.powi(126)).round() as i128, 1 << 126)
    }
}

impl std::fmt::Display for Ratio {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// A value slot: an exact number, π, a named parameter, the joint variable, or a small
/// expression of these. Angles in degrees are turned into multiples of π by the parser.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// An exact rational constant.
    Num(Ratio),
    /// π.
    Pi,
    /// A named symbolic parameter (a field of the generated parameter struct).
    Param(String),
    /// The joint variable q_i of the row this value sits in.
    JointVar,
    /// −x.
    Neg(Box<Expr>),
    /// x + y.
    Add(Box<Expr>, Box<Expr>),
    /// x − y.
    Sub(Box<Expr>, Box<Expr>),
    /// x · y.
    Mul(Box<Expr>, Box<Expr>),
    /// x / y (y must be a nonzero constant for the symbolic path).
    Div(Box<Expr>, Box<Expr>),
    /// x^n with a non-negative integer n.
    Pow(Box<Expr>, u32),
}

impl Expr {
    /// The constant zero.
    pub fn zero() -> Expr {
        Expr::Num(Ratio::ZERO)
    }

    /// Calls `f` on every parameter name, in order of appearance.
    pub fn for_each_param<'a>(&'a self, f: &mut impl FnMut(&'a str)) {
        match self {
            Expr::Param(p) => f(p),
            Expr::Num(_) | Expr::Pi | Expr::JointVar => {}
            Expr::Neg(x) | Expr::Pow(x, _) => x.for_each_param(f),
            Expr::Add(x, y) | Expr::Sub(x, y) | Expr::Mul(x, y) | Expr::Div(x, y) => {
                x.for_each_param(f);
                y.for_each_param(f);
            }
        }
    }

    /// Whether the joint variable occurs.
    pub fn has_joint_var(&self) -> bool {
        match self {
            Expr::JointVar => true,
            Expr::Num(_) | Expr::Pi | Expr::Param(_) => false,
            Expr::Neg(x) | Expr::Pow(x, _) => x.has_joint_var(),
            Expr::Add(x, y) | Expr::Sub(x, y) | Expr::Mul(x, y) | Expr::Div(x, y) => {
                x.has_joint_var() || y.has_joint_var()
            }
        }
    }

    /// Writes `q + offset` as `offset` when the joint variable enters with coefficient
    /// one and nowhere else (q, q + c, c + q, q − c); `None` otherwise.
    pub fn joint_offset(&self) -> Option<Expr> {
        match self {
            Expr::JointVar => Some(Expr::zero()),
            Expr::Add(x, y) if **x == Expr::JointVar && !y.has_joint_var() => Some((**y).clone()),
            Expr::Add(x, y) if **y == Expr::JointVar && !x.has_joint_var() => Some((**x).clone()),
            Expr::Sub(x, y) if **x == Expr::JointVar && !y.has_joint_var() => {
                Some(Expr::Neg(y.clone()))
            }
            Expr::Add(x, y) if x.has_joint_var() && !y.has_joint_var() => {
                Some(Expr::Add(Box::new(x.joint_offset()?), y.clone()))
            }
            Expr::Sub(x, y) if x.has_joint_var() && !y.has_joint_var() => {
                Some(Expr::Sub(Box::new(x.joint_offset()?), y.clone()))
            }
            _ => None,
        }
    }

    /// The value as `r + p·π` with rationals r, p when it has no parameter (and no
    /// joint variable); `None` otherwise, or when π enters nonlinearly.
    pub fn as_rational_plus_pi(&self) -> Option<(Ratio, Ratio)> {
        match self {
            Expr::Num(r) => Some((*r, Ratio::ZERO)),
            Expr::Pi => Some((Ratio::ZERO, Ratio::ONE)),
            Expr::Param(_) | Expr::JointVar => None,
            Expr::Neg(x) => {
                let (a, b) = x.as_rational_plus_pi()?;
                Some((a.checked_neg()?, b.checked_neg()?))
            }
            Expr::Add(x, y) | Expr::Sub(x, y) => {
                let (a, b) = x.as_rational_plus_pi()?;
                let (c, d) = y.as_rational_plus_pi()?;
                if matches!(self, Expr::Add(..)) {
                    Some((a.checked_add(c)?, b.checked_add(d)?))
                } else {
                    Some((
                        a.checked_add(c.checked_neg()?)?,
                        b.checked_add(d.checked_neg()?)?,
                    ))
                }
            }
            Expr::Mul(x, y) => {
                let (a, b) = x.as_rational_plus_pi()?;
                let (c, d) = y.as_rational_plus_pi()?;
                if !b.is_zero() && !d.is_zero() {
                    return None;
                }
                Some((
                    a.checked_mul(c)?,
                    a.checked_mul(d)?.checked_add(b.checked_mul(c)?)?,
                ))
            }
            Expr::Div(x, y) => {
                let (a, b) = x.as_rational_plus_pi()?;
                let (c, d) = y.as_rational_plus_pi()?;
                if !d.is_zero() || c.is_zero() {
                    return None;
                }
                Some((a.checked_div(c)?, b.checked_div(c)?))
            }
            Expr::Pow(x, n) => {
                let (a, b) = x.as_rational_plus_pi()?;
                if !b.is_zero() && *n > 1 {
                    return None;
                }
                if *n == 0 {
                    return Some((Ratio::ONE, Ratio::ZERO));
                }
                if *n == 1 {
                    return Some((a, b));
                }
                Some((a.checked_pow(*n)?, Ratio::ZERO))
            }
        }
    }

    /// Evaluates with `param` giving each parameter's value (π as `f64::consts::PI`).
    pub fn eval(&self, param: &dyn Fn(&str) -> f64, q: f64) -> f64 {
        match self {
            Expr::Num(r) => r.to_f64(),
            Expr::Pi => std::f64::consts::PI,
            Expr::Param(p) => param(p),
            Expr::JointVar => q,
            Expr::Neg(x) => -x.eval(param, q),
            Expr::Add(x, y) => x.eval(param, q) + y.eval(param, q),
            Expr::Sub(x, y) => x.eval(param, q) - y.eval(param, q),
            Expr::Mul(x, y) => x.eval(param, q) * y.eval(param, q),
            Expr::Div(x, y) => x.eval(param, q) / y.eval(param, q),
            Expr::Pow(x, n) => x.eval(param, q).powi(*n as i32),
        }
    }
}

impl std::fmt::Display for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        /// How tightly `e` binds: an operand binding less tightly than its place needs
        /// is parenthesised.
        fn precedence(e: &Expr) -> u8 {
            match e {
                Expr::Add(..) | Expr::Sub(..) => 1,
                Expr::Neg(_) => 2,
                Expr::Mul(..) | Expr::Div(..) => 3,
                Expr::Pow(..) => 4,
                Expr::Num(r) if r.den != 1 || r.num < 0 => 3,
                _ => 5,
            }
        }
        /// Writes `e`, in parentheses if it binds less tightly than `min`.
        fn wrap(e: &Expr, min: u8, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            if precedence(e) < min {
                write!(f, "({e})")
            } else {
                write!(f, "{e}")
            }
        }
        match self {
            Expr::Num(r) => write!(f, "{r}"),
            Expr::Pi => write!(f, "pi"),
            Expr::Param(p) => write!(f, "{p}"),
            Expr::JointVar => write!(f, "q"),
            Expr::Neg(x) => {
                write!(f, "-")?;
                wrap(x, 3, f)
            }
            Expr::Add(x, y) => {
                wrap(x, 1, f)?;
                write!(f, " + ")?;
                wrap(y, 2, f)
            }
            Expr::Sub(x, y) => {
                wrap(x, 1, f)?;
                write!(f, " - ")?;
                wrap(y, 2, f)
            }
            Expr::Mul(x, y) => {
                wrap(x, 3, f)?;
                write!(f, "*")?;
                wrap(y, 4, f)
            }
            Expr::Div(x, y) => {
                wrap(x, 3, f)?;
                write!(f, "/")?;
                wrap(y, 4, f)
            }
            Expr::Pow(x, n) => {
                wrap(x, 5, f)?;
                write!(f, "^{n}")
            }
        }
    }
}

/// One joint and the link it moves. In the slot of the joint variable (θ for a
/// revolute joint, d for a prismatic one) the value is the constant offset on q_i.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSpec {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// θ_i (revolute: offset on q_i).
    pub theta: Expr,
    /// d_i (prismatic: offset on q_i).
    pub d: Expr,
    /// a_i.
    pub a: Expr,
    /// α_i.
    pub alpha: Expr,
    /// m_i.
    pub mass: Expr,
    /// r_ci in frame i.
    pub com: [Expr; 3],
    /// I_ci in frame i: `[xx, yy, zz, xy, xz, yz]`.
    pub inertia: [Expr; 6],
    /// Viscous friction F_v (τ_f = F_v q̇), when modelled.
    pub viscous: Option<Expr>,
    /// Coulomb friction F_c (τ_f = F_c sign q̇), when modelled.
    pub coulomb: Option<Expr>,
    /// Reflected rotor inertia G² J_m added to M_ii, when modelled.
    pub rotor: Option<Expr>,
    /// [`Convention::General`] only: the joint frame at q = 0 in the previous link's
    /// frame, a product of elementary transforms, left to right (empty for DH rows).
    pub origin: Vec<Elementary>,
    /// [`Convention::General`] only: the unit joint axis u in the link frame, about or
    /// along which the joint moves (z for DH rows).
    pub axis: [f64; 3],
    /// Position, velocity and effort limits (unlimited unless the description gives
    /// them).
    pub limits: JointLimits,
}

/// An elementary rigid transform, for the base and the tool.
#[derive(Clone, Debug, PartialEq)]
pub enum Elementary {
    /// Rotation about x by an angle.
    RotX(Expr),
    /// Rotation about y.
    RotY(Expr),
    /// Rotation about z.
    RotZ(Expr),
    /// Translation.
    Trans([Expr; 3]),
}

/// A whole robot as the derivation sees it.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// The Rust name of the generated model (used in messages and docs).
    pub name: String,
    /// Joints base to tip.
    pub joints: Vec<JointSpec>,
    /// g₀ in the world frame.
    pub gravity: [Expr; 3],
    /// Standard or modified DH.
    pub convention: Convention,
    /// Pose of frame {0} in the world: a product of elementary transforms, left to right.
    pub base: Vec<Elementary>,
    /// Tool (flange to tool point) transform.
    pub tool: Vec<Elementary>,
    /// Default values of parameters (a URDF file's inertial data); the parameter struct
    /// implements `Default` with them when every parameter has one.
    pub defaults: Vec<(String, f64)>,
    /// Whether the derivative functions (∂τ/∂q, ∂τ/∂q̇, ∂q̈/∂(q, q̇, τ), ∂g/∂q) are
    /// derived and emitted (`derivatives: true`; off by default, since they add build
    /// time).
    pub derivatives: bool,
}

impl RobotSpec {
    /// Every parameter name in order of first appearance: joints (DH, then inertial
    /// data) base to tip, then gravity.
    pub fn parameters(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        let mut push = |p: &str| {
            if !out.iter().any(|o| o == p) {
                out.push(p.to_string());
            }
        };
        for j in &self.joints {
            for e in [&j.theta, &j.d, &j.a, &j.alpha, &j.mass]
                .into_iter()
                .chain(j.com.iter())
                .chain(j.inertia.iter())
                .chain(j.viscous.iter())
                .chain(j.coulomb.iter())
                .chain(j.rotor.iter())
            {
                e.for_each_param(&mut push);
            }
            elementary_params(&j.origin, &mut push);
        }
        for e in &self.gravity {
            e.for_each_param(&mut push);
        }
        elementary_params(&self.base, &mut push);
        elementary_params(&self.tool, &mut push);
        out
    }
}

/// Every parameter name in a list of elementary transforms, in order.
fn elementary_params<'a>(ts: &'a [Elementary], push: &mut impl FnMut(&'a str)) {
    for t in ts {
        match t {
            Elementary::RotX(e) | Elementary::RotY(e) | Elementary::RotZ(e) => {
                e.for_each_param(push)
            }
            Elementary::Trans(v) => v.iter().for_each(|e| e.for_each_param(push)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_convert_exactly() {
        assert_eq!(Ratio::from_f64(0.5), Ratio::new(1, 2));
        assert_eq!(Ratio::from_f64(-3.0), Some(Ratio::int(-3)));
        assert_eq!(Ratio::from_f64(0.0), Some(Ratio::ZERO));
        for x in [0.1, -0.29552020666133955, 1.0e-30, 6.02e21, 1.5e-300] {
            match Ratio::from_f64(x) {
                Some(r) => assert_eq!(r.to_f64(), x, "{x}"),
                None => assert!(x.abs() < 1e-20 || x.abs() > 1e22, "{x}"),
            }
        }
        assert_eq!(Ratio::from_f64(f64::NAN), None);
        assert_eq!(Ratio::from_f64(1e300), None);
        let tiny = Ratio::near_f64(-1.0e-30).expect("rounded");
        assert!((tiny.to_f64() / -1.0e-30 - 1.0).abs() < 1e-7, "{tiny:?}");
        assert_eq!(Ratio::near_f64(1e-300), Some(Ratio::ZERO));
        assert_eq!(Ratio::near_f64(0.1), Ratio::from_f64(0.1));
        assert_eq!(Ratio::near_f64(1e300), None);
    }

    #[test]
    fn decimals_are_exact() {
        assert_eq!(Ratio::parse_decimal("0.412"), Ratio::new(103, 250));
        assert_eq!(Ratio::parse_decimal("1e-3"), Ratio::new(1, 1000));
        assert_eq!(Ratio::parse_decimal("2.5E2"), Ratio::new(250, 1));
        assert_eq!(Ratio::parse_decimal("0.67183"), Ratio::new(67183, 100000));
        assert_eq!(Ratio::parse_decimal("abc"), None);
        assert_eq!(
            Ratio::parse_decimal("1.50000000000000000000000000000000000000000000"),
            Ratio::new(3, 2)
        );
        assert_eq!(Ratio::parse_decimal("0e999999999"), Some(Ratio::ZERO));
        assert_eq!(Ratio::parse_decimal("1e-9223372036854775808"), None);
        assert_eq!(Ratio::parse_decimal("1e39"), None);
        assert_eq!(
            Ratio::parse_decimal("1e38"),
            Some(Ratio::int(10i128.pow(38)))
        );
    }

    #[test]
    fn extremes_do_not_overflow() {
        assert_eq!(Ratio::new(i128::MIN, 1), None);
        assert_eq!(Ratio::new(1, i128::MIN), None);
        let big = Ratio::int(-(1i128 << 63));
        assert_eq!(big.checked_mul(Ratio::int(1i128 << 64)), None);
        assert_eq!(
            Ratio::int(2).checked_pow(126),
            Some(Ratio::int(1i128 << 126))
        );
        assert_eq!(Ratio::int(2).checked_pow(127), None);
        assert_eq!(Ratio::int(-1).checked_pow(u32::MAX), Some(Ratio::int(-1)));
    }

    #[test]
    fn offsets() {
        let q = Box::new(Expr::JointVar);
        let c = Box::new(Expr::Num(Ratio::int(2)));
        assert_eq!(
            Expr::Sub(q.clone(), c.clone()).joint_offset(),
            Some(Expr::Neg(c.clone()))
        );
        assert_eq!(Expr::Mul(q.clone(), c.clone()).joint_offset(), None);
        assert_eq!(
            Expr::Add(c.clone(), q).joint_offset(),
            Some(Expr::Num(Ratio::int(2)))
        );
    }
}
