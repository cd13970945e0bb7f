//! The instruction set of generated code, chosen at run time.
//!
//! Every generated function that takes `f64` (M, C, c, g, τ, the nonlinear effects,
//! the energies, the regressor, forward dynamics) has its body written once, over a
//! [`Cpu`] value through which it takes fused multiply–adds and sin/cos. A build for
//! the x86_64 baseline (no `-C target-cpu`, so SSE2 and no FMA) compiles the bodies
//! that gain from it (the generated `CPU_DISPATCHED` lists them) twice: with
//! [`Baseline`], and through [`dispatch`] inside a function compiled for AVX2 and FMA
//! with [`AvxFma`]; each call takes the second when [`AvxFma::detect`] finds both on
//! the CPU it runs on (every x86_64 CPU since 2013–2015). A build whose target already has
//! AVX2 and FMA (`-C target-cpu=native` on such a machine, `x86-64-v3`), any other
//! architecture, and any scalar other than `f64` use [`Baseline`] alone, which is then
//! whatever that target has.
//!
//! The two differ only in rounding: a fused p·q + c rounds once, the baseline twice,
//! so results on one machine are reproducible bit for bit, but an AVX2 machine and an
//! older one (or the same machine with `DYNGEN_CPU=baseline`) can differ in the last
//! bits. The environment variable `DYNGEN_CPU=baseline`, read once per process, turns
//! the choice off (for bit-for-bit comparisons across machines, and to test the
//! baseline path). Without `std` there is no run-time detection: [`Baseline`] only.

use nalgebra::RealField;

mod sealed {
    pub trait Sealed {}
}

/// How a generated body multiplies, adds and takes sin/cos: [`Baseline`] or
/// [`AvxFma`]. Sealed: a value of the type is the proof that the CPU can run it.
pub trait Cpu: Copy + sealed::Sealed {
    /// p·q + c.
    fn mul_add<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T;
    /// p·q − c.
    fn mul_sub<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T;
    /// c − p·q.
    fn neg_mul_add<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T;
    /// (sin x_i, cos x_i) for every element, as [`crate::trig::sin_cos_all`].
    fn sin_cos_all<T: RealField + Copy + 'static, const M: usize>(
        self,
        x: [T; M],
    ) -> ([T; M], [T; M]);
}

/// The build's own instruction set: [`crate::fma`] and [`crate::trig::sin_cos_all`]
/// as compiled for the target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Baseline;

impl sealed::Sealed for Baseline {}

impl Cpu for Baseline {
    #[inline(always)]
    fn mul_add<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T {
        crate::fma::mul_add(p, q, c)
    }
    #[inline(always)]
    fn mul_sub<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T {
        crate::fma::mul_sub(p, q, c)
    }
    #[inline(always)]
    fn neg_mul_add<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T {
        crate::fma::neg_mul_add(p, q, c)
    }
    #[inline(always)]
    fn sin_cos_all<T: RealField + Copy + 'static, const M: usize>(
        self,
        x: [T; M],
    ) -> ([T; M], [T; M]) {
        crate::trig::sin_cos_all(x)
    }
}

/// AVX2 and FMA, found on the running CPU by [`AvxFma::detect`] (the only way to get
/// a value). `f64` multiply–adds are fused and sin/cos go four lanes at a time, as in
/// a build for `x86-64-v3`; other scalars as [`Baseline`]. The generated code calls
/// these from functions compiled for AVX2 and FMA, where they are inlined.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct AvxFma(());

impl sealed::Sealed for AvxFma {}

impl AvxFma {
    /// `Some` when this is x86_64, dyngen has `std`, the CPU has AVX2 and FMA, and the
    /// environment variable `DYNGEN_CPU` was not `baseline` when first asked (the
    /// answer is kept for the process: one relaxed atomic load per call after that).
    #[inline]
    pub fn detect() -> Option<AvxFma> {
        detected().then_some(AvxFma(()))
    }
}

/// One call of a generated function, for [`dispatch`]: its arguments, and its body
/// run with a given [`Cpu`]. The generated code implements it (with `run` always
/// inlined) for a struct of the arguments, so that the body is compiled inside
/// [`dispatch`]'s AVX2 and FMA function and needs no `unsafe` of its own.
pub trait Body {
    /// The scalar of the arguments (only `f64` takes the AVX2 and FMA copy).
    type Scalar: 'static;
    /// The function's result.
    type Out;
    /// The body, with `cpu`'s multiply–adds and sin/cos.
    fn run<C: Cpu>(self, cpu: C) -> Self::Out;
}

/// `body.run(AvxFma)` inside a function compiled for AVX2 and FMA when the build's
/// target lacks them (an x86_64 baseline build), the scalar is `f64` and
/// [`AvxFma::detect`] finds them; else `body.run(Baseline)`, inlined (where the target
/// has AVX2 and FMA, `Baseline` already uses them).
#[inline(always)]
pub fn dispatch<B: Body>(body: B) -> B::Out {
    #[cfg(all(
        target_arch = "x86_64",
        not(all(target_feature = "avx2", target_feature = "fma"))
    ))]
    if core::any::TypeId::of::<B::Scalar>() == core::any::TypeId::of::<f64>() {
        if let Some(cpu) = AvxFma::detect() {
            // SAFETY: `detect` found AVX2 and FMA on this CPU.
            return unsafe { run_avx_fma(body, cpu) };
        }
    }
    body.run(Baseline)
}

/// `body.run(cpu)` compiled for AVX2 and FMA (the body, always inlined, with it).
///
/// # Safety
/// The CPU must have AVX2 and FMA (which a value of `AvxFma` proves).
#[cfg(all(
    target_arch = "x86_64",
    not(all(target_feature = "avx2", target_feature = "fma"))
))]
#[target_feature(enable = "avx2,fma")]
unsafe fn run_avx_fma<B: Body>(body: B, cpu: AvxFma) -> B::Out {
    body.run(cpu)
}

/// What [`detected`] found: 0 not asked yet, 1 no, 2 yes.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
static STATE: core::sync::atomic::AtomicU8 = core::sync::atomic::AtomicU8::new(0);

// The load inlined into every call; the first question out of line.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[inline(always)]
fn detected() -> bool {
    match STATE.load(core::sync::atomic::Ordering::Relaxed) {
        0 => ask(),
        s => s == 2,
    }
}

#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[cold]
#[inline(never)]
fn ask() -> bool {
    let off = std::env::var_os("DYNGEN_CPU").is_some_and(|v| v == "baseline");
    let yes = !off
        && std::arch::is_x86_feature_detected!("avx2")
        && std::arch::is_x86_feature_detected!("fma");
    STATE.store(
        if yes { 2 } else { 1 },
        core::sync::atomic::Ordering::Relaxed,
    );
    yes
}

#[cfg(not(all(feature = "std", target_arch = "x86_64")))]
#[inline(always)]
fn detected() -> bool {
    false
}

impl Cpu for AvxFma {
    // SAFETY (all four): a value of `AvxFma` means the CPU has AVX2 and FMA.
    #[inline(always)]
    fn mul_add<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T {
        unsafe { crate::fma::mul_add_with::<T, true>(p, q, c) }
    }
    #[inline(always)]
    fn mul_sub<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T {
        unsafe { crate::fma::mul_sub_with::<T, true>(p, q, c) }
    }
    #[inline(always)]
    fn neg_mul_add<T: RealField + Copy + 'static>(self, p: T, q: T, c: T) -> T {
        unsafe { crate::fma::neg_mul_add_with::<T, true>(p, q, c) }
    }
    #[inline(always)]
    fn sin_cos_all<T: RealField + Copy + 'static, const M: usize>(
        self,
        x: [T; M],
    ) -> ([T; M], [T; M]) {
        // SAFETY: a value of `AvxFma` means the CPU has AVX2 and FMA.
        unsafe { crate::trig::all_with::<T, M, true, true>(x) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `Baseline` computes as the build does: x·x − (1 + 2⁻²⁹) for x = 1 + 2⁻³⁰ is 2⁻⁶⁰
    /// rounded once (a build with FMA) and 0 with the product rounded first.
    #[test]
    fn baseline_is_the_build() {
        let x = 1.0 + 2f64.powi(-30);
        let r = Baseline.mul_sub(x, x, 1.0 + 2f64.powi(-29));
        assert_eq!(
            r,
            if crate::fma::BUILD_FUSED {
                2f64.powi(-60)
            } else {
                0.0
            }
        );
        assert_eq!(r, crate::fma::mul_sub(x, x, 1.0 + 2f64.powi(-29)));
        let q = [0.3, -1.7, 2.9, 4.4, -0.2];
        let (s, c) = Baseline.sin_cos_all(q);
        assert_eq!((s, c), crate::trig::sin_cos_all(q));
    }

    /// `dispatch` runs the body with the detected form for `f64` (one rounding) and
    /// with `Baseline` otherwise, and for other scalars always with `Baseline`.
    #[test]
    fn dispatch_picks_the_form() {
        struct Probe<T>(T, T);
        impl<T: RealField + Copy + 'static> Body for Probe<T> {
            type Scalar = T;
            type Out = T;
            #[inline(always)]
            fn run<C: Cpu>(self, cpu: C) -> T {
                cpu.mul_sub(self.0, self.0, self.1)
            }
        }
        let x = 1.0 + 2f64.powi(-30);
        let r = dispatch(Probe(x, 1.0 + 2f64.powi(-29)));
        if AvxFma::detect().is_some() {
            assert_eq!(r, 2f64.powi(-60));
        } else {
            assert_eq!(r, crate::fma::mul_sub(x, x, 1.0 + 2f64.powi(-29)));
        }
        let y = 1.0f32 + 2f32.powi(-12);
        assert_eq!(
            dispatch(Probe(y, 1.0 + 2f32.powi(-11))),
            y * y - (1.0 + 2f32.powi(-11))
        );
    }

    /// Detection agrees with the CPU (unless `DYNGEN_CPU=baseline` turned it off), and
    /// the detected form rounds once: (1 + 2⁻³⁰)² − (1 + 2⁻²⁹) = 2⁻⁶⁰ exactly.
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[test]
    fn detection_and_one_rounding() {
        let off = std::env::var_os("DYNGEN_CPU").is_some_and(|v| v == "baseline");
        let has = std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma");
        assert_eq!(AvxFma::detect().is_some(), has && !off);
        if let Some(cpu) = AvxFma::detect() {
            let x = 1.0 + 2f64.powi(-30);
            assert_eq!(cpu.mul_sub(x, x, 1.0 + 2f64.powi(-29)), 2f64.powi(-60));
            assert_eq!(cpu.mul_add(3.0f32, 4.0, 5.0), 17.0);
            assert_eq!(cpu.neg_mul_add(3.0, 4.0, 5.0), -7.0);
        }
    }
}
