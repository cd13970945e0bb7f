//! The derivation cache, end to end: a small crate using `dynamics!` is built and run
//! again and again with its source touched (so the macro expands again each time),
//! with `DYNGEN_CACHE_DIR` pointing at a fresh directory.
//!
//! - The first build derives and writes one owner-only entry (0600, in a 0700
//!   directory); the next builds take the expansion from the cache (the macro says so
//!   with `DYNGEN_TIMING=1` and does not derive).
//! - A damaged entry (a flipped byte, a truncated file, a file others may read, a file
//!   of another user) is reported, ignored and replaced: the build derives again and the
//!   program's output is bit for bit the same as before.
//! - `DYNGEN_CACHE=off` derives despite a good entry; a cache directory others may
//!   enter is not used (and said so), and the build still succeeds.
//!
//! The program checks the generated τ against `dyngen::numeric` itself and prints the
//! bits of τ at fixed states, so equal outputs mean equal generated code behaviour.

#[path = "../fixtures/harness.rs"]
mod harness;

use std::path::{Path, PathBuf};

const MANIFEST: &str = "[package]\nname = \"dyngen-cache\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n\
     [dependencies]\ndyngen = { path = \"{workspace}/dyngen\" }\ndyngen-macros = { path = \"{workspace}/dyngen-macros\" }\n";

const MAIN: &str = r#"
dyngen_macros::dynamics! {
    /// DOC
    pub robot CacheArm {
        gravity: [0, 0, -g0],
        joints: [
            revolute { theta: q1, d: d1, a: 0,  alpha: 90deg },
            revolute { theta: q2, d: 0,  a: a2, alpha: 0 },
            revolute { theta: q3, d: 0,  a: a3, alpha: 0 },
        ],
    }
}

fn main() {
    use dyngen::nalgebra::SVector;
    let n = CacheArm::PARAMETER_NAMES.len();
    let values: Vec<f64> = (0..n).map(|i| 0.3 + 0.17 * i as f64).collect();
    let p = CacheArmParams::from_values(values.try_into().unwrap());
    let a = CacheArm::coefficients(&p);
    let model = CacheArm::model(&p);
    let mut worst: f64 = 0.0;
    for s in 0..5 {
        let f = |k: usize| ((s * 3 + k) as f64 * 0.7).sin();
        let q = SVector::<f64, 3>::from_fn(|i, _| 2.0 * f(i));
        let qd = SVector::<f64, 3>::from_fn(|i, _| f(i + 3));
        let qdd = SVector::<f64, 3>::from_fn(|i, _| f(i + 6));
        let tau = CacheArm::inverse_dynamics(&q, &qd, &qdd, &a);
        let reference = dyngen::numeric::inverse_dynamics(
            &model, q.as_slice(), qd.as_slice(), qdd.as_slice()).unwrap();
        let scale = reference.iter().fold(1.0f64, |m, x| m.max(x.abs()));
        for i in 0..3 {
            worst = worst.max((tau[i] - reference[i]).abs() / scale);
        }
        let bits: Vec<String> = tau.iter().map(|x| format!("{:016x}", x.to_bits())).collect();
        println!("tau {s}: {}", bits.join(" "));
    }
    println!("K = {}", CacheArm::K);
    if worst > 1e-10 {
        println!("MISMATCH against dyngen::numeric: {worst:e}");
        std::process::exit(1);
    }
    println!("agrees with dyngen::numeric ({worst:.1e})");
}
"#;

struct Run {
    ok: bool,
    stdout: String,
    stderr: String,
}

/// Touches the source (so the macro expands again) and builds and runs the program.
fn run(dir: &Path, cache: &Path, env: &[(&str, &str)]) -> Run {
    harness::touch(&dir.join("src/main.rs"));
    let mut c = harness::cargo(dir);
    c.args(["run", "--color=never"])
        .env("DYNGEN_TIMING", "1")
        .env("DYNGEN_CACHE_DIR", cache)
        .env_remove("DYNGEN_CACHE");
    for (k, v) in env {
        c.env(k, v);
    }
    let out = c.output().expect("cargo runs");
    // Only the program's own lines: cargo's stdout also carries what the compiler
    // printed there (Symbolica's licence banner, when it runs).
    let stdout: String = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.starts_with("tau ") || l.starts_with("K = ") || l.starts_with("agrees"))
        .map(|l| format!("{l}\n"))
        .collect();
    let r = Run {
        ok: out.status.success(),
        stdout,
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    };
    assert!(
        r.ok,
        "the build or the program failed:\n{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        r.stderr
    );
    assert!(
        r.stdout.contains("agrees with dyngen::numeric"),
        "{}",
        r.stdout
    );
    r
}

const DERIVED: &str = "dyngen: derived CacheArm ";

fn hit(path: &Path) -> String {
    format!("dyngen: CacheArm from the cache ({})", path.display())
}

fn ignored(path: &Path, why: &str) -> String {
    format!(
        "dyngen: ignored the cache entry {} for CacheArm: {why}",
        path.display()
    )
}

fn entries(cache: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(cache)
        .expect("the cache directory")
        .map(|e| e.expect("entry").path())
        .collect();
    v.sort();
    v
}

#[cfg(unix)]
fn mode(p: &Path) -> u32 {
    use std::os::unix::fs::PermissionsExt;
    std::fs::metadata(p).expect("metadata").permissions().mode() & 0o777
}

#[cfg(unix)]
fn set_mode(p: &Path, m: u32) {
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(p, std::fs::Permissions::from_mode(m)).expect("chmod");
}

/// Asserts that `r` derived (and said why it ignored the entry, when `why` is given),
/// printed `expected`, and left a good entry behind.
fn rederived(r: &Run, entry: &Path, why: Option<&str>, expected: &str) {
    if let Some(why) = why {
        let msg = ignored(entry, why);
        assert!(r.stderr.contains(&msg), "expected `{msg}`:\n{}", r.stderr);
    }
    assert_eq!(r.stderr.matches(DERIVED).count(), 1, "{}", r.stderr);
    assert!(!r.stderr.contains("from the cache"), "{}", r.stderr);
    assert_eq!(r.stdout, expected);
    #[cfg(unix)]
    assert_eq!(mode(entry), 0o600, "the rewritten entry is not owner-only");
}

#[test]
fn unchanged_input_is_not_derived_again_and_bad_entries_are_ignored() {
    let dir = harness::write_crate("dyngen-cache", MANIFEST, &[("src/main.rs", MAIN.into())]);
    let cache = harness::fixture_dir("dyngen-cache-dir");
    let _ = std::fs::remove_dir_all(&cache);

    // Cold: derives, writes one entry.
    let cold = run(&dir, &cache, &[]);
    assert_eq!(cold.stderr.matches(DERIVED).count(), 1, "{}", cold.stderr);
    let list = entries(&cache);
    assert_eq!(list.len(), 1, "{list:?}");
    let entry = list[0].clone();
    assert!(entry.extension().is_some_and(|e| e == "dgc"));
    #[cfg(unix)]
    {
        assert_eq!(mode(&cache), 0o700);
        assert_eq!(mode(&entry), 0o600);
    }
    let expected = cold.stdout.clone();

    // Warm: from the cache, same program.
    let warm = run(&dir, &cache, &[]);
    assert!(warm.stderr.contains(&hit(&entry)), "{}", warm.stderr);
    assert!(!warm.stderr.contains(DERIVED), "{}", warm.stderr);
    assert_eq!(warm.stdout, expected);

    // A flipped byte in the middle (the generated code): ignored, derived, rewritten.
    let mut bytes = std::fs::read(&entry).expect("entry");
    let mid = bytes.len() / 2;
    bytes[mid] ^= 0x01;
    std::fs::write(&entry, &bytes).expect("corrupt");
    let r = run(&dir, &cache, &[]);
    rederived(
        &r,
        &entry,
        Some("the body's checksum does not match"),
        &expected,
    );
    let r = run(&dir, &cache, &[]);
    assert!(r.stderr.contains(&hit(&entry)), "{}", r.stderr);

    // A truncated entry.
    let bytes = std::fs::read(&entry).expect("entry");
    std::fs::write(&entry, &bytes[..bytes.len() / 3]).expect("truncate");
    let r = run(&dir, &cache, &[]);
    rederived(
        &r,
        &entry,
        Some("the body is truncated or has the wrong length"),
        &expected,
    );

    #[cfg(unix)]
    {
        // An entry others may read or write.
        set_mode(&entry, 0o664);
        let r = run(&dir, &cache, &[]);
        rederived(
            &r,
            &entry,
            Some("others may read or write it (mode 0664"),
            &expected,
        );

        // An entry of another user (only root can make one).
        let other = 4242;
        if std::os::unix::fs::chown(&entry, Some(other), None).is_ok() {
            let why = "it belongs to user 4242, not to this user";
            let r = run(&dir, &cache, &[]);
            rederived(&r, &entry, Some(why), &expected);
        } else {
            eprintln!("cache: not root, the other-user case is left to the unit tests");
        }
    }

    // DYNGEN_CACHE=off derives although the entry is good.
    let r = run(&dir, &cache, &[("DYNGEN_CACHE", "off")]);
    rederived(&r, &entry, None, &expected);
    let r = run(&dir, &cache, &[]);
    assert!(r.stderr.contains(&hit(&entry)), "{}", r.stderr);

    // A changed input (here only its doc comment) is a different entry.
    let changed = MAIN.replace("/// DOC", "/// Another doc comment");
    std::fs::write(dir.join("src/main.rs"), changed).expect("write");
    let r = run(&dir, &cache, &[]);
    assert_eq!(r.stderr.matches(DERIVED).count(), 1, "{}", r.stderr);
    assert_eq!(r.stdout, expected);
    assert_eq!(entries(&cache).len(), 2);
    std::fs::write(dir.join("src/main.rs"), MAIN).expect("write");

    #[cfg(unix)]
    {
        // A cache directory others may enter is not used: said once, derived, built.
        set_mode(&cache, 0o755);
        let r = run(&dir, &cache, &[]);
        let msg = format!(
            "dyngen: not caching derivations: cannot use {} as the cache: others may read or \
             write it (mode 0755",
            cache.display()
        );
        assert_eq!(
            r.stderr.matches(&msg).count(),
            1,
            "expected `{msg}`:\n{}",
            r.stderr
        );
        assert_eq!(r.stderr.matches(DERIVED).count(), 1, "{}", r.stderr);
        assert_eq!(r.stdout, expected);
        set_mode(&cache, 0o700);
    }
    let _ = std::fs::remove_dir_all(&cache);
}

/// A URDF robot: editing the file alone (no source touched) rebuilds the crate, and the
/// cache serves the old expansion only for the old file.
#[test]
fn an_edited_urdf_file_rebuilds_without_a_stale_entry() {
    let urdf = |mass: &str| {
        format!(
            r#"<robot name="r"><link name="base"/>
  <link name="l1"><inertial><origin xyz="0.1 0 0"/><mass value="{mass}"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
    <axis xyz="0 1 0"/></joint></robot>"#
        )
    };
    let main = r#"
dyngen_macros::dynamics! {
    robot UrdfArm { urdf: "arm.urdf", inertial: numbers }
}
fn main() {
    let q = dyngen::nalgebra::SVector::<f64, 1>::new(0.0);
    let a = UrdfArm::coefficients(&UrdfArmParams::default());
    println!("g = {}", UrdfArm::gravity(&q, &a)[0]);
}
"#;
    let manifest = MANIFEST.replace("dyngen-cache", "dyngen-cache-urdf");
    let dir = harness::write_crate(
        "dyngen-cache-urdf",
        &manifest,
        &[("src/main.rs", main.to_string()), ("arm.urdf", urdf("2"))],
    );
    let cache = dir.join("cache");
    let _ = std::fs::remove_dir_all(&cache);
    let build = |mass: f64| {
        let out = harness::cargo(&dir)
            .args(["run", "--color=never"])
            .env("DYNGEN_CACHE_DIR", &cache)
            .env_remove("DYNGEN_CACHE")
            .output()
            .expect("cargo runs");
        let stdout = String::from_utf8_lossy(&out.stdout);
        let g: Option<f64> = stdout
            .lines()
            .find_map(|l| l.strip_prefix("g = "))
            .and_then(|x| x.parse().ok());
        // U = m g₀ z_c with z_c = −0.1 sin q (about y), so g(0) = −0.1 m g₀.
        let want = -0.1 * mass * 9.81;
        assert!(
            out.status.success() && g.is_some_and(|g| (g - want).abs() <= 1e-12),
            "wanted g = {want}:\n{stdout}\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
    };
    build(2.0);
    harness::write_if_changed(&dir.join("arm.urdf"), &urdf("3"));
    build(3.0);
    harness::write_if_changed(&dir.join("arm.urdf"), &urdf("2"));
    build(2.0);
}
