//! Distributive factoring of a graph's sums: x·p ± x·q ± … → x·(p ± q ± …), one
//! multiplication instead of several, where the products are used nowhere else
//! (effective parameters meeting the same kinematic product, or one parameter
//! meeting several).

use super::graph::{Graph, Id, Node, ZERO};
use super::hash::HashMap;
use std::collections::BTreeMap;

/// `outs` over a new graph in which every maximal sum (sums, differences and
/// negations used once, opened into signed terms) whose terms include products used
/// nowhere else is regrouped, greedily by the factor most of those products share.
pub(super) fn factored(g: &Graph, outs: &[Id]) -> (Graph, Vec<Id>) {
    let uses = g.uses(outs);
    let mut f = CommonFactors {
        old: g,
        uses,
        new: Graph::new(g.canonical),
        memo: HashMap::default(),
    };
    let new_outs = outs.iter().map(|o| f.rebuild(*o)).collect();
    (f.new, new_outs)
}

/// The rebuilding of a graph with its sums factored.
struct CommonFactors<'a> {
    old: &'a Graph,
    /// Readers per node of the old graph ([`Graph::uses`]).
    uses: Vec<u32>,
    new: Graph,
    /// The new node of each old one rebuilt.
    memo: HashMap<Id, Id>,
}

impl CommonFactors<'_> {
    /// The new node of old node `id`.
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
            Node::Sum(..) | Node::Difference(..) | Node::Negation(_) => self.factor_sum(id),
        };
        self.memo.insert(id, out);
        out
    }

    /// The maximal sum at old node `id`, its products used only there grouped by
    /// their most common factor, repeatedly, while a factor is shared by two or more.
    fn factor_sum(&mut self, id: Id) -> Id {
        let leaves = self.old.sum_leaves(&self.uses, id);
        // Products used only here are candidates for factoring.
        let mut candidates: Vec<(Id, Id, bool)> = Vec::new();
        let mut rest: Vec<(Id, bool)> = Vec::new();
        for (leaf, plus) in leaves {
            match self.old.nodes[leaf.index()] {
                Node::Product(x, y) if self.uses[leaf.index()] == 1 => {
                    candidates.push((x, y, plus))
                }
                _ => rest.push((leaf, plus)),
            }
        }
        let mut built: Vec<(Id, bool)> = Vec::new();
        while let Some(factor) = most_common_factor(&candidates) {
            let mut inner: Vec<(Id, bool)> = Vec::new();
            candidates.retain(|(x, y, plus)| {
                if *x == factor {
                    inner.push((*y, *plus));
                    false
                } else if *y == factor {
                    inner.push((*x, *plus));
                    false
                } else {
                    true
                }
            });
            let inner: Vec<(Id, bool)> = inner
                .into_iter()
                .map(|(other, plus)| (self.rebuild(other), plus))
                .collect();
            let sum = self.signed_sum(&inner);
            let factor = self.rebuild(factor);
            built.push((self.new.multiply(factor, sum), true));
        }
        for (x, y, plus) in candidates {
            let (x, y) = (self.rebuild(x), self.rebuild(y));
            built.push((self.new.multiply(x, y), plus));
        }
        for (leaf, plus) in rest {
            built.push((self.rebuild(leaf), plus));
        }
        self.signed_sum(&built)
    }

    /// Σ ±t, starting from a positive term where there is one.
    fn signed_sum(&mut self, terms: &[(Id, bool)]) -> Id {
        let mut order: Vec<&(Id, bool)> = terms.iter().filter(|t| t.1).collect();
        order.extend(terms.iter().filter(|t| !t.1));
        let mut sum = ZERO;
        for (t, plus) in order {
            sum = if *plus {
                self.new.add(sum, *t)
            } else {
                self.new.subtract(sum, *t)
            };
        }
        sum
    }
}

/// The factor that most of the products (x, y, sign) share, if two or more share
/// one; ties go to the lowest id.
fn most_common_factor(products: &[(Id, Id, bool)]) -> Option<Id> {
    let mut count: BTreeMap<Id, usize> = BTreeMap::new();
    for (x, y, _) in products {
        *count.entry(*x).or_default() += 1;
        if y != x {
            *count.entry(*y).or_default() += 1;
        }
    }
    count
        .iter()
        .filter(|(_, c)| **c >= 2)
        .max_by_key(|(id, c)| (**c, std::cmp::Reverse(**id)))
        .map(|(&factor, _)| factor)
}
