//! Customised recursive Newton–Euler: τ, c = C q̇ and g as nested straight-line programs
//! in the dynamic coefficients a, instead of evaluating the expanded closed forms.
//!
//! Every quantity of the recursion is *graded*: X = Σ_ν ν X_ν, with ν a monomial in the
//! model's parameters (lengths, masses, centres of mass, inertias, g₀) and X_ν a node
//! of a hash-consed expression graph over s_i, c_i, q_i, q̇_i, q̈_i in which symbolic
//! zeros, ones and constants are folded away.
//!
//! The generated code takes a, not the parameters. Each a_k = Σ_ν A_kν ν; pick K pivot
//! monomials P with A_P invertible (Gauss–Jordan over ℚ, low-degree monomials first).
//! The linear functional L(ν) = (A_P⁻¹ a)_ν on P, 0 elsewhere, maps every a_k-polynomial
//! to a_k, so τ_j(a) = L(τ_j): since τ_j = Σ_k Y_jk a_k, L(τ_j) = Σ_k Y_jk L(a_k).
//! L is linear, so it is pushed into the backward pass instead of applied at the end:
//! with L_λ(X) = L(λX) for a monomial shift λ, a link's wrench under L_λ is an ordinary
//! Newton–Euler link wrench with "effective parameters" L(λν), and (standard DH,
//! moments about the joint, in link frame i, r_i = (a_i, d_i sin α_i, d_i cos α_i))
//!
//! f^λ_i = L_λ(F_i) + R_{i+1} f^λ_{i+1},
//! n^λ_i = L_λ(N_i + c_i × F_i) + R_{i+1} n^λ_{i+1} + Σ_ρ r_{i,ρ} × f^{λρ}_i,
//! τ_i = (Rᵀz) · n¹_i (revolute) or (Rᵀz) · f¹_i (prismatic),
//!
//! where F_i = m_i v̇_ci, N_i = I_ci ω̇_i + ω_i × I_ci ω_i. Shifts λ that divide no pivot
//! contribute nothing and are cut. The forward pass (ω, ω̇, v̇) is the textbook one.

use super::optimize::{Instr, Op, Program, Slot};
use super::ring::{magnitude, ratio_of, Layout, Poly};
use super::setup::{JointPolys, Setup};
use super::spec::Ratio;
use crate::model::{Convention, JointKind};
use std::collections::BTreeMap;
use std::hash::{BuildHasherDefault, Hasher};
use symbolica::prelude::*;

mod composite;
mod reassociate;
mod schedule;
pub use composite::{forward_program, mass_program};
use reassociate::reassociate;
use schedule::{emission_order, spill_cost, staged};

/// A hash map under [`FxHasher`]: the graphs and memos here are keyed by node ids
/// and monomials and looked up millions of times per derivation.
type HashMap<K, V> = std::collections::HashMap<K, V, BuildHasherDefault<FxHasher>>;

/// The Fx hash (rustc's own): per 8 bytes, h = (rotl(h, 5) ⊕ x) · 0x517cc1b727220a95.
/// Not resistant to chosen collisions, which do not matter here (the keys come from
/// the user's own robot); SipHash, the default, took 12 % of Stanford's derivation.
#[derive(Default, Clone, Copy)]
struct FxHasher(u64);

impl FxHasher {
    #[inline]
    fn add(&mut self, x: u64) {
        self.0 = (self.0.rotate_left(5) ^ x).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
}

impl Hasher for FxHasher {
    #[inline]
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        let rest = chunks.remainder();
        if !rest.is_empty() {
            let mut b = [0u8; 8];
            b[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(b));
        }
    }
    #[inline]
    fn write_u8(&mut self, x: u8) {
        self.add(x.into());
    }
    #[inline]
    fn write_u16(&mut self, x: u16) {
        self.add(x.into());
    }
    #[inline]
    fn write_u32(&mut self, x: u32) {
        self.add(x.into());
    }
    #[inline]
    fn write_u64(&mut self, x: u64) {
        self.add(x);
    }
    #[inline]
    fn write_usize(&mut self, x: usize) {
        self.add(x as u64);
    }
    #[inline]
    fn finish(&self) -> u64 {
        self.0
    }
}

/// Which terms of τ = M q̈ + C q̇ + g + (rotor) to build.
#[derive(Clone, Copy, Debug)]
pub struct Terms {
    /// Velocity terms (C q̇).
    pub velocity: bool,
    /// Acceleration terms (M q̈, with rotor inertia).
    pub acceleration: bool,
    /// Gravity.
    pub gravity: bool,
}

#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
struct Id(u32);

#[derive(Clone, PartialEq, Eq, Hash, Debug)]
enum Node {
    Const(Ratio),
    Var(usize),
    Add(Id, Id),
    Sub(Id, Id),
    Mul(Id, Id),
    Neg(Id),
}

/// A folded constant: the exact result, or where that overflows `i128` the nearest
/// `f64` of it (products of the sines and cosines of constant angles), which the
/// emitted code would round to anyway.
fn fold(exact: Option<Ratio>, approx: f64) -> Option<Ratio> {
    exact.or_else(|| Ratio::near_f64(approx))
}

/// A hash-consed expression graph with constant folding.
struct Graph {
    nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    overflow: bool,
    /// Differences in one orientation only: b − a (a < b) is −(a − b), a negation
    /// that the enclosing sum or difference absorbs, so a − b and b − a are computed
    /// once (a pivot-order variant; the smaller program wins).
    canonical: bool,
}

const ZERO: Id = Id(0);
const ONE: Id = Id(1);

impl Graph {
    fn new(canonical: bool) -> Graph {
        let mut g = Graph {
            nodes: Vec::new(),
            index: HashMap::default(),
            overflow: false,
            canonical,
        };
        g.intern(Node::Const(Ratio::ZERO));
        g.intern(Node::Const(Ratio::ONE));
        g
    }

    fn intern(&mut self, n: Node) -> Id {
        if let Some(id) = self.index.get(&n) {
            return *id;
        }
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(n.clone());
        self.index.insert(n, id);
        id
    }

    fn konst(&mut self, r: Option<Ratio>) -> Id {
        match r {
            Some(r) => self.intern(Node::Const(r)),
            None => {
                self.overflow = true;
                ZERO
            }
        }
    }

    fn as_const(&self, a: Id) -> Option<Ratio> {
        match self.nodes[a.0 as usize] {
            Node::Const(r) => Some(r),
            _ => None,
        }
    }

    fn neg_of(&self, a: Id) -> Option<Id> {
        match self.nodes[a.0 as usize] {
            Node::Neg(x) => Some(x),
            _ => None,
        }
    }

    fn var(&mut self, v: usize) -> Id {
        self.intern(Node::Var(v))
    }

    fn neg(&mut self, a: Id) -> Id {
        if let Some(r) = self.as_const(a) {
            return self.konst(r.checked_neg());
        }
        if let Some(x) = self.neg_of(a) {
            return x;
        }
        if let Node::Sub(x, y) = self.nodes[a.0 as usize] {
            if !self.canonical {
                return self.sub(y, x);
            }
        }
        self.intern(Node::Neg(a))
    }

    fn add(&mut self, a: Id, b: Id) -> Id {
        if a == ZERO {
            return b;
        }
        if b == ZERO {
            return a;
        }
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            return self.konst(fold(x.checked_add(y), x.to_f64() + y.to_f64()));
        }
        if let Some(y) = self.neg_of(b) {
            return self.sub(a, y);
        }
        if let Some(x) = self.neg_of(a) {
            return self.sub(b, x);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    fn sub(&mut self, a: Id, b: Id) -> Id {
        if b == ZERO {
            return a;
        }
        if a == ZERO {
            return self.neg(b);
        }
        if a == b {
            return ZERO;
        }
        if let (Some(x), Some(y)) = (self.as_const(a), self.as_const(b)) {
            let exact = y.checked_neg().and_then(|y| x.checked_add(y));
            return self.konst(fold(exact, x.to_f64() - y.to_f64()));
        }
        if let Some(y) = self.neg_of(b) {
            return self.add(a, y);
        }
        if let Some(x) = self.neg_of(a) {
            // −x − b = −(x + b)
            let s = self.add(x, b);
            return self.neg(s);
        }
        if self.canonical && a > b {
            let d = self.intern(Node::Sub(b, a));
            return self.intern(Node::Neg(d));
        }
        self.intern(Node::Sub(a, b))
    }

    fn mul(&mut self, a: Id, b: Id) -> Id {
        if a == ZERO || b == ZERO {
            return ZERO;
        }
        if a == ONE {
            return b;
        }
        if b == ONE {
            return a;
        }
        match (self.as_const(a), self.as_const(b)) {
            (Some(x), Some(y)) => {
                return self.konst(fold(x.checked_mul(y), x.to_f64() * y.to_f64()))
            }
            (Some(x), None) if x == Ratio::int(-1) => return self.neg(b),
            (None, Some(y)) if y == Ratio::int(-1) => return self.neg(a),
            _ => {}
        }
        // Signs move outwards, where an enclosing sum absorbs them.
        if let Some(x) = self.neg_of(a) {
            let p = self.mul(x, b);
            return self.neg(p);
        }
        if let Some(y) = self.neg_of(b) {
            let p = self.mul(a, y);
            return self.neg(p);
        }
        if let Some(x) = self.as_const(a) {
            if x.num < 0 {
                let c = self.konst(x.checked_neg());
                let p = self.mul(c, b);
                return self.neg(p);
            }
        }
        if let Some(y) = self.as_const(b) {
            if y.num < 0 {
                let c = self.konst(y.checked_neg());
                let p = self.mul(a, c);
                return self.neg(p);
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    /// How many readers each node has among the nodes reachable from `outs`, an
    /// output counting as one.
    fn uses(&self, outs: &[Id]) -> Vec<u32> {
        let n = self.nodes.len();
        let mut uses = vec![0u32; n];
        let mut live = vec![false; n];
        let mut stack: Vec<Id> = outs.to_vec();
        for o in outs {
            uses[o.0 as usize] += 1;
        }
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut live[id.0 as usize], true) {
                continue;
            }
            let children: Vec<Id> = match &self.nodes[id.0 as usize] {
                Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => vec![*a, *b],
                Node::Neg(a) => vec![*a],
                Node::Const(_) | Node::Var(_) => Vec::new(),
            };
            for c in &children {
                uses[c.0 as usize] += 1;
                stack.push(*c);
            }
        }
        uses
    }

    /// Whether a walk over a maximal sum enters `id`: a sum or negation that is the
    /// walk's top or is read only there (`uses`, from [`Graph::uses`]).
    fn opens(&self, uses: &[u32], id: Id, top: bool) -> bool {
        let sum = matches!(
            self.nodes[id.0 as usize],
            Node::Add(..) | Node::Sub(..) | Node::Neg(_)
        );
        sum && (top || uses[id.0 as usize] == 1)
    }

    /// The signed terms (`true` for +) of the maximal sum at `id`: the nodes it
    /// [opens](Graph::opens) are opened.
    fn sum_leaves(&self, uses: &[u32], id: Id) -> Vec<(Id, bool)> {
        let mut out = Vec::new();
        let mut stack = vec![(id, true, true)];
        while let Some((id, plus, top)) = stack.pop() {
            if !self.opens(uses, id, top) {
                out.push((id, plus));
                continue;
            }
            // Pushed right to left: the terms come out in the written order.
            match self.nodes[id.0 as usize] {
                Node::Add(a, b) => stack.extend([(b, plus, false), (a, plus, false)]),
                Node::Sub(a, b) => stack.extend([(b, !plus, false), (a, plus, false)]),
                Node::Neg(a) => stack.push((a, !plus, false)),
                _ => unreachable!("a sum"),
            }
        }
        out
    }

    /// ∂root/∂x_var by forward differentiation of the graph (memoised per variable).
    fn derivative(&mut self, root: Id, var: usize, memo: &mut HashMap<Id, Id>) -> Id {
        self.derivative_along(root, &[(var, ONE)], memo)
    }

    /// The derivative of `root` along a direction in which variable v changes at the
    /// rate `seeds[v]` (a node; the variables not listed do not change), by forward
    /// differentiation of the graph, memoised per direction: for q_j of a revolute
    /// joint, ṡ_j = c_j and ċ_j = −s_j.
    fn derivative_along(
        &mut self,
        root: Id,
        seeds: &[(usize, Id)],
        memo: &mut HashMap<Id, Id>,
    ) -> Id {
        if let Some(d) = memo.get(&root) {
            return *d;
        }
        let d = match self.nodes[root.0 as usize].clone() {
            Node::Const(_) => ZERO,
            Node::Var(v) => seeds
                .iter()
                .find(|(s, _)| *s == v)
                .map_or(ZERO, |(_, rate)| *rate),
            Node::Add(a, b) => {
                let da = self.derivative_along(a, seeds, memo);
                let db = self.derivative_along(b, seeds, memo);
                self.add(da, db)
            }
            Node::Sub(a, b) => {
                let da = self.derivative_along(a, seeds, memo);
                let db = self.derivative_along(b, seeds, memo);
                self.sub(da, db)
            }
            Node::Mul(a, b) => {
                let da = self.derivative_along(a, seeds, memo);
                let db = self.derivative_along(b, seeds, memo);
                let l = self.mul(da, b);
                let r = self.mul(a, db);
                self.add(l, r)
            }
            Node::Neg(a) => {
                let da = self.derivative_along(a, seeds, memo);
                self.neg(da)
            }
        };
        memo.insert(root, d);
        d
    }

    /// ∂root/∂x_v for every variable v in root's cone, by reverse differentiation
    /// (adjoints w̄, from the root down in decreasing id order, which is a reverse
    /// topological order: a node is interned after its operands): one sweep gives the
    /// whole gradient, where forward differentiation takes one sweep per variable.
    fn gradient(&mut self, root: Id) -> HashMap<usize, Id> {
        let mut adjoint: HashMap<Id, Id> = HashMap::default();
        adjoint.insert(root, ONE);
        let mut pending: std::collections::BinaryHeap<Id> = [root].into();
        let mut grad = HashMap::default();
        while let Some(id) = pending.pop() {
            while pending.peek() == Some(&id) {
                pending.pop();
            }
            let w = adjoint[&id];
            if w == ZERO {
                continue;
            }
            let mut give = |g: &mut Graph, to: Id, by: Id| {
                let sum = match adjoint.get(&to) {
                    Some(&old) => g.add(old, by),
                    None => by,
                };
                adjoint.insert(to, sum);
                pending.push(to);
            };
            match self.nodes[id.0 as usize].clone() {
                Node::Const(_) => {}
                Node::Var(v) => {
                    grad.insert(v, w);
                }
                Node::Add(a, b) => {
                    give(self, a, w);
                    give(self, b, w);
                }
                Node::Sub(a, b) => {
                    give(self, a, w);
                    let m = self.neg(w);
                    give(self, b, m);
                }
                Node::Neg(a) => {
                    let m = self.neg(w);
                    give(self, a, m);
                }
                Node::Mul(a, b) => {
                    let wb = self.mul(w, b);
                    give(self, a, wb);
                    let wa = self.mul(w, a);
                    give(self, b, wa);
                }
            }
        }
        grad
    }
}

/// Exponents of the parameter ("tail") variables.
type Mono = Vec<u16>;
/// Graded value: a polynomial in the physical parameters, coefficients functions of q, q̇, q̈.
/// A graded value Σ_ν ν X_ν (no zero entries).
type G = BTreeMap<Mono, Id>;
type GV = [G; 3];

fn mono_add(a: &Mono, b: &Mono) -> Mono {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

/// Newton–Euler builder: the textbook recursive Newton–Euler algorithm, on graded values.
struct Ne<'a> {
    g: Graph,
    l: &'a Layout,
    width: usize,
    /// L on the pivot monomials (A_P⁻¹ a as combinations of a_k).
    pivots: BTreeMap<Mono, Vec<(usize, Ratio)>>,
    a_start: usize,
    lcache: HashMap<Mono, Id>,
    /// A monomial buffer for [`Ne::apply`].
    scratch: Mono,
    /// Regressor column k: L with a = e_k (constants instead of a-combinations).
    column: Option<usize>,
}

impl Ne<'_> {
    fn zero_mono(&self) -> Mono {
        vec![0; self.width]
    }

    fn scalar(&self, id: Id) -> G {
        let mut g = G::new();
        if id != ZERO {
            g.insert(self.zero_mono(), id);
        }
        g
    }

    /// Lift: p = Σ_ν ν p_ν, split by monomial ν in the physical parameters (p_ν graph nodes).
    /// A stage-1 polynomial as a graded value.
    fn lift(&mut self, p: &Poly) -> G {
        let tail = self.l.tail;
        let mut out = G::new();
        for t in p {
            let mut node = self.g.konst(ratio_of(t.coefficient));
            for (v, e) in t.exponents[..tail].iter().enumerate() {
                for _ in 0..*e {
                    let x = self.g.var(v);
                    node = self.g.mul(node, x);
                }
            }
            let key: Mono = t.exponents[tail..].to_vec();
            let prev = out.get(&key).copied().unwrap_or(ZERO);
            let s = self.g.add(prev, node);
            out.insert(key, s);
        }
        out.retain(|_, v| *v != ZERO);
        out
    }

    /// Graded sum: polynomials in the parameters added coefficient by coefficient.
    fn gadd(&mut self, a: &G, b: &G) -> G {
        self.gcombine(a, b, false)
    }

    /// Graded difference: polynomials in the parameters subtracted coefficient by coefficient.
    fn gsub(&mut self, a: &G, b: &G) -> G {
        self.gcombine(a, b, true)
    }

    /// Graded sum or difference (by `minus`): the loop behind `gadd` and `gsub`.
    /// a ± b, monomial by monomial.
    fn gcombine(&mut self, a: &G, b: &G, minus: bool) -> G {
        let mut out = a.clone();
        for (m, y) in b {
            let x = out.get(m).copied().unwrap_or(ZERO);
            let s = if minus {
                self.g.sub(x, *y)
            } else {
                self.g.add(x, *y)
            };
            out.insert(m.clone(), s);
        }
        out.retain(|_, v| *v != ZERO);
        out
    }

    /// Graded product: polynomials in the parameters multiplied, monomial by monomial.
    fn gmul(&mut self, a: &G, b: &G) -> G {
        let mut out = G::new();
        for (ma, x) in a {
            for (mb, y) in b {
                let m = mono_add(ma, mb);
                let p = self.g.mul(*x, *y);
                let prev = out.get(&m).copied().unwrap_or(ZERO);
                let s = self.g.add(prev, p);
                out.insert(m, s);
            }
        }
        out.retain(|_, v| *v != ZERO);
        out
    }

    fn vadd(&mut self, a: &GV, b: &GV) -> GV {
        [
            self.gadd(&a[0], &b[0]),
            self.gadd(&a[1], &b[1]),
            self.gadd(&a[2], &b[2]),
        ]
    }

    fn cross(&mut self, a: &GV, b: &GV) -> GV {
        let mut comp = |i: usize, j: usize| {
            let p = self.gmul(&a[i], &b[j]);
            let q = self.gmul(&a[j], &b[i]);
            self.gsub(&p, &q)
        };
        [comp(1, 2), comp(2, 0), comp(0, 1)]
    }

    fn scale(&mut self, s: &G, v: &GV) -> GV {
        [
            self.gmul(s, &v[0]),
            self.gmul(s, &v[1]),
            self.gmul(s, &v[2]),
        ]
    }

    /// Rᵀ v.
    fn rot_t(&mut self, r: &[[G; 3]; 3], v: &GV) -> GV {
        let mut row = |k: usize| {
            let a = self.gmul(&r[0][k], &v[0]);
            let b = self.gmul(&r[1][k], &v[1]);
            let c = self.gmul(&r[2][k], &v[2]);
            let ab = self.gadd(&a, &b);
            self.gadd(&ab, &c)
        };
        [row(0), row(1), row(2)]
    }

    /// I v for I = [xx, yy, zz, xy, xz, yz].
    fn inertia_mul(&mut self, i: &[G; 6], v: &GV) -> GV {
        let [xx, yy, zz, xy, xz, yz] = i;
        let mut lin = |a: &G, b: &G, c: &G| {
            let p = self.gmul(a, &v[0]);
            let q = self.gmul(b, &v[1]);
            let r = self.gmul(c, &v[2]);
            let pq = self.gadd(&p, &q);
            self.gadd(&pq, &r)
        };
        [lin(xx, xy, xz), lin(xy, yy, yz), lin(xz, yz, zz)]
    }

    /// L(μ) as a node: the pivot's combination of a_k, or zero.
    fn ell(&mut self, mu: &[u16]) -> Id {
        if let Some(id) = self.lcache.get(mu) {
            return *id;
        }
        let id = match self.pivots.get(mu).cloned() {
            None => ZERO,
            Some(combo) if self.column.is_some() => {
                let k = self.column;
                match combo.iter().find(|(j, _)| Some(*j) == k) {
                    Some((_, r)) => self.g.konst(Some(*r)),
                    None => ZERO,
                }
            }
            Some(combo) => {
                let mut acc = ZERO;
                for (k, r) in combo {
                    let a = self.g.var(self.a_start + k);
                    let c = self.g.konst(Some(r));
                    let t = self.g.mul(c, a);
                    acc = self.g.add(acc, t);
                }
                acc
            }
        };
        self.lcache.insert(mu.to_vec(), id);
        id
    }

    /// Whether λ divides some pivot monomial (otherwise L_λ vanishes).
    fn useful(&self, lambda: &Mono) -> bool {
        self.pivots
            .keys()
            .any(|p| p.iter().zip(lambda).all(|(a, b)| a >= b))
    }

    /// L_λ(x) = Σ_ν L(λν) x_ν.
    fn apply(&mut self, lambda: &Mono, x: &G) -> Id {
        let mut acc = ZERO;
        // λν in one reused buffer: this loop is the derivation's hottest.
        let mut mu = std::mem::take(&mut self.scratch);
        for (nu, xn) in x {
            mu.clear();
            mu.extend(lambda.iter().zip(nu).map(|(a, b)| a + b));
            let l = self.ell(&mu);
            if l != ZERO {
                let t = self.g.mul(l, *xn);
                acc = self.g.add(acc, t);
            }
        }
        self.scratch = mu;
        acc
    }

    fn apply_v(&mut self, lambda: &Mono, x: &GV) -> [Id; 3] {
        [
            self.apply(lambda, &x[0]),
            self.apply(lambda, &x[1]),
            self.apply(lambda, &x[2]),
        ]
    }
}

/// A graded vector by monomial: ρ → (x_ρ, y_ρ, z_ρ).
fn by_monomial(v: &GV) -> BTreeMap<Mono, [Id; 3]> {
    let mut out: BTreeMap<Mono, [Id; 3]> = BTreeMap::new();
    for (k, comp) in v.iter().enumerate() {
        for (rho, x) in comp {
            out.entry(rho.clone()).or_insert([ZERO; 3])[k] = *x;
        }
    }
    out
}

/// Per-link data of the backward pass.
#[derive(Clone)]
struct Link {
    kind: JointKind,
    /// ⁱ⁻¹R_i.
    r: [[G; 3]; 3],
    /// Standard DH: r_i = (a_i, d_i sin α_i, d_i cos α_i) in frame i. Modified DH:
    /// ⁱ⁻¹p_i in frame i − 1.
    offset: GV,
    /// F_i = m_i v̇_ci.
    force: GV,
    /// N_i + c_i × F_i (moment about the link frame's origin).
    moment: GV,
    /// G² J_m q̈_i.
    rotor: G,
}

type Wrench = ([Id; 3], [Id; 3]);

struct Backward<'a, 'b, 'c> {
    ne: &'a mut Ne<'b>,
    links: &'c [Link],
    convention: Convention,
    memo: HashMap<(usize, Mono), Wrench>,
}

impl Backward<'_, '_, '_> {
    /// R (3×3 graded) times the child's carried vector, under shift λ:
    /// Σ_m Σ_ρ R_km,ρ · v^{λρ}_m.
    fn rot_carried(&mut self, child: usize, lambda: &Mono, moment: bool) -> [Id; 3] {
        let r = &self.links[child].r;
        let mut out = [ZERO; 3];
        for (k, row) in r.iter().enumerate() {
            let mut acc = ZERO;
            for (m, entry) in row.iter().enumerate() {
                for (rho, x) in entry {
                    let shifted = mono_add(lambda, rho);
                    let w = self.wrench(child, &shifted);
                    let v = if moment { w.1[m] } else { w.0[m] };
                    let t = self.ne.g.mul(*x, v);
                    acc = self.ne.g.add(acc, t);
                }
            }
            out[k] = acc;
        }
        out
    }

    fn cross_into(&mut self, acc: &mut [Id; 3], a: &[Id; 3], b: &[Id; 3]) {
        let g = &mut self.ne.g;
        for (k, (i, j)) in [(1, 2), (2, 0), (0, 1)].into_iter().enumerate() {
            let p = g.mul(a[i], b[j]);
            let q = g.mul(a[j], b[i]);
            let d = g.sub(p, q);
            acc[k] = g.add(acc[k], d);
        }
    }

    /// (f^λ_i, n^λ_i).
    fn wrench(&mut self, i: usize, lambda: &Mono) -> Wrench {
        if let Some(w) = self.memo.get(&(i, lambda.clone())) {
            return *w;
        }
        if !self.ne.useful(lambda) {
            return ([ZERO; 3], [ZERO; 3]);
        }
        let link = &self.links[i];
        let mut f = self.ne.apply_v(lambda, &link.force);
        let mut n = self.ne.apply_v(lambda, &link.moment);
        let has_child = i + 1 < self.links.len();
        match self.convention {
            Convention::Standard => {
                if has_child {
                    let cf = self.rot_carried(i + 1, lambda, false);
                    let cn = self.rot_carried(i + 1, lambda, true);
                    for k in 0..3 {
                        f[k] = self.ne.g.add(f[k], cf[k]);
                        n[k] = self.ne.g.add(n[k], cn[k]);
                    }
                }
                // + Σ_ρ r_ρ × f^{λρ}_i (ρ = 1 is f itself).
                for (rho, r) in by_monomial(&self.links[i].offset) {
                    let fr = if rho.iter().all(|e| *e == 0) {
                        f
                    } else {
                        let shifted = mono_add(lambda, &rho);
                        self.wrench(i, &shifted).0
                    };
                    self.cross_into(&mut n, &r, &fr);
                }
            }
            Convention::Modified | Convention::General => {
                if has_child {
                    let cf = self.rot_carried(i + 1, lambda, false);
                    let cn = self.rot_carried(i + 1, lambda, true);
                    for k in 0..3 {
                        f[k] = self.ne.g.add(f[k], cf[k]);
                        n[k] = self.ne.g.add(n[k], cn[k]);
                    }
                    // + Σ_ρ p_{i+1,ρ} × (R_{i+1} f_{i+1})^{λρ}.
                    for (rho, p) in by_monomial(&self.links[i + 1].offset) {
                        let shifted = mono_add(lambda, &rho);
                        let rf = self.rot_carried(i + 1, &shifted, false);
                        self.cross_into(&mut n, &p, &rf);
                    }
                }
            }
        }
        let w = (f, n);
        self.memo.insert((i, lambda.clone()), w);
        w
    }
}

/// The Newton–Euler program for the selected terms of τ (without friction), outputs
/// τ_1 … τ_N; `None` when the method does not apply to this model (parameters inside
/// trigonometric functions, where monomials are not independent) or numbers overflow.
pub fn program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
    terms: Terms,
) -> Option<Program> {
    smallest(setup, coefficients, a_start, true, |ne| {
        let links = forward(ne, &setup.joints, &setup.gravity, setup.convention, terms);
        taus(ne, &links, setup.convention)
    })
}

/// Pivot orders tried by [`smallest`].
const PIVOT_ORDERS: u8 = 4;

/// Builds the outputs under every variant (pivot order × canonical differences; each
/// costs milliseconds, and the choice changes the program's size) and keeps the
/// smallest program, its sums [`reassociate`]d by when their terms are ready if
/// `latency` (the function's time is its longest dependency chain; not so for the
/// regressor, whose N·K outputs are independent work, and where the reordering made
/// Stanford's 4–18 % slower, measured), in the emission order [`lower`] chooses for
/// it. `None` when the method does not apply
/// (parameters inside sines and cosines) or every variant overflows.
fn smallest(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
    latency: bool,
    build: impl Fn(&mut Ne) -> Vec<Id>,
) -> Option<Program> {
    let best = smallest_form(setup, coefficients, a_start, latency, build)?;
    Some(lower(&best.g, &best.outs, Some(setup.layout.n), &[]).fold_negations())
}

/// The smallest variant of [`smallest`], before its emission order is chosen.
fn smallest_form(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
    latency: bool,
    build: impl Fn(&mut Ne) -> Vec<Id>,
) -> Option<Form> {
    let l = &setup.layout;
    if !l.trig_pairs.is_empty() {
        return None;
    }
    let trig = latency.then_some(2 * l.n);
    // The smallest variant, then its emission order (which does not change sizes).
    let mut best: Option<Form> = None;
    // The two graph settings share each order's pivots.
    let orders: Vec<_> = (0..PIVOT_ORDERS)
        .map(|order| choose_pivots(l, coefficients, order))
        .collect();
    for variant in 0..2 * PIVOT_ORDERS {
        let Some(pivots) = orders[usize::from(variant % PIVOT_ORDERS)].clone() else {
            continue;
        };
        let mut ne = Ne {
            g: Graph::new(variant >= PIVOT_ORDERS),
            l,
            width: l.nvars() - l.tail,
            pivots,
            a_start,
            lcache: HashMap::default(),
            scratch: Mono::new(),
            column: None,
        };
        let outs = build(&mut ne);
        if ne.g.overflow {
            continue;
        }
        let form = best_form(ne.g, outs, trig);
        if best.as_ref().is_none_or(|b| form.size < b.size) {
            best = Some(form);
        }
    }
    best
}

/// τ_1 … τ_N from the forward pass's links, under the functional `ne` holds.
fn taus(ne: &mut Ne, links: &[Link], convention: Convention) -> Vec<Id> {
    let width = ne.width;
    let n = links.len();
    let mut bw = Backward {
        ne,
        links,
        convention,
        memo: HashMap::default(),
    };
    let unit = vec![0u16; width];
    let mut outs = Vec::with_capacity(n);
    for i in 0..n {
        let kind = bw.links[i].kind;
        let tau = match convention {
            Convention::Standard => {
                // Joint axis z_{i−1} in frame i: the last row of R.
                let axis = &bw.links[i].r[2];
                let mut acc = ZERO;
                for (k, comp) in axis.iter().enumerate() {
                    for (rho, x) in comp {
                        let w = bw.wrench(i, &mono_add(&unit, rho));
                        let v = match kind {
                            JointKind::Revolute => w.1[k],
                            JointKind::Prismatic => w.0[k],
                        };
                        let t = bw.ne.g.mul(*x, v);
                        acc = bw.ne.g.add(acc, t);
                    }
                }
                acc
            }
            Convention::Modified | Convention::General => {
                let w = bw.wrench(i, &unit);
                match kind {
                    JointKind::Revolute => w.1[2],
                    JointKind::Prismatic => w.0[2],
                }
            }
        };
        let r = bw.ne.apply(&unit, &bw.links[i].rotor);
        outs.push(bw.ne.g.add(tau, r));
    }
    outs
}

/// M(q) (N² outputs, row-major) as ∂τ/∂q̈ of the acceleration-only Newton–Euler τ,
/// and C(q, q̇) as ½ ∂c/∂q̇ of its velocity-only c: c = Σ_ij Γ_kij q̇_i q̇_j with the
/// Christoffel symbols Γ_kij symmetric in i, j, so ∂c_k/∂q̇_j = 2 Σ_i Γ_kij q̇_i =
/// 2 C_kj. `None` as for [`program`].
pub fn matrix_program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
    coriolis: bool,
) -> Option<Program> {
    let l = &setup.layout;
    let terms = Terms {
        velocity: coriolis,
        acceleration: !coriolis,
        gravity: false,
    };
    smallest(setup, coefficients, a_start, true, |ne| {
        let links = forward(ne, &setup.joints, &setup.gravity, setup.convention, terms);
        let outs = taus(ne, &links, setup.convention);
        let n = outs.len();
        let half = ne.g.konst(Ratio::new(1, 2));
        let mut m = vec![ZERO; n * n];
        for j in 0..n {
            let var = if coriolis { l.qd(j) } else { l.qdd(j) };
            let mut memo = HashMap::default();
            for i in 0..n {
                if !coriolis && i > j {
                    continue;
                }
                let d = ne.g.derivative(outs[i], var, &mut memo);
                if coriolis {
                    m[i * n + j] = ne.g.mul(half, d);
                } else {
                    m[i * n + j] = d;
                    m[j * n + i] = d;
                }
            }
        }
        m
    })
}

/// The rates of the configuration variables along q_j: (s_j, c_j) turn at (c_j, −s_j)
/// for a revolute joint; q_j itself moves for a prismatic one.
fn q_direction(ne: &mut Ne, j: usize) -> Vec<(usize, Id)> {
    let l = ne.l;
    match l.kinds[j] {
        JointKind::Revolute => {
            let (s, c) = (ne.g.var(l.s(j)), ne.g.var(l.c(j)));
            let minus_s = ne.g.neg(s);
            vec![(l.s(j), c), (l.c(j), minus_s)]
        }
        JointKind::Prismatic => vec![(l.q(j), ONE)],
    }
}

/// ∂τ/∂q and ∂τ/∂q̇ (N² outputs each, row-major: entry (i, j) is ∂τ_i/∂x_j), then τ
/// (N outputs), all without friction, by differentiation of the Newton–Euler τ's
/// graph, forward (along each q_j and q̇_j) or reverse (the gradient of each τ_i,
/// with ∂τ_i/∂q_j = c_j ∂τ_i/∂s_j − s_j ∂τ_i/∂c_j for a revolute joint), whichever
/// program is smaller: the derivatives share the forward pass's nodes with τ and
/// with each other. `None` as for [`program`].
pub fn derivatives_program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
) -> Option<Program> {
    let l = &setup.layout;
    let all = Terms {
        velocity: true,
        acceleration: true,
        gravity: true,
    };
    // Forward differentiation takes 2N sweeps (one per q_j and q̇_j), each over the
    // part of the forward pass the joint moves and the whole backward pass; reverse
    // differentiation takes N (one per τ_i, giving its row of both matrices), each
    // over the backward pass from link i outwards and the whole forward pass. Which
    // is smaller depends on the arm (reverse: Stanford 4 %, the Panda 13 % and its URDF
    // model 11 % fewer operations; forward: the UR5 9 %, CurvedWrist 6 %, the Z1 12 %):
    // both are built, the smaller kept. Mixing them (q by one, q̇ by the other)
    // shares less and was larger on every robot.
    let build = |ne: &mut Ne, reverse: bool| {
        let links = forward(ne, &setup.joints, &setup.gravity, setup.convention, all);
        let tau = taus(ne, &links, setup.convention);
        let n = tau.len();
        let mut outs = vec![ZERO; 2 * n * n];
        if reverse {
            for i in 0..n {
                let grad = ne.g.gradient(tau[i]);
                let adjoint = |v: usize| grad.get(&v).copied().unwrap_or(ZERO);
                for j in 0..n {
                    let mut d = ZERO;
                    for (v, rate) in q_direction(ne, j) {
                        let term = ne.g.mul(rate, adjoint(v));
                        d = ne.g.add(d, term);
                    }
                    outs[i * n + j] = d;
                    outs[n * n + i * n + j] = adjoint(l.qd(j));
                }
            }
        } else {
            for j in 0..n {
                let along_q = q_direction(ne, j);
                let along_qd = [(l.qd(j), ONE)];
                let (mut memo_q, mut memo_qd) = (HashMap::default(), HashMap::default());
                for i in 0..n {
                    outs[i * n + j] = ne.g.derivative_along(tau[i], &along_q, &mut memo_q);
                    outs[n * n + i * n + j] =
                        ne.g.derivative_along(tau[i], &along_qd, &mut memo_qd);
                }
            }
        }
        outs.extend(tau);
        outs
    };
    let forward_mode = smallest_form(setup, coefficients, a_start, true, |ne| build(ne, false));
    let reverse_mode = smallest_form(setup, coefficients, a_start, true, |ne| build(ne, true));
    let best = match (forward_mode, reverse_mode) {
        (Some(f), Some(r)) => {
            if r.size < f.size {
                r
            } else {
                f
            }
        }
        (f, r) => f.or(r)?,
    };
    // The outputs visited by direction (column by column, as forward differentiation
    // builds them) or by τ_i (row by row, as the reverse sweeps do), besides the
    // written order: which keeps fewer values alive depends on how they were built.
    let n = setup.layout.n;
    let (dq, dqd) = (
        |i: usize, j: usize| i * n + j,
        |i: usize, j: usize| n * n + i * n + j,
    );
    let taus = 2 * n * n..2 * n * n + n;
    let by_column: Vec<usize> = (0..n)
        .flat_map(|j| {
            (0..n)
                .map(move |i| dq(i, j))
                .chain((0..n).map(move |i| dqd(i, j)))
        })
        .chain(taus.clone())
        .collect();
    let by_row: Vec<usize> = (0..n)
        .flat_map(|i| {
            (0..n)
                .map(move |j| dq(i, j))
                .chain((0..n).map(move |j| dqd(i, j)))
        })
        .chain(taus.clone())
        .collect();
    let tau_first: Vec<usize> = taus.chain(0..2 * n * n).collect();
    let visits = [by_column, by_row, tau_first];
    Some(lower(&best.g, &best.outs, Some(n), &visits).fold_negations())
}

/// ∂g/∂q (N² outputs, row-major), the Hessian of the potential energy: the upper
/// triangle by forward differentiation of the gravity-only Newton–Euler τ along each
/// q_j, mirrored. `None` as for [`program`].
pub fn gravity_derivative_program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
) -> Option<Program> {
    let gravity = Terms {
        velocity: false,
        acceleration: false,
        gravity: true,
    };
    smallest(setup, coefficients, a_start, true, |ne| {
        let links = forward(ne, &setup.joints, &setup.gravity, setup.convention, gravity);
        let g = taus(ne, &links, setup.convention);
        let n = g.len();
        let mut outs = vec![ZERO; n * n];
        for j in 0..n {
            let along_q = q_direction(ne, j);
            let mut memo = HashMap::default();
            for i in 0..=j {
                let d = ne.g.derivative_along(g[i], &along_q, &mut memo);
                outs[i * n + j] = d;
                outs[j * n + i] = d;
            }
        }
        outs
    })
}

/// The regressor Y (τ = Y a without friction) as one program with N·`columns`
/// outputs, row-major; column k is the Newton–Euler τ under L with a = e_k, all
/// columns sharing the forward pass. `None` as for [`program`].
pub fn regressor_program(setup: &Setup, coefficients: &[Poly], columns: usize) -> Option<Program> {
    let all = Terms {
        velocity: true,
        acceleration: true,
        gravity: true,
    };
    smallest(setup, coefficients, 0, false, |ne| {
        let links = forward(ne, &setup.joints, &setup.gravity, setup.convention, all);
        let n = links.len();
        let mut outs = vec![ZERO; n * columns];
        for k in 0..coefficients.len().min(columns) {
            ne.column = Some(k);
            ne.lcache.clear();
            let t = taus(ne, &links, setup.convention);
            for (i, id) in t.into_iter().enumerate() {
                outs[i * columns + k] = id;
            }
        }
        outs
    })
}

/// The forward pass of the recursive Newton–Euler algorithm, from the base outwards:
/// per link its rotation ⁱ⁻¹R_i and offset, the angular velocity ω_i and acceleration
/// ω̇_i and the linear acceleration v̇_i of its frame, and from them its force F_i and
/// moment N_i + c_i × F_i (with the rotor's G² J_m q̈_i); only the velocity,
/// acceleration and gravity terms `terms` selects.
fn forward(
    ne: &mut Ne,
    joints: &[JointPolys],
    gravity: &[Poly; 3],
    convention: Convention,
    terms: Terms,
) -> Vec<Link> {
    let zero: GV = [G::new(), G::new(), G::new()];
    let mut motion = FrameMotion {
        omega: zero.clone(),
        omega_dot: zero,
        acc: base_acceleration(ne, gravity, terms.gravity),
    };
    let mut links = Vec::with_capacity(joints.len());
    for (i, j) in joints.iter().enumerate() {
        let dh = dh_parameters(ne, j);
        let rates = joint_rates(ne, i, terms);
        let (r, offset) = match convention {
            Convention::Standard => standard_transform(ne, &dh),
            Convention::Modified | Convention::General => modified_transform(ne, &dh),
        };
        let revolute = j.kind == JointKind::Revolute;
        motion = match convention {
            Convention::Standard => standard_motion(ne, &motion, &r, &offset, &rates, revolute),
            Convention::Modified | Convention::General => {
                modified_motion(ne, &motion, &r, &offset, &rates, revolute)
            }
        };
        let (force, moment) = link_wrench(ne, j, &motion);
        let rotor = rotor_torque(ne, j, &rates.qdd);
        links.push(Link {
            kind: j.kind,
            r,
            offset,
            force,
            moment,
            rotor,
        });
    }
    links
}

/// The motion of a link frame in its own coordinates: ω, ω̇ and v̇ of its origin.
struct FrameMotion {
    /// ω_i.
    omega: GV,
    /// ω̇_i.
    omega_dot: GV,
    /// v̇_i (with −g₀ where gravity is selected).
    acc: GV,
}

/// v̇_0 = −g₀ where gravity is selected (gravity as an upward acceleration of the
/// base), else zero.
fn base_acceleration(ne: &mut Ne, gravity: &[Poly; 3], selected: bool) -> GV {
    if selected {
        // v̇_0 = −g₀.
        let l = ne.l;
        let g: Vec<G> = gravity.iter().map(|p| ne.lift(&(&l.zero() - p))).collect();
        [g[0].clone(), g[1].clone(), g[2].clone()]
    } else {
        [G::new(), G::new(), G::new()]
    }
}

/// A joint's DH parameters as graded values.
struct DhTerms {
    /// cos θ_i (in s_i, c_i for a revolute joint).
    cos_theta: G,
    /// sin θ_i.
    sin_theta: G,
    /// cos α_i.
    cos_alpha: G,
    /// sin α_i.
    sin_alpha: G,
    /// a_i.
    a: G,
    /// d_i (with q_i for a prismatic joint).
    d: G,
    /// A general joint's placement (P_R, P_p).
    placement: Option<([[G; 3]; 3], GV)>,
}

/// Joint `j`'s θ, α, a and d as graded values.
fn dh_parameters(ne: &mut Ne, j: &JointPolys) -> DhTerms {
    DhTerms {
        cos_theta: ne.lift(&j.cos_theta),
        sin_theta: ne.lift(&j.sin_theta),
        cos_alpha: ne.lift(&j.cos_alpha),
        sin_alpha: ne.lift(&j.sin_alpha),
        a: ne.lift(&j.a),
        d: ne.lift(&j.d),
        placement: j.placement.as_ref().map(|p| {
            let rot = std::array::from_fn(|i| std::array::from_fn(|k| ne.lift(&p.rot[i][k])));
            let trans = std::array::from_fn(|k| ne.lift(&p.trans[k]));
            (rot, trans)
        }),
    }
}

/// q̇_i and q̈_i of one joint, each zero unless its terms are selected.
struct JointRates {
    /// q̇_i.
    qd: G,
    /// q̈_i.
    qdd: G,
}

/// Joint `i`'s q̇ and q̈ where `terms` selects velocity and acceleration terms.
fn joint_rates(ne: &mut Ne, i: usize, terms: Terms) -> JointRates {
    let l = ne.l;
    let qd = if terms.velocity {
        let v = ne.g.var(l.qd(i));
        ne.scalar(v)
    } else {
        G::new()
    };
    let qdd = if terms.acceleration {
        let v = ne.g.var(l.qdd(i));
        ne.scalar(v)
    } else {
        G::new()
    };
    JointRates { qd, qdd }
}

/// −x.
fn negated(ne: &mut Ne, x: &G) -> G {
    ne.gsub(&G::new(), x)
}

/// Standard DH: ⁱ⁻¹R_i = Rot_z(θ) Rot_x(α) and r_i = (a_i, d_i sin α_i, d_i cos α_i),
/// the origin of frame i from that of i − 1, in frame i.
fn standard_transform(ne: &mut Ne, dh: &DhTerms) -> ([[G; 3]; 3], GV) {
    let DhTerms {
        cos_theta: ct,
        sin_theta: st,
        cos_alpha: ca,
        sin_alpha: sa,
        a,
        d,
        ..
    } = dh;
    let stca = ne.gmul(st, ca);
    let stsa = ne.gmul(st, sa);
    let ctca = ne.gmul(ct, ca);
    let ctsa = ne.gmul(ct, sa);
    let r = [
        [ct.clone(), negated(ne, &stca), stsa],
        [st.clone(), ctca, negated(ne, &ctsa)],
        [G::new(), sa.clone(), ca.clone()],
    ];
    let dsa = ne.gmul(d, sa);
    let dca = ne.gmul(d, ca);
    (r, [a.clone(), dsa, dca])
}

/// Modified DH: ⁱ⁻¹R_i = Rot_x(α) Rot_z(θ) and ⁱ⁻¹p_i = (a_i, −d_i sin α_i,
/// d_i cos α_i) in frame i − 1; a general joint: P_R Rot_z(θ) and P_p + d_i P_R z.
fn modified_transform(ne: &mut Ne, dh: &DhTerms) -> ([[G; 3]; 3], GV) {
    let DhTerms {
        cos_theta: ct,
        sin_theta: st,
        cos_alpha: ca,
        sin_alpha: sa,
        a,
        d,
        placement,
    } = dh;
    if let Some((rot, trans)) = placement {
        return placed_transform(ne, ct, st, d, rot, trans);
    }
    let stca = ne.gmul(st, ca);
    let ctca = ne.gmul(ct, ca);
    let stsa = ne.gmul(st, sa);
    let ctsa = ne.gmul(ct, sa);
    let r = [
        [ct.clone(), negated(ne, st), G::new()],
        [stca, ctca, negated(ne, sa)],
        [stsa, ctsa, ca.clone()],
    ];
    let dsa = ne.gmul(d, sa);
    let dca = ne.gmul(d, ca);
    (r, [a.clone(), negated(ne, &dsa), dca])
}

/// A general joint: ⁱ⁻¹R_i = P_R Rot_z(θ), whose columns are (cθ P₀ + sθ P₁,
/// cθ P₁ − sθ P₀, P₂), and ⁱ⁻¹p_i = P_p + d_i P₂.
fn placed_transform(
    ne: &mut Ne,
    ct: &G,
    st: &G,
    d: &G,
    rot: &[[G; 3]; 3],
    trans: &GV,
) -> ([[G; 3]; 3], GV) {
    let mut r: [[G; 3]; 3] = Default::default();
    let mut offset: GV = Default::default();
    for i in 0..3 {
        let a = ne.gmul(ct, &rot[i][0]);
        let b = ne.gmul(st, &rot[i][1]);
        r[i][0] = ne.gadd(&a, &b);
        let a = ne.gmul(ct, &rot[i][1]);
        let b = ne.gmul(st, &rot[i][0]);
        r[i][1] = ne.gsub(&a, &b);
        r[i][2] = rot[i][2].clone();
        let t = ne.gmul(d, &rot[i][2]);
        offset[i] = ne.gadd(&trans[i], &t);
    }
    (r, offset)
}

/// The unit joint axis z = (0, 0, 1).
fn unit_z(ne: &Ne) -> GV {
    [G::new(), G::new(), ne.scalar(ONE)]
}

/// Standard DH, the motion of frame i from that of frame i − 1 (joint axis z_{i−1}):
/// ω_i = Rᵀ(ω + q̇ z), ω̇_i = Rᵀ(ω̇ + q̈ z + q̇ ω × z) for a revolute joint, and
/// v̇_i = Rᵀ(v̇ [+ q̈ z]) + ω̇_i × r_i + ω_i × (ω_i × r_i) [+ 2 q̇ ω_i × Rᵀz].
fn standard_motion(
    ne: &mut Ne,
    parent: &FrameMotion,
    r: &[[G; 3]; 3],
    offset: &GV,
    rates: &JointRates,
    revolute: bool,
) -> FrameMotion {
    let FrameMotion {
        omega,
        omega_dot,
        acc,
    } = parent;
    let JointRates { qd, qdd } = rates;
    let z = unit_z(ne);
    // ω_i = Rᵀ(ω + q̇ z), ω̇_i = Rᵀ(ω̇ + q̈ z + q̇ ω × z) (revolute).
    let (w_in, wd_in) = if revolute {
        let qz = ne.scale(qd, &z);
        let w_in = ne.vadd(omega, &qz);
        let qddz = ne.scale(qdd, &z);
        let wxz = ne.cross(omega, &z);
        let qwxz = ne.scale(qd, &wxz);
        let t = ne.vadd(omega_dot, &qddz);
        (w_in, ne.vadd(&t, &qwxz))
    } else {
        (omega.clone(), omega_dot.clone())
    };
    let w = ne.rot_t(r, &w_in);
    let wd = ne.rot_t(r, &wd_in);
    let acc_in = if revolute {
        acc.clone()
    } else {
        let qddz = ne.scale(qdd, &z);
        ne.vadd(acc, &qddz)
    };
    let mut vd = ne.rot_t(r, &acc_in);
    let a1 = ne.cross(&wd, offset);
    let wr = ne.cross(&w, offset);
    let a2 = ne.cross(&w, &wr);
    vd = ne.vadd(&vd, &a1);
    vd = ne.vadd(&vd, &a2);
    if !revolute {
        // 2 q̇ ω_i × Rᵀz.
        let rz: GV = [r[2][0].clone(), r[2][1].clone(), r[2][2].clone()];
        let wxz = ne.cross(&w, &rz);
        let two = ne.g.konst(Some(Ratio::int(2)));
        let two = ne.scalar(two);
        let tq = ne.gmul(&two, qd);
        let c = ne.scale(&tq, &wxz);
        vd = ne.vadd(&vd, &c);
    }
    FrameMotion {
        omega: w,
        omega_dot: wd,
        acc: vd,
    }
}

/// Modified DH, the motion of frame i from that of frame i − 1 (joint axis z_i):
/// ω_i = Rᵀω [+ q̇ z], ω̇_i = Rᵀω̇ [+ Rᵀω × q̇ z + q̈ z] for a revolute joint, and
/// v̇_i = Rᵀ(v̇ + ω̇ × p + ω × (ω × p)) [+ 2 ω_i × q̇ z + q̈ z] for a prismatic one.
fn modified_motion(
    ne: &mut Ne,
    parent: &FrameMotion,
    r: &[[G; 3]; 3],
    offset: &GV,
    rates: &JointRates,
    revolute: bool,
) -> FrameMotion {
    let FrameMotion {
        omega,
        omega_dot,
        acc,
    } = parent;
    let JointRates { qd, qdd } = rates;
    let z = unit_z(ne);
    // v̇_i = Rᵀ(v̇ + ω̇ × p + ω × (ω × p)) [+ 2 ω_i × q̇ z + q̈ z].
    let a1 = ne.cross(omega_dot, offset);
    let wp = ne.cross(omega, offset);
    let a2 = ne.cross(omega, &wp);
    let t = ne.vadd(acc, &a1);
    let t = ne.vadd(&t, &a2);
    let mut vd = ne.rot_t(r, &t);
    let mut w = ne.rot_t(r, omega);
    let mut wd = ne.rot_t(r, omega_dot);
    if revolute {
        let qz = ne.scale(qd, &z);
        let wxqz = ne.cross(&w, &qz);
        let qddz = ne.scale(qdd, &z);
        wd = ne.vadd(&wd, &wxqz);
        wd = ne.vadd(&wd, &qddz);
        w = ne.vadd(&w, &qz);
    } else {
        let qz = ne.scale(qd, &z);
        let wxqz = ne.cross(&w, &qz);
        let two = ne.g.konst(Some(Ratio::int(2)));
        let two = ne.scalar(two);
        let c = ne.scale(&two, &wxqz);
        let qddz = ne.scale(qdd, &z);
        vd = ne.vadd(&vd, &c);
        vd = ne.vadd(&vd, &qddz);
    }
    FrameMotion {
        omega: w,
        omega_dot: wd,
        acc: vd,
    }
}

/// The link's force F = m v̇_c, v̇_c = v̇ + ω̇ × c + ω × (ω × c), and its moment about
/// the frame's origin, N + c × F with Euler's N = I_c ω̇ + ω × I_c ω.
fn link_wrench(ne: &mut Ne, j: &JointPolys, motion: &FrameMotion) -> (GV, GV) {
    let FrameMotion {
        omega: w,
        omega_dot: wd,
        acc: vd,
    } = motion;
    // The link: F = m v̇_c, N + c × F about the frame's origin.
    let com: GV = [ne.lift(&j.com[0]), ne.lift(&j.com[1]), ne.lift(&j.com[2])];
    let inertia: [G; 6] = std::array::from_fn(|k| ne.lift(&j.inertia[k]));
    let mass = ne.lift(&j.mass);
    let t1 = ne.cross(wd, &com);
    let wc = ne.cross(w, &com);
    let t2 = ne.cross(w, &wc);
    let vc = ne.vadd(vd, &t1);
    let vc = ne.vadd(&vc, &t2);
    let force = ne.scale(&mass, &vc);
    let iwd = ne.inertia_mul(&inertia, wd);
    let iw = ne.inertia_mul(&inertia, w);
    let wiw = ne.cross(w, &iw);
    let cf = ne.cross(&com, &force);
    let moment = ne.vadd(&iwd, &wiw);
    let moment = ne.vadd(&moment, &cf);
    (force, moment)
}

/// The rotor's torque G² J_m q̈_i, where modelled.
fn rotor_torque(ne: &mut Ne, j: &JointPolys, qdd: &G) -> G {
    match &j.rotor {
        Some(p) => {
            let jr = ne.lift(p);
            ne.gmul(&jr, qdd)
        }
        None => G::new(),
    }
}

/// How much smaller than its row's largest entry a pivot may be where the pivots of
/// lowest degree alone would let L amplify rounding errors (threshold pivoting).
const PIVOT_THRESHOLD: f64 = 0.1;

/// The most L may amplify the rounding errors of the a_k (max over the pivots of
/// Σ_k |combination_k|·‖a_k‖∞) before the pivots are chosen by size as well.
const MAX_GROWTH: f64 = 100.0;

/// Pivot monomials and L on them: Gauss–Jordan on the rows a_k = Σ_ν A_kν ν, choosing
/// per row the monomial of lowest degree (then lowest parameter index); where that lets L
/// grow past [`MAX_GROWTH`] (rows with entries of very different sizes, as constant angles
/// near right angles make), among the entries at least [`PIVOT_THRESHOLD`] of the row's
/// largest only.
fn choose_pivots(
    l: &Layout,
    coefficients: &[Poly],
    order: u8,
) -> Option<BTreeMap<Mono, Vec<(usize, Ratio)>>> {
    let by_degree = eliminate(l, coefficients, order, 0.0)?;
    if growth(coefficients, &by_degree) <= MAX_GROWTH {
        return rounded(by_degree);
    }
    rounded(eliminate(l, coefficients, order, PIVOT_THRESHOLD)?)
}

/// Each pivot: (column, combination of a_k), in exact rationals.
type Pivots = Vec<(Mono, BTreeMap<usize, Rational>)>;

/// How much L may amplify the rounding errors of the a_k: max over the pivots of
/// Σ_k |combination_k|·‖a_k‖∞.
fn growth(coefficients: &[Poly], pivots: &Pivots) -> f64 {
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
        .map(|(_, rhs)| {
            rhs.iter()
                .map(|(k, v)| magnitude(v) * size[*k])
                .sum::<f64>()
        })
        .fold(0.0, f64::max)
}

/// The pivots' combinations rounded to `i128` ratios.
fn rounded(pivots: Pivots) -> Option<BTreeMap<Mono, Vec<(usize, Ratio)>>> {
    pivots
        .into_iter()
        .map(|(col, rhs)| {
            let combo = rhs
                .into_iter()
                .map(|(k, v)| Some((k, ratio_of(&v)?)))
                .collect::<Option<Vec<_>>>()?;
            Some((col, combo))
        })
        .collect()
}

/// Gauss–Jordan on the rows a_k = Σ_ν A_kν ν: per row, among the entries at least
/// `threshold` of its largest, the monomial first in pivot order `order`.
fn eliminate(l: &Layout, coefficients: &[Poly], order: u8, threshold: f64) -> Option<Pivots> {
    let tail = l.tail;
    // Orders: lowest degree first, ties broken by the last (or first) parameter the
    // monomial uses, lowest or highest; parameters of links near the base come first.
    let key = |m: &Mono| {
        let deg: u32 = m.iter().map(|e| *e as u32).sum();
        let last = m.iter().rposition(|e| *e > 0).unwrap_or(0) as i64;
        let first = m.iter().position(|e| *e > 0).unwrap_or(0) as i64;
        let tie = match order {
            0 => last,
            1 => -last,
            2 => first,
            _ => -first,
        };
        (deg, tie, m.clone())
    };
    // Each pivot: (column, row over monomials, combination of a_k), in exact rationals
    // (the sines and cosines of constant angles make long ones); rounded at the end.
    type Row = BTreeMap<Mono, Rational>;
    type Rhs = BTreeMap<usize, Rational>;
    let mut done: Vec<(Mono, Row, Rhs)> = Vec::new();
    fn sub_scaled<K: Ord + Clone>(
        x: &mut BTreeMap<K, Rational>,
        y: &BTreeMap<K, Rational>,
        c: &Rational,
    ) {
        for (m, v) in y {
            let e = x.get(m).cloned().unwrap_or_else(|| Q.zero());
            let n = Q.sub(&e, &Q.mul(v, c));
            if Q.is_zero(&n) {
                x.remove(m);
            } else {
                x.insert(m.clone(), n);
            }
        }
    }
    for (k, a) in coefficients.iter().enumerate() {
        let mut row = Row::new();
        for t in a {
            row.insert(t.exponents[tail..].to_vec(), t.coefficient.clone());
        }
        let mut rhs = Rhs::new();
        rhs.insert(k, Q.one());
        for (col, prow, prhs) in &done {
            if let Some(c) = row.get(col).cloned() {
                sub_scaled(&mut row, prow, &c);
                sub_scaled(&mut rhs, prhs, &c);
            }
        }
        // Threshold pivoting: the lowest key among the entries within a factor
        // PIVOT_THRESHOLD of the row's largest, so that A_P⁻¹ stays of the size of A.
        let largest = row.values().map(magnitude).fold(0.0, f64::max);
        let col = row
            .iter()
            .filter(|(_, v)| threshold == 0.0 || magnitude(v) >= threshold * largest)
            .map(|(m, _)| m)
            .min_by_key(|m| key(m))?
            .clone();
        let inv = Q.inv(&row[&col]);
        for v in row.values_mut() {
            *v = Q.mul(&*v, &inv);
        }
        for v in rhs.values_mut() {
            *v = Q.mul(&*v, &inv);
        }
        for (_, prow, prhs) in done.iter_mut() {
            if let Some(e) = prow.get(&col).cloned() {
                sub_scaled(prow, &row, &e);
                sub_scaled(prhs, &rhs, &e);
            }
        }
        done.push((col, row, rhs));
    }
    Some(done.into_iter().map(|(col, _, rhs)| (col, rhs)).collect())
}

/// A program's graph in one of its forms (as built, [`factored`] or [`reassociate`]d),
/// with the size of its program, negations folded.
struct Form {
    g: Graph,
    outs: Vec<Id>,
    size: usize,
}

/// The smaller of the program as built and its [`factored`] form, negations folded
/// ([`Program::fold_negations`]); with `trig` (the number of leading variables that
/// are sines and cosines), its sums [`reassociate`]d where that costs no operation.
/// Sizes do not depend on the emission order: [`smallest`] chooses that for the
/// winning form only.
fn best_form(g: Graph, outs: Vec<Id>, trig: Option<usize>) -> Form {
    let size = |g: &Graph, outs: &[Id]| lower(g, outs, None, &[]).fold_negations().size();
    let plain = size(&g, &outs);
    let (fg, fouts) = factored(&g, &outs);
    let f = size(&fg, &fouts);
    let mut best = if f < plain {
        Form {
            g: fg,
            outs: fouts,
            size: f,
        }
    } else {
        Form {
            g,
            outs,
            size: plain,
        }
    };
    if let Some(trig) = trig {
        let (rg, routs) = reassociate(&best.g, &best.outs, trig);
        let r = size(&rg, &routs);
        if r <= best.size {
            best = Form {
                g: rg,
                outs: routs,
                size: r,
            };
        }
    }
    best
}

/// Distributive factoring of sums: every maximal sum (Add, Sub, Neg nodes used once,
/// opened into signed terms) whose terms include products used nowhere else is
/// regrouped, greedily by the factor most terms share: x·p ± x·q ± … → x·(p ± q ± …),
/// one multiplication instead of several (effective parameters meeting the same
/// kinematic product, or one parameter meeting several).
fn factored(g: &Graph, outs: &[Id]) -> (Graph, Vec<Id>) {
    let uses = g.uses(outs);
    let mut f = Factor {
        g,
        uses,
        ng: Graph::new(g.canonical),
        memo: HashMap::default(),
    };
    let nouts = outs.iter().map(|o| f.rebuild(*o)).collect();
    (f.ng, nouts)
}

struct Factor<'a> {
    g: &'a Graph,
    uses: Vec<u32>,
    ng: Graph,
    memo: HashMap<Id, Id>,
}

impl Factor<'_> {
    fn rebuild(&mut self, id: Id) -> Id {
        if let Some(x) = self.memo.get(&id) {
            return *x;
        }
        let out = match self.g.nodes[id.0 as usize].clone() {
            Node::Const(r) => self.ng.konst(Some(r)),
            Node::Var(v) => self.ng.var(v),
            Node::Mul(a, b) => {
                let (a, b) = (self.rebuild(a), self.rebuild(b));
                self.ng.mul(a, b)
            }
            Node::Add(..) | Node::Sub(..) | Node::Neg(_) => {
                let leaves = self.g.sum_leaves(&self.uses, id);
                // Products used only here are candidates for factoring.
                let mut cands: Vec<(Id, Id, bool)> = Vec::new();
                let mut rest: Vec<(Id, bool)> = Vec::new();
                for (leaf, plus) in leaves {
                    match self.g.nodes[leaf.0 as usize] {
                        Node::Mul(x, y) if self.uses[leaf.0 as usize] == 1 => {
                            cands.push((x, y, plus))
                        }
                        _ => rest.push((leaf, plus)),
                    }
                }
                let mut built: Vec<(Id, bool)> = Vec::new();
                loop {
                    let mut count: BTreeMap<Id, usize> = BTreeMap::new();
                    for (x, y, _) in &cands {
                        *count.entry(*x).or_default() += 1;
                        if y != x {
                            *count.entry(*y).or_default() += 1;
                        }
                    }
                    let best = count
                        .iter()
                        .filter(|(_, c)| **c >= 2)
                        .max_by_key(|(id, c)| (**c, std::cmp::Reverse(**id)));
                    let Some((&fac, _)) = best else { break };
                    let mut inner: Vec<(Id, bool)> = Vec::new();
                    cands.retain(|(x, y, plus)| {
                        if *x == fac {
                            inner.push((*y, *plus));
                            false
                        } else if *y == fac {
                            inner.push((*x, *plus));
                            false
                        } else {
                            true
                        }
                    });
                    let inner: Vec<(Id, bool)> = inner
                        .into_iter()
                        .map(|(o, p)| (self.rebuild(o), p))
                        .collect();
                    let sum = self.signed_sum(&inner);
                    let fac = self.rebuild(fac);
                    built.push((self.ng.mul(fac, sum), true));
                }
                for (x, y, plus) in cands {
                    let (x, y) = (self.rebuild(x), self.rebuild(y));
                    built.push((self.ng.mul(x, y), plus));
                }
                for (leaf, plus) in rest {
                    built.push((self.rebuild(leaf), plus));
                }
                self.signed_sum(&built)
            }
        };
        self.memo.insert(id, out);
        out
    }

    /// Σ ±t, starting from a positive term where there is one.
    fn signed_sum(&mut self, terms: &[(Id, bool)]) -> Id {
        let mut order: Vec<&(Id, bool)> = terms.iter().filter(|t| t.1).collect();
        order.extend(terms.iter().filter(|t| !t.1));
        let mut acc = ZERO;
        for (t, plus) in order {
            acc = if *plus {
                self.ng.add(acc, *t)
            } else {
                self.ng.sub(acc, *t)
            };
        }
        acc
    }
}

/// The reachable part of the graph as a program, one temporary per node, the outputs
/// assigned at the end: depth first from the outputs, or, given the number of joints,
/// whichever of that and the same by stages ([`staged`]) [`spill_cost`] rates lower;
/// each also with the outputs visited in the orders `visits` (permutations of the
/// output indices) instead of their own.
fn lower(g: &Graph, outs: &[Id], joints: Option<usize>, visits: &[Vec<usize>]) -> Program {
    // Why two orders, and what each gave: `schedule`'s module doc.
    let plain = emission_order(g, outs, &vec![0; g.nodes.len()]);
    let order = match joints {
        Some(joints) => {
            let stages = staged(g, joints);
            let by_stage = emission_order(g, outs, &stages);
            let mut best = [plain, by_stage]
                .into_iter()
                .map(|o| (spill_cost(g, &o, outs), o))
                .min_by_key(|(cost, _)| *cost)
                .expect("two orders");
            for visit in visits {
                let visited: Vec<Id> = visit.iter().map(|&k| outs[k]).collect();
                for stage in [&vec![0; g.nodes.len()], &stages] {
                    let o = emission_order(g, &visited, stage);
                    let cost = spill_cost(g, &o, outs);
                    if cost < best.0 {
                        best = (cost, o);
                    }
                }
            }
            best.1
        }
        None => plain,
    };
    let mut slot_of: Vec<Option<Slot>> = vec![None; g.nodes.len()];
    let mut instrs = Vec::new();
    let mut temps = 0;
    for i in order {
        let node = &g.nodes[i];
        let s = |id: &Id, slots: &[Option<Slot>]| {
            slots[id.0 as usize].clone().expect("operand before use")
        };
        let op = match node {
            Node::Const(r) => {
                slot_of[i] = Some(Slot::Const(r.to_f64()));
                continue;
            }
            Node::Var(v) => {
                slot_of[i] = Some(Slot::Var(*v));
                continue;
            }
            Node::Add(a, b) => Op::Add(vec![s(a, &slot_of), s(b, &slot_of)]),
            Node::Mul(a, b) => Op::Mul(vec![s(a, &slot_of), s(b, &slot_of)]),
            Node::Sub(a, b) => Op::Sub(s(a, &slot_of), s(b, &slot_of)),
            Node::Neg(a) => Op::Neg(s(a, &slot_of)),
        };
        let out = Slot::Temp(temps);
        temps += 1;
        instrs.push(Instr {
            out: out.clone(),
            op,
        });
        slot_of[i] = Some(out);
    }
    for (k, id) in outs.iter().enumerate() {
        let v = slot_of[id.0 as usize].clone().unwrap_or(Slot::Const(0.0));
        instrs.push(Instr {
            out: Slot::Out(k),
            op: Op::Assign(v),
        });
    }
    Program {
        instrs,
        temps,
        outputs: outs.len(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value of `id` with variable v = `vars[v]` (memoised: the graphs share nodes).
    fn eval(g: &Graph, id: Id, vars: &[f64], memo: &mut HashMap<Id, f64>) -> f64 {
        if let Some(x) = memo.get(&id) {
            return *x;
        }
        let x = match g.nodes[id.0 as usize] {
            Node::Const(r) => r.to_f64(),
            Node::Var(v) => vars[v],
            Node::Add(a, b) => eval(g, a, vars, memo) + eval(g, b, vars, memo),
            Node::Sub(a, b) => eval(g, a, vars, memo) - eval(g, b, vars, memo),
            Node::Mul(a, b) => eval(g, a, vars, memo) * eval(g, b, vars, memo),
            Node::Neg(a) => -eval(g, a, vars, memo),
        };
        memo.insert(id, x);
        x
    }

    /// The reverse sweep's gradient equals forward differentiation along each variable,
    /// on a graph with every kind of node, shared subexpressions, a square, a constant
    /// factor and a variable the root does not read (values small integers: exact).
    #[test]
    fn gradient_agrees_with_forward_differentiation() {
        for canonical in [false, true] {
            let mut g = Graph::new(canonical);
            let x: Vec<Id> = (0..5).map(|v| g.var(v)).collect();
            let three = g.konst(Ratio::new(3, 1));
            let p = g.mul(x[0], x[1]); // x0 x1
            let q = g.sub(x[2], p); // x2 − x0 x1
            let r = g.mul(q, q); // (x2 − x0 x1)²
            let s = g.neg(x[3]);
            let t = g.mul(s, p); // −x3 x0 x1
            let u = g.add(r, t);
            let w = g.mul(three, u);
            let y = g.sub(x[1], x[0]);
            let z = g.mul(w, y);
            let root = g.add(z, q);
            let grad = g.gradient(root);
            let vars = [2.0, -3.0, 5.0, 7.0, 11.0];
            for v in 0..5 {
                let d = g.derivative(root, v, &mut HashMap::default());
                let expect = eval(&g, d, &vars, &mut HashMap::default());
                let got = grad
                    .get(&v)
                    .map_or(0.0, |&a| eval(&g, a, &vars, &mut HashMap::default()));
                assert_eq!(got, expect, "∂/∂x{v}, canonical {canonical}");
            }
            assert!(!grad.contains_key(&4), "x4 is not read");
            // Not vacuous: every derivative that the root has is non-zero here.
            for v in 0..4 {
                let d = g.derivative(root, v, &mut HashMap::default());
                assert_ne!(eval(&g, d, &vars, &mut HashMap::default()), 0.0, "∂/∂x{v}");
            }
        }
    }
}
