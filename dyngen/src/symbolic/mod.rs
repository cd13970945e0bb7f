//! The build-time engine: from a [`spec::RobotSpec`] to closed-form M, C, g and the
//! dynamic coefficients, with Symbolica. Only `dyngen-macros` (a host dependency)
//! enables this; generated code never needs it.
//!
//! Steps, one module each: [`setup`] (variables, exact angles) → [`kinematics`]
//! (moving frames) → [`lagrange`] (T, U, M, g, Christoffel C) with [`ring`]'s
//! trigonometric reduction after every product → [`regroup`] (dynamic coefficients)
//! → [`newton_euler`] (the functions' programs in the coefficients; [`optimize`] for the
//! expanded forms) → `verify` (every program and formula against [`crate::numeric`];
//! nothing unchecked is emitted) → [`emit`] (straight-line Rust; [`readable`] and
//! [`text`] write the formulas for people). `budget` bounds the steps. All Symbolica
//! work runs inside [`session::with_symbolica`].

mod budget;
pub mod emit;
pub mod kinematics;
pub mod lagrange;
pub mod newton_euler;
pub mod optimize;
pub mod placement;
pub mod readable;
pub mod regroup;
pub mod ring;
pub mod session;
pub mod setup;
pub mod text;
mod verify;
pub use crate::syntax::spec;
use budget::check;
pub use budget::Budget;

use crate::model::JointKind;
use ring::{Layout, Poly};
use setup::TailVar;
use spec::{Ratio, RobotSpec};

/// Why a derivation failed.
#[derive(Debug, Clone, PartialEq)]
pub enum DeriveError {
    /// The description is inconsistent (normally caught earlier by the macro).
    Invalid(String),
    /// A quantity outgrew the budget.
    TooLarge(String),
    /// The Symbolica session could not run.
    Session(String),
    /// What the derivation would emit disagrees with [`crate::numeric`] on the same
    /// robot (the build-time check): no code is emitted.
    Unverified(String),
}

impl std::fmt::Display for DeriveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            DeriveError::Invalid(m) => write!(f, "invalid model: {m}"),
            DeriveError::TooLarge(m) => write!(f, "derivation stopped: {m}"),
            DeriveError::Session(m) => write!(f, "{m}"),
            DeriveError::Unverified(m) => write!(f, "the build-time check failed: {m}"),
        }
    }
}

impl std::error::Error for DeriveError {}

/// A monomial term with an exact coefficient: `coeff · Π var^pow`.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// The coefficient.
    pub coeff: Ratio,
    /// (variable index, power), increasing variable index.
    pub vars: Vec<(usize, u16)>,
}

/// A polynomial as plain data (terms in Symbolica's deterministic order).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PolyData {
    /// The terms.
    pub terms: Vec<Term>,
}

/// The result of a derivation, as plain data (no Symbolica types).
#[derive(Clone, Debug)]
pub struct Derivation {
    /// The description it came from.
    pub spec: RobotSpec,
    /// Joint kinds.
    pub kinds: Vec<JointKind>,
    /// User parameters in order (fields of the parameter struct).
    pub params: Vec<String>,
    /// Stage-1 tail variables (what the coefficient definitions are written in).
    pub tail: Vec<TailVar>,
    /// a_k in the tail variables (variable index = position in `tail`).
    pub coefficients: Vec<PolyData>,
    /// M(q), row-major; variables: see [`Derivation::var_name`].
    pub mass: Vec<PolyData>,
    /// C(q, q̇), row-major.
    pub coriolis: Vec<PolyData>,
    /// C(q, q̇) q̇.
    pub coriolis_vector: Vec<PolyData>,
    /// g(q).
    pub gravity: Vec<PolyData>,
    /// Joint friction F_v q̇ + F_c sign(q̇) (zero entries where not modelled).
    pub friction: Vec<PolyData>,
    /// τ = M q̈ + C q̇ + g + friction, linear in a: the regressor's source.
    pub tau: Vec<PolyData>,
    /// Kinetic energy ½ q̇ᵀ M q̇.
    pub kinetic: PolyData,
    /// Potential energy U (up to a constant: q-independent terms dropped).
    pub potential: PolyData,
    /// How many of the coefficients enter τ (the rest only enter U).
    pub k_dynamics: usize,
    /// Wall time of the derivation itself (inside the Symbolica session), seconds.
    pub seconds: f64,
    /// Optimised straight-line programs, one per generated function.
    pub programs: Programs,
}

/// The optimised programs of the generated functions (outputs in row-major order).
#[derive(Clone, Debug, Default)]
pub struct Programs {
    /// M(q): N² outputs.
    pub mass: optimize::Program,
    /// C(q, q̇): N² outputs.
    pub coriolis: optimize::Program,
    /// C q̇: N outputs.
    pub coriolis_vector: optimize::Program,
    /// g(q): N outputs.
    pub gravity: optimize::Program,
    /// C q̇ + g: N outputs.
    pub nonlinear_effects: optimize::Program,
    /// τ without friction. When `inverse_dynamics_direct` is false (the expanded
    /// form), the outputs are M's upper triangle (row-major), then C q̇, then g, and
    /// τ_i = Σ_j M_ij q̈_j + c_i + g_i is assembled by `emit`; when true (the
    /// customised Newton–Euler form of [`newton_euler`]), the outputs are τ_1 … τ_N.
    /// Friction is added by `emit` in both cases.
    pub inverse_dynamics: optimize::Program,
    /// Whether `inverse_dynamics` outputs τ directly.
    pub inverse_dynamics_direct: bool,
    /// The regressor Y without friction (N·K outputs, row-major), in the
    /// Newton–Euler form; `None` where that form does not apply.
    pub regressor: Option<optimize::Program>,
    /// M (N² outputs, row-major) then C q̇ + g (N outputs) in one program, for forward
    /// dynamics; `None` where the Newton–Euler form does not apply or where it is no
    /// smaller than `mass` and `nonlinear_effects` apart.
    pub forward: Option<optimize::Program>,
    /// The derivative programs, where the description asks for them
    /// (`derivatives: true`).
    pub derivatives: Option<DerivativePrograms>,
}

/// The programs of the derivative functions (outputs row-major; entry (i, j) of a
/// Jacobian is ∂y_i/∂x_j).
#[derive(Clone, Debug, Default)]
pub struct DerivativePrograms {
    /// ∂τ/∂q (N² outputs), ∂τ/∂q̇ (N²), then τ (N), all without friction.
    pub inverse: optimize::Program,
    /// ∂g/∂q (N² outputs), symmetric.
    pub gravity: optimize::Program,
}

impl Derivation {
    /// Number of joints.
    pub fn n(&self) -> usize {
        self.kinds.len()
    }
    /// Number of dynamic coefficients.
    pub fn k(&self) -> usize {
        self.coefficients.len()
    }
    /// Index of a₁ among the stage-2 variables.
    pub fn a_start(&self) -> usize {
        ring::GROUPS.len() * self.n()
    }
    /// Joint `j`'s offset absorbed into its angle (radians): its s_j, c_j are sin and
    /// cos of q_j + offset ([`setup::absorbed_offset`]); `None` for the other joints.
    pub fn absorbed_offset(&self, j: usize) -> Option<f64> {
        setup::absorbed_offset(&self.spec, j)
    }
    /// Name of a stage-2 variable: s1…, c1…, q1…, qd1…, qdd1…, sg1… (sign of q̇), a1….
    pub fn var_name(&self, v: usize) -> String {
        let n = self.n();
        if v >= self.a_start() {
            return format!("a{}", v - self.a_start() + 1);
        }
        format!("{}{}", ring::GROUPS[v / n], v % n + 1)
    }
}

fn plain(p: &Poly) -> Result<PolyData, DeriveError> {
    let mut terms = Vec::with_capacity(p.nterms());
    for t in p {
        let coeff = ring::ratio_of(t.coefficient).ok_or_else(|| {
            DeriveError::TooLarge("a coefficient is outside the range of f64 and i128".into())
        })?;
        let vars = t
            .exponents
            .iter()
            .enumerate()
            .filter(|(_, e)| **e > 0)
            .map(|(i, e)| (i, *e))
            .collect();
        terms.push(Term { coeff, vars });
    }
    Ok(PolyData { terms })
}

/// Derives the model, serialised through [`session::with_symbolica_for`] and bounded
/// by `budget`.
pub fn derive(spec: &RobotSpec, budget: Budget) -> Result<Derivation, DeriveError> {
    use std::time::Duration;
    let owned = spec.clone();
    let progress = std::sync::Arc::new(std::sync::Mutex::new(String::new()));
    let report = progress.clone();
    let limit = Duration::try_from_secs_f64(budget.max_seconds).unwrap_or(Duration::MAX);
    let backstop = limit.saturating_add(Duration::from_secs(5).max(limit / 10));
    let out = session::with_symbolica_for(
        move || {
            budget::RUNNING.with(|r| *r.borrow_mut() = Some((std::time::Instant::now(), report)));
            derive_unlocked(&owned, budget)
        },
        Some(backstop),
    );
    let out = match out {
        Ok(result) => result,
        Err(session::SessionError::OutOfTime(_)) => {
            let last = progress.lock().map(|s| s.clone()).unwrap_or_default();
            Err(DeriveError::TooLarge(format!(
                "the time budget of {} s ran out {}; {}",
                budget.max_seconds,
                if last.is_empty() {
                    "before the kinetic energy was complete".to_string()
                } else {
                    format!("in the step after {last}")
                },
                budget::TIME_HINT
            )))
        }
        Err(e) => Err(DeriveError::Session(e.to_string())),
    };
    // A derivation that outgrew its budget says which constant angles made it large.
    out.map_err(|e| match e {
        DeriveError::TooLarge(m) => DeriveError::TooLarge(m + budget::snap_advice(spec).as_str()),
        e => e,
    })
}

/// The derivation itself, as the list of its steps. Must run inside the Symbolica
/// session.
fn derive_unlocked(spec: &RobotSpec, budget: Budget) -> Result<Derivation, DeriveError> {
    let start = std::time::Instant::now();
    let setup = setup::setup(spec)?;
    let l = &setup.layout;
    let timing = std::env::var_os("DYNGEN_TIMING").is_some();
    let step = std::cell::Cell::new(std::time::Instant::now());
    let lap = |what: &str| {
        if timing {
            eprintln!(
                "dyngen:   {what}: {:.3} s",
                step.get().elapsed().as_secs_f64()
            );
        }
        step.set(std::time::Instant::now());
    };
    // Stage 1, in the model's parameters: T and U, and from them M, g; friction.
    let lagrangian = lagrangian_terms(&setup, &budget, &lap)?;
    // The dynamic coefficients a_k; every entry linear in them (stage 2).
    let (rg, k_dynamics) = regrouped(l, lagrangian, &budget, &lap)?;
    let l2 = stage2_layout(l, rg.coefficients.len());
    let in_a = stage2_entries(&l2, &rg);
    let christoffel = christoffel_terms(&l2, &in_a, &budget, &lap)?;
    let coefficients = coefficient_definitions(l, &rg.coefficients)?;
    // The generated functions: Newton–Euler or expanded closed forms.
    let programs = emitted_programs(
        &setup,
        &l2,
        &rg.coefficients,
        k_dynamics,
        &in_a,
        &christoffel,
        &lap,
    )?;
    let all = |v: &[Poly]| v.iter().map(plain).collect::<Result<Vec<_>, _>>();
    let derivation = Derivation {
        spec: spec.clone(),
        kinds: l.kinds.clone(),
        params: spec.parameters(),
        tail: setup.tail.clone(),
        coefficients,
        mass: all(&in_a.mass)?,
        coriolis: all(&christoffel.coriolis)?,
        coriolis_vector: all(&christoffel.coriolis_vector)?,
        gravity: all(&in_a.gravity)?,
        friction: all(&in_a.friction)?,
        tau: all(&christoffel.tau)?,
        kinetic: plain(&christoffel.kinetic)?,
        potential: plain(&in_a.potential)?,
        k_dynamics,
        seconds: start.elapsed().as_secs_f64(),
        programs,
    };
    verify::verify(&derivation)?;
    lap("build-time check");
    Ok(derivation)
}

/// The terms of the Lagrangian formulation in the model's parameters (stage 1).
struct Lagrangian {
    /// M(q) = ∂²T/∂q̇², with the rotor inertias G² J_m on the diagonal; row-major.
    mass: Vec<Poly>,
    /// g(q) = ∂U/∂q.
    gravity: Vec<Poly>,
    /// Joint friction F_v q̇ + F_c sign(q̇).
    friction: Vec<Poly>,
    /// U up to a constant (its q-independent terms dropped).
    potential: Poly,
}

/// Moving frames, T and U, then M, g, friction and U in the stage-1 ring.
fn lagrangian_terms(
    setup: &setup::Setup,
    budget: &Budget,
    lap: &dyn Fn(&str),
) -> Result<Lagrangian, DeriveError> {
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
        potential: up_to_constant(l, &u),
    })
}

/// M = ∂²T/∂q̇², plus each joint's reflected rotor inertia G² J_m on its diagonal.
fn mass_with_rotors(l: &Layout, joints: &[setup::JointPolys], t: &Poly) -> Vec<Poly> {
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
fn friction(l: &Layout, joints: &[setup::JointPolys]) -> Vec<Poly> {
    joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let mut f = l.zero();
            if let Some(fv) = &j.viscous {
                f = &f + &(fv * &l.var(l.qd(i)));
            }
            if let Some(fc) = &j.coulomb {
                f = &f + &(fc * &l.var(l.sg(i)));
            }
            f
        })
        .collect()
}

/// U up to a constant: drop the terms that do not depend on q.
fn up_to_constant(l: &Layout, u: &Poly) -> Poly {
    let mut u_var = l.zero();
    for term in u {
        if term.exponents[..l.tail].iter().any(|e| *e > 0) {
            let mono = l
                .zero()
                .monomial(term.coefficient.clone(), term.exponents.to_vec());
            u_var = &u_var + &mono;
        }
    }
    u_var
}

/// The dynamic coefficients a_k ([`regroup`]) of M's upper triangle, g, friction and
/// U, and how many of them enter τ (those of U come after).
fn regrouped(
    l: &Layout,
    lagrangian: Lagrangian,
    budget: &Budget,
    lap: &dyn Fn(&str),
) -> Result<(regroup::Regrouped, usize), DeriveError> {
    let n = l.n;
    // Regroup over M's upper triangle, g, friction; then U (which may add
    // coefficients of its own, after those of τ).
    let mut entries = Vec::new();
    for j in 0..n {
        for k in j..n {
            entries.push(lagrangian.mass[j * n + k].clone());
        }
    }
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

/// The stage-2 ring: the configuration variables of `l`, then a₁…a_K.
fn stage2_layout(l: &Layout, k: usize) -> Layout {
    let a_names: Vec<String> = (1..=k).map(|k| format!("a{k}")).collect();
    Layout::new(&l.kinds, &a_names, &[], "s2")
}

/// M, g, friction and U linear in the dynamic coefficients a (stage 2).
struct LinearInA {
    /// M(q), row-major.
    mass: Vec<Poly>,
    /// g(q).
    gravity: Vec<Poly>,
    /// Joint friction.
    friction: Vec<Poly>,
    /// U up to a constant.
    potential: Poly,
}

/// The regrouped entries as stage-2 polynomials, M filled in from its upper triangle.
fn stage2_entries(l2: &Layout, rg: &regroup::Regrouped) -> LinearInA {
    let n = l2.n;
    let mut mass = vec![l2.zero(); n * n];
    let mut idx = 0;
    for j in 0..n {
        for k in j..n {
            let e = regroup::to_stage2(l2, &rg.entries[idx]);
            mass[j * n + k] = e.clone();
            mass[k * n + j] = e;
            idx += 1;
        }
    }
    let gravity: Vec<Poly> = (0..n)
        .map(|j| regroup::to_stage2(l2, &rg.entries[idx + j]))
        .collect();
    idx += n;
    let friction: Vec<Poly> = (0..n)
        .map(|j| regroup::to_stage2(l2, &rg.entries[idx + j]))
        .collect();
    idx += n;
    let potential = regroup::to_stage2(l2, &rg.entries[idx]);
    LinearInA {
        mass,
        gravity,
        friction,
        potential,
    }
}

/// The terms in a that come from M by differentiation and products.
struct Christoffel {
    /// C(q, q̇) from the Christoffel symbols of M, row-major.
    coriolis: Vec<Poly>,
    /// c = C q̇.
    coriolis_vector: Vec<Poly>,
    /// τ = M q̈ + c + g + friction.
    tau: Vec<Poly>,
    /// T = ½ q̇ᵀ M q̇.
    kinetic: Poly,
}

/// C by Christoffel symbols, c = C q̇, τ and T in a, each checked against the budget.
fn christoffel_terms(
    l2: &Layout,
    in_a: &LinearInA,
    budget: &Budget,
    lap: &dyn Fn(&str),
) -> Result<Christoffel, DeriveError> {
    let n = l2.n;
    let coriolis = lagrange::christoffel_coriolis(l2, &in_a.mass);
    lap("Christoffel symbols");
    let coriolis_vector = coriolis_vector(l2, &coriolis, budget)?;
    for (i, p) in coriolis.iter().enumerate() {
        check(&format!("C_{}{}", i / n + 1, i % n + 1), p, budget)?;
    }
    let (tau, kinetic) = tau_and_kinetic(l2, in_a, &coriolis_vector, budget)?;
    lap("c, tau, T in a");
    Ok(Christoffel {
        coriolis,
        coriolis_vector,
        tau,
        kinetic,
    })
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
            e = &e + &(&coriolis[k * n + j] * &l2.var(l2.qd(j)));
        }
        check(&format!("c_{}", k + 1), &e, budget)?;
        cvec.push(e);
    }
    Ok(cvec)
}

/// τ_i = Σ_j M_ij q̈_j + c_i + g_i + friction_i, and T = ½ Σ_ij q̇_i M_ij q̇_j.
fn tau_and_kinetic(
    l2: &Layout,
    in_a: &LinearInA,
    cvec: &[Poly],
    budget: &Budget,
) -> Result<(Vec<Poly>, Poly), DeriveError> {
    let n = l2.n;
    let mass = &in_a.mass;
    let mut tau = Vec::new();
    let mut kinetic = l2.zero();
    for i in 0..n {
        let mut e = &(&cvec[i] + &in_a.gravity[i]) + &in_a.friction[i];
        for j in 0..n {
            e = &e + &(&mass[i * n + j] * &l2.var(l2.qdd(j)));
            kinetic = &kinetic + &(&(&mass[i * n + j] * &l2.var(l2.qd(i))) * &l2.var(l2.qd(j)));
        }
        check(&format!("tau_{}", i + 1), &e, budget)?;
        tau.push(e);
    }
    let kinetic = &kinetic * &l2.rational(1, 2);
    Ok((tau, kinetic))
}

/// The definitions of the a_k: tail-only polynomials; strip the configuration part.
fn coefficient_definitions(
    l: &Layout,
    coefficients: &[Poly],
) -> Result<Vec<PolyData>, DeriveError> {
    let mut out = Vec::new();
    for c in coefficients {
        let mut d = plain(c)?;
        for t in &mut d.terms {
            for v in &mut t.vars {
                v.0 -= l.tail;
            }
        }
        out.push(d);
    }
    Ok(out)
}

/// The programs of the generated functions, each in the customised Newton–Euler form
/// ([`newton_euler`]) or optimised from the expanded closed form, whichever is chosen.
fn emitted_programs(
    setup: &setup::Setup,
    l2: &Layout,
    coefficients: &[Poly],
    k_dynamics: usize,
    in_a: &LinearInA,
    christoffel: &Christoffel,
    lap: &dyn Fn(&str),
) -> Result<Programs, DeriveError> {
    let cvec = &christoffel.coriolis_vector;
    // τ, c and g also as customised Newton–Euler programs; the smaller form is emitted.
    let dyn_coefficients = &coefficients[..k_dynamics];
    let ne = newton_euler_terms(setup, dyn_coefficients, l2.tail);
    lap("Newton–Euler programs");
    let (inverse_dynamics, inverse_dynamics_direct) =
        inverse_dynamics_program(l2, ne.tau, in_a, cvec)?;
    let mass_program = mass_matrix_program(setup, l2, dyn_coefficients, &in_a.mass, lap)?;
    let coriolis_program = ne_or_expanded(
        l2,
        newton_euler::matrix_program(setup, dyn_coefficients, l2.tail, true),
        &christoffel.coriolis,
    )?;
    lap("C program");
    let forward = newton_euler::forward_program(setup, dyn_coefficients, l2.tail);
    lap("M and C q̇ + g program");
    let nonlinear_effects = match ne.nonlinear_effects {
        Some(p) => p,
        None => {
            let sums: Vec<Poly> = cvec.iter().zip(&in_a.gravity).map(|(c, g)| c + g).collect();
            optimize::program(l2, &sums)?
        }
    };
    // The joint program only where it saves operations over the two apart.
    let forward = forward.filter(|f| f.size() < mass_program.size() + nonlinear_effects.size());
    let programs = Programs {
        mass: mass_program,
        coriolis: coriolis_program,
        // The Newton–Euler C q̇ is always far smaller (Stanford: 523 against 2096
        // operations); the expanded one is built only when Newton–Euler does not apply.
        coriolis_vector: match ne.coriolis_vector {
            Some(p) => p,
            None => optimize::program(l2, cvec)?,
        },
        gravity: smaller(optimize::program(l2, &in_a.gravity)?, ne.gravity),
        nonlinear_effects,
        inverse_dynamics,
        inverse_dynamics_direct,
        regressor: newton_euler::regressor_program(setup, dyn_coefficients, coefficients.len()),
        forward,
        derivatives: None,
    };
    lap("c, g programs");
    if !setup.derivatives {
        return Ok(programs);
    }
    let derivatives = derivative_programs(setup, l2, dyn_coefficients, in_a, cvec)?;
    lap("derivative programs");
    Ok(Programs {
        derivatives: Some(derivatives),
        ..programs
    })
}

/// ∂τ/∂(q, q̇) with τ, and ∂g/∂q: by differentiation of the Newton–Euler programs'
/// graphs ([`newton_euler::derivatives_program`]), or where that form does not apply (parameters inside sines and
/// cosines) from the expanded entries, differentiated and optimised.
fn derivative_programs(
    setup: &setup::Setup,
    l2: &Layout,
    dyn_coefficients: &[Poly],
    in_a: &LinearInA,
    cvec: &[Poly],
) -> Result<DerivativePrograms, DeriveError> {
    let n = l2.n;
    let inverse = match newton_euler::derivatives_program(setup, dyn_coefficients, l2.tail) {
        Some(p) => p,
        None => {
            // τ without friction = M q̈ + c + g, expanded.
            let tau: Vec<Poly> = (0..n)
                .map(|i| {
                    let mut e = &cvec[i] + &in_a.gravity[i];
                    for j in 0..n {
                        e = &e + &(&in_a.mass[i * n + j] * &l2.var(l2.qdd(j)));
                    }
                    e
                })
                .collect();
            let mut outs = Vec::with_capacity(2 * n * n + n);
            for t in &tau {
                outs.extend((0..n).map(|j| l2.d_dq(t, j)));
            }
            for t in &tau {
                outs.extend((0..n).map(|j| t.derivative(l2.qd(j))));
            }
            outs.extend(tau);
            optimize::program(l2, &outs)?
        }
    };
    let hessian: Vec<Poly> = (0..n * n)
        .map(|k| l2.d_dq(&in_a.gravity[k / n], k % n))
        .collect();
    let gravity = ne_or_expanded(
        l2,
        newton_euler::gravity_derivative_program(setup, dyn_coefficients, l2.tail),
        &hessian,
    )?;
    Ok(DerivativePrograms { inverse, gravity })
}

/// τ, c = C q̇, g and c + g as customised Newton–Euler programs; `None` where that
/// form does not apply.
struct NewtonEulerTerms {
    tau: Option<optimize::Program>,
    coriolis_vector: Option<optimize::Program>,
    gravity: Option<optimize::Program>,
    nonlinear_effects: Option<optimize::Program>,
}

/// The recursive Newton–Euler programs of τ, c, g and c + g (velocity, acceleration
/// and gravity terms selected), in the dynamic coefficients.
fn newton_euler_terms(
    setup: &setup::Setup,
    dyn_coefficients: &[Poly],
    a_start: usize,
) -> NewtonEulerTerms {
    let ne = |velocity, acceleration, gravity| {
        let terms = newton_euler::Terms {
            velocity,
            acceleration,
            gravity,
        };
        newton_euler::program(setup, dyn_coefficients, a_start, terms)
    };
    NewtonEulerTerms {
        tau: ne(true, true, true),
        coriolis_vector: ne(true, false, false),
        gravity: ne(false, false, true),
        nonlinear_effects: ne(true, false, true),
    }
}

/// The Newton–Euler program where it has fewer operations than the expanded one.
fn smaller(expanded: optimize::Program, ne: Option<optimize::Program>) -> optimize::Program {
    match ne {
        Some(p) if p.size() < expanded.size() => p,
        _ => expanded,
    }
}

/// The Newton–Euler (or composite) program of a matrix, or the expanded one if smaller.
///
/// Symbolica's optimisation of an expanded matrix (M, C) is the slow part of the
/// build for large arms, and it never won where the Newton–Euler (or composite)
/// program is well under the expanded term count: optimised, the expanded C measured
/// 0.8–1.7 operations per term over the robots here (Stanford: 4,518 for 2,839
/// terms, against 1,500 for Newton–Euler; the 3R arm: 184 for 110 terms, against
/// 216, where the expanded form wins). So it is skipped when the other needs under
/// 0.6 operations per term (a choice of speed only: both programs are exact).
fn ne_or_expanded(
    l2: &Layout,
    ne: Option<optimize::Program>,
    expanded: &[Poly],
) -> Result<optimize::Program, DeriveError> {
    let terms: usize = expanded.iter().map(|p| p.nterms()).sum();
    match ne {
        Some(p) if 10 * p.size() < 6 * terms => Ok(p),
        ne => Ok(smaller(optimize::program(l2, expanded)?, ne)),
    }
}

/// Inverse dynamics without friction: the Newton–Euler τ (direct), else M's upper
/// triangle, c and g expanded, for `emit` to assemble τ = M q̈ + c + g.
fn inverse_dynamics_program(
    l2: &Layout,
    ne_tau: Option<optimize::Program>,
    in_a: &LinearInA,
    cvec: &[Poly],
) -> Result<(optimize::Program, bool), DeriveError> {
    let n = l2.n;
    Ok(match ne_tau {
        Some(p) => (p, true),
        None => {
            let mut parts = Vec::new();
            for i in 0..n {
                for j in i..n {
                    parts.push(in_a.mass[i * n + j].clone());
                }
            }
            parts.extend(cvec.iter().cloned());
            parts.extend(in_a.gravity.iter().cloned());
            (optimize::program(l2, &parts)?, false)
        }
    })
}

/// M by composite rigid bodies, as ∂τ/∂q̈ or expanded, whichever is smallest
/// (Stanford: 241 operations by composite bodies against 441).
fn mass_matrix_program(
    setup: &setup::Setup,
    l2: &Layout,
    dyn_coefficients: &[Poly],
    mass: &[Poly],
    lap: &dyn Fn(&str),
) -> Result<optimize::Program, DeriveError> {
    let composite = newton_euler::mass_program(setup, dyn_coefficients, l2.tail);
    lap("M by composite rigid bodies");
    let by_derivative = newton_euler::matrix_program(setup, dyn_coefficients, l2.tail, false);
    let ne_mass = match (composite, by_derivative) {
        (Some(x), Some(y)) => Some(smaller(x, Some(y))),
        (x, y) => x.or(y),
    };
    let mass_program = ne_or_expanded(l2, ne_mass, mass)?;
    lap("M program");
    Ok(mass_program)
}
