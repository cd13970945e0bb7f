//! Derivatives of graph nodes, as nodes of the same graph: forward differentiation
//! along a direction in the variables, and reverse differentiation (the gradient).
//! Both reuse the nodes of the function they differentiate.

use super::graph::{Graph, Id, Node, ONE, ZERO};
use super::hash::HashMap;

impl Graph {
    /// ∂root/∂x_var by forward differentiation of the graph (memoised per variable).
    pub(super) fn derivative(&mut self, root: Id, var: usize, memo: &mut HashMap<Id, Id>) -> Id {
        self.derivative_along(root, &[(var, ONE)], memo)
    }

    /// The derivative of `root` along a direction in which variable v changes at the
    /// rate `seeds[v]` (a node; the variables not listed do not change), by forward
    /// differentiation of the graph, memoised per direction: for q_j of a revolute
    /// joint, ṡ_j = c_j and ċ_j = −s_j.
    pub(super) fn derivative_along(
        &mut self,
        root: Id,
        seeds: &[(usize, Id)],
        memo: &mut HashMap<Id, Id>,
    ) -> Id {
        if let Some(d) = memo.get(&root) {
            return *d;
        }
        let d = match self.nodes[root.index()].clone() {
            Node::Constant(_) => ZERO,
            Node::Variable(v) => seeds
                .iter()
                .find(|(s, _)| *s == v)
                .map_or(ZERO, |(_, rate)| *rate),
            Node::Sum(a, b) => {
                let da = self.derivative_along(a, seeds, memo);
                let db = self.derivative_along(b, seeds, memo);
                self.add(da, db)
            }
            Node::Difference(a, b) => {
                let da = self.derivative_along(a, seeds, memo);
                let db = self.derivative_along(b, seeds, memo);
                self.subtract(da, db)
            }
            Node::Product(a, b) => {
                let da = self.derivative_along(a, seeds, memo);
                let db = self.derivative_along(b, seeds, memo);
                let l = self.multiply(da, b);
                let r = self.multiply(a, db);
                self.add(l, r)
            }
            Node::Negation(a) => {
                let da = self.derivative_along(a, seeds, memo);
                self.negate(da)
            }
        };
        memo.insert(root, d);
        d
    }

    /// ∂root/∂x_v for every variable v in root's cone, by reverse differentiation
    /// (adjoints w̄, from the root down in decreasing id order, which is a reverse
    /// topological order: a node is interned after its operands): one sweep gives the
    /// whole gradient, where forward differentiation takes one sweep per variable.
    pub(super) fn gradient(&mut self, root: Id) -> HashMap<usize, Id> {
        let mut adjoint: HashMap<Id, Id> = HashMap::default();
        adjoint.insert(root, ONE);
        let mut pending: std::collections::BinaryHeap<Id> = [root].into();
        let mut gradient = HashMap::default();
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
            match self.nodes[id.index()].clone() {
                Node::Constant(_) => {}
                Node::Variable(v) => {
                    gradient.insert(v, w);
                }
                Node::Sum(a, b) => {
                    give(self, a, w);
                    give(self, b, w);
                }
                Node::Difference(a, b) => {
                    give(self, a, w);
                    let m = self.negate(w);
                    give(self, b, m);
                }
                Node::Negation(a) => {
                    let m = self.negate(w);
                    give(self, a, m);
                }
                Node::Product(a, b) => {
                    let wb = self.multiply(w, b);
                    give(self, a, wb);
                    let wa = self.multiply(w, a);
                    give(self, b, wa);
                }
            }
        }
        gradient
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::spec::Ratio;

    /// The value of `id` with variable v = `vars[v]` (memoised: the graphs share nodes).
    fn eval(g: &Graph, id: Id, vars: &[f64], memo: &mut HashMap<Id, f64>) -> f64 {
        if let Some(x) = memo.get(&id) {
            return *x;
        }
        let x = match g.nodes[id.index()] {
            Node::Constant(r) => r.to_f64(),
            Node::Variable(v) => vars[v],
            Node::Sum(a, b) => eval(g, a, vars, memo) + eval(g, b, vars, memo),
            Node::Difference(a, b) => eval(g, a, vars, memo) - eval(g, b, vars, memo),
            Node::Product(a, b) => eval(g, a, vars, memo) * eval(g, b, vars, memo),
            Node::Negation(a) => -eval(g, a, vars, memo),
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
            let x: Vec<Id> = (0..5).map(|v| g.variable(v)).collect();
            let three = g.constant(Ratio::new(3, 1));
            let p = g.multiply(x[0], x[1]); // x0 x1
            let q = g.subtract(x[2], p); // x2 − x0 x1
            let r = g.multiply(q, q); // (x2 − x0 x1)²
            let s = g.negate(x[3]);
            let t = g.multiply(s, p); // −x3 x0 x1
            let u = g.add(r, t);
            let w = g.multiply(three, u);
            let y = g.subtract(x[1], x[0]);
            let z = g.multiply(w, y);
            let root = g.add(z, q);
            let gradient = g.gradient(root);
            let vars = [2.0, -3.0, 5.0, 7.0, 11.0];
            for v in 0..5 {
                let d = g.derivative(root, v, &mut HashMap::default());
                let expect = eval(&g, d, &vars, &mut HashMap::default());
                let got = gradient
                    .get(&v)
                    .map_or(0.0, |&a| eval(&g, a, &vars, &mut HashMap::default()));
                assert_eq!(got, expect, "∂/∂x{v}, canonical {canonical}");
            }
            assert!(!gradient.contains_key(&4), "x4 is not read");
            // Not vacuous: every derivative that the root has is non-zero here.
            for v in 0..4 {
                let d = g.derivative(root, v, &mut HashMap::default());
                assert_ne!(eval(&g, d, &vars, &mut HashMap::default()), 0.0, "∂/∂x{v}");
            }
        }
    }
}
