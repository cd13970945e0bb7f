//! Forward-mode dual numbers x + Σ_i ε_i x'_i (ε_i ε_j = 0) with `D` derivative
//! directions, implementing `nalgebra::RealField`, so the generated (generic) dynamics
//! functions compute exact first derivatives along with their values.
//!
//! Written for the tests; every elementary function applies the chain rule
//! f(x + ε x') = f(x) + ε f'(x) x'. Comparisons (`==`, `<`, …) look at the value only,
//! as usual for dual numbers.

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use nalgebra::{ComplexField, Field, RealField, SimdValue};
use num_traits::{FromPrimitive, Num, One, Signed, Zero};
use simba::scalar::SubsetOf;
use std::cmp::Ordering;
use std::fmt;
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

/// A value with `D` directional derivatives.
#[derive(Clone, Copy, Debug)]
pub struct Dual<const D: usize> {
    /// The value.
    pub re: f64,
    /// The derivatives along the `D` seeded directions.
    pub eps: [f64; D],
}

impl<const D: usize> Dual<D> {
    /// A constant (all derivatives zero).
    pub const fn constant(re: f64) -> Self {
        Dual { re, eps: [0.0; D] }
    }

    /// A value with the given derivatives.
    pub const fn new(re: f64, eps: [f64; D]) -> Self {
        Dual { re, eps }
    }

    /// The variable number `i`: derivative 1 along direction `i`.
    pub fn variable(re: f64, i: usize) -> Self {
        let mut eps = [0.0; D];
        eps[i] = 1.0;
        Dual { re, eps }
    }

    /// f(self) given f(re) and f'(re).
    fn chain(self, f: f64, df: f64) -> Self {
        Dual {
            re: f,
            eps: self.eps.map(|e| e * df),
        }
    }

    /// The linear combination a·x' + b·y' of two derivative vectors.
    fn combine(a: f64, x: &[f64; D], b: f64, y: &[f64; D]) -> [f64; D] {
        std::array::from_fn(|i| a * x[i] + b * y[i])
    }
}

impl<const D: usize> PartialEq for Dual<D> {
    fn eq(&self, other: &Self) -> bool {
        self.re == other.re
    }
}

impl<const D: usize> PartialOrd for Dual<D> {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        self.re.partial_cmp(&other.re)
    }
}

impl<const D: usize> fmt::Display for Dual<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} + ε{:?}", self.re, self.eps)
    }
}

impl<const D: usize> Neg for Dual<D> {
    type Output = Self;
    fn neg(self) -> Self {
        Dual {
            re: -self.re,
            eps: self.eps.map(|e| -e),
        }
    }
}

impl<const D: usize> Add for Dual<D> {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Dual {
            re: self.re + o.re,
            eps: Self::combine(1.0, &self.eps, 1.0, &o.eps),
        }
    }
}

impl<const D: usize> Sub for Dual<D> {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Dual {
            re: self.re - o.re,
            eps: Self::combine(1.0, &self.eps, -1.0, &o.eps),
        }
    }
}

impl<const D: usize> Mul for Dual<D> {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Dual {
            re: self.re * o.re,
            eps: Self::combine(o.re, &self.eps, self.re, &o.eps),
        }
    }
}

impl<const D: usize> Div for Dual<D> {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.re;
        let re = self.re * inv;
        Dual {
            re,
            eps: Self::combine(inv, &self.eps, -re * inv, &o.eps),
        }
    }
}

impl<const D: usize> Rem for Dual<D> {
    type Output = Self;
    /// x mod y = x − trunc(x/y)·y.
    fn rem(self, o: Self) -> Self {
        let k = (self.re / o.re).trunc();
        Dual {
            re: self.re % o.re,
            eps: Self::combine(1.0, &self.eps, -k, &o.eps),
        }
    }
}

macro_rules! assign_ops {
    ($($tr:ident $f:ident $op:tt),*) => {$(
        impl<const D: usize> $tr for Dual<D> {
            fn $f(&mut self, o: Self) {
                *self = *self $op o;
            }
        }
    )*};
}
assign_ops!(AddAssign add_assign +, SubAssign sub_assign -, MulAssign mul_assign *, DivAssign div_assign /, RemAssign rem_assign %);

impl<const D: usize> Zero for Dual<D> {
    fn zero() -> Self {
        Self::constant(0.0)
    }
    fn is_zero(&self) -> bool {
        self.re == 0.0
    }
}

impl<const D: usize> One for Dual<D> {
    fn one() -> Self {
        Self::constant(1.0)
    }
}

impl<const D: usize> Num for Dual<D> {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, Self::FromStrRadixErr> {
        f64::from_str_radix(s, radix).map(Self::constant)
    }
}

impl<const D: usize> Signed for Dual<D> {
    fn abs(&self) -> Self {
        ComplexField::abs(*self)
    }
    fn abs_sub(&self, other: &Self) -> Self {
        if self.re <= other.re {
            Self::zero()
        } else {
            *self - *other
        }
    }
    fn signum(&self) -> Self {
        ComplexField::signum(*self)
    }
    fn is_positive(&self) -> bool {
        self.re > 0.0
    }
    fn is_negative(&self) -> bool {
        self.re < 0.0
    }
}

impl<const D: usize> FromPrimitive for Dual<D> {
    fn from_i64(n: i64) -> Option<Self> {
        Some(Self::constant(n as f64))
    }
    fn from_u64(n: u64) -> Option<Self> {
        Some(Self::constant(n as f64))
    }
    fn from_f64(n: f64) -> Option<Self> {
        Some(Self::constant(n))
    }
}

impl<const D: usize> AbsDiffEq for Dual<D> {
    type Epsilon = Self;
    fn default_epsilon() -> Self {
        Self::constant(f64::EPSILON)
    }
    fn abs_diff_eq(&self, other: &Self, epsilon: Self) -> bool {
        self.re.abs_diff_eq(&other.re, epsilon.re)
    }
}

impl<const D: usize> RelativeEq for Dual<D> {
    fn default_max_relative() -> Self {
        Self::constant(f64::EPSILON)
    }
    fn relative_eq(&self, other: &Self, epsilon: Self, max_relative: Self) -> bool {
        self.re.relative_eq(&other.re, epsilon.re, max_relative.re)
    }
}

impl<const D: usize> UlpsEq for Dual<D> {
    fn default_max_ulps() -> u32 {
        4
    }
    fn ulps_eq(&self, other: &Self, epsilon: Self, max_ulps: u32) -> bool {
        self.re.ulps_eq(&other.re, epsilon.re, max_ulps)
    }
}

impl<const D: usize> SimdValue for Dual<D> {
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

impl<const D: usize> Field for Dual<D> {}

impl<const D: usize> SubsetOf<Dual<D>> for Dual<D> {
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

/// f64 ⊂ Dual (the constants); back only when every derivative is zero.
impl<const D: usize> SubsetOf<Dual<D>> for f64 {
    fn to_superset(&self) -> Dual<D> {
        Dual::constant(*self)
    }
    fn from_superset_unchecked(element: &Dual<D>) -> f64 {
        element.re
    }
    fn is_in_subset(element: &Dual<D>) -> bool {
        element.eps.iter().all(|e| *e == 0.0)
    }
}

impl<const D: usize> SubsetOf<Dual<D>> for f32 {
    fn to_superset(&self) -> Dual<D> {
        Dual::constant(*self as f64)
    }
    fn from_superset_unchecked(element: &Dual<D>) -> f32 {
        element.re as f32
    }
    fn is_in_subset(element: &Dual<D>) -> bool {
        element.eps.iter().all(|e| *e == 0.0)
    }
}

impl<const D: usize> ComplexField for Dual<D> {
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
        self * self
    }
    fn argument(self) -> Self {
        if self.re >= 0.0 {
            Self::zero()
        } else {
            Self::constant(std::f64::consts::PI)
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
        Self::constant(if self.re == 0.0 {
            0.0
        } else {
            self.re.signum()
        })
    }
    fn floor(self) -> Self {
        self.chain(self.re.floor(), 0.0)
    }
    fn ceil(self) -> Self {
        self.chain(self.re.ceil(), 0.0)
    }
    fn round(self) -> Self {
        self.chain(self.re.round(), 0.0)
    }
    fn trunc(self) -> Self {
        self.chain(self.re.trunc(), 0.0)
    }
    fn fract(self) -> Self {
        self.chain(self.re.fract(), 1.0)
    }
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    fn abs(self) -> Self {
        let s = if self.re < 0.0 { -1.0 } else { 1.0 };
        self.chain(self.re.abs(), s)
    }
    fn hypot(self, other: Self) -> Self {
        (self * self + other * other).sqrt()
    }
    fn recip(self) -> Self {
        Self::one() / self
    }
    fn conjugate(self) -> Self {
        self
    }
    // The value part through `dyngen::trig::sin_cos`, the f64 sin/cos the generated
    // code uses, so value parts equal the f64 results bit for bit.
    fn sin(self) -> Self {
        let (s, c) = dyngen::trig::sin_cos(self.re);
        self.chain(s, c)
    }
    fn cos(self) -> Self {
        let (s, c) = dyngen::trig::sin_cos(self.re);
        self.chain(c, -s)
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = dyngen::trig::sin_cos(self.re);
        (self.chain(s, c), self.chain(c, -s))
    }
    fn tan(self) -> Self {
        let t = self.re.tan();
        self.chain(t, 1.0 + t * t)
    }
    fn asin(self) -> Self {
        self.chain(self.re.asin(), 1.0 / (1.0 - self.re * self.re).sqrt())
    }
    fn acos(self) -> Self {
        self.chain(self.re.acos(), -1.0 / (1.0 - self.re * self.re).sqrt())
    }
    fn atan(self) -> Self {
        self.chain(self.re.atan(), 1.0 / (1.0 + self.re * self.re))
    }
    fn sinh(self) -> Self {
        self.chain(self.re.sinh(), self.re.cosh())
    }
    fn cosh(self) -> Self {
        self.chain(self.re.cosh(), self.re.sinh())
    }
    fn tanh(self) -> Self {
        let t = self.re.tanh();
        self.chain(t, 1.0 - t * t)
    }
    fn asinh(self) -> Self {
        self.chain(self.re.asinh(), 1.0 / (self.re * self.re + 1.0).sqrt())
    }
    fn acosh(self) -> Self {
        self.chain(self.re.acosh(), 1.0 / (self.re * self.re - 1.0).sqrt())
    }
    fn atanh(self) -> Self {
        self.chain(self.re.atanh(), 1.0 / (1.0 - self.re * self.re))
    }
    fn log(self, base: Self) -> Self {
        self.ln() / base.ln()
    }
    fn log2(self) -> Self {
        self.chain(self.re.log2(), 1.0 / (self.re * std::f64::consts::LN_2))
    }
    fn log10(self) -> Self {
        self.chain(self.re.log10(), 1.0 / (self.re * std::f64::consts::LN_10))
    }
    fn ln(self) -> Self {
        self.chain(self.re.ln(), 1.0 / self.re)
    }
    fn ln_1p(self) -> Self {
        self.chain(self.re.ln_1p(), 1.0 / (1.0 + self.re))
    }
    fn sqrt(self) -> Self {
        let r = self.re.sqrt();
        self.chain(r, 0.5 / r)
    }
    fn exp(self) -> Self {
        let e = self.re.exp();
        self.chain(e, e)
    }
    fn exp2(self) -> Self {
        let e = self.re.exp2();
        self.chain(e, e * std::f64::consts::LN_2)
    }
    fn exp_m1(self) -> Self {
        self.chain(self.re.exp_m1(), self.re.exp())
    }
    fn powi(self, n: i32) -> Self {
        if n == 0 {
            return Self::one();
        }
        self.chain(self.re.powi(n), n as f64 * self.re.powi(n - 1))
    }
    /// x^n = exp(n ln x) for a dual exponent: d = n x^(n−1) dx + x^n ln x dn.
    fn powf(self, n: Self) -> Self {
        let v = self.re.powf(n.re);
        let dx = if n.re == 0.0 {
            0.0
        } else {
            n.re * self.re.powf(n.re - 1.0)
        };
        let dn = if n.eps.iter().all(|e| *e == 0.0) {
            0.0
        } else {
            v * self.re.ln()
        };
        Dual {
            re: v,
            eps: Self::combine(dx, &self.eps, dn, &n.eps),
        }
    }
    fn powc(self, n: Self) -> Self {
        self.powf(n)
    }
    fn cbrt(self) -> Self {
        let r = self.re.cbrt();
        self.chain(r, 1.0 / (3.0 * r * r))
    }
    fn is_finite(&self) -> bool {
        self.re.is_finite() && self.eps.iter().all(|e| e.is_finite())
    }
    fn try_sqrt(self) -> Option<Self> {
        (self.re >= 0.0).then(|| self.sqrt())
    }
}

impl<const D: usize> RealField for Dual<D> {
    fn is_sign_positive(&self) -> bool {
        self.re.is_sign_positive()
    }
    fn is_sign_negative(&self) -> bool {
        self.re.is_sign_negative()
    }
    fn copysign(self, sign: Self) -> Self {
        if self.re.is_sign_negative() == sign.re.is_sign_negative() {
            self
        } else {
            -self
        }
    }
    fn max(self, other: Self) -> Self {
        if other.re > self.re {
            other
        } else {
            self
        }
    }
    fn min(self, other: Self) -> Self {
        if other.re < self.re {
            other
        } else {
            self
        }
    }
    fn clamp(self, min: Self, max: Self) -> Self {
        RealField::min(RealField::max(self, min), max)
    }
    /// atan2(y, x): d = (x dy − y dx) / (x² + y²).
    fn atan2(self, other: Self) -> Self {
        let (y, x) = (self.re, other.re);
        let r2 = x * x + y * y;
        Dual {
            re: y.atan2(x),
            eps: Self::combine(x / r2, &self.eps, -y / r2, &other.eps),
        }
    }
    fn min_value() -> Option<Self> {
        Some(Self::constant(f64::MIN))
    }
    fn max_value() -> Option<Self> {
        Some(Self::constant(f64::MAX))
    }
    fn pi() -> Self {
        Self::constant(std::f64::consts::PI)
    }
    fn two_pi() -> Self {
        Self::constant(std::f64::consts::TAU)
    }
    fn frac_pi_2() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_2)
    }
    fn frac_pi_3() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_3)
    }
    fn frac_pi_4() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_4)
    }
    fn frac_pi_6() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_6)
    }
    fn frac_pi_8() -> Self {
        Self::constant(std::f64::consts::FRAC_PI_8)
    }
    fn frac_1_pi() -> Self {
        Self::constant(std::f64::consts::FRAC_1_PI)
    }
    fn frac_2_pi() -> Self {
        Self::constant(std::f64::consts::FRAC_2_PI)
    }
    fn frac_2_sqrt_pi() -> Self {
        Self::constant(std::f64::consts::FRAC_2_SQRT_PI)
    }
    fn e() -> Self {
        Self::constant(std::f64::consts::E)
    }
    fn log2_e() -> Self {
        Self::constant(std::f64::consts::LOG2_E)
    }
    fn log10_e() -> Self {
        Self::constant(std::f64::consts::LOG10_E)
    }
    fn ln_2() -> Self {
        Self::constant(std::f64::consts::LN_2)
    }
    fn ln_10() -> Self {
        Self::constant(std::f64::consts::LN_10)
    }
}
