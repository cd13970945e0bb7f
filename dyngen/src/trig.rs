//! sin and cos of one angle together, as the generated code calls them.
//!
//! For `f64` the two share one argument reduction: fdlibm's (Sun Microsystems, 1993)
//! Cody–Waite reduction by π/2 in up to three parts, x = nπ/2 + y (y as a head and a
//! tail, |y| ≤ π/4), then its minimax kernels
//!
//! sin y ≈ y + S₁y³ + … + S₆y¹³,   cos y ≈ 1 − y²/2 + C₁y⁴ + … + C₆y¹⁴,
//!
//! and the quadrant n mod 4. The two- and four-lane forms evaluate the kernels'
//! polynomial parts by Estrin's scheme, (S₂ + S₃z) + z²(S₄ + S₅z) + z⁴S₆, instead of
//! Horner's: a dependency chain of three steps instead of five, for parts that are at
//! most 2 % of the result, so their rounding moves it by a few hundredths of an ulp;
//! where the target has FMA those steps, and the first steps of the reduction, are fused
//! multiply–adds. fdlibm documents an error below
//! 1 ulp for both kernels; the tests compare with the platform's `sin`/`cos` over
//! ±10⁶ rad. `std`'s `f64::sin_cos` calls `sin` and `cos` separately, reducing the
//! argument twice.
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

/// |x| below which [`sin_cos_all`] reduces two lanes at once: 2¹⁹·π/2, so the quadrant
/// n has at most 20 bits and n times each 33-bit part of π/2 is exact.
const PAIR_LIMIT: f64 = 823_549.6;
/// 1.5·2⁵²: x·2/π + ROUND rounds to an integer whose low bits are those of n.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// (sin x_i, cos x_i) for every element. For `f64`, when every |x_i| < 823 549.6 (one
/// test): four lanes at a time in AVX2 registers (built for targets with AVX2), then
/// two in SSE2 registers ([`sin_cos_pair`]), a lone last one as a pair with itself;
/// ≤ 1 ulp as [`sin_cos_f64`]. Otherwise (NaN, ±∞, huge angles) an out-of-line path
/// gives the in-range elements the same bits and the others [`sin_cos`]. Other scalars
/// element by element with their own `sin_cos`. The instruction set is the build's;
/// [`crate::cpu::AvxFma`] runs the same steps with AVX2 and FMA chosen at run time.
// Always inlined: out of line (as LLVM chose for the portable build), its arguments
// and results went through the stack in mismatched widths, and the Stanford arm's g
// took 55 ns instead of 35 (measured with the bench binaries run in turn).
#[inline(always)]
pub fn sin_cos_all<T: RealField + Copy + 'static, const M: usize>(x: [T; M]) -> ([T; M], [T; M]) {
    // SAFETY: the four-lane and fused forms are chosen only where the build's target
    // has AVX2 and FMA.
    unsafe { all_with::<T, M, BUILD_QUAD, BUILD_FUSED>(x) }
}

/// Whether the build's target has AVX2 (four lanes) and FMA (fused steps).
const BUILD_QUAD: bool = cfg!(all(target_arch = "x86_64", target_feature = "avx2"));
use crate::fma::BUILD_FUSED;

/// [`sin_cos_all`] with four lanes where `QUAD`, fused multiply–adds where `FUSED`.
///
/// # Safety
/// With `QUAD` the CPU must have AVX2, with `FUSED` FMA.
#[inline(always)]
pub(crate) unsafe fn all_with<
    T: RealField + Copy + 'static,
    const M: usize,
    const QUAD: bool,
    const FUSED: bool,
>(
    x: [T; M],
) -> ([T; M], [T; M]) {
    let mut s = [T::zero(); M];
    let mut c = [T::zero(); M];
    if let Some(v) = (&x as &dyn Any).downcast_ref::<[f64; M]>() {
        // SAFETY: the caller's promise.
        let (sf, cf) = unsafe {
            if v.iter().all(|x| x.abs() < PAIR_LIMIT) {
                in_range::<M, QUAD, FUSED>(v)
            } else {
                mixed::<M, QUAD, FUSED>(v)
            }
        };
        for k in 0..M {
            s[k] = T::from_subset(&sf[k]);
            c[k] = T::from_subset(&cf[k]);
        }
        return (s, c);
    }
    for k in 0..M {
        (s[k], c[k]) = sin_cos(x[k]);
    }
    (s, c)
}

/// [`all_with`] for `f64` with every |x_i| < [`PAIR_LIMIT`]: no tests, no calls.
///
/// # Safety
/// As [`all_with`].
#[inline(always)]
unsafe fn in_range<const M: usize, const QUAD: bool, const FUSED: bool>(
    v: &[f64; M],
) -> ([f64; M], [f64; M]) {
    let (mut s, mut c) = ([0.0f64; M], [0.0f64; M]);
    let mut i = 0;
    #[cfg(target_arch = "x86_64")]
    // SAFETY: SSE2 is part of the x86_64 baseline; AVX2 and FMA as the caller promises.
    unsafe {
        use simd::{kernel, Lanes, Pair, Quad};
        if QUAD {
            while i + 4 <= M {
                let x = [v[i], v[i + 1], v[i + 2], v[i + 3]];
                let (s4, c4) = kernel::<Quad, FUSED>(Quad::load(x));
                s[i..i + 4].copy_from_slice(&s4.store());
                c[i..i + 4].copy_from_slice(&c4.store());
                i += 4;
            }
        }
        while i + 2 <= M {
            let (s2, c2) = kernel::<Pair, FUSED>(Pair::load([v[i], v[i + 1]]));
            let (s2, c2) = (s2.store(), c2.store());
            (s[i], s[i + 1], c[i], c[i + 1]) = (s2[0], s2[1], c2[0], c2[1]);
            i += 2;
        }
        if i < M {
            let (s2, c2) = kernel::<Pair, FUSED>(Pair::load([v[i], v[i]]));
            (s[i], c[i]) = (s2.store()[0], c2.store()[0]);
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    while i < M {
        (s[i], c[i]) = sin_cos(v[i]);
        i += 1;
    }
    (s, c)
}

/// [`all_with`] for `f64` when some element is out of range or not finite: the
/// in-range ones with the bits [`in_range`] gives them (the lanes are independent),
/// the others through [`sin_cos`].
///
/// # Safety
/// As [`all_with`].
#[cold]
#[inline(never)]
unsafe fn mixed<const M: usize, const QUAD: bool, const FUSED: bool>(
    v: &[f64; M],
) -> ([f64; M], [f64; M]) {
    let (mut s, mut c) = ([0.0f64; M], [0.0f64; M]);
    for k in 0..M {
        (s[k], c[k]) = if v[k].abs() < PAIR_LIMIT {
            // SAFETY: the caller's promise.
            let (s1, c1) = unsafe { in_range::<1, QUAD, FUSED>(&[v[k]]) };
            (s1[0], c1[0])
        } else {
            sin_cos(v[k])
        };
    }
    (s, c)
}

/// ((sin a, sin b), (cos a, cos b)) for |a|, |b| < 823 549.6, both lanes at once, with
/// the mathematics of [`sin_cos_f64`] and no branches (see the kernel in `simd`), in
/// the build's instruction set.
#[cfg(target_arch = "x86_64")]
#[inline]
pub fn sin_cos_pair(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    use simd::{kernel, Lanes, Pair};
    // SAFETY: SSE2 is part of the x86_64 baseline; FMA only where the target has it.
    let (s, c) = unsafe { kernel::<Pair, BUILD_FUSED>(Pair::load([a, b])) };
    // SAFETY: as above.
    let (s, c) = unsafe { (s.store(), c.store()) };
    ((s[0], s[1]), (c[0], c[1]))
}

/// [`sin_cos_pair`] for four lanes in AVX2 registers (the same operations, so the
/// same results bit for bit); built when the target has AVX2 (`-C target-cpu=native`
/// on such a machine).
#[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
#[inline]
pub fn sin_cos_quad(x: [f64; 4]) -> ([f64; 4], [f64; 4]) {
    use simd::{kernel, Lanes, Quad};
    // SAFETY: this is built only for targets with AVX2; FMA only where it has it.
    unsafe {
        let (s, c) = kernel::<Quad, BUILD_FUSED>(Quad::load(x));
        (s.store(), c.store())
    }
}

/// ((sin a, sin b), (cos a, cos b)) off x86_64: the scalar path twice.
#[cfg(not(target_arch = "x86_64"))]
#[inline]
pub fn sin_cos_pair(a: f64, b: f64) -> ((f64, f64), (f64, f64)) {
    let ((sa, ca), (sb, cb)) = (sin_cos(a), sin_cos(b));
    ((sa, sb), (ca, cb))
}

/// The branch-free kernel, written once over two lanes (SSE2) or four (AVX2).
#[cfg(target_arch = "x86_64")]
mod simd {
    use super::*;
    use core::arch::x86_64::*;

    /// Lanes of `f64` and the operations the kernel needs; the integer ones act on
    /// each lane's 64 bits. Every method is unsafe: [`Quad`]'s need AVX2 (`fmadd`,
    /// `fnmadd`, `fmsub` FMA) on the CPU that runs them.
    pub(super) trait Lanes: Copy {
        /// The lanes as an array.
        type A;
        unsafe fn load(x: Self::A) -> Self;
        unsafe fn store(self) -> Self::A;
        unsafe fn splat(v: f64) -> Self;
        unsafe fn bits(v: i64) -> Self;
        unsafe fn add(self, b: Self) -> Self;
        unsafe fn sub(self, b: Self) -> Self;
        unsafe fn mul(self, b: Self) -> Self;
        /// self·b + c, one rounding.
        unsafe fn fmadd(self, b: Self, c: Self) -> Self;
        /// c − self·b, one rounding.
        unsafe fn fnmadd(self, b: Self, c: Self) -> Self;
        /// self·b − c, one rounding.
        unsafe fn fmsub(self, b: Self, c: Self) -> Self;
        unsafe fn and(self, b: Self) -> Self;
        /// ¬self ∧ b.
        unsafe fn andnot(self, b: Self) -> Self;
        unsafe fn or(self, b: Self) -> Self;
        unsafe fn xor(self, b: Self) -> Self;
        unsafe fn lt(self, b: Self) -> Self;
        unsafe fn ge(self, b: Self) -> Self;
        unsafe fn and_i(self, b: Self) -> Self;
        unsafe fn add_i(self, b: Self) -> Self;
        unsafe fn sub_i(self, b: Self) -> Self;
        unsafe fn shl<const K: i32>(self) -> Self;
        unsafe fn shr<const K: i32>(self) -> Self;
        /// All ones in the lanes whose bit 0 is set, zeros in the others.
        unsafe fn bit0_mask(self) -> Self;
    }

    /// Two lanes in an SSE2 register.
    #[derive(Clone, Copy)]
    pub(super) struct Pair(__m128d);
    /// Four lanes in an AVX register.
    #[derive(Clone, Copy)]
    pub(super) struct Quad(__m256d);

    /// The methods of [`Lanes`] from one register width's intrinsics.
    macro_rules! lanes {
        ($t:ident, $n:literal, $load:ident, $store:ident, $set1:ident,
         $set1i:ident, $add:ident, $sub:ident, $mul:ident, $fmadd:ident, $fnmadd:ident,
         $fmsub:ident,
         $and:ident, $andnot:ident, $or:ident, $xor:ident, $lt:path, $ge:path,
         $andi:ident, $addi:ident, $subi:ident, $slli:ident, $srli:ident, $srai:ident,
         $shuf:ident, $topd:ident, $tosi:ident) => {
            impl Lanes for $t {
                type A = [f64; $n];
                #[inline(always)]
                unsafe fn load(x: [f64; $n]) -> Self {
                    // SAFETY: `x` holds the register's lanes.
                    unsafe { $t($load(x.as_ptr())) }
                }
                #[inline(always)]
                unsafe fn store(self) -> [f64; $n] {
                    let mut out = [0.0f64; $n];
                    // SAFETY: `out` holds the register's lanes.
                    unsafe { $store(out.as_mut_ptr(), self.0) };
                    out
                }
                #[inline(always)]
                unsafe fn splat(v: f64) -> Self {
                    unsafe { $t($set1(v)) }
                }
                #[inline(always)]
                unsafe fn bits(v: i64) -> Self {
                    unsafe { $t($topd($set1i(v))) }
                }
                #[inline(always)]
                unsafe fn add(self, b: Self) -> Self {
                    unsafe { $t($add(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn sub(self, b: Self) -> Self {
                    unsafe { $t($sub(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn mul(self, b: Self) -> Self {
                    unsafe { $t($mul(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn fmadd(self, b: Self, c: Self) -> Self {
                    unsafe { $t($fmadd(self.0, b.0, c.0)) }
                }
                #[inline(always)]
                unsafe fn fnmadd(self, b: Self, c: Self) -> Self {
                    unsafe { $t($fnmadd(self.0, b.0, c.0)) }
                }
                #[inline(always)]
                unsafe fn fmsub(self, b: Self, c: Self) -> Self {
                    unsafe { $t($fmsub(self.0, b.0, c.0)) }
                }
                #[inline(always)]
                unsafe fn and(self, b: Self) -> Self {
                    unsafe { $t($and(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn andnot(self, b: Self) -> Self {
                    unsafe { $t($andnot(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn or(self, b: Self) -> Self {
                    unsafe { $t($or(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn xor(self, b: Self) -> Self {
                    unsafe { $t($xor(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn lt(self, b: Self) -> Self {
                    unsafe { $t($lt(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn ge(self, b: Self) -> Self {
                    unsafe { $t($ge(self.0, b.0)) }
                }
                #[inline(always)]
                unsafe fn and_i(self, b: Self) -> Self {
                    unsafe { $t($topd($andi($tosi(self.0), $tosi(b.0)))) }
                }
                #[inline(always)]
                unsafe fn add_i(self, b: Self) -> Self {
                    unsafe { $t($topd($addi($tosi(self.0), $tosi(b.0)))) }
                }
                #[inline(always)]
                unsafe fn sub_i(self, b: Self) -> Self {
                    unsafe { $t($topd($subi($tosi(self.0), $tosi(b.0)))) }
                }
                #[inline(always)]
                unsafe fn shl<const K: i32>(self) -> Self {
                    unsafe { $t($topd($slli::<K>($tosi(self.0)))) }
                }
                #[inline(always)]
                unsafe fn shr<const K: i32>(self) -> Self {
                    unsafe { $t($topd($srli::<K>($tosi(self.0)))) }
                }
                #[inline(always)]
                unsafe fn bit0_mask(self) -> Self {
                    // Bit 0 to the sign of the lane's high half, spread over that half,
                    // then the high half copied to both.
                    unsafe {
                        let m = $srai::<31>($slli::<63>($tosi(self.0)));
                        $t($topd($shuf::<0xf5>(m)))
                    }
                }
            }
        };
    }

    lanes!(
        Pair,
        2,
        _mm_loadu_pd,
        _mm_storeu_pd,
        _mm_set1_pd,
        _mm_set1_epi64x,
        _mm_add_pd,
        _mm_sub_pd,
        _mm_mul_pd,
        _mm_fmadd_pd,
        _mm_fnmadd_pd,
        _mm_fmsub_pd,
        _mm_and_pd,
        _mm_andnot_pd,
        _mm_or_pd,
        _mm_xor_pd,
        _mm_cmplt_pd,
        _mm_cmpge_pd,
        _mm_and_si128,
        _mm_add_epi64,
        _mm_sub_epi64,
        _mm_slli_epi64,
        _mm_srli_epi64,
        _mm_srai_epi32,
        _mm_shuffle_epi32,
        _mm_castsi128_pd,
        _mm_castpd_si128
    );
    lanes!(
        Quad,
        4,
        _mm256_loadu_pd,
        _mm256_storeu_pd,
        _mm256_set1_pd,
        _mm256_set1_epi64x,
        _mm256_add_pd,
        _mm256_sub_pd,
        _mm256_mul_pd,
        _mm256_fmadd_pd,
        _mm256_fnmadd_pd,
        _mm256_fmsub_pd,
        _mm256_and_pd,
        _mm256_andnot_pd,
        _mm256_or_pd,
        _mm256_xor_pd,
        _mm256_cmp_pd::<_CMP_LT_OQ>,
        _mm256_cmp_pd::<_CMP_GE_OQ>,
        _mm256_and_si256,
        _mm256_add_epi64,
        _mm256_sub_epi64,
        _mm256_slli_epi64,
        _mm256_srli_epi64,
        _mm256_srai_epi32,
        _mm256_shuffle_epi32,
        _mm256_castsi256_pd,
        _mm256_castpd_si256
    );

    /// a·b + c: one rounding where `FUSED`, else the product rounded first.
    ///
    /// # Safety
    /// As [`kernel`].
    #[inline(always)]
    unsafe fn madd<V: Lanes, const FUSED: bool>(a: V, b: V, c: V) -> V {
        // SAFETY: the caller's promise.
        unsafe {
            if FUSED {
                a.fmadd(b, c)
            } else {
                a.mul(b).add(c)
            }
        }
    }

    /// c − a·b, as [`madd`].
    ///
    /// # Safety
    /// As [`kernel`].
    #[inline(always)]
    unsafe fn nmadd<V: Lanes, const FUSED: bool>(a: V, b: V, c: V) -> V {
        // SAFETY: the caller's promise.
        unsafe {
            if FUSED {
                a.fnmadd(b, c)
            } else {
                c.sub(a.mul(b))
            }
        }
    }

    /// a·b − c, as [`madd`].
    ///
    /// # Safety
    /// As [`kernel`].
    #[inline(always)]
    unsafe fn msub<V: Lanes, const FUSED: bool>(a: V, b: V, c: V) -> V {
        // SAFETY: the caller's promise.
        unsafe {
            if FUSED {
                a.fmsub(b, c)
            } else {
                a.mul(b).sub(c)
            }
        }
    }

    /// x = n·π/2 + y₀ + y₁ lane by lane for |x| < 823 549.6: (n + 1.5·2⁵², y₀, y₁), n by
    /// rounding x·2/π, y₀ + y₁ = x − n(P₁ + P₂ + P₃ + P₃ᵀ) from fdlibm's parts of π/2
    /// (151 bits). P₁, P₂, P₃ have 33 bits and |n| ≤ 2¹⁹, so every n·P_k is exact, and
    /// so is t = x − n·P₁ (Sterbenz). The two subtractions after it keep their exact
    /// errors by Fast2Sum, s = a − b, e = (a − s) − b, three steps instead of TwoSum's
    /// six (`TWO_SUM`, kept for the test that compares the two; the bits are the same).
    /// Fast2Sum is exact when |a| ≥ |b|. Here it is exact for |a| < |b| too, because then
    /// a − b fits in 53 bits and s has no error: t is a multiple of 2⁻⁵³ (|x| > π/4
    /// when n ≠ 0) and n·P₂ of 2⁻⁶⁶, with |t − n·P₂| < 2|n·P₂| < 2⁻¹³·⁹; a remainder
    /// r₂ below |n·P₃| ≤ 1.1·10⁻¹⁵ was itself exact, a multiple of 2⁻⁶⁶, and n·P₃ is
    /// one of 2⁻¹⁰¹, with |r₂ − n·P₃| < 2⁻⁴⁸·⁷.
    ///
    /// # Safety
    /// As [`kernel`].
    #[inline(always)]
    pub(super) unsafe fn reduce<V: Lanes, const FUSED: bool, const TWO_SUM: bool>(
        x: V,
    ) -> (V, V, V) {
        // SAFETY: the caller's promise.
        unsafe {
            let splat = |v: f64| V::splat(v);
            let big = madd::<V, FUSED>(x, splat(INVPIO2), splat(ROUND));
            let f = big.sub(splat(ROUND));
            let two_diff = |p: V, q: V| {
                let s = p.sub(q);
                if TWO_SUM {
                    let bb = s.sub(p);
                    (s, p.sub(s.sub(bb)).sub(q.add(bb)))
                } else {
                    (s, p.sub(s).sub(q))
                }
            };
            let t = nmadd::<V, FUSED>(f, splat(PIO2_1), x);
            let (r2, e2) = two_diff(t, f.mul(splat(PIO2_2)));
            let (r3, e3) = two_diff(r2, f.mul(splat(PIO2_3)));
            let tail = f.mul(splat(PIO2_3T)).sub(e2.add(e3));
            let y0 = r3.sub(tail);
            let y1 = r3.sub(y0).sub(tail);
            (big, y0, y1)
        }
    }

    /// (sin x, cos x) lane by lane for |x| < 823 549.6, with the mathematics of
    /// [`sin_cos_f64`] and no branches: the quadrant n and x − n·π/2 by [`reduce`];
    /// fdlibm's kernels,
    /// its case split of the cosine written as a selection; the quadrant's swap and
    /// signs from n's low bits. With `FUSED` the quadrant's rounding, the first
    /// reduction step (exact either way: P1 has 33 bits, n at most 20), the
    /// polynomial steps and the kernels' last corrections are fused multiply–adds.
    ///
    /// # Safety
    /// The CPU must have what `V`'s methods need, and FMA with `FUSED`.
    #[inline(always)]
    pub(super) unsafe fn kernel<V: Lanes, const FUSED: bool>(x: V) -> (V, V) {
        // SAFETY: the caller's promise.
        unsafe {
            let splat = |v: f64| V::splat(v);
            let fmadd = |a, b, c| madd::<V, FUSED>(a, b, c);
            let fnmadd = |a, b, c| nmadd::<V, FUSED>(a, b, c);
            let fmsub = |a, b, c| msub::<V, FUSED>(a, b, c);
            let (big, y0, y1) = reduce::<V, FUSED, false>(x);
            // Kernels.
            let z = y0.mul(y0);
            let v = z.mul(y0);
            let z2 = z.mul(z);
            let z4 = z2.mul(z2);
            let lin = |a: f64, b: f64| fmadd(z, splat(b), splat(a));
            let rs = fmadd(z4, splat(S6), fmadd(z2, lin(S4, S5), lin(S2, S3)));
            let half = splat(0.5);
            // sin = y0 − ((z·(½y1 − v·rs) − y1) − v·S1)
            let inner = fnmadd(v, rs, half.mul(y1));
            let sn = y0.sub(fnmadd(v, splat(S1), fmsub(z, inner, y1)));
            let pc = fmadd(z4, lin(C5, C6), fmadd(z2, lin(C3, C4), lin(C1, C2)));
            // qx: 0 for |y0| < 0.3 (high word below 0x3fd33333), 0.28125 above
            // 0x3fe90000, else |y0|/4 with the low word cleared.
            let ay = y0.and(V::bits(0x7fff_ffff_ffff_ffff));
            let quarter = ay
                .and_i(V::bits(-0x1_0000_0000))
                .sub_i(V::bits(0x0020_0000_0000_0000));
            let small = ay.lt(splat(f64::from_bits(0x3fd3_3333_0000_0000)));
            let large = ay.ge(splat(f64::from_bits(0x3fe9_0001_0000_0000)));
            let qx = large
                .and(splat(0.28125))
                .or(small.or(large).andnot(quarter));
            // cos = (1 − qx) − ((½z − qx) − (z²·pc − y0·y1))
            let cs = splat(1.0)
                .sub(qx)
                .sub(half.mul(z).sub(qx).sub(fmsub(z2, pc, y0.mul(y1))));
            // n's low bits are big's; a full-lane mask from bit 0, sign masks from bits
            // 1 of n and n + 1.
            let n = big;
            let swap = n.bit0_mask();
            let sign_s = n.shr::<1>().shl::<63>();
            let sign_c = n.add_i(V::bits(1)).shr::<1>().shl::<63>();
            let first = swap.and(cs).or(swap.andnot(sn));
            let second = swap.and(sn).or(swap.andnot(cs));
            (first.xor(sign_s), second.xor(sign_c))
        }
    }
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

    #[test]
    fn pairs_agree_with_the_platform_to_one_ulp() {
        let mut rng = Rng(0x2545_f491_4f6c_dd1d);
        let mut worst = 0;
        for range in [0.5, 4.0, 10.0, 1e3, 8e5] {
            for _ in 0..100_000 {
                let (a, b) = (
                    (2.0 * rng.next() - 1.0) * range,
                    (2.0 * rng.next() - 1.0) * range,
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
        let x: [f64; 7] = core::array::from_fn(|_| (2.0 * rng.next() - 1.0) * 10.0);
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
            let x: [f64; 9] = core::array::from_fn(|_| (2.0 * rng.next() - 1.0) * 20.0);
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
                let x: [f64; 7] = core::array::from_fn(|_| (2.0 * rng.next() - 1.0) * range);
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
                    (2.0 * rng.next() - 1.0) * range,
                    (2.0 * rng.next() - 1.0) * range,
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
                let x: [f64; 4] = core::array::from_fn(|_| (2.0 * rng.next() - 1.0) * range);
                let (s, c) = sin_cos_quad(x);
                let ((s0, s1), (c0, c1)) = sin_cos_pair(x[0], x[1]);
                let ((s2, s3), (c2, c3)) = sin_cos_pair(x[2], x[3]);
                assert_eq!(s.map(f64::to_bits), [s0, s1, s2, s3].map(f64::to_bits));
                assert_eq!(c.map(f64::to_bits), [c0, c1, c2, c3].map(f64::to_bits));
            }
        }
    }
}
