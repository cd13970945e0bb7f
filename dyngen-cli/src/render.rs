//! The printed report: coefficient table, M, C, c, g and operation counts as text,
//! LaTeX or Markdown. The entries are `dyngen::symbolic::readable`'s, the same text as
//! the generated `*_FORMULAS` / `*_LATEX` constants.

use crate::standalone::CountRow;
use dyngen::model::JointKind;
use dyngen::symbolic::readable::{self, Style};
use dyngen::symbolic::text::{latexify, poly_text, tail_name};
use dyngen::symbolic::{Derivation, PolyData};

/// Output format.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Format {
    /// Plain text (`a1 + 2*a2*cos(q2)`).
    #[default]
    Text,
    /// LaTeX `align*` environments.
    Latex,
    /// Markdown with `$...$` math.
    Markdown,
}

/// A part of the report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// The dynamic coefficients and their definitions.
    Coefficients,
    /// M(q).
    Mass,
    /// C(q, q̇).
    Coriolis,
    /// c = C q̇.
    CoriolisVector,
    /// g(q).
    Gravity,
    /// Operation counts.
    Counts,
}

impl Section {
    /// Every section, in report order.
    pub const ALL: [Section; 6] = [
        Section::Coefficients,
        Section::Mass,
        Section::Coriolis,
        Section::CoriolisVector,
        Section::Gravity,
        Section::Counts,
    ];

    /// From its name on the command line.
    pub fn parse(s: &str) -> Option<Section> {
        Some(match s {
            "coefficients" | "a" => Section::Coefficients,
            "M" => Section::Mass,
            "C" => Section::Coriolis,
            "c" => Section::CoriolisVector,
            "g" => Section::Gravity,
            "counts" => Section::Counts,
            _ => return None,
        })
    }
}

/// A derivation to print.
pub struct Report<'a> {
    /// The derivation.
    pub d: &'a Derivation,
    /// The emitted operation counts and `sin_cos` calls.
    pub counts: &'a (Vec<CountRow>, u64),
    /// How to print.
    pub format: Format,
    /// Write each a_k as its definition in the physical parameters.
    pub physical: bool,
}

impl Report<'_> {
    fn style(&self) -> Style {
        match self.format {
            Format::Text => Style::Text,
            _ => Style::Latex,
        }
    }

    fn formula(&self, p: &PolyData) -> String {
        let r = readable::readable(self.d, p);
        if self.physical {
            let coefficient = |k: usize| {
                let def = self.coefficient(k);
                if self.d.coefficients[k].terms.len() == 1 {
                    def
                } else if self.format == Format::Text {
                    format!("({def})")
                } else {
                    format!("\\left({def}\\right)")
                }
            };
            return readable::render_with(self.d, &r, self.style(), &coefficient);
        }
        readable::render(self.d, &r, self.style())
    }

    fn coefficient(&self, k: usize) -> String {
        let d = self.d;
        let text = poly_text(&d.coefficients[k], &|v| tail_name(&d.tail[v]));
        match self.format {
            Format::Text => text,
            _ => latexify(&text),
        }
    }

    fn index(&self, i: usize, j: Option<usize>) -> String {
        let sep = if self.d.joint_count() >= 10 { "," } else { "" };
        match j {
            Some(j) => format!("{}{sep}{}", i + 1, j + 1),
            None => format!("{}", i + 1),
        }
    }

    /// The label of an entry: `M11` in text, `M_{11}` in LaTeX.
    fn label(&self, stem: &str, idx: &str) -> String {
        match self.format {
            Format::Text => format!("{stem}{idx}"),
            _ => format!("{stem}_{{{idx}}}"),
        }
    }

    /// (label, formula) rows of a section.
    fn rows(&self, s: Section) -> Vec<(String, String)> {
        let (d, n) = (self.d, self.d.joint_count());
        match s {
            Section::Coefficients => (0..d.coefficient_count())
                .map(|k| (self.label("a", &(k + 1).to_string()), self.coefficient(k)))
                .collect(),
            Section::Mass => (0..n)
                .flat_map(|i| (i..n).map(move |j| (i, j)))
                .map(|(i, j)| {
                    (
                        self.label("M", &self.index(i, Some(j))),
                        self.formula(&d.mass[i * n + j]),
                    )
                })
                .collect(),
            Section::Coriolis => (0..n * n)
                .map(|x| {
                    (
                        self.label("C", &self.index(x / n, Some(x % n))),
                        self.formula(&d.coriolis[x]),
                    )
                })
                .collect(),
            Section::CoriolisVector => (0..n)
                .map(|i| {
                    (
                        self.label("c", &self.index(i, None)),
                        self.formula(&d.coriolis_vector[i]),
                    )
                })
                .collect(),
            Section::Gravity => (0..n)
                .map(|i| {
                    (
                        self.label("g", &self.index(i, None)),
                        self.formula(&d.gravity[i]),
                    )
                })
                .collect(),
            Section::Counts => Vec::new(),
        }
    }

    fn title(&self, s: Section) -> &'static str {
        match (s, self.format) {
            (Section::Coefficients, _) => "Dynamic coefficients a_k (physical parameters)",
            (Section::Mass, _) => "Inertia matrix M(q) (symmetric: upper triangle)",
            (Section::Coriolis, Format::Text) => {
                "Coriolis matrix C(q, qd) (Christoffel symbols: Mdot - 2C is skew-symmetric)"
            }
            (Section::Coriolis, _) => {
                "Coriolis matrix C(q, q̇) (Christoffel symbols: Ṁ − 2C is skew-symmetric)"
            }
            (Section::CoriolisVector, Format::Text) => {
                "Coriolis and centrifugal torques c = C(q, qd) qd"
            }
            (Section::CoriolisVector, _) => "Coriolis and centrifugal torques c = C(q, q̇) q̇",
            (Section::Gravity, _) => "Gravity torques g(q)",
            (Section::Counts, _) => "Operation counts (expanded, term by term → emitted)",
        }
    }

    fn header(&self) -> String {
        let d = self.d;
        let kinds: String = d
            .kinds
            .iter()
            .map(|k| match k {
                JointKind::Revolute => 'R',
                JointKind::Prismatic => 'P',
            })
            .collect();
        let line = format!(
            "{}: N = {} joints ({kinds}), K = {} dynamic coefficients ({} enter τ)",
            d.spec.name,
            d.joint_count(),
            d.coefficient_count(),
            d.k_dynamics
        );
        match self.format {
            Format::Text => format!("{line}\n"),
            Format::Latex => format!("% {line}\n"),
            Format::Markdown => {
                format!("# {}\n\n{}\n", d.spec.name, &line[d.spec.name.len() + 2..])
            }
        }
    }

    fn counts(&self) -> String {
        let (rows, sincos) = self.counts;
        let mut s = String::new();
        match self.format {
            Format::Markdown => {
                s.push_str(&format!(
                    "## {}\n\n{sincos} revolute joints (one `sin_cos` each at most).\n\n\
                     | function | expanded mul | expanded add | emitted mul | emitted add | div | sin_cos |\n\
                     | --- | ---: | ---: | ---: | ---: | ---: | ---: |\n",
                    self.title(Section::Counts)
                ));
                for (name, [m0, a0, _, _], [m1, a1, d1, s1]) in rows {
                    s.push_str(&format!(
                        "| `{name}` | {m0} | {a0} | {m1} | {a1} | {d1} | {s1} |\n"
                    ));
                }
            }
            _ => {
                let c = if self.format == Format::Latex {
                    "% "
                } else {
                    ""
                };
                s.push_str(&format!(
                    "{c}{} ({sincos} revolute joints):\n",
                    self.title(Section::Counts)
                ));
                for (name, [m0, a0, _, _], [m1, a1, d1, s1]) in rows {
                    s.push_str(&format!(
                        "{c}  {name:>16}: {m0:>7} mul + {a0:>6} add  ->  {m1:>6} mul + {a1:>6} add + {d1} div, {s1} sin_cos\n"
                    ));
                }
            }
        }
        s
    }

    /// The report of `sections`.
    pub fn sections(&self, sections: &[Section]) -> String {
        let mut s = self.header();
        for sec in sections {
            s.push('\n');
            if *sec == Section::Counts {
                s.push_str(&self.counts());
                continue;
            }
            let rows = self.rows(*sec);
            match self.format {
                Format::Text => {
                    s.push_str(&format!("{}:\n", self.title(*sec)));
                    for (l, f) in rows {
                        s.push_str(&format!("  {l} = {f}\n"));
                    }
                }
                Format::Latex => {
                    s.push_str(&format!("% {}\n\\begin{{align*}}\n", self.title(*sec)));
                    let last = rows.len().saturating_sub(1);
                    for (i, (l, f)) in rows.iter().enumerate() {
                        let end = if i < last { " \\\\" } else { "" };
                        s.push_str(&format!("  {l} &= {f}{end}\n"));
                    }
                    s.push_str("\\end{align*}\n");
                }
                Format::Markdown => {
                    s.push_str(&format!("## {}\n\n", self.title(*sec)));
                    if *sec == Section::Coefficients {
                        s.push_str("| coefficient | definition |\n| --- | --- |\n");
                        for (l, f) in rows {
                            s.push_str(&format!("| ${l}$ | ${f}$ |\n"));
                        }
                    } else {
                        for (l, f) in rows {
                            s.push_str(&format!("- ${l} = {f}$\n"));
                        }
                    }
                }
            }
        }
        s
    }

    /// One entry by name (`a5`, `M11`, `C12`, `c1`, `g2`; `M1,10` with a comma).
    pub fn entry(&self, name: &str) -> Result<String, String> {
        let (d, n) = (self.d, self.d.joint_count());
        let bad = |why: String| format!("error: `--entry {name}`: {why}");
        let stem = name.chars().next().ok_or_else(|| bad("empty".into()))?;
        let rest = &name[stem.len_utf8()..];
        let parse = |s: &str| -> Result<usize, String> {
            s.parse::<usize>()
                .ok()
                .filter(|i| *i >= 1)
                .map(|i| i - 1)
                .ok_or_else(|| bad(format!("`{s}` is not an index (1, 2, ...)")))
        };
        let pair = |s: &str| -> Result<(usize, usize), String> {
            if let Some((i, j)) = s.split_once(',') {
                return Ok((parse(i)?, parse(j)?));
            }
            if n < 10 && s.len() == 2 {
                return Ok((parse(&s[..1])?, parse(&s[1..])?));
            }
            Err(bad(format!(
                "write a matrix entry as {stem}ij (or {stem}i,j), e.g. {stem}12"
            )))
        };
        let check = |i: usize, lim: usize| {
            if i < lim {
                Ok(())
            } else {
                Err(bad(format!("index {} is out of range 1..={lim}", i + 1)))
            }
        };
        let (label, formula) =
            match stem {
                'a' => {
                    let k = parse(rest)?;
                    check(k, d.coefficient_count())?;
                    (self.label("a", &(k + 1).to_string()), self.coefficient(k))
                }
                'M' | 'C' => {
                    let (i, j) = pair(rest)?;
                    check(i, n)?;
                    check(j, n)?;
                    let p = if stem == 'M' {
                        &d.mass[i * n + j]
                    } else {
                        &d.coriolis[i * n + j]
                    };
                    (
                        self.label(&stem.to_string(), &self.index(i, Some(j))),
                        self.formula(p),
                    )
                }
                'c' | 'g' => {
                    let i = parse(rest)?;
                    check(i, n)?;
                    let p = if stem == 'c' {
                        &d.coriolis_vector[i]
                    } else {
                        &d.gravity[i]
                    };
                    (
                        self.label(&stem.to_string(), &self.index(i, None)),
                        self.formula(p),
                    )
                }
                _ => return Err(bad(
                    "expected a coefficient (a5) or an entry of M, C, c or g (M11, C12, c1, g2)"
                        .into(),
                )),
            };
        Ok(match self.format {
            Format::Markdown => format!("${label} = {formula}$\n"),
            _ => format!("{label} = {formula}\n"),
        })
    }
}
