//! Unit tests of the ring: the variable layout, the Pythagorean reduction (a canonical
//! form: equal quantities reduce to equal polynomials), the derivative in q_i, the
//! vector products, and the sizes and `i128` forms of exact coefficients.

use super::*;
use crate::symbolic::session;

/// Symbolica allows one thread at a time: each test runs inside the session.
fn in_session(f: impl FnOnce() + Send + 'static) {
    session::with_symbolica(f).expect("the Symbolica session");
}

/// Two revolute joints and a prismatic one; the tail: a parameter x and a (sin, cos)
/// pair (st, ct) of an angle with a parameter in it.
fn layout() -> Layout {
    let tail = ["x".into(), "st".into(), "ct".into()];
    let kinds = [
        JointKind::Revolute,
        JointKind::Revolute,
        JointKind::Prismatic,
    ];
    Layout::new(&kinds, &tail, &[(1, 2)], "ring_test")
}

/// The largest exponent of variable `v` in `p`.
fn degree_in(p: &Poly, v: usize) -> u16 {
    p.into_iter().map(|t| t.exponents[v]).max().unwrap_or(0)
}

#[test]
fn the_layout_orders_the_groups_then_the_tail() {
    in_session(|| {
        let l = layout();
        assert_eq!(l.n, 3);
        assert_eq!(l.tail, GROUPS.len() * 3);
        assert_eq!(l.nvars(), l.tail + 3);
        let names: Vec<&str> = l.names.iter().map(String::as_str).collect();
        assert_eq!(&names[..6], ["s1", "s2", "s3", "c1", "c2", "c3"]);
        assert_eq!(&names[l.tail..], ["x", "st", "ct"]);
        for (i, group) in GROUPS.iter().enumerate() {
            let index = [
                l.sin_index(1),
                l.cos_index(1),
                l.position_index(1),
                l.velocity_index(1),
                l.acceleration_index(1),
                l.velocity_sign_index(1),
            ][i];
            assert_eq!(l.names[index], format!("{group}2"));
        }
        assert_eq!(l.trig_pairs, vec![(l.tail + 1, l.tail + 2)]);
    });
}

/// s² + c² reduces to 1 for each revolute joint and for the tail's pair, and s² to
/// 1 − c²: after reduction no s_i has a degree above one. A prismatic joint has no
/// relation.
#[test]
fn pythagoras_reduces_every_sine_to_degree_one() {
    in_session(|| {
        let l = layout();
        let sq = |v: usize| &l.var(v) * &l.var(v);
        for (s, c) in [
            (l.sin_index(0), l.cos_index(0)),
            (l.sin_index(1), l.cos_index(1)),
            (l.tail + 1, l.tail + 2),
        ] {
            assert_eq!(l.reduce(&(&sq(s) + &sq(c))), l.one());
            assert_eq!(l.reduce(&sq(s)), &l.one() - &sq(c));
        }
        // s₁⁴ x = (1 − c₁²)² x.
        let x = l.var(l.tail);
        let s4 = &(&sq(l.sin_index(0)) * &sq(l.sin_index(0))) * &x;
        let expected =
            &(&(&l.one() - &sq(l.cos_index(0))) * &(&l.one() - &sq(l.cos_index(0)))) * &x;
        assert_eq!(l.reduce(&s4), expected);
        assert!(degree_in(&l.reduce(&s4), l.sin_index(0)) == 0);
        // A prismatic joint's variable squared stays as it is.
        assert_eq!(l.reduce(&sq(l.position_index(2))), sq(l.position_index(2)));
        assert_eq!(l.reduce(&l.zero()), l.zero());
    });
}

/// Products of sums of angles: sin²(q₁ + q₂) + cos²(q₁ + q₂) = 1 and
/// sin(2q₁) = 2 s₁ c₁ with cos(2q₁) = 2c₁² − 1 from the product of the rotations,
/// exactly after reduction.
#[test]
fn products_of_rotations_reduce_to_the_identities() {
    in_session(|| {
        let l = layout();
        let (s1, c1, s2, c2) = (
            l.var(l.sin_index(0)),
            l.var(l.cos_index(0)),
            l.var(l.sin_index(1)),
            l.var(l.cos_index(1)),
        );
        let s12 = &(&s1 * &c2) + &(&c1 * &s2);
        let c12 = &(&c1 * &c2) - &(&s1 * &s2);
        assert_eq!(l.reduce(&(&(&s12 * &s12) + &(&c12 * &c12))), l.one());
        // Rot(q₁)·Rot(q₁): cos 2q₁ = c₁² − s₁², reduced 2c₁² − 1.
        let cos_double = &(&c1 * &c1) - &(&s1 * &s1);
        let two = l.rational(2, 1);
        assert_eq!(l.reduce(&cos_double), &(&two * &(&c1 * &c1)) - &l.one());
        // Every reduced product has each s_i of degree at most one.
        let p = l.reduce(&(&(&s12 * &s12) * &(&s1 * &s2)));
        assert!(
            degree_in(&p, l.sin_index(0)) <= 1 && degree_in(&p, l.sin_index(1)) <= 1,
            "{p}"
        );
    });
}

/// ∂/∂q_i of a revolute joint's sine is its cosine and of the cosine minus the sine;
/// of s₁c₁ (½ sin 2q₁) it is cos 2q₁ = 2c₁² − 1; a prismatic joint is differentiated
/// in q_i itself.
#[test]
fn the_derivative_in_q_follows_the_chain_rule() {
    in_session(|| {
        let l = layout();
        let (s1, c1) = (l.var(l.sin_index(0)), l.var(l.cos_index(0)));
        assert_eq!(l.d_dq(&s1, 0), c1);
        assert_eq!(l.d_dq(&c1, 0), &l.zero() - &s1);
        assert_eq!(l.d_dq(&s1, 1), l.zero());
        let two = l.rational(2, 1);
        assert_eq!(l.d_dq(&(&s1 * &c1), 0), &(&two * &(&c1 * &c1)) - &l.one());
        let q3 = l.var(l.position_index(2));
        let x = l.var(l.tail);
        assert_eq!(l.d_dq(&(&(&q3 * &q3) * &x), 2), &(&two * &q3) * &x);
        // The joint rates are constants to ∂/∂q.
        assert_eq!(l.d_dq(&l.var(l.velocity_index(0)), 0), l.zero());
    });
}

/// e_x × e_y = e_z, a · (a × b) = 0 for symbolic vectors, and a + b by components.
#[test]
fn vector_products() {
    in_session(|| {
        let l = layout();
        let e =
            |k: usize| -> V3 { std::array::from_fn(|i| if i == k { l.one() } else { l.zero() }) };
        assert_eq!(cross(&e(0), &e(1)), e(2));
        assert_eq!(cross(&e(1), &e(0)), [l.zero(), l.zero(), l.rational(-1, 1)]);
        let a: V3 = [
            l.var(l.sin_index(0)),
            l.var(l.position_index(2)),
            l.var(l.tail),
        ];
        let b: V3 = [
            l.var(l.cos_index(1)),
            l.var(l.velocity_index(0)),
            l.rational(3, 2),
        ];
        assert!(dot(&a, &cross(&a, &b)).is_zero());
        assert_eq!(dot(&e(1), &a), l.var(l.position_index(2)));
        assert_eq!(add(&a, &b)[2], &l.var(l.tail) + &l.rational(3, 2));
    });
}

/// The sizes of exact coefficients: |c| for short and for long rationals (numerators
/// of 40 digits) to an ulp.
#[test]
fn magnitudes_of_exact_coefficients() {
    in_session(|| {
        assert_eq!(magnitude(&Rational::new(-3, 4)), 0.75);
        assert_eq!(magnitude(&Rational::from(0)), 0.0);
        let big: Integer = "10000000000000000000000000000000000000000".parse().unwrap();
        let third = Rational::from((big, Integer::from(3)));
        let m = magnitude(&third);
        assert!(
            (m / 3.333_333_333_333_333e39 - 1.0).abs() <= 2.0 * f64::EPSILON,
            "{m:e}"
        );
    });
}

/// A coefficient whose numerator and denominator fit `i128` is kept exactly; a longer
/// one becomes the nearest `f64`, as a dyadic fraction; beyond about 10²² none.
#[test]
fn coefficients_as_i128_ratios() {
    in_session(|| {
        let r = ratio_of(&Rational::new(-6, 14)).expect("fits");
        assert_eq!((r.num, r.den), (-3, 7));
        let long = |n: &str, d: &str| {
            let (n, d): (Integer, Integer) = (n.parse().unwrap(), d.parse().unwrap());
            Rational::from((n, d))
        };
        // (10⁴⁰ + 1) / (3·10⁴⁰), beyond i128, rounds to the f64 nearest 1/3.
        let (ten_40, three_ten_40) = (
            format!("1{}1", "0".repeat(39)),
            format!("3{}", "0".repeat(40)),
        );
        let near_third = long(&ten_40, &three_ten_40);
        let r = ratio_of(&near_third).expect("near 1/3");
        assert!(
            (r.to_f64() - 1.0 / 3.0).abs() <= f64::EPSILON / 3.0,
            "{r:?}"
        );
        assert_eq!(r.den.count_ones(), 1, "a dyadic fraction: {r:?}");
        // The quotient of long integers: negative, and scaled by the difference of
        // their lengths; too large for a `Ratio`.
        let x = approx_quotient("-123456789012345678901234567890123", "1000");
        assert!(
            (x / -1.234_567_890_123_456_8e29 - 1.0).abs() <= 2.0 * f64::EPSILON,
            "{x:e}"
        );
        assert!(ratio_of(&long(&format!("-1{}", "0".repeat(45)), "7")).is_none());
        let r = ratio_of(&long("7", "1")).expect("fits");
        assert_eq!((r.num, r.den), (7, 1));
    });
}
