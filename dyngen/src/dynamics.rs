//! The trait every generated model implements, so code (tests, simulators,
//! identification) can be written once for any arm.

use crate::linalg::{Ldlt, NotPositiveDefinite};
#[cfg(any(feature = "std", feature = "alloc"))]
use crate::model::Model;
use nalgebra::{RealField, SMatrix, SVector};

/// Closed-form dynamics of an N-joint arm with K dynamic coefficients a₁…a_K:
///
/// τ = M(q) q̈ + C(q, q̇) q̇ + g(q), every entry linear in a.
///
/// Implemented by the code `dyngen_macros::dynamics!` generates.
pub trait Dynamics<const N: usize, const K: usize> {
    /// The physical parameters: one `f64` per symbolic parameter of the model.
    type Params;

    /// The model's name.
    const NAME: &'static str;
    /// The coefficient names, `a1` … `aK`.
    const COEFFICIENT_NAMES: [&'static str; K];
    /// Each coefficient's defining expression in the physical parameters, as text.
    const COEFFICIENT_EXPRESSIONS: [&'static str; K];

    /// The dynamic coefficients a(π) for physical parameters π.
    fn coefficients(params: &Self::Params) -> SVector<f64, K>;
    /// The joint-space inertia matrix M(q).
    fn mass_matrix(q: &SVector<f64, N>, a: &SVector<f64, K>) -> SMatrix<f64, N, N>;
    /// The Coriolis/centrifugal matrix from the Christoffel symbols of M (Ṁ − 2C is
    /// skew-symmetric).
    fn coriolis_matrix(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        a: &SVector<f64, K>,
    ) -> SMatrix<f64, N, N>;
    /// c(q, q̇) = C(q, q̇) q̇.
    fn coriolis_vector(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        a: &SVector<f64, K>,
    ) -> SVector<f64, N>;
    /// The gravity vector g(q) = ∂U/∂q.
    fn gravity(q: &SVector<f64, N>, a: &SVector<f64, K>) -> SVector<f64, N>;
    /// The nonlinear effects C(q, q̇) q̇ + g(q) (no friction): τ for q̈ = 0 without
    /// friction, the bias of computed-torque control. Generated code computes it in
    /// one program; the default adds the two functions.
    fn nonlinear_effects(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        a: &SVector<f64, K>,
    ) -> SVector<f64, N> {
        Self::coriolis_vector(q, qd, a) + Self::gravity(q, a)
    }
    /// τ = M(q) q̈ + C(q, q̇) q̇ + g(q).
    fn inverse_dynamics(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        a: &SVector<f64, K>,
    ) -> SVector<f64, N>;
    /// The same robot as a numeric [`Model`], for [`crate::numeric`] (with `std` or
    /// `alloc`).
    #[cfg(any(feature = "std", feature = "alloc"))]
    fn model(params: &Self::Params) -> Model;
    /// Joint friction F_v q̇ + F_c sign(q̇) (zero where the description models none).
    fn friction(qd: &SVector<f64, N>, a: &SVector<f64, K>) -> SVector<f64, N>;
    /// Kinetic energy T = ½ q̇ᵀ M(q) q̇.
    fn kinetic_energy(q: &SVector<f64, N>, qd: &SVector<f64, N>, a: &SVector<f64, K>) -> f64;
    /// Potential energy U(q), up to a constant.
    fn potential_energy(q: &SVector<f64, N>, a: &SVector<f64, K>) -> f64;
    /// The regressor Y(q, q̇, q̈) with τ = Y a.
    fn regressor(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
    ) -> SMatrix<f64, N, K>;
    /// Forward dynamics q̈ = M⁻¹ (τ − C q̇ − g − friction), by an LDLᵀ solve.
    fn forward_dynamics(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        a: &SVector<f64, K>,
    ) -> Result<SVector<f64, N>, NotPositiveDefinite> {
        let zero = SVector::<f64, N>::zeros();
        let bias = Self::inverse_dynamics(q, qd, &zero, a);
        crate::linalg::solve_ldlt(&Self::mass_matrix(q, a), &(tau - bias))
    }
}

/// q̈ and its derivatives at (q, q̇, τ), from [`Derivatives::forward_dynamics_derivatives`].
/// Jacobians are row-major in meaning: entry (i, j) is ∂q̈_i/∂x_j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardDerivatives<T, const N: usize> {
    /// q̈ = M⁻¹ (τ − C q̇ − g − friction).
    pub qdd: SVector<T, N>,
    /// ∂q̈/∂q = −M⁻¹ ∂τ/∂q at (q, q̇, q̈).
    pub dqdd_dq: SMatrix<T, N, N>,
    /// ∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇ at (q, q̇, q̈).
    pub dqdd_dqd: SMatrix<T, N, N>,
    /// ∂q̈/∂τ = M⁻¹.
    pub dqdd_dtau: SMatrix<T, N, N>,
}

impl<T: RealField + Copy, const N: usize> ForwardDerivatives<T, N> {
    /// From M's factorisation, q̈, and ∂τ/∂q, ∂τ/∂q̇ at (q, q̇, q̈): differentiating
    /// τ(q, q̇, q̈(q, q̇, τ)) = τ gives ∂τ/∂x + M ∂q̈/∂x = 0 for x = q, q̇ and M ∂q̈/∂τ = 1.
    pub fn from_inverse(
        m: &Ldlt<T, N>,
        qdd: SVector<T, N>,
        dtau_dq: &SMatrix<T, N, N>,
        dtau_dqd: &SMatrix<T, N, N>,
    ) -> Self {
        let inverse = m.inverse();
        ForwardDerivatives {
            qdd,
            dqdd_dq: -(inverse * dtau_dq),
            dqdd_dqd: -(inverse * dtau_dqd),
            dqdd_dtau: inverse,
        }
    }
}

/// The first derivatives of the dynamics, for optimal control (DDP/iLQR, collocation),
/// estimation and calibration. Implemented by the models whose `dynamics!` block has
/// `derivatives: true` (opt-in: the derivative code adds build time).
///
/// Friction enters as modelled: ∂(F_v q̇ + F_c sign q̇)/∂q̇ = F_v (sign's derivative taken
/// as 0, also at q̇ = 0).
pub trait Derivatives<const N: usize, const K: usize>: Dynamics<N, K> {
    /// (∂τ/∂q, ∂τ/∂q̇) at (q, q̇, q̈); ∂τ/∂q̈ is M(q).
    fn inverse_dynamics_derivatives(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        a: &SVector<f64, K>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>);
    /// (τ, ∂τ/∂q, ∂τ/∂q̇) at (q, q̇, q̈), sharing their work. The default calls the two
    /// functions.
    fn inverse_dynamics_with_derivatives(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        qdd: &SVector<f64, N>,
        a: &SVector<f64, K>,
    ) -> (SVector<f64, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>) {
        let (dq, dqd) = Self::inverse_dynamics_derivatives(q, qd, qdd, a);
        (Self::inverse_dynamics(q, qd, qdd, a), dq, dqd)
    }
    /// ∂g/∂q, the Hessian of the potential energy (symmetric).
    fn gravity_derivative(q: &SVector<f64, N>, a: &SVector<f64, K>) -> SMatrix<f64, N, N>;
    /// q̈ and ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ at (q, q̇, τ); an error when M is not positive
    /// definite for these numbers. The default factors M once and solves with it.
    fn forward_dynamics_derivatives(
        q: &SVector<f64, N>,
        qd: &SVector<f64, N>,
        tau: &SVector<f64, N>,
        a: &SVector<f64, K>,
    ) -> Result<ForwardDerivatives<f64, N>, NotPositiveDefinite> {
        let m = Ldlt::new(&Self::mass_matrix(q, a))?;
        let bias = Self::inverse_dynamics(q, qd, &SVector::zeros(), a);
        let qdd = m.solve(&(tau - bias));
        let (dq, dqd) = Self::inverse_dynamics_derivatives(q, qd, &qdd, a);
        Ok(ForwardDerivatives::from_inverse(&m, qdd, &dq, &dqd))
    }
}
