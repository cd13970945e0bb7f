//! Seeded random numbers, and the random states and inertias drawn from them, and the
//! relative error, for the tests, the benchmark and the programs that write fixtures:
//! one generator and one error measure, so that programs that must draw the same
//! states draw them the same way and every tolerance means the same thing.
//!
//! Not part of dyngen's interface (hidden from its documentation). It needs only
//! `core` (and `alloc` for [`SplitMix64::vec`]), so dyngen's own unit tests use it in
//! every build.

use crate::model::JointKind;
use nalgebra::SVector;

/// The SplitMix64 generator (Steele, Lea and Flood, 2014): a 64-bit state that
/// advances by the odd constant γ = 0x9E3779B97F4A7C15 (2⁶⁴ over the golden ratio),
/// each output the new state z mixed as
///
/// z ← (z ⊕ z ≫ 30) · 0xBF58476D1CE4E5B9, z ← (z ⊕ z ≫ 27) · 0x94D049BB133111EB,
/// output z ⊕ z ≫ 31.
///
/// The field is the state: `SplitMix64(seed)` starts from any seed, and the same seed
/// gives the same numbers on every platform.
#[derive(Clone, Debug)]
pub struct SplitMix64(pub u64);

impl SplitMix64 {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1): the top 53 bits of [`next_u64`](Self::next_u64) over 2⁵³.
    pub fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi): lo + (hi − lo) · [`unit`](Self::unit).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }

    /// An index in 0..n (0 when n is 0): the remainder of
    /// [`next_u64`](Self::next_u64) by n, biased by less than n / 2⁶⁴.
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }

    /// An item of a non-empty slice, each as likely ([`below`](Self::below)).
    pub fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }

    /// `n` numbers uniform in [lo, hi), in order.
    #[cfg(any(feature = "std", feature = "alloc"))]
    pub fn vec(&mut self, n: usize, lo: f64, hi: f64) -> crate::alloc::vec::Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }

    /// One state [q, q̇, q̈] of an arm whose joints are `kinds`: revolute angles uniform
    /// in [−π, π), prismatic joints in [`stroke.0`, `stroke.1`), rates and accelerations
    /// in [−2, 2); drawn q₁…q_N, then q̇, then q̈.
    pub fn state<const N: usize>(
        &mut self,
        kinds: &[JointKind],
        stroke: (f64, f64),
    ) -> [SVector<f64, N>; 3] {
        use core::f64::consts::PI;
        let q = SVector::<f64, N>::from_fn(|i, _| match kinds[i] {
            JointKind::Revolute => self.uniform(-PI, PI),
            JointKind::Prismatic => self.uniform(stroke.0, stroke.1),
        });
        let qd = SVector::<f64, N>::from_fn(|_, _| self.uniform(-2.0, 2.0));
        let qdd = SVector::<f64, N>::from_fn(|_, _| self.uniform(-2.0, 2.0));
        [q, qd, qdd]
    }
}

/// A random physical inertia tensor `[xx, yy, zz, xy, xz, yz]`
/// ([`Link::inertia`](crate::Link::inertia)): principal moments a, b uniform in
/// [0.01, 0.5) and c in [|a − b| + 0.001, a + b), so that each is below the sum of the
/// other two (the triangle inequality), turned by a random rotation R (Euler angles)
/// as R diag(a, b, c) Rᵀ.
pub fn random_inertia(rng: &mut SplitMix64) -> [f64; 6] {
    use nalgebra::{Matrix3, Rotation3, Vector3};
    let (a, b) = (rng.uniform(0.01, 0.5), rng.uniform(0.01, 0.5));
    let c = rng.uniform((a - b).abs() + 0.001, a + b);
    let r = Rotation3::from_euler_angles(
        rng.uniform(-3.0, 3.0),
        rng.uniform(-1.5, 1.5),
        rng.uniform(-3.0, 3.0),
    );
    let i = r.matrix() * Matrix3::from_diagonal(&Vector3::new(a, b, c)) * r.matrix().transpose();
    crate::model::inertia_entries(&i)
}

/// The relative error of `actual` against `reference` (slices of equal length):
///
/// e = max_i |actual_i − reference_i| / max(max_i |reference_i|, floor),
///
/// the largest difference over the largest reference entry, which `floor` bounds from
/// below (0 for none: then e is ∞ for a difference from an all-zero reference). e is 0
/// when the two are equal, and ∞ when a difference is NaN (a NaN or opposite
/// infinities on either side), so that no tolerance accepts it.
pub fn relative_error(actual: &[f64], reference: &[f64], floor: f64) -> f64 {
    assert_eq!(actual.len(), reference.len(), "slices of different lengths");
    let (mut difference, mut scale) = (0.0f64, floor);
    for (a, r) in actual.iter().zip(reference) {
        let d = (a - r).abs();
        if d.is_nan() {
            return f64::INFINITY;
        }
        difference = difference.max(d);
        scale = scale.max(r.abs());
    }
    if difference == 0.0 {
        0.0
    } else {
        difference / scale
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs of SplitMix64 from seed 0, as its authors' reference code
    /// (and every port of it) gives them.
    #[test]
    fn splitmix64_gives_the_reference_sequence() {
        let mut rng = SplitMix64(0);
        assert_eq!(rng.next_u64(), 0xE220_A839_7B1D_CDAF);
        assert_eq!(rng.next_u64(), 0x6E78_9E6A_A1B9_65F4);
        assert_eq!(rng.next_u64(), 0x06C4_5D18_8009_454F);
    }

    #[test]
    fn draws_stay_in_their_ranges() {
        let mut rng = SplitMix64(7);
        for _ in 0..1000 {
            let x = rng.uniform(-0.5, 2.0);
            assert!((-0.5..2.0).contains(&x));
            assert!(rng.below(3) < 3);
        }
        assert_eq!(rng.below(0), 0);
        let [q, qd, qdd] = rng.state::<2>(&[JointKind::Revolute, JointKind::Prismatic], (0.3, 1.3));
        assert!(q[0].abs() <= core::f64::consts::PI && (0.3..1.3).contains(&q[1]));
        assert!(qd.iter().chain(qdd.iter()).all(|x| x.abs() <= 2.0));
    }

    #[test]
    fn relative_error_is_the_largest_difference_over_the_largest_reference() {
        assert_eq!(relative_error(&[1.0, 2.5], &[1.0, 2.0], 0.0), 0.5 / 2.0);
        assert_eq!(relative_error(&[0.1], &[0.0], 1.0), 0.1);
        assert_eq!(relative_error(&[0.0, 0.0], &[0.0, 0.0], 0.0), 0.0);
        assert_eq!(relative_error(&[1e-9], &[0.0], 0.0), f64::INFINITY);
        assert_eq!(relative_error(&[f64::NAN], &[1.0], 1.0), f64::INFINITY);
        assert_eq!(
            relative_error(&[f64::INFINITY], &[f64::INFINITY], 1.0),
            f64::INFINITY
        );
    }
}
