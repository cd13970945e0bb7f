//! The state every program is built in: the expression graph, and the functional L
//! that takes graded values to the dynamic coefficients, L(μ) = (A_P⁻¹ a)_μ on the
//! pivot monomials μ and 0 elsewhere, and its shifts L_λ(X) = Σ_ν L(λν) X_ν.

use super::graded::{Graded, GradedVector, Monomial};
use super::graph::{Graph, Id, ZERO};
use super::hash::HashMap;
use super::pivots::Pivots;
use crate::symbolic::ring::Layout;

/// A program under construction: its graph and the functional L it applies.
pub(super) struct Engine<'a> {
    pub(super) graph: Graph,
    /// The stage-1 layout: the joints' variables, then the parameters (the tail).
    pub(super) layout: &'a Layout,
    /// Exponents per monomial: the number of parameter variables.
    pub(super) width: usize,
    /// L on the pivot monomials, as combinations of the a_k.
    pivots: Pivots,
    /// The index of a₁ among the stage-2 variables.
    a_start: usize,
    /// L(μ) by μ.
    functional_memo: HashMap<Monomial, Id>,
    /// A reused monomial for [`Engine::apply_shifted`].
    monomial_buffer: Monomial,
    /// Regressor column k: L with a = e_k (constants instead of a-combinations).
    regressor_column: Option<usize>,
}

impl<'a> Engine<'a> {
    /// An empty graph (with differences in one orientation if `canonical`) under the
    /// functional of `pivots`.
    pub(super) fn new(
        layout: &'a Layout,
        pivots: Pivots,
        a_start: usize,
        canonical: bool,
    ) -> Engine<'a> {
        Engine {
            graph: Graph::new(canonical),
            layout,
            width: layout.nvars() - layout.tail,
            pivots,
            a_start,
            functional_memo: HashMap::default(),
            monomial_buffer: Monomial::new(),
            regressor_column: None,
        }
    }

    /// From here on, L with a = e_k: the regressor's column k.
    pub(super) fn set_regressor_column(&mut self, k: usize) {
        self.regressor_column = Some(k);
        self.functional_memo.clear();
    }

    /// L(μ) as a node: the pivot's combination of a_k, or zero.
    fn functional(&mut self, mu: &[u16]) -> Id {
        if let Some(id) = self.functional_memo.get(mu) {
            return *id;
        }
        let id = match self.pivots.get(mu).cloned() {
            None => ZERO,
            Some(combination) if self.regressor_column.is_some() => {
                let k = self.regressor_column;
                match combination.iter().find(|(j, _)| Some(*j) == k) {
                    Some((_, r)) => self.graph.constant(Some(*r)),
                    None => ZERO,
                }
            }
            Some(combination) => {
                let mut sum = ZERO;
                for (k, r) in combination {
                    let a = self.graph.variable(self.a_start + k);
                    let c = self.graph.constant(Some(r));
                    let t = self.graph.multiply(c, a);
                    sum = self.graph.add(sum, t);
                }
                sum
            }
        };
        self.functional_memo.insert(mu.to_vec(), id);
        id
    }

    /// Whether λ divides some pivot monomial (otherwise L_λ vanishes).
    pub(super) fn divides_a_pivot(&self, lambda: &Monomial) -> bool {
        self.pivots
            .keys()
            .any(|p| p.iter().zip(lambda).all(|(a, b)| a >= b))
    }

    /// L_λ(x) = Σ_ν L(λν) x_ν.
    pub(super) fn apply_shifted(&mut self, lambda: &Monomial, x: &Graded) -> Id {
        let mut sum = ZERO;
        // λν in one reused buffer: this loop is the derivation's hottest.
        let mut mu = std::mem::take(&mut self.monomial_buffer);
        for (nu, x_nu) in x {
            mu.clear();
            mu.extend(lambda.iter().zip(nu).map(|(a, b)| a + b));
            let l = self.functional(&mu);
            if l != ZERO {
                let t = self.graph.multiply(l, *x_nu);
                sum = self.graph.add(sum, t);
            }
        }
        self.monomial_buffer = mu;
        sum
    }

    /// L_λ of each component.
    pub(super) fn apply_shifted_vector(&mut self, lambda: &Monomial, x: &GradedVector) -> [Id; 3] {
        [
            self.apply_shifted(lambda, &x[0]),
            self.apply_shifted(lambda, &x[1]),
            self.apply_shifted(lambda, &x[2]),
        ]
    }
}
