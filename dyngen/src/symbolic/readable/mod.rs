//! Readable formulas: an entry of M, C, c or g (a polynomial in s_i = sin q_i,
//! c_i = cos q_i, prismatic q_i, q̇_i and the a_k) written the way a textbook writes
//! it — collected by a_k, with angle sums folded where that shortens the term
//! (cos(q1+q2) rather than c1 c2 − s1 s2), exact rational coefficients, and a fixed
//! order, as plain text or LaTeX.
//!
//! Method: the terms of an entry are grouped by their a_k and by their monomial in the
//! non-trigonometric variables (q̇, q̈, prismatic q, sign q̇). Each group's trigonometric
//! polynomial is also rewritten in harmonic form by product to sum (cos x =
//! (e^{ix} + e^{−ix})/2, sin x = (e^{ix} − e^{−ix})/(2i), collected by integer
//! frequency vectors n into cos(n·q) and sin(n·q)); the form with fewer terms is kept
//! (the product form on a tie). Then the terms are collected again by their
//! trigonometric factor (`collect`; the harmonic form by `harmonic`), and `print`
//! writes the result as text or LaTeX. Plain data only: no Symbolica.

mod collect;
mod harmonic;
mod print;

use super::spec::Ratio;
use super::{Derivation, PolyData};
use collect::{by_coefficient, collect_by_factor, common_positions, factor_key, rest_key};
pub use print::{render, render_with, Style};
use std::collections::BTreeMap;

/// A trigonometric factor of a term.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Factor {
    /// No trigonometric factor.
    One,
    /// cos(n·q) or sin(n·q), n normalised so that its first nonzero entry is positive.
    Harmonic {
        /// The integer frequency vector n (one entry per joint).
        freq: Vec<i32>,
        /// sin rather than cos.
        sin: bool,
    },
    /// A product of powers of sines and cosines of single joint angles:
    /// (joint, sin rather than cos, power), increasing joint.
    Product(Vec<(usize, bool, u16)>),
}

/// A monomial in the non-trigonometric variables: (stage-2 variable, power).
pub type Rest = Vec<(usize, u16)>;

/// A trigonometric polynomial: monomial in s_i, c_i → coefficient.
type TrigPoly = BTreeMap<Vec<(usize, u16)>, Ratio>;

/// One a_k group of an entry: `a_k · Σ factor · Σ coeff · rest`.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    /// The stage-2 variable of a_k; `None` for terms without a coefficient.
    pub coefficient: Option<usize>,
    /// A monomial in prismatic joint positions common to every term, written once
    /// after a_k (`2*a6*q3*(...)`).
    pub common: Rest,
    /// (trigonometric factor, its polynomial in the other variables), in order.
    pub parts: Vec<(Factor, Vec<(Ratio, Rest)>)>,
}

/// An entry in readable form: Σ over groups, in increasing k.
#[derive(Clone, Debug, PartialEq)]
pub struct Readable {
    /// The groups.
    pub groups: Vec<Group>,
}

/// The readable form of an entry that is linear in the coefficients.
pub fn readable(d: &Derivation, p: &PolyData) -> Readable {
    let n = d.joint_count();
    let by_group = by_coefficient(n, d.a_start(), p);
    let collected = collect_by_factor(n, &by_group);
    let mut groups = Vec::new();
    // a_k in increasing k; terms without a coefficient last.
    let mut keys: Vec<Option<usize>> = collected.keys().copied().collect();
    keys.sort_by_key(|k| k.unwrap_or(usize::MAX));
    for key in keys {
        let mut parts: Vec<(Factor, Vec<(Ratio, Rest)>)> = collected[&key]
            .iter()
            .map(|(f, rs)| {
                let mut terms: Vec<(Ratio, Rest)> = rs
                    .iter()
                    .filter(|(_, c)| **c != Ratio::ZERO)
                    .map(|(r, c)| (*c, r.clone()))
                    .collect();
                terms.sort_by_key(|(_, r)| rest_key(r));
                (f.clone(), terms)
            })
            .filter(|(_, t)| !t.is_empty())
            .collect();
        parts.sort_by_key(|(f, _)| factor_key(f));
        if parts.is_empty() {
            continue;
        }
        let common = common_positions(n, &mut parts);
        groups.push(Group {
            coefficient: key,
            common,
            parts,
        });
    }
    Readable { groups }
}

/// An entry as plain text: `a1 + 2*a2*cos(q2)`, `a4*cos(q1) + a5*cos(q1+q2)`,
/// `-a2*sin(q2)*(2*qd1*qd2 + qd2^2)`.
pub fn text(d: &Derivation, p: &PolyData) -> String {
    render(d, &readable(d, p), Style::Text)
}

/// An entry as LaTeX: `a_{1} + 2\,a_{2}\,\cos q_{2}`.
pub fn latex(d: &Derivation, p: &PolyData) -> String {
    render(d, &readable(d, p), Style::Latex)
}
