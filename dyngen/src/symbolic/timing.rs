//! The wall time of each step of a derivation or an emission, one line a step on
//! stderr, where `DYNGEN_TIMING` is set.
//!
//! A phase is timed on the thread that runs it ([`begin`]); its steps call [`lap`]
//! where they end, so no timing argument runs through the steps' signatures. Without
//! `DYNGEN_TIMING`, or outside a timed phase, [`lap`] does nothing.

use std::cell::RefCell;
use std::time::Instant;

/// What a timed phase reports at each step.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    /// The derivation: the step's own time, `dyngen:   kinetic energy: 0.006 s`.
    Derivation,
    /// The emission: the time since the emission began,
    /// `dyngen:   emit, function bodies: 0.029 s`.
    Emission,
}

/// This thread's timed phase: what it reports, when it began, when its last step ended.
struct Clock {
    phase: Phase,
    start: Instant,
    last: Instant,
}

thread_local! {
    static CLOCK: RefCell<Option<Clock>> = const { RefCell::new(None) };
}

/// A timed phase; dropping it ends the phase (and resumes the one it interrupted).
#[must_use = "the phase ends when this is dropped"]
pub struct Timed {
    interrupted: Option<Clock>,
}

/// Times `phase` on this thread until the returned [`Timed`] is dropped, where
/// `DYNGEN_TIMING` is set (read here, once a phase).
pub fn begin(phase: Phase) -> Timed {
    let clock = std::env::var_os("DYNGEN_TIMING").map(|_| {
        let now = Instant::now();
        Clock {
            phase,
            start: now,
            last: now,
        }
    });
    Timed {
        interrupted: CLOCK.with(|c| c.replace(clock)),
    }
}

impl Drop for Timed {
    fn drop(&mut self) {
        let interrupted = self.interrupted.take();
        CLOCK.with(|c| *c.borrow_mut() = interrupted);
    }
}

/// The step `what` has ended: its line on stderr when the phase is timed.
pub fn lap(what: &str) {
    CLOCK.with(|c| {
        if let Some(clock) = c.borrow_mut().as_mut() {
            let now = Instant::now();
            match clock.phase {
                Phase::Derivation => eprintln!(
                    "dyngen:   {what}: {:.3} s",
                    (now - clock.last).as_secs_f64()
                ),
                Phase::Emission => eprintln!(
                    "dyngen:   emit, {what}: {:.3} s",
                    (now - clock.start).as_secs_f64()
                ),
            }
            // The next step starts after this line is written.
            clock.last = Instant::now();
        }
    });
}
