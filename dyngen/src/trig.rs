//! sin and cos of one angle together, as the generated code calls them.
//!
//! For `f64` the two share one argument reduction: fdlibm's (Sun Microsystems, 1993)
//! Cody–Waite reduction by π/2 in up to three parts, x = nπ/2 + y (y as a head and a
//! tail, |y| ≤ π/4), then its minimax kernels
//!
//! sin y ≈ y + S₁y³ + … + S₆y¹³,   cos y ≈ 1 − y²/2 + C₁y⁴ + … + C₆y¹⁴,
//!
//! and the quadrant n mod 4. fdlibm documents an error below 1 ulp for both kernels;
//! the tests compare with the platform's `sin`/`cos` over ±10⁶ rad. `std`'s
//! `f64::sin_cos` calls `sin` and `cos` separately, reducing the argument twice.
//! Arguments beyond 2²⁰·π/2 (where the three-part reduction runs out of bits), NaN
//! and ±∞ go to the scalar's own `sin_cos`. Other scalar types (f32, dual numbers,
//! intervals) always use their own `sin_cos`.

#![allow(clippy::excessive_precision)]

use core::any::Any;
use nalgebra::RealField;

// fdlibm's constants, written with all the digits it publishes (each rounds to the
// intended double).
const INVPIO2: f64 = core::f64::consts::FRAC_2_PI;
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;

const S1: f64 = -1.666_666_666_666_663_243_48e-1;
const S2: f64 = 8.333_333_333_322_489_461_24e-3;
const S3: f64 = -1.984_126_982_985_794_931_34e-4;
const S4: f64 = 2.755_731_370_707_006_767_89e-6;
const S5: f64 = -2.505_076_025_340_686_341_95e-8;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-2;
const C2: f64 = -1.388_888_888_887_410_957_49e-3;
const C3: f64 = 2.480_158_728_947_672_941_78e-5;
const C4: f64 = -2.755_731_435_139_066_330_35e-7;
const C5: f64 = 2.087_572_321_298_174_827_90e-9;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

fn high_word(x: f64) -> u32 {
    (x.to_bits() >> 32) as u32 & 0x7fff_ffff
}

fn exponent(x: f64) -> i32 {
    ((x.to_bits() >> 52) & 0x7ff) as i32
}

/// sin(x + y) for |x| ≤ π/4, y the tail of the reduced argument.
fn kernel_sin(x: f64, y: f64) -> f64 {
    let z = x * x;
    let v = z * x;
    let r = S2 + z * (S3 + z * (S4 + z * (S5 + z * S6)));
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// cos(x + y) for |x| ≤ π/4.
fn kernel_cos(x: f64, y: f64) -> f64 {
    let z = x * x;
    let r = z * (C1 + z * (C2 + z * (C3 + z * (C4 + z * (C5 + z * C6)))));
    let ix = high_word(x);
    if ix < 0x3fd3_3333 {
        // |x| < 0.3
        return 1.0 - (0.5 * z - (z * r - x * y));
    }
    let qx = if ix > 0x3fe9_0000 {
        0.28125
    } else {
        f64::from_bits(((ix - 0x0020_0000) as u64) << 32)
    };
    let hz = 0.5 * z - qx;
    let a = 1.0 - qx;
    a - (hz - (z * r - x * y))
}

/// (sin x, cos x) for `f64`; `None` when |x| ≥ 2²⁰·π/2 or x is not finite.
pub fn sin_cos_f64(x: f64) -> Option<(f64, f64)> {
    let ix = high_word(x);
    if ix <= 0x3fe9_21fb {
        // |x| ≤ π/4: no reduction.
        return Some((kernel_sin(x, 0.0), kernel_cos(x, 0.0)));
    }
    if ix >= 0x4139_21fb {
        return None;
    }
    let half = if x < 0.0 { -0.5 } else { 0.5 };
    let n = (x * INVPIO2 + half) as i32;
    let f = n as f64;
    // First round: good to 85 bits unless x is close to a multiple of π/2.
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // Second round, 118 bits.
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            // Third round, 151 bits.
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    Some(match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    })
}

/// (sin x, cos x): the shared-reduction path for `f64`, the scalar's own `sin_cos`
/// otherwise. The type test is resolved at compile time.
#[inline]
pub fn sin_cos<T: RealField + Copy + 'static>(x: T) -> (T, T) {
    if let Some(v) = (&x as &dyn Any).downcast_ref::<f64>() {
        if let Some((s, c)) = sin_cos_f64(*v) {
            return (T::from_subset(&s), T::from_subset(&c));
        }
    }
    x.sin_cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> u64 {
        if a == b {
            return 0;
        }
        let key = |x: f64| {
            let b = x.to_bits() as i64;
            if b < 0 {
                i64::MIN - b
            } else {
                b
            }
        };
        (key(a) - key(b)).unsigned_abs()
    }

    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    #[test]
    fn agrees_with_the_platform_to_one_ulp() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        let mut worst = 0;
        for range in [1.0, 4.0, 10.0, 1e3, 1e6] {
            for _ in 0..200_000 {
                let x = (2.0 * rng.next() - 1.0) * range;
                let (s, c) = sin_cos_f64(x).expect("in range");
                worst = worst.max(ulps(s, x.sin())).max(ulps(c, x.cos()));
            }
        }
        assert!(worst <= 1, "worst difference {worst} ulp");
    }

    #[test]
    fn near_multiples_of_half_pi_and_special_values() {
        let mut worst = 0;
        for k in -20_000i32..=20_000 {
            let base = k as f64 * core::f64::consts::FRAC_PI_2;
            let mut x = base;
            for _ in 0..4 {
                let (s, c) = sin_cos_f64(x).expect("in range");
                worst = worst.max(ulps(s, x.sin())).max(ulps(c, x.cos()));
                x = f64::from_bits(x.to_bits() + 1);
            }
        }
        assert!(worst <= 1, "worst difference {worst} ulp");
        let (s, c) = sin_cos_f64(-0.0).unwrap();
        assert!(s == 0.0 && s.is_sign_negative() && c == 1.0);
        assert!(sin_cos_f64(f64::NAN).is_none() && sin_cos_f64(f64::INFINITY).is_none());
        assert!(sin_cos_f64(1e7).is_none());
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(1e7f64);
        assert_eq!((s, c), (1e7f64.sin(), 1e7f64.cos()));
        let (s, c) = sin_cos(0.5f32);
        assert_eq!((s, c), 0.5f32.sin_cos());
    }
}
