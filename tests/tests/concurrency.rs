//! Parallel builds and the Symbolica allowance (one Symbolica thread per OS user).
//!
//! `tests/fixtures/concurrency/` is a workspace of two independent crates that both
//! use `dynamics!`; it is built here with `cargo build -j2` several times (its sources
//! touched before each run, so both macros expand again, in two rustc processes at
//! once) and its doctests with `cargo test --doc`: no build may ever hit Symbolica's
//! restricted-mode abort. Then, while this test holds dyngen's lock itself, a build
//! must say once that it waits and for whom, and give up after `DYNGEN_LOCK_TIMEOUT`
//! with an actionable message. The derivation cache is off for these builds
//! (`DYNGEN_CACHE=off`); tests/tests/cache.rs tests it.
//!
//! The fixture builds into the workspace's target directory with the workspace's
//! profiles and lock file (tests/fixtures/harness.rs), so it reuses the built
//! dyngen-macros and Symbolica; a run takes some 20–40 s on two cores.

#[path = "../fixtures/harness.rs"]
mod harness;

use std::io::Write;
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The two tests must not overlap: one holds the lock the other's builds need.
static SERIAL: Mutex<()> = Mutex::new(());

const ABORT: &str = "Cannot start another restricted Symbolica thread";

/// dyngen's per-user lock file in the temporary directory `tmp`: the same rule as
/// `dyngen::symbolic::session::lock_path` (which a test binary cannot call without
/// linking Symbolica); the build's waiting message names the path, and the test checks
/// that it is this one.
fn lock_path(tmp: &std::path::Path) -> PathBuf {
    #[cfg(unix)]
    let uid = {
        use std::os::unix::fs::MetadataExt;
        std::fs::metadata("/proc/self")
            .ok()
            .map(|m| m.uid().to_string())
    };
    #[cfg(not(unix))]
    let uid: Option<String> = None;
    let user = uid
        .or_else(|| std::env::var("USER").ok())
        .unwrap_or_else(|| "user".into());
    tmp.join(format!("dyngen-symbolica-{user}.lock"))
}

/// `cargo` for the fixture, with the derivation cache off: every build here must
/// really derive (and so take the Symbolica allowance), not read a cached expansion.
fn cargo(dir: &std::path::Path) -> std::process::Command {
    let mut c = harness::cargo(dir);
    c.env("DYNGEN_CACHE", "off");
    c
}

fn run(cmd: &mut std::process::Command) -> (bool, String, f64) {
    let start = Instant::now();
    let out = cmd.output().expect("cargo runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
        start.elapsed().as_secs_f64(),
    )
}

#[test]
fn parallel_builds_share_the_allowance() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let start = Instant::now();
    let dir = harness::copy_fixture("concurrency");
    let mut waits = 0;
    let mut times = Vec::new();
    for round in 1..=4 {
        harness::touch(&dir.join("arm_a/src/lib.rs"));
        harness::touch(&dir.join("arm_b/src/lib.rs"));
        let (ok, stderr, secs) = run(cargo(&dir)
            .args(["build", "-j2", "--color=never"])
            .env("DYNGEN_TIMING", "1"));
        assert!(
            !stderr.contains(ABORT),
            "round {round}: Symbolica aborted:\n{stderr}"
        );
        assert!(ok, "round {round}: the build failed:\n{stderr}");
        for arm in ["ArmA", "ArmB"] {
            assert_eq!(
                stderr.matches(&format!("dyngen: derived {arm} ")).count(),
                1,
                "round {round}: {arm} was not derived once:\n{stderr}"
            );
        }
        waits += stderr
            .matches("dyngen: waiting for the Symbolica allowance")
            .count();
        times.push(secs);
    }
    // Doctests: rustdoc compiles a crate's doctests in parallel.
    let (ok, stderr, doc_secs) = run(cargo(&dir).args(["test", "--doc", "-j2", "--color=never"]));
    assert!(
        !stderr.contains(ABORT),
        "doctests: Symbolica aborted:\n{stderr}"
    );
    assert!(ok, "doctests failed:\n{stderr}");
    eprintln!(
        "concurrency: 4 parallel builds in {} s (a build waited for the allowance {waits} times), \
         doctests in {doc_secs:.1} s, {:.1} s in all",
        times
            .iter()
            .map(|t| format!("{t:.1}"))
            .collect::<Vec<_>>()
            .join(" + "),
        start.elapsed().as_secs_f64()
    );
}

#[test]
fn a_held_allowance_is_reported_and_times_out() {
    let _serial = SERIAL.lock().unwrap_or_else(|e| e.into_inner());
    let dir = harness::copy_fixture("concurrency");
    // Build the dependencies first, so the timed build below only expands the macro.
    let (ok, stderr, _) = run(cargo(&dir).args(["build", "-p", "arm_a", "--color=never"]));
    assert!(ok, "{stderr}");

    // The build below runs with its own TMPDIR, so the lock this test holds is a
    // private one: holding the real one while waiting for cargo's own lock on the
    // target directory deadlocks with any other build there that waits for the real
    // one (until DYNGEN_LOCK_TIMEOUT), as seen with several worktrees sharing a
    // target directory. The build gives up before it could start Symbolica.
    let tmp = harness::fixture_dir("concurrency-tmp");
    std::fs::create_dir_all(&tmp).expect("temporary directory");
    let path = lock_path(&tmp);
    let mut lock = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .create(true)
        .truncate(false)
        .open(&path)
        .expect("open the lock file");
    lock.lock().expect("take the lock");
    let pid = std::process::id();
    lock.set_len(0).expect("truncate");
    write!(lock, "{pid}").expect("write pid");
    lock.flush().expect("flush");

    harness::touch(&dir.join("arm_a/src/lib.rs"));
    let (ok, stderr, secs) = run(cargo(&dir)
        .args(["build", "-p", "arm_a", "--color=never"])
        .env("DYNGEN_LOCK_TIMEOUT", "2")
        .env("TMPDIR", &tmp));
    lock.unlock().expect("unlock");
    drop(lock);

    assert!(!ok, "the build should have given up:\n{stderr}");
    let waiting = format!(
        "dyngen: waiting for the Symbolica allowance ({}, held by pid {pid}); giving up after 2 s",
        path.display()
    );
    assert_eq!(
        stderr.matches(&waiting).count(),
        1,
        "expected the waiting message once:\n{stderr}"
    );
    let gave_up = format!(
        "waited 2 s for the Symbolica allowance (lock {}, held by pid {pid})",
        path.display()
    );
    assert!(stderr.contains(&gave_up), "expected `{gave_up}`:\n{stderr}");
    assert!(
        stderr.contains("raise DYNGEN_LOCK_TIMEOUT"),
        "the message should say what to do:\n{stderr}"
    );
    assert!(
        Duration::from_secs_f64(secs) < Duration::from_secs(120),
        "took {secs:.1} s"
    );
    eprintln!("concurrency: the held lock was reported and the build gave up after {secs:.1} s");

    // With the lock free again, the same build succeeds.
    harness::touch(&dir.join("arm_a/src/lib.rs"));
    let (ok, stderr, _) = run(cargo(&dir).args(["build", "-p", "arm_a", "--color=never"]));
    assert!(ok, "{stderr}");
}
