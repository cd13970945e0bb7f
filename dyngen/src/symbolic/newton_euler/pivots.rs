//! The pivot monomials and the functional L on them, from the coefficients'
//! definitions a_k = Σ_ν A_kν ν: Gauss–Jordan over ℚ picks K monomials P with A_P
//! invertible, and L(P) = A_P⁻¹ a, rounded to `i128` ratios.

use super::graded::Monomial;
use crate::symbolic::ring::{
    largest_magnitude, magnitude, ratio_of, subtract_scaled, Layout, Poly,
};
use crate::syntax::spec::Ratio;
use std::collections::BTreeMap;
use symbolica::prelude::*;

/// L on the pivot monomials: per pivot, its combination Σ_k r_k a_k as (k, r_k).
pub(super) type Pivots = BTreeMap<Monomial, Vec<(usize, Ratio)>>;

/// Each pivot: (monomial, combination of the a_k), in exact rationals.
type ExactPivots = Vec<(Monomial, BTreeMap<usize, Rational>)>;

/// How much smaller than its row's largest entry a pivot may be where the pivots of
/// lowest degree alone would let L amplify rounding errors (threshold pivoting).
const PIVOT_THRESHOLD: f64 = 0.1;

/// The most L may amplify the rounding errors of the a_k (max over the pivots of
/// Σ_k |combination_k|·‖a_k‖∞) before the pivots are chosen by size as well.
const MAX_GROWTH: f64 = 100.0;

/// Pivot monomials and L on them: Gauss–Jordan on the rows a_k = Σ_ν A_kν ν, choosing
/// per row the monomial first in pivot order `order` (lowest degree first); where
/// that lets L grow past [`MAX_GROWTH`] (rows with entries of very different sizes,
/// as constant angles near right angles make), among the entries at least
/// [`PIVOT_THRESHOLD`] of the row's largest only. `None` where a row has no pivot or
/// a combination does not fit `i128`.
pub(super) fn choose_pivots(l: &Layout, coefficients: &[Poly], order: u8) -> Option<Pivots> {
    let by_degree = eliminate(l, coefficients, order, 0.0)?;
    if growth(coefficients, &by_degree) <= MAX_GROWTH {
        return rounded(by_degree);
    }
    rounded(eliminate(l, coefficients, order, PIVOT_THRESHOLD)?)
}

/// How much L may amplify the rounding errors of the a_k: max over the pivots of
/// Σ_k |combination_k|·‖a_k‖∞.
fn growth(coefficients: &[Poly], pivots: &ExactPivots) -> f64 {
    let size: Vec<f64> = coefficients
        .iter()
        .map(|a| {
            a.into_iter()
                .map(|t| magnitude(t.coefficient))
                .fold(0.0, f64::max)
        })
        .collect();
    pivots
        .iter()
        .map(|(_, combination)| {
            combination
                .iter()
                .map(|(k, v)| magnitude(v) * size[*k])
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// The pivots' combinations rounded to `i128` ratios.
fn rounded(pivots: ExactPivots) -> Option<Pivots> {
    pivots
        .into_iter()
        .map(|(monomial, combination)| {
            let combination = combination
                .into_iter()
                .map(|(k, v)| Some((k, ratio_of(&v)?)))
                .collect::<Option<Vec<_>>>()?;
            Some((monomial, combination))
        })
        .collect()
}

/// The sort key of pivot order `order`: lowest degree first, ties broken by the last
/// (or first) parameter the monomial uses, lowest or highest; parameters of links
/// near the base come first.
fn pivot_key(order: u8, m: &Monomial) -> (u32, i64, Monomial) {
    let degree: u32 = m.iter().map(|e| *e as u32).sum();
    let last = m.iter().rposition(|e| *e > 0).unwrap_or(0) as i64;
    let first = m.iter().position(|e| *e > 0).unwrap_or(0) as i64;
    let tie = match order {
        0 => last,
        1 => -last,
        2 => first,
        _ => -first,
    };
    (degree, tie, m.clone())
}

/// A row of the elimination: a combination over monomials or over the a_k.
type Row<K> = BTreeMap<K, Rational>;

/// Gauss–Jordan on the rows a_k = Σ_ν A_kν ν in exact rationals (the sines and
/// cosines of constant angles make long ones): per row, among the entries at least
/// `threshold` of its largest (so that A_P⁻¹ stays of the size of A), the monomial
/// first in pivot order `order`.
fn eliminate(l: &Layout, coefficients: &[Poly], order: u8, threshold: f64) -> Option<ExactPivots> {
    let tail = l.tail;
    // Each pivot: (monomial, its row over monomials, its combination of the a_k).
    let mut done: Vec<(Monomial, Row<Monomial>, Row<usize>)> = Vec::new();
    for (k, a) in coefficients.iter().enumerate() {
        let mut row = Row::new();
        for t in a {
            row.insert(t.exponents[tail..].to_vec(), t.coefficient.clone());
        }
        let mut combination = Row::new();
        combination.insert(k, Q.one());
        for (pivot, pivot_row, pivot_combination) in &done {
            if let Some(c) = row.get(pivot).cloned() {
                subtract_scaled(&mut row, pivot_row, &c);
                subtract_scaled(&mut combination, pivot_combination, &c);
            }
        }
        let largest = largest_magnitude(row.values());
        let pivot = row
            .iter()
            .filter(|(_, v)| threshold == 0.0 || magnitude(v) >= threshold * largest)
            .map(|(m, _)| m)
            .min_by_key(|m| pivot_key(order, m))?
            .clone();
        let inverse = Q.inv(&row[&pivot]);
        for v in row.values_mut() {
            *v = Q.mul(&*v, &inverse);
        }
        for v in combination.values_mut() {
            *v = Q.mul(&*v, &inverse);
        }
        for (_, pivot_row, pivot_combination) in done.iter_mut() {
            if let Some(e) = pivot_row.get(&pivot).cloned() {
                subtract_scaled(pivot_row, &row, &e);
                subtract_scaled(pivot_combination, &combination, &e);
            }
        }
        done.push((pivot, row, combination));
    }
    Some(
        done.into_iter()
            .map(|(pivot, _, combination)| (pivot, combination))
            .collect(),
    )
}
