//! Regrouping into dynamic coefficients.
//!
//! Every entry of M and g is Σ_t φ_t(q) p_t(π): φ_t a monomial in s_i, c_i and
//! prismatic q_i, p_t a polynomial in the parameters. The dynamic coefficients
//! a₁…a_K are a basis of the ℚ-span of all p_t, built greedily in a fixed order
//! (entries M₁₁, M₁₂, …, M_NN, then g₁…g_N; within an entry, monomials by degree,
//! then by exponents) from the p_t themselves, each scaled to coprime integer
//! coefficients with a positive leading term (or, where those integers would exceed
//! 10⁶, as with the sines and cosines of constant angles, scaled to a leading
//! coefficient 1). Each p_t is then an exact rational
//! combination of the a_k, so every entry becomes linear in a.

use super::ring::{Layout, Poly};
use super::DeriveError;
use std::collections::{BTreeMap, HashMap};
use symbolica::prelude::*;

type Sparse = BTreeMap<usize, Rational>;
/// Terms of one entry grouped by (degree, configuration exponents).
type Groups = BTreeMap<(u32, Vec<u16>), Vec<(Vec<u16>, Rational)>>;

/// The regrouped model.
pub struct Regrouped {
    /// a_k as polynomials in the stage-1 tail variables.
    pub coefficients: Vec<Poly>,
    /// For each input entry: Σ over configuration monomials (stage-1 exponents of
    /// the configuration part) of λ_k a_k.
    pub entries: Vec<Vec<(Vec<u16>, Sparse)>>,
}

struct Row {
    pivot: usize,
    vec: Sparse,
    combo: Sparse,
}

fn axpy(y: &mut Sparse, f: &Rational, x: &Sparse) {
    for (k, v) in x {
        let e = y.entry(*k).or_insert_with(|| Q.zero());
        *e = Q.sub(&*e, &Q.mul(f, v));
        if Q.is_zero(e) {
            y.remove(k);
        }
    }
}

/// Whether numerator and denominator are at most 10⁶: the integers of a coefficient
/// scaled to coprime integers stay short to read, and a_k stays of the size of its
/// physical terms. (With the sines and cosines of constant angles, coprime integers
/// near 10¹⁵ made a_k ~10¹³ and its regressor column ~10⁻¹⁶, which a least-squares
/// identification would take for a rank deficiency.)
fn short(r: &Rational) -> bool {
    let fits = |x: Integer| i128::try_from(x).is_ok_and(|v| v.unsigned_abs() <= 1_000_000);
    fits(r.numerator()) && fits(r.denominator())
}

/// Finds the coefficients for `entries` (polynomials in the stage-1 layout whose
/// configuration part uses only s, c and q).
pub fn regroup(
    l: &Layout,
    entries: &[Poly],
    max_coefficients: usize,
) -> Result<Regrouped, DeriveError> {
    let cfg = l.tail;
    let mut columns: HashMap<Vec<u16>, usize> = HashMap::new();
    let mut col_exps: Vec<Vec<u16>> = Vec::new();
    let mut rows: Vec<Row> = Vec::new();
    let mut coefficients: Vec<Poly> = Vec::new();
    let mut out = Vec::new();
    for entry in entries {
        // Group the terms by configuration monomial.
        let mut groups: Groups = BTreeMap::new();
        for t in entry {
            let c = t.exponents[..cfg].to_vec();
            let deg: u32 = c.iter().map(|&e| e as u32).sum();
            groups
                .entry((deg, c))
                .or_default()
                .push((t.exponents[cfg..].to_vec(), t.coefficient.clone()));
        }
        let mut lambdas = Vec::new();
        for ((_, cexp), terms) in groups {
            let mut x: Sparse = BTreeMap::new();
            for (pexp, coeff) in &terms {
                let next = columns.len();
                let col = *columns.entry(pexp.clone()).or_insert_with(|| {
                    col_exps.push(pexp.clone());
                    next
                });
                x.insert(col, coeff.clone());
            }
            let original = x.clone();
            let mut mu: Sparse = BTreeMap::new();
            for r in &rows {
                if let Some(f) = x.get(&r.pivot).cloned() {
                    axpy(&mut x, &f, &r.vec);
                    // x = p − Σ f r.vec  ⇒  p = x + Σ f combo
                    axpy(&mut mu, &Q.neg(&f), &r.combo);
                }
            }
            if x.is_empty() {
                lambdas.push((cexp, mu));
                continue;
            }
            // A new coefficient: p_t scaled to coprime integers, leading term positive.
            let k = coefficients.len();
            if k >= max_coefficients {
                return Err(DeriveError::TooLarge(format!(
                    "more than {max_coefficients} dynamic coefficients"
                )));
            }
            let mut content = Q.zero();
            for v in original.values() {
                content = if Q.is_zero(&content) {
                    v.abs()
                } else {
                    content.gcd(v)
                };
            }
            // The leading term in Symbolica's own (deterministic) term order.
            let lead = terms.last().map(|(_, c)| c.is_negative()).unwrap_or(false);
            let mut scale = if lead { Q.neg(&content) } else { content };
            // Coprime integers are long where the sines and cosines of constant angles
            // enter: then the leading coefficient is 1 instead.
            if !terms.iter().all(|(_, c)| short(&Q.div(c, &scale))) {
                if let Some((_, c)) = terms.last() {
                    scale = c.clone();
                }
            }
            let mut def = l.zero();
            for (pexp, coeff) in &terms {
                let mut e = vec![0u16; cfg];
                e.extend_from_slice(pexp);
                def.append_monomial(Q.div(coeff, &scale), &e);
            }
            coefficients.push(def);
            // p_t = scale · a_k; the new row is x = scale·a_k − Σ (mu as combo).
            let mut combo: Sparse = BTreeMap::new();
            combo.insert(k, scale.clone());
            axpy(&mut combo, &Q.one(), &mu);
            let pivot = *x.keys().next().expect("nonzero");
            let inv = Q.inv(&x[&pivot]);
            let norm = |s: &Sparse| {
                s.iter()
                    .map(|(k, v)| (*k, Q.mul(v, &inv)))
                    .collect::<Sparse>()
            };
            rows.push(Row {
                pivot,
                vec: norm(&x),
                combo: norm(&combo),
            });
            let mut lam: Sparse = BTreeMap::new();
            lam.insert(k, scale);
            lambdas.push((cexp, lam));
        }
        out.push(lambdas);
    }
    Ok(Regrouped {
        coefficients,
        entries: out,
    })
}

/// Stage-2 polynomial Σ φ_t Σ_k λ_tk a_k in `l2` (same configuration variables,
/// tail = a₁…a_K).
pub fn to_stage2(l2: &Layout, lambdas: &[(Vec<u16>, Sparse)]) -> Poly {
    let mut p = l2.zero();
    for (cexp, lam) in lambdas {
        for (k, v) in lam {
            let mut e = cexp.clone();
            e.resize(l2.nvars(), 0);
            e[l2.tail + k] = 1;
            let term = l2.zero().monomial(v.clone(), e);
            p = &p + &term;
        }
    }
    p
}
