//! The backward pass under the functional L, from the tip inwards: each link's wrench
//! (f, n) under every shift L_λ it needs, and from the wrenches the joint torques τ_i.
//! The link terms are the forward pass's F_i and N_i + c_i × F_i.

use super::engine::Engine;
use super::forward::Link;
use super::graded::{by_monomial, monomial_product, Monomial};
use super::graph::{Id, ZERO};
use super::hash::HashMap;
use crate::model::{Convention, JointKind};

/// A wrench (f, n): force, and moment about the link frame's origin.
pub(super) type Wrench = ([Id; 3], [Id; 3]);

/// The wrenches of the links under the shifts asked for, memoised.
struct Backward<'a, 'b, 'c> {
    engine: &'a mut Engine<'b>,
    links: &'c [Link],
    convention: Convention,
    memo: HashMap<(usize, Monomial), Wrench>,
}

impl Backward<'_, '_, '_> {
    /// ⁱR_{i+1} (graded) times the child's force or moment under shift λ:
    /// Σ_m Σ_ρ R_km,ρ · v^{λρ}_m.
    fn rotated_child(&mut self, child: usize, lambda: &Monomial, moment: bool) -> [Id; 3] {
        let r = &self.links[child].rotation;
        let mut out = [ZERO; 3];
        for (k, row) in r.iter().enumerate() {
            let mut sum = ZERO;
            for (m, entry) in row.iter().enumerate() {
                for (rho, x) in entry {
                    let shifted = monomial_product(lambda, rho);
                    let w = self.wrench(child, &shifted);
                    let v = if moment { w.1[m] } else { w.0[m] };
                    let t = self.engine.graph.multiply(*x, v);
                    sum = self.engine.graph.add(sum, t);
                }
            }
            out[k] = sum;
        }
        out
    }

    /// sum += a × b.
    fn add_cross(&mut self, sum: &mut [Id; 3], a: &[Id; 3], b: &[Id; 3]) {
        let g = &mut self.engine.graph;
        for (k, (i, j)) in [(1, 2), (2, 0), (0, 1)].into_iter().enumerate() {
            let p = g.multiply(a[i], b[j]);
            let q = g.multiply(a[j], b[i]);
            let d = g.subtract(p, q);
            sum[k] = g.add(sum[k], d);
        }
    }

    /// (f^λ_i, n^λ_i): standard DH
    ///
    /// f^λ_i = L_λ(F_i) + R_{i+1} f^λ_{i+1},
    /// n^λ_i = L_λ(N_i + c_i × F_i) + R_{i+1} n^λ_{i+1} + Σ_ρ r_{i,ρ} × f^{λρ}_i;
    ///
    /// modified DH, the same with Σ_ρ p_{i+1,ρ} × (R_{i+1} f_{i+1})^{λρ} in place of
    /// the last sum. Zero where λ divides no pivot.
    fn wrench(&mut self, i: usize, lambda: &Monomial) -> Wrench {
        if let Some(w) = self.memo.get(&(i, lambda.clone())) {
            return *w;
        }
        if !self.engine.divides_a_pivot(lambda) {
            return ([ZERO; 3], [ZERO; 3]);
        }
        let link = &self.links[i];
        let mut f = self.engine.apply_shifted_vector(lambda, &link.force);
        let mut n = self.engine.apply_shifted_vector(lambda, &link.moment);
        let has_child = i + 1 < self.links.len();
        if has_child {
            let cf = self.rotated_child(i + 1, lambda, false);
            let cn = self.rotated_child(i + 1, lambda, true);
            for k in 0..3 {
                f[k] = self.engine.graph.add(f[k], cf[k]);
                n[k] = self.engine.graph.add(n[k], cn[k]);
            }
        }
        match self.convention {
            Convention::Standard => {
                // + Σ_ρ r_ρ × f^{λρ}_i (ρ = 1 is f itself).
                for (rho, r) in by_monomial(&self.links[i].offset) {
                    let fr = if rho.iter().all(|e| *e == 0) {
                        f
                    } else {
                        let shifted = monomial_product(lambda, &rho);
                        self.wrench(i, &shifted).0
                    };
                    self.add_cross(&mut n, &r, &fr);
                }
            }
            Convention::Modified | Convention::General => {
                if has_child {
                    // + Σ_ρ p_{i+1,ρ} × (R_{i+1} f_{i+1})^{λρ}.
                    for (rho, p) in by_monomial(&self.links[i + 1].offset) {
                        let shifted = monomial_product(lambda, &rho);
                        let rf = self.rotated_child(i + 1, &shifted, false);
                        self.add_cross(&mut n, &p, &rf);
                    }
                }
            }
        }
        let w = (f, n);
        self.memo.insert((i, lambda.clone()), w);
        w
    }
}

/// τ_1 … τ_N from the forward pass's links, under the functional `engine` holds:
/// τ_i = (Rᵀz) · n¹_i (revolute) or (Rᵀz) · f¹_i (prismatic) in standard DH, the
/// z component of n¹_i or f¹_i in modified DH, plus the rotor's L(G² J_m q̈_i).
pub(super) fn joint_torques(
    engine: &mut Engine,
    links: &[Link],
    convention: Convention,
) -> Vec<Id> {
    let unit = engine.unit_monomial();
    let n = links.len();
    let mut backward = Backward {
        engine,
        links,
        convention,
        memo: HashMap::default(),
    };
    let mut outs = Vec::with_capacity(n);
    for i in 0..n {
        let kind = backward.links[i].kind;
        let torque = match convention {
            Convention::Standard => {
                // Joint axis z_{i−1} in frame i: the last row of R.
                let axis = &backward.links[i].rotation[2];
                let mut sum = ZERO;
                for (k, component) in axis.iter().enumerate() {
                    for (rho, x) in component {
                        let w = backward.wrench(i, &monomial_product(&unit, rho));
                        let v = match kind {
                            JointKind::Revolute => w.1[k],
                            JointKind::Prismatic => w.0[k],
                        };
                        let t = backward.engine.graph.multiply(*x, v);
                        sum = backward.engine.graph.add(sum, t);
                    }
                }
                sum
            }
            Convention::Modified | Convention::General => {
                let w = backward.wrench(i, &unit);
                match kind {
                    JointKind::Revolute => w.1[2],
                    JointKind::Prismatic => w.0[2],
                }
            }
        };
        let rotor = backward
            .engine
            .apply_shifted(&unit, &backward.links[i].rotor);
        outs.push(backward.engine.graph.add(torque, rotor));
    }
    outs
}
