//! Code emission: a [`Derivation`] → straight-line Rust.
//!
//! Each function body computes sin/cos once per revolute joint (`sin_cos`), builds
//! every monomial once from a smaller one (so q̇₁q̇₂c₂ reuses q̇₁q̇₂), shares identical
//! sub-polynomials across all outputs of the function, and fills the result matrix
//! through `ArrayStorage`: no loops, no heap, no indexing that could panic.

use super::optimize::{Chains, Op, Program, Slot};
use super::setup::TailVar;
use super::spec::{Elementary, Expr, Ratio};
use super::{Derivation, PolyData, Term};
use crate::model::JointKind;
use proc_macro2::{Ident, Literal, TokenStream, TokenTree};
use quote::{format_ident, quote};
use std::collections::{BTreeSet, HashMap};

/// Names and visibility of the generated items.
pub struct Names {
    /// The model type (a unit struct).
    pub model: Ident,
    /// The parameter struct.
    pub params: Ident,
    /// Visibility of both.
    pub vis: TokenStream,
    /// Attributes (doc comments) for the model type.
    pub attrs: TokenStream,
}

/// A straight-line body under construction.
struct Body<'a> {
    var: &'a dyn Fn(usize) -> Ident,
    /// Constants as `T` (generic scalar) rather than `f64` literals.
    generic: bool,
    lets: Vec<TokenStream>,
    monomials: HashMap<Vec<(usize, u16)>, TokenStream>,
    shared: HashMap<String, TokenStream>,
    used: BTreeSet<usize>,
    next: usize,
}

fn lit(x: f64) -> TokenStream {
    let l = Literal::f64_unsuffixed(x);
    quote!(#l)
}

/// A constant of the generic scalar `T` (free for `f64` after inlining).
fn tlit(x: f64) -> TokenStream {
    if x == 0.0 {
        return quote!(T::zero());
    }
    if x == 1.0 {
        return quote!(T::one());
    }
    let l = Literal::f64_unsuffixed(x.abs());
    let v = quote!(::dyngen::nalgebra::convert::<f64, T>(#l));
    if x < 0.0 {
        quote!((-#v))
    } else {
        v
    }
}

impl<'a> Body<'a> {
    fn new(var: &'a dyn Fn(usize) -> Ident) -> Self {
        Body::with_scalar(var, true)
    }

    fn with_scalar(var: &'a dyn Fn(usize) -> Ident, generic: bool) -> Self {
        Body {
            var,
            generic,
            lets: Vec::new(),
            monomials: HashMap::new(),
            shared: HashMap::new(),
            used: BTreeSet::new(),
            next: 0,
        }
    }

    /// A new intermediate. Intermediates live in one array `w` rather than in `let`
    /// bindings: thousands of nested `let` scopes overflow LLVM's debug-info pass.
    fn fresh(&mut self) -> TokenStream {
        let id = format_ident!("w{}", self.next);
        self.next += 1;
        quote!(#id)
    }

    /// Assigns `value` to a new intermediate and returns it.
    fn bind(&mut self, value: TokenStream) -> TokenStream {
        let id = self.fresh();
        self.lets.push(quote!(#id = #value;));
        id
    }

    /// The monomial as an identifier (computed once); `None` for 1.
    fn monomial(&mut self, vars: &[(usize, u16)]) -> Option<TokenStream> {
        if vars.is_empty() {
            return None;
        }
        if vars.len() == 1 && vars[0].1 == 1 {
            self.used.insert(vars[0].0);
            let v = (self.var)(vars[0].0);
            return Some(quote!(#v));
        }
        if let Some(id) = self.monomials.get(vars) {
            return Some(id.clone());
        }
        let mut prefix = vars.to_vec();
        let (last, _) = *prefix.last().expect("nonempty");
        let p = prefix.last_mut().expect("nonempty");
        p.1 -= 1;
        if p.1 == 0 {
            prefix.pop();
        }
        self.used.insert(last);
        let lv = (self.var)(last);
        let rest = self.monomial(&prefix).expect("degree ≥ 2");
        let id = self.bind(quote!(#rest * #lv));
        self.monomials.insert(vars.to_vec(), id.clone());
        Some(id)
    }

    /// Σ coeff · monomial as an expression; shared across the body when it is not a
    /// single term.
    fn zero(&self) -> TokenStream {
        if self.generic {
            quote!(T::zero())
        } else {
            quote!(0.0)
        }
    }

    fn constant(&self, x: f64) -> TokenStream {
        if self.generic {
            tlit(x)
        } else {
            lit(x)
        }
    }

    fn poly(&mut self, terms: &[Term]) -> TokenStream {
        if terms.is_empty() {
            return self.zero();
        }
        let key = format!("{terms:?}");
        if let Some(id) = self.shared.get(&key) {
            return id.clone();
        }
        let mut expr = TokenStream::new();
        for (i, t) in terms.iter().enumerate() {
            let neg = t.coeff.num < 0;
            let mag = Ratio {
                num: t.coeff.num.abs(),
                den: t.coeff.den,
            };
            let mono = self.monomial(&t.vars);
            let piece = match (mono, mag == Ratio::ONE) {
                (Some(m), true) => quote!(#m),
                (Some(m), false) => {
                    let c = self.constant(mag.to_f64());
                    quote!(#c * #m)
                }
                (None, _) => self.constant(mag.to_f64()),
            };
            expr = match (i, neg) {
                (0, false) => piece,
                (0, true) => quote!(-#piece),
                (_, false) => quote!(#expr + #piece),
                (_, true) => quote!(#expr - #piece),
            };
        }
        if terms.len() == 1 {
            return expr;
        }
        let id = self.bind(expr);
        self.shared.insert(key, id.clone());
        id
    }

    /// An entry linear in the coefficients: Σ_k a_k · P_k(q, q̇, q̈).
    fn linear(&mut self, p: &PolyData, a_start: usize) -> TokenStream {
        let by_a = by_coefficient(p, a_start);
        if by_a.is_empty() {
            return self.zero();
        }
        let mut expr = TokenStream::new();
        for (i, (k, ts)) in by_a.iter().enumerate() {
            let inner = self.poly(ts);
            let piece = if *k == usize::MAX {
                inner
            } else {
                self.used.insert(*k);
                let av = (self.var)(*k);
                if ts.len() == 1 && ts[0].vars.is_empty() && ts[0].coeff == Ratio::ONE {
                    quote!(#av)
                } else {
                    quote!(#av * #inner)
                }
            };
            expr = if i == 0 {
                piece
            } else {
                quote!(#expr + #piece)
            };
        }
        expr
    }
}

fn var_ident(d: &Derivation) -> impl Fn(usize) -> Ident + '_ {
    move |v| format_ident!("{}", d.var_name(v))
}

/// Computes sin/cos, then destructures the inputs (and signs of q̇), for the
/// variables the body used.
fn prologue(d: &Derivation, used: &BTreeSet<usize>, inputs: &[&str]) -> TokenStream {
    let n = d.n();
    let mut out = TokenStream::new();
    // q_i itself (a prismatic joint's length); sin/cos read q directly.
    let need_q: Vec<bool> = (0..n).map(|i| used.contains(&(2 * n + i))).collect();
    let need_qd: Vec<bool> = (0..n)
        .map(|i| used.contains(&(3 * n + i)) || used.contains(&(5 * n + i)))
        .collect();
    if inputs.contains(&"q") {
        let joints: Vec<usize> = (0..n)
            .filter(|&i| {
                d.kinds[i] == JointKind::Revolute && (used.contains(&i) || used.contains(&(n + i)))
            })
            .collect();
        let s: Vec<Ident> = joints.iter().map(|i| format_ident!("s{}", i + 1)).collect();
        let c: Vec<Ident> = joints.iter().map(|i| format_ident!("c{}", i + 1)).collect();
        // The angles straight from q: with the sines and cosines computed before
        // anything else is loaded, nothing is live across the (out-of-line) call, and
        // the coefficients are read from `a` where they are used instead of being
        // copied to the stack before the call and back after it.
        let q: Vec<TokenStream> = joints
            .iter()
            .map(|i| {
                let k = Literal::usize_unsuffixed(*i);
                quote!(q.data.0[0][#k])
            })
            .collect();
        match joints.len() {
            0 => {}
            // One joint: the scalar path; several: two at a time (`sin_cos_all`).
            1 => out.extend(quote!(let (#(#s)*, #(#c)*) = ::dyngen::trig::sin_cos(#(#q)*);)),
            _ => out.extend(quote!(let ([#(#s),*], [#(#c),*]) = cpu.sin_cos_all([#(#q),*]);)),
        }
    }
    for inp in inputs {
        let (start, count, src) = match *inp {
            "q" => (2 * n, n, format_ident!("q")),
            "qd" => (3 * n, n, format_ident!("qd")),
            "qdd" => (4 * n, n, format_ident!("qdd")),
            _ => (d.a_start(), d.k(), format_ident!("a")),
        };
        let names: Vec<TokenStream> = (0..count)
            .map(|i| {
                let v = start + i;
                let wanted = match *inp {
                    "q" => need_q[i],
                    "qd" => need_qd[i],
                    _ => used.contains(&v),
                };
                if wanted {
                    let id = format_ident!("{}", d.var_name(v));
                    quote!(#id)
                } else {
                    quote!(_)
                }
            })
            .collect();
        if names.iter().any(|t| t.to_string() != "_") {
            out.extend(quote!(let [#(#names),*] = #src.data.0[0];));
        }
    }
    for i in 0..n {
        if used.contains(&(5 * n + i)) {
            let (sg, qd) = (format_ident!("sg{}", i + 1), format_ident!("qd{}", i + 1));
            // sign(q̇) with sign(0) = 0; NaN stays NaN.
            out.extend(quote!(let #sg = if #qd == T::zero() { T::zero() } else { #qd.signum() };));
        }
    }
    out
}

fn matrix(n: usize, entries: &[TokenStream]) -> TokenStream {
    let cols: Vec<TokenStream> = (0..n)
        .map(|j| {
            let col: Vec<&TokenStream> = (0..n).map(|i| &entries[i * n + j]).collect();
            quote!([#(#col),*])
        })
        .collect();
    quote!(::dyngen::nalgebra::SMatrix::from_array_storage(::dyngen::nalgebra::ArrayStorage([#(#cols),*])))
}

/// M x = b solved by an unrolled LDLᵀ (the algorithm of [`crate::linalg::solve_ldlt`],
/// straight-line for this N): with w_k = L_jk d_k, d_j = M_jj − Σ_{k<j} L_jk w_k,
/// L_ij = (M_ij − Σ_{k<j} L_ik w_k)/d_j; then L y = b, z = D⁻¹ y, Lᵀ x = z. `m` is
/// row-major (the upper triangle is read); evaluates to `Result<SVector, _>`, an error
/// at the first pivot that is not positive (or not a number).
fn ldlt_solve(n: usize, m: &[TokenStream], b: &[TokenStream]) -> TokenStream {
    let id = |name: &str, i: usize, j: usize| format_ident!("{}{}_{}", name, i, j);
    let one = |name: &str, i: usize| format_ident!("{}{}", name, i);
    // acc − Σ x·y over the pairs, fused where the target (or, at run time, the CPU) has FMA.
    let minus = |acc: TokenStream, pairs: Vec<(Ident, Ident)>| {
        pairs
            .into_iter()
            .fold(acc, |acc, (x, y)| quote!(cpu.neg_mul_add(#x, #y, #acc)))
    };
    let mut out = TokenStream::new();
    for j in 0..n {
        for k in 0..j {
            let (w, l, dk) = (id("ldlt_w", j, k), id("ldlt_l", j, k), one("ldlt_d", k));
            out.extend(quote!(let #w = #l * #dk;));
        }
        let mjj = &m[j * n + j];
        let pairs = (0..j).map(|k| (id("ldlt_l", j, k), id("ldlt_w", j, k)));
        let dj_expr = minus(quote!(#mjj), pairs.collect());
        let (dj, inv) = (one("ldlt_d", j), one("ldlt_inv", j));
        let index = Literal::usize_unsuffixed(j);
        out.extend(quote! {
            let #dj = #dj_expr;
            // `!(d > 0)` also catches NaN.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            if !(#dj > T::zero()) {
                return Err(::dyngen::NotPositiveDefinite {
                    index: #index,
                    pivot: ::dyngen::nalgebra::try_convert::<T, f64>(#dj).unwrap_or(f64::NAN),
                });
            }
            let #inv = T::one() / #dj;
        });
        for i in j + 1..n {
            // M is symmetric: M_ij from the upper triangle, m[j][i].
            let mji = &m[j * n + i];
            let pairs = (0..j).map(|k| (id("ldlt_l", i, k), id("ldlt_w", j, k)));
            let e = minus(quote!(#mji), pairs.collect());
            let l = id("ldlt_l", i, j);
            out.extend(quote!(let #l = (#e) * #inv;));
        }
    }
    for (i, bi) in b.iter().enumerate() {
        let pairs = (0..i).map(|k| (id("ldlt_l", i, k), one("ldlt_y", k)));
        let e = minus(quote!(#bi), pairs.collect());
        let y = one("ldlt_y", i);
        out.extend(quote!(let #y = #e;));
    }
    for i in (0..n).rev() {
        let (y, inv) = (one("ldlt_y", i), one("ldlt_inv", i));
        let pairs = (i + 1..n).map(|k| (id("ldlt_l", k, i), one("ldlt_x", k)));
        let e = minus(quote!(#y * #inv), pairs.collect());
        let x = one("ldlt_x", i);
        out.extend(quote!(let #x = #e;));
    }
    let xs: Vec<TokenStream> = (0..n)
        .map(|i| {
            let x = one("ldlt_x", i);
            quote!(#x)
        })
        .collect();
    let v = vector(&xs);
    quote!({ #out Ok(#v) })
}

fn vector(entries: &[TokenStream]) -> TokenStream {
    quote!(::dyngen::nalgebra::SVector::from_array_storage(::dyngen::nalgebra::ArrayStorage([[#(#entries),*]])))
}

/// A value slot as an `f64` expression over `p` (the parameter struct).
pub fn expr_tokens(e: &Expr) -> TokenStream {
    match e {
        Expr::Num(r) => {
            // Suffixed, so `(0.5f64).sin()` has a type even without a parameter in it.
            let l = Literal::f64_suffixed(r.to_f64());
            quote!(#l)
        }
        Expr::Pi => quote!(::core::f64::consts::PI),
        Expr::Param(name) => {
            let id = format_ident!("{}", name);
            quote!(p.#id)
        }
        Expr::JointVar => quote!(0.0),
        Expr::Neg(x) => {
            let x = expr_tokens(x);
            quote!((-#x))
        }
        Expr::Add(x, y) => {
            let (x, y) = (expr_tokens(x), expr_tokens(y));
            quote!((#x + #y))
        }
        Expr::Sub(x, y) => {
            let (x, y) = (expr_tokens(x), expr_tokens(y));
            quote!((#x - #y))
        }
        Expr::Mul(x, y) => {
            let (x, y) = (expr_tokens(x), expr_tokens(y));
            quote!((#x * #y))
        }
        Expr::Div(x, y) => {
            let (x, y) = (expr_tokens(x), expr_tokens(y));
            quote!((#x / #y))
        }
        Expr::Pow(x, n) => {
            let x = expr_tokens(x);
            let n = *n as i32;
            quote!(<f64 as ::dyngen::nalgebra::ComplexField>::powi(#x, #n))
        }
    }
}

/// Text of a tail polynomial, e.g. `Izz1 + m1*d1^2`.
pub fn poly_text(p: &PolyData, name: &dyn Fn(usize) -> String) -> String {
    if p.terms.is_empty() {
        return "0".into();
    }
    let mut s = String::new();
    for (i, t) in p.terms.iter().rev().enumerate() {
        let neg = t.coeff.num < 0;
        let mag = Ratio {
            num: t.coeff.num.abs(),
            den: t.coeff.den,
        };
        if i == 0 {
            if neg {
                s.push('-');
            }
        } else {
            s.push_str(if neg { " - " } else { " + " });
        }
        let mut factors: Vec<String> = Vec::new();
        if mag != Ratio::ONE || t.vars.is_empty() {
            factors.push(mag.to_string());
        }
        for (v, e) in &t.vars {
            let nm = name(*v);
            factors.push(if *e == 1 { nm } else { format!("{nm}^{e}") });
        }
        s.push_str(&factors.join("*"));
    }
    s
}

/// Text of an entry linear in the coefficients, collected by a_k in order:
/// e.g. `a1 + 2*a2*c2` or `a4*c1 + a5*(c1*c2 - s1*s2)`.
pub fn linear_text(d: &Derivation, p: &PolyData) -> String {
    let mut groups: Vec<(usize, PolyData)> = by_coefficient(p, d.a_start())
        .into_iter()
        .map(|(k, terms)| (k, PolyData { terms }))
        .collect();
    groups.sort_by_key(|(k, _)| *k);
    if groups.is_empty() {
        return "0".into();
    }
    let name = |v: usize| d.var_name(v);
    let mut out = String::new();
    for (i, (k, g)) in groups.iter().enumerate() {
        let a = if *k == usize::MAX {
            String::new()
        } else {
            d.var_name(*k)
        };
        let body = poly_text(g, &name);
        let piece = if g.terms.len() == 1 {
            let t = &g.terms[0];
            let neg = t.coeff.num < 0;
            let mag = Ratio {
                num: t.coeff.num.abs(),
                den: t.coeff.den,
            };
            let mut f: Vec<String> = Vec::new();
            if mag != Ratio::ONE {
                f.push(mag.to_string());
            }
            if !a.is_empty() {
                f.push(a.clone());
            }
            for (v, e) in &t.vars {
                f.push(if *e == 1 {
                    name(*v)
                } else {
                    format!("{}^{e}", name(*v))
                });
            }
            if f.is_empty() {
                f.push("1".into());
            }
            (neg, f.join("*"))
        } else if a.is_empty() {
            (false, format!("({body})"))
        } else {
            (false, format!("{a}*({body})"))
        };
        match (i, piece.0) {
            (0, false) => out.push_str(&piece.1),
            (0, true) => {
                out.push('-');
                out.push_str(&piece.1)
            }
            (_, false) => {
                out.push_str(" + ");
                out.push_str(&piece.1)
            }
            (_, true) => {
                out.push_str(" - ");
                out.push_str(&piece.1)
            }
        }
    }
    out
}

/// Operation counts of evaluating `polys` term by term, with no sharing:
/// (multiplications, additions).
pub fn naive_counts(polys: &[PolyData]) -> (usize, usize) {
    let (mut mul, mut add) = (0, 0);
    for p in polys {
        add += p.terms.len().saturating_sub(1);
        for t in &p.terms {
            let deg: usize = t.vars.iter().map(|(_, e)| *e as usize).sum();
            let coeff = t.coeff.num.abs() != 1 || t.coeff.den != 1;
            mul += deg.saturating_sub(1) + usize::from(coeff && deg > 0);
        }
    }
    (mul, add)
}

/// LaTeX of an entry linear in the coefficients: `a_{1} + 2 a_{2} c_{2}`.
pub fn linear_latex(d: &Derivation, p: &PolyData) -> String {
    let text = linear_text(d, p);
    latexify(&text)
}

/// Turns dyngen's plain formula text into LaTeX: `a12` → `a_{12}`, `qd3` → `\dot q_{3}`,
/// `c2^2` → `c_{2}^{2}`, `*` → thin space, `Ixx1` → `I_{xx,1}`.
pub fn latexify(text: &str) -> String {
    let mut out = String::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_ascii_alphabetic() {
            let start = i;
            while i < chars.len() && (chars[i].is_ascii_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            let word: String = chars[start..i].iter().collect();
            let split = word
                .find(|ch: char| ch.is_ascii_digit())
                .unwrap_or(word.len());
            let (stem, idx) = word.split_at(split);
            let base = match stem {
                "qd" => "\\dot q".to_string(),
                "qdd" => "\\ddot q".to_string(),
                "sg" => "\\operatorname{sgn}\\dot q".to_string(),
                "pi" => "\\pi".to_string(),
                "sin" => "\\sin".to_string(),
                "cos" => "\\cos".to_string(),
                s if s.len() > 1 && s.starts_with('I') => format!("I_{{{}", &s[1..]),
                s if s.len() > 1 => format!("\\mathrm{{{s}}}"),
                s => s.to_string(),
            };
            let opened = base.starts_with("I_{");
            if idx.is_empty() {
                out.push_str(&base);
                if opened {
                    out.push('}');
                }
            } else if opened {
                out.push_str(&format!("{base},{idx}}}"));
            } else {
                out.push_str(&format!("{base}_{{{idx}}}"));
            }
            continue;
        }
        match c {
            '*' => out.push_str("\\,"),
            '^' => {
                i += 1;
                let start = i;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
                let e: String = chars[start..i].iter().collect();
                out.push_str(&format!("^{{{e}}}"));
                continue;
            }
            _ => out.push(c),
        }
        i += 1;
    }
    out
}

/// Text name of a stage-1 tail variable.
pub fn tail_name(t: &TailVar) -> String {
    match t {
        TailVar::Param(p) => p.clone(),
        TailVar::Sin(e) => format!("sin({e})"),
        TailVar::Cos(e) => format!("cos({e})"),
        TailVar::Pi => "pi".into(),
    }
}

/// The terms of an entry linear in the coefficients, grouped by the coefficient a_k
/// they carry (its variable index; `usize::MAX` for terms without one), with a_k
/// removed, groups in order of first appearance: p = Σ_k a_k · P_k.
fn by_coefficient(p: &PolyData, a_start: usize) -> Vec<(usize, Vec<Term>)> {
    let mut by_a: Vec<(usize, Vec<Term>)> = Vec::new();
    for t in &p.terms {
        let (a, rest): (Vec<_>, Vec<_>) = t.vars.iter().partition(|(v, _)| *v >= a_start);
        let key = a.first().map(|(v, _)| *v).unwrap_or(usize::MAX);
        let term = Term {
            coeff: t.coeff,
            vars: rest,
        };
        match by_a.iter_mut().find(|(k, _)| *k == key) {
            Some((_, ts)) => ts.push(term),
            None => by_a.push((key, vec![term])),
        }
    }
    by_a
}

/// All generated items.
pub fn emit(d: &Derivation, names: &Names) -> TokenStream {
    let lap_start = std::time::Instant::now();
    let lap = |what: &str| {
        if std::env::var_os("DYNGEN_TIMING").is_some() {
            eprintln!(
                "dyngen:   emit, {what}: {:.3} s",
                lap_start.elapsed().as_secs_f64()
            );
        }
    };
    let n = d.n();
    let k = d.k();
    let a_start = d.a_start();
    let Names {
        model,
        params,
        vis,
        attrs,
    } = names;
    let vi = var_ident(d);

    // Parameter struct.
    let fields: Vec<Ident> = d.params.iter().map(|p| format_ident!("{}", p)).collect();
    let field_index: Vec<usize> = (0..d.params.len()).collect();
    let param_names: Vec<&String> = d.params.iter().collect();
    let np = d.params.len();

    // coefficients(): tail locals, then each a_k.
    let tail_ident = |i: usize| format_ident!("t{}", i);
    let mut cb = Body::with_scalar(&tail_ident, false);
    let a_exprs: Vec<TokenStream> = d.coefficients.iter().map(|c| cb.poly(&c.terms)).collect();
    let mut tail_lets = TokenStream::new();
    for (i, t) in d.tail.iter().enumerate() {
        if !cb.used.contains(&i) {
            continue;
        }
        let id = tail_ident(i);
        let value = match t {
            TailVar::Param(p) => {
                let f = format_ident!("{}", p);
                quote!(p.#f)
            }
            TailVar::Sin(e) => {
                let e = expr_tokens(e);
                quote!(<f64 as ::dyngen::nalgebra::ComplexField>::sin(#e))
            }
            TailVar::Cos(e) => {
                let e = expr_tokens(e);
                quote!(<f64 as ::dyngen::nalgebra::ComplexField>::cos(#e))
            }
            TailVar::Pi => quote!(::core::f64::consts::PI),
        };
        tail_lets.extend(quote!(let #id = #value;));
    }
    let coeff_lets = &cb.lets;
    let coefficients_body = {
        let v = vector(&a_exprs);
        let decl = declare_temps(cb.next, quote!(f64));
        quote!(#tail_lets #decl #(#coeff_lets)* #v)
    };
    let tname = |v: usize| tail_name(&d.tail[v]);
    let coeff_text: Vec<String> = d
        .coefficients
        .iter()
        .map(|c| poly_text(c, &tname))
        .collect();
    let coeff_names: Vec<String> = (1..=k).map(|i| format!("a{i}")).collect();
    let coeff_terms: Vec<TokenStream> = d
        .coefficients
        .iter()
        .map(|c| {
            let ts: Vec<TokenStream> = c
                .terms
                .iter()
                .map(|t| {
                    let (num, den) = (t.coeff.num, t.coeff.den);
                    let vs: Vec<TokenStream> = t
                        .vars
                        .iter()
                        .map(|(v, e)| {
                            let nm = tname(*v);
                            let e = *e as u32;
                            quote!((#nm, #e))
                        })
                        .collect();
                    quote!((#num, #den, &[#(#vs),*]))
                })
                .collect();
            quote!(&[#(#ts),*])
        })
        .collect();

    // The optimised programs (Symbolica's evaluator, Newton–Euler) replace the
    // monomial-CSE bodies unless DYNGEN_EMITTER=monomial asks for those (kept for
    // comparison; not built otherwise, they cost seconds for a 7-joint arm).
    let monomial = std::env::var("DYNGEN_EMITTER").is_ok_and(|v| v == "monomial");
    let monomial_bodies = || {
        // mass_matrix
        let mut mb = Body::new(&vi);
        let m_entries: Vec<TokenStream> = (0..n * n)
            .map(|idx| {
                let (i, j) = (idx / n, idx % n);
                if j < i {
                    quote!()
                } else {
                    mb.linear(&d.mass[idx], a_start)
                }
            })
            .collect();
        let m_entries = symmetric(n, m_entries, &mut mb);
        let mass_body = finish(d, mb, &["q", "a"], matrix(n, &m_entries));

        // gravity
        let mut gb = Body::new(&vi);
        let g_entries: Vec<TokenStream> = d.gravity.iter().map(|p| gb.linear(p, a_start)).collect();
        let gravity_body = finish(d, gb, &["q", "a"], vector(&g_entries));

        // coriolis matrix and vector
        let mut ccb = Body::new(&vi);
        let c_entries: Vec<TokenStream> =
            d.coriolis.iter().map(|p| ccb.linear(p, a_start)).collect();
        let coriolis_body = finish(d, ccb, &["q", "qd", "a"], matrix(n, &c_entries));
        let mut cvb = Body::new(&vi);
        let cv_entries: Vec<TokenStream> = d
            .coriolis_vector
            .iter()
            .map(|p| cvb.linear(p, a_start))
            .collect();
        let cvec_body = finish(d, cvb, &["q", "qd", "a"], vector(&cv_entries));

        // inverse dynamics: τ = M q̈ + c + g + friction, sharing subexpressions across all.
        let mut ib = Body::new(&vi);
        let mut m_ids = vec![quote!(T::zero()); n * n];
        for i in 0..n {
            for j in i..n {
                let e = ib.linear(&d.mass[i * n + j], a_start);
                let id = ib.bind(e);
                m_ids[i * n + j] = id.clone();
                m_ids[j * n + i] = id;
            }
        }
        let mut tau = Vec::new();
        for i in 0..n {
            let c = ib.linear(&d.coriolis_vector[i], a_start);
            let g = ib.linear(&d.gravity[i], a_start);
            let mut sum = quote!(#c + #g);
            if !d.friction[i].terms.is_empty() {
                let f = ib.linear(&d.friction[i], a_start);
                sum = quote!(#sum + #f);
            }
            for j in 0..n {
                let m = &m_ids[i * n + j];
                let qdd = format_ident!("qdd{}", j + 1);
                ib.used.insert(4 * n + j);
                sum = quote!(#sum + #m * #qdd);
            }
            tau.push(sum);
        }
        let id_body = finish(d, ib, &["q", "qd", "qdd", "a"], vector(&tau));
        (mass_body, gravity_body, coriolis_body, cvec_body, id_body)
    };
    let (mass_body, gravity_body, coriolis_body, cvec_body, id_body) = if monomial {
        monomial_bodies()
    } else {
        let pr = &d.programs;
        (
            program_body(d, &pr.mass, &["q", "a"], |o, _| matrix(n, o)),
            program_body(d, &pr.gravity, &["q", "a"], |o, _| vector(o)),
            program_body(d, &pr.coriolis, &["q", "qd", "a"], |o, _| matrix(n, o)),
            program_body(d, &pr.coriolis_vector, &["q", "qd", "a"], |o, _| vector(o)),
            program_body(
                d,
                &pr.inverse_dynamics,
                &["q", "qd", "qdd", "a"],
                |o, used| {
                    // Friction entries are single terms F·q̇_i, F·sign q̇_i: no intermediates.
                    let mut fb = Body::new(&vi);
                    let fr: Vec<TokenStream> =
                        d.friction.iter().map(|p| fb.linear(p, a_start)).collect();
                    used.extend(fb.used.iter().copied());
                    if pr.inverse_dynamics_direct {
                        // o = τ without friction (Newton–Euler form).
                        let tau: Vec<TokenStream> = (0..n)
                            .map(|i| {
                                let t = &o[i];
                                if d.friction[i].terms.is_empty() {
                                    quote!(#t)
                                } else {
                                    let f = &fr[i];
                                    quote!(#t + #f)
                                }
                            })
                            .collect();
                        return vector(&tau);
                    }
                    // o = [M upper triangle, c, g]; τ = M q̈ + c + g + friction.
                    let mut idx = vec![0usize; n * n];
                    let mut k = 0;
                    for i in 0..n {
                        for j in i..n {
                            idx[i * n + j] = k;
                            idx[j * n + i] = k;
                            k += 1;
                        }
                    }
                    let tri = k;
                    let tau: Vec<TokenStream> = (0..n)
                        .map(|i| {
                            let (c, g) = (&o[tri + i], &o[tri + n + i]);
                            let mut sum = quote!(#c + #g);
                            if !d.friction[i].terms.is_empty() {
                                let f = &fr[i];
                                sum = quote!(#sum + #f);
                            }
                            for j in 0..n {
                                let m = &o[idx[i * n + j]];
                                let qdd = format_ident!("qdd{}", j + 1);
                                used.insert(4 * n + j);
                                sum = quote!(#sum + #m * #qdd);
                            }
                            sum
                        })
                        .collect();
                    vector(&tau)
                },
            ),
        )
    };

    // friction, energies
    let mut fb = Body::new(&vi);
    let f_entries: Vec<TokenStream> = d.friction.iter().map(|p| fb.linear(p, a_start)).collect();
    let friction_body = finish(d, fb, &["qd", "a"], vector(&f_entries));
    let mut kb = Body::new(&vi);
    let k_expr = kb.linear(&d.kinetic, a_start);
    let kinetic_body = finish(d, kb, &["q", "qd", "a"], k_expr);
    let mut ub = Body::new(&vi);
    let u_expr = ub.linear(&d.potential, a_start);
    let potential_body = finish(d, ub, &["q", "a"], u_expr);

    // regressor from the expanded τ: Y_ik = ∂τ_i/∂a_k. Built only where it is emitted
    // (no Newton–Euler regressor, or DYNGEN_EMITTER=monomial): for the Panda it took
    // 5 of the macro's 12 s, for an unused body.
    let expanded_regressor = || {
        let mut yb = Body::new(&vi);
        let mut y = vec![quote!(T::zero()); n * k];
        for (i, t) in d.tau.iter().enumerate() {
            // Terms without a coefficient (key usize::MAX) are not in Y.
            for (av, ts) in by_coefficient(t, a_start) {
                if av == usize::MAX {
                    continue;
                }
                y[i * k + (av - a_start)] = yb.poly(&ts);
            }
        }
        let y_matrix = {
            let cols: Vec<TokenStream> = (0..k)
                .map(|kk| {
                    let col: Vec<&TokenStream> = (0..n).map(|i| &y[i * k + kk]).collect();
                    quote!([#(#col),*])
                })
                .collect();
            quote!(::dyngen::nalgebra::SMatrix::from_array_storage(::dyngen::nalgebra::ArrayStorage([#(#cols),*])))
        };
        finish(d, yb, &["q", "qd", "qdd"], y_matrix)
    };
    let nle_body = program_body(
        d,
        &d.programs.nonlinear_effects,
        &["q", "qd", "a"],
        |o, _| vector(o),
    );
    // Forward dynamics: M and C q̇ + g from one program where that is smaller, else
    // from the two functions; then the unrolled LDLᵀ solve of M q̈ = τ − bias.
    let rhs: Vec<TokenStream> = (0..n)
        .map(|i| {
            let i = Literal::usize_unsuffixed(i);
            quote!(rhs[#i])
        })
        .collect();
    let forward_body = match &d.programs.forward {
        Some(prog) => program_body(d, prog, &["q", "qd", "a"], |o, _| {
            let h = vector(&o[n * n..]);
            let solve = ldlt_solve(n, &o[..n * n], &rhs);
            quote! {
                let rhs = tau - (#h + #model::friction(qd, a));
                #solve
            }
        }),
        None => {
            let m: Vec<TokenStream> = (0..n * n)
                .map(|k| {
                    let (i, j) = (k / n, k % n);
                    let (i, j) = (Literal::usize_unsuffixed(i), Literal::usize_unsuffixed(j));
                    quote!(m[(#i, #j)])
                })
                .collect();
            let solve = ldlt_solve(n, &m, &rhs);
            quote! {
                let zero = ::dyngen::nalgebra::SVector::<T, #n>::zeros();
                let rhs = tau - #model::__inverse_dynamics(cpu, q, qd, &zero, a);
                let m = #model::__mass_matrix(cpu, q, a);
                #solve
            }
        }
    };
    lap("function bodies");
    let regressor_body = match &d.programs.regressor {
        Some(prog) if !monomial => program_body(d, prog, &["q", "qd", "qdd"], |o, used| {
            // o = Y without friction, row-major; friction terms F·q̇_i, F·sign q̇_i are
            // added to their coefficient's column.
            let mut entries: Vec<TokenStream> = o.to_vec();
            for (i, f) in d.friction.iter().enumerate() {
                for t in &f.terms {
                    let Some(&(av, _)) = t.vars.iter().find(|(v, _)| *v >= a_start) else {
                        continue;
                    };
                    let mut factor = tlit(t.coeff.to_f64());
                    for &(v, e) in t.vars.iter().filter(|(v, _)| *v < a_start) {
                        used.insert(v);
                        let id = format_ident!("{}", d.var_name(v));
                        for _ in 0..e {
                            factor = quote!(#factor * #id);
                        }
                    }
                    let idx = i * k + (av - a_start);
                    let prev = &entries[idx];
                    entries[idx] = quote!(#prev + #factor);
                }
            }
            let cols: Vec<TokenStream> = (0..k)
                .map(|kk| {
                    let col: Vec<&TokenStream> = (0..n).map(|i| &entries[i * k + kk]).collect();
                    quote!([#(#col),*])
                })
                .collect();
            quote!(::dyngen::nalgebra::SMatrix::from_array_storage(::dyngen::nalgebra::ArrayStorage([#(#cols),*])))
        }),
        _ => expanded_regressor(),
    };

    // model()
    let opt = |e: &Option<Expr>| e.as_ref().map(expr_tokens).unwrap_or_else(|| quote!(0.0));
    let links: Vec<TokenStream> = d
        .spec
        .joints
        .iter()
        .map(|j| {
            let kind = match j.kind {
                JointKind::Revolute => quote!(::dyngen::JointKind::Revolute),
                JointKind::Prismatic => quote!(::dyngen::JointKind::Prismatic),
            };
            let (th, dd, aa, al, m) = (
                expr_tokens(&j.theta),
                expr_tokens(&j.d),
                expr_tokens(&j.a),
                expr_tokens(&j.alpha),
                expr_tokens(&j.mass),
            );
            let com: Vec<TokenStream> = j.com.iter().map(expr_tokens).collect();
            let inertia: Vec<TokenStream> = j.inertia.iter().map(expr_tokens).collect();
            let (fv, fc, jr) = (opt(&j.viscous), opt(&j.coulomb), opt(&j.rotor));
            quote!(::dyngen::Link {
                kind: #kind, theta: #th, d: #dd, a: #aa, alpha: #al, mass: #m,
                com: [#(#com),*], inertia: [#(#inertia),*],
                viscous: #fv, coulomb: #fc, rotor_inertia: #jr,
            })
        })
        .collect();
    let transforms = |ts: &[Elementary]| -> TokenStream {
        let items: Vec<TokenStream> = ts
            .iter()
            .map(|t| match t {
                Elementary::RotX(e) => {
                    let e = expr_tokens(e);
                    quote!(::dyngen::Transform::RotX(#e))
                }
                Elementary::RotY(e) => {
                    let e = expr_tokens(e);
                    quote!(::dyngen::Transform::RotY(#e))
                }
                Elementary::RotZ(e) => {
                    let e = expr_tokens(e);
                    quote!(::dyngen::Transform::RotZ(#e))
                }
                Elementary::Trans(v) => {
                    let v: Vec<TokenStream> = v.iter().map(expr_tokens).collect();
                    quote!(::dyngen::Transform::Trans([#(#v),*]))
                }
            })
            .collect();
        quote!(::dyngen::compose(&[#(#items),*]))
    };
    let base = transforms(&d.spec.base);
    let tool = transforms(&d.spec.tool);
    let convention = match d.spec.convention {
        crate::model::Convention::Standard => quote!(::dyngen::Convention::Standard),
        crate::model::Convention::Modified => quote!(::dyngen::Convention::Modified),
    };
    let grav: Vec<TokenStream> = d.spec.gravity.iter().map(expr_tokens).collect();

    let nn = n * n;
    // The formulas for people: collected by a_k, angle sums folded (`readable`).
    use super::readable;
    lap("regressor and energies");
    // Each entry's readable form once, rendered as text and as LaTeX (symmetric M
    // entries once). Plain data, no Symbolica: the entries are shared out among
    // threads (the Panda's 49 C entries take seconds).
    let lists: [(&[PolyData], bool); 4] = [
        (&d.mass, true),
        (&d.coriolis_vector, false),
        (&d.gravity, false),
        (&d.coriolis, false),
    ];
    let jobs: Vec<(usize, usize)> = lists
        .iter()
        .enumerate()
        .flat_map(|(l, (ps, symmetric))| {
            (0..ps.len())
                .filter(move |i| !(*symmetric && i % n < i / n))
                .map(move |i| (l, i))
        })
        .collect();
    let rendered = render_all(&jobs, |(l, i)| {
        let rd = readable::readable(d, &lists[l].0[i]);
        (
            readable::render(d, &rd, readable::Style::Text),
            readable::render(d, &rd, readable::Style::Latex),
        )
    });
    let mut formulas: [Vec<(String, String)>; 4] =
        std::array::from_fn(|l| vec![(String::new(), String::new()); lists[l].0.len()]);
    for ((l, i), f) in jobs.iter().zip(rendered) {
        formulas[*l][*i] = f;
    }
    // M's lower triangle from the upper one.
    for r in 0..n {
        for c in 0..r {
            formulas[0][r * n + c] = formulas[0][c * n + r].clone();
        }
    }
    let [m_f, c_f, g_f, cm_f] = formulas;
    let (m_text, m_latex): (Vec<String>, Vec<String>) = m_f.into_iter().unzip();
    let (c_text, c_latex): (Vec<String>, Vec<String>) = c_f.into_iter().unzip();
    let (g_text, g_latex): (Vec<String>, Vec<String>) = g_f.into_iter().unzip();
    let (cm_text, cm_latex): (Vec<String>, Vec<String>) = cm_f.into_iter().unzip();
    let k_dyn = d.k_dynamics;
    lap("formulas (text and LaTeX)");
    let coeff_latex: Vec<String> = d
        .coefficients
        .iter()
        .map(|c| latexify(&poly_text(c, &|v| tail_name(&d.tail[v]))))
        .collect();
    // Operation counts: evaluating the expanded entries term by term, against the
    // optimised programs (τ: the joint M, c, g program plus the M q̈ assembly).
    let sincos = (0..n)
        .filter(|&i| d.kinds[i] == JointKind::Revolute)
        .count();
    let pr = &d.programs;
    let tau_extra = if pr.inverse_dynamics_direct {
        (0, 0)
    } else {
        (n * n, n * n + n)
    };
    // The richer table: [mul, add, div, sin_cos] expanded and emitted, per function.
    // sin_cos: the joints whose sine or cosine the function's program reads (the
    // prologue evaluates exactly those).
    let sincos_of = |prog: &Program| -> usize {
        let mut joints = BTreeSet::new();
        for ins in &prog.instrs {
            let mut look = |s: &Slot| {
                if let Slot::Var(v) = s {
                    if *v < 2 * n {
                        joints.insert(v % n);
                    }
                }
            };
            match &ins.op {
                Op::Add(v) | Op::Mul(v) => v.iter().for_each(&mut look),
                Op::Pow(a, _) | Op::Neg(a) | Op::Assign(a) => look(a),
                Op::Sub(a, b) => {
                    look(a);
                    look(b);
                }
            }
        }
        joints.len()
    };
    let friction_counts = {
        let (m, a) = naive_counts(&d.friction);
        let entries = d.friction.iter().filter(|f| !f.terms.is_empty()).count();
        (m, a + entries)
    };
    // (function, expanded (mul, add), emitted program, extra (mul, add) outside it)
    type Row<'p> = (&'static str, (usize, usize), &'p Program, (usize, usize));
    let mut full_rows: Vec<Row> = vec![
        ("mass_matrix", naive_counts(&d.mass), &pr.mass, (0, 0)),
        (
            "coriolis_matrix",
            naive_counts(&d.coriolis),
            &pr.coriolis,
            (0, 0),
        ),
        (
            "coriolis_vector",
            naive_counts(&d.coriolis_vector),
            &pr.coriolis_vector,
            (0, 0),
        ),
        ("gravity", naive_counts(&d.gravity), &pr.gravity, (0, 0)),
        (
            "inverse_dynamics",
            naive_counts(&d.tau),
            &pr.inverse_dynamics,
            if pr.inverse_dynamics_direct {
                friction_counts
            } else {
                tau_extra
            },
        ),
    ];
    let nle_expanded = {
        let (cm, ca) = naive_counts(&d.coriolis_vector);
        let (gm, ga) = naive_counts(&d.gravity);
        (cm + gm, ca + ga + n)
    };
    full_rows.push((
        "nonlinear_effects",
        nle_expanded,
        &pr.nonlinear_effects,
        (0, 0),
    ));
    if let Some(reg) = &pr.regressor {
        // Expanded: every entry Y_ik = ∂τ_i/∂a_k term by term.
        let a0 = d.a_start();
        let mut entries: HashMap<(usize, usize), Vec<Term>> = HashMap::new();
        for (i, p) in d.tau.iter().enumerate() {
            for t in &p.terms {
                let Some(&(av, _)) = t.vars.iter().find(|(v, _)| *v >= a0) else {
                    continue;
                };
                let vars = t.vars.iter().filter(|(v, _)| *v < a0).copied().collect();
                entries.entry((i, av)).or_default().push(Term {
                    coeff: t.coeff,
                    vars,
                });
            }
        }
        let y: Vec<PolyData> = entries
            .into_values()
            .map(|terms| PolyData { terms })
            .collect();
        full_rows.push(("regressor", naive_counts(&y), reg, friction_counts));
    }
    // (function, expanded, emitted), each [mul, add, div, sin_cos].
    let table: Vec<(&str, [usize; 4], [usize; 4])> = full_rows
        .iter()
        .map(|(name, (bm, ba), prog, (em, ea))| {
            let c = prog.counts();
            let sc = sincos_of(prog);
            (
                *name,
                [*bm, *ba, 0, sc],
                [c.mul + em, c.add + ea, c.div, sc],
            )
        })
        .collect();
    let full_table: Vec<TokenStream> = table
        .iter()
        .map(|(name, e, m)| quote!((#name, [#(#e),*], [#(#m),*])))
        .collect();
    let n_full = full_table.len();
    // OPERATION_COUNTS: the multiplications and additions of the first five rows.
    let op_rows: Vec<TokenStream> = table[..5]
        .iter()
        .map(|(name, e, m)| {
            let (bm, ba, am, aa) = (e[0], e[1], m[0], m[1]);
            quote!((#name, #bm, #ba, #am, #aa))
        })
        .collect();
    let doc_list = |label: &str, texts: &[String], cols: usize| -> String {
        let mut s = String::new();
        for (i, t) in texts.iter().enumerate() {
            let idx = if cols > 1 {
                format!("{}{}", i / cols + 1, i % cols + 1)
            } else {
                format!("{}", i + 1)
            };
            let shown = if t.len() > 600 {
                format!(
                    "{}… (full text in the `*_FORMULAS` constants)",
                    &t[..t.char_indices().nth(600).map(|(b, _)| b).unwrap_or(t.len())]
                )
            } else {
                t.clone()
            };
            s.push_str(&format!("- {label}{idx} = `{shown}`\n"));
        }
        s
    };
    let m_doc = format!(
        "The joint-space inertia matrix M(q) = ∂²T/∂q̇²:\n\n{}",
        doc_list("M", &m_text, n)
    );
    let c_doc = format!(
        "c(q, q̇) = C(q, q̇) q̇ (qd_i = q̇_i):\n\n{}",
        doc_list("c", &c_text, 1)
    );
    let cm_doc = format!(
        "C(q, q̇) from the Christoffel symbols: C_kj = Σ_i ½(∂M_kj/∂q_i + ∂M_ki/∂q_j − \
         ∂M_ij/∂q_k) q̇_i, so Ṁ − 2C is skew-symmetric (qd_i = q̇_i):\n\n{}",
        doc_list("C", &cm_text, n)
    );
    let g_doc = format!(
        "g(q) = ∂U/∂q, the torques that hold the arm static:\n\n{}",
        doc_list("g", &g_text, 1)
    );
    let name_str = model.to_string();
    let table: String = coeff_names
        .iter()
        .zip(&coeff_text)
        .map(|(n, t)| format!("- {n} = `{t}`\n"))
        .collect();
    let coeff_doc = format!("The dynamic coefficients a(π) of {name_str}:\n\n{table}");
    let params_doc = format!(
        "Physical parameters of [`{name_str}`], one per symbolic value in its description."
    );
    // The functions over any scalar T, each dispatched on the CPU (`dispatched`).
    let st = quote!(T);
    let vn = quote!(::dyngen::nalgebra::SVector<T, #n>);
    let vk = quote!(::dyngen::nalgebra::SVector<T, #k>);
    let mnn = quote!(::dyngen::nalgebra::SMatrix<T, #n, #n>);
    let mnk = quote!(::dyngen::nalgebra::SMatrix<T, #n, #k>);
    let fwd = quote!(::core::result::Result<::dyngen::nalgebra::SVector<T, #n>, ::dyngen::NotPositiveDefinite>);
    let mut with_copy: Vec<String> = Vec::new();
    // `calls`: the other generated functions the body runs (with its `cpu`); it gets a
    // copy where one of them has one.
    let mut f = |name: &str,
                 doc: &str,
                 args: &[(&str, Ty)],
                 ret: Ty,
                 body: &TokenStream,
                 calls: &[&str]| {
        let inherit = calls.iter().any(|c| with_copy.iter().any(|w| w == c));
        let (tokens, worth) = dispatched(model, name, doc, args, ret, body, inherit);
        if worth {
            with_copy.push(name.to_string());
        }
        tokens
    };
    let nle_doc = "The nonlinear effects C(q, q̇) q̇ + g(q), without friction (τ at q̈ = 0 less \
                   friction; the bias term of computed-torque control), in one program.";
    let mass_fn = f(
        "mass_matrix",
        &m_doc,
        &[("q", &vn), ("a", &vk)],
        &mnn,
        &mass_body,
        &[],
    );
    let coriolis_fn = f(
        "coriolis_matrix",
        &cm_doc,
        &[("q", &vn), ("qd", &vn), ("a", &vk)],
        &mnn,
        &coriolis_body,
        &[],
    );
    let cvec_fn = f(
        "coriolis_vector",
        &c_doc,
        &[("q", &vn), ("qd", &vn), ("a", &vk)],
        &vn,
        &cvec_body,
        &[],
    );
    let gravity_fn = f(
        "gravity",
        &g_doc,
        &[("q", &vn), ("a", &vk)],
        &vn,
        &gravity_body,
        &[],
    );
    let nle_fn = f(
        "nonlinear_effects",
        nle_doc,
        &[("q", &vn), ("qd", &vn), ("a", &vk)],
        &vn,
        &nle_body,
        &[],
    );
    let id_fn = f(
        "inverse_dynamics",
        "τ = M(q) q̈ + C(q, q̇) q̇ + g(q).",
        &[("q", &vn), ("qd", &vn), ("qdd", &vn), ("a", &vk)],
        &vn,
        &id_body,
        &[],
    );
    let kinetic_fn = f(
        "kinetic_energy",
        "Kinetic energy T = ½ q̇ᵀ M(q) q̇.",
        &[("q", &vn), ("qd", &vn), ("a", &vk)],
        &st,
        &kinetic_body,
        &[],
    );
    let potential_fn = f(
        "potential_energy",
        "Potential energy U(q) = −Σ m_i g₀ᵀ p_ci, up to a constant.",
        &[("q", &vn), ("a", &vk)],
        &st,
        &potential_body,
        &[],
    );
    let regressor_fn = f(
        "regressor",
        "The regressor Y(q, q̇, q̈): τ = Y a, column k the multiplier of a_k.",
        &[("q", &vn), ("qd", &vn), ("qdd", &vn)],
        &mnk,
        &regressor_body,
        &[],
    );
    let forward_fn = f(
        "forward_dynamics",
        "Forward dynamics q̈ = M⁻¹ (τ − C q̇ − g − friction) by an allocation-free LDLᵀ \
         solve; an error when M is not positive definite for these numbers.",
        &[("q", &vn), ("qd", &vn), ("tau", &vn), ("a", &vk)],
        &fwd,
        &forward_body,
        if d.programs.forward.is_none() {
            &["inverse_dynamics", "mass_matrix"]
        } else {
            &[]
        },
    );
    let n_copy = with_copy.len();
    let allow = quote!(#[allow(unused_variables, unused_parens, unused_mut, unused_assignments, non_snake_case, clippy::all, clippy::pedantic)]);

    quote! {
        #[doc = #params_doc]
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        #[allow(non_snake_case)]
        #vis struct #params {
            #( #[doc = concat!("`", #param_names, "`")] pub #fields: f64, )*
        }

        #[allow(non_snake_case)]
        impl #params {
            /// Builds the parameters from values in the order of `PARAMETER_NAMES`.
            pub fn from_values(values: [f64; #np]) -> Self {
                // Indexed, not a `let [..] = values` pattern: a parameter named like a
                // constant or unit struct in scope (`None`, a user's `const`) would
                // turn that pattern refutable.
                Self { #(#fields: values[#field_index]),* }
            }
            /// The values in the order of `PARAMETER_NAMES`.
            pub fn values(&self) -> [f64; #np] {
                [#(self.#fields),*]
            }
        }

        #attrs
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
        #vis struct #model;

        #allow
        impl #model {
            /// Number of joints N.
            pub const N: usize = #n;
            /// Number of dynamic coefficients K.
            pub const K: usize = #k;
            /// How many of the K coefficients enter τ (a_1 … a_K_DYNAMICS); any further
            /// ones enter only the potential energy.
            pub const K_DYNAMICS: usize = #k_dyn;
            /// The coefficient names a1 … aK.
            pub const COEFFICIENT_NAMES: [&'static str; #k] = [#(#coeff_names),*];
            /// Each coefficient's defining expression in the physical parameters.
            pub const COEFFICIENT_EXPRESSIONS: [&'static str; #k] = [#(#coeff_text),*];
            /// Each coefficient as exact terms `(numerator, denominator, [(name, power)])`.
            pub const COEFFICIENT_TERMS: [&'static [(i128, i128, &'static [(&'static str, u32)])]; #k] = [#(#coeff_terms),*];
            /// M(q) entries as LaTeX (row-major).
            pub const MASS_MATRIX_LATEX: [&'static str; #nn] = [#(#m_latex),*];
            /// c(q, q̇) entries as LaTeX.
            pub const CORIOLIS_VECTOR_LATEX: [&'static str; #n] = [#(#c_latex),*];
            /// C(q, q̇) entries (Christoffel form) as LaTeX (row-major).
            pub const CORIOLIS_MATRIX_LATEX: [&'static str; #nn] = [#(#cm_latex),*];
            /// g(q) entries as LaTeX.
            pub const GRAVITY_LATEX: [&'static str; #n] = [#(#g_latex),*];
            /// The coefficients' definitions as LaTeX.
            pub const COEFFICIENT_LATEX: [&'static str; #k] = [#(#coeff_latex),*];
            /// Operation counts per generated function:
            /// `(name, mul, add)` of the expanded entries evaluated term by term, then
            /// `(mul, add)` of the emitted code; plus one `sin_cos` per revolute joint.
            pub const OPERATION_COUNTS: [(&'static str, usize, usize, usize, usize); 5] = [#(#op_rows),*];
            /// Operation counts per generated function (`mass_matrix`, `coriolis_matrix`,
            /// `coriolis_vector`, `gravity`, `inverse_dynamics`, `nonlinear_effects` and,
            /// in the Newton–Euler form, `regressor`), `(name, expanded, emitted)`, each
            /// `[multiplications, additions, divisions, sin_cos calls]`: `expanded` evaluates
            /// the expanded entries term by term, `emitted` is the generated code after
            /// common subexpressions (negations count as additions; friction terms are
            /// counted term by term).
            pub const OPERATIONS: [(&'static str, [usize; 4], [usize; 4]); #n_full] = [#(#full_table),*];
            /// Number of `sin_cos` evaluations (one per revolute joint).
            pub const SIN_COS_CALLS: usize = #sincos;
            /// The functions with a copy compiled for AVX2 and FMA, taken for `f64` at
            /// run time where the build's target lacks them and the CPU has them
            /// (`dyngen::cpu`): those that compute sines and cosines of several joints
            /// or have enough multiply–adds to repay the call.
            pub const CPU_DISPATCHED: [&'static str; #n_copy] = [#(#with_copy),*];
            /// M(q) entry by entry (row-major), in the a_k and sin/cos of the joint angles
            /// (angle sums folded where that is shorter: `cos(q1+q2)`).
            pub const MASS_MATRIX_FORMULAS: [&'static str; #nn] = [#(#m_text),*];
            /// c(q, q̇) = C(q, q̇) q̇ entry by entry, in the a_k, the joint angles and q̇_i (`qd`).
            pub const CORIOLIS_VECTOR_FORMULAS: [&'static str; #n] = [#(#c_text),*];
            /// C(q, q̇) (Christoffel form) entry by entry, row-major, in the a_k, the joint
            /// angles and q̇_i (`qd`).
            pub const CORIOLIS_MATRIX_FORMULAS: [&'static str; #nn] = [#(#cm_text),*];
            /// g(q) entry by entry.
            pub const GRAVITY_FORMULAS: [&'static str; #n] = [#(#g_text),*];
            /// The parameter names, in the order of the fields of the parameter struct.
            pub const PARAMETER_NAMES: [&'static str; #np] = [#(#param_names),*];

            #[doc = #coeff_doc]
            pub fn coefficients(p: &#params) -> ::dyngen::nalgebra::SVector<f64, #k> {
                #coefficients_body
            }
            #mass_fn
            #coriolis_fn
            #cvec_fn
            #gravity_fn
            #nle_fn
            #id_fn
            // Only when dyngen has `alloc` (or `std`): `Model` holds a `Vec`.
            ::dyngen::__with_alloc! {
                /// The same robot as a numeric [`::dyngen::Model`], for `dyngen::numeric`.
                pub fn model(p: &#params) -> ::dyngen::Model {
                    ::dyngen::Model {
                        links: ::dyngen::alloc::vec![#(#links),*],
                        gravity: [#(#grav),*],
                        convention: #convention,
                        base: #base,
                        tool: #tool,
                    }
                }
            }
        }

        #allow
        impl #model {
            /// Joint friction F_v q̇ + F_c sign(q̇), sign(0) = 0 (zero where none is modelled).
            #[inline]
            pub fn friction<T: ::dyngen::nalgebra::RealField + Copy + 'static>(qd: &::dyngen::nalgebra::SVector<T, #n>, a: &::dyngen::nalgebra::SVector<T, #k>) -> ::dyngen::nalgebra::SVector<T, #n> {
                #friction_body
            }
            #kinetic_fn
            #potential_fn
            #regressor_fn
            #forward_fn
        }

        impl ::dyngen::Dynamics<#n, #k> for #model {
            type Params = #params;
            const NAME: &'static str = #name_str;
            const COEFFICIENT_NAMES: [&'static str; #k] = #model::COEFFICIENT_NAMES;
            const COEFFICIENT_EXPRESSIONS: [&'static str; #k] = #model::COEFFICIENT_EXPRESSIONS;
            fn coefficients(p: &#params) -> ::dyngen::nalgebra::SVector<f64, #k> { #model::coefficients(p) }
            fn mass_matrix(q: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SMatrix<f64, #n, #n> { #model::mass_matrix(q, a) }
            fn coriolis_matrix(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SMatrix<f64, #n, #n> { #model::coriolis_matrix(q, qd, a) }
            fn coriolis_vector(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::coriolis_vector(q, qd, a) }
            fn gravity(q: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::gravity(q, a) }
            fn nonlinear_effects(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::nonlinear_effects(q, qd, a) }
            fn forward_dynamics(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, tau: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::core::result::Result<::dyngen::nalgebra::SVector<f64, #n>, ::dyngen::NotPositiveDefinite> { #model::forward_dynamics(q, qd, tau, a) }
            fn inverse_dynamics(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, qdd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::inverse_dynamics(q, qd, qdd, a) }
            ::dyngen::__with_alloc! { fn model(p: &#params) -> ::dyngen::Model { #model::model(p) } }
            fn friction(qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> ::dyngen::nalgebra::SVector<f64, #n> { #model::friction(qd, a) }
            fn kinetic_energy(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> f64 { #model::kinetic_energy(q, qd, a) }
            fn potential_energy(q: &::dyngen::nalgebra::SVector<f64, #n>, a: &::dyngen::nalgebra::SVector<f64, #k>) -> f64 { #model::potential_energy(q, a) }
            fn regressor(q: &::dyngen::nalgebra::SVector<f64, #n>, qd: &::dyngen::nalgebra::SVector<f64, #n>, qdd: &::dyngen::nalgebra::SVector<f64, #n>) -> ::dyngen::nalgebra::SMatrix<f64, #n, #k> { #model::regressor(q, qd, qdd) }
        }
    }
}

/// A type in generated code, over the scalar `T`.
type Ty<'a> = &'a TokenStream;

/// Fewest multiply–adds for which a body without `sin_cos_all` is dispatched.
const DISPATCH_MIN_FUSED: usize = 32;

/// Whether a body gains from its AVX2 and FMA copy. That copy is a function of its own
/// (a function compiled for other CPU features cannot be inlined into its caller), so
/// it costs a call and what inlining would have saved: 3–6 ns measured on the
/// smallest arms, where the 3-joint cylindrical arm's forward dynamics took 17.5 ns
/// instead of 11. It pays where `sin_cos_all` runs (its kernel fuses about a dozen
/// steps per group, and AVX2 takes four angles at once; the planar 2R arm's τ went
/// from 17.4 to 14.8 ns) or the body has at least [`DISPATCH_MIN_FUSED`] fused
/// multiply–adds.
fn worth_dispatching(body: &TokenStream) -> bool {
    // The calls `cpu.<method>(…)`, found in the tokens (their text form differs
    // between proc-macro2's and the compiler's printers).
    fn count(ts: TokenStream, fused: &mut usize, trig: &mut bool) {
        let toks: Vec<TokenTree> = ts.into_iter().collect();
        for (i, t) in toks.iter().enumerate() {
            match t {
                TokenTree::Group(g) => count(g.stream(), fused, trig),
                TokenTree::Ident(id) if id == "cpu" => {
                    let dot =
                        matches!(toks.get(i + 1), Some(TokenTree::Punct(p)) if p.as_char() == '.');
                    match toks.get(i + 2) {
                        Some(TokenTree::Ident(m)) if dot && m == "sin_cos_all" => *trig = true,
                        Some(TokenTree::Ident(m))
                            if dot && (m == "mul_add" || m == "mul_sub" || m == "neg_mul_add") =>
                        {
                            *fused += 1
                        }
                        _ => {}
                    }
                }
                _ => {}
            }
        }
    }
    let (mut fused, mut trig) = (0, false);
    count(body.clone(), &mut fused, &mut trig);
    trig || fused >= DISPATCH_MIN_FUSED
}

/// One generated function over any scalar `T`. `__name` holds the body, which takes
/// its multiply–adds and sin/cos from a `cpu: C` value (`dyngen::cpu`); `name` runs it
/// through `dyngen::cpu::dispatch` where the body is [`worth_dispatching`] (or
/// `inherit`: it calls a function that is), so with `AvxFma` inside a function compiled
/// for AVX2 and FMA when the build's target lacks them, `T` is `f64` and the CPU has
/// them, and with `Baseline` otherwise. Returns the tokens and
/// whether there is such a copy.
fn dispatched(
    model: &Ident,
    name: &str,
    doc: &str,
    args: &[(&str, Ty)],
    ret: Ty,
    body: &TokenStream,
    inherit: bool,
) -> (TokenStream, bool) {
    let name_id = format_ident!("{}", name);
    let inner = format_ident!("__{}", name);
    let ids: Vec<Ident> = args.iter().map(|(a, _)| format_ident!("{}", a)).collect();
    let tys: Vec<&TokenStream> = args.iter().map(|(_, ty)| *ty).collect();
    let bound = quote!(::dyngen::nalgebra::RealField + Copy + 'static);
    let worth = inherit || worth_dispatching(body);
    let call = if worth {
        // A struct of the arguments whose `Body::run` is the body: `dispatch` runs it
        // inside its AVX2 and FMA function, so the generated code has no `unsafe`.
        quote! {
            struct Call<'a, T>(#(&'a #tys),*);
            impl<T: #bound> ::dyngen::cpu::Body for Call<'_, T> {
                type Scalar = T;
                type Out = #ret;
                #[inline(always)]
                fn run<C: ::dyngen::cpu::Cpu>(self, cpu: C) -> #ret {
                    let Call(#(#ids),*) = self;
                    #model::#inner(cpu, #(#ids),*)
                }
            }
            ::dyngen::cpu::dispatch(Call(#(#ids),*))
        }
    } else {
        quote!(Self::#inner(::dyngen::cpu::Baseline, #(#ids),*))
    };
    let tokens = quote! {
        #[doc = #doc]
        #[inline]
        pub fn #name_id<T: #bound>(#(#ids: &#tys),*) -> #ret {
            #call
        }
        #[doc(hidden)]
        #[inline(always)]
        pub fn #inner<T: #bound, C: ::dyngen::cpu::Cpu>(cpu: C, #(#ids: &#tys),*) -> #ret {
            #body
        }
    };
    (tokens, worth)
}

/// Fills the lower triangle with the upper one's (shared) values.
fn symmetric(n: usize, mut e: Vec<TokenStream>, b: &mut Body) -> Vec<TokenStream> {
    for i in 0..n {
        for j in i + 1..n {
            let v = std::mem::take(&mut e[i * n + j]);
            let id = b.bind(v);
            e[i * n + j] = id.clone();
            e[j * n + i] = id;
        }
    }
    e
}

/// A body from an optimised program: intermediates in `w`, outputs in `o`, then
/// `shape` builds the result from `o`.
fn program_body(
    d: &Derivation,
    prog: &Program,
    inputs: &[&str],
    shape: impl Fn(&[TokenStream], &mut BTreeSet<usize>) -> TokenStream,
) -> TokenStream {
    let mut used = BTreeSet::new();
    let mut slot = |s: &Slot| -> TokenStream {
        match s {
            Slot::Var(v) => {
                used.insert(*v);
                let id = format_ident!("{}", d.var_name(*v));
                quote!(#id)
            }
            Slot::Const(c) => tlit(*c),
            Slot::Temp(i) => {
                let id = format_ident!("w{}", i);
                quote!(#id)
            }
            Slot::Out(i) => {
                let i = Literal::usize_unsuffixed(*i);
                quote!(o[#i])
            }
        }
    };
    let fuse = fused_products(prog);
    let mut stmts = Vec::with_capacity(prog.instrs.len());
    for (at, ins) in prog.instrs.iter().enumerate() {
        if fuse.into[at].is_some() {
            continue;
        }
        let out = slot(&ins.out);
        // The products fused into this instruction, by operand position.
        let factors = |k: usize| -> Option<(Slot, Slot)> {
            let i = fuse.from[at].iter().find(|(pos, _)| *pos == k)?.1;
            match &prog.instrs[i].op {
                Op::Mul(v) => Some((v[0].clone(), v[1].clone())),
                _ => None,
            }
        };
        let rhs = match &ins.op {
            Op::Add(v) if !fuse.from[at].is_empty() => {
                let mut plain = Vec::new();
                let mut products = Vec::new();
                for (k, part) in v.iter().enumerate() {
                    match factors(k) {
                        Some(pq) => products.push(pq),
                        None => plain.push(slot(part)),
                    }
                }
                let mut expr = match plain.split_first() {
                    Some((first, rest)) => {
                        let mut e = first.clone();
                        for part in rest {
                            e = quote!(#e + #part);
                        }
                        e
                    }
                    None => {
                        let (p, q) = products.remove(0);
                        let (p, q) = (slot(&p), slot(&q));
                        quote!(#p * #q)
                    }
                };
                for (p, q) in products {
                    let (p, q) = (slot(&p), slot(&q));
                    expr = quote!(cpu.mul_add(#p, #q, #expr));
                }
                expr
            }
            Op::Sub(a, b) if !fuse.from[at].is_empty() => match (factors(0), factors(1)) {
                (Some((p, q)), other) => {
                    let (p, q) = (slot(&p), slot(&q));
                    let c = match other {
                        Some((x, y)) => {
                            let (x, y) = (slot(&x), slot(&y));
                            quote!(#x * #y)
                        }
                        None => slot(b),
                    };
                    quote!(cpu.mul_sub(#p, #q, #c))
                }
                (None, Some((p, q))) => {
                    let (p, q, c) = (slot(&p), slot(&q), slot(a));
                    quote!(cpu.neg_mul_add(#p, #q, #c))
                }
                (None, None) => unreachable!("a fused instruction has a fused operand"),
            },
            Op::Add(v) | Op::Mul(v) => {
                let plus = matches!(ins.op, Op::Add(_));
                let mut expr = TokenStream::new();
                for (k, part) in v.iter().map(&mut slot).enumerate() {
                    expr = match (k, plus) {
                        (0, _) => part,
                        (_, true) => quote!(#expr + #part),
                        (_, false) => quote!(#expr * #part),
                    };
                }
                if v.is_empty() {
                    expr = if plus {
                        quote!(T::zero())
                    } else {
                        quote!(T::one())
                    };
                }
                expr
            }
            Op::Pow(b, e) => {
                let b = slot(b);
                let e = *e as i32;
                match e {
                    2 => quote!(#b * #b),
                    3 => quote!(#b * #b * #b),
                    -1 => quote!(T::one() / #b),
                    _ => quote!(#b.powi(#e)),
                }
            }
            Op::Sub(a, b) => {
                let (a, b) = (slot(a), slot(b));
                quote!(#a - #b)
            }
            Op::Neg(a) => {
                let a = slot(a);
                quote!(-#a)
            }
            Op::Assign(v) => slot(v),
        };
        stmts.push(quote!(#out = #rhs;));
    }
    let temps = prog.temps;
    let outs = prog.outputs;
    let outputs: Vec<TokenStream> = (0..outs)
        .map(|i| {
            let i = Literal::usize_unsuffixed(i);
            quote!(o[#i])
        })
        .collect();
    let result = shape(&outputs, &mut used);
    let pro = prologue(d, &used, inputs);
    let w = declare_temps(temps, quote!(T));
    quote!(#pro #w let mut o = [T::zero(); #outs]; #(#stmts)* #result)
}

/// Which products are fused into the sum that uses them ([`crate::fma`]).
struct Fusion {
    /// For a product instruction: the instruction it is fused into.
    into: Vec<Option<usize>>,
    /// For a sum or difference: (operand position, product instruction) fused into it.
    from: Vec<Vec<(usize, usize)>>,
}

/// A two-factor product into a temporary is fused into the sum or difference that
/// reads it when that is its only use and neither factor is overwritten in between
/// (the programs reuse temporaries; [`Chains`]).
fn fused_products(prog: &Program) -> Fusion {
    let n = prog.instrs.len();
    let mut fusion = Fusion {
        into: vec![None; n],
        from: vec![Vec::new(); n],
    };
    let ch = Chains::new(prog);
    for (i, ins) in prog.instrs.iter().enumerate() {
        let (Op::Mul(v), Slot::Temp(_)) = (&ins.op, &ins.out) else {
            continue;
        };
        let Some((j, k)) = ch.single_reader(i) else {
            continue;
        };
        // The factors move from instruction i to j: none may be rewritten in between
        // (output slots included; Symbolica's programs reuse them too).
        let moved = |s: &Slot| ch.overwritten(s, i, j);
        if v.len() != 2 || v.iter().any(moved) {
            continue;
        }
        let ok = match &prog.instrs[j].op {
            Op::Add(w) => w.len() >= 2,
            Op::Sub(..) => true,
            _ => false,
        };
        if ok {
            fusion.into[i] = Some(j);
            fusion.from[j].push((k, i));
        }
    }
    fusion
}

/// Declares the intermediates `w0 … w{n−1}` as scalar locals, initialised later
/// (types inferred from the assignments). One `let` per 64 names keeps the nesting of
/// scopes shallow: one `let` per intermediate makes thousands of nested scopes, which
/// overflow LLVM's debug-info pass, and an array of intermediates makes optimised
/// builds of large models very slow.
fn declare_temps(n: usize, scalar: TokenStream) -> TokenStream {
    let mut out = TokenStream::new();
    let names: Vec<Ident> = (0..n).map(|i| format_ident!("w{}", i)).collect();
    for chunk in names.chunks(64) {
        let tys = chunk.iter().map(|_| scalar.clone());
        out.extend(quote!(let (#(mut #chunk,)*): (#(#tys,)*);));
    }
    out
}

fn finish(d: &Derivation, b: Body, inputs: &[&str], result: TokenStream) -> TokenStream {
    let pro = prologue(d, &b.used, inputs);
    let lets = &b.lets;
    let decl = declare_temps(b.next, quote!(T));
    quote!(#pro #decl #(#lets)* #result)
}

/// `f` over `jobs` on up to four threads (each takes the next job), results in order.
fn render_all<J: Copy + Sync, R: Send>(jobs: &[J], f: impl Fn(J) -> R + Sync) -> Vec<R> {
    use std::sync::atomic::{AtomicUsize, Ordering};
    use std::sync::Mutex;
    let threads = std::thread::available_parallelism()
        .map_or(1, |p| p.get())
        .clamp(1, 4)
        .min(jobs.len().max(1));
    let next = AtomicUsize::new(0);
    let out: Mutex<Vec<Option<R>>> = Mutex::new((0..jobs.len()).map(|_| None).collect());
    let work = || loop {
        let k = next.fetch_add(1, Ordering::Relaxed);
        let Some(job) = jobs.get(k) else { break };
        let r = f(*job);
        out.lock().unwrap_or_else(|e| e.into_inner())[k] = Some(r);
    };
    std::thread::scope(|s| {
        for _ in 1..threads {
            s.spawn(work);
        }
        work();
    });
    out.into_inner()
        .unwrap_or_else(|e| e.into_inner())
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}
