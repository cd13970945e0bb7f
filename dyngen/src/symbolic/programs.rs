//! The choice of programs: for each generated function, its customised Newton–Euler
//! program ([`newton_euler`]) or the program [`optimize`] makes of its expanded closed
//! form ([`expansion`](super::expansion)), whichever is smaller, and the expanded one alone where the
//! Newton–Euler form does not apply (parameters inside sines and cosines).

use super::expansion::Expanded;
use super::optimize::{self, Program};
use super::ring::{Layout, Poly};
use super::setup::Setup;
use super::timing::lap;
use super::{newton_euler, DerivativePrograms, DeriveError, InverseDynamics, Programs};

/// The programs of the generated functions in the stage-2 ring `l2`, from the dynamic
/// coefficients (the first `k_dynamics` enter τ) and the expanded closed forms.
pub fn programs(
    setup: &Setup,
    l2: &Layout,
    coefficients: &[Poly],
    k_dynamics: usize,
    expanded: &Expanded,
) -> Result<Programs, DeriveError> {
    // τ, c and g also as customised Newton–Euler programs; the smaller form is emitted.
    let dyn_coefficients = &coefficients[..k_dynamics];
    let ne = newton_euler_terms(setup, dyn_coefficients, l2.tail);
    lap("Newton–Euler programs");
    let inverse_dynamics = inverse_dynamics_program(l2, ne.tau, expanded)?;
    let mass_program = mass_matrix_program(setup, l2, dyn_coefficients, &expanded.mass)?;
    let coriolis_program = ne_or_expanded(
        l2,
        newton_euler::matrix_program(setup, dyn_coefficients, l2.tail, true),
        &expanded.coriolis,
    )?;
    lap("C program");
    let forward = newton_euler::forward_program(setup, dyn_coefficients, l2.tail);
    lap("M and C q̇ + g program");
    let nonlinear_effects = match ne.nonlinear_effects {
        Some(p) => p,
        None => optimize::program(l2, &expanded.nonlinear_effects())?,
    };
    // The joint program only where it saves operations over the two apart.
    let forward = forward.filter(|f| f.size() < mass_program.size() + nonlinear_effects.size());
    let programs = Programs {
        mass: mass_program,
        coriolis: coriolis_program,
        // The Newton–Euler C q̇ is far smaller wherever it applies: the expanded one is
        // built only where it does not.
        coriolis_vector: match ne.coriolis_vector {
            Some(p) => p,
            None => optimize::program(l2, &expanded.coriolis_vector)?,
        },
        gravity: smaller(optimize::program(l2, &expanded.gravity)?, ne.gravity),
        nonlinear_effects,
        inverse_dynamics,
        regressor: newton_euler::regressor_program(setup, dyn_coefficients, coefficients.len()),
        forward,
        derivatives: None,
    };
    lap("c, g programs");
    if !setup.derivatives {
        return Ok(programs);
    }
    let derivatives = derivative_programs(setup, l2, dyn_coefficients, expanded)?;
    lap("derivative programs");
    Ok(Programs {
        derivatives: Some(derivatives),
        ..programs
    })
}

/// ∂τ/∂(q, q̇) with τ, and ∂g/∂q: by differentiation of the Newton–Euler programs'
/// graphs ([`newton_euler::derivatives_program`]), or where that form does not apply
/// from the expanded entries, differentiated and optimised.
fn derivative_programs(
    setup: &Setup,
    l2: &Layout,
    dyn_coefficients: &[Poly],
    expanded: &Expanded,
) -> Result<DerivativePrograms, DeriveError> {
    let inverse = match newton_euler::derivatives_program(setup, dyn_coefficients, l2.tail) {
        Some(p) => p,
        None => optimize::program(l2, &expanded.tau_jacobians(l2))?,
    };
    let hessian = expanded.gravity_jacobian(l2);
    let gravity = ne_or_expanded(
        l2,
        newton_euler::gravity_derivative_program(setup, dyn_coefficients, l2.tail),
        &hessian,
    )?;
    Ok(DerivativePrograms { inverse, gravity })
}

/// τ, c = C q̇, g and c + g as customised Newton–Euler programs; `None` where that
/// form does not apply.
struct NewtonEulerTerms {
    tau: Option<Program>,
    coriolis_vector: Option<Program>,
    gravity: Option<Program>,
    nonlinear_effects: Option<Program>,
}

/// The recursive Newton–Euler programs of τ, c, g and c + g (velocity, acceleration
/// and gravity terms selected), in the dynamic coefficients.
fn newton_euler_terms(
    setup: &Setup,
    dyn_coefficients: &[Poly],
    a_start: usize,
) -> NewtonEulerTerms {
    let ne = |velocity, acceleration, gravity| {
        let terms = newton_euler::Terms {
            velocity,
            acceleration,
            gravity,
        };
        newton_euler::program(setup, dyn_coefficients, a_start, terms)
    };
    NewtonEulerTerms {
        tau: ne(true, true, true),
        coriolis_vector: ne(true, false, false),
        gravity: ne(false, false, true),
        nonlinear_effects: ne(true, false, true),
    }
}

/// The Newton–Euler program where it has fewer operations than the expanded one.
fn smaller(expanded: Program, ne: Option<Program>) -> Program {
    match ne {
        Some(p) if p.size() < expanded.size() => p,
        _ => expanded,
    }
}

/// The Newton–Euler (or composite) program of a matrix, or the expanded one if smaller.
///
/// Symbolica's optimisation of an expanded matrix (M, C) is the slow part of the
/// build for large arms, and its result takes about one operation per expanded term
/// (0.8 to 1.7 over the robots of the repository): where the other program needs
/// under 0.6 operations per term, the expanded one is not built (a choice of speed
/// only: both programs are exact).
fn ne_or_expanded(
    l2: &Layout,
    ne: Option<Program>,
    expanded: &[Poly],
) -> Result<Program, DeriveError> {
    let terms: usize = expanded.iter().map(|p| p.nterms()).sum();
    match ne {
        Some(p) if 10 * p.size() < 6 * terms => Ok(p),
        ne => Ok(smaller(optimize::program(l2, expanded)?, ne)),
    }
}

/// Inverse dynamics without friction: the Newton–Euler τ where that form applies, else
/// M's upper triangle, c and g expanded, for `emit` to assemble τ = M q̈ + c + g.
fn inverse_dynamics_program(
    l2: &Layout,
    ne_tau: Option<Program>,
    expanded: &Expanded,
) -> Result<InverseDynamics, DeriveError> {
    Ok(match ne_tau {
        Some(p) => InverseDynamics::Direct(p),
        None => InverseDynamics::Parts(optimize::program(l2, &expanded.tau_parts())?),
    })
}

/// M by composite rigid bodies, as ∂τ/∂q̈ or expanded, whichever is smallest.
fn mass_matrix_program(
    setup: &Setup,
    l2: &Layout,
    dyn_coefficients: &[Poly],
    mass: &[Poly],
) -> Result<Program, DeriveError> {
    let composite = newton_euler::mass_program(setup, dyn_coefficients, l2.tail);
    lap("M by composite rigid bodies");
    let by_derivative = newton_euler::matrix_program(setup, dyn_coefficients, l2.tail, false);
    let ne_mass = match (composite, by_derivative) {
        (Some(x), Some(y)) => Some(smaller(x, Some(y))),
        (x, y) => x.or(y),
    };
    let mass_program = ne_or_expanded(l2, ne_mass, mass)?;
    lap("M program");
    Ok(mass_program)
}
