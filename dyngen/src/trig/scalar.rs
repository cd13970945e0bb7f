//! sin and cos of one `f64` angle with one argument reduction (fdlibm's), and the
//! generic [`sin_cos`] that takes it for `f64` and the scalar's own `sin_cos` otherwise.

#![allow(clippy::excessive_precision)]

use core::any::Any;
use nalgebra::RealField;

// fdlibm's constants, written with all the digits it publishes (each rounds to the
// intended double).
pub(super) const INVPIO2: f64 = core::f64::consts::FRAC_2_PI;
pub(super) const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
pub(super) const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
pub(super) const PIO2_2: f64 = 6.077_100_506_303_965_976_60e-11;
pub(super) const PIO2_2T: f64 = 2.022_266_248_795_950_631_54e-21;
pub(super) const PIO2_3: f64 = 2.022_266_248_711_166_455_80e-21;
pub(super) const PIO2_3T: f64 = 8.478_427_660_368_899_569_97e-32;

pub(super) const S1: f64 = -1.666_666_666_666_663_243_48e-1;
pub(super) const S2: f64 = 8.333_333_333_322_489_461_24e-3;
pub(super) const S3: f64 = -1.984_126_982_985_794_931_34e-4;
pub(super) const S4: f64 = 2.755_731_370_707_006_767_89e-6;
pub(super) const S5: f64 = -2.505_076_025_340_686_341_95e-8;
pub(super) const S6: f64 = 1.589_690_995_211_550_102_21e-10;

pub(super) const C1: f64 = 4.166_666_666_666_660_190_37e-2;
pub(super) const C2: f64 = -1.388_888_888_887_410_957_49e-3;
pub(super) const C3: f64 = 2.480_158_728_947_672_941_78e-5;
pub(super) const C4: f64 = -2.755_731_435_139_066_330_35e-7;
pub(super) const C5: f64 = 2.087_572_321_298_174_827_90e-9;
pub(super) const C6: f64 = -1.135_964_755_778_819_482_65e-11;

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
