//! The branch-free kernel of sin and cos, written once over two lanes (SSE2) or four
//! (AVX2) of `f64`: the argument reduction and fdlibm's kernels, lane by lane.

use super::scalar::{
    C1, C2, C3, C4, C5, C6, INVPIO2, PIO2_1, PIO2_2, PIO2_3, PIO2_3T, S1, S2, S3, S4, S5, S6,
};
use super::ROUND;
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
pub(super) unsafe fn reduce<V: Lanes, const FUSED: bool, const TWO_SUM: bool>(x: V) -> (V, V, V) {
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
/// [`sin_cos_f64`](super::sin_cos_f64) and no branches: the quadrant n and x − n·π/2 by [`reduce`];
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
