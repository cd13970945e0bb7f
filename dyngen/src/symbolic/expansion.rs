//! The expanded closed forms, from the setup's polynomials: M, g, friction and U in
//! the model's parameters (stage 1); regrouped into the dynamic coefficients a
//! ([`regroup`]); then, linear in a (stage 2), C by Christoffel symbols, c = C q̇,
//! τ = M q̈ + c + g + friction and T = ½ q̇ᵀ M q̇.
//!
//! The reduction modulo s_i² + c_i² − 1 ([`Layout::reduce`], in [`lagrange`]) keeps
//! equal quantities equal polynomials; [`check`] bounds each large one by the
//! [`Budget`].

use super::budget::{check, Budget};
use super::ring::{Layout, Poly};
use super::setup::{JointPolys, Setup};
use super::timing::lap;
use super::{kinematics, lagrange, regroup, DeriveError};

/// The terms of the Lagrangian formulation in the model's parameters (stage 1).
pub struct Lagrangian {
    /// M(q) = ∂²T/∂q̇², with the rotor inertias G² J_m on the diagonal; row-major.
    pub mass: Vec<Poly>,
    /// g(q) = ∂U/∂q.
    pub gravity: Vec<Poly>,
    /// Joint friction F_v q̇ + F_c sign(q̇).
    pub friction: Vec<Poly>,
    /// U up to a constant (its q-independent terms dropped).
    pub potential: Poly,
}

/// Moving frames, T and U, then M, g, friction and U in the stage-1 ring.
pub fn lagrangian(setup: &Setup, budget: &Budget) -> Result<Lagrangian, DeriveError> {
    let l = &setup.layout;
    let motion = kinematics::moving_frames(l, &setup.joints, setup.convention);
    lap("moving frames");
    let t = lagrange::kinetic_energy(l, &setup.joints, &motion);
    lap("kinetic energy");
    check("the kinetic energy", &t, budget)?;
    let u = lagrange::potential_energy(l, &setup.joints, &motion, &setup.gravity);
    Ok(Lagrangian {
        mass: mass_with_rotors(l, &setup.joints, &t),
        gravity: lagrange::gravity(l, &u),
        friction: friction(l, &setup.joints),
        potential: l.joint_terms(&u),
    })
}

/// M = ∂²T/∂q̇², plus each joint's reflected rotor inertia G² J_m on its diagonal.
fn mass_with_rotors(l: &Layout, joints: &[JointPolys], t: &Poly) -> Vec<Poly> {
    let n = l.n;
    let mut m1 = lagrange::mass_matrix(l, t);
    for (i, j) in joints.iter().enumerate() {
        if let Some(jr) = &j.rotor {
            m1[i * n + i] = &m1[i * n + i] + jr;
        }
    }
    m1
}

/// Joint friction F_v q̇_i + F_c sign(q̇_i), zero where not modelled.
fn friction(l: &Layout, joints: &[JointPolys]) -> Vec<Poly> {
    joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let mut f = l.zero();
            if let Some(fv) = &j.viscous {
                f = &f + &(fv * &l.var(l.velocity_index(i)));
            }
            if let Some(fc) = &j.coulomb {
                f = &f + &(fc * &l.var(l.velocity_sign_index(i)));
            }
            f
        })
        .collect()
}

/// The entries M_jk with j ≤ k of a row-major N×N matrix, row by row.
fn upper_triangle(n: usize, m: &[Poly]) -> impl Iterator<Item = &Poly> {
    (0..n).flat_map(move |j| (j..n).map(move |k| &m[j * n + k]))
}

/// The dynamic coefficients a_k ([`regroup`]) of M's upper triangle, g, friction and
/// U, and how many of them enter τ (those of U come after).
pub fn regrouped(
    l: &Layout,
    lagrangian: Lagrangian,
    budget: &Budget,
) -> Result<(regroup::Regrouped, usize), DeriveError> {
    // Regroup over M's upper triangle, g, friction; then U (which may add
    // coefficients of its own, after those of τ). [`in_coefficients`] reads the
    // entries back in this order.
    let mut entries: Vec<Poly> = upper_triangle(l.n, &lagrangian.mass).cloned().collect();
    entries.extend(lagrangian.gravity);
    entries.extend(lagrangian.friction);
    let n_dyn_entries = entries.len();
    entries.push(lagrangian.potential);
    lap("M, g, U");
    let rg = regroup::regroup(l, &entries, budget.max_coefficients)?;
    lap("regrouping");
    let k_dynamics = rg.entries[..n_dyn_entries]
        .iter()
        .flat_map(|e| e.iter().flat_map(|(_, lam)| lam.keys().copied()))
        .max()
        .map(|k| k + 1)
        .unwrap_or(0);
    Ok((rg, k_dynamics))
}

/// The expanded closed forms, linear in the dynamic coefficients a (stage 2).
pub struct Expanded {
    /// M(q), row-major.
    pub mass: Vec<Poly>,
    /// g(q).
    pub gravity: Vec<Poly>,
    /// Joint friction.
    pub friction: Vec<Poly>,
    /// U up to a constant.
    pub potential: Poly,
    /// C(q, q̇) from the Christoffel symbols of M, row-major.
    pub coriolis: Vec<Poly>,
    /// c = C q̇.
    pub coriolis_vector: Vec<Poly>,
    /// τ = M q̈ + c + g + friction.
    pub tau: Vec<Poly>,
    /// T = ½ q̇ᵀ M q̇.
    pub kinetic: Poly,
}

/// M, g, friction and U as regrouped, in the stage-2 ring `l2`
/// ([`Layout::in_coefficients`]); from M, C by Christoffel symbols, c = C q̇, τ and T,
/// each checked against the budget.
pub fn in_coefficients(
    l2: &Layout,
    rg: &regroup::Regrouped,
    budget: &Budget,
) -> Result<Expanded, DeriveError> {
    let n = l2.n;
    let entries = Stage2Entries::new(l2, rg);
    let coriolis = lagrange::christoffel_coriolis(l2, &entries.mass);
    lap("Christoffel symbols");
    let coriolis_vector = coriolis_vector(l2, &coriolis, budget)?;
    for (i, p) in coriolis.iter().enumerate() {
        check(&format!("C_{}{}", i / n + 1, i % n + 1), p, budget)?;
    }
    let (tau, kinetic) = tau_and_kinetic(l2, &entries, &coriolis_vector, budget)?;
    lap("c, tau, T in a");
    let Stage2Entries {
        mass,
        gravity,
        friction,
        potential,
    } = entries;
    Ok(Expanded {
        mass,
        gravity,
        friction,
        potential,
        coriolis,
        coriolis_vector,
        tau,
        kinetic,
    })
}

/// M, g, friction and U linear in a: the regrouped entries in the stage-2 ring.
struct Stage2Entries {
    mass: Vec<Poly>,
    gravity: Vec<Poly>,
    friction: Vec<Poly>,
    potential: Poly,
}

impl Stage2Entries {
    /// The regrouped entries in the order [`regrouped`] gave them, M filled in from its
    /// upper triangle.
    fn new(l2: &Layout, rg: &regroup::Regrouped) -> Stage2Entries {
        let n = l2.n;
        let mut entries = rg.entries.iter().map(|e| regroup::to_stage2(l2, e));
        let mut mass = vec![l2.zero(); n * n];
        for j in 0..n {
            for k in j..n {
                let e = entries.next().expect("an entry of M");
                mass[j * n + k] = e.clone();
                mass[k * n + j] = e;
            }
        }
        let gravity: Vec<Poly> = entries.by_ref().take(n).collect();
        let friction: Vec<Poly> = entries.by_ref().take(n).collect();
        let potential = entries.next().expect("U");
        Stage2Entries {
            mass,
            gravity,
            friction,
            potential,
        }
    }
}

/// c_k = Σ_j C_kj q̇_j.
fn coriolis_vector(
    l2: &Layout,
    coriolis: &[Poly],
    budget: &Budget,
) -> Result<Vec<Poly>, DeriveError> {
    let n = l2.n;
    let mut cvec = Vec::new();
    for k in 0..n {
        let mut e = l2.zero();
        for j in 0..n {
            e = &e + &(&coriolis[k * n + j] * &l2.var(l2.velocity_index(j)));
        }
        check(&format!("c_{}", k + 1), &e, budget)?;
        cvec.push(e);
    }
    Ok(cvec)
}

/// τ_i = Σ_j M_ij q̈_j + c_i + g_i + friction_i, and T = ½ Σ_ij q̇_i M_ij q̇_j.
fn tau_and_kinetic(
    l2: &Layout,
    entries: &Stage2Entries,
    cvec: &[Poly],
    budget: &Budget,
) -> Result<(Vec<Poly>, Poly), DeriveError> {
    let n = l2.n;
    let mass = &entries.mass;
    let mut tau = Vec::new();
    let mut kinetic = l2.zero();
    for i in 0..n {
        let mut e = &(&cvec[i] + &entries.gravity[i]) + &entries.friction[i];
        for j in 0..n {
            e = &e + &(&mass[i * n + j] * &l2.var(l2.acceleration_index(j)));
            kinetic = &kinetic
                + &(&(&mass[i * n + j] * &l2.var(l2.velocity_index(i)))
                    * &l2.var(l2.velocity_index(j)));
        }
        check(&format!("tau_{}", i + 1), &e, budget)?;
        tau.push(e);
    }
    let kinetic = &kinetic * &l2.rational(1, 2);
    Ok((tau, kinetic))
}

impl Expanded {
    /// c + g, entry by entry.
    pub fn nonlinear_effects(&self) -> Vec<Poly> {
        self.coriolis_vector
            .iter()
            .zip(&self.gravity)
            .map(|(c, g)| c + g)
            .collect()
    }

    /// M's upper triangle (row-major), then c, then g: the parts of
    /// τ = M q̈ + c + g without friction.
    pub fn tau_parts(&self) -> Vec<Poly> {
        let n = self.gravity.len();
        let mut parts: Vec<Poly> = upper_triangle(n, &self.mass).cloned().collect();
        parts.extend(self.coriolis_vector.iter().cloned());
        parts.extend(self.gravity.iter().cloned());
        parts
    }

    /// ∂τ/∂q (N², row-major), ∂τ/∂q̇ (N²), then τ (N), of τ = M q̈ + c + g without
    /// friction.
    pub fn tau_jacobians(&self, l2: &Layout) -> Vec<Poly> {
        let n = l2.n;
        let tau: Vec<Poly> = (0..n)
            .map(|i| {
                let mut e = &self.coriolis_vector[i] + &self.gravity[i];
                for j in 0..n {
                    e = &e + &(&self.mass[i * n + j] * &l2.var(l2.acceleration_index(j)));
                }
                e
            })
            .collect();
        let mut outs = Vec::with_capacity(2 * n * n + n);
        for t in &tau {
            outs.extend((0..n).map(|j| l2.d_dq(t, j)));
        }
        for t in &tau {
            outs.extend((0..n).map(|j| t.derivative(l2.velocity_index(j))));
        }
        outs.extend(tau);
        outs
    }

    /// ∂g/∂q (N², row-major).
    pub fn gravity_jacobian(&self, l2: &Layout) -> Vec<Poly> {
        let n = l2.n;
        (0..n * n)
            .map(|k| l2.d_dq(&self.gravity[k / n], k % n))
            .collect()
    }
}
