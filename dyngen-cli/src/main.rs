//! `dyngen`: reads a robot description file (the language of `dynamics! { ... }`),
//! derives its closed-form dynamics with dyngen's symbolic engine (Symbolica), and
//! prints the dynamic coefficients, M, C, c = C q̇ and g as text, LaTeX or Markdown,
//! the operation counts, and/or writes a standalone `.rs` file with the items the
//! macro would emit (it needs only the `dyngen` runtime to build).
//!
//! ```text
//! dyngen FILE [--format text|latex|markdown] [--show LIST] [--entry NAME]... [-o OUT]
//!        [--emit-rs OUT.rs] [--last-joint NAME] [--derivatives]
//! ```
//!
//! FILE is a description, or a URDF file (`.urdf`): then the robot is
//! `robot <Stem> { urdf: "FILE" }` (with `last_joint` from `--last-joint`).
//!
//! Symbolica prints its licence banner (on standard output) when the derivation
//! starts; it is left as it is. `-o FILE` writes the report itself to a file.

mod render;
mod standalone;

use std::process::ExitCode;

const USAGE: &str = "\
usage: dyngen FILE [options]

Reads a robot description (the contents of `dynamics! { ... }`, e.g. `robot Name { ... }`),
or a URDF file (FILE ending in .urdf), derives its closed-form dynamics and prints them.
A description's `urdf: \"..\"` path is relative to the description file's directory.

options:
  --format text|latex|markdown  output format (default: text)
  --show LIST                   comma-separated sections to print, from
                                coefficients,M,C,c,g,counts (default: all)
  --entry NAME                  print only this entry: a5, M11, C12, c1, g2, or with a
                                comma for ten or more joints (M1,10); repeatable
  --physical                    write each a_k in the entries as its definition in the
                                physical parameters (masses, lengths, inertias, ...)
  -o, --output FILE             write the report to FILE instead of standard output
  --emit-rs OUT.rs              write a standalone Rust file with the items the macro
                                emits (builds with the dyngen runtime alone, no Symbolica);
                                with it, nothing is printed unless --show or --entry asks
  --last-joint NAME             with a URDF file: the chain's last moving joint
  --derivatives                 also derive and emit the derivative functions (as
                                `derivatives: true` in the description does)
  -h, --help                    this text
  -V, --version                 the version
";

/// The parsed command line.
#[derive(Debug, Default)]
struct Args {
    file: Option<String>,
    format: render::Format,
    show: Option<Vec<render::Section>>,
    entries: Vec<String>,
    emit_rs: Option<String>,
    output: Option<String>,
    physical: bool,
    last_joint: Option<String>,
    derivatives: bool,
}

fn parse_args(args: impl Iterator<Item = String>) -> Result<Option<Args>, String> {
    let mut out = Args::default();
    let mut args = args.peekable();
    while let Some(a) = args.next() {
        let mut value = |name: &str| args.next().ok_or_else(|| format!("`{name}` needs a value"));
        match a.as_str() {
            "-h" | "--help" => return Ok(None),
            "-V" | "--version" => {
                println!("dyngen {}", env!("CARGO_PKG_VERSION"));
                return Ok(None);
            }
            "--format" => {
                out.format = match value("--format")?.as_str() {
                    "text" => render::Format::Text,
                    "latex" => render::Format::Latex,
                    "markdown" | "md" => render::Format::Markdown,
                    other => {
                        return Err(format!(
                            "unknown format `{other}`; expected text, latex or markdown"
                        ))
                    }
                }
            }
            "--show" => {
                let list = value("--show")?;
                let mut sections = Vec::new();
                for s in list.split(',').map(str::trim).filter(|s| !s.is_empty()) {
                    sections.push(render::Section::parse(s).ok_or_else(|| {
                        format!(
                            "unknown section `{s}`; expected coefficients, M, C, c, g or counts"
                        )
                    })?);
                }
                out.show = Some(sections);
            }
            "--entry" => out.entries.push(value("--entry")?),
            "--emit-rs" => out.emit_rs = Some(value("--emit-rs")?),
            "--physical" => out.physical = true,
            "--last-joint" => out.last_joint = Some(value("--last-joint")?),
            "--derivatives" => out.derivatives = true,
            "-o" | "--output" => out.output = Some(value("--output")?),
            s if s.starts_with('-') && s != "-" => return Err(format!("unknown option `{s}`")),
            _ => {
                if out.file.replace(a.clone()).is_some() {
                    return Err("more than one description file given".into());
                }
            }
        }
    }
    if out.file.is_none() {
        return Err("no description file given".into());
    }
    Ok(Some(out))
}

fn main() -> ExitCode {
    let args = match parse_args(std::env::args().skip(1)) {
        Ok(Some(a)) => a,
        Ok(None) => {
            if !std::env::args().any(|a| a == "-V" || a == "--version") {
                print!("{USAGE}");
            }
            return ExitCode::SUCCESS;
        }
        Err(e) => {
            eprintln!("error: {e}\n\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<(), String> {
    let path = args.file.as_deref().unwrap_or_default();
    let text = if path == "-" {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut std::io::stdin(), &mut s)
            .map_err(|e| format!("error: cannot read standard input: {e}"))?;
        s
    } else {
        std::fs::read_to_string(path).map_err(|e| format!("error: cannot read `{path}`: {e}"))?
    };
    let dir = std::path::Path::new(path)
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(std::path::Path::new("."));
    let text = if path.ends_with(".urdf") {
        urdf_description(path, args.last_joint.as_deref())?
    } else {
        text
    };
    let mut desc =
        dyngen::syntax::parse_str_in(&text, dir).map_err(|e| located(path, &text, &e))?;
    desc.spec.derivatives |= args.derivatives;
    let default = dyngen::symbolic::Budget::default();
    let budget = dyngen::symbolic::Budget {
        max_terms: desc.limits.terms.unwrap_or(default.max_terms),
        max_coefficients: desc.limits.coefficients.unwrap_or(default.max_coefficients),
        max_seconds: desc.limits.seconds.unwrap_or(default.max_seconds),
    };
    // The same message as the macro's (`dyngen: ...` on the robot's name).
    let d = dyngen::symbolic::derive(&desc.spec, budget)
        .map_err(|e| format!("error: {path}: dyngen: {e}"))?;
    let tokens = standalone::items(&d, &desc);
    let counts = standalone::operation_counts(&tokens)?;

    if let Some(out) = &args.emit_rs {
        let file = standalone::file(&tokens, path)?;
        std::fs::write(out, file).map_err(|e| format!("error: cannot write `{out}`: {e}"))?;
        eprintln!(
            "dyngen: wrote {out} ({} joints, {} coefficients)",
            d.joint_count(),
            d.coefficient_count()
        );
    }
    let report = render::Report {
        d: &d,
        counts: &counts,
        format: args.format,
        physical: args.physical,
    };
    let mut out = String::new();
    if let Some(show) = &args.show {
        out.push_str(&report.sections(show));
    } else if args.entries.is_empty() && args.emit_rs.is_none() {
        out.push_str(&report.sections(&render::Section::ALL));
    }
    if !args.entries.is_empty() && !out.is_empty() {
        out.push('\n');
    }
    for e in &args.entries {
        out.push_str(&report.entry(e)?);
    }
    match &args.output {
        Some(f) => std::fs::write(f, out).map_err(|e| format!("error: cannot write `{f}`: {e}"))?,
        None => print!("{out}"),
    }
    Ok(())
}

/// Every error as `error: FILE:LINE:COLUMN: message`, with the line and a caret.
/// `robot <Stem> { urdf: "<file>", last_joint: "<name>" }` for a URDF file given
/// directly: the model is named after the file's stem in CamelCase.
fn urdf_description(path: &str, last_joint: Option<&str>) -> Result<String, String> {
    let p = std::path::Path::new(path);
    let stem = p.file_stem().and_then(|s| s.to_str()).unwrap_or("Robot");
    let mut name: String = stem
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .map(|w| {
            let mut cs = w.chars();
            cs.next()
                .map(|c| c.to_ascii_uppercase().to_string() + cs.as_str())
                .unwrap_or_default()
        })
        .collect();
    if !name.starts_with(|c: char| c.is_ascii_alphabetic()) {
        name.insert_str(0, "Robot");
    }
    let file = p.file_name().and_then(|s| s.to_str()).unwrap_or(path);
    let quote = |s: &str| format!("{s:?}");
    let last = last_joint
        .map(|j| format!(", last_joint: {}", quote(j)))
        .unwrap_or_default();
    Ok(format!("robot {name} {{ urdf: {}{last} }}", quote(file)))
}

fn located(path: &str, text: &str, errors: &dyngen::syntax::Errors) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = String::new();
    for e in &errors.0 {
        if e.line == 0 {
            out.push_str(&format!("error: {path}: {}\n", e.message));
            continue;
        }
        out.push_str(&format!(
            "error: {path}:{}:{}: {}\n",
            e.line, e.column, e.message
        ));
        if let Some(src) = lines.get(e.line - 1) {
            let width = if e.end_line == e.line && e.end_column > e.column {
                e.end_column - e.column
            } else {
                1
            };
            let num = e.line.to_string();
            let pad = " ".repeat(num.len());
            out.push_str(&format!("{pad} |\n{num} | {src}\n{pad} | "));
            out.push_str(&" ".repeat(e.column.saturating_sub(1)));
            out.push_str(&"^".repeat(width));
            out.push('\n');
        }
    }
    out.trim_end().to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(v: &[&str]) -> Result<Option<Args>, String> {
        parse_args(v.iter().map(|s| s.to_string()))
    }

    #[test]
    fn command_line() {
        let a = args(&["x.dyn", "--format", "latex", "--entry", "M11"])
            .unwrap()
            .unwrap();
        assert_eq!(a.file.as_deref(), Some("x.dyn"));
        assert_eq!(a.format, render::Format::Latex);
        assert_eq!(a.entries, vec!["M11".to_string()]);
        assert!(args(&["x.dyn", "--format", "pdf"]).is_err());
        assert!(args(&["--format", "text"]).is_err());
        assert!(args(&["a.dyn", "b.dyn"]).is_err());
        assert!(args(&["a.dyn", "--show", "M,q"]).is_err());
        assert!(args(&["a.dyn", "--emit-rs"]).is_err());
        assert!(args(&["--help"]).unwrap().is_none());
    }
}
