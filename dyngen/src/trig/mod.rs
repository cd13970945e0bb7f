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
//!
//! `scalar` holds the one-angle path, `simd` the branch-free kernel over two or four
//! lanes; this module chooses between them.

mod scalar;
#[cfg(target_arch = "x86_64")]
mod simd;
#[cfg(test)]
mod tests;

use core::any::Any;
use nalgebra::RealField;
pub use scalar::{sin_cos, sin_cos_f64};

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
// Always inlined: out of line (as LLVM may choose for the portable build), its
// arguments and results pass through the stack in mismatched widths, which costs the
// short generated functions that call it a large part of their time.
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
