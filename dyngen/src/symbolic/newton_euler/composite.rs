//! M(q) by composite rigid bodies (CRBA) on the graded graph, under the functional L:
//! the inertia of links i…N is built once per link, instead of once per column as in
//! ∂τ/∂q̈ (the unit-vector method), which grows as N² link terms.
//!
//! A body is (m, h, J): mass, first moment h = Σ m r and inertia J = Σ m(|r|²1 − r rᵀ)
//! about a point P, in some frame. About the point P − r instead (every position
//! relative to it is r + the old one) it is
//!
//! h' = h + m r,  J' = J + m(|r|²1 − r rᵀ) + 2(r·h)1 − r hᵀ − h rᵀ,
//!
//! and a rotation R gives (m, R h, R J Rᵀ). With lengths symbolic, r = Σ_ρ ρ r_ρ is
//! graded, so under L_λ the shifted body needs the body under L_λρ and L_λρσ, as the
//! wrenches of the backward pass do. For joint j with unit axis u through the point the
//! composite C_j is taken about, a unit q̈_j needs the wrench f = u × h, n = J u
//! (revolute) or f = m u, n = h × u (prismatic); M_jj = u·n (or u·f), and M_kj, k < j,
//! is the same wrench carried down the chain as in the backward pass, with no link terms.

use super::backward::Wrench;
use super::engine::Engine;
use super::forward::forward_pass;
use super::graded::{by_monomial, monomial_product, Graded, GradedVector, Monomial};
use super::graph::{Graph, Id, ONE, ZERO};
use super::hash::HashMap;
use super::programs::{torques, Terms};
use super::variants::smallest_program;
use crate::model::{Convention, JointKind};
use crate::symbolic::optimize::Program;
use crate::symbolic::ring::Poly;
use crate::symbolic::setup::{JointPolys, Setup};

/// (m, h_x, h_y, h_z, J_xx, J_yy, J_zz, J_xy, J_xz, J_yz).
type Body<T> = [T; 10];

/// J as a symmetric matrix: the index of J_ab among a body's entries.
const INERTIA_INDEX: [[usize; 3]; 3] = [[4, 7, 8], [7, 5, 9], [8, 9, 6]];

/// Where a body under a shift comes from.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum BodySource {
    /// Standard DH: link i and its children, about O_i in frame i.
    Subtree(usize),
    /// Modified DH: the composite of links i…N rotated into frame i − 1, about O_i.
    Rotated(usize),
}

/// The composite bodies C_i under the shifts asked for, memoised.
struct CompositeBodies<'a, 'b> {
    engine: &'a mut Engine<'b>,
    convention: Convention,
    /// ⁱ⁻¹R_i as nodes.
    rotation: Vec<[[Id; 3]; 3]>,
    offset: Vec<GradedVector>,
    /// Each link's own body about its frame's origin.
    own: Vec<Body<Graded>>,
    /// The composite C_i under L_λ: standard DH about O_{i−1} in frame i, modified DH
    /// about O_i in frame i.
    memo: HashMap<(usize, Monomial), Body<Id>>,
    source_memo: HashMap<(BodySource, Monomial), Body<Id>>,
}

/// The single, unit-monomial part of a value that depends on no parameter; anything
/// else (a parameter inside a rotation) marks the variant as unusable.
fn parameter_free(engine: &mut Engine, x: &Graded) -> Id {
    let unit = engine.unit_monomial();
    if x.keys().any(|m| *m != unit) {
        engine.graph.overflow = true;
    }
    x.get(&unit).copied().unwrap_or(ZERO)
}

/// Link i's own body about its frame's origin: (m, m c, I_c + m(|c|²1 − c cᵀ)).
fn own_body(engine: &mut Engine, j: &JointPolys) -> Body<Graded> {
    let m = engine.lift(&j.mass);
    let c: GradedVector = [
        engine.lift(&j.com[0]),
        engine.lift(&j.com[1]),
        engine.lift(&j.com[2]),
    ];
    let inertia: [Graded; 6] = std::array::from_fn(|k| engine.lift(&j.inertia[k]));
    let h: GradedVector = [
        engine.product(&m, &c[0]),
        engine.product(&m, &c[1]),
        engine.product(&m, &c[2]),
    ];
    // m c_a c_b = h_a c_b.
    let p = |engine: &mut Engine, a: usize, b: usize| engine.product(&h[a], &c[b]);
    let mut body: Body<Graded> = Default::default();
    body[0] = m.clone();
    body[1..4].clone_from_slice(&h);
    for a in 0..3 {
        let (b, d) = ((a + 1) % 3, (a + 2) % 3);
        let pb = p(engine, b, b);
        let pd = p(engine, d, d);
        let s = engine.sum(&pb, &pd);
        body[4 + a] = engine.sum(&inertia[a], &s);
    }
    for (k, (a, b)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
        let pab = p(engine, a, b);
        body[7 + k] = engine.difference(&inertia[3 + k], &pab);
    }
    body
}

impl CompositeBodies<'_, '_> {
    fn add_bodies(&mut self, x: &Body<Id>, y: &Body<Id>) -> Body<Id> {
        std::array::from_fn(|k| self.engine.graph.add(x[k], y[k]))
    }

    /// Link i's own body under L_λ.
    fn own_under(&mut self, i: usize, lambda: &Monomial) -> Body<Id> {
        let own = self.own[i].clone();
        std::array::from_fn(|k| self.engine.apply_shifted(lambda, &own[k]))
    }

    /// (m, R h, R J Rᵀ).
    fn rotate(&mut self, r: &[[Id; 3]; 3], b: &Body<Id>) -> Body<Id> {
        let g = &mut self.engine.graph;
        let mut out = [ZERO; 10];
        out[0] = b[0];
        for a in 0..3 {
            out[1 + a] = dot(g, &r[a], &[b[1], b[2], b[3]]);
        }
        // T = R J, then (T Rᵀ)_ab = T_a · R_b.
        let t: [[Id; 3]; 3] = std::array::from_fn(|a| {
            std::array::from_fn(|d| {
                let column = [
                    b[INERTIA_INDEX[0][d]],
                    b[INERTIA_INDEX[1][d]],
                    b[INERTIA_INDEX[2][d]],
                ];
                dot(g, &r[a], &column)
            })
        });
        for (a, row) in INERTIA_INDEX.iter().enumerate() {
            for (c, &k) in row.iter().enumerate() {
                if c >= a {
                    out[k] = dot(g, &t[a], &r[c]);
                }
            }
        }
        out
    }

    /// The unshifted body a shift reads.
    fn source(&mut self, s: BodySource, lambda: &Monomial) -> Body<Id> {
        let key = (s, lambda.clone());
        if let Some(b) = self.source_memo.get(&key) {
            return *b;
        }
        let b = match s {
            BodySource::Subtree(i) => {
                let mut b = self.own_under(i, lambda);
                if i + 1 < self.own.len() {
                    let child = self.composite(i + 1, lambda);
                    let r = self.rotation[i + 1];
                    let rotated = self.rotate(&r, &child);
                    b = self.add_bodies(&b, &rotated);
                }
                b
            }
            BodySource::Rotated(i) => {
                let child = self.composite(i, lambda);
                let r = self.rotation[i];
                self.rotate(&r, &child)
            }
        };
        self.source_memo.insert(key, b);
        b
    }

    /// The body of `s` under L_λ seen from the point −r (r graded).
    fn shifted(&mut self, s: BodySource, r: &GradedVector, lambda: &Monomial) -> Body<Id> {
        let mut out = self.source(s, lambda);
        // m r in h; 2(r·h)1 − r hᵀ − h rᵀ in J.
        for (rho, rv) in &by_monomial(r) {
            let b = self.source(s, &monomial_product(lambda, rho));
            let g = &mut self.engine.graph;
            for a in 0..3 {
                let t = g.multiply(rv[a], b[0]);
                out[1 + a] = g.add(out[1 + a], t);
            }
            for a in 0..3 {
                // Diagonal: 2 Σ_{c≠a} r_c h_c.
                for c in [(a + 1) % 3, (a + 2) % 3] {
                    let t = g.multiply(rv[c], b[1 + c]);
                    let two = g.add(t, t);
                    out[4 + a] = g.add(out[4 + a], two);
                }
            }
            for (k, (a, c)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
                let x = g.multiply(rv[a], b[1 + c]);
                let y = g.multiply(b[1 + a], rv[c]);
                let s = g.add(x, y);
                out[7 + k] = g.subtract(out[7 + k], s);
            }
        }
        self.add_parallel_axis_terms(&mut out, s, r, lambda);
        out
    }

    /// out += m(|r|²1 − r rᵀ), graded by μ = ρσ: each term reads the mass under L_λμ.
    fn add_parallel_axis_terms(
        &mut self,
        out: &mut Body<Id>,
        s: BodySource,
        r: &GradedVector,
        lambda: &Monomial,
    ) {
        let product = |engine: &mut Engine, a: usize, c: usize| engine.product(&r[a], &r[c]);
        let mut terms: Vec<(usize, Graded, bool)> = Vec::new();
        for a in 0..3 {
            let (b, d) = ((a + 1) % 3, (a + 2) % 3);
            let x = product(self.engine, b, b);
            let y = product(self.engine, d, d);
            terms.push((4 + a, self.engine.sum(&x, &y), true));
        }
        for (k, (a, c)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
            terms.push((7 + k, product(self.engine, a, c), false));
        }
        for (slot, graded, plus) in terms {
            for (mu, x) in graded {
                let m = self.source(s, &monomial_product(lambda, &mu))[0];
                let g = &mut self.engine.graph;
                let t = g.multiply(x, m);
                out[slot] = if plus {
                    g.add(out[slot], t)
                } else {
                    g.subtract(out[slot], t)
                };
            }
        }
    }

    /// C_i under L_λ.
    fn composite(&mut self, i: usize, lambda: &Monomial) -> Body<Id> {
        if let Some(b) = self.memo.get(&(i, lambda.clone())) {
            return *b;
        }
        if !self.engine.divides_a_pivot(lambda) {
            return [ZERO; 10];
        }
        let b = match self.convention {
            Convention::Standard => {
                let r = self.offset[i].clone();
                self.shifted(BodySource::Subtree(i), &r, lambda)
            }
            Convention::Modified | Convention::General => {
                let mut b = self.own_under(i, lambda);
                if i + 1 < self.own.len() {
                    let p = self.offset[i + 1].clone();
                    let c = self.shifted(BodySource::Rotated(i + 1), &p, lambda);
                    b = self.add_bodies(&b, &c);
                }
                b
            }
        };
        self.memo.insert((i, lambda.clone()), b);
        b
    }
}

/// The joint's unit axis in the frame its wrench is written in: standard DH z_{i−1}
/// in frame i (the last row of ⁱ⁻¹R_i), modified DH z_i.
fn axis(convention: Convention, r: &[[Id; 3]; 3]) -> [Id; 3] {
    match convention {
        Convention::Standard => r[2],
        Convention::Modified | Convention::General => [ZERO, ZERO, ONE],
    }
}

/// a × b.
fn cross(g: &mut Graph, a: &[Id; 3], b: &[Id; 3]) -> [Id; 3] {
    std::array::from_fn(|k| {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let p = g.multiply(a[i], b[j]);
        let q = g.multiply(a[j], b[i]);
        g.subtract(p, q)
    })
}

/// a · b.
fn dot(g: &mut Graph, a: &[Id; 3], b: &[Id; 3]) -> Id {
    let mut sum = ZERO;
    for k in 0..3 {
        let t = g.multiply(a[k], b[k]);
        sum = g.add(sum, t);
    }
    sum
}

/// The wrench of column j at level k under L_λ (no link terms below j).
struct Column<'c, 'a, 'b> {
    bodies: &'c mut CompositeBodies<'a, 'b>,
    kinds: &'c [JointKind],
    j: usize,
    memo: HashMap<(usize, Monomial), Wrench>,
}

impl Column<'_, '_, '_> {
    fn wrench(&mut self, k: usize, lambda: &Monomial) -> Wrench {
        if let Some(w) = self.memo.get(&(k, lambda.clone())) {
            return *w;
        }
        if !self.bodies.engine.divides_a_pivot(lambda) {
            return ([ZERO; 3], [ZERO; 3]);
        }
        let w = if k == self.j {
            self.unit_acceleration_wrench(k, lambda)
        } else {
            self.carried_down(k, lambda)
        };
        self.memo.insert((k, lambda.clone()), w);
        w
    }

    /// The wrench a unit q̈_k needs of the composite C_k: f = u × h, n = J u
    /// (revolute) or f = m u, n = h × u (prismatic).
    fn unit_acceleration_wrench(&mut self, k: usize, lambda: &Monomial) -> Wrench {
        let b = self.bodies.composite(k, lambda);
        let u = axis(self.bodies.convention, &self.bodies.rotation[k]);
        let h = [b[1], b[2], b[3]];
        let g = &mut self.bodies.engine.graph;
        match self.kinds[k] {
            JointKind::Revolute => {
                let f = cross(g, &u, &h);
                let n = std::array::from_fn(|a| {
                    let row = [
                        b[INERTIA_INDEX[a][0]],
                        b[INERTIA_INDEX[a][1]],
                        b[INERTIA_INDEX[a][2]],
                    ];
                    dot(g, &row, &u)
                });
                (f, n)
            }
            JointKind::Prismatic => {
                let f = std::array::from_fn(|a| g.multiply(b[0], u[a]));
                (f, cross(g, &h, &u))
            }
        }
    }

    /// Level k + 1's wrench in frame k, its moment moved to level k's point: standard
    /// DH + r_k × f_k (to O_{k−1}), modified DH + p_{k+1} × f_k.
    fn carried_down(&mut self, k: usize, lambda: &Monomial) -> Wrench {
        let (cf, cn) = self.wrench(k + 1, lambda);
        let r = self.bodies.rotation[k + 1];
        let g = &mut self.bodies.engine.graph;
        let f: [Id; 3] = std::array::from_fn(|a| dot(g, &r[a], &cf));
        let mut n: [Id; 3] = std::array::from_fn(|a| dot(g, &r[a], &cn));
        let offset = match self.bodies.convention {
            Convention::Standard => &self.bodies.offset[k],
            Convention::Modified | Convention::General => &self.bodies.offset[k + 1],
        };
        for (rho, rv) in by_monomial(offset) {
            let fr = if rho.iter().all(|e| *e == 0) {
                f
            } else {
                self.wrench(k, &monomial_product(lambda, &rho)).0
            };
            let g = &mut self.bodies.engine.graph;
            let t = cross(g, &rv, &fr);
            for a in 0..3 {
                n[a] = g.add(n[a], t[a]);
            }
        }
        (f, n)
    }
}

/// M(q) (N² outputs, row-major) by composite rigid bodies; `None` as for
/// [`program`](super::program).
pub fn mass_program(setup: &Setup, coefficients: &[Poly], a_start: usize) -> Option<Program> {
    smallest_program(setup, coefficients, a_start, true, |engine| {
        mass_outputs(engine, setup)
    })
}

/// M(q) (N² outputs, row-major) then C q̇ + g (N outputs) in one program, for forward
/// dynamics: the sines, cosines and rotations are shared. `None` as for
/// [`program`](super::program).
pub fn forward_program(setup: &Setup, coefficients: &[Poly], a_start: usize) -> Option<Program> {
    let bias = Terms {
        velocity: true,
        acceleration: false,
        gravity: true,
    };
    smallest_program(setup, coefficients, a_start, true, |engine| {
        let mut outs = mass_outputs(engine, setup);
        outs.extend(torques(engine, setup, bias));
        outs
    })
}

/// The composite bodies of the arm: the rotations and offsets of a forward pass
/// without velocity, acceleration or gravity (the only parts used), and each link's
/// own body.
fn composite_bodies<'a, 'b>(engine: &'a mut Engine<'b>, setup: &Setup) -> CompositeBodies<'a, 'b> {
    let none = Terms {
        velocity: false,
        acceleration: false,
        gravity: false,
    };
    let links = forward_pass(
        engine,
        &setup.joints,
        &setup.gravity,
        setup.convention,
        none,
    );
    let rotation: Vec<[[Id; 3]; 3]> = links
        .iter()
        .map(|l| {
            std::array::from_fn(|a| {
                std::array::from_fn(|b| parameter_free(engine, &l.rotation[a][b]))
            })
        })
        .collect();
    let offset = links.iter().map(|l| l.offset.clone()).collect();
    let own = setup.joints.iter().map(|j| own_body(engine, j)).collect();
    CompositeBodies {
        engine,
        convention: setup.convention,
        rotation,
        offset,
        own,
        memo: HashMap::default(),
        source_memo: HashMap::default(),
    }
}

/// The N² entries of M by composite rigid bodies, in `engine`'s graph.
fn mass_outputs(engine: &mut Engine, setup: &Setup) -> Vec<Id> {
    let kinds: Vec<JointKind> = setup.joints.iter().map(|j| j.kind).collect();
    let n = kinds.len();
    let mut bodies = composite_bodies(engine, setup);
    let rotors: Vec<Option<Graded>> = setup
        .joints
        .iter()
        .map(|j| j.rotor.as_ref().map(|p| bodies.engine.lift(p)))
        .collect();
    let unit = bodies.engine.unit_monomial();
    let mut m = vec![ZERO; n * n];
    for j in 0..n {
        let mut column = Column {
            bodies: &mut bodies,
            kinds: &kinds,
            j,
            memo: HashMap::default(),
        };
        for k in (0..=j).rev() {
            let (f, nn) = column.wrench(k, &unit);
            let u = axis(setup.convention, &column.bodies.rotation[k]);
            let g = &mut column.bodies.engine.graph;
            let mut e = match kinds[k] {
                JointKind::Revolute => dot(g, &u, &nn),
                JointKind::Prismatic => dot(g, &u, &f),
            };
            if k == j {
                if let Some(rotor) = &rotors[j] {
                    let x = column.bodies.engine.apply_shifted(&unit, rotor);
                    e = column.bodies.engine.graph.add(e, x);
                }
            }
            m[k * n + j] = e;
            m[j * n + k] = e;
        }
    }
    m
}
