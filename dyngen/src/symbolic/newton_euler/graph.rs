//! The hash-consed expression graph the programs are built in: sums, differences,
//! products and negations of constants and variables, with constants folded, zeros
//! and ones dropped and signs moved outwards as each node is made.

use super::hash::HashMap;
use crate::syntax::spec::Ratio;

/// A node of a [`Graph`]: its index in [`Graph::nodes`]. A node is interned after its
/// operands, so ids increase along every path from an operand to its readers.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub(super) struct Id(pub(super) u32);

impl Id {
    /// The node's index in [`Graph::nodes`].
    pub(super) fn index(self) -> usize {
        self.0 as usize
    }
}

/// One operation of the graph.
#[derive(Clone, PartialEq, Eq, Hash, Debug)]
pub(super) enum Node {
    Constant(Ratio),
    /// Variable v of the stage-2 layout (s, c, q, q̇, q̈, then a).
    Variable(usize),
    Sum(Id, Id),
    Difference(Id, Id),
    Product(Id, Id),
    Negation(Id),
}

impl Node {
    /// The operands, in order.
    pub(super) fn operands(&self) -> Vec<Id> {
        match self {
            Node::Sum(a, b) | Node::Difference(a, b) | Node::Product(a, b) => vec![*a, *b],
            Node::Negation(a) => vec![*a],
            Node::Constant(_) | Node::Variable(_) => Vec::new(),
        }
    }
}

/// The node 0.
pub(super) const ZERO: Id = Id(0);
/// The node 1.
pub(super) const ONE: Id = Id(1);

/// A folded constant: the exact result, or where that overflows `i128` the nearest
/// `f64` of it (products of the sines and cosines of constant angles), which the
/// emitted code would round to anyway.
fn folded(exact: Option<Ratio>, approximate: f64) -> Option<Ratio> {
    exact.or_else(|| Ratio::near_f64(approximate))
}

/// A hash-consed expression graph with constant folding: equal expressions built
/// from equal operands are one node.
pub(super) struct Graph {
    pub(super) nodes: Vec<Node>,
    index: HashMap<Node, Id>,
    /// Whether a constant could not be represented: the graph is unusable.
    pub(super) overflow: bool,
    /// Differences in one orientation only: b − a (a < b) is −(a − b), a negation
    /// that the enclosing sum or difference absorbs, so a − b and b − a are computed
    /// once. One of the variants the programs are built in: the smaller program wins.
    pub(super) canonical: bool,
}

impl Graph {
    /// The graph of 0 and 1 ([`ZERO`], [`ONE`]).
    pub(super) fn new(canonical: bool) -> Graph {
        let mut g = Graph {
            nodes: Vec::new(),
            index: HashMap::default(),
            overflow: false,
            canonical,
        };
        g.intern(Node::Constant(Ratio::ZERO));
        g.intern(Node::Constant(Ratio::ONE));
        g
    }

    /// The node's id, made if new.
    pub(super) fn intern(&mut self, n: Node) -> Id {
        if let Some(id) = self.index.get(&n) {
            return *id;
        }
        let id = Id(self.nodes.len() as u32);
        self.nodes.push(n.clone());
        self.index.insert(n, id);
        id
    }

    /// A constant; `None` (a result out of range) marks the graph as overflowed.
    pub(super) fn constant(&mut self, r: Option<Ratio>) -> Id {
        match r {
            Some(r) => self.intern(Node::Constant(r)),
            None => {
                self.overflow = true;
                ZERO
            }
        }
    }

    fn as_constant(&self, a: Id) -> Option<Ratio> {
        match self.nodes[a.index()] {
            Node::Constant(r) => Some(r),
            _ => None,
        }
    }

    /// x where `a` is −x.
    fn negation_of(&self, a: Id) -> Option<Id> {
        match self.nodes[a.index()] {
            Node::Negation(x) => Some(x),
            _ => None,
        }
    }

    pub(super) fn variable(&mut self, v: usize) -> Id {
        self.intern(Node::Variable(v))
    }

    /// −a: −(−x) = x, −(x − y) = y − x (where differences take either orientation).
    pub(super) fn negate(&mut self, a: Id) -> Id {
        if let Some(r) = self.as_constant(a) {
            return self.constant(r.checked_neg());
        }
        if let Some(x) = self.negation_of(a) {
            return x;
        }
        if let Node::Difference(x, y) = self.nodes[a.index()] {
            if !self.canonical {
                return self.subtract(y, x);
            }
        }
        self.intern(Node::Negation(a))
    }

    /// a + b, operands in id order; a negated operand makes it a difference.
    pub(super) fn add(&mut self, a: Id, b: Id) -> Id {
        if a == ZERO {
            return b;
        }
        if b == ZERO {
            return a;
        }
        if let (Some(x), Some(y)) = (self.as_constant(a), self.as_constant(b)) {
            return self.constant(folded(x.checked_add(y), x.to_f64() + y.to_f64()));
        }
        if let Some(y) = self.negation_of(b) {
            return self.subtract(a, y);
        }
        if let Some(x) = self.negation_of(a) {
            return self.subtract(b, x);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Sum(a, b))
    }

    /// a − b; a negated operand makes it a sum, and in a canonical graph b − a with
    /// a < b is −(a − b).
    pub(super) fn subtract(&mut self, a: Id, b: Id) -> Id {
        if b == ZERO {
            return a;
        }
        if a == ZERO {
            return self.negate(b);
        }
        if a == b {
            return ZERO;
        }
        if let (Some(x), Some(y)) = (self.as_constant(a), self.as_constant(b)) {
            let exact = y.checked_neg().and_then(|y| x.checked_add(y));
            return self.constant(folded(exact, x.to_f64() - y.to_f64()));
        }
        if let Some(y) = self.negation_of(b) {
            return self.add(a, y);
        }
        if let Some(x) = self.negation_of(a) {
            // −x − b = −(x + b)
            let s = self.add(x, b);
            return self.negate(s);
        }
        if self.canonical && a > b {
            let d = self.intern(Node::Difference(b, a));
            return self.intern(Node::Negation(d));
        }
        self.intern(Node::Difference(a, b))
    }

    /// a · b, operands in id order; signs (of negations and negative constants) move
    /// outwards, where an enclosing sum absorbs them.
    pub(super) fn multiply(&mut self, a: Id, b: Id) -> Id {
        if a == ZERO || b == ZERO {
            return ZERO;
        }
        if a == ONE {
            return b;
        }
        if b == ONE {
            return a;
        }
        match (self.as_constant(a), self.as_constant(b)) {
            (Some(x), Some(y)) => {
                return self.constant(folded(x.checked_mul(y), x.to_f64() * y.to_f64()))
            }
            (Some(x), None) if x == Ratio::int(-1) => return self.negate(b),
            (None, Some(y)) if y == Ratio::int(-1) => return self.negate(a),
            _ => {}
        }
        if let Some(x) = self.negation_of(a) {
            let p = self.multiply(x, b);
            return self.negate(p);
        }
        if let Some(y) = self.negation_of(b) {
            let p = self.multiply(a, y);
            return self.negate(p);
        }
        if let Some(x) = self.as_constant(a) {
            if x.num < 0 {
                let c = self.constant(x.checked_neg());
                let p = self.multiply(c, b);
                return self.negate(p);
            }
        }
        if let Some(y) = self.as_constant(b) {
            if y.num < 0 {
                let c = self.constant(y.checked_neg());
                let p = self.multiply(a, c);
                return self.negate(p);
            }
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Product(a, b))
    }

    /// How many readers each node has among the nodes reachable from `outs`, an
    /// output counting as one.
    pub(super) fn uses(&self, outs: &[Id]) -> Vec<u32> {
        let n = self.nodes.len();
        let mut uses = vec![0u32; n];
        let mut live = vec![false; n];
        let mut stack: Vec<Id> = outs.to_vec();
        for o in outs {
            uses[o.index()] += 1;
        }
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut live[id.index()], true) {
                continue;
            }
            for operand in self.nodes[id.index()].operands() {
                uses[operand.index()] += 1;
                stack.push(operand);
            }
        }
        uses
    }

    /// Whether a walk over a maximal sum enters `id`: a sum, difference or negation
    /// that is the walk's top or is read only there (`uses`, from [`Graph::uses`]).
    pub(super) fn opens(&self, uses: &[u32], id: Id, top: bool) -> bool {
        let sum = matches!(
            self.nodes[id.index()],
            Node::Sum(..) | Node::Difference(..) | Node::Negation(_)
        );
        sum && (top || uses[id.index()] == 1)
    }

    /// The signed terms (`true` for +) of the maximal sum at `id`: the nodes it
    /// [opens](Graph::opens) are opened.
    pub(super) fn sum_leaves(&self, uses: &[u32], id: Id) -> Vec<(Id, bool)> {
        let mut out = Vec::new();
        let mut stack = vec![(id, true, true)];
        while let Some((id, plus, top)) = stack.pop() {
            if !self.opens(uses, id, top) {
                out.push((id, plus));
                continue;
            }
            // Pushed right to left: the terms come out in the written order.
            match self.nodes[id.index()] {
                Node::Sum(a, b) => stack.extend([(b, plus, false), (a, plus, false)]),
                Node::Difference(a, b) => stack.extend([(b, !plus, false), (a, plus, false)]),
                Node::Negation(a) => stack.push((a, !plus, false)),
                _ => unreachable!("a sum"),
            }
        }
        out
    }
}
