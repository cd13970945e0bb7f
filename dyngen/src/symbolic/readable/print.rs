//! Printing: a [`Readable`] entry as plain text or LaTeX, its numbers exact (factored
//! where that keeps them short) and its terms in the order collection gave them.

use super::{Derivation, Factor, Group, Ratio, Readable, Rest};

/// Plain text or LaTeX.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// `2*a2*cos(q2)`, `a5*cos(q1+q2)`, `qd1^2`.
    Text,
    /// `2\,a_{2}\,\cos q_{2}`, `a_{5}\,\cos(q_{1}+q_{2})`, `\dot q_{1}^{2}`.
    Latex,
}

fn gcd(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.abs(), b.abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The positive rational content of some coefficients, with the sign of the first.
fn content(cs: &[Ratio]) -> Ratio {
    let mut num = 0;
    let mut den = 1i128;
    for c in cs {
        num = gcd(num, c.num);
        den = match den.checked_mul(c.den / gcd(den, c.den)) {
            Some(x) => x,
            None => return Ratio::ONE,
        };
    }
    let sign = if cs.first().is_some_and(|c| c.num < 0) {
        -1
    } else {
        1
    };
    let k = Ratio::new(sign * num.max(1), den).unwrap_or(Ratio::ONE);
    // Factoring is for short exact numbers, 1/2·(3 cos q₂ + 5 sin q₂). Where the content
    // or a quotient would print as a decimal (the rationals of a constant angle's sine
    // and cosine have denominators near 2⁵⁵), 1e-19·(7.9e17 cos … + 2.1e17 cos …) would
    // hide the terms' own numbers: keep those.
    let big = |r: Ratio| r.den > 1 << 53 || r.num.abs() > 1 << 53;
    if big(k) || cs.iter().any(|c| big(divide(*c, k))) {
        return Ratio::int(sign);
    }
    k
}

fn divide(c: Ratio, by: Ratio) -> Ratio {
    Ratio::new(by.den, by.num)
        .and_then(|inv| c.checked_mul(inv))
        .unwrap_or(c)
}

struct Printer<'a> {
    d: &'a Derivation,
    style: Style,
    /// How a_k is written (default: its name).
    coefficient: Option<&'a dyn Fn(usize) -> String>,
}

impl Printer<'_> {
    fn mul(&self) -> &'static str {
        match self.style {
            Style::Text => "*",
            Style::Latex => "\\,",
        }
    }

    fn var(&self, v: usize, e: u16) -> String {
        let name = self.d.var_name(v);
        match (self.style, e) {
            (Style::Text, 1) => name,
            (Style::Text, _) => format!("{name}^{e}"),
            (Style::Latex, 1) => super::super::text::latexify(&name),
            (Style::Latex, _) => format!("{}^{{{e}}}", super::super::text::latexify(&name)),
        }
    }

    fn number(&self, r: Ratio) -> String {
        let text = super::super::text::number(r);
        match self.style {
            Style::Latex if r.den != 1 && text.contains('/') => {
                format!("\\frac{{{}}}{{{}}}", r.num, r.den)
            }
            _ => text,
        }
    }

    fn angle(&self, freq: &[i32]) -> (String, bool) {
        let mut s = String::new();
        let mut parts = 0;
        for (j, &k) in freq.iter().enumerate() {
            if k == 0 {
                continue;
            }
            let q = match self.style {
                Style::Text => format!("q{}", j + 1),
                Style::Latex => format!("q_{{{}}}", j + 1),
            };
            if parts > 0 {
                s.push(if k < 0 { '-' } else { '+' });
            } else if k < 0 {
                s.push('-');
            }
            if k.abs() != 1 {
                s.push_str(&k.abs().to_string());
                s.push_str(match self.style {
                    Style::Text => "*",
                    Style::Latex => " ",
                });
            }
            s.push_str(&q);
            parts += 1;
        }
        // θ_j = q_j + o_j where joint j's offset is absorbed: n·θ = n·q + Σ n_j o_j.
        let phase: f64 = freq
            .iter()
            .enumerate()
            .filter_map(|(j, &k)| Some(f64::from(k) * self.d.absorbed_offset(j)?))
            .sum();
        if phase != 0.0 {
            s.push_str(&signed(phase));
        }
        let simple = parts == 1 && freq.iter().all(|k| k.abs() <= 1) && phase == 0.0;
        (s, simple)
    }

    /// sin or cos of joint j's angle to the power e: `sin(q2)^2`, `\sin^{2} q_{2}`, with
    /// the offset written out where it is absorbed (`cos(q6-1.7453292519943295)`).
    fn single(&self, j: usize, sin: bool, e: u16) -> String {
        let fun = if sin { "sin" } else { "cos" };
        let phase = self.d.absorbed_offset(j).map(signed);
        match (self.style, e, phase) {
            (Style::Text, 1, p) => format!("{fun}(q{}{})", j + 1, p.unwrap_or_default()),
            (Style::Text, _, p) => format!("{fun}(q{}{})^{e}", j + 1, p.unwrap_or_default()),
            (Style::Latex, 1, None) => format!("\\{fun} q_{{{}}}", j + 1),
            (Style::Latex, _, None) => format!("\\{fun}^{{{e}}} q_{{{}}}", j + 1),
            (Style::Latex, 1, Some(p)) => format!("\\{fun}(q_{{{}}}{p})", j + 1),
            (Style::Latex, _, Some(p)) => format!("\\{fun}^{{{e}}}(q_{{{}}}{p})", j + 1),
        }
    }

    fn factor(&self, f: &Factor) -> Option<String> {
        match f {
            Factor::One => None,
            Factor::Harmonic { freq, sin } => {
                let (angle, simple) = self.angle(freq);
                let fun = if *sin { "sin" } else { "cos" };
                Some(match (self.style, simple) {
                    (Style::Text, _) => format!("{fun}({angle})"),
                    (Style::Latex, true) => format!("\\{fun} {angle}"),
                    (Style::Latex, false) => format!("\\{fun}({angle})"),
                })
            }
            Factor::Product(p) => {
                let parts: Vec<String> = p
                    .iter()
                    .map(|(j, sin, e)| self.single(*j, *sin, *e))
                    .collect();
                Some(parts.join(self.mul()))
            }
        }
    }

    fn rest(&self, r: &Rest) -> Option<String> {
        if r.is_empty() {
            return None;
        }
        Some(
            r.iter()
                .map(|(v, e)| self.var(*v, *e))
                .collect::<Vec<_>>()
                .join(self.mul()),
        )
    }

    fn paren(&self, s: &str) -> String {
        match self.style {
            Style::Text => format!("({s})"),
            Style::Latex => format!("\\left({s}\\right)"),
        }
    }

    /// A product of a (positive) number and factors; "1" when empty.
    fn product(&self, mag: Ratio, factors: Vec<String>) -> String {
        let mut f = Vec::new();
        if mag != Ratio::ONE || factors.is_empty() {
            f.push(self.number(mag));
        }
        f.extend(factors);
        f.join(self.mul())
    }

    /// Σ signed pieces.
    fn sum(&self, pieces: &[(bool, String)]) -> String {
        let mut s = String::new();
        for (i, (neg, body)) in pieces.iter().enumerate() {
            match (i, neg) {
                (0, false) => {}
                (0, true) => s.push('-'),
                (_, false) => s.push_str(" + "),
                (_, true) => s.push_str(" - "),
            }
            s.push_str(body);
        }
        s
    }

    /// Σ coeff · rest, with `lead` (the trigonometric factor) in front of each term.
    /// Returns (negative, body); the body has no leading sign.
    fn part(
        &self,
        scale: Ratio,
        lead: Vec<String>,
        trig: Option<String>,
        terms: &[(Ratio, Rest)],
    ) -> (bool, String) {
        let coeffs: Vec<Ratio> = terms.iter().map(|(c, _)| divide(*c, scale)).collect();
        if terms.len() == 1 {
            let c = coeffs[0];
            let mut f = lead;
            match self.style {
                // Text reads like the textbook: a₂ sin q₂ q̇₁²; LaTeX puts the angle
                // functions last so that `\sin q_2 \dot q_1` cannot be misread.
                Style::Text => {
                    f.extend(trig);
                    f.extend(self.rest(&terms[0].1));
                }
                Style::Latex => {
                    f.extend(self.rest(&terms[0].1));
                    f.extend(trig);
                }
            }
            return (
                c.num < 0,
                self.product(
                    Ratio {
                        num: c.num.abs(),
                        den: c.den,
                    },
                    f,
                ),
            );
        }
        let k = content(&coeffs);
        let inner: Vec<(bool, String)> = terms
            .iter()
            .zip(&coeffs)
            .map(|((_, r), c)| {
                let c = divide(*c, k);
                let f: Vec<String> = self.rest(r).into_iter().collect();
                (
                    c.num < 0,
                    self.product(
                        Ratio {
                            num: c.num.abs(),
                            den: c.den,
                        },
                        f,
                    ),
                )
            })
            .collect();
        let mut f = lead;
        f.extend(trig);
        f.push(self.paren(&self.sum(&inner)));
        (
            k.num < 0,
            self.product(
                Ratio {
                    num: k.num.abs(),
                    den: k.den,
                },
                f,
            ),
        )
    }

    fn group(&self, g: &Group) -> (bool, String) {
        let mut lead: Vec<String> = g
            .coefficient
            .iter()
            .map(|v| match self.coefficient {
                Some(f) => f(*v - self.d.a_start()),
                None => self.var(*v, 1),
            })
            .collect();
        lead.extend(g.common.iter().map(|(v, e)| self.var(*v, *e)));
        if g.parts.len() == 1 {
            let (f, terms) = &g.parts[0];
            return self.part(Ratio::ONE, lead, self.factor(f), terms);
        }
        let all: Vec<Ratio> = g
            .parts
            .iter()
            .flat_map(|(_, t)| t.iter().map(|(c, _)| *c))
            .collect();
        let k = content(&all);
        let inner: Vec<(bool, String)> = g
            .parts
            .iter()
            .map(|(f, terms)| self.part(k, Vec::new(), self.factor(f), terms))
            .collect();
        let body = self.sum(&inner);
        if lead.is_empty() && k == Ratio::ONE {
            return (false, body);
        }
        let mut f = lead;
        f.push(self.paren(&body));
        (
            k.num < 0,
            self.product(
                Ratio {
                    num: k.num.abs(),
                    den: k.den,
                },
                f,
            ),
        )
    }

    fn entry(&self, r: &Readable) -> String {
        if r.groups.is_empty() {
            return "0".into();
        }
        let pieces: Vec<(bool, String)> = r.groups.iter().map(|g| self.group(g)).collect();
        self.sum(&pieces)
    }
}

/// Renders a readable entry.
pub fn render(d: &Derivation, r: &Readable, style: Style) -> String {
    Printer {
        d,
        style,
        coefficient: None,
    }
    .entry(r)
}

/// Renders a readable entry with a_k written by `coefficient(k)` (0-based k), e.g.
/// as its definition in parentheses.
pub fn render_with(
    d: &Derivation,
    r: &Readable,
    style: Style,
    coefficient: &dyn Fn(usize) -> String,
) -> String {
    Printer {
        d,
        style,
        coefficient: Some(coefficient),
    }
    .entry(r)
}

/// `+x` or `-x`, x's shortest round-trip decimal: `+0.15`, `-1.7453292519943295`.
fn signed(x: f64) -> String {
    if x < 0.0 {
        format!("-{}", -x)
    } else {
        format!("+{x}")
    }
}
