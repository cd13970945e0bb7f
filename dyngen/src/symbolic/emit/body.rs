//! The straight-line body builder: a body computes sin/cos once per revolute joint
//! (`sin_cos`), builds every monomial once from a smaller one (so q̇₁q̇₂c₂ reuses
//! q̇₁q̇₂), shares identical sub-polynomials across all outputs of the function, and
//! fills the result through `ArrayStorage`: no loops, no heap, no indexing that could
//! panic. Used where a function has no optimised program (`DYNGEN_EMITTER=monomial`,
//! friction, energies, `coefficients()`).

use super::super::spec::Ratio;
use super::super::{Derivation, PolyData, Term};
use crate::model::JointKind;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::{BTreeSet, HashMap};

/// A straight-line body under construction.
pub(super) struct Body<'a> {
    var: &'a dyn Fn(usize) -> Ident,
    /// Constants as `T` (generic scalar) rather than `f64` literals.
    generic: bool,
    /// The assignments `w_i = …;`, in order.
    pub(super) lets: Vec<TokenStream>,
    /// Each monomial's intermediate (built once, from a smaller one).
    monomials: HashMap<Vec<(usize, u16)>, TokenStream>,
    /// Each multi-term sub-polynomial's intermediate, by its terms' text.
    shared: HashMap<String, TokenStream>,
    /// The variables the body reads (their prologue is emitted).
    pub(super) used: BTreeSet<usize>,
    /// The number of intermediates so far.
    pub(super) next: usize,
}

/// The most terms one emitted sum has before its partial sum goes to an intermediate:
/// a sum is a left-nested expression, and rustc's recursion through thousands of levels
/// overflows its stack. The partial sums keep the order of the additions, so the
/// results are the same bits.
pub(super) const SUM_CHUNK: usize = 256;

/// An `f64` literal.
fn lit(x: f64) -> TokenStream {
    let l = Literal::f64_unsuffixed(x);
    quote!(#l)
}

/// A constant of the generic scalar `T` (free for `f64` after inlining).
pub(super) fn tlit(x: f64) -> TokenStream {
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
    pub(super) fn new(var: &'a dyn Fn(usize) -> Ident) -> Self {
        Body::with_scalar(var, true)
    }

    pub(super) fn with_scalar(var: &'a dyn Fn(usize) -> Ident, generic: bool) -> Self {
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

    /// A new intermediate `w0`, `w1`, …, a scalar local that [`declare_temps`] declares
    /// (with the others, not in a `let` of its own: see there).
    fn fresh(&mut self) -> TokenStream {
        let id = format_ident!("w{}", self.next);
        self.next += 1;
        quote!(#id)
    }

    /// Assigns `value` to a new intermediate and returns it.
    pub(super) fn bind(&mut self, value: TokenStream) -> TokenStream {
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

    /// Zero of the body's scalar.
    fn zero(&self) -> TokenStream {
        if self.generic {
            quote!(T::zero())
        } else {
            quote!(0.0)
        }
    }

    /// A constant of the body's scalar.
    fn constant(&self, x: f64) -> TokenStream {
        if self.generic {
            tlit(x)
        } else {
            lit(x)
        }
    }

    /// Σ coeff · monomial as an expression; shared across the body when it is not a
    /// single term.
    pub(super) fn poly(&mut self, terms: &[Term]) -> TokenStream {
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
            if (i + 1).is_multiple_of(SUM_CHUNK) && i + 1 < terms.len() {
                expr = self.bind(expr);
            }
        }
        if terms.len() == 1 {
            return expr;
        }
        let id = self.bind(expr);
        self.shared.insert(key, id.clone());
        id
    }

    /// An entry linear in the coefficients: Σ_k a_k · P_k(q, q̇, q̈).
    pub(super) fn linear(&mut self, p: &PolyData, a_start: usize) -> TokenStream {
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
            if (i + 1).is_multiple_of(SUM_CHUNK) && i + 1 < by_a.len() {
                expr = self.bind(expr);
            }
        }
        expr
    }
}

/// The terms of an entry linear in the coefficients, grouped by the coefficient a_k
/// they carry (its variable index; `usize::MAX` for terms without one), with a_k
/// removed, groups in order of first appearance: p = Σ_k a_k · P_k.
pub(super) fn by_coefficient(p: &PolyData, a_start: usize) -> Vec<(usize, Vec<Term>)> {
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

/// The identifier of variable `v` in generated code (`s1`, `qd2`, `a5`, …).
pub(super) fn var_ident(d: &Derivation) -> impl Fn(usize) -> Ident + '_ {
    move |v| format_ident!("{}", d.var_name(v))
}

/// Computes sin/cos, then destructures the inputs (and signs of q̇), for the
/// variables the body used.
pub(super) fn prologue(d: &Derivation, used: &BTreeSet<usize>, inputs: &[&str]) -> TokenStream {
    let n = d.joint_count();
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
                match d.absorbed_offset(*i) {
                    // s_i, c_i of θ_i = q_i + offset (the derivation's angle).
                    Some(o) => {
                        let o = tlit(o);
                        quote!(q.data.0[0][#k] + #o)
                    }
                    None => quote!(q.data.0[0][#k]),
                }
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
            _ => (d.a_start(), d.coefficient_count(), format_ident!("a")),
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

/// An N×N matrix from its row-major entries, through `ArrayStorage` (column-major).
pub(super) fn matrix(n: usize, entries: &[TokenStream]) -> TokenStream {
    rectangular(n, n, entries)
}

/// A `rows`×`cols` matrix from its row-major entries, through `ArrayStorage`.
pub(super) fn rectangular(rows: usize, cols: usize, entries: &[TokenStream]) -> TokenStream {
    let columns: Vec<TokenStream> = (0..cols)
        .map(|j| {
            let col: Vec<&TokenStream> = (0..rows).map(|i| &entries[i * cols + j]).collect();
            quote!([#(#col),*])
        })
        .collect();
    quote!(::dyngen::nalgebra::SMatrix::from_array_storage(::dyngen::nalgebra::ArrayStorage([#(#columns),*])))
}

/// A vector from its entries, through `ArrayStorage`.
pub(super) fn vector(entries: &[TokenStream]) -> TokenStream {
    quote!(::dyngen::nalgebra::SVector::from_array_storage(::dyngen::nalgebra::ArrayStorage([[#(#entries),*]])))
}

/// Fills the lower triangle with the upper one's (shared) values.
pub(super) fn symmetric(n: usize, mut e: Vec<TokenStream>, b: &mut Body) -> Vec<TokenStream> {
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

/// Declares the intermediates `w0 … w{n−1}` as scalar locals, initialised later
/// (types inferred from the assignments). One `let` per 64 names keeps the nesting of
/// scopes shallow: one `let` per intermediate makes thousands of nested scopes, which
/// overflow LLVM's debug-info pass, and an array of intermediates makes optimised
/// builds of large models very slow.
pub(super) fn declare_temps(n: usize, scalar: TokenStream) -> TokenStream {
    let mut out = TokenStream::new();
    let names: Vec<Ident> = (0..n).map(|i| format_ident!("w{}", i)).collect();
    for chunk in names.chunks(64) {
        let tys = chunk.iter().map(|_| scalar.clone());
        out.extend(quote!(let (#(mut #chunk,)*): (#(#tys,)*);));
    }
    out
}

/// The body with its prologue and intermediates, ending in `result`.
pub(super) fn finish(d: &Derivation, b: Body, inputs: &[&str], result: TokenStream) -> TokenStream {
    let pro = prologue(d, &b.used, inputs);
    let lets = &b.lets;
    let decl = declare_temps(b.next, quote!(T));
    quote!(#pro #decl #(#lets)* #result)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A sum of 1,000 terms is emitted as statements of at most [`SUM_CHUNK`] terms
    /// each (rustc recurses through a nested sum and overflows its stack on long ones),
    /// in the same order.
    #[test]
    fn long_sums_are_split_into_bounded_statements() {
        let var = |v: usize| format_ident!("x{}", v);
        let mut body = Body::new(&var);
        let terms: Vec<Term> = (0..1000)
            .map(|v| Term {
                coeff: Ratio::int(if v % 3 == 0 { -2 } else { 1 }),
                vars: vec![(v, 1)],
            })
            .collect();
        let out = body.poly(&terms).to_string();
        let most = body
            .lets
            .iter()
            .map(|l| {
                let l = l.to_string();
                l.matches(" + ").count() + l.matches(" - ").count()
            })
            .max()
            .unwrap_or(0);
        assert!(most <= SUM_CHUNK, "a statement with {most} additions");
        assert!(body.lets.len() >= 1000 / SUM_CHUNK, "{}", body.lets.len());
        // The partial sums chain in order: each statement starts from the last one.
        for pair in body.lets.windows(2) {
            let first = pair[0].to_string();
            let id = first
                .split(" =")
                .next()
                .unwrap_or_default()
                .trim()
                .to_string();
            assert!(
                pair[1].to_string().contains(&format!("= {id} ")),
                "{pair:?}"
            );
        }
        assert!(out.starts_with('w'), "{out}");
    }
}
