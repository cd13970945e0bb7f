//! Every kind of bad input to `dynamics!` is a compile error that points at the
//! offending token and says what was expected: one file per case in `tests/ui/`, the
//! compiler's expected output beside it (`.stderr`, as rendered by rustc).
//!
//! This is trybuild's approach with one difference that matters here: the cases are
//! checked as binaries of a crate laid out under `target/fixtures/dyngen-ui/` that
//! builds into the workspace's own target directory with the workspace's profiles, so
//! they reuse the already-built dyngen-macros and Symbolica. (trybuild builds in a
//! directory of its own with other flags, i.e. compiles Symbolica once more, and its
//! dependencies change the host features of `syn`, which would rebuild Symbolica in
//! the workspace too.) The cases that derive (the budget ones) take dyngen's Symbolica
//! lock like any build.
//!
//! After a deliberate change of a message, regenerate the snapshots with
//! `DYNGEN_UI=overwrite cargo test -p dyngen-tests --test compile_fail` and review
//! the diff. A case without a snapshot fails and leaves its output in
//! `target/fixtures/dyngen-ui/wip/`.

#[path = "../fixtures/harness.rs"]
mod harness;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The `.rs` cases in `tests/ui/`, sorted.
fn cases() -> Vec<PathBuf> {
    let dir = harness::workspace().join("tests/ui");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("tests/ui")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "rs"))
        .collect();
    v.sort();
    v
}

fn stem(p: &Path) -> String {
    p.file_stem().expect("stem").to_string_lossy().into_owned()
}

/// What rustc said about each case (rendered, workspace paths made relative), and
/// whether it reported an error.
fn check_all(cases: &[PathBuf]) -> BTreeMap<String, (String, bool)> {
    let ws = harness::workspace();
    let mut manifest = String::from(
        "[package]\nname = \"dyngen-ui\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\nautobins = false\n\n\
         [dependencies]\ndyngen = { path = \"{workspace}/dyngen\" }\ndyngen-macros = { path = \"{workspace}/dyngen-macros\" }\n",
    );
    for c in cases {
        manifest.push_str(&format!(
            "\n[[bin]]\nname = \"{}\"\npath = \"{}\"\ntest = false\ndoc = false\n",
            stem(c),
            c.display()
        ));
    }
    // The URDF files the cases read (`urdf: "urdf/<file>"`, relative to the crate).
    let urdf: Vec<(String, String)> = std::fs::read_dir(ws.join("tests/ui/urdf"))
        .expect("tests/ui/urdf")
        .map(|e| e.expect("entry").path())
        .map(|p| {
            let name = format!("urdf/{}", p.file_name().expect("name").to_string_lossy());
            (name, std::fs::read_to_string(&p).expect("urdf"))
        })
        .collect();
    let files: Vec<(&str, String)> = urdf.iter().map(|(n, t)| (n.as_str(), t.clone())).collect();
    let dir = harness::write_crate("dyngen-ui", &manifest, &files);
    let out = harness::cargo(&dir)
        .args([
            "check",
            "--bins",
            "--keep-going",
            "--quiet",
            "--color=never",
            "--message-format=json",
        ])
        .output()
        .expect("cargo runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let mut found: BTreeMap<String, (String, bool)> = BTreeMap::new();
    let by_path: BTreeMap<String, String> = cases
        .iter()
        .map(|c| (c.display().to_string(), stem(c)))
        .collect();
    let prefix = format!("{}/", ws.display());
    for line in stdout.lines() {
        let Ok(msg) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        if msg["reason"] != "compiler-message" {
            continue;
        }
        let Some(name) = msg["target"]["src_path"]
            .as_str()
            .and_then(|p| by_path.get(p))
        else {
            continue;
        };
        let m = &msg["message"];
        let level = m["level"].as_str().unwrap_or("");
        let text = m["message"].as_str().unwrap_or("");
        if level == "failure-note" || text.starts_with("aborting due to") {
            continue;
        }
        let rendered = m["rendered"].as_str().unwrap_or("").replace(&prefix, "");
        let entry = found.entry(name.clone()).or_default();
        entry.0.push_str(&rendered);
        entry.1 |= level == "error";
    }
    assert!(
        !found.is_empty() || cases.is_empty(),
        "cargo check of the cases produced no diagnostics:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    found
}

#[test]
fn ui() {
    let start = std::time::Instant::now();
    let cases = cases();
    assert!(cases.len() >= 40, "tests/ui has {} cases", cases.len());
    let found = check_all(&cases);
    let overwrite = std::env::var("DYNGEN_UI").is_ok_and(|v| v == "overwrite");
    let wip = harness::fixture_dir("dyngen-ui").join("wip");
    let mut failures = Vec::new();
    for c in &cases {
        let name = stem(c);
        let (actual, failed) = found.get(&name).cloned().unwrap_or_default();
        if !failed {
            failures.push(format!(
                "{name}: compiled without an error, expected a compile error\n{actual}"
            ));
            continue;
        }
        let snapshot = c.with_extension("stderr");
        if overwrite {
            harness::write_if_changed(&snapshot, &actual);
            continue;
        }
        match std::fs::read_to_string(&snapshot) {
            Ok(expected) if expected == actual => {}
            Ok(expected) => failures.push(format!(
                "{name}: the compiler's output differs from {}\n--- expected\n{expected}\n--- actual\n{actual}",
                snapshot.display()
            )),
            Err(_) => {
                std::fs::create_dir_all(&wip).expect("wip dir");
                std::fs::write(wip.join(format!("{name}.stderr")), &actual).expect("wip");
                failures.push(format!(
                    "{name}: no snapshot {}; the output is in {}\n{actual}",
                    snapshot.display(),
                    wip.display()
                ));
            }
        }
    }
    eprintln!(
        "compile_fail: {} cases checked in {:.1} s",
        cases.len(),
        start.elapsed().as_secs_f64()
    );
    assert!(
        failures.is_empty(),
        "{} of {} cases failed:\n\n{}",
        failures.len(),
        cases.len(),
        failures.join("\n\n")
    );
}

// The published PUMA 560 link 1 (m = 0, I = diag(0, 0.35, 0)) violates the triangle
// inequality; `unchecked: inertia` takes it as given (tests/ui/inertia_triangle.rs is
// the same link without it, and fails).
dyngen_macros::dynamics! {
    robot PumaLink1 {
        gravity: [0, 0, -9.81],
        joints: [revolute { theta: q1, d: 0.67183, a: 0, alpha: 90deg }],
        links: [{ mass: 0, com: [0, 0, 0], inertia: diag(0, 0.35, 0), unchecked: inertia }],
    }
}

#[test]
fn unchecked_inertia_is_taken_as_given() {
    let a = PumaLink1::coefficients(&PumaLink1Params {});
    let q = dyngen::nalgebra::SVector::<f64, 1>::new(0.3);
    // Joint 1 turns about z0 = y1 (α = 90°): M = I_yy of link 1.
    let m = PumaLink1::mass_matrix(&q, &a)[(0, 0)];
    assert!((m - 0.35).abs() < 1e-15, "M = {m}");
}
