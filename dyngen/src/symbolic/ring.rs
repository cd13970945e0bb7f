//! The polynomial ring the derivation works in, and the few operations on it that
//! know about joints: the Pythagorean reduction and the derivative in q_i; the stage-2
//! ring of the dynamic coefficients; polynomials as plain data ([`plain`]).
//!
//! Variables, in this (lexicographic) order:
//! s₁…s_N, c₁…c_N (sin/cos of revolute joint variables), q₁…q_N (prismatic joint
//! variables), q̇₁…q̇_N, q̈₁…q̈_N, sign(q̇₁)…sign(q̇_N), then the "tail": sines and
//! cosines of constant angles that are not multiples of π/2, π where it enters a
//! length, and the model's parameters (stage 1), or the dynamic coefficients a₁…a_K
//! (stage 2, [`Layout::in_coefficients`]).
//! Putting s_i before c_i makes s_i² the leading term of s_i² + c_i² − 1, so
//! reduction modulo these relations leaves every s_i with degree at most one — a
//! canonical form in which equal quantities are equal polynomials.

use super::spec::Ratio;
use super::{DeriveError, PolyData, Term};
use crate::model::JointKind;
use std::sync::Arc;
use symbolica::prelude::*;

/// The per-joint variable groups, in order: sin and cos of revolute joint variables,
/// prismatic joint variables, q̇, q̈, and sign(q̇) (for Coulomb friction).
pub const GROUPS: [&str; 6] = ["s", "c", "q", "qd", "qdd", "sg"];

/// Polynomials with rational coefficients.
pub type Poly = MultivariatePolynomial<Q, u16>;

/// A variable layout (one per stage).
#[derive(Clone)]
pub struct Layout {
    /// Number of joints.
    pub n: usize,
    /// Joint kinds.
    pub kinds: Vec<JointKind>,
    /// Display names of all variables, in order.
    pub names: Vec<String>,
    /// Index of the first tail variable: the tail is the variables after the joints'
    /// (parameters, π, sin/cos of angles; or the a_k).
    pub tail: usize,
    /// Pairs (sin, cos) of tail variables tied by sin² + cos² = 1.
    pub trig_pairs: Vec<(usize, usize)>,
    vars: Arc<Vec<PolyVariable>>,
    zero: Poly,
    relations: Vec<Poly>,
}

impl Layout {
    /// A layout for `n` joints with the given tail variable names and the tail's
    /// (sin, cos) pairs, as offsets into the tail.
    pub fn new(
        kinds: &[JointKind],
        tail_names: &[String],
        tail_pairs: &[(usize, usize)],
        tag: &str,
    ) -> Layout {
        let n = kinds.len();
        let mut names = Vec::new();
        for p in GROUPS {
            for i in 1..=n {
                names.push(format!("{p}{i}"));
            }
        }
        let tail = names.len();
        names.extend(tail_names.iter().cloned());
        // Symbolica symbols carry a stage tag so two layouts never share a symbol
        // with a different meaning.
        let vars: Vec<PolyVariable> = names
            .iter()
            .enumerate()
            .map(|(i, _)| PolyVariable::from(symbol!(&format!("dyngen_{tag}_v{i}"))))
            .collect();
        let vars = Arc::new(vars);
        let zero = Poly::new(&Q, None, vars.clone());
        let trig_pairs: Vec<(usize, usize)> = tail_pairs
            .iter()
            .map(|(s, c)| (tail + s, tail + c))
            .collect();
        let mut layout = Layout {
            n,
            kinds: kinds.to_vec(),
            names,
            tail,
            trig_pairs,
            vars,
            zero,
            relations: Vec::new(),
        };
        let mut rel = Vec::new();
        for (i, kind) in kinds.iter().enumerate() {
            if *kind == JointKind::Revolute {
                rel.push(layout.pythagoras(layout.sin_index(i), layout.cos_index(i)));
            }
        }
        for &(s, c) in &layout.trig_pairs.clone() {
            rel.push(layout.pythagoras(s, c));
        }
        layout.relations = rel;
        layout
    }

    fn pythagoras(&self, s: usize, c: usize) -> Poly {
        &(&(&self.var(s) * &self.var(s)) + &(&self.var(c) * &self.var(c))) - &self.one()
    }

    /// The variable with index `i` as a Symbolica expression.
    pub fn atom(&self, i: usize) -> Atom {
        self.vars[i].to_atom()
    }

    /// Number of variables.
    pub fn nvars(&self) -> usize {
        self.names.len()
    }
    /// Index of s_i (0-based joint).
    pub fn sin_index(&self, i: usize) -> usize {
        i
    }
    /// Index of c_i.
    pub fn cos_index(&self, i: usize) -> usize {
        self.n + i
    }
    /// Index of q_i.
    pub fn position_index(&self, i: usize) -> usize {
        2 * self.n + i
    }
    /// Index of q̇_i.
    pub fn velocity_index(&self, i: usize) -> usize {
        3 * self.n + i
    }
    /// Index of q̈_i.
    pub fn acceleration_index(&self, i: usize) -> usize {
        4 * self.n + i
    }

    /// Index of sign(q̇_i).
    pub fn velocity_sign_index(&self, i: usize) -> usize {
        5 * self.n + i
    }

    /// The zero polynomial.
    pub fn zero(&self) -> Poly {
        self.zero.clone()
    }
    /// The constant one.
    pub fn one(&self) -> Poly {
        self.zero.one()
    }
    /// A rational constant.
    pub fn rational(&self, num: i128, den: i128) -> Poly {
        if num == 0 {
            return self.zero();
        }
        self.zero.constant(Rational::new(num, den))
    }
    /// The variable with index `i`.
    pub fn var(&self, i: usize) -> Poly {
        let mut e = vec![0u16; self.nvars()];
        e[i] = 1;
        self.zero.monomial(Q.one(), e)
    }

    /// Normal form modulo s_i² + c_i² − 1 (and the tail's trig pairs).
    pub fn reduce(&self, p: &Poly) -> Poly {
        if self.relations.is_empty() || p.is_zero() {
            return p.clone();
        }
        p.reduce(&self.relations)
    }

    /// The stage-2 ring: this ring's joint variables, then a₁…a_K as the tail.
    pub fn in_coefficients(&self, k: usize) -> Layout {
        let a_names: Vec<String> = (1..=k).map(|k| format!("a{k}")).collect();
        Layout::new(&self.kinds, &a_names, &[], "s2")
    }

    /// The terms of `p` that depend on a joint variable: `p` up to a constant, where
    /// the tail (parameters) counts as constant.
    pub fn joint_terms(&self, p: &Poly) -> Poly {
        let mut out = self.zero();
        for term in p {
            if term.exponents[..self.tail].iter().any(|e| *e > 0) {
                let mono = self
                    .zero()
                    .monomial(term.coefficient.clone(), term.exponents.to_vec());
                out = &out + &mono;
            }
        }
        out
    }

    /// A polynomial in the tail variables alone as plain data in those variables
    /// (variable index − [`Layout::tail`]).
    pub fn plain_in_tail(&self, p: &Poly) -> Result<PolyData, DeriveError> {
        let mut d = plain(p)?;
        for t in &mut d.terms {
            for v in &mut t.vars {
                v.0 -= self.tail;
            }
        }
        Ok(d)
    }

    /// ∂p/∂q_i, reduced: for a revolute joint c_i ∂p/∂s_i − s_i ∂p/∂c_i.
    pub fn d_dq(&self, p: &Poly, i: usize) -> Poly {
        match self.kinds[i] {
            JointKind::Revolute => {
                let ds = p.derivative(self.sin_index(i));
                let dc = p.derivative(self.cos_index(i));
                self.reduce(
                    &(&(&self.var(self.cos_index(i)) * &ds)
                        - &(&self.var(self.sin_index(i)) * &dc)),
                )
            }
            JointKind::Prismatic => p.derivative(self.position_index(i)),
        }
    }
}

/// `p` as plain data: its terms in Symbolica's order, each coefficient as a [`Ratio`]
/// ([`ratio_of`]).
pub fn plain(p: &Poly) -> Result<PolyData, DeriveError> {
    let mut terms = Vec::with_capacity(p.nterms());
    for t in p {
        let coeff = ratio_of(t.coefficient).ok_or_else(|| {
            DeriveError::TooLarge("a coefficient is outside the range of f64 and i128".into())
        })?;
        let vars = t
            .exponents
            .iter()
            .enumerate()
            .filter(|(_, e)| **e > 0)
            .map(|(i, e)| (i, *e))
            .collect();
        terms.push(Term { coeff, vars });
    }
    Ok(PolyData { terms })
}

/// Plain data of every polynomial of `ps`, in order ([`plain`]).
pub fn plain_all(ps: &[Poly]) -> Result<Vec<PolyData>, DeriveError> {
    ps.iter().map(plain).collect()
}

/// |c| to about an ulp (∞ beyond 2⁷⁴): for comparing the sizes of exact coefficients.
pub fn magnitude(c: &Rational) -> f64 {
    c.to_f64().abs()
}

/// The largest |v| of a row's exact entries (see [`magnitude`]); 0 for none.
pub fn largest_magnitude<'a>(values: impl Iterator<Item = &'a Rational>) -> f64 {
    values.map(magnitude).fold(0.0, f64::max)
}

/// x −= c y for sparse rows of exact rationals, dropping the entries that cancel.
pub fn subtract_scaled<K: Ord + Clone>(
    x: &mut std::collections::BTreeMap<K, Rational>,
    y: &std::collections::BTreeMap<K, Rational>,
    c: &Rational,
) {
    for (m, v) in y {
        let e = x.get(m).cloned().unwrap_or_else(|| Q.zero());
        let n = Q.sub(&e, &Q.mul(v, c));
        if Q.is_zero(&n) {
            x.remove(m);
        } else {
            x.insert(m.clone(), n);
        }
    }
}

/// A coefficient as an `i128` [`Ratio`]: exact when numerator and denominator fit,
/// else the nearest `f64` (exactly, as a dyadic fraction), which is what the emitted
/// code computes with anyway. Exact rationals with long numerators and denominators
/// come from the sines and cosines of constant angles ([`super::setup`]). `None` above
/// about 10²² ([`Ratio::near_f64`]).
pub fn ratio_of(c: &Rational) -> Option<Ratio> {
    // Symbolica keeps rationals in lowest terms with a positive denominator.
    if let (Ok(num), Ok(den)) = (
        i128::try_from(c.numerator()),
        i128::try_from(c.denominator()),
    ) {
        return Some(Ratio { num, den });
    }
    let (n, d) = (c.numerator().to_string(), c.denominator().to_string());
    Ratio::near_f64(approx_quotient(&n, &d))
}

/// n/d for integers written in decimal (d > 0), to within an ulp or two: the leading
/// 30 digits of each, scaled by the difference of their lengths.
fn approx_quotient(n: &str, d: &str) -> f64 {
    let (neg, n) = match n.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, n),
    };
    let lead = |s: &str| -> (f64, i32) {
        let k = s.len().min(30);
        let head: f64 = s[..k].parse().unwrap_or(f64::NAN);
        (head, (s.len() - k) as i32)
    };
    let ((hn, en), (hd, ed)) = (lead(n), lead(d));
    let q = hn / hd;
    let x: f64 = format!("{q:e}")
        .split_once('e')
        .and_then(|(m, e)| {
            let e: i32 = e.parse().ok()?;
            format!("{m}e{}", e + en - ed).parse().ok()
        })
        .unwrap_or(f64::NAN);
    if neg {
        -x
    } else {
        x
    }
}

/// A 3-vector of polynomials.
pub type V3 = [Poly; 3];

/// a × b.
pub fn cross(a: &V3, b: &V3) -> V3 {
    [
        &(&a[1] * &b[2]) - &(&a[2] * &b[1]),
        &(&a[2] * &b[0]) - &(&a[0] * &b[2]),
        &(&a[0] * &b[1]) - &(&a[1] * &b[0]),
    ]
}

/// a · b.
pub fn dot(a: &V3, b: &V3) -> Poly {
    &(&(&a[0] * &b[0]) + &(&a[1] * &b[1])) + &(&a[2] * &b[2])
}

/// a + b.
pub fn add(a: &V3, b: &V3) -> V3 {
    [&a[0] + &b[0], &a[1] + &b[1], &a[2] + &b[2]]
}

#[cfg(test)]
#[path = "ring_tests.rs"]
mod tests;
