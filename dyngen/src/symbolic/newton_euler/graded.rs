//! Graded values and their algebra: X = Σ_ν ν X_ν, a polynomial in the model's
//! parameters whose coefficients X_ν are nodes of the expression graph (functions of
//! the joints' s, c, q, q̇, q̈), added and multiplied monomial by monomial.

use super::engine::Engine;
use super::graph::{Id, ZERO};
use crate::symbolic::ring::{ratio_of, Poly};
use std::collections::BTreeMap;

/// A monomial ν in the parameters: the exponent of each parameter ("tail") variable.
pub(super) type Monomial = Vec<u16>;

/// A graded value Σ_ν ν X_ν (no zero entries).
pub(super) type Graded = BTreeMap<Monomial, Id>;

/// A vector of graded values.
pub(super) type GradedVector = [Graded; 3];

/// A 3×3 matrix of graded values (a rotation ⁱ⁻¹R_i).
pub(super) type GradedMatrix = [[Graded; 3]; 3];

/// λν: exponents added.
pub(super) fn monomial_product(a: &Monomial, b: &Monomial) -> Monomial {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

/// A graded vector by monomial: ρ → (x_ρ, y_ρ, z_ρ).
pub(super) fn by_monomial(v: &GradedVector) -> BTreeMap<Monomial, [Id; 3]> {
    let mut out: BTreeMap<Monomial, [Id; 3]> = BTreeMap::new();
    for (k, component) in v.iter().enumerate() {
        for (rho, x) in component {
            out.entry(rho.clone()).or_insert([ZERO; 3])[k] = *x;
        }
    }
    out
}

impl Engine<'_> {
    /// The monomial 1 (every exponent zero).
    pub(super) fn unit_monomial(&self) -> Monomial {
        vec![0; self.width]
    }

    /// A node as a graded value of degree 0.
    pub(super) fn scalar(&self, id: Id) -> Graded {
        let mut g = Graded::new();
        if id != ZERO {
            g.insert(self.unit_monomial(), id);
        }
        g
    }

    /// A stage-1 polynomial p = Σ_ν ν p_ν as a graded value, split by monomial ν in the
    /// parameters (the p_ν nodes of the graph).
    pub(super) fn lift(&mut self, p: &Poly) -> Graded {
        let tail = self.layout.tail;
        let mut out = Graded::new();
        for t in p {
            let mut node = self.graph.constant(ratio_of(t.coefficient));
            for (v, e) in t.exponents[..tail].iter().enumerate() {
                for _ in 0..*e {
                    let x = self.graph.variable(v);
                    node = self.graph.multiply(node, x);
                }
            }
            let key: Monomial = t.exponents[tail..].to_vec();
            let previous = out.get(&key).copied().unwrap_or(ZERO);
            let s = self.graph.add(previous, node);
            out.insert(key, s);
        }
        out.retain(|_, v| *v != ZERO);
        out
    }

    /// a + b, monomial by monomial.
    pub(super) fn sum(&mut self, a: &Graded, b: &Graded) -> Graded {
        self.sum_or_difference(a, b, false)
    }

    /// a − b, monomial by monomial.
    pub(super) fn difference(&mut self, a: &Graded, b: &Graded) -> Graded {
        self.sum_or_difference(a, b, true)
    }

    /// −x.
    pub(super) fn negative(&mut self, x: &Graded) -> Graded {
        self.difference(&Graded::new(), x)
    }

    /// a − b if `minus`, else a + b.
    fn sum_or_difference(&mut self, a: &Graded, b: &Graded, minus: bool) -> Graded {
        let mut out = a.clone();
        for (m, y) in b {
            let x = out.get(m).copied().unwrap_or(ZERO);
            let s = if minus {
                self.graph.subtract(x, *y)
            } else {
                self.graph.add(x, *y)
            };
            out.insert(m.clone(), s);
        }
        out.retain(|_, v| *v != ZERO);
        out
    }

    /// a b = Σ_{ν,μ} νμ a_ν b_μ.
    pub(super) fn product(&mut self, a: &Graded, b: &Graded) -> Graded {
        let mut out = Graded::new();
        for (ma, x) in a {
            for (mb, y) in b {
                let m = monomial_product(ma, mb);
                let p = self.graph.multiply(*x, *y);
                let previous = out.get(&m).copied().unwrap_or(ZERO);
                let s = self.graph.add(previous, p);
                out.insert(m, s);
            }
        }
        out.retain(|_, v| *v != ZERO);
        out
    }

    /// a + b.
    pub(super) fn vector_sum(&mut self, a: &GradedVector, b: &GradedVector) -> GradedVector {
        [
            self.sum(&a[0], &b[0]),
            self.sum(&a[1], &b[1]),
            self.sum(&a[2], &b[2]),
        ]
    }

    /// a × b.
    pub(super) fn cross(&mut self, a: &GradedVector, b: &GradedVector) -> GradedVector {
        let mut component = |i: usize, j: usize| {
            let p = self.product(&a[i], &b[j]);
            let q = self.product(&a[j], &b[i]);
            self.difference(&p, &q)
        };
        [component(1, 2), component(2, 0), component(0, 1)]
    }

    /// s v.
    pub(super) fn scale(&mut self, s: &Graded, v: &GradedVector) -> GradedVector {
        [
            self.product(s, &v[0]),
            self.product(s, &v[1]),
            self.product(s, &v[2]),
        ]
    }

    /// Rᵀ v: a vector of the parent frame in the child's.
    pub(super) fn rotate_transpose(&mut self, r: &GradedMatrix, v: &GradedVector) -> GradedVector {
        let mut row = |k: usize| {
            let a = self.product(&r[0][k], &v[0]);
            let b = self.product(&r[1][k], &v[1]);
            let c = self.product(&r[2][k], &v[2]);
            let ab = self.sum(&a, &b);
            self.sum(&ab, &c)
        };
        [row(0), row(1), row(2)]
    }

    /// I v for I = [xx, yy, zz, xy, xz, yz].
    pub(super) fn inertia_times(&mut self, i: &[Graded; 6], v: &GradedVector) -> GradedVector {
        let [xx, yy, zz, xy, xz, yz] = i;
        let mut row = |a: &Graded, b: &Graded, c: &Graded| {
            let p = self.product(a, &v[0]);
            let q = self.product(b, &v[1]);
            let r = self.product(c, &v[2]);
            let pq = self.sum(&p, &q);
            self.sum(&pq, &r)
        };
        [row(xx, xy, xz), row(xy, yy, yz), row(xz, yz, zz)]
    }
}
