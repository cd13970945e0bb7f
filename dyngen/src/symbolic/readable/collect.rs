//! Collection: an entry's terms grouped by their a_k and their monomial in the
//! non-trigonometric variables, each group's trigonometric polynomial in its shorter
//! form (product, or harmonic), then collected again by trigonometric factor, in a
//! fixed order.

use super::harmonic::harmonic;
use super::{Factor, PolyData, Ratio, Rest, TrigPoly};
use std::collections::BTreeMap;

/// The product-form factor of a monomial in s_i, c_i (variables below 2n).
fn product_factor(n: usize, vars: &[(usize, u16)]) -> Factor {
    if vars.is_empty() {
        return Factor::One;
    }
    if vars.len() == 1 && vars[0].1 == 1 {
        let (v, _) = vars[0];
        let mut freq = vec![0; n];
        freq[v % n] = 1;
        return Factor::Harmonic { freq, sin: v < n };
    }
    let mut f: Vec<(usize, bool, u16)> = vars.iter().map(|&(v, e)| (v % n, v < n, e)).collect();
    f.sort();
    Factor::Product(f)
}

/// Rewrites joint `j`'s part of a trigonometric polynomial from the reduced form
/// (sin q_j to degree at most one) to the one with cos q_j to degree at most one:
/// c_j^b = c_j^{b mod 2} (1 − s_j²)^{⌊b/2⌋}. `None` on overflow.
fn cosine_reduced(n: usize, poly: &TrigPoly, j: usize) -> Option<TrigPoly> {
    let mut out = TrigPoly::new();
    for (mono, coeff) in poly {
        let b = mono
            .iter()
            .find(|(v, _)| *v == n + j)
            .map_or(0, |(_, e)| *e);
        let a = mono.iter().find(|(v, _)| *v == j).map_or(0, |(_, e)| *e);
        let others: Vec<(usize, u16)> = mono
            .iter()
            .copied()
            .filter(|(v, _)| *v != j && *v != n + j)
            .collect();
        let m = b / 2;
        let mut binom: i128 = 1;
        for k in 0..=m {
            let mut vars = others.clone();
            let s_pow = a + 2 * k;
            if s_pow > 0 {
                vars.push((j, s_pow));
            }
            if b % 2 == 1 {
                vars.push((n + j, 1));
            }
            vars.sort();
            let sign = if k % 2 == 0 { 1 } else { -1 };
            let c = coeff.checked_mul(Ratio::int(sign * binom))?;
            let slot = out.entry(vars).or_insert(Ratio::ZERO);
            *slot = slot.checked_add(c)?;
            binom = binom.checked_mul(i128::from(m - k))? / i128::from(k + 1);
        }
    }
    out.retain(|_, c| *c != Ratio::ZERO);
    Some(out)
}

/// Order of factors: constant first, then by order (Σ|n_i| or total degree), earlier
/// joints first, cos before sin, harmonics before products.
pub(super) fn factor_key(f: &Factor) -> (u32, u8, Vec<i64>, u8) {
    match f {
        Factor::One => (0, 0, Vec::new(), 0),
        Factor::Harmonic { freq, sin } => (
            freq.iter().map(|x| x.unsigned_abs()).sum(),
            1,
            freq.iter().map(|x| -i64::from(*x)).collect(),
            u8::from(*sin),
        ),
        Factor::Product(p) => (
            p.iter().map(|(_, _, e)| u32::from(*e)).sum(),
            2,
            p.iter()
                .flat_map(|(j, s, e)| [*j as i64, i64::from(*s), -i64::from(*e)])
                .collect(),
            0,
        ),
    }
}

/// Order of monomials in the other variables: higher degree first, then by variable.
pub(super) fn rest_key(r: &Rest) -> (std::cmp::Reverse<u32>, Rest) {
    (
        std::cmp::Reverse(r.iter().map(|(_, e)| u32::from(*e)).sum()),
        r.clone(),
    )
}

/// The terms of `p` grouped by their a_k (`None`: no single a_k to the first power)
/// and their monomial in the other non-trigonometric variables, as (a_k, rest) →
/// trigonometric polynomial.
pub(super) fn by_coefficient(
    n: usize,
    a_start: usize,
    p: &PolyData,
) -> BTreeMap<(Option<usize>, Rest), TrigPoly> {
    let mut by_group: BTreeMap<(Option<usize>, Rest), TrigPoly> = BTreeMap::new();
    for t in &p.terms {
        let a: Vec<(usize, u16)> = t
            .vars
            .iter()
            .copied()
            .filter(|(v, _)| *v >= a_start)
            .collect();
        let (key, a_rest) = match a.as_slice() {
            [(v, 1)] => (Some(*v), Vec::new()),
            _ => (None, a),
        };
        let trig: Vec<(usize, u16)> = t.vars.iter().copied().filter(|(v, _)| *v < 2 * n).collect();
        let mut rest: Rest = t
            .vars
            .iter()
            .copied()
            .filter(|(v, _)| *v >= 2 * n && *v < a_start)
            .collect();
        rest.extend(a_rest);
        let poly = by_group.entry((key, rest)).or_default();
        let slot = poly.entry(trig).or_insert(Ratio::ZERO);
        *slot = slot.checked_add(t.coeff).unwrap_or(*slot);
    }
    by_group
}

/// An entry's terms by a_k, then by trigonometric factor, then by the monomial in the
/// other variables: the coefficient.
type ByFactor = BTreeMap<Option<usize>, BTreeMap<Factor, BTreeMap<Rest, Ratio>>>;

/// Each group's trigonometric polynomial in its shorter form (product or harmonic),
/// then everything collected again by (a_k, trigonometric factor) → rest → coefficient.
pub(super) fn collect_by_factor(
    n: usize,
    by_group: &BTreeMap<(Option<usize>, Rest), TrigPoly>,
) -> ByFactor {
    let mut collected = ByFactor::new();
    for ((key, rest), poly) in by_group {
        let chosen = shorter_form(n, poly);
        let target = collected.entry(*key).or_default();
        for (f, c) in chosen {
            let slot = target
                .entry(f)
                .or_default()
                .entry(rest.clone())
                .or_insert(Ratio::ZERO);
            *slot = slot.checked_add(c).unwrap_or(*slot);
        }
    }
    collected
}

/// A trigonometric polynomial as (factor, coefficient) terms: the harmonic form where
/// it has fewer terms than the product form, else the product form.
fn shorter_form(n: usize, poly: &TrigPoly) -> Vec<(Factor, Ratio)> {
    // The product form, with cos² q_j written as 1 − sin² q_j where that has
    // fewer terms (sin²q₂ q₃ rather than q₃ − cos²q₂ q₃), joint by joint.
    let mut reduced = poly.clone();
    reduced.retain(|_, c| *c != Ratio::ZERO);
    for j in 0..n {
        if let Some(c) = cosine_reduced(n, &reduced, j) {
            if c.len() < reduced.len() {
                reduced = c;
            }
        }
    }
    let product: Vec<(Factor, Ratio)> = reduced
        .iter()
        .filter(|(_, c)| **c != Ratio::ZERO)
        .map(|(m, c)| (product_factor(n, m), *c))
        .collect();
    match harmonic(n, poly) {
        Some(h) if h.len() < product.len() => h,
        _ => product,
    }
}

/// The prismatic positions common to every term of a group's sum (of more than one
/// term), taken out of the terms to be written once.
pub(super) fn common_positions(n: usize, parts: &mut [(Factor, Vec<(Ratio, Rest)>)]) -> Rest {
    let mut common: Rest = Vec::new();
    let terms = parts.iter().map(|(_, t)| t.len()).sum::<usize>();
    if terms > 1 {
        let first = &parts[0].1[0].1;
        for &(v, _) in first.iter().filter(|(v, _)| *v >= 2 * n && *v < 3 * n) {
            let e = parts
                .iter()
                .flat_map(|(_, t)| t.iter())
                .map(|(_, r)| r.iter().find(|(w, _)| *w == v).map_or(0, |(_, e)| *e))
                .min()
                .unwrap_or(0);
            if e > 0 {
                common.push((v, e));
            }
        }
        if !common.is_empty() {
            for (_, t) in parts.iter_mut() {
                for (_, r) in t.iter_mut() {
                    for (v, e) in r.iter_mut() {
                        if let Some((_, ce)) = common.iter().find(|(w, _)| w == v) {
                            *e -= ce;
                        }
                    }
                    r.retain(|(_, e)| *e > 0);
                }
                t.sort_by_key(|(_, r)| rest_key(r));
            }
        }
    }
    common
}
