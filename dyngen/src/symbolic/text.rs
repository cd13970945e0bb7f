//! Formula text: the plain-text and LaTeX spelling of polynomials that the report, the
//! generated documentation and the `*_FORMULAS`/`*_LATEX` constants share. Below both
//! [`super::emit`] and [`super::readable`], so neither imports the other.

use super::setup::TailVar;
use super::spec::Ratio;
use super::PolyData;

/// Text of a tail polynomial, e.g. `Izz1 + m1*d1^2`.
pub fn poly_text(p: &PolyData, name: &dyn Fn(usize) -> String) -> String {
    if p.terms.is_empty() {
        return "0".into();
    }
    let mut s = String::new();
    for (i, t) in p.terms.iter().rev().enumerate() {
        let neg = t.coeff.num < 0;
        let mag = Ratio {
            num: t.coeff.num.abs(),
            den: t.coeff.den,
        };
        if i == 0 {
            if neg {
                s.push('-');
            }
        } else {
            s.push_str(if neg { " - " } else { " + " });
        }
        let mut factors: Vec<String> = Vec::new();
        if mag != Ratio::ONE || t.vars.is_empty() {
            factors.push(number(mag));
        }
        for (v, e) in &t.vars {
            let nm = name(*v);
            factors.push(if *e == 1 { nm } else { format!("{nm}^{e}") });
        }
        s.push_str(&factors.join("*"));
    }
    s
}

/// Turns dyngen's plain formula text into LaTeX: `a12` → `a_{12}`, `qd3` → `\dot q_{3}`,
/// `c2^2` → `c_{2}^{2}`, `*` → thin space, `Ixx1` → `I_{xx,1}`.
pub fn latexify(text: &str) -> String {
    let mut out = String::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_ascii_alphabetic() {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let word: String = chars[start..i].iter().collect();
            let split = word
                .find(|ch: char| ch.is_ascii_digit())
                .unwrap_or(word.len());
            let (stem, idx) = word.split_at(split);
            let base = match stem {
                "qd" => "\\dot q".to_string(),
                "qdd" => "\\ddot q".to_string(),
                "sg" => "\\operatorname{sgn}\\dot q".to_string(),
                "pi" => "\\pi".to_string(),
                "sin" => "\\sin".to_string(),
                "cos" => "\\cos".to_string(),
                s if s.len() > 1 && s.starts_with('I') => format!("I_{{{}", &s[1..]),
                s if s.len() > 1 => format!("\\mathrm{{{s}}}"),
                s => s.to_string(),
            };
            let opened = base.starts_with("I_{");
            if idx.is_empty() {
                out.push_str(&base);
                if opened {
                    out.push('}');
                }
            } else if opened {
                out.push_str(&format!("{base},{idx}}}"));
            } else {
                out.push_str(&format!("{base}_{{{idx}}}"));
            }
            continue;
        }
        match c {
            '*' => out.push_str("\\,"),
            '^' => {
                i += 1;
                let start = i;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
                let e: String = chars[start..i].iter().collect();
                out.push_str(&format!("^{{{e}}}"));
                continue;
            }
            _ => out.push(c),
        }
        i += 1;
    }
    out
}

/// Text name of a stage-1 tail variable.
pub fn tail_name(t: &TailVar) -> String {
    match t {
        TailVar::Param(p) => p.clone(),
        TailVar::Sin(e) => format!("sin({e})"),
        TailVar::Cos(e) => format!("cos({e})"),
        TailVar::Pi => "pi".into(),
    }
}

/// A coefficient as text: `3`, `1/2`, or, for one with more digits than an `f64`
/// holds (from the sine or cosine of a constant angle), its decimal value.
pub(crate) fn number(r: Ratio) -> String {
    const DIGITS: i128 = 1 << 53;
    if r.den > DIGITS || r.num.abs() > DIGITS {
        format!("{}", r.to_f64())
    } else {
        r.to_string()
    }
}
