//! The harmonic form of a trigonometric polynomial: from its monomials in s_i, c_i, the
//! sum of cos(n·q) and sin(n·q) over integer frequency vectors n, by product to sum in
//! exact integers.

use super::{Factor, Ratio, TrigPoly};
use std::collections::{BTreeMap, HashMap};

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
pub(super) fn harmonic(n: usize, poly: &TrigPoly) -> Option<Vec<(Factor, Ratio)>> {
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
fn by_joint(n: usize, poly: &TrigPoly) -> Option<(Vec<Monomial>, i128)> {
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
) -> Option<HashMap<Box<[i32]>, Gauss>> {
    let mut tables: BTreeMap<(u16, u16), Vec<(i32, Gauss)>> = BTreeMap::new();
    let mut total: HashMap<Box<[i32]>, Gauss> = HashMap::new();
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
fn cos_sin_terms(total: HashMap<Box<[i32]>, Gauss>, den: i128) -> Option<Vec<(Factor, Ratio)>> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    fn r(num: i128, den: i128) -> Ratio {
        Ratio::new(num, den).unwrap()
    }

    /// A polynomial from (monomial over s_i = variable i, c_i = variable n + i, coefficient).
    fn poly(terms: &[(&[(usize, u16)], Ratio)]) -> TrigPoly {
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
            let mut p: TrigPoly = BTreeMap::new();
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
