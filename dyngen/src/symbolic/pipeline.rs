//! The derivation as the list of its steps, from a [`RobotSpec`] to a [`Derivation`]:
//! setup, the expanded closed forms, the programs, the build-time check; run in the
//! Symbolica session and bounded by the [`Budget`].

use super::budget::{self, Budget};
use super::ring::{plain, plain_all};
use super::spec::RobotSpec;
use super::timing::{self, lap, Phase};
use super::{expansion, programs, session, setup, verify, Derivation, DeriveError};
use std::time::{Duration, Instant};

/// Derives the model, serialised through [`session::with_symbolica_for`] and bounded
/// by `budget`.
pub fn derive(spec: &RobotSpec, budget: Budget) -> Result<Derivation, DeriveError> {
    let owned = spec.clone();
    let progress = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
    let report = progress.clone();
    let limit = Duration::try_from_secs_f64(budget.max_seconds).unwrap_or(Duration::MAX);
    let backstop = limit.saturating_add(Duration::from_secs(5).max(limit / 10));
    let out = session::with_symbolica_for(
        move || {
            budget::RUNNING.with(|r| *r.borrow_mut() = Some((Instant::now(), report)));
            derive_unlocked(&owned, budget)
        },
        Some(backstop),
    );
    let out = match out {
        Ok(result) => result,
        Err(session::SessionError::OutOfTime(_)) => {
            let last = progress.lock().map(|s| s.clone()).unwrap_or_default();
            Err(DeriveError::TooLarge(format!(
                "the time budget of {} s ran out {}; {}",
                budget.max_seconds,
                if last.is_empty() {
                    "before the kinetic energy was complete".to_string()
                } else {
                    format!("in the step after {last}")
                },
                budget::TIME_HINT
            )))
        }
        Err(e) => Err(DeriveError::Session(e.to_string())),
    };
    // A derivation that outgrew its budget says which constant angles made it large.
    out.map_err(|e| match e {
        DeriveError::TooLarge(m) => DeriveError::TooLarge(m + budget::snap_advice(spec).as_str()),
        e => e,
    })
}

/// The derivation itself, as the list of its steps; each step's time goes to stderr
/// with `DYNGEN_TIMING` ([`timing`]). Must run inside the Symbolica session.
fn derive_unlocked(spec: &RobotSpec, budget: Budget) -> Result<Derivation, DeriveError> {
    let start = Instant::now();
    let setup = setup::setup(spec)?;
    let l = &setup.layout;
    let _timed = timing::begin(Phase::Derivation);
    // Stage 1, in the model's parameters: T and U, and from them M, g; friction.
    let lagrangian = expansion::lagrangian(&setup, &budget)?;
    // The dynamic coefficients a_k; every entry linear in them (stage 2).
    let (rg, k_dynamics) = expansion::regrouped(l, lagrangian, &budget)?;
    let l2 = l.in_coefficients(rg.coefficients.len());
    let expanded = expansion::in_coefficients(&l2, &rg, &budget)?;
    // The coefficients' definitions: polynomials in the tail alone.
    let coefficients = rg
        .coefficients
        .iter()
        .map(|c| l.plain_in_tail(c))
        .collect::<Result<Vec<_>, _>>()?;
    // The generated functions: Newton–Euler or expanded closed forms.
    let programs = programs::programs(&setup, &l2, &rg.coefficients, k_dynamics, &expanded)?;
    let derivation = Derivation {
        spec: spec.clone(),
        kinds: l.kinds.clone(),
        params: spec.parameters(),
        tail: setup.tail.clone(),
        coefficients,
        mass: plain_all(&expanded.mass)?,
        coriolis: plain_all(&expanded.coriolis)?,
        coriolis_vector: plain_all(&expanded.coriolis_vector)?,
        gravity: plain_all(&expanded.gravity)?,
        friction: plain_all(&expanded.friction)?,
        tau: plain_all(&expanded.tau)?,
        kinetic: plain(&expanded.kinetic)?,
        potential: plain(&expanded.potential)?,
        k_dynamics,
        seconds: start.elapsed().as_secs_f64(),
        programs,
    };
    verify::verify(&derivation)?;
    lap("build-time check");
    Ok(derivation)
}
