//! The `dyngen` binary on the example descriptions: the printed report, errors with
//! line and column, and the standalone `.rs` file built and run in a crate of its own
//! (which depends on the dyngen runtime only) against `dyngen::numeric`.

#[path = "../../tests/fixtures/harness.rs"]
mod harness;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name)
}

fn dyngen(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dyngen"))
        .args(args)
        .output()
        .expect("the binary runs")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn prints_the_planar2r_report() {
    let f = example("planar2r.dyn");
    let o = dyngen(&[f.to_str().unwrap()]);
    let out = stdout(&o);
    assert!(o.status.success(), "{}", stderr(&o));
    // (Symbolica's licence banner comes first, on standard output: left as it is.)
    assert!(
        out.contains("\nPlanar2R: N = 2 joints (RR), K = 5 dynamic coefficients"),
        "{out}"
    );
    for line in [
        "  a2 = ",
        "  M11 = a1 + 2*a2*cos(q2)\n",
        "  M12 = a2*cos(q2) + a3\n",
        "  M22 = a3\n",
        "  c1 = -a2*sin(q2)*(2*qd1*qd2 + qd2^2)\n",
        "  c2 = a2*sin(q2)*qd1^2\n",
        "  g1 = a4*cos(q1) + a5*cos(q1+q2)\n",
        "  g2 = a5*cos(q1+q2)\n",
        "  C11 = ",
        "mass_matrix: ",
        "inverse_dynamics: ",
    ] {
        assert!(out.contains(line), "missing `{line}` in\n{out}");
    }
    // a2 = m2 l1 d2, in some order of the factors.
    let a2 = out.lines().find(|l| l.starts_with("  a2 = ")).unwrap();
    let mut f: Vec<&str> = a2["  a2 = ".len()..].split('*').collect();
    f.sort();
    assert_eq!(f, ["d2", "l1", "m2"], "{a2}");

    let o = dyngen(&[f_str(&f_path()), "--format", "latex", "--show", "M,g"]);
    let tex = stdout(&o);
    assert!(o.status.success());
    assert!(
        tex.contains("\\begin{align*}")
            && tex.contains("M_{11} &= a_{1} + 2\\,a_{2}\\,\\cos q_{2}"),
        "{tex}"
    );
    assert!(tex.contains("g_{2} &= a_{5}\\,\\cos(q_{1}+q_{2})"), "{tex}");
    assert!(!tex.contains("C_{11}"), "--show M,g printed C:\n{tex}");

    let o = dyngen(&[
        f_str(&f_path()),
        "--format",
        "markdown",
        "--show",
        "coefficients,counts",
    ]);
    let md = stdout(&o);
    assert!(
        md.contains("\n# Planar2R\n") && md.contains("| $a_{5}$ |"),
        "{md}"
    );
    assert!(md.contains("| `gravity` |"), "{md}");

    let o = dyngen(&[f_str(&f_path()), "--entry", "g1", "--entry", "M12"]);
    let out = stdout(&o);
    assert!(
        out.ends_with("\ng1 = a4*cos(q1) + a5*cos(q1+q2)\nM12 = a2*cos(q2) + a3\n"),
        "{out}"
    );
    // --output: the report goes to the file (the banner stays on standard output).
    let dir = harness::fixture_dir("cli-output");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("g.tex");
    let o = dyngen(&[
        f_str(&f_path()),
        "--format",
        "latex",
        "--entry",
        "g2",
        "-o",
        f_str(&file),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        std::fs::read_to_string(&file).unwrap(),
        "g_{2} = a_{5}\\,\\cos(q_{1}+q_{2})\n"
    );
    // --physical: a5 = m2 d2 g0 written out (its factors in the table's order).
    let a5 = out_line(&out_all(), "  a5 = ");
    let o = dyngen(&[f_str(&f_path()), "--physical", "--entry", "g2"]);
    assert!(
        stdout(&o).ends_with(&format!("\ng2 = {a5}*cos(q1+q2)\n")),
        "{}",
        stdout(&o)
    );
    let o = dyngen(&[f_str(&f_path()), "--entry", "M31"]);
    assert!(
        !o.status.success() && stderr(&o).contains("out of range"),
        "{}",
        stderr(&o)
    );
}

fn out_all() -> String {
    stdout(&dyngen(&[f_str(&f_path())]))
}

fn out_line(out: &str, prefix: &str) -> String {
    out.lines()
        .find_map(|l| l.strip_prefix(prefix))
        .unwrap_or_else(|| panic!("no `{prefix}` in {out}"))
        .to_string()
}

fn f_path() -> PathBuf {
    example("planar2r.dyn")
}

fn f_str(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_malformed_file_gives_line_and_column() {
    let f = example("bad.dyn");
    let o = dyngen(&[f_str(&f)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    // Line 5 is `        helical { ... }`: the kind starts at column 9.
    let want = format!("error: {}:5:9: unknown joint kind `helical`", f.display());
    assert!(err.starts_with(&want), "{err}");
    assert!(
        err.contains("5 |         helical {") && err.contains("  |         ^^^^^^^"),
        "{err}"
    );

    // A mistake the validator finds (not the parser): the description of the macro's
    // compile-fail case tests/ui/mass_negative.rs gives the same message as its
    // compile error (tests/ui/mass_negative.stderr), at the same token.
    let ui = harness::workspace().join("tests/ui");
    let case = std::fs::read_to_string(ui.join("mass_negative.rs")).unwrap();
    let (head, body) = case.split_once("dynamics! {").unwrap();
    let body = &body[..body.rfind("fn main").unwrap()];
    let body = &body[..body.rfind('}').unwrap()];
    let dir = std::env::temp_dir().join(format!("dyngen-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("mass_negative.dyn");
    // Keep the lines where they are: the macro's body starts on the line of `dynamics! {`.
    let pad = " ".repeat(head.lines().last().unwrap_or("").len() + "dynamics! {".len());
    std::fs::write(
        &p,
        format!("{}{pad}{body}", "\n".repeat(head.matches('\n').count())),
    )
    .unwrap();
    let o = dyngen(&[f_str(&p)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    let stderr_ui = std::fs::read_to_string(ui.join("mass_negative.stderr")).unwrap();
    let message = stderr_ui
        .lines()
        .next()
        .unwrap()
        .trim_start_matches("error: ");
    let place = stderr_ui
        .lines()
        .nth(1)
        .unwrap()
        .rsplit(".rs:")
        .next()
        .unwrap();
    assert!(
        err.starts_with(&format!("error: {}:{place}: {message}", p.display())),
        "CLI: {err}\nmacro: {stderr_ui}"
    );
    // Unreadable file, bad usage: errors, no panic.
    let o = dyngen(&["/nonexistent/x.dyn"]);
    assert_eq!(o.status.code(), Some(1));
    assert!(stderr(&o).starts_with("error: cannot read `/nonexistent/x.dyn`"));
    let o = dyngen(&[f_str(&f_path()), "--format", "pdf"]);
    assert_eq!(o.status.code(), Some(2));
    let _ = std::fs::remove_dir_all(&dir);
}

/// The standalone file for the 2R arm, in a crate that depends on the dyngen runtime
/// only: built, run, and its M, c, g, τ and regressor checked against
/// `dyngen::numeric` at random states (and its text constants against the CLI's).
#[test]
fn the_standalone_file_builds_without_symbolica_and_agrees() {
    let dir = harness::fixture_dir("cli-standalone");
    std::fs::create_dir_all(dir.join("src")).unwrap();
    let out = dir.join("src/planar2r.rs");
    let o = dyngen(&[f_str(&f_path()), "--emit-rs", f_str(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        !stdout(&o).contains("M11 ="),
        "--emit-rs alone prints no report: {}",
        stdout(&o)
    );
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.starts_with("// Generated by `dyngen`"),
        "{}",
        &text[..200]
    );
    assert!(
        !text.to_lowercase().contains("symbolica::"),
        "the file uses Symbolica"
    );
    // The committed copy (used by tests/tests/standalone.rs) must be what the tool
    // writes today: any change to the emitter shows up here until it is regenerated
    // (`cargo run -p dyngen-cli -- dyngen-cli/examples/planar2r.dyn --emit-rs
    // dyngen-cli/generated/planar2r.rs`).
    let committed = Path::new(env!("CARGO_MANIFEST_DIR")).join("generated/planar2r.rs");
    assert!(
        std::fs::read_to_string(&committed).unwrap() == text,
        "dyngen-cli/generated/planar2r.rs is stale: regenerate it"
    );
    // The same arm with `--derivatives`, in a module of its own.
    let out_d = dir.join("src/planar2r_d.rs");
    let o = dyngen(&[
        f_str(&f_path()),
        "--emit-rs",
        f_str(&out_d),
        "--derivatives",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let main = r#"
mod planar2r;
mod planar2r_d;
use dyngen::nalgebra::{Vector2, SVector};
use planar2r::{Planar2R, Planar2RParams};

fn main() {
    let p = Planar2RParams { l1: 0.7, l2: 0.5, d1: 0.3, d2: 0.2, m1: 3.0, m2: 2.0,
        Ixx1: 0.02, Iyy1: 0.09, Izz1: 0.1, Ixx2: 0.01, Iyy2: 0.045, Izz2: 0.05, g0: 9.81 };
    let a: SVector<f64, 5> = Planar2R::coefficients(&p);
    let model = Planar2R::model(&p);
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed ^= seed << 13; seed ^= seed >> 7; seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 6.0 - 3.0
    };
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let q = Vector2::new(rnd(), rnd());
        let qd = Vector2::new(rnd(), rnd());
        let qdd = Vector2::new(rnd(), rnd());
        let tau = Planar2R::inverse_dynamics(&q, &qd, &qdd, &a);
        let tau_ref = dyngen::numeric::inverse_dynamics(&model, q.as_slice(), qd.as_slice(), qdd.as_slice()).unwrap();
        let m = Planar2R::mass_matrix(&q, &a);
        let m_ref = dyngen::numeric::mass_matrix(&model, q.as_slice()).unwrap();
        let y = Planar2R::regressor(&q, &qd, &qdd) * a;
        let scale = tau_ref.iter().fold(1e-300f64, |s, x| s.max(x.abs()));
        for i in 0..2 {
            worst = worst.max((tau[i] - tau_ref[i]).abs() / scale);
            worst = worst.max((y[i] - tau_ref[i]).abs() / scale);
            for j in 0..2 {
                worst = worst.max((m[(i, j)] - m_ref[(i, j)]).abs() / m_ref[(0, 0)].abs());
            }
        }
    }
    println!("worst {worst:e}");
    // The derivative functions against central differences of dyngen::numeric.
    use planar2r_d::Planar2R as D;
    let mut worst_d = 0.0f64;
    let h = 1e-6;
    for _ in 0..50 {
        let (q, qd, qdd) = (Vector2::new(rnd(), rnd()), Vector2::new(rnd(), rnd()), Vector2::new(rnd(), rnd()));
        let (dq, dqd) = D::inverse_dynamics_derivatives(&q, &qd, &qdd, &a);
        let dg = D::gravity_derivative(&q, &a);
        let tau = |q: &Vector2<f64>, qd: &Vector2<f64>| dyngen::numeric::inverse_dynamics(&model, q.as_slice(), qd.as_slice(), qdd.as_slice()).unwrap();
        let g = |q: &Vector2<f64>| dyngen::numeric::gravity(&model, q.as_slice()).unwrap();
        for j in 0..2 {
            let e = Vector2::from_fn(|k, _| if k == j { h } else { 0.0 });
            for i in 0..2 {
                let fq = (tau(&(q + e), &qd)[i] - tau(&(q - e), &qd)[i]) / (2.0 * h);
                let fqd = (tau(&q, &(qd + e))[i] - tau(&q, &(qd - e))[i]) / (2.0 * h);
                let fg = (g(&(q + e))[i] - g(&(q - e))[i]) / (2.0 * h);
                worst_d = worst_d.max((dq[(i, j)] - fq).abs() / fq.abs().max(1.0));
                worst_d = worst_d.max((dqd[(i, j)] - fqd).abs() / fqd.abs().max(1.0));
                worst_d = worst_d.max((dg[(i, j)] - fg).abs() / fg.abs().max(1.0));
            }
        }
        let tau_now = D::inverse_dynamics(&q, &qd, &qdd, &a);
        let f = D::forward_dynamics_derivatives(&q, &qd, &tau_now, &a).unwrap();
        worst_d = worst_d.max((f.qdd - qdd).amax() / qdd.amax().max(1.0));
        worst_d = worst_d.max((D::mass_matrix(&q, &a) * f.dqdd_dtau - dyngen::nalgebra::Matrix2::identity()).amax());
    }
    println!("derivatives {worst_d:e}");
    println!("M11 {}", Planar2R::MASS_MATRIX_FORMULAS[0]);
    println!("g1 {}", Planar2R::GRAVITY_FORMULAS[0]);
}
"#;
    harness::write_crate(
        "cli-standalone",
        "[package]\nname = \"cli-standalone\"\nversion = \"0.0.0\"\nedition = \"2021\"\npublish = false\n\n[dependencies]\ndyngen = { path = \"{workspace}/dyngen\" }\n",
        &[("src/main.rs", main.to_string())],
    );
    // The crate's dependency tree: the runtime, no Symbolica.
    let tree = harness::cargo(&dir)
        .args(["tree", "-e", "normal"])
        .output()
        .unwrap();
    assert!(tree.status.success(), "{}", stderr(&tree));
    let tree = stdout(&tree);
    assert!(
        tree.contains("dyngen v") && !tree.contains("symbolica"),
        "{tree}"
    );
    let run = harness::cargo(&dir)
        .args(["run", "--quiet"])
        .output()
        .unwrap();
    assert!(run.status.success(), "{}", stderr(&run));
    let printed = stdout(&run);
    let worst: f64 = printed
        .lines()
        .find_map(|l| l.strip_prefix("worst "))
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("{printed}"));
    assert!(worst < 1e-12, "standalone vs numeric: {worst:e}");
    let worst_d: f64 = printed
        .lines()
        .find_map(|l| l.strip_prefix("derivatives "))
        .and_then(|w| w.parse().ok())
        .unwrap_or_else(|| panic!("{printed}"));
    assert!(
        worst_d < 1e-6,
        "standalone derivatives vs numeric differences: {worst_d:e}"
    );
    assert!(printed.contains("M11 a1 + 2*a2*cos(q2)\n"), "{printed}");
    assert!(
        printed.contains("g1 a4*cos(q1) + a5*cos(q1+q2)\n"),
        "{printed}"
    );
}

/// The showcase: the Stanford arm with inertias written as I = m k² (radii of
/// gyration, as Bejczy's TM 33-669 did): the coefficient table is in m_i, k_i and the
/// centres of mass, and M₁₁ carries the textbook's (m₃ + … + m₆) sin²q₂ q₃² term.
#[test]
fn the_gyration_showcase() {
    let f = example("stanford_gyration.dyn");
    let o = dyngen(&[
        f.to_str().unwrap(),
        "--show",
        "coefficients",
        "--entry",
        "M11",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("\n  a5 = m3 + m4 + m5 + m6\n"), "{out}");
    // Every inertia enters through a radius of gyration: no I_xx-style name is left.
    let table: Vec<&str> = out.lines().filter(|l| l.starts_with("  a")).collect();
    assert_eq!(table.len(), 46, "{out}");
    assert!(table.iter().any(|l| l.contains("m1*ky1^2")), "{out}");
    assert!(
        !table.iter().any(|l| l.contains("Ixx") || l.contains("Izz")),
        "{out}"
    );
    let m11 = out.lines().find(|l| l.starts_with("M11 = ")).expect("M11");
    assert!(m11.contains(" + a5*sin(q2)^2*q3^2"), "{m11}");
    let o = dyngen(&[f.to_str().unwrap(), "--entry", "M11", "--physical"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let m11 = out.lines().find(|l| l.starts_with("M11 = ")).expect("M11");
    assert!(
        m11.contains(" + (m3 + m4 + m5 + m6)*sin(q2)^2*q3^2"),
        "{m11}"
    );
    assert!(m11.contains("m1*ky1^2"), "{m11}");
}

/// `*`, `+` and `-` operators and fused `mul_add`-style calls in a token stream (a `-`
/// directly before a path is the sign of a constant, `(-convert(2.5))`, which the
/// compiler folds: not counted).
fn count_ops(ts: proc_macro2::TokenStream, mul: &mut usize, add: &mut usize) {
    use proc_macro2::{Spacing, TokenTree};
    let trees: Vec<TokenTree> = ts.into_iter().collect();
    for (i, t) in trees.iter().enumerate() {
        match t {
            TokenTree::Group(g) => count_ops(g.stream(), mul, add),
            // p·q ± c, fused (dyngen::fma): one multiplication and one addition.
            TokenTree::Ident(id)
                if ["mul_add", "mul_sub", "neg_mul_add"].contains(&&*id.to_string()) =>
            {
                *mul += 1;
                *add += 1;
            }
            TokenTree::Punct(p) if p.spacing() == Spacing::Alone || p.as_char() == '-' => {
                let next_is_path =
                    matches!(trees.get(i + 1), Some(TokenTree::Punct(n)) if n.as_char() == ':');
                let next_is_arrow = matches!(trees.get(i + 1), Some(TokenTree::Punct(n)) if n.as_char() == '>' || n.as_char() == '=');
                match p.as_char() {
                    '*' => *mul += 1,
                    '+' => *add += 1,
                    '-' if !next_is_path && !next_is_arrow => *add += 1,
                    _ => {}
                }
            }
            _ => {}
        }
    }
}

/// The emitted operation counts (`OPERATIONS`, `OPERATION_COUNTS`) are the operators
/// actually written in each function's body, for the 2R arm, the Stanford arm and an
/// arm with absorbed joint offsets (their q_i + offset counted), with and without the
/// derivative functions (`--derivatives`).
#[test]
fn operation_counts_match_the_emitted_code() {
    let cases = ["planar2r.dyn", "stanford.dyn", "offsets.dyn"]
        .into_iter()
        .flat_map(|f| [(f, false), (f, true)]);
    for (file, derivatives) in cases {
        let dir = harness::fixture_dir("cli-counts");
        std::fs::create_dir_all(&dir).unwrap();
        let suffix = if derivatives {
            "-derivatives.rs"
        } else {
            ".rs"
        };
        let out = dir.join(file.replace(".dyn", suffix));
        let mut args = vec![example(file).to_str().unwrap().to_string()];
        args.extend(["--emit-rs".to_string(), f_str(&out).to_string()]);
        if derivatives {
            args.push("--derivatives".into());
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = dyngen(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = std::fs::read_to_string(&out).unwrap();
        let parsed: syn::File = syn::parse_file(&text).expect("the file parses");
        let mut bodies = std::collections::HashMap::new();
        let mut table: Option<syn::Expr> = None;
        let mut old_table: Option<syn::Expr> = None;
        for item in &parsed.items {
            let syn::Item::Impl(imp) = item else { continue };
            if imp.trait_.is_some() {
                continue;
            }
            for it in &imp.items {
                match it {
                    syn::ImplItem::Fn(f) => {
                        bodies.insert(f.sig.ident.to_string(), f.block.clone());
                    }
                    syn::ImplItem::Const(c) if c.ident == "OPERATIONS" => {
                        table = Some(c.expr.clone())
                    }
                    syn::ImplItem::Const(c) if c.ident == "OPERATION_COUNTS" => {
                        old_table = Some(c.expr.clone())
                    }
                    _ => {}
                }
            }
        }
        let int = |e: &syn::Expr| -> usize {
            let syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Int(i),
                ..
            }) = e
            else {
                panic!("not an integer")
            };
            i.base10_parse().unwrap()
        };
        let syn::Expr::Array(rows) = table.expect("OPERATIONS") else {
            panic!("array")
        };
        let mut names = Vec::new();
        for row in &rows.elems {
            let syn::Expr::Tuple(t) = row else {
                panic!("tuple")
            };
            let syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(name),
                ..
            }) = &t.elems[0]
            else {
                panic!("name")
            };
            let name = name.value();
            let syn::Expr::Array(emitted) = &t.elems[2] else {
                panic!("emitted")
            };
            let e: Vec<usize> = emitted.elems.iter().map(int).collect();
            // The body proper is `__name` (`name` picks the instruction set and calls it).
            let body = bodies
                .get(&format!("__{name}"))
                .unwrap_or_else(|| panic!("no fn __{name}"));
            let (mut mul, mut add) = (0, 0);
            count_ops(quote::quote!(#body), &mut mul, &mut add);
            assert_eq!(
                (mul, add),
                (e[0], e[1]),
                "{file}: {name}: operators in the body vs OPERATIONS"
            );
            // `sin_cos(q…)` once per joint, or `sin_cos_all([q…, q…, ...])` for several
            // (the angles are indexing expressions, `q.data.0[0][k]`).
            let text = quote::quote!(#body).to_string();
            let mut calls = text.matches("sin_cos (").count();
            for (at, _) in text.match_indices("sin_cos_all ([") {
                // Top-level elements of the array: commas at bracket depth 0, up to
                // its closing bracket (the formatted file may end it with a comma);
                // an absorbed offset's `convert::<f64, T>(o)` has a comma in `<>`.
                let (mut depth, mut elems, mut empty) = (0i32, 0, true);
                for ch in text[at + "sin_cos_all ([".len()..].chars() {
                    match ch {
                        '[' | '(' | '<' => depth += 1,
                        ']' | ')' if depth == 0 => break,
                        ']' | ')' | '>' => depth -= 1,
                        ',' if depth == 0 => {
                            elems += usize::from(!empty);
                            empty = true;
                            continue;
                        }
                        _ => {}
                    }
                    empty &= ch.is_whitespace();
                }
                calls += elems + usize::from(!empty);
            }
            assert_eq!(calls, e[3], "{file}: {name}: sin_cos calls");
            names.push((name, e));
        }
        assert!(names.len() >= 5, "{names:?}");
        let has = |f: &str| names.iter().any(|(n, _)| n == f);
        assert_eq!(
            has("inverse_dynamics_with_derivatives"),
            derivatives,
            "{names:?}"
        );
        assert_eq!(has("gravity_derivative"), derivatives, "{names:?}");
        // OPERATION_COUNTS repeats the multiplications and additions.
        let syn::Expr::Array(old) = old_table.expect("OPERATION_COUNTS") else {
            panic!("array")
        };
        for (row, (name, e)) in old.elems.iter().zip(&names) {
            let syn::Expr::Tuple(t) = row else {
                panic!("tuple")
            };
            assert_eq!((int(&t.elems[3]), int(&t.elems[4])), (e[0], e[1]), "{name}");
        }
    }
}

/// A URDF file given directly (the model named after its stem), with `--last-joint`;
/// and a description whose `urdf:` path is relative to the description's directory.
#[test]
fn reads_urdf_files() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/data/urdf");
    let z1 = data.join("z1.urdf");
    let o = dyngen(&[
        z1.to_str().unwrap(),
        "--last-joint",
        "joint6",
        "--show",
        "counts",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    assert!(out.contains("\nZ1: N = 6 joints (RRRRRR)"), "{out}");
    assert!(out.contains("inverse_dynamics: "), "{out}");
    // Without --last-joint the gripper joint is the chain's seventh joint.
    let o = dyngen(&[z1.to_str().unwrap(), "--show", "counts"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stdout(&o).contains("\nZ1: N = 7 joints"), "{}", stdout(&o));

    let dir = std::env::temp_dir().join(format!("dyngen-cli-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(&z1, dir.join("arm.urdf")).unwrap();
    let desc = dir.join("z1.dyn");
    std::fs::write(
        &desc,
        "robot Z1Numbers { urdf: \"arm.urdf\", last_joint: joint6, inertial: numbers }",
    )
    .unwrap();
    let rs = dir.join("z1.rs");
    let o = dyngen(&[desc.to_str().unwrap(), "--emit-rs", rs.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&rs).unwrap();
    assert!(text.contains("struct Z1Numbers"), "no model in the file");
    assert!(
        text.contains("Convention::General"),
        "model() is not the general one"
    );
    // A name the file does not have is an error that says so, at the name.
    std::fs::write(
        &desc,
        "robot Z1 { urdf: \"arm.urdf\", last_joint: joint66 }",
    )
    .unwrap();
    let o = dyngen(&[desc.to_str().unwrap()]);
    assert!(!o.status.success());
    assert!(
        stderr(&o).contains("no joint of that name"),
        "{}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&dir).ok();
}
