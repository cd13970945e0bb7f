//! Reassociation of sums by when their terms are ready (tree-height reduction): the
//! same additions, in an order that shortens the longest chain of dependent
//! operations. With the sines and cosines of all joints taken at once, that chain
//! bounds much of the time of τ, M and C q̇ (consecutive calls overlap only as far
//! as the CPU's reorder window reaches).
//!
//! The recursion builds sums in the order its formulas are written, e.g.
//! `a₁ − (x + …) + a₁₀ − a₃₄` with the x part late: three dependent additions after x
//! where one suffices, `(a₁ + a₁₀ − a₃₄) − x`. Every maximal sum (sums used only
//! inside it opened into signed terms, [`Graph::sum_leaves`], as
//! [`factored`](super::factor::factored) does) is rebuilt by a Huffman-like rule:
//! repeatedly combine the two terms that are ready first, but a product with a term
//! that is not a product while there is one, so that it stays fusable; and the sum is
//! kept as written where that is not earlier. "Ready" is an estimate from a latency
//! model: an addition 2 cycles, a multiplication or a fused multiply–add 4, a sine or
//! cosine [`TRIG`] (the vectorised kernel of [`crate::trig`]), every other input 0. A
//! product used only in the sum is counted as fused into it (`emit` fuses such
//! products): it joins a partial sum at max(partial, factors) + 4. A build without
//! FMA (the SSE2 path) does not fuse the products, and the model does not describe it.
//!
//! The number of operations is unchanged (a sum of n terms still takes n − 1 binary
//! operations, and the variant search keeps the form as built should it ever be
//! smaller); the rounding of the sums changes, as any reordering does.

use super::graph::{Graph, Id, Node, ZERO};
use super::hash::HashMap;

/// Cycles of an addition or subtraction.
const ADD: u32 = 2;
/// Cycles of a multiplication, or of a multiply–add from its last operand.
const MUL: u32 = 4;
/// When a sine or cosine is ready, relative to the other inputs.
const TRIG: u32 = 40;

/// `outs` over `g` with every maximal sum reassociated; `trig` is the number of leading
/// variables that are sines and cosines (2N in the layout).
pub(super) fn reassociate(g: &Graph, outs: &[Id], trig: usize) -> (Graph, Vec<Id>) {
    let uses = g.uses(outs);
    let mut r = Rebuild {
        old: g,
        uses,
        // Differences in the orientation asked for: the old graph's shared ones are
        // rebuilt once, and a canonical orientation would leave signs where the new
        // order cannot absorb them.
        new: Graph::new(false),
        memo: HashMap::default(),
        ready: HashMap::default(),
        trig,
    };
    let new_outs = outs
        .iter()
        .map(|o| {
            let id = r.rebuild(*o);
            // An output cannot absorb a sign: −(b − a) there (differences are built
            // in one orientation) is a − b.
            match r.new.nodes[id.index()] {
                Node::Negation(x) => match r.new.nodes[x.index()] {
                    Node::Difference(p, q) => r.new.intern(Node::Difference(q, p)),
                    _ => id,
                },
                _ => id,
            }
        })
        .collect();
    (r.new, new_outs)
}

/// When the sum of two terms is ready, each given as (time, whether it is a product
/// fused into the sum, whose time is then its factors'): a fused product joins at
/// max(other, factors) + [`MUL`]; of two products one is computed first.
fn joined(a: (u32, bool), b: (u32, bool)) -> u32 {
    match (a.1, b.1) {
        (false, false) => a.0.max(b.0) + ADD,
        (true, true) => (a.0 + MUL).max(b.0).min((b.0 + MUL).max(a.0)) + MUL,
        _ => a.0.max(b.0) + MUL,
    }
}

/// A term of a sum being rebuilt.
struct Term {
    /// `true` for +.
    plus: bool,
    /// The term, or for a fused product its factors.
    node: Id,
    factors: Option<(Id, Id)>,
    /// When it is ready: for a fused product, when its factors are.
    at: u32,
}

impl Term {
    /// The time used to pick the next pair: a product on its own takes [`MUL`].
    fn key(&self) -> u32 {
        self.at + if self.factors.is_some() { MUL } else { 0 }
    }
}

/// The rebuilding of a graph with its sums reassociated.
struct Rebuild<'a> {
    old: &'a Graph,
    /// Readers per node of the old graph ([`Graph::uses`]).
    uses: Vec<u32>,
    new: Graph,
    /// The new node of each old one rebuilt.
    memo: HashMap<Id, Id>,
    /// Estimated ready times of the new graph's nodes.
    ready: HashMap<Id, u32>,
    /// The variables below this index are sines and cosines.
    trig: usize,
}

impl Rebuild<'_> {
    /// When node `id` of the new graph is ready under the model.
    fn ready(&mut self, id: Id) -> u32 {
        if let Some(t) = self.ready.get(&id) {
            return *t;
        }
        let t = match self.new.nodes[id.index()] {
            Node::Constant(_) => 0,
            Node::Variable(v) => {
                if v < self.trig {
                    TRIG
                } else {
                    0
                }
            }
            Node::Product(a, b) => self.ready(a).max(self.ready(b)) + MUL,
            Node::Sum(a, b) | Node::Difference(a, b) => self.ready(a).max(self.ready(b)) + ADD,
            // Absorbed by the sum or product around it, as a rule.
            Node::Negation(a) => self.ready(a),
        };
        self.ready.insert(id, t);
        t
    }

    fn rebuild(&mut self, id: Id) -> Id {
        if let Some(x) = self.memo.get(&id) {
            return *x;
        }
        let out = match self.old.nodes[id.index()].clone() {
            Node::Constant(r) => self.new.constant(Some(r)),
            Node::Variable(v) => self.new.variable(v),
            Node::Product(a, b) => {
                let (a, b) = (self.rebuild(a), self.rebuild(b));
                self.new.multiply(a, b)
            }
            Node::Sum(..) | Node::Difference(..) | Node::Negation(_) => {
                let leaves = self.old.sum_leaves(&self.uses, id);
                let mut terms = Vec::with_capacity(leaves.len());
                for (leaf, plus) in leaves {
                    let term = match self.old.nodes[leaf.index()] {
                        Node::Product(x, y) if self.uses[leaf.index()] == 1 => {
                            let (x, y) = (self.rebuild(x), self.rebuild(y));
                            let at = self.ready(x).max(self.ready(y));
                            Term {
                                plus,
                                node: ZERO,
                                factors: Some((x, y)),
                                at,
                            }
                        }
                        _ => {
                            let node = self.rebuild(leaf);
                            let at = self.ready(node);
                            Term {
                                plus,
                                node,
                                factors: None,
                                at,
                            }
                        }
                    };
                    terms.push(term);
                }
                let greedy = self.combine(terms);
                // The sum as written, where the reordering gains nothing.
                let written = self.as_written(id, true);
                if self.ready(greedy) < self.ready(written) {
                    greedy
                } else {
                    written
                }
            }
        };
        self.memo.insert(id, out);
        out
    }

    /// The sum at `id` rebuilt in its own order (its leaves through [`Self::rebuild`]),
    /// with the model's times.
    fn as_written(&mut self, id: Id, top: bool) -> Id {
        if !self.old.opens(&self.uses, id, top) {
            return self.rebuild(id);
        }
        let out = match self.old.nodes[id.index()] {
            Node::Sum(a, b) | Node::Difference(a, b) => {
                let minus = matches!(self.old.nodes[id.index()], Node::Difference(..));
                let (ta, ea) = self.written_term(a);
                let (tb, eb) = self.written_term(b);
                let at = joined(ta, tb);
                let node = if minus {
                    self.new.subtract(ea, eb)
                } else {
                    self.new.add(ea, eb)
                };
                self.ready.entry(node).or_insert(at);
                node
            }
            Node::Negation(a) => {
                let x = self.as_written(a, false);
                self.new.negate(x)
            }
            _ => self.rebuild(id),
        };
        out
    }

    /// An operand of a sum as written: ((time, fused product?), node).
    fn written_term(&mut self, id: Id) -> ((u32, bool), Id) {
        match self.old.nodes[id.index()] {
            Node::Product(x, y) if self.uses[id.index()] == 1 => {
                let (x, y) = (self.rebuild(x), self.rebuild(y));
                let at = self.ready(x).max(self.ready(y));
                ((at, true), self.new.multiply(x, y))
            }
            _ => {
                let node = self.as_written(id, false);
                ((self.ready(node), false), node)
            }
        }
    }

    /// The node of a term (a fused product as its product).
    fn node(&mut self, t: &Term) -> Id {
        match t.factors {
            Some((x, y)) => self.new.multiply(x, y),
            None => t.node,
        }
    }

    /// Σ ±terms, the two ready first combined first.
    fn combine(&mut self, mut terms: Vec<Term>) -> Id {
        if terms.is_empty() {
            return ZERO;
        }
        while terms.len() > 1 {
            // The two smallest keys (ties by position keep the written order), except
            // that a product joins a sum rather than another product while there is a
            // sum: product + product leaves one product unfused, an instruction more.
            terms.sort_by_key(Term::key);
            let partner = match terms[0].factors {
                Some(_) => terms[1..]
                    .iter()
                    .position(|t| t.factors.is_none())
                    .map_or(1, |k| k + 1),
                None => 1,
            };
            let b = terms.remove(partner);
            let a = terms.remove(0);
            let at = joined((a.at, a.factors.is_some()), (b.at, b.factors.is_some()));
            let (na, nb) = (self.node(&a), self.node(&b));
            let (plus, node) = match (a.plus, b.plus) {
                (true, true) => (true, self.new.add(na, nb)),
                (false, false) => (false, self.new.add(na, nb)),
                (true, false) => (true, self.new.subtract(na, nb)),
                (false, true) => (true, self.new.subtract(nb, na)),
            };
            // The model's time, not the node's recursive estimate: the node may be
            // shared, and its fused products are counted as fused.
            self.ready.entry(node).or_insert(at);
            terms.push(Term {
                plus,
                node,
                factors: None,
                at,
            });
        }
        let last = terms.pop().expect("one term left");
        let node = self.node(&last);
        if last.plus {
            node
        } else {
            self.new.negate(node)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The value of `id` with variable v = `vars[v]` (small integers: exact in f64).
    fn eval(g: &Graph, id: Id, vars: &[f64]) -> f64 {
        match g.nodes[id.index()] {
            Node::Constant(r) => r.to_f64(),
            Node::Variable(v) => vars[v],
            Node::Sum(a, b) => eval(g, a, vars) + eval(g, b, vars),
            Node::Difference(a, b) => eval(g, a, vars) - eval(g, b, vars),
            Node::Product(a, b) => eval(g, a, vars) * eval(g, b, vars),
            Node::Negation(a) => -eval(g, a, vars),
        }
    }

    /// The model's time of `id` (products fused into the sum that reads them not
    /// modelled: an upper bound) and its number of operations.
    fn depth(g: &Graph, id: Id, trig: usize) -> u32 {
        match g.nodes[id.index()] {
            Node::Constant(_) => 0,
            Node::Variable(v) => {
                if v < trig {
                    TRIG
                } else {
                    0
                }
            }
            Node::Product(a, b) => depth(g, a, trig).max(depth(g, b, trig)) + MUL,
            Node::Sum(a, b) | Node::Difference(a, b) => {
                depth(g, a, trig).max(depth(g, b, trig)) + ADD
            }
            Node::Negation(a) => depth(g, a, trig) + ADD,
        }
    }

    fn ops(g: &Graph, outs: &[Id]) -> usize {
        let mut seen = vec![false; g.nodes.len()];
        let mut stack = outs.to_vec();
        let mut n = 0;
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            match g.nodes[id.index()] {
                Node::Sum(a, b) | Node::Difference(a, b) | Node::Product(a, b) => {
                    n += 1;
                    stack.extend([a, b]);
                }
                Node::Negation(a) => {
                    n += 1;
                    stack.push(a);
                }
                _ => {}
            }
        }
        n
    }

    /// Variables 0 and 1 are a sine and a cosine, 2… coefficients.
    #[test]
    fn late_terms_join_last_and_values_and_counts_stay() {
        let mut g = Graph::new(false);
        let (s, c) = (g.variable(0), g.variable(1));
        let a: Vec<Id> = (2..8).map(|v| g.variable(v)).collect();
        // a₂ − s·c + a₃ + a₄ − a₅, written in that order: the late product s·c first.
        let sc = g.multiply(s, c);
        let t = g.subtract(a[0], sc);
        let t = g.add(t, a[1]);
        let t = g.add(t, a[2]);
        let out1 = g.subtract(t, a[3]);
        // (c·a₆ + a₇) · s + a₂, with a shared difference used twice.
        let ca = g.multiply(c, a[4]);
        let u = g.add(ca, a[5]);
        let us = g.multiply(u, s);
        let d = g.subtract(a[0], a[1]);
        let out2 = g.add(us, a[0]);
        let out3 = g.multiply(d, d);
        let outs = [out1, out2, out3];
        let (ng, nouts) = reassociate(&g, &outs, 2);
        assert_eq!(ops(&ng, &nouts), ops(&g, &outs));
        for k in 0..20 {
            let vars: Vec<f64> = (0..8)
                .map(|v| ((v * 7 + k * 3) % 11) as f64 - 5.0)
                .collect();
            for (o, n) in outs.iter().zip(&nouts) {
                assert_eq!(eval(&g, *o, &vars), eval(&ng, *n, &vars));
            }
        }
        // s·c at 44; as written three additions follow it, reassociated one.
        assert_eq!(depth(&g, out1, 2), TRIG + MUL + 4 * ADD);
        assert_eq!(depth(&ng, nouts[0], 2), TRIG + MUL + ADD);
        // Nothing to gain in the others: unchanged.
        assert_eq!(depth(&ng, nouts[1], 2), depth(&g, out2, 2));
        assert_eq!(depth(&ng, nouts[2], 2), depth(&g, out3, 2));
    }

    /// Products join a sum, not each other, while the sum has a term that is not a
    /// product: product + product leaves one of them unfused.
    #[test]
    fn products_stay_fusable() {
        let mut g = Graph::new(false);
        let (s, c) = (g.variable(0), g.variable(1));
        let a: Vec<Id> = (2..7).map(|v| g.variable(v)).collect();
        // s·a₂ + c·a₃ + s·a₄ + c·a₅ + a₆: four products ready at once, one plain term.
        let mut t = g.multiply(s, a[0]);
        for (k, f) in [(1, c), (2, s), (3, c)] {
            let p = g.multiply(f, a[k]);
            t = g.add(t, p);
        }
        let out = g.add(t, a[4]);
        let (ng, nouts) = reassociate(&g, &[out], 2);
        assert_eq!(ops(&ng, &nouts), ops(&g, &[out]));
        let is_mul = |id: &Id| matches!(ng.nodes[id.index()], Node::Product(..));
        // Over the result's nodes (the sum as written is built too, and left unused).
        let mut stack = nouts.clone();
        let mut sums = 0;
        while let Some(id) = stack.pop() {
            if let Node::Sum(x, y) | Node::Difference(x, y) = ng.nodes[id.index()] {
                assert!(
                    !(is_mul(&x) && is_mul(&y)),
                    "two products added: {x:?}, {y:?}"
                );
                sums += 1;
                stack.extend([x, y]);
            }
        }
        assert_eq!(sums, 4);
        let vars: Vec<f64> = (0..7).map(|v| v as f64 - 3.0).collect();
        assert_eq!(eval(&g, out, &vars), eval(&ng, nouts[0], &vars));
    }

    /// All-negative sums keep their sign, and a difference that is an output keeps
    /// its orientation in a canonical graph (no negation left at the output).
    #[test]
    fn signs_survive_and_outputs_take_no_negation() {
        let mut g = Graph::new(true);
        let s = g.variable(0);
        let a: Vec<Id> = (2..6).map(|v| g.variable(v)).collect();
        let n1 = g.negate(a[0]);
        let t = g.subtract(n1, s);
        let t = g.subtract(t, a[1]);
        let out1 = g.subtract(t, a[2]);
        let out2 = g.subtract(a[3], a[0]);
        let outs = [out1, out2];
        let (ng, nouts) = reassociate(&g, &outs, 2);
        assert!(ops(&ng, &nouts) <= ops(&g, &outs));
        assert!(!matches!(ng.nodes[nouts[1].index()], Node::Negation(_)));
        for k in 0..20 {
            let vars: Vec<f64> = (0..6).map(|v| ((v * 5 + k) % 9) as f64 - 4.0).collect();
            for (o, n) in outs.iter().zip(&nouts) {
                assert_eq!(eval(&g, *o, &vars), eval(&ng, *n, &vars));
            }
        }
    }
}
