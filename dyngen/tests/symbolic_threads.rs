//! Symbolica linked into a test binary: derivations from several threads at once never
//! hit Symbolica's restricted-mode abort ("Cannot start another restricted Symbolica
//! thread ..." would kill this whole process), and the watchdog backstop of
//! `session::with_symbolica_for` gives up on overlong work while keeping the lock until
//! the worker has ended.
//!
//! Symbolica is built for the target here (optimised, as `[profile.*.package.symbolica]` says); the models are kept small.
//! Run with `cargo test -p dyngen --features symbolic --test symbolic_threads` (in CI).

use dyngen::symbolic::{self, session, Budget, Derivation, DeriveError};
use std::time::{Duration, Instant};

const PLANAR_2R: &str = "
    robot Planar2R {
        gravity: [0, -g0, 0],
        joints: [
            revolute { theta: q1, d: 0, a: l1, alpha: 0 },
            revolute { theta: q2, d: 0, a: l2, alpha: 0 },
        ],
        links: [
            { mass: m1, com: [d1 - l1, 0, 0], inertia: diag(Ixx1, Iyy1, Izz1) },
            { mass: m2, com: [d2 - l2, 0, 0], inertia: diag(Ixx2, Iyy2, Izz2) },
        ],
    }";

const PENDULUM: &str = "
    robot Pendulum {
        gravity: [0, -g0, 0],
        joints: [revolute { theta: q1, d: 0, a: l, alpha: 0 }],
        links: [{ mass: m, com: [0, 0, 0], inertia: diag(0, 0, 0) }],
    }";

fn derive(text: &str) -> Result<Derivation, DeriveError> {
    let spec = dyngen::syntax::parse_str(text)
        .expect("valid description")
        .spec;
    symbolic::derive(&spec, Budget::default())
}

/// The parts of a derivation that must not depend on which thread made it.
fn same(a: &Derivation, b: &Derivation) -> bool {
    a.params == b.params
        && a.coefficients == b.coefficients
        && a.mass == b.mass
        && a.coriolis == b.coriolis
        && a.gravity == b.gravity
        && a.tau == b.tau
        && a.potential == b.potential
}

#[test]
fn threads_derive_at_once() {
    let start = Instant::now();
    // Four threads on the 2R arm and two on a pendulum, all started together.
    let barrier = std::sync::Arc::new(std::sync::Barrier::new(6));
    let handles: Vec<_> = [
        PLANAR_2R, PLANAR_2R, PENDULUM, PLANAR_2R, PENDULUM, PLANAR_2R,
    ]
    .into_iter()
    .map(|text| {
        let barrier = barrier.clone();
        std::thread::spawn(move || {
            barrier.wait();
            (text, derive(text))
        })
    })
    .collect();
    let mut planar: Vec<Derivation> = Vec::new();
    let mut pendulum: Vec<Derivation> = Vec::new();
    for h in handles {
        let (text, d) = h.join().expect("a deriving thread panicked");
        let d = d.unwrap_or_else(|e| panic!("derivation failed: {e}"));
        if text == PLANAR_2R {
            planar.push(d);
        } else {
            pendulum.push(d);
        }
    }
    assert_eq!(planar.len(), 4);
    assert_eq!(pendulum.len(), 2);
    // The seed's 2R arm has exactly the five textbook groups (docs/derivation.md).
    assert_eq!(
        (planar[0].joint_count(), planar[0].coefficient_count()),
        (2, 5)
    );
    assert_eq!(pendulum[0].joint_count(), 1);
    assert!(
        planar.iter().all(|d| same(d, &planar[0])),
        "2R results differ"
    );
    assert!(
        pendulum.iter().all(|d| same(d, &pendulum[0])),
        "pendulum results differ"
    );
    assert!(!same(&planar[0], &pendulum[0]));
    eprintln!(
        "symbolic_threads: 6 derivations from 6 threads in {:.2} s",
        start.elapsed().as_secs_f64()
    );
}

/// Whether the per-user lock is free right now (a fresh open file description, so the
/// flock conflicts with one this process holds elsewhere).
fn lock_is_free() -> bool {
    let file = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(session::lock_path())
        .expect("open the lock file");
    match file.try_lock() {
        Ok(()) => {
            file.unlock().expect("unlock");
            true
        }
        Err(std::fs::TryLockError::WouldBlock) => false,
        Err(std::fs::TryLockError::Error(e)) => panic!("try_lock: {e}"),
    }
}

#[test]
fn the_watchdog_gives_up_and_keeps_the_lock_until_the_worker_ends() {
    let sleep = Duration::from_secs(3);
    let limit = Duration::from_millis(200);
    let (tx, rx) = std::sync::mpsc::channel::<Instant>();
    let out = session::with_symbolica_for(
        move || {
            // Tell the test when the work started (the lock may have been busy before).
            let _ = tx.send(Instant::now());
            std::thread::sleep(sleep);
            7
        },
        Some(limit),
    );
    let returned = Instant::now();
    let started = rx.recv().expect("the work started");
    match out {
        Err(session::SessionError::OutOfTime(t)) => assert_eq!(t, limit),
        other => panic!("expected OutOfTime, got {other:?}"),
    }
    let after = returned - started;
    assert!(
        after >= limit && after < sleep,
        "gave up after {after:?}, not between {limit:?} and {sleep:?}"
    );
    assert!(
        session::SessionError::OutOfTime(limit)
            .to_string()
            .contains("did not finish within"),
        "message"
    );
    // The worker still sleeps: its watcher holds the lock, so no second Symbolica
    // thread can start meanwhile.
    if Instant::now() < started + sleep - Duration::from_millis(500) {
        assert!(
            !lock_is_free(),
            "the lock was released while the worker runs"
        );
    }
    // The next session waits for the worker to end, then runs normally.
    let next = session::with_symbolica(|| 8).expect("the next session runs");
    assert_eq!(next, 8);
    assert!(
        Instant::now() >= started + sleep,
        "the next session ran before the timed-out worker had ended"
    );
    // And a real derivation works afterwards.
    let d = derive(PENDULUM).unwrap_or_else(|e| panic!("derivation after the watchdog: {e}"));
    assert_eq!(d.joint_count(), 1);
}
