//! Fused multiply–add for generated code: p·q ± c with one rounding instead of two,
//! where the target has FMA (x86_64 built with `target-feature=+fma`, which
//! `-C target-cpu=native` or `x86-64-v3` enable on current CPUs); elsewhere, and for
//! scalars other than `f64`, the plain p·q ± c. The generated functions write a
//! product used once, as a term of the sum that follows, through these
//! (`mul_add(p, q, c)` rather than `p * q + c`): one instruction instead of two with
//! FMA, the same code without. Counted as one multiplication and one addition.

use nalgebra::RealField;

/// Whether the build's target has FMA.
pub(crate) const BUILD_FUSED: bool = cfg!(all(target_arch = "x86_64", target_feature = "fma"));

/// p·q + c with one rounding where `FUSED` and the scalar is `f64`, `None` otherwise.
///
/// # Safety
/// With `FUSED` the CPU must have FMA.
#[inline(always)]
unsafe fn fused<T: RealField + Copy + 'static, const FUSED: bool>(p: T, q: T, c: T) -> Option<T> {
    #[cfg(target_arch = "x86_64")]
    if FUSED {
        use core::any::Any;
        use core::arch::x86_64::{_mm_cvtsd_f64, _mm_fmadd_sd, _mm_set_sd};
        let f = |x: &T| (x as &dyn Any).downcast_ref::<f64>().copied();
        let (p, q, c) = (f(&p)?, f(&q)?, f(&c)?);
        // SAFETY: the caller's promise.
        let r = unsafe { _mm_cvtsd_f64(_mm_fmadd_sd(_mm_set_sd(p), _mm_set_sd(q), _mm_set_sd(c))) };
        return Some(T::from_subset(&r));
    }
    let _ = (p, q, c);
    None
}

/// p·q + c, fused where `FUSED` ([`mul_add`] with the build's choice).
///
/// # Safety
/// As [`fused`].
#[inline(always)]
pub(crate) unsafe fn mul_add_with<T: RealField + Copy + 'static, const FUSED: bool>(
    p: T,
    q: T,
    c: T,
) -> T {
    // SAFETY: the caller's promise.
    unsafe { fused::<T, FUSED>(p, q, c) }.unwrap_or_else(|| p * q + c)
}

/// p·q − c, fused where `FUSED`.
///
/// # Safety
/// As [`fused`].
#[inline(always)]
pub(crate) unsafe fn mul_sub_with<T: RealField + Copy + 'static, const FUSED: bool>(
    p: T,
    q: T,
    c: T,
) -> T {
    // SAFETY: the caller's promise.
    unsafe { fused::<T, FUSED>(p, q, -c) }.unwrap_or_else(|| p * q - c)
}

/// c − p·q, fused where `FUSED`.
///
/// # Safety
/// As [`fused`].
#[inline(always)]
pub(crate) unsafe fn neg_mul_add_with<T: RealField + Copy + 'static, const FUSED: bool>(
    p: T,
    q: T,
    c: T,
) -> T {
    // SAFETY: the caller's promise.
    unsafe { fused::<T, FUSED>(-p, q, c) }.unwrap_or_else(|| c - p * q)
}

/// p·q + c.
#[inline(always)]
pub fn mul_add<T: RealField + Copy + 'static>(p: T, q: T, c: T) -> T {
    // SAFETY: fused only where the build's target has FMA.
    unsafe { mul_add_with::<T, BUILD_FUSED>(p, q, c) }
}

/// p·q − c.
#[inline(always)]
pub fn mul_sub<T: RealField + Copy + 'static>(p: T, q: T, c: T) -> T {
    // SAFETY: as in `mul_add`.
    unsafe { mul_sub_with::<T, BUILD_FUSED>(p, q, c) }
}

/// c − p·q.
#[inline(always)]
pub fn neg_mul_add<T: RealField + Copy + 'static>(p: T, q: T, c: T) -> T {
    // SAFETY: as in `mul_add`.
    unsafe { neg_mul_add_with::<T, BUILD_FUSED>(p, q, c) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_values() {
        assert_eq!(mul_add(3.0, 4.0, 5.0), 17.0);
        assert_eq!(mul_sub(3.0, 4.0, 5.0), 7.0);
        assert_eq!(neg_mul_add(3.0, 4.0, 5.0), -7.0);
        assert_eq!(mul_add(3.0f32, 4.0, 5.0), 17.0);
    }

    /// With FMA the product is not rounded: (1 + 2⁻³⁰)² − (1 + 2⁻²⁹) = 2⁻⁶⁰ exactly,
    /// which the rounded product loses.
    #[test]
    fn one_rounding_where_fma_is_on() {
        let x = 1.0 + 2f64.powi(-30);
        let r = mul_sub(x, x, 1.0 + 2f64.powi(-29));
        if cfg!(all(target_arch = "x86_64", target_feature = "fma")) {
            assert_eq!(r, 2f64.powi(-60));
        } else {
            assert_eq!(r, 0.0);
        }
    }
}
