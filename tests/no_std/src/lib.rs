//! Build check: the code `dynamics!` generates compiles in a `#![no_std]` crate, against
//! dyngen without `std` (nalgebra with `libm`), and every generated function is called.
//!
//! CI (`.ci/run`) links it as a `staticlib` with `-C panic=abort` and its own panic
//! handler (feature `link-check`), once without and once with `alloc`: a crate in the
//! graph that pulled in std would clash with that handler, and without `alloc` one that
//! needed an allocator would fail for want of a global allocator.
#![no_std]

use dyngen::nalgebra::{SMatrix, SVector};
use dyngen::Derivatives;

dyngen_macros::dynamics! {
    /// The planar 2R arm (vertical plane, gravity g₀ along −y₀), fully symbolic.
    pub robot Planar2R {
        derivatives: true,
        gravity: [0, -g0, 0],
        joints: [
            revolute { theta: q1, d: 0, a: l1, alpha: 0 },
            revolute { theta: q2, d: 0, a: l2, alpha: 0 },
        ],
        links: [
            { mass: m1, com: [d1 - l1, 0, 0], inertia: diag(Ixx1, Iyy1, Izz1) },
            { mass: m2, com: [d2 - l2, 0, 0], inertia: diag(Ixx2, Iyy2, Izz2) },
        ],
    }
}

dyngen_macros::dynamics! {
    /// The rest of the emitted constructs: a prismatic joint, an angle that is not a
    /// multiple of 90° (sin/cos of a constant in `coefficients()`), powers (`^`),
    /// viscous and Coulomb friction (sign of q̇), rotor inertia, a turned base.
    pub robot Features3 {
        derivatives: true,
        base: [rotx(30deg), trans(0, 0, 1/2)],
        gravity: [0, 0, -g0],
        joints: [
            revolute  { theta: q1, d: 0.3, a: 0.1, alpha: 20deg, viscous: fv1, coulomb: fc1, rotor: jm1*gr1^2 },
            prismatic { theta: 0, d: q2, a: 0, alpha: -90deg, viscous: fv2 },
            revolute  { theta: q3 + 0.2rad, d: 0, a: l3, alpha: 0, coulomb: fc3 },
        ],
        links: [
            _,
            { mass: m2, com: [0, 0, cz2], inertia: diag(m2*k2^2, m2*k2^2, Izz2) },
            _,
        ],
    }
}

/// Calls every generated function of a `Dynamics` and `Derivatives` implementation
/// (f64) and folds the results into one number, so nothing is optimised away.
fn through_trait<R: Derivatives<N, K>, const N: usize, const K: usize>(p: &R::Params) -> f64 {
    let a = R::coefficients(p);
    let q = SVector::<f64, N>::from_fn(|i, _| 0.3 + 0.1 * i as f64);
    let qd = SVector::<f64, N>::from_fn(|i, _| 0.5 - 0.2 * i as f64);
    let qdd = SVector::<f64, N>::from_fn(|i, _| -0.4 + 0.3 * i as f64);
    let m = R::mass_matrix(&q, &a);
    let c = R::coriolis_matrix(&q, &qd, &a);
    let cv = R::coriolis_vector(&q, &qd, &a);
    let g = R::gravity(&q, &a);
    let tau = R::inverse_dynamics(&q, &qd, &qdd, &a);
    let f = R::friction(&qd, &a);
    let y: SMatrix<f64, N, K> = R::regressor(&q, &qd, &qdd);
    let t = R::kinetic_energy(&q, &qd, &a);
    let u = R::potential_energy(&q, &a);
    let back = R::forward_dynamics(&q, &qd, &tau, &a)
        .map(|x| x.sum())
        .unwrap_or(-1.0);
    let (dq, dqd) = R::inverse_dynamics_derivatives(&q, &qd, &qdd, &a);
    let (tau2, dq2, dqd2) = R::inverse_dynamics_with_derivatives(&q, &qd, &qdd, &a);
    let dg = R::gravity_derivative(&q, &a);
    let fd = R::forward_dynamics_derivatives(&q, &qd, &tau, &a)
        .map(|f| f.qdd.sum() + f.dqdd_dq.sum() + f.dqdd_dqd.sum() + f.dqdd_dtau.sum())
        .unwrap_or(-1.0);
    let derivatives = dq.sum() + dqd.sum() + tau2.sum() + dq2.sum() + dqd2.sum() + dg.sum() + fd;
    m.sum()
        + c.sum()
        + cv.sum()
        + g.sum()
        + tau.sum()
        + f.sum()
        + (y * a).sum()
        + t
        + u
        + back
        + derivatives
}

/// Every generated function of both arms: the inherent (generic) ones in f32, the
/// `Dynamics` ones in f64.
pub fn exercise() -> f64 {
    let p2 = Planar2RParams::from_values([1.0; Planar2R::PARAMETER_NAMES.len()]);
    let a = Planar2R::coefficients(&p2).map(|x| x as f32);
    let q = SVector::<f32, 2>::new(0.3, -0.7);
    let qd = SVector::<f32, 2>::new(1.1, 0.4);
    let qdd = SVector::<f32, 2>::new(-0.2, 0.9);
    let tau = Planar2R::inverse_dynamics(&q, &qd, &qdd, &a);
    let generic = Planar2R::mass_matrix(&q, &a).sum()
        + Planar2R::coriolis_matrix(&q, &qd, &a).sum()
        + Planar2R::coriolis_vector(&q, &qd, &a).sum()
        + Planar2R::gravity(&q, &a).sum()
        + tau.sum()
        + Planar2R::friction(&qd, &a).sum()
        + (Planar2R::regressor(&q, &qd, &qdd) * a).sum()
        + Planar2R::kinetic_energy(&q, &qd, &a)
        + Planar2R::potential_energy(&q, &a)
        + Planar2R::forward_dynamics(&q, &qd, &tau, &a).map_or(-1.0, |x| x.sum())
        + Planar2R::inverse_dynamics_derivatives(&q, &qd, &qdd, &a)
            .0
            .sum()
        + Planar2R::gravity_derivative(&q, &a).sum()
        + Planar2R::forward_dynamics_derivatives(&q, &qd, &tau, &a)
            .map_or(-1.0, |f| f.dqdd_dq.sum())
        + Planar2R::forward_dynamics_factored(&q, &qd, &tau, &a)
            .map_or(-1.0, |(qdd, f)| qdd.sum() + f.inverse().sum());
    let p3 = Features3Params::from_values([0.5; Features3::PARAMETER_NAMES.len()]);
    generic as f64
        + through_trait::<Planar2R, 2, { Planar2R::K }>(&p2)
        + through_trait::<Features3, 3, { Features3::K }>(&p3)
}

/// `model()` and `dyngen::numeric` (they need `alloc`): τ of the numeric
/// recursive Newton–Euler reference for the generated model.
#[cfg(feature = "alloc")]
pub fn exercise_alloc() -> f64 {
    let p = Features3Params::from_values([0.5; Features3::PARAMETER_NAMES.len()]);
    let m = <Features3 as dyngen::Dynamics<3, { Features3::K }>>::model(&p);
    let tau =
        dyngen::numeric::inverse_dynamics(&Features3::model(&p), &[0.1; 3], &[0.2; 3], &[0.3; 3]);
    m.dof() as f64 + tau.map_or(-1.0, |t| t.iter().sum())
}

#[cfg(feature = "link-check")]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// For the link check with `alloc`: an allocator that never allocates (nothing here is
/// run; the staticlib only has to link).
#[cfg(all(feature = "link-check", feature = "alloc"))]
#[global_allocator]
static ALLOCATOR: NoAlloc = NoAlloc;

#[cfg(all(feature = "link-check", feature = "alloc"))]
struct NoAlloc;

#[cfg(all(feature = "link-check", feature = "alloc"))]
unsafe impl core::alloc::GlobalAlloc for NoAlloc {
    unsafe fn alloc(&self, _: core::alloc::Layout) -> *mut u8 {
        core::ptr::null_mut()
    }
    unsafe fn dealloc(&self, _: *mut u8, _: core::alloc::Layout) {}
}
