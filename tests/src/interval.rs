//! A small interval type [lo, hi] implementing `nalgebra::RealField`, so the generated
//! dynamics can be evaluated over a box of joint values and return an enclosure of
//! every value M(q), g(q), τ(q, …) takes in it.
//!
//! Written for the tests: every operation rounds outward (results widened by a few
//! ulps, which covers the error of the f64 operations and of std's sin/cos), which
//! makes it an enclosure for what the tests do, but it is not a verified interval
//! library. Comparisons look at the midpoints: `<` and `==` on intervals have no single
//! right meaning, and the generated dynamics never branch on them (only friction's
//! sign(q̇) and the LDLᵀ pivot test do).

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use nalgebra::{ComplexField, Field, RealField, SimdValue};
use num_traits::{FromPrimitive, Num, One, Signed, Zero};
use simba::scalar::SubsetOf;
use std::cmp::Ordering;
use std::f64::consts::{FRAC_PI_2, PI, TAU};
use std::fmt;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

/// The closed interval [lo, hi].
#[derive(Clone, Copy, Debug)]
pub struct Interval {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

/// x rounded down by a few ulps (relative 4·2⁻⁵³, plus the smallest normal).
fn down(x: f64) -> f64 {
    x - (x.abs() * 4.0 * f64::EPSILON + f64::MIN_POSITIVE)
}

/// x rounded up by a few ulps.
fn up(x: f64) -> f64 {
    x + (x.abs() * 4.0 * f64::EPSILON + f64::MIN_POSITIVE)
}

impl Interval {
    /// [lo, hi] (as given; `lo ≤ hi` expected).
    pub const fn new(lo: f64, hi: f64) -> Self {
        Interval { lo, hi }
    }

    /// The degenerate interval [x, x].
    pub const fn point(x: f64) -> Self {
        Interval { lo: x, hi: x }
    }

    /// [lo, hi] widened outward.
    fn out(lo: f64, hi: f64) -> Self {
        Interval {
            lo: down(lo),
            hi: up(hi),
        }
    }

    /// Does the interval contain x?
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// hi − lo.
    pub fn width(&self) -> f64 {
        self.hi - self.lo
    }

    /// (lo + hi) / 2.
    pub fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }

    /// Image under an increasing function.
    fn increasing(self, f: impl Fn(f64) -> f64) -> Self {
        Self::out(f(self.lo), f(self.hi))
    }

    /// Image under a decreasing function.
    fn decreasing(self, f: impl Fn(f64) -> f64) -> Self {
        Self::out(f(self.hi), f(self.lo))
    }

    /// Does [lo, hi] contain a point c + k·period for an integer k?
    fn hits(self, c: f64, period: f64) -> bool {
        let k = ((self.lo - c) / period).ceil();
        c + k * period <= self.hi
    }

    /// Image under sin or cos (`f`), whose maxima are at `top` + 2kπ and minima at
    /// `bottom` + 2kπ; widened by 2⁻⁵¹ absolute (more than the error of f for values in
    /// [−1, 1]).
    fn periodic(self, f: fn(f64) -> f64, top: f64, bottom: f64) -> Self {
        if self.width().is_nan() || self.width() >= TAU {
            return Self::new(-1.0, 1.0);
        }
        let (a, b) = (f(self.lo), f(self.hi));
        let slack = 2.0 * f64::EPSILON;
        let hi = if self.hits(top, TAU) {
            1.0
        } else {
            (a.max(b) + slack).min(1.0)
        };
        let lo = if self.hits(bottom, TAU) {
            -1.0
        } else {
            (a.min(b) - slack).max(-1.0)
        };
        Self::new(lo, hi)
    }

    fn everything() -> Self {
        Interval::new(f64::NEG_INFINITY, f64::INFINITY)
    }
}

impl PartialEq for Interval {
    fn eq(&self, other: &Self) -> bool {
        self.mid() == other.mid()
    }
}

impl PartialOrd for Interval {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        self.mid().partial_cmp(&other.mid())
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}, {}]", self.lo, self.hi)
    }
}

impl Neg for Interval {
    type Output = Self;
    fn neg(self) -> Self {
        Interval::new(-self.hi, -self.lo)
    }
}

impl Add for Interval {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::out(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Interval {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::out(self.lo - o.hi, self.hi - o.lo)
    }
}

impl Mul for Interval {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        let p = [
            self.lo * o.lo,
            self.lo * o.hi,
            self.hi * o.lo,
            self.hi * o.hi,
        ];
        let lo = p.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = p.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Self::out(lo, hi)
    }
}

impl Div for Interval {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        if o.lo <= 0.0 && o.hi >= 0.0 {
            return Self::everything();
        }
        self * Self::out(1.0 / o.hi, 1.0 / o.lo)
    }
}

impl Rem for Interval {
    type Output = Self;
    /// x mod y = x − trunc(x/y)·y.
    fn rem(self, o: Self) -> Self {
        self - (self / o).trunc() * o
    }
}

macro_rules! assign_ops {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl $tr for Interval {
            fn $f(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    )*};
}
assign_ops!(AddAssign add_assign +, SubAssign sub_assign -, MulAssign mul_assign *, DivAssign div_assign /, RemAssign rem_assign %);

impl Zero for Interval {
    fn zero() -> Self {
        Self::point(0.0)
    }
    fn is_zero(&self) -> bool {
        self.lo == 0.0 && self.hi == 0.0
    }
}

impl One for Interval {
    fn one() -> Self {
        Self::point(1.0)
    }
}

impl Num for Interval {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Self::point)
    }
}

impl Signed for Interval {
    fn abs(&self) -> Self {
        ComplexField::abs(*self)
    }
    fn abs_sub(&self, other: &Self) -> Self {
        RealField::max(*self - *other, Self::zero())
    }
    fn signum(&self) -> Self {
        ComplexField::signum(*self)
    }
    fn is_positive(&self) -> bool {
        self.lo > 0.0
    }
    fn is_negative(&self) -> bool {
        self.hi < 0.0
    }
}

impl FromPrimitive for Interval {
    fn from_i64(n: i64) -> Option<Self> {
        Some(Self::point(n as f64))
    }
    fn from_u64(n: u64) -> Option<Self> {
        Some(Self::point(n as f64))
    }
    fn from_f64(n: f64) -> Option<Self> {
        Some(Self::point(n))
    }
}

impl AbsDiffEq for Interval {
    type Epsilon = Self;
    fn default_epsilon() -> Self {
        Self::point(f64::EPSILON)
    }
    fn abs_diff_eq(&self, other: &Self, epsilon: Self) -> bool {
        self.lo.abs_diff_eq(&other.lo, epsilon.hi) && self.hi.abs_diff_eq(&other.hi, epsilon.hi)
    }
}

impl RelativeEq for Interval {
    fn default_max_relative() -> Self {
        Self::point(f64::EPSILON)
    }
    fn relative_eq(&self, other: &Self, epsilon: Self, max_relative: Self) -> bool {
        self.lo.relative_eq(&other.lo, epsilon.hi, max_relative.hi)
            && self.hi.relative_eq(&other.hi, epsilon.hi, max_relative.hi)
    }
}

impl UlpsEq for Interval {
    fn default_max_ulps() -> u32 {
        4
    }
    fn ulps_eq(&self, other: &Self, epsilon: Self, max_ulps: u32) -> bool {
        self.lo.ulps_eq(&other.lo, epsilon.hi, max_ulps)
            && self.hi.ulps_eq(&other.hi, epsilon.hi, max_ulps)
    }
}

impl SimdValue for Interval {
    const LANES: usize = 1;
    type Element = Self;
    type SimdBool = bool;
    fn splat(val: Self) -> Self {
        val
    }
    fn extract(&self, _: usize) -> Self {
        *self
    }
    unsafe fn extract_unchecked(&self, _: usize) -> Self {
        *self
    }
    fn replace(&mut self, _: usize, val: Self) {
        *self = val;
    }
    unsafe fn replace_unchecked(&mut self, _: usize, val: Self) {
        *self = val;
    }
    fn select(self, cond: bool, other: Self) -> Self {
        if cond {
            self
        } else {
            other
        }
    }
}

impl Field for Interval {}

impl SubsetOf<Interval> for Interval {
    fn to_superset(&self) -> Self {
        *self
    }
    fn from_superset_unchecked(element: &Self) -> Self {
        *element
    }
    fn is_in_subset(_: &Self) -> bool {
        true
    }
}

/// f64 ⊂ Interval (the points); back only from a point.
impl SubsetOf<Interval> for f64 {
    fn to_superset(&self) -> Interval {
        Interval::point(*self)
    }
    fn from_superset_unchecked(element: &Interval) -> f64 {
        element.mid()
    }
    fn is_in_subset(element: &Interval) -> bool {
        element.lo == element.hi
    }
}

impl SubsetOf<Interval> for f32 {
    fn to_superset(&self) -> Interval {
        Interval::point(*self as f64)
    }
    fn from_superset_unchecked(element: &Interval) -> f32 {
        element.mid() as f32
    }
    fn is_in_subset(element: &Interval) -> bool {
        element.lo == element.hi
    }
}

impl ComplexField for Interval {
    type RealField = Self;

    fn from_real(re: Self) -> Self {
        re
    }
    fn real(self) -> Self {
        self
    }
    fn imaginary(self) -> Self {
        Self::zero()
    }
    fn modulus(self) -> Self {
        ComplexField::abs(self)
    }
    fn modulus_squared(self) -> Self {
        let a = ComplexField::abs(self);
        Self::out(a.lo * a.lo, a.hi * a.hi)
    }
    fn argument(self) -> Self {
        if self.lo >= 0.0 {
            Self::zero()
        } else if self.hi < 0.0 {
            Self::point(PI)
        } else {
            Self::new(0.0, PI)
        }
    }
    fn norm1(self) -> Self {
        ComplexField::abs(self)
    }
    fn scale(self, factor: Self) -> Self {
        self * factor
    }
    fn unscale(self, factor: Self) -> Self {
        self / factor
    }
    fn signum(self) -> Self {
        Self::new(self.lo.signum(), self.hi.signum())
    }
    fn floor(self) -> Self {
        Self::new(self.lo.floor(), self.hi.floor())
    }
    fn ceil(self) -> Self {
        Self::new(self.lo.ceil(), self.hi.ceil())
    }
    fn round(self) -> Self {
        Self::new(self.lo.round(), self.hi.round())
    }
    fn trunc(self) -> Self {
        Self::new(self.lo.trunc(), self.hi.trunc())
    }
    fn fract(self) -> Self {
        self - self.trunc()
    }
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    fn abs(self) -> Self {
        if self.lo >= 0.0 {
            self
        } else if self.hi <= 0.0 {
            -self
        } else {
            Self::new(0.0, self.hi.max(-self.lo))
        }
    }
    fn hypot(self, other: Self) -> Self {
        (self.modulus_squared() + other.modulus_squared()).sqrt()
    }
    fn recip(self) -> Self {
        Self::one() / self
    }
    fn conjugate(self) -> Self {
        self
    }
    /// sin over [lo, hi]: the endpoint values, and ±1 where π/2 + 2kπ or −π/2 + 2kπ
    /// lies inside.
    fn sin(self) -> Self {
        self.periodic(f64::sin, FRAC_PI_2, -FRAC_PI_2)
    }
    /// cos over [lo, hi]: the endpoint values, and ±1 where 2kπ or π + 2kπ lies inside.
    fn cos(self) -> Self {
        self.periodic(f64::cos, 0.0, PI)
    }
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    fn tan(self) -> Self {
        if self.width().is_nan() || self.width() >= PI || self.hits(FRAC_PI_2, PI) {
            return Self::everything();
        }
        self.increasing(f64::tan)
    }
    fn asin(self) -> Self {
        self.increasing(f64::asin)
    }
    fn acos(self) -> Self {
        self.decreasing(f64::acos)
    }
    fn atan(self) -> Self {
        self.increasing(f64::atan)
    }
    fn sinh(self) -> Self {
        self.increasing(f64::sinh)
    }
    fn cosh(self) -> Self {
        let a = ComplexField::abs(self);
        a.increasing(f64::cosh)
    }
    fn tanh(self) -> Self {
        self.increasing(f64::tanh)
    }
    fn asinh(self) -> Self {
        self.increasing(f64::asinh)
    }
    fn acosh(self) -> Self {
        self.increasing(f64::acosh)
    }
    fn atanh(self) -> Self {
        self.increasing(f64::atanh)
    }
    fn log(self, base: Self) -> Self {
        self.ln() / base.ln()
    }
    fn log2(self) -> Self {
        self.increasing(f64::log2)
    }
    fn log10(self) -> Self {
        self.increasing(f64::log10)
    }
    fn ln(self) -> Self {
        self.increasing(f64::ln)
    }
    fn ln_1p(self) -> Self {
        self.increasing(f64::ln_1p)
    }
    fn sqrt(self) -> Self {
        let s = Self::out(self.lo.max(0.0).sqrt(), self.hi.sqrt());
        Self::new(s.lo.max(0.0), s.hi)
    }
    fn exp(self) -> Self {
        self.increasing(f64::exp)
    }
    fn exp2(self) -> Self {
        self.increasing(f64::exp2)
    }
    fn exp_m1(self) -> Self {
        self.increasing(f64::exp_m1)
    }
    fn powi(self, n: i32) -> Self {
        if n == 0 {
            return Self::one();
        }
        if n < 0 {
            return self.powi(-n).recip();
        }
        let mut r = self;
        for _ in 1..n {
            r *= self;
        }
        if n % 2 == 0 {
            let a = ComplexField::abs(self);
            // Even powers are ≥ 0 and monotone in |x|.
            let p = a.increasing(|x| x.powi(n));
            return Self::new(p.lo.max(0.0).max(r.lo), p.hi.min(r.hi));
        }
        r
    }
    fn powf(self, n: Self) -> Self {
        (self.ln() * n).exp()
    }
    fn powc(self, n: Self) -> Self {
        self.powf(n)
    }
    fn cbrt(self) -> Self {
        self.increasing(f64::cbrt)
    }
    fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }
    fn try_sqrt(self) -> Option<Self> {
        (self.lo >= 0.0).then(|| self.sqrt())
    }
}

impl RealField for Interval {
    fn is_sign_positive(&self) -> bool {
        self.lo.is_sign_positive()
    }
    fn is_sign_negative(&self) -> bool {
        self.hi.is_sign_negative()
    }
    fn copysign(self, sign: Self) -> Self {
        let a = ComplexField::abs(self);
        if sign.mid().is_sign_negative() {
            -a
        } else {
            a
        }
    }
    fn max(self, other: Self) -> Self {
        Self::new(self.lo.max(other.lo), self.hi.max(other.hi))
    }
    fn min(self, other: Self) -> Self {
        Self::new(self.lo.min(other.lo), self.hi.min(other.hi))
    }
    fn clamp(self, min: Self, max: Self) -> Self {
        RealField::min(RealField::max(self, min), max)
    }
    /// The enclosure of atan2 over the box is only easy away from the branch cut; for
    /// anything else the whole range (−π, π].
    fn atan2(self, other: Self) -> Self {
        if other.lo > 0.0 {
            (self / other).atan()
        } else {
            Self::new(-PI, PI)
        }
    }
    fn min_value() -> Option<Self> {
        Some(Self::point(f64::MIN))
    }
    fn max_value() -> Option<Self> {
        Some(Self::point(f64::MAX))
    }
    fn pi() -> Self {
        Self::out(PI, PI)
    }
    fn two_pi() -> Self {
        Self::out(TAU, TAU)
    }
    fn frac_pi_2() -> Self {
        Self::out(FRAC_PI_2, FRAC_PI_2)
    }
    fn frac_pi_3() -> Self {
        Self::out(std::f64::consts::FRAC_PI_3, std::f64::consts::FRAC_PI_3)
    }
    fn frac_pi_4() -> Self {
        Self::out(std::f64::consts::FRAC_PI_4, std::f64::consts::FRAC_PI_4)
    }
    fn frac_pi_6() -> Self {
        Self::out(std::f64::consts::FRAC_PI_6, std::f64::consts::FRAC_PI_6)
    }
    fn frac_pi_8() -> Self {
        Self::out(std::f64::consts::FRAC_PI_8, std::f64::consts::FRAC_PI_8)
    }
    fn frac_1_pi() -> Self {
        Self::out(std::f64::consts::FRAC_1_PI, std::f64::consts::FRAC_1_PI)
    }
    fn frac_2_pi() -> Self {
        Self::out(std::f64::consts::FRAC_2_PI, std::f64::consts::FRAC_2_PI)
    }
    fn frac_2_sqrt_pi() -> Self {
        Self::out(
            std::f64::consts::FRAC_2_SQRT_PI,
            std::f64::consts::FRAC_2_SQRT_PI,
        )
    }
    fn e() -> Self {
        Self::out(std::f64::consts::E, std::f64::consts::E)
    }
    fn log2_e() -> Self {
        Self::out(std::f64::consts::LOG2_E, std::f64::consts::LOG2_E)
    }
    fn log10_e() -> Self {
        Self::out(std::f64::consts::LOG10_E, std::f64::consts::LOG10_E)
    }
    fn ln_2() -> Self {
        Self::out(std::f64::consts::LN_2, std::f64::consts::LN_2)
    }
    fn ln_10() -> Self {
        Self::out(std::f64::consts::LN_10, std::f64::consts::LN_10)
    }
}
