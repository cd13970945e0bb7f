//! The parser and validator never panic and never hang: property tests over mutated
//! valid descriptions (tokens deleted, duplicated, swapped, replaced, inserted), random
//! and huge numbers, random text and deep nesting, each run through
//! `dyngen::syntax::parse_str`, which must return either a description or errors that
//! each have a message and a line and column.
//!
//! The inputs come from a seeded generator (SplitMix64), so every run checks the same
//! cases; `DYNGEN_FUZZ_SEED=<n>` and `DYNGEN_FUZZ_CASES=<n>` explore further. (No
//! proptest: as a dev-dependency it changes, through rand and getrandom, the host
//! features Symbolica is built with, and every `cargo test` would rebuild Symbolica.)
//! A failure prints the input: add it to `tests/corpus/syntax.txt`, the inputs that
//! once made the parser panic or hang, which run first, every time.
//!
//! Run with `cargo test -p dyngen --features syntax`.

use dyngen::syntax::{parse_str, Description, Errors};
use dyngen::test_kit::SplitMix64;
use std::time::{Duration, Instant};

fn seed() -> u64 {
    std::env::var("DYNGEN_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x5EED_D15C_0DE5)
}

fn cases(default: usize) -> usize {
    std::env::var("DYNGEN_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// Valid descriptions that exercise every item and field.
const SEEDS: &[&str] = &[
    "/// The planar 2R arm.
    pub robot Planar2R {
        gravity: [0, -g0, 0],
        joints: [
            revolute { theta: q1, d: 0, a: l1, alpha: 0 },
            revolute { theta: q2, d: 0, a: l2, alpha: 0 },
        ],
        links: [
            { mass: m1, com: [d1 - l1, 0, 0], inertia: diag(Ixx1, Iyy1, Izz1) },
            { mass: m2, com: [d2 - l2, 0, 0], inertia: diag(Ixx2, Iyy2, Izz2) },
        ],
    }",
    "pub robot Stanford {
        gravity: [0, 0, -g0],
        joints: [
            revolute  { theta: q1,     d: d1, a: 0,  alpha: -90deg },
            revolute  { theta: q2,     d: d2, a: 0,  alpha: 90deg },
            prismatic { theta: -90deg, d: q3, a: a3, alpha: 0 },
            revolute  { theta: q4,     d: 0,  a: 0,  alpha: -90deg },
            revolute  { theta: q5,     d: 0,  a: 0,  alpha: 90deg },
            revolute  { theta: q6,     d: d6, a: 0,  alpha: 0 },
        ],
    }",
    "robot Tilted {
        convention: modified,
        base: [rotx(180deg), trans(0, 0, 1.2), roty(30deg)],
        tool: [trans(0, 0, 0.1)],
        budget: { terms: 100000, coefficients: 200, seconds: 60 },
        gravity: [0.1, -0.2, -g0],
        joints: [
            revolute  { theta: q1 + 0.3, d: 0.2, a: 0, alpha: 0, viscous: fv1, coulomb: fc1, rotor: jm1*gr1^2 },
            prismatic { theta: 20deg, d: q2 - 0.1, a: 0.1, alpha: -70deg, viscous: fv2 },
            revolute  { theta: q3 - pi/3, d: 0, a: l3, alpha: 0.5, rotor: jr3 },
        ],
        links: [
            { mass: m1, com: [0, 0, -d1/2], inertia: diag(m1*k1^2, m1*k1^2, m1*k1^2/2) },
            _,
            { mass: 1.5, com: [0.01, 0, -0.2], inertia: [0.04, 0.04, 0.002, 0.001, 0, 0], unchecked: inertia },
        ],
    }",
];

/// Tokens a mutation may insert: every keyword of the language, punctuation, and
/// numbers from the harmless to the hostile.
const VOCABULARY: &[&str] = &[
    "robot",
    "pub",
    "gravity",
    "joints",
    "links",
    "convention",
    "base",
    "tool",
    "budget",
    "revolute",
    "prismatic",
    "theta",
    "d",
    "a",
    "alpha",
    "viscous",
    "coulomb",
    "rotor",
    "mass",
    "com",
    "inertia",
    "diag",
    "unchecked",
    "terms",
    "coefficients",
    "seconds",
    "rotx",
    "trans",
    "standard",
    "modified",
    "q",
    "q1",
    "q2",
    "q13",
    "qd1",
    "s1",
    "tau",
    "m1",
    "m2",
    "cx1",
    "Ixx2",
    "g0",
    "pi",
    "type",
    "self",
    "_",
    "__x",
    "dyngen_x",
    "r#type",
    "sin",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "::",
    ";",
    "+",
    "-",
    "*",
    "/",
    "^",
    "=",
    "#",
    "!",
    "'a",
    "\"s\"",
    "'c'",
    "0",
    "1",
    "-1",
    "0.5",
    "90deg",
    "1.5rad",
    "2f32",
    "0x10",
    "1e400",
    "1e-400",
    "0e999999999",
    "170141183460469231731687303715884105727",
    "170141183460469231731687303715884105728",
    "99999999999999999999999999999999999999999999",
    "1.00000000000000000000000000000000000001",
    "18446744073709551616",
    "4294967296",
    "1_000",
    "0.",
    "1e",
    "/0",
    "^17",
    "^99999999999",
];

/// Splits a description into tokens the mutations work on (identifiers, numbers with
/// suffixes, single punctuation characters); whitespace is dropped.
fn lex(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_alphanumeric() || c == '_' || c == '.' {
            let start = i;
            while i < chars.len()
                && (chars[i].is_alphanumeric() || chars[i] == '_' || chars[i] == '.')
            {
                i += 1;
            }
            out.push(chars[start..i].iter().collect());
        } else if c == '/' && chars.get(i + 1) == Some(&'/') {
            let start = i;
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
            out.push(chars[start..i].iter().collect::<String>() + "\n");
        } else {
            out.push(c.to_string());
            i += 1;
        }
    }
    out
}

/// One random edit of a token list.
fn mutate(tokens: &mut Vec<String>, rng: &mut SplitMix64) {
    if tokens.is_empty() {
        tokens.push(rng.pick(VOCABULARY).to_string());
        return;
    }
    let n = tokens.len();
    let i = rng.below(n);
    match rng.below(5) {
        0 => {
            tokens.remove(i);
        }
        1 => {
            let x = tokens[i].clone();
            tokens.insert(i, x);
        }
        2 => {
            let j = rng.below(n);
            tokens.swap(i, j);
        }
        3 => tokens[i] = rng.pick(VOCABULARY).to_string(),
        _ => tokens.insert(rng.below(n + 1), rng.pick(VOCABULARY).to_string()),
    }
}

/// The property: an answer, quickly; an error always says something and where.
fn check(text: &str) -> Result<Description, Errors> {
    let start = Instant::now();
    let out = std::panic::catch_unwind(|| parse_str(text)).unwrap_or_else(|_| {
        panic!("parse_str panicked on this input (add it to tests/corpus/syntax.txt):\n{text}")
    });
    let took = start.elapsed();
    assert!(
        took < Duration::from_secs(2),
        "parse_str took {took:?} on {text:?}"
    );
    match &out {
        Ok(d) => {
            assert!((1..=dyngen::syntax::MAX_JOINTS).contains(&d.spec.joints.len()));
        }
        Err(e) => {
            assert!(!e.0.is_empty(), "no error for {text:?}");
            for err in &e.0 {
                assert!(!err.message.trim().is_empty(), "empty message for {text:?}");
                assert!(
                    err.line >= 1 && err.column >= 1,
                    "no location: {err:?} for {text:?}"
                );
            }
        }
    }
    out
}

/// A description with one joint whose `a` is `value`.
fn with_value(value: &str) -> String {
    format!("robot R {{ joints: [revolute {{ theta: q1, d: 0, a: {value}, alpha: 0 }}] }}")
}

#[test]
fn seeds_are_valid() {
    for s in SEEDS {
        if let Err(e) = check(s) {
            panic!("seed does not parse:\n{s}\n{e}");
        }
    }
}

#[test]
fn corpus() {
    let text = include_str!("corpus/syntax.txt");
    let mut n = 0;
    for entry in text.split("\n%%\n") {
        // Lines starting with `#!` describe the entry and are not part of it.
        let input: String = entry
            .lines()
            .filter(|l| !l.starts_with("#!"))
            .collect::<Vec<_>>()
            .join("\n");
        let _ = check(&input);
        n += 1;
    }
    assert!(n >= 10, "corpus has {n} entries");
}

#[test]
fn errors_point_at_the_token() {
    let e = check(
        "robot R {\n  joints: [\n    revolute { theta: q1, d: 0, a: l/0, alpha: 0 },\n  ],\n}",
    )
    .unwrap_err();
    assert_eq!(e.0.len(), 1, "{e}");
    assert!(e.0[0].message.starts_with("division by zero"), "{e}");
    assert_eq!((e.0[0].line, e.0[0].column), (3, 38), "{e}");
    let e = check("robot R { joints: [revolute { theta: q1, d: 0, a: 1, alpha: 0 }], links: [{ mass: 1, inertia: diag(0, 0.35, 0) }] }").unwrap_err();
    assert!(
        e.0[0]
            .message
            .contains("triangle inequality Iyy ≤ Ixx + Izz: 0.35 > 0 + 0"),
        "{e}"
    );
}

#[test]
fn deep_nesting_and_long_values() {
    for depth in [31, 32, 33, 100, 10_000] {
        let v = format!("{}l{}", "(".repeat(depth), ")".repeat(depth));
        let r = check(&with_value(&v));
        assert_eq!(r.is_ok(), depth <= 32, "depth {depth}");
        let v = format!("{}l", "-".repeat(depth));
        let _ = check(&with_value(&v));
    }
    for n in [10, 256, 257, 100_000] {
        let v = vec!["l"; n].join(" + ");
        let r = check(&with_value(&v));
        assert_eq!(r.is_ok(), n <= 257, "{n} terms");
    }
    // Deeply nested brackets and braces where no value is expected.
    let _ = check(&format!(
        "robot R {{ joints: {}{} }}",
        "[".repeat(5000),
        "]".repeat(5000)
    ));
    let _ = check(&format!("robot R {}{}", "{".repeat(5000), "}".repeat(5000)));
    let _ = check(&"/// doc\n".repeat(2000));
}

#[test]
fn budget_and_physics_reach_the_limits() {
    let d = check("robot R { budget: { terms: 18446744073709551615, seconds: 1e38 }, joints: [revolute { theta: q1, d: 0, a: 1, alpha: 0 }] }").unwrap();
    assert_eq!(d.limits.terms, Some(usize::MAX));
    // Products of huge exact numbers overflow i128 and fall back to floating point.
    let _ = check("robot R { joints: [revolute { theta: q1, d: 0, a: 1, alpha: 0 }], links: [{ mass: 1, inertia: [1e30, 1e30, 1e30, 1e30, 1e30, 1e30] }] }");
    let _ = check("robot R { joints: [revolute { theta: q1, d: 0, a: 1, alpha: 0 }], links: [{ mass: 1, inertia: [1e-30, 1e-30, 1e-30, 1e-30, 1e-30, 1e-30] }] }");
}

#[test]
fn mutated_descriptions() {
    let mut rng = SplitMix64(seed());
    let lexed: Vec<Vec<String>> = SEEDS.iter().map(|s| lex(s)).collect();
    let (mut ok, mut err) = (0, 0);
    for _ in 0..cases(3000) {
        let mut t = rng.pick(&lexed).clone();
        for _ in 0..1 + rng.below(8) {
            mutate(&mut t, &mut rng);
        }
        match check(&t.join(" ")) {
            Ok(_) => ok += 1,
            Err(_) => err += 1,
        }
    }
    // The mutations must reach both outcomes, or they test nothing.
    assert!(ok > 10 && err > 10, "{ok} accepted, {err} rejected");
}

#[test]
fn random_numbers() {
    let mut rng = SplitMix64(seed() ^ 1);
    let suffixes = ["", "deg", "rad", "f64", "e", "e-", "u8", "_"];
    for _ in 0..cases(400) {
        let int = ((rng.next_u64() as u128) << 64 | rng.next_u64() as u128) >> rng.below(128);
        let frac = rng.next_u64() >> rng.below(64);
        let exp = rng.next_u64() as i64 >> rng.below(64);
        let pow = rng.below(40);
        let suffix = rng.pick(&suffixes);
        for v in [
            format!("{int}{suffix}"),
            format!("{int}.{frac}e{exp}"),
            format!("-{int}.{frac}{suffix}"),
            format!("({int} - {int})"),
            format!("l/({frac} - {frac})"),
            format!("{int}^{pow}"),
            format!("({int}*{int}*{int})^16/{frac}"),
            format!("1e{exp}"),
        ] {
            let _ = check(&with_value(&v));
            let _ = check(&format!(
                "robot R {{ joints: [revolute {{ theta: q1, d: 0, a: 1, alpha: 0 }}], \
                 links: [{{ mass: {v}, inertia: [{v}, {v}, {v}, {v}, 0, {v}] }}], \
                 budget: {{ terms: {v}, seconds: {v} }} }}"
            ));
        }
    }
}

#[test]
fn random_text() {
    let mut rng = SplitMix64(seed() ^ 2);
    let alphabet: Vec<char> = (' '..='~')
        .chain([
            '\n',
            '\t',
            'é',
            'θ',
            '₁',
            '∫',
            '\u{0}',
            '\u{200b}',
            '\u{1F600}',
        ])
        .collect();
    for _ in 0..cases(1000) {
        let len = rng.below(200);
        let s: String = (0..len).map(|_| *rng.pick(&alphabet)).collect();
        let _ = check(&s);
        let _ = check(&format!("robot R {{ {s} }}"));
        let _ = check(&with_value(&s));
    }
}
