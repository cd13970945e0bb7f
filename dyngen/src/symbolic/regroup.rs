//! Regrouping into dynamic coefficients.
//!
//! Every entry of M and g is Σ_t φ_t(q) p_t(π): φ_t a monomial in s_i, c_i and
//! prismatic q_i, p_t a polynomial in the parameters. The dynamic coefficients
//! a₁…a_K are a basis of the ℚ-span of all p_t, built greedily in a fixed order
//! (entries M₁₁, M₁₂, …, M_NN, then g₁…g_N; within an entry, monomials by degree,
//! then by exponents) from the p_t themselves, each scaled to coprime integer
//! coefficients with a positive leading term (or, where those integers would exceed
//! 10⁶, as with the sines and cosines of constant angles, scaled to a leading
//! coefficient 1). Where p_t is all but a combination of the coefficients so far (its
//! remainder under 10⁻² of it, as constant angles near right angles make), the remainder
//! is the new coefficient instead, so that the basis stays well-conditioned in `f64`.
//! Each p_t is then an exact rational combination of the a_k, so every entry becomes
//! linear in a.

use super::ring::{largest_magnitude, magnitude, subtract_scaled, Layout, Poly};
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

/// Whether numerator and denominator are at most 10⁶: the integers of a coefficient
/// scaled to coprime integers stay short to read, and a_k stays of the size of its
/// physical terms. (With the sines and cosines of constant angles, coprime integers
/// near 10¹⁵ made a_k ~10¹³ and its regressor column ~10⁻¹⁶, which a least-squares
/// identification would take for a rank deficiency.)
fn short(r: &Rational) -> bool {
    let fits = |x: Integer| i128::try_from(x).is_ok_and(|v| v.unsigned_abs() <= 1_000_000);
    fits(r.numerator()) && fits(r.denominator())
}

/// How small the part of p_t that is new (its remainder after the coefficients so far)
/// may be, relative to p_t (largest coefficients), before that remainder becomes the
/// new coefficient instead of p_t: below it, a basis of p_t's would be ill-conditioned
/// (constant angles a few 10⁻⁶ rad from a right angle make remainders of that size).
const CONDITION: f64 = 1e-2;

/// The scale that makes a new coefficient of `p` (as columns, and as the group's terms
/// in Symbolica's order): coprime integers with a positive leading term, or, where those
/// integers would exceed 10⁶ (the sines and cosines of constant angles), a leading
/// coefficient 1.
fn natural_scale(p: &Sparse, terms: &[(Vec<u16>, Rational)]) -> Rational {
    let mut content = Q.zero();
    for v in p.values() {
        content = if Q.is_zero(&content) {
            v.abs()
        } else {
            content.gcd(v)
        };
    }
    // The leading term in Symbolica's own (deterministic) term order.
    let lead = terms.last().map(|(_, c)| c.is_negative()).unwrap_or(false);
    let scale = if lead { Q.neg(&content) } else { content };
    if terms.iter().all(|(_, c)| short(&Q.div(c, &scale))) {
        scale
    } else {
        terms.last().map_or(scale, |(_, c)| c.clone())
    }
}

/// The pivot column of a new row: among the entries within a factor 10 of the largest
/// (threshold pivoting), the first short one, else the first. A tiny pivot would put its reciprocal into every row
/// reduced by this one. The pivot changes no result (the coefficients and each p_t's
/// combination of them are unique), only the size of the numbers on the way.
fn pivot_of(x: &Sparse) -> usize {
    let largest = largest_magnitude(x.values());
    let large = || x.iter().filter(|(_, v)| magnitude(v) >= 0.1 * largest);
    // A short pivot (a parameter's own integer coefficient) keeps the rows it reduces
    // short too: exact arithmetic on long rationals is where a regrouping spends its time.
    let short = |v: &Rational| {
        i64::try_from(v.numerator()).is_ok() && i64::try_from(v.denominator()).is_ok()
    };
    large()
        .find(|(_, v)| short(v))
        .or_else(|| large().next())
        .map_or(0, |(k, _)| *k)
}

/// The terms of one entry grouped by configuration monomial (ordered by degree, then
/// exponents), each term as (parameter exponents, coefficient).
fn by_configuration(entry: &Poly, cfg: usize) -> Groups {
    let mut groups: Groups = BTreeMap::new();
    for t in entry {
        let c = t.exponents[..cfg].to_vec();
        let deg: u32 = c.iter().map(|&e| e as u32).sum();
        groups
            .entry((deg, c))
            .or_default()
            .push((t.exponents[cfg..].to_vec(), t.coefficient.clone()));
    }
    groups
}

/// The stage-1 polynomial Σ coefficient/scale · parameter monomial.
fn definition<'a>(
    l: &Layout,
    terms: impl Iterator<Item = (&'a [u16], &'a Rational)>,
    scale: &Rational,
) -> Poly {
    let mut def = l.zero();
    for (pexp, coeff) in terms {
        let mut e = vec![0u16; l.tail];
        e.extend_from_slice(pexp);
        def.append_monomial(Q.div(coeff, scale), &e);
    }
    def
}

/// The new coefficient a_k for a group p_t (`terms`, as columns `original`) whose
/// remainder after the coefficients so far is `x`, with p_t = x + `mu` (in the a's):
/// its definition, the combination of a's the new row `x` equals, and p_t's own
/// combination. Normally a_k is p_t itself, scaled ([`natural_scale`]); where x is
/// under [`CONDITION`] of p_t, a_k is x (largest coefficient 1): taking p_t would make x
/// the difference of nearly equal coefficients, which f64 loses.
fn new_coefficient(
    l: &Layout,
    k: usize,
    terms: &[(Vec<u16>, Rational)],
    original: &Sparse,
    x: &Sparse,
    mu: Sparse,
    col_exps: &[Vec<u16>],
) -> (Poly, Sparse, Sparse) {
    let largest = |v: &Sparse| largest_magnitude(v.values());
    if largest(x) >= CONDITION * largest(original) {
        let scale = natural_scale(original, terms);
        let def = definition(l, terms.iter().map(|(e, c)| (e.as_slice(), c)), &scale);
        // p_t = scale·a_k, and the new row is x = scale·a_k − mu.
        let mut combo: Sparse = BTreeMap::from([(k, scale.clone())]);
        subtract_scaled(&mut combo, &mu, &Q.one());
        (def, combo, BTreeMap::from([(k, scale)]))
    } else {
        let scale = x
            .values()
            .max_by(|a, b| magnitude(a).total_cmp(&magnitude(b)))
            .cloned()
            .expect("nonzero");
        let cols = x.iter().map(|(col, c)| (col_exps[*col].as_slice(), c));
        let def = definition(l, cols, &scale);
        // The new row is x = scale·a_k, and p_t = scale·a_k + mu.
        let mut lam = mu;
        lam.insert(k, scale.clone());
        (def, BTreeMap::from([(k, scale)]), lam)
    }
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
        let mut lambdas = Vec::new();
        for ((_, cexp), terms) in by_configuration(entry, cfg) {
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
                    subtract_scaled(&mut x, &r.vec, &f);
                    // x = p − Σ f r.vec  ⇒  p = x + Σ f combo
                    subtract_scaled(&mut mu, &r.combo, &Q.neg(&f));
                }
            }
            if x.is_empty() {
                lambdas.push((cexp, mu));
                continue;
            }
            let k = coefficients.len();
            if k >= max_coefficients {
                return Err(DeriveError::TooLarge(format!(
                    "more than {max_coefficients} dynamic coefficients"
                )));
            }
            let (def, combo, lam) = new_coefficient(l, k, &terms, &original, &x, mu, &col_exps);
            coefficients.push(def);
            let pivot = pivot_of(&x);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::JointKind;
    use crate::symbolic::session;

    /// Symbolica allows one thread at a time: each test runs inside the session.
    fn in_session(f: impl FnOnce() + Send + 'static) {
        session::with_symbolica(f).expect("the Symbolica session");
    }

    /// One revolute joint, parameters x and y.
    fn layout() -> Layout {
        Layout::new(&[JointKind::Revolute], &["x".into(), "y".into()], &[], "t")
    }

    #[test]
    fn natural_groups_are_the_terms_themselves() {
        in_session(|| {
            let l = layout();
            let (x, y) = (l.var(l.tail), l.var(l.tail + 1));
            // x + 2y and, on c1, 3x + 6y and y: a1 = x + 2y, a2 = y.
            let c1 = l.var(l.cos_index(0));
            let two = l.rational(2, 1);
            let e1 = &x + &(&two * &y);
            let e2 = &(&(&e1 * &l.rational(3, 1)) * &c1) + &y;
            let rg = regroup(&l, &[e1.clone(), e2], 10).unwrap();
            assert_eq!(rg.coefficients, vec![e1, y]);
            // e2's c1 group is 3 a1 (its constant group, y, is a2).
            let on_c1: Vec<&Sparse> = rg.entries[1]
                .iter()
                .filter(|(c, _)| c[l.cos_index(0)] == 1)
                .map(|(_, lam)| lam)
                .collect();
            assert_eq!(on_c1, vec![&BTreeMap::from([(0, Rational::from(3))])]);
        });
    }

    #[test]
    fn a_nearly_dependent_term_gives_its_remainder() {
        in_session(|| {
            let l = layout();
            let (x, y) = (l.var(l.tail), l.var(l.tail + 1));
            let eps = l.rational(1, 1_000_000);
            // x + εy (ε = 10⁻⁶), then x alone (on c1): x = ε (a1 − a2) with a2 = y, not a2 = x
            // (which would need y = a1 − 10⁶ a2, a difference of nearly equal values).
            let e1 = &x + &(&eps * &y);
            let e2 = &x * &l.var(l.cos_index(0));
            let rg = regroup(&l, &[e1.clone(), e2], 10).unwrap();
            // a1 in coprime integers: 10⁶ x + y.
            let a1 = &e1 * &l.rational(1_000_000, 1);
            assert_eq!(rg.coefficients, vec![a1, y]);
            let (_, lam) = &rg.entries[1][0];
            let want = BTreeMap::from([
                (0, Rational::from((1, 1_000_000))),
                (1, Q.neg(&Rational::from((1, 1_000_000)))),
            ]);
            assert_eq!(lam, &want);
        });
    }

    #[test]
    fn pivots_are_never_tiny() {
        in_session(|| {
            let x: Sparse = BTreeMap::from([
                (0, Rational::from((1, 1_000_000))),
                (3, Rational::from(-5)),
                (7, Rational::from(2)),
            ]);
            assert_eq!(pivot_of(&x), 3);
            let big = (0..300).fold(Rational::from(1), |acc, _| Q.mul(&acc, &Rational::from(10)));
            let huge = Q.div(
                &Q.add(&Q.mul(&big, &Rational::from(3)), &Rational::from(1)),
                &Q.mul(&big, &Rational::from(7)),
            );
            assert!(
                (magnitude(&huge) - 3.0 / 7.0).abs() < 1e-15,
                "{}",
                magnitude(&huge)
            );
        });
    }
}
