//! The tests of sin and cos: against the platform's to 1 ulp, every lane form giving
//! the bits of the scalar path, the fallbacks, and the exactness of the reduction.

use super::*;
use crate::test_kit::SplitMix64 as Rng;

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

#[test]
fn agrees_with_the_platform_to_one_ulp() {
    let mut rng = Rng(1);
    let mut worst = 0;
    for range in [1.0, 4.0, 10.0, 1e3, 1e6] {
        for _ in 0..200_000 {
            let x = (2.0 * rng.unit() - 1.0) * range;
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

#[test]
fn pairs_agree_with_the_platform_to_one_ulp() {
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let mut worst = 0;
    for range in [0.5, 4.0, 10.0, 1e3, 8e5] {
        for _ in 0..100_000 {
            let (a, b) = (
                (2.0 * rng.unit() - 1.0) * range,
                (2.0 * rng.unit() - 1.0) * range,
            );
            let ((sa, sb), (ca, cb)) = sin_cos_pair(a, b);
            for (x, s, c) in [(a, sa, ca), (b, sb, cb)] {
                worst = worst.max(ulps(s, x.sin())).max(ulps(c, x.cos()));
            }
        }
    }
    assert!(worst <= 1, "worst difference {worst} ulp");
    // Near multiples of π/2 (cancellation), on both sides, and the kernel's cases.
    let mut worst = 0;
    for k in (-20_000i32..=20_000).filter(|k| *k != 0) {
        let base = k as f64 * core::f64::consts::FRAC_PI_2;
        let (up, down) = (
            f64::from_bits(base.to_bits() + 1),
            f64::from_bits(base.to_bits() - 1),
        );
        for (a, b) in [
            (base, up),
            (down, base + 0.29),
            (base + 0.31, base - core::f64::consts::FRAC_PI_4 - 1e-6),
        ] {
            let ((sa, sb), (ca, cb)) = sin_cos_pair(a, b);
            for (x, s, c) in [(a, sa, ca), (b, sb, cb)] {
                worst = worst.max(ulps(s, x.sin())).max(ulps(c, x.cos()));
            }
        }
    }
    assert!(worst <= 1, "near kπ/2: worst difference {worst} ulp");
    let ((s0, s1), (c0, c1)) = sin_cos_pair(-0.0, 0.0);
    assert!(s0 == 0.0 && s0.is_sign_negative() && s1.is_sign_positive());
    assert_eq!((c0, c1), (1.0, 1.0));
}

#[test]
fn all_at_once_with_fallbacks() {
    let x = [0.5, -2.0, 3.0, f64::NAN, 1e7, 7.0, -1e-9];
    let (s, c) = sin_cos_all(x);
    for i in 0..x.len() {
        let (ws, wc) = sin_cos(x[i]);
        if x[i].is_nan() {
            assert!(s[i].is_nan() && c[i].is_nan());
        } else {
            assert!(
                ulps(s[i], ws) <= 1 && ulps(c[i], wc) <= 1,
                "{} {} {}",
                x[i],
                s[i],
                ws
            );
        }
    }
    let (s, c) = sin_cos_all([0.5f32, 2.0, 3.0]);
    assert_eq!((s[1], c[1]), 2.0f32.sin_cos());
    assert_eq!((s[2], c[2]), 3.0f32.sin_cos());
}

/// Odd and even lengths (a lone last angle paired with itself); one element out
/// of range or NaN anywhere leaves the others' bits as they were.
#[test]
fn all_at_once_any_length_beside_fallbacks() {
    let mut rng = Rng(0x0bad_5eed_1234_5678);
    let x: [f64; 7] = core::array::from_fn(|_| (2.0 * rng.unit() - 1.0) * 10.0);
    let check = |s: &[f64], c: &[f64], x: &[f64]| {
        for i in 0..x.len() {
            assert!(ulps(s[i], x[i].sin()) <= 1 && ulps(c[i], x[i].cos()) <= 1);
        }
    };
    let (s7, c7) = sin_cos_all(x);
    check(&s7, &c7, &x);
    let (s3, c3) = sin_cos_all([x[0], x[1], x[2]]);
    check(&s3, &c3, &x[..3]);
    let (s5, c5) = sin_cos_all([x[0], x[1], x[2], x[3], x[4]]);
    check(&s5, &c5, &x[..5]);
    for bad in [f64::NAN, f64::INFINITY, 1e7] {
        for at in 0..7 {
            let mut y = x;
            y[at] = bad;
            let (s, c) = sin_cos_all(y);
            for i in (0..7).filter(|i| *i != at) {
                assert_eq!(
                    (s[i].to_bits(), c[i].to_bits()),
                    (s7[i].to_bits(), c7[i].to_bits())
                );
                assert!(ulps(s[i], y[i].sin()) <= 1 && ulps(c[i], y[i].cos()) <= 1);
            }
            let (ws, wc) = sin_cos(bad);
            assert!(s[at].to_bits() == ws.to_bits() && c[at].to_bits() == wc.to_bits());
        }
    }
}

/// Every length from 1 to 9 (four-lane groups, pairs, a lone last angle): each
/// element gets the bits it gets alone, within 1 ulp of the platform.
#[test]
fn all_at_once_every_length_same_bits_as_alone() {
    fn check<const M: usize>(x: &[f64; 9]) {
        let v: [f64; M] = core::array::from_fn(|k| x[k]);
        let (s, c) = sin_cos_all(v);
        for k in 0..M {
            let (s1, c1) = sin_cos_all([v[k]]);
            assert_eq!(
                (s[k].to_bits(), c[k].to_bits()),
                (s1[0].to_bits(), c1[0].to_bits())
            );
            assert!(ulps(s[k], v[k].sin()) <= 1 && ulps(c[k], v[k].cos()) <= 1);
        }
    }
    let mut rng = Rng(0x0005_eed0_fa11_1e47);
    for _ in 0..2_000 {
        let x: [f64; 9] = core::array::from_fn(|_| (2.0 * rng.unit() - 1.0) * 20.0);
        check::<1>(&x);
        check::<2>(&x);
        check::<3>(&x);
        check::<4>(&x);
        check::<5>(&x);
        check::<6>(&x);
        check::<7>(&x);
        check::<8>(&x);
        check::<9>(&x);
    }
}

/// The run-time AVX2 and FMA form ([`crate::cpu::AvxFma`]): within 1 ulp of the
/// platform, near multiples of π/2 too; four lanes, pairs and a lone angle give
/// each element the same bits; the bad-argument path leaves the others' bits.
#[cfg(feature = "std")]
#[test]
fn avx_fma_form() {
    use crate::cpu::{AvxFma, Cpu};
    let Some(cpu) = AvxFma::detect() else {
        eprintln!("no AVX2 and FMA here (or DYNGEN_CPU=baseline): nothing to test");
        return;
    };
    let mut rng = Rng(0x0123_4567_89ab_cdef);
    let mut worst = 0;
    for range in [0.5, 4.0, 20.0, 1e3, 8e5] {
        for _ in 0..40_000 {
            let x: [f64; 7] = core::array::from_fn(|_| (2.0 * rng.unit() - 1.0) * range);
            let (s, c) = cpu.sin_cos_all(x);
            for k in 0..7 {
                let (s1, c1) = cpu.sin_cos_all([x[k]]);
                assert_eq!(
                    (s[k].to_bits(), c[k].to_bits()),
                    (s1[0].to_bits(), c1[0].to_bits())
                );
                worst = worst
                    .max(ulps(s[k], x[k].sin()))
                    .max(ulps(c[k], x[k].cos()));
            }
            let (s4, c4) = cpu.sin_cos_all([x[0], x[1], x[2], x[3]]);
            assert_eq!(
                s4.map(f64::to_bits),
                [s[0], s[1], s[2], s[3]].map(f64::to_bits)
            );
            assert_eq!(
                c4.map(f64::to_bits),
                [c[0], c[1], c[2], c[3]].map(f64::to_bits)
            );
            let mut y = x;
            y[2] = f64::NAN;
            let (sy, cy) = cpu.sin_cos_all(y);
            assert!(sy[2].is_nan() && cy[2].is_nan());
            assert_eq!(sy[6].to_bits(), s[6].to_bits());
            assert_eq!(cy[0].to_bits(), c[0].to_bits());
        }
    }
    for k in (-20_000i32..=20_000).filter(|k| *k != 0) {
        let base = k as f64 * core::f64::consts::FRAC_PI_2;
        let x = [
            base,
            f64::from_bits(base.to_bits() + 1),
            f64::from_bits(base.to_bits() - 1),
            base + 0.29,
            base + 0.31,
        ];
        let (s, c) = cpu.sin_cos_all(x);
        for i in 0..5 {
            worst = worst
                .max(ulps(s[i], x[i].sin()))
                .max(ulps(c[i], x[i].cos()));
        }
    }
    assert!(worst <= 1, "worst difference {worst} ulp");
}

/// The reduction's Fast2Sum steps give TwoSum's bits (both exact) at the doubles
/// nearest n·π/2 and a few ulps beside them for every quadrant n up to 2¹⁹, where the
/// remainders are smallest and the subtractions cancel, and at random angles; the
/// scan must meet remainders below |n·P₃| (the third step's hard case).
#[cfg(target_arch = "x86_64")]
#[test]
fn fast_two_sum_reduction_is_exact() {
    use super::scalar::PIO2_3;
    use simd::{reduce, Lanes, Pair};
    fn same<const FUSED: bool>(x: [f64; 2]) -> bool {
        // SAFETY: SSE2 is part of the x86_64 baseline; FMA only where built in.
        unsafe {
            let (b1, y1, t1) = reduce::<Pair, FUSED, false>(Pair::load(x));
            let (b2, y2, t2) = reduce::<Pair, FUSED, true>(Pair::load(x));
            let bits = |v: Pair| v.store().map(f64::to_bits);
            (bits(b1), bits(y1), bits(t1)) == (bits(b2), bits(y2), bits(t2))
        }
    }
    let check = |x: [f64; 2]| {
        assert!(same::<false>(x), "{x:?}");
        assert!(!BUILD_FUSED || same::<BUILD_FUSED>(x), "{x:?} fused");
    };
    let mut tiny = 0;
    for n in 1..(1i64 << 19) {
        let base = n as f64 * core::f64::consts::FRAC_PI_2;
        for d in -3i64..=3 {
            let x = f64::from_bits((base.to_bits() as i64 + d) as u64);
            if x.abs() >= PAIR_LIMIT {
                continue;
            }
            check([x, -x]);
            // SAFETY: as above.
            let y0 = unsafe { reduce::<Pair, false, true>(Pair::splat(x)).1.store()[0] };
            if y0.abs() < n as f64 * PIO2_3 {
                tiny += 1;
            }
        }
    }
    assert!(tiny > 0, "no remainder below |n·P₃| met");
    let mut rng = Rng(0x5eed_f00d_2bad_cafe);
    for range in [1.0, 10.0, 1e3, 8e5] {
        for _ in 0..100_000 {
            check([
                (2.0 * rng.unit() - 1.0) * range,
                (2.0 * rng.unit() - 1.0) * range,
            ]);
        }
    }
}

/// Four lanes give what two pairs give, bit for bit.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
#[test]
fn quads_equal_pairs() {
    let mut rng = Rng(0x1234_5678_9abc_def1);
    for range in [1.0, 100.0, 8e5] {
        for _ in 0..50_000 {
            let x: [f64; 4] = core::array::from_fn(|_| (2.0 * rng.unit() - 1.0) * range);
            let (s, c) = sin_cos_quad(x);
            let ((s0, s1), (c0, c1)) = sin_cos_pair(x[0], x[1]);
            let ((s2, s3), (c2, c3)) = sin_cos_pair(x[2], x[3]);
            assert_eq!(s.map(f64::to_bits), [s0, s1, s2, s3].map(f64::to_bits));
            assert_eq!(c.map(f64::to_bits), [c0, c1, c2, c3].map(f64::to_bits));
        }
    }
}
