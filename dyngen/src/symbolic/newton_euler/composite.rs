//! M(q) by composite rigid bodies (CRBA) on the graded graph, under the functional L of
//! the parent module: the inertia of links i…N is built once per link, instead of once
//! per column as in ∂τ/∂q̈ (the unit-vector method), which grows as N² link terms.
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

use super::*;

/// (m, h_x, h_y, h_z, J_xx, J_yy, J_zz, J_xy, J_xz, J_yz).
type Body<T> = [T; 10];

/// J as a symmetric matrix index into the body's J entries.
const J_AT: [[usize; 3]; 3] = [[4, 7, 8], [7, 5, 9], [8, 9, 6]];

/// Where a body under a shift comes from.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Src {
    /// Standard DH: link i and its children, about O_i in frame i.
    Base(usize),
    /// Modified DH: the composite of links i…N rotated into frame i − 1, about O_i.
    Rotated(usize),
}

struct Crb<'a, 'b> {
    ne: &'a mut Ne<'b>,
    convention: Convention,
    /// ⁱ⁻¹R_i as nodes.
    r: Vec<[[Id; 3]; 3]>,
    offset: Vec<GV>,
    own: Vec<Body<G>>,
    /// The composite C_i under L_λ: standard DH about O_{i−1} in frame i, modified DH
    /// about O_i in frame i.
    memo: HashMap<(usize, Mono), Body<Id>>,
    src_memo: HashMap<(Src, Mono), Body<Id>>,
}

/// The single, unit-monomial part of a value that depends on no parameter; anything
/// else (a parameter inside a rotation) marks the variant as unusable.
fn grade0(ne: &mut Ne, x: &G) -> Id {
    let unit = ne.zero_mono();
    if x.keys().any(|m| *m != unit) {
        ne.g.overflow = true;
    }
    x.get(&unit).copied().unwrap_or(ZERO)
}

/// Link i's own body about its frame's origin: (m, m c, I_c + m(|c|²1 − c cᵀ)).
fn own_body(ne: &mut Ne, j: &JointPolys) -> Body<G> {
    let m = ne.lift(&j.mass);
    let c: GV = [ne.lift(&j.com[0]), ne.lift(&j.com[1]), ne.lift(&j.com[2])];
    let inertia: [G; 6] = std::array::from_fn(|k| ne.lift(&j.inertia[k]));
    let h: GV = [ne.gmul(&m, &c[0]), ne.gmul(&m, &c[1]), ne.gmul(&m, &c[2])];
    // m c_a c_b = h_a c_b.
    let p = |ne: &mut Ne, a: usize, b: usize| ne.gmul(&h[a], &c[b]);
    let mut body: Body<G> = Default::default();
    body[0] = m.clone();
    body[1..4].clone_from_slice(&h);
    for a in 0..3 {
        let (b, d) = ((a + 1) % 3, (a + 2) % 3);
        let pb = p(ne, b, b);
        let pd = p(ne, d, d);
        let s = ne.gadd(&pb, &pd);
        body[4 + a] = ne.gadd(&inertia[a], &s);
    }
    for (k, (a, b)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
        let pab = p(ne, a, b);
        body[7 + k] = ne.gsub(&inertia[3 + k], &pab);
    }
    body
}

impl Crb<'_, '_> {
    fn add_body(&mut self, x: &Body<Id>, y: &Body<Id>) -> Body<Id> {
        std::array::from_fn(|k| self.ne.g.add(x[k], y[k]))
    }

    /// Link i's own body under L_λ.
    fn own_at(&mut self, i: usize, lambda: &Mono) -> Body<Id> {
        let own = self.own[i].clone();
        std::array::from_fn(|k| self.ne.apply(lambda, &own[k]))
    }

    /// (m, R h, R J Rᵀ).
    fn rotate(&mut self, r: &[[Id; 3]; 3], b: &Body<Id>) -> Body<Id> {
        let g = &mut self.ne.g;
        let mut out = [ZERO; 10];
        out[0] = b[0];
        for a in 0..3 {
            out[1 + a] = dot(g, &r[a], &[b[1], b[2], b[3]]);
        }
        // T = R J, then (T Rᵀ)_ab = T_a · R_b.
        let t: [[Id; 3]; 3] = std::array::from_fn(|a| {
            std::array::from_fn(|d| {
                let col = [b[J_AT[0][d]], b[J_AT[1][d]], b[J_AT[2][d]]];
                dot(g, &r[a], &col)
            })
        });
        for (a, row) in J_AT.iter().enumerate() {
            for (b2, &k) in row.iter().enumerate() {
                if b2 >= a {
                    out[k] = dot(g, &t[a], &r[b2]);
                }
            }
        }
        out
    }

    /// The unshifted body a shift reads.
    fn source(&mut self, s: Src, lambda: &Mono) -> Body<Id> {
        let key = (s, lambda.clone());
        if let Some(b) = self.src_memo.get(&key) {
            return *b;
        }
        let b = match s {
            Src::Base(i) => {
                let mut b = self.own_at(i, lambda);
                if i + 1 < self.own.len() {
                    let child = self.composite(i + 1, lambda);
                    let r = self.r[i + 1];
                    let rc = self.rotate(&r, &child);
                    b = self.add_body(&b, &rc);
                }
                b
            }
            Src::Rotated(i) => {
                let child = self.composite(i, lambda);
                let r = self.r[i];
                self.rotate(&r, &child)
            }
        };
        self.src_memo.insert(key, b);
        b
    }

    /// The body of `s` under L_λ seen from the point −r (r graded).
    fn shifted(&mut self, s: Src, r: &GV, lambda: &Mono) -> Body<Id> {
        let mut out = self.source(s, lambda);
        // Terms in h: 2(r·h)1 − r hᵀ − h rᵀ; and m r in h.
        for (rho, rv) in &by_monomial(r) {
            let b = self.source(s, &mono_add(lambda, rho));
            let g = &mut self.ne.g;
            for a in 0..3 {
                let t = g.mul(rv[a], b[0]);
                out[1 + a] = g.add(out[1 + a], t);
            }
            for a in 0..3 {
                // Diagonal: 2 Σ_{c≠a} r_c h_c.
                for c in [(a + 1) % 3, (a + 2) % 3] {
                    let t = g.mul(rv[c], b[1 + c]);
                    let two = g.add(t, t);
                    out[4 + a] = g.add(out[4 + a], two);
                }
            }
            for (k, (a, c)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
                let x = g.mul(rv[a], b[1 + c]);
                let y = g.mul(b[1 + a], rv[c]);
                let s = g.add(x, y);
                out[7 + k] = g.sub(out[7 + k], s);
            }
        }
        // m(|r|²1 − r rᵀ), graded by μ = ρσ.
        let prod = |ne: &mut Ne, a: usize, c: usize| ne.gmul(&r[a], &r[c]);
        let mut k_terms: Vec<(usize, G, bool)> = Vec::new();
        for a in 0..3 {
            let (b2, d) = ((a + 1) % 3, (a + 2) % 3);
            let x = prod(self.ne, b2, b2);
            let y = prod(self.ne, d, d);
            k_terms.push((4 + a, self.ne.gadd(&x, &y), true));
        }
        for (k, (a, c)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
            k_terms.push((7 + k, prod(self.ne, a, c), false));
        }
        for (slot, kg, plus) in k_terms {
            for (mu, x) in kg {
                let m = self.source(s, &mono_add(lambda, &mu))[0];
                let g = &mut self.ne.g;
                let t = g.mul(x, m);
                out[slot] = if plus {
                    g.add(out[slot], t)
                } else {
                    g.sub(out[slot], t)
                };
            }
        }
        out
    }

    /// C_i under L_λ.
    fn composite(&mut self, i: usize, lambda: &Mono) -> Body<Id> {
        if let Some(b) = self.memo.get(&(i, lambda.clone())) {
            return *b;
        }
        if !self.ne.useful(lambda) {
            return [ZERO; 10];
        }
        let b = match self.convention {
            Convention::Standard => {
                let r = self.offset[i].clone();
                self.shifted(Src::Base(i), &r, lambda)
            }
            Convention::Modified | Convention::General => {
                let mut b = self.own_at(i, lambda);
                if i + 1 < self.own.len() {
                    let p = self.offset[i + 1].clone();
                    let c = self.shifted(Src::Rotated(i + 1), &p, lambda);
                    b = self.add_body(&b, &c);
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

fn cross(g: &mut Graph, a: &[Id; 3], b: &[Id; 3]) -> [Id; 3] {
    std::array::from_fn(|k| {
        let (i, j) = ((k + 1) % 3, (k + 2) % 3);
        let p = g.mul(a[i], b[j]);
        let q = g.mul(a[j], b[i]);
        g.sub(p, q)
    })
}

fn dot(g: &mut Graph, a: &[Id; 3], b: &[Id; 3]) -> Id {
    let mut acc = ZERO;
    for k in 0..3 {
        let t = g.mul(a[k], b[k]);
        acc = g.add(acc, t);
    }
    acc
}

/// The wrench of column j at level k under L_λ (no link terms below j).
struct Column<'c, 'a, 'b> {
    crb: &'c mut Crb<'a, 'b>,
    kinds: &'c [JointKind],
    j: usize,
    memo: HashMap<(usize, Mono), Wrench>,
}

impl Column<'_, '_, '_> {
    fn wrench(&mut self, k: usize, lambda: &Mono) -> Wrench {
        if let Some(w) = self.memo.get(&(k, lambda.clone())) {
            return *w;
        }
        if !self.crb.ne.useful(lambda) {
            return ([ZERO; 3], [ZERO; 3]);
        }
        let conv = self.crb.convention;
        let w = if k == self.j {
            let b = self.crb.composite(k, lambda);
            let u = axis(conv, &self.crb.r[k]);
            let h = [b[1], b[2], b[3]];
            let g = &mut self.crb.ne.g;
            match self.kinds[k] {
                JointKind::Revolute => {
                    let f = cross(g, &u, &h);
                    let n = std::array::from_fn(|a| {
                        let row = [b[J_AT[a][0]], b[J_AT[a][1]], b[J_AT[a][2]]];
                        dot(g, &row, &u)
                    });
                    (f, n)
                }
                JointKind::Prismatic => {
                    let f = std::array::from_fn(|a| g.mul(b[0], u[a]));
                    (f, cross(g, &h, &u))
                }
            }
        } else {
            let (cf, cn) = self.wrench(k + 1, lambda);
            let r = self.crb.r[k + 1];
            let g = &mut self.crb.ne.g;
            let f: [Id; 3] = std::array::from_fn(|a| dot(g, &r[a], &cf));
            let mut n: [Id; 3] = std::array::from_fn(|a| dot(g, &r[a], &cn));
            // Standard DH: + r_k × f_k (to O_{k−1}); modified: + p_{k+1} × f_k.
            let offset = match conv {
                Convention::Standard => &self.crb.offset[k],
                Convention::Modified | Convention::General => &self.crb.offset[k + 1],
            };
            for (rho, rv) in by_monomial(offset) {
                let fr = if rho.iter().all(|e| *e == 0) {
                    f
                } else {
                    self.wrench(k, &mono_add(lambda, &rho)).0
                };
                let g = &mut self.crb.ne.g;
                let t = cross(g, &rv, &fr);
                for a in 0..3 {
                    n[a] = g.add(n[a], t[a]);
                }
            }
            (f, n)
        };
        self.memo.insert((k, lambda.clone()), w);
        w
    }
}

/// M(q) (N² outputs, row-major) by composite rigid bodies; `None` as for
/// [`program`](super::program).
pub fn mass_program(setup: &Setup, coefficients: &[Poly], a_start: usize) -> Option<Program> {
    smallest(setup, coefficients, a_start, true, |ne| {
        mass_outputs(ne, setup)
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
    smallest(setup, coefficients, a_start, true, |ne| {
        let mut outs = mass_outputs(ne, setup);
        let links = forward(ne, &setup.joints, &setup.gravity, setup.convention, bias);
        outs.extend(taus(ne, &links, setup.convention));
        outs
    })
}

/// The N² entries of M by composite rigid bodies, in `ne`'s graph.
fn mass_outputs(ne: &mut Ne, setup: &Setup) -> Vec<Id> {
    let none = Terms {
        velocity: false,
        acceleration: false,
        gravity: false,
    };
    let kinds: Vec<JointKind> = setup.joints.iter().map(|j| j.kind).collect();
    // The forward pass without velocity, acceleration or gravity: only the rotations
    // and offsets are used.
    let links = forward(ne, &setup.joints, &setup.gravity, setup.convention, none);
    let n = links.len();
    let r: Vec<[[Id; 3]; 3]> = links
        .iter()
        .map(|l| std::array::from_fn(|a| std::array::from_fn(|b| grade0(ne, &l.r[a][b]))))
        .collect();
    let offset = links.iter().map(|l| l.offset.clone()).collect();
    let own = setup.joints.iter().map(|j| own_body(ne, j)).collect();
    let rotors: Vec<Option<G>> = setup
        .joints
        .iter()
        .map(|j| j.rotor.as_ref().map(|p| ne.lift(p)))
        .collect();
    let mut crb = Crb {
        ne,
        convention: setup.convention,
        r,
        offset,
        own,
        memo: HashMap::default(),
        src_memo: HashMap::default(),
    };
    let unit = crb.ne.zero_mono();
    let mut m = vec![ZERO; n * n];
    for j in 0..n {
        let mut col = Column {
            crb: &mut crb,
            kinds: &kinds,
            j,
            memo: HashMap::default(),
        };
        for k in (0..=j).rev() {
            let (f, nn) = col.wrench(k, &unit);
            let u = axis(setup.convention, &col.crb.r[k]);
            let g = &mut col.crb.ne.g;
            let mut e = match kinds[k] {
                JointKind::Revolute => dot(g, &u, &nn),
                JointKind::Prismatic => dot(g, &u, &f),
            };
            if k == j {
                if let Some(jr) = &rotors[j] {
                    let x = col.crb.ne.apply(&unit, jr);
                    e = col.crb.ne.g.add(e, x);
                }
            }
            m[k * n + j] = e;
            m[j * n + k] = e;
        }
    }
    m
}
