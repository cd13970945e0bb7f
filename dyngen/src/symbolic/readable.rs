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
//! trigonometric factor. Plain data only: no Symbolica.

use super::spec::Ratio;
use super::{Derivation, PolyData};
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
fn cosine_reduced(
    n: usize,
    poly: &BTreeMap<Vec<(usize, u16)>, Ratio>,
    j: usize,
) -> Option<BTreeMap<Vec<(usize, u16)>, Ratio>> {
    let mut out: BTreeMap<Vec<(usize, u16)>, Ratio> = BTreeMap::new();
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

/// The harmonic form of a trigonometric polynomial (monomial in s_i, c_i → coefficient);
/// `None` if a number overflows.
///
/// Product to sum in exact integers: per joint, s^a c^b = 2^−(a+b) Σ_k g_k e^{ikx} with
/// Gaussian integers g_k (a table per (a, b), from (−i e^{ix} + i e^{−ix})^a
/// (e^{ix} + e^{−ix})^b); a monomial's expansion is the product of its joints' tables,
/// and every term is scaled to one common denominator D (the lcm of the coefficients'
/// denominators times 2^degree), so the sums are integer additions. The expansion of a
/// real polynomial is conjugate symmetric, so only frequency vectors whose first
/// nonzero entry is positive (and the zero vector) are built:
/// cos(n·q) gets 2 Re/D, sin(n·q) gets −2 Im/D.
fn harmonic(n: usize, poly: &BTreeMap<Vec<(usize, u16)>, Ratio>) -> Option<Vec<(Factor, Ratio)>> {
    let (monomials, den) = by_joint(n, poly)?;
    let total = exponential_sums(n, &monomials, den)?;
    let mut out = cos_sin_terms(total, den)?;
    // A fixed order (the map's is not).
    out.sort_by(|x, y| x.0.cmp(&y.0));
    Some(out)
}

/// A Gaussian integer re + i·im.
type Gauss = (i128, i128);

/// The product of two Gaussian integers; `None` on overflow.
fn gauss_mul((a, b): Gauss, (c, d): Gauss) -> Option<Gauss> {
    let re = a.checked_mul(c)?.checked_sub(b.checked_mul(d)?)?;
    let im = a.checked_mul(d)?.checked_add(b.checked_mul(c)?)?;
    Some((re, im))
}

/// One joint's product-to-sum table: (frequency k, g_k) for s^a c^b, k from −(a+b) up.
fn product_to_sum_table(a: u16, b: u16) -> Option<Vec<(i32, Gauss)>> {
    let d = usize::from(a) + usize::from(b);
    // g over k + d, k = −d..=d.
    let mut g: Vec<Gauss> = vec![(0, 0); 2 * d + 1];
    g[d] = (1, 0);
    for step in 0..d {
        // Multiply by (−i e^{ix} + i e^{−ix}) for a sine, (e^{ix} + e^{−ix}) else.
        let (up, down): (Gauss, Gauss) = if step < usize::from(a) {
            ((0, -1), (0, 1))
        } else {
            ((1, 0), (1, 0))
        };
        let mut next = vec![(0i128, 0i128); 2 * d + 1];
        for (k, v) in g.iter().enumerate() {
            if *v == (0, 0) {
                continue;
            }
            for (to, w) in [(k + 1, up), (k.wrapping_sub(1), down)] {
                let t = gauss_mul(*v, w)?;
                let slot = next.get_mut(to)?;
                *slot = (slot.0.checked_add(t.0)?, slot.1.checked_add(t.1)?);
            }
        }
        g = next;
    }
    Some(
        g.into_iter()
            .enumerate()
            .filter(|(_, v)| *v != (0, 0))
            .map(|(k, v)| (k as i32 - d as i32, v))
            .collect(),
    )
}

/// A monomial as (joint, power of its sine, power of its cosine) per joint, its
/// denominator (the coefficient's times 2^degree) and its coefficient.
type Monomial = (Vec<(usize, u16, u16)>, i128, Ratio);

/// Each monomial of `poly` joint by joint ([`Monomial`]), and the common denominator
/// D of all of them; `None` on overflow.
fn by_joint(n: usize, poly: &BTreeMap<Vec<(usize, u16)>, Ratio>) -> Option<(Vec<Monomial>, i128)> {
    let gcd = |mut x: i128, mut y: i128| {
        while y != 0 {
            (x, y) = (y, x % y);
        }
        x.abs()
    };
    let mut monomials: Vec<Monomial> = Vec::with_capacity(poly.len());
    let mut den: i128 = 1;
    for (mono, coeff) in poly {
        let mut joints: Vec<(usize, u16, u16)> = Vec::new();
        let mut degree = 0u32;
        for &(v, e) in mono {
            let j = v % n;
            let at = match joints.iter().position(|x| x.0 == j) {
                Some(p) => p,
                None => {
                    joints.push((j, 0, 0));
                    joints.len() - 1
                }
            };
            if v < n {
                joints[at].1 += e;
            } else {
                joints[at].2 += e;
            }
            degree += u32::from(e);
        }
        joints.sort_unstable();
        // 2^degree, positive (a shift by 127 would give i128::MIN).
        let power = 1i128.checked_shl(degree).filter(|x| *x > 0)?;
        let d = coeff.den.checked_mul(power)?;
        den = den.checked_mul(d / gcd(den, d))?;
        monomials.push((joints, d, *coeff));
    }
    Some((monomials, den))
}

/// D times the polynomial as Σ_n g_n e^{i n·q}: the Gaussian integer g_n for every
/// frequency vector n whose first nonzero entry is positive, and for n = 0; `None` on
/// overflow.
fn exponential_sums(
    n: usize,
    monomials: &[Monomial],
    den: i128,
) -> Option<std::collections::HashMap<Box<[i32]>, Gauss>> {
    let mut tables: BTreeMap<(u16, u16), Vec<(i32, Gauss)>> = BTreeMap::new();
    let mut total: std::collections::HashMap<Box<[i32]>, Gauss> = std::collections::HashMap::new();
    // The expansion of one monomial: flat frequency vectors (stride n) and values;
    // `open` marks the vectors whose entries so far are all zero.
    let (mut keys, mut vals, mut open) =
        (Vec::<i32>::new(), Vec::<Gauss>::new(), Vec::<bool>::new());
    let (mut nkeys, mut nvals, mut nopen) =
        (Vec::<i32>::new(), Vec::<Gauss>::new(), Vec::<bool>::new());
    for (joints, d, coeff) in monomials {
        let scale = den / d;
        keys.clear();
        keys.resize(n, 0);
        vals.clear();
        vals.push((coeff.num.checked_mul(scale)?, 0));
        open.clear();
        open.push(true);
        for &(j, a, b) in joints {
            let t = match tables.entry((a, b)) {
                std::collections::btree_map::Entry::Occupied(e) => e.into_mut(),
                std::collections::btree_map::Entry::Vacant(e) => {
                    e.insert(product_to_sum_table(a, b)?)
                }
            };
            nkeys.clear();
            nvals.clear();
            nopen.clear();
            for (e, v) in vals.iter().enumerate() {
                for &(k, g) in t.iter() {
                    // A first nonzero entry that is negative: the conjugate's half.
                    if open[e] && k < 0 {
                        continue;
                    }
                    nkeys.extend_from_slice(&keys[e * n..(e + 1) * n]);
                    let last = nkeys.len() - n;
                    nkeys[last + j] = k;
                    nvals.push(gauss_mul(*v, g)?);
                    nopen.push(open[e] && k == 0);
                }
            }
            std::mem::swap(&mut keys, &mut nkeys);
            std::mem::swap(&mut vals, &mut nvals);
            std::mem::swap(&mut open, &mut nopen);
        }
        for (e, v) in vals.iter().enumerate() {
            let key = &keys[e * n..(e + 1) * n];
            match total.get_mut(key) {
                Some(slot) => *slot = (slot.0.checked_add(v.0)?, slot.1.checked_add(v.1)?),
                None => {
                    total.insert(key.into(), *v);
                }
            }
        }
    }
    Some(total)
}

/// The real form of the sums: 1 for n = 0 (Re/D), cos(n·q) with 2 Re/D and sin(n·q)
/// with −2 Im/D, zero terms left out, in no fixed order; `None` on overflow.
fn cos_sin_terms(
    total: std::collections::HashMap<Box<[i32]>, Gauss>,
    den: i128,
) -> Option<Vec<(Factor, Ratio)>> {
    let mut out = Vec::new();
    for (f, (re, im)) in total {
        if f.iter().all(|x| *x == 0) {
            if re != 0 {
                out.push((Factor::One, Ratio::new(re, den)?));
            }
            continue;
        }
        if re != 0 {
            let freq = f.to_vec();
            out.push((
                Factor::Harmonic { freq, sin: false },
                Ratio::new(re.checked_mul(2)?, den)?,
            ));
        }
        if im != 0 {
            let freq = f.to_vec();
            out.push((
                Factor::Harmonic { freq, sin: true },
                Ratio::new(im.checked_mul(-2)?, den)?,
            ));
        }
    }
    Some(out)
}

/// Order of factors: constant first, then by order (Σ|n_i| or total degree), earlier
/// joints first, cos before sin, harmonics before products.
fn factor_key(f: &Factor) -> (u32, u8, Vec<i64>, u8) {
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
fn rest_key(r: &Rest) -> (std::cmp::Reverse<u32>, Rest) {
    (
        std::cmp::Reverse(r.iter().map(|(_, e)| u32::from(*e)).sum()),
        r.clone(),
    )
}

/// The readable form of an entry that is linear in the coefficients.
pub fn readable(d: &Derivation, p: &PolyData) -> Readable {
    let n = d.n();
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

/// A trigonometric polynomial: monomial in s_i, c_i → coefficient.
type TrigPoly = BTreeMap<Vec<(usize, u16)>, Ratio>;

/// The terms of `p` grouped by their a_k (`None`: no single a_k to the first power)
/// and their monomial in the other non-trigonometric variables, as (a_k, rest) →
/// trigonometric polynomial.
fn by_coefficient(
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
fn collect_by_factor(n: usize, by_group: &BTreeMap<(Option<usize>, Rest), TrigPoly>) -> ByFactor {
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
fn common_positions(n: usize, parts: &mut [(Factor, Vec<(Ratio, Rest)>)]) -> Rest {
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
            (Style::Latex, 1) => super::text::latexify(&name),
            (Style::Latex, _) => format!("{}^{{{e}}}", super::text::latexify(&name)),
        }
    }

    fn number(&self, r: Ratio) -> String {
        let text = super::text::number(r);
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

/// An entry as plain text: `a1 + 2*a2*cos(q2)`, `a4*cos(q1) + a5*cos(q1+q2)`,
/// `-a2*sin(q2)*(2*qd1*qd2 + qd2^2)`.
pub fn text(d: &Derivation, p: &PolyData) -> String {
    render(d, &readable(d, p), Style::Text)
}

/// An entry as LaTeX: `a_{1} + 2\,a_{2}\,\cos q_{2}`.
pub fn latex(d: &Derivation, p: &PolyData) -> String {
    render(d, &readable(d, p), Style::Latex)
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

#[cfg(test)]
mod tests {
    use super::*;

    fn r(num: i128, den: i128) -> Ratio {
        Ratio::new(num, den).unwrap()
    }

    /// A polynomial from (monomial over s_i = variable i, c_i = variable n + i, coefficient).
    fn poly(terms: &[(&[(usize, u16)], Ratio)]) -> BTreeMap<Vec<(usize, u16)>, Ratio> {
        terms.iter().map(|(m, c)| (m.to_vec(), *c)).collect()
    }

    fn sorted(mut h: Vec<(Factor, Ratio)>) -> Vec<(Factor, Ratio)> {
        h.sort_by(|x, y| x.0.cmp(&y.0));
        h
    }

    fn cos(freq: &[i32]) -> Factor {
        Factor::Harmonic {
            freq: freq.to_vec(),
            sin: false,
        }
    }

    fn sin(freq: &[i32]) -> Factor {
        Factor::Harmonic {
            freq: freq.to_vec(),
            sin: true,
        }
    }

    /// Product-to-sum identities, exactly: sin²x = 1/2 − cos 2x/2, sin x cos x =
    /// sin 2x/2, c₁c₂ − s₁s₂ = cos(q₁+q₂), s₁c₂ = (sin(q₁+q₂) + sin(q₁−q₂))/2,
    /// and cos³x = (3 cos x + cos 3x)/4.
    #[test]
    fn harmonic_form_of_textbook_identities() {
        let n = 2;
        let h = |p| sorted(harmonic(n, &p).unwrap());
        assert_eq!(
            h(poly(&[(&[(0, 2)], Ratio::ONE)])),
            sorted(vec![(Factor::One, r(1, 2)), (cos(&[2, 0]), r(-1, 2))])
        );
        assert_eq!(
            h(poly(&[(&[(0, 1), (2, 1)], Ratio::ONE)])),
            vec![(sin(&[2, 0]), r(1, 2))]
        );
        assert_eq!(
            h(poly(&[
                (&[(2, 1), (3, 1)], Ratio::ONE),
                (&[(0, 1), (1, 1)], Ratio::int(-1))
            ])),
            vec![(cos(&[1, 1]), Ratio::ONE)]
        );
        assert_eq!(
            h(poly(&[(&[(0, 1), (3, 1)], Ratio::ONE)])),
            sorted(vec![(sin(&[1, 1]), r(1, 2)), (sin(&[1, -1]), r(1, 2))])
        );
        assert_eq!(
            h(poly(&[(&[(2, 3)], Ratio::ONE)])),
            sorted(vec![(cos(&[1, 0]), r(3, 4)), (cos(&[3, 0]), r(1, 4))])
        );
        // Everything cancels: sin² + cos² − 1.
        assert_eq!(
            h(poly(&[
                (&[(0, 2)], Ratio::ONE),
                (&[(2, 2)], Ratio::ONE),
                (&[], Ratio::int(-1))
            ])),
            vec![]
        );
    }

    /// Random trigonometric polynomials in three joints (powers up to 4, rational
    /// coefficients): the harmonic form evaluated at random angles equals the
    /// product form.
    #[test]
    fn harmonic_form_evaluates_like_the_product_form() {
        let n = 3;
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = move |m: u64| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x % m
        };
        for _ in 0..200 {
            let mut p: BTreeMap<Vec<(usize, u16)>, Ratio> = BTreeMap::new();
            for _ in 0..1 + next(6) {
                let mut mono: Vec<(usize, u16)> = (0..2 * n)
                    .filter_map(|v| {
                        let e = next(5) as u16;
                        (e > 0 && next(2) == 0).then_some((v, e))
                    })
                    .collect();
                mono.sort();
                let c = r(next(19) as i128 - 9, 1 + next(4) as i128);
                p.insert(mono, c);
            }
            let h = harmonic(n, &p).expect("no overflow");
            for _ in 0..3 {
                let q: Vec<f64> = (0..n).map(|_| next(10_000) as f64 / 1000.0 - 5.0).collect();
                let product: f64 = p
                    .iter()
                    .map(|(m, c)| {
                        m.iter().fold(c.to_f64(), |acc, &(v, e)| {
                            let t = if v < n { q[v].sin() } else { q[v - n].cos() };
                            acc * t.powi(i32::from(e))
                        })
                    })
                    .sum();
                let harmonic: f64 = h
                    .iter()
                    .map(|(f, c)| {
                        c.to_f64()
                            * match f {
                                Factor::One => 1.0,
                                Factor::Harmonic { freq, sin } => {
                                    let angle: f64 =
                                        freq.iter().zip(&q).map(|(k, q)| f64::from(*k) * q).sum();
                                    if *sin {
                                        angle.sin()
                                    } else {
                                        angle.cos()
                                    }
                                }
                                Factor::Product(_) => panic!("a product in the harmonic form"),
                            }
                    })
                    .sum();
                assert!(
                    (product - harmonic).abs() < 1e-9 * (1.0 + product.abs()),
                    "{p:?}: {product} against {harmonic} at {q:?}"
                );
            }
        }
    }
}
