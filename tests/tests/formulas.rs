//! The printed formulas (`*_FORMULAS`, `*_LATEX`) read back: two small evaluators
//! written here (text and LaTeX) parse and evaluate them; the 2R arm's must equal the
//! textbook closed forms of docs/derivation.md, every printed entry of M, C, c and g of several
//! robots must agree with the generated functions at random states, and every printed
//! coefficient definition with `coefficients()` (the text must not drift from the code).

use dyngen::Dynamics;
use dyngen_macros::dynamics;
use dyngen_tests::*;
use nalgebra::{SMatrix, SVector};
use robots::{CurvedWrist, Planar2R, Scara, Stanford};

// dyngen-cli/examples/offsets.dyn: two offsets absorbed into their joint angles (the
// formulas print sin/cos of q1 + 0.3 and q2 − 100°, and of their sums), a 55° twist,
// an exact right-angle offset.
dynamics! {
    robot Offsets3 {
        gravity: [0, -g0, 0],
        joints: [
            revolute { theta: q1 + 0.3,    d: 0.2,  a: 0.3,  alpha: 0 },
            revolute { theta: q2 - 100deg, d: 0,    a: 0.25, alpha: 55deg },
            revolute { theta: q3 + 90deg,  d: 0.05, a: 0.1,  alpha: 90deg },
        ],
    }
}

/// A recursive-descent evaluator of the formula text: numbers (integers, decimals),
/// names (a_k, q_i, qd_i, ...), `sin(...)`, `cos(...)`, `+ - * / ^` (integer powers)
/// and parentheses.
struct Eval<'a> {
    s: &'a [u8],
    i: usize,
    var: &'a dyn Fn(&str) -> Option<f64>,
}

impl Eval<'_> {
    fn run(text: &str, var: &dyn Fn(&str) -> Option<f64>) -> Result<f64, String> {
        let mut e = Eval {
            s: text.as_bytes(),
            i: 0,
            var,
        };
        let v = e.sum()?;
        e.ws();
        if e.i != e.s.len() {
            return Err(format!("trailing input at {} in `{text}`", e.i));
        }
        Ok(v)
    }
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i] == b' ' {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.s.get(self.i).copied()
    }
    fn eat(&mut self, c: u8) -> bool {
        if self.peek() == Some(c) {
            self.i += 1;
            true
        } else {
            false
        }
    }
    fn sum(&mut self) -> Result<f64, String> {
        let mut v = self.product()?;
        loop {
            if self.eat(b'+') {
                v += self.product()?;
            } else if self.eat(b'-') {
                v -= self.product()?;
            } else {
                return Ok(v);
            }
        }
    }
    fn product(&mut self) -> Result<f64, String> {
        let mut v = self.unary()?;
        loop {
            if self.eat(b'*') {
                v *= self.unary()?;
            } else if self.eat(b'/') {
                v /= self.unary()?;
            } else {
                return Ok(v);
            }
        }
    }
    fn unary(&mut self) -> Result<f64, String> {
        if self.eat(b'-') {
            return Ok(-self.unary()?);
        }
        let base = self.atom()?;
        if self.eat(b'^') {
            let start = self.i;
            while self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
                self.i += 1;
            }
            let e: i32 = std::str::from_utf8(&self.s[start..self.i])
                .unwrap()
                .parse()
                .map_err(|_| format!("bad exponent at {start}"))?;
            return Ok(base.powi(e));
        }
        Ok(base)
    }
    fn atom(&mut self) -> Result<f64, String> {
        match self.peek() {
            Some(b'(') => {
                self.i += 1;
                let v = self.sum()?;
                if !self.eat(b')') {
                    return Err(format!("missing `)` at {}", self.i));
                }
                Ok(v)
            }
            Some(c) if c.is_ascii_digit() => {
                let start = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_digit() || self.s[self.i] == b'.')
                {
                    self.i += 1;
                }
                std::str::from_utf8(&self.s[start..self.i])
                    .unwrap()
                    .parse()
                    .map_err(|_| format!("bad number at {start}"))
            }
            Some(c) if c.is_ascii_alphabetic() => {
                let start = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_')
                {
                    self.i += 1;
                }
                let name = std::str::from_utf8(&self.s[start..self.i]).unwrap();
                if name == "sin" || name == "cos" {
                    if !self.eat(b'(') {
                        return Err(format!("`{name}` without `(`"));
                    }
                    let x = self.sum()?;
                    if !self.eat(b')') {
                        return Err(format!("missing `)` after {name}"));
                    }
                    return Ok(if name == "sin" { x.sin() } else { x.cos() });
                }
                (self.var)(name).ok_or_else(|| format!("unknown name `{name}`"))
            }
            other => Err(format!(
                "unexpected {:?} at {}",
                other.map(char::from),
                self.i
            )),
        }
    }
}

/// The values of a state: `q1`, `qd1`, `a1`, ... (1-based).
fn state<'a>(q: &'a [f64], qd: &'a [f64], a: &'a [f64]) -> impl Fn(&str) -> Option<f64> + 'a {
    move |name: &str| {
        let split = name.find(|c: char| c.is_ascii_digit())?;
        let (stem, idx) = name.split_at(split);
        let i: usize = idx.parse().ok()?;
        let v = match stem {
            "q" => q,
            "qd" => qd,
            "a" => a,
            _ => return None,
        };
        v.get(i.checked_sub(1)?).copied()
    }
}

fn eval(text: &str, q: &[f64], qd: &[f64], a: &[f64]) -> f64 {
    Eval::run(text, &state(q, qd, a)).unwrap_or_else(|e| panic!("{e}: `{text}`"))
}

#[test]
fn the_evaluator_reads_what_it_should() {
    assert_eq!(
        Tex::run(
            "2\\,a_{2}\\,\\cos(q_{1}+q_{2})",
            &state(&[0.5, 0.25], &[], &[0.0, 3.0])
        ),
        6.0 * 0.75f64.cos()
    );
    assert_eq!(
        Tex::run("\\frac{1}{2}\\,\\dot q_{1}^{2}", &state(&[], &[3.0], &[])),
        4.5
    );
    assert_eq!(
        Tex::run("2\\,\\mathrm{cx}_{2}\\,I_{zz,1}", &|n: &str| match n {
            "cx2" => Some(3.0),
            "Izz1" => Some(0.5),
            _ => None,
        }),
        3.0
    );
    let v = |s: &str| eval(s, &[0.5, -0.25], &[2.0, 3.0], &[1.5]);
    assert_eq!(v("1/2*a1*qd1^2"), 0.5 * 1.5 * 4.0);
    assert_eq!(v("-a1*(qd1 - qd2)"), 1.5);
    assert_eq!(v("cos(q1+q2)"), 0.25f64.cos());
    assert_eq!(v("sin(2*q1-q2)"), 1.25f64.sin());
    assert!(Eval::run("a1 +", &state(&[], &[], &[1.0])).is_err());
    assert!(Eval::run("b1", &state(&[], &[], &[1.0])).is_err());
}

#[test]
fn planar2r_reads_as_the_textbook() {
    // The printed forms of docs/derivation.md, written with cos/sin of the joint angles.
    assert_eq!(Planar2R::MASS_MATRIX_FORMULAS[0], "a1 + 2*a2*cos(q2)");
    assert_eq!(Planar2R::MASS_MATRIX_FORMULAS[1], "a2*cos(q2) + a3");
    assert_eq!(Planar2R::MASS_MATRIX_FORMULAS[3], "a3");
    assert_eq!(Planar2R::GRAVITY_FORMULAS[0], "a4*cos(q1) + a5*cos(q1+q2)");
    assert_eq!(Planar2R::GRAVITY_FORMULAS[1], "a5*cos(q1+q2)");
    assert_eq!(
        Planar2R::CORIOLIS_VECTOR_FORMULAS[0],
        "-a2*sin(q2)*(2*qd1*qd2 + qd2^2)"
    );
    assert_eq!(Planar2R::CORIOLIS_VECTOR_FORMULAS[1], "a2*sin(q2)*qd1^2");
    assert!(Planar2R::GRAVITY_LATEX[0].contains("\\cos(q_{1}+q_{2})"));
}

#[test]
fn planar2r_printed_equals_textbook_closed_forms() {
    let mut rng = SplitMix64(2024);
    for _ in 0..200 {
        let a: Vec<f64> = (0..5).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let q = [rng.uniform(-3.2, 3.2), rng.uniform(-3.2, 3.2)];
        let qd = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
        // docs/derivation.md: M₁₁ = a₁ + 2a₂ cos q₂, M₁₂ = a₃ + a₂ cos q₂, M₂₂ = a₃,
        // c₁ = −a₂ sin q₂ (q̇₂² + 2 q̇₁ q̇₂), c₂ = a₂ sin q₂ q̇₁²,
        // g₁ = a₄ cos q₁ + a₅ cos(q₁+q₂), g₂ = a₅ cos(q₁+q₂).
        let m = [
            a[0] + 2.0 * a[1] * c2,
            a[2] + a[1] * c2,
            a[2] + a[1] * c2,
            a[2],
        ];
        let c = [
            -a[1] * s2 * (qd[1] * qd[1] + 2.0 * qd[0] * qd[1]),
            a[1] * s2 * qd[0] * qd[0],
        ];
        let g = [a[3] * c1 + a[4] * c12, a[4] * c12];
        let pm: Vec<f64> = Planar2R::MASS_MATRIX_FORMULAS
            .iter()
            .map(|t| eval(t, &q, &qd, &a))
            .collect();
        let pc: Vec<f64> = Planar2R::CORIOLIS_VECTOR_FORMULAS
            .iter()
            .map(|t| eval(t, &q, &qd, &a))
            .collect();
        let pg: Vec<f64> = Planar2R::GRAVITY_FORMULAS
            .iter()
            .map(|t| eval(t, &q, &qd, &a))
            .collect();
        assert!(relative_error(&pm, &m, 1e-300) < 1e-14, "{pm:?} {m:?}");
        assert!(relative_error(&pc, &c, 1e-300) < 1e-14, "{pc:?} {c:?}");
        assert!(relative_error(&pg, &g, 1e-300) < 1e-14, "{pg:?} {g:?}");
    }
}

/// M, C, c and g entry by entry (row-major), as printed in one style.
type Printed<'a> = [&'a [&'a str]; 4];

/// Every printed entry of M, C, c and g (`eval` reads one style) against the generated
/// functions, at random states and random coefficients (every entry is linear in a,
/// so any a tests the text): the worst relative difference.
fn entries_agree<R: Dynamics<N, K>, const N: usize, const K: usize>(
    printed: Printed,
    eval: impl Fn(&str, &dyn Fn(&str) -> Option<f64>) -> f64,
    seed: u64,
) -> f64 {
    let [mf, cmf, cf, gf] = printed;
    assert_eq!(
        (mf.len(), cmf.len(), cf.len(), gf.len()),
        (N * N, N * N, N, N)
    );
    let row_major =
        |m: SMatrix<f64, N, N>| -> Vec<f64> { (0..N * N).map(|x| m[(x / N, x % N)]).collect() };
    let mut rng = SplitMix64(seed);
    let mut worst = 0.0f64;
    for _ in 0..50 {
        let q = SVector::<f64, N>::from_fn(|_, _| rng.uniform(-3.0, 3.0));
        let qd = SVector::<f64, N>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
        let a = SVector::<f64, K>::from_fn(|_, _| rng.uniform(-1.0, 1.0));
        let var = state(q.as_slice(), qd.as_slice(), a.as_slice());
        let ev = |ts: &[&str]| -> Vec<f64> { ts.iter().map(|t| eval(t, &var)).collect() };
        worst = worst
            .max(relative_error(
                &ev(mf),
                &row_major(R::mass_matrix(&q, &a)),
                1e-300,
            ))
            .max(relative_error(
                &ev(cmf),
                &row_major(R::coriolis_matrix(&q, &qd, &a)),
                1e-300,
            ))
            .max(relative_error(
                &ev(cf),
                R::coriolis_vector(&q, &qd, &a).as_slice(),
                1e-300,
            ))
            .max(relative_error(
                &ev(gf),
                R::gravity(&q, &a).as_slice(),
                1e-300,
            ));
    }
    worst
}

fn text(t: &str, var: &dyn Fn(&str) -> Option<f64>) -> f64 {
    Eval::run(t, var).unwrap_or_else(|e| panic!("{e}: `{t}`"))
}

fn tex(t: &str, var: &dyn Fn(&str) -> Option<f64>) -> f64 {
    Tex::run(t, var)
}

/// The printed text and LaTeX of M, C, c and g of five arms (two with absorbed joint
/// offsets) against their functions.
#[test]
fn printed_formulas_agree_with_generated_code() {
    macro_rules! check {
        ($robot:ty, $seed:expr) => {{
            let w_text = entries_agree::<$robot, { <$robot>::N }, { <$robot>::K }>(
                [
                    &<$robot>::MASS_MATRIX_FORMULAS,
                    &<$robot>::CORIOLIS_MATRIX_FORMULAS,
                    &<$robot>::CORIOLIS_VECTOR_FORMULAS,
                    &<$robot>::GRAVITY_FORMULAS,
                ],
                text,
                $seed,
            );
            let w_tex = entries_agree::<$robot, { <$robot>::N }, { <$robot>::K }>(
                [
                    &<$robot>::MASS_MATRIX_LATEX,
                    &<$robot>::CORIOLIS_MATRIX_LATEX,
                    &<$robot>::CORIOLIS_VECTOR_LATEX,
                    &<$robot>::GRAVITY_LATEX,
                ],
                tex,
                $seed + 1,
            );
            eprintln!(
                "{}: printed vs generated, worst relative difference {w_text:e} (text), {w_tex:e} (LaTeX)",
                stringify!($robot)
            );
            assert!(w_text < 1e-12 && w_tex < 1e-12, "{}: {w_text:e} {w_tex:e}", stringify!($robot));
        }};
    }
    check!(Planar2R, 1);
    check!(Scara, 3);
    check!(Stanford, 5);
    check!(CurvedWrist, 7);
    check!(Offsets3, 9);
}

/// The absorbed offsets are written out where the angles are (`cos(q1+q2-1.44…)`), and
/// the sines and cosines of the 55° twist print as decimals, not as a tiny common
/// factor of huge integers.
#[test]
fn absorbed_offsets_print_in_the_angles() {
    let g1 = Offsets3::GRAVITY_FORMULAS[0];
    // 0.3 − 100° = −1.4453292519943295 rad (to within the last digit's rounding).
    assert!(g1.contains("cos(q1+0.3)"), "{g1}");
    assert!(g1.contains("cos(q1+q2-1.44532925199"), "{g1}");
    for f in Offsets3::MASS_MATRIX_FORMULAS
        .iter()
        .chain(&Offsets3::GRAVITY_FORMULAS)
    {
        assert!(!f.contains("0.0000000"), "{f}");
    }
}

/// The 2R arm's printed C as in docs/derivation.md.
#[test]
fn planar2r_printed_coriolis_matrix_is_the_textbook() {
    // The 2R arm's C as in docs/derivation.md: C11 = −a2 s2 q̇2, C12 = −a2 s2 (q̇1 + q̇2),
    // C21 = a2 s2 q̇1, C22 = 0 (checked as values: the text's form is the printer's).
    let mut rng = SplitMix64(9);
    for _ in 0..20 {
        let q = [rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0)];
        let qd = [rng.uniform(-2.0, 2.0), rng.uniform(-2.0, 2.0)];
        let a: Vec<f64> = (0..5).map(|_| rng.uniform(-1.0, 1.0)).collect();
        let s2 = q[1].sin();
        let want = [
            -a[1] * s2 * qd[1],
            -a[1] * s2 * (qd[0] + qd[1]),
            a[1] * s2 * qd[0],
            0.0,
        ];
        let got: Vec<f64> = Planar2R::CORIOLIS_MATRIX_FORMULAS
            .iter()
            .map(|t| eval(t, &q, &qd, &a))
            .collect();
        assert!(
            relative_error(&got, &want, 1e-300) < 1e-14,
            "{got:?} {want:?}"
        );
    }
}

/// Each printed coefficient definition, as text (`COEFFICIENT_EXPRESSIONS`) and as
/// LaTeX (`COEFFICIENT_LATEX`), evaluated at random parameters, equals
/// `coefficients()`; the worst relative differences (text, LaTeX).
fn coefficients_agree<const NP: usize, const K: usize>(
    names: &[&str; NP],
    (texts, latex): (&[&str; K], &[&str; K]),
    coefficients: impl Fn([f64; NP]) -> SVector<f64, K>,
    seed: u64,
) -> (f64, f64) {
    let mut rng = SplitMix64(seed);
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..20 {
        let values = random_params(names, &mut rng);
        let var = |n: &str| names.iter().position(|x| *x == n).map(|i| values[i]);
        let a = coefficients(values.clone().try_into().expect("length"));
        let text: Vec<f64> = texts
            .iter()
            .map(|t| Eval::run(t, &var).unwrap_or_else(|e| panic!("{e}: `{t}`")))
            .collect();
        let tex: Vec<f64> = latex.iter().map(|t| Tex::run(t, &var)).collect();
        worst.0 = worst.0.max(relative_error(&text, a.as_slice(), 1e-300));
        worst.1 = worst.1.max(relative_error(&tex, a.as_slice(), 1e-300));
    }
    worst
}

#[test]
fn printed_coefficient_definitions_agree_with_coefficients() {
    let w = coefficients_agree(
        &Planar2R::PARAMETER_NAMES,
        (
            &Planar2R::COEFFICIENT_EXPRESSIONS,
            &Planar2R::COEFFICIENT_LATEX,
        ),
        |v| Planar2R::coefficients(&robots::Planar2RParams::from_values(v)),
        10,
    );
    assert!(w.0 < 1e-14 && w.1 < 1e-14, "Planar2R: {w:?}");
    let w = coefficients_agree(
        &Scara::PARAMETER_NAMES,
        (&Scara::COEFFICIENT_EXPRESSIONS, &Scara::COEFFICIENT_LATEX),
        |v| Scara::coefficients(&robots::ScaraParams::from_values(v)),
        11,
    );
    assert!(w.0 < 1e-14 && w.1 < 1e-14, "Scara: {w:?}");
    let w = coefficients_agree(
        &Stanford::PARAMETER_NAMES,
        (
            &Stanford::COEFFICIENT_EXPRESSIONS,
            &Stanford::COEFFICIENT_LATEX,
        ),
        |v| Stanford::coefficients(&robots::StanfordParams::from_values(v)),
        12,
    );
    eprintln!("Stanford: printed coefficient definitions vs coefficients(), worst {w:?}");
    assert!(w.0 < 1e-14 && w.1 < 1e-14, "Stanford: {w:?}");
}

/// A recursive-descent evaluator of the LaTeX the printer writes, for the entries of
/// M, C, c and g and for the coefficients' definitions: numbers, `\frac{n}{d}`, `\,`
/// (product), `\left( … \right)`, `^{n}`, `\sin`/`\cos` (with `^{n}`) of a name or of
/// `(…)` (a space inside is a product: `\cos(2 q_{4})`), and names, whose markup is
/// stripped before `var` looks them up: `a_{2}` → `a2`, `\dot q_{1}` → `qd1`,
/// `\mathrm{cx}_{2}` → `cx2`, `I_{zz,2}` → `Izz2`.
struct Tex<'a> {
    s: &'a [u8],
    i: usize,
    var: &'a dyn Fn(&str) -> Option<f64>,
}

impl Tex<'_> {
    fn run(text: &str, var: &dyn Fn(&str) -> Option<f64>) -> f64 {
        let mut t = Tex {
            s: text.as_bytes(),
            i: 0,
            var,
        };
        let v = t.sum().unwrap_or_else(|e| panic!("{e} in `{text}`"));
        t.ws();
        assert_eq!(t.i, t.s.len(), "trailing LaTeX at {} in `{text}`", t.i);
        v
    }
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i] == b' ' {
            self.i += 1;
        }
    }
    fn lit(&mut self, l: &str) -> bool {
        self.ws();
        if self.s[self.i..].starts_with(l.as_bytes()) {
            self.i += l.len();
            true
        } else {
            false
        }
    }
    fn braced_int(&mut self) -> Result<i32, String> {
        if !self.lit("{") {
            return Err(format!("expected {{ at {}", self.i));
        }
        let start = self.i;
        while self.s[self.i].is_ascii_digit() {
            self.i += 1;
        }
        let n = std::str::from_utf8(&self.s[start..self.i])
            .unwrap()
            .parse()
            .map_err(|e| format!("{e}"))?;
        if !self.lit("}") {
            return Err(format!("expected }} at {}", self.i));
        }
        Ok(n)
    }
    fn sum(&mut self) -> Result<f64, String> {
        let mut v = if self.lit("-") {
            -self.product()?
        } else {
            self.product()?
        };
        loop {
            if self.lit("+") {
                v += self.product()?;
            } else if self.lit("-") {
                v -= self.product()?;
            } else {
                return Ok(v);
            }
        }
    }
    fn product(&mut self) -> Result<f64, String> {
        let mut v = self.power()?;
        while self.lit("\\,") {
            v *= self.power()?;
        }
        Ok(v)
    }
    fn power(&mut self) -> Result<f64, String> {
        let v = self.atom()?;
        if self.lit("^") {
            return Ok(v.powi(self.braced_int()?));
        }
        Ok(v)
    }
    fn atom(&mut self) -> Result<f64, String> {
        self.ws();
        if self.lit("\\left(") {
            let v = self.sum()?;
            return if self.lit("\\right)") {
                Ok(v)
            } else {
                Err(format!("expected \\right) at {}", self.i))
            };
        }
        if self.lit("\\frac{") {
            let n = self.sum()?;
            if !self.lit("}{") {
                return Err(format!("expected }}{{ at {}", self.i));
            }
            let d = self.sum()?;
            if !self.lit("}") {
                return Err(format!("expected }} at {}", self.i));
            }
            return Ok(n / d);
        }
        for (name, f) in [("\\sin", f64::sin as fn(f64) -> f64), ("\\cos", f64::cos)] {
            if self.lit(name) {
                let p = if self.lit("^") { self.braced_int()? } else { 1 };
                let x = if self.lit("(") {
                    let x = self.spaced_sum()?;
                    if !self.lit(")") {
                        return Err(format!("expected ) at {}", self.i));
                    }
                    x
                } else {
                    self.name()?
                };
                return Ok(f(x).powi(p));
            }
        }
        if self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
            return self.number();
        }
        self.name()
    }
    /// An angle's sum, its products written with spaces (`2 q_{4} - q_{5}`).
    fn spaced_sum(&mut self) -> Result<f64, String> {
        let mut x = 0.0;
        let mut sign = 1.0;
        loop {
            let mut t = sign;
            loop {
                self.ws();
                match self.s.get(self.i) {
                    Some(c) if c.is_ascii_digit() => t *= self.number()?,
                    Some(c) if c.is_ascii_alphabetic() || *c == b'\\' => t *= self.name()?,
                    _ => break,
                }
            }
            x += t;
            if self.lit("+") {
                sign = 1.0;
            } else if self.lit("-") {
                sign = -1.0;
            } else {
                return Ok(x);
            }
        }
    }
    fn number(&mut self) -> Result<f64, String> {
        let start = self.i;
        while self.i < self.s.len() && (self.s[self.i].is_ascii_digit() || self.s[self.i] == b'.') {
            self.i += 1;
        }
        std::str::from_utf8(&self.s[start..self.i])
            .unwrap()
            .parse()
            .map_err(|e| format!("{e}"))
    }
    /// A name with its markup stripped, looked up.
    fn name(&mut self) -> Result<f64, String> {
        self.ws();
        let dot = self.lit("\\dot ");
        let mut name = String::new();
        if self.lit("\\mathrm{") {
            while self.s[self.i] != b'}' {
                name.push(self.s[self.i] as char);
                self.i += 1;
            }
            self.i += 1;
        } else {
            while self.i < self.s.len() && self.s[self.i].is_ascii_alphanumeric() {
                name.push(self.s[self.i] as char);
                self.i += 1;
            }
        }
        if name.is_empty() {
            return Err(format!("unexpected LaTeX at {}", self.i));
        }
        if dot {
            name.push('d');
        }
        if self.s[self.i..].starts_with(b"_{") {
            self.i += 2;
            while self.s[self.i] != b'}' {
                if self.s[self.i] != b',' {
                    name.push(self.s[self.i] as char);
                }
                self.i += 1;
            }
            self.i += 1;
        }
        (self.var)(&name).ok_or(format!("unknown name `{name}` at {}", self.i))
    }
}
