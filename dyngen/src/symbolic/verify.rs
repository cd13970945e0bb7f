//! The build-time check: every program and polynomial a derivation emits, evaluated in
//! `f64` the way the generated code evaluates it, against [`crate::numeric`] (the
//! textbook recursions, which share no code with the derivation) on the same robot, at
//! a few states and parameter values. A disagreement is a [`DeriveError::Unverified`]
//! naming the quantity and the joint: code that has not passed is never emitted.
//!
//! The parameter values are the description's own where it has them (a URDF file's
//! inertias) and otherwise spread over [0.5, 1.5]; a second set moves each value by up
//! to ±25 %. States are points of a Kronecker sequence (fractional parts of multiples
//! of square roots of primes): deterministic, and generic for the polynomials involved.

use super::setup::TailVar;
use super::spec::{Elementary, Expr, JointSpec, RobotSpec};
use super::{Derivation, DeriveError, InverseDynamics, PolyData};
use crate::model::{self, JointKind, Link, Model};
use crate::numeric;

/// Largest error allowed, relative to the largest entry of the reference quantity
/// (Newton–Euler and the emitted programs both round at about 1e-16 of it; a lost digit
/// in a long cancellation shows as 1e-12, a wrong program as 1e-3 or more).
const TOLERANCE: f64 = 1e-9;

/// For the derivatives, compared with central differences of the reference (whose own
/// error is about 1e-9 of the scale with the step below).
const DERIVATIVE_TOLERANCE: f64 = 1e-5;

/// Checks what `d` would emit against [`crate::numeric`]; see the module docs.
pub(crate) fn verify(d: &Derivation) -> Result<(), DeriveError> {
    for set in 0..2 {
        let values = parameter_values(&d.spec, set);
        let value = |p: &str| {
            values
                .iter()
                .find(|(name, _)| name == p)
                .map_or(0.0, |(_, v)| *v)
        };
        let model = numeric_model(&d.spec, &value);
        let a = coefficient_values(d, &value);
        for k in 0..2 {
            let state = State::new(d, 2 * set + k + 1);
            let mut check = Check {
                d,
                model: &model,
                state: &state,
                vars: state.variables(d, &a),
                floor: 0.0,
                report: std::env::var_os("DYNGEN_TIMING").is_some(),
                first: k == 0,
            };
            check.all()?;
        }
    }
    Ok(())
}

/// The parameter values of set `set`: the description's defaults (else a spread in
/// [0.5, 1.5]), moved by up to ±25 % for `set` > 0.
fn parameter_values(spec: &RobotSpec, set: usize) -> Vec<(String, f64)> {
    spec.parameters()
        .into_iter()
        .enumerate()
        .map(|(i, p)| {
            let base = spec
                .defaults
                .iter()
                .find(|(name, _)| *name == p)
                .map_or_else(|| 0.5 + kronecker(i, 7), |(_, v)| *v);
            let scale = if set == 0 {
                1.0
            } else {
                0.75 + 0.5 * kronecker(i, 11 + set)
            };
            (p, base * scale)
        })
        .collect()
}

/// The fractional part of `k`·√p_j for the `j`-th prime p_j past the first few: a
/// well-spread, deterministic point in [0, 1).
fn kronecker(j: usize, k: usize) -> f64 {
    const PRIMES: [f64; 16] = [
        2.0, 3.0, 5.0, 7.0, 11.0, 13.0, 17.0, 19.0, 23.0, 29.0, 31.0, 37.0, 41.0, 43.0, 47.0, 53.0,
    ];
    let p = PRIMES[j % PRIMES.len()] + (j / PRIMES.len()) as f64 * 59.0;
    let x = (k as f64 + 0.5) * p.sqrt() + 0.1 * j as f64;
    x - x.floor()
}

/// One configuration: q, q̇ and q̈ of every joint.
struct State {
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
}

impl State {
    /// State `k`: revolute angles spread over (−π, π), prismatic positions over
    /// (−0.5, 0.5) m, rates and accelerations over (−1, 1).
    fn new(d: &Derivation, k: usize) -> State {
        let n = d.joint_count();
        let spread = |j: usize| 2.0 * kronecker(j, k) - 1.0;
        let q = (0..n)
            .map(|i| match d.kinds[i] {
                JointKind::Revolute => std::f64::consts::PI * spread(i),
                JointKind::Prismatic => 0.5 * spread(i),
            })
            .collect();
        State {
            q,
            qd: (0..n).map(|i| spread(n + i)).collect(),
            qdd: (0..n).map(|i| spread(2 * n + i)).collect(),
        }
    }

    /// The stage-2 variables as the generated code sets them: s_i, c_i of q_i (plus an
    /// absorbed offset), q_i, q̇_i, q̈_i, sign q̇_i, then a.
    fn variables(&self, d: &Derivation, a: &[f64]) -> Vec<f64> {
        let n = d.joint_count();
        let mut v = vec![0.0; d.a_start() + a.len()];
        for i in 0..n {
            let angle = self.q[i] + d.absorbed_offset(i).unwrap_or(0.0);
            v[i] = angle.sin();
            v[n + i] = angle.cos();
            v[2 * n + i] = self.q[i];
            v[3 * n + i] = self.qd[i];
            v[4 * n + i] = self.qdd[i];
            v[5 * n + i] = sign(self.qd[i]);
        }
        v[d.a_start()..].copy_from_slice(a);
        v
    }
}

fn sign(x: f64) -> f64 {
    if x == 0.0 {
        0.0
    } else {
        x.signum()
    }
}

/// The values of a₁ … a_K as `coefficients()` computes them: every term's exact
/// coefficient rounded to `f64`, the tail variables from the parameter values.
pub(super) fn coefficient_values(d: &Derivation, value: &dyn Fn(&str) -> f64) -> Vec<f64> {
    let tail: Vec<f64> = d
        .tail
        .iter()
        .map(|t| match t {
            TailVar::Param(p) => value(p),
            TailVar::Sin(e) => e.eval(value, 0.0).sin(),
            TailVar::Cos(e) => e.eval(value, 0.0).cos(),
            TailVar::Pi => std::f64::consts::PI,
        })
        .collect();
    d.coefficients.iter().map(|c| poly(c, &tail)).collect()
}

/// A plain polynomial at `vars` (its variable indices into `vars`).
fn poly(p: &PolyData, vars: &[f64]) -> f64 {
    p.terms
        .iter()
        .map(|t| {
            t.vars
                .iter()
                .fold(t.coeff.to_f64(), |acc, &(v, e)| match e {
                    1 => acc * vars[v],
                    e => acc * vars[v].powi(i32::from(e)),
                })
        })
        .sum()
}

/// The robot as a numeric [`Model`] at the given parameter values, as the generated
/// `model()` builds it.
pub(super) fn numeric_model(spec: &RobotSpec, value: &dyn Fn(&str) -> f64) -> Model {
    let ev = |e: &Expr| e.eval(value, 0.0);
    Model {
        links: spec.joints.iter().map(|j| link(j, &ev)).collect(),
        gravity: [
            ev(&spec.gravity[0]),
            ev(&spec.gravity[1]),
            ev(&spec.gravity[2]),
        ],
        convention: spec.convention,
        base: transforms(&spec.base, &ev),
        tool: transforms(&spec.tool, &ev),
    }
}

fn link(j: &JointSpec, ev: &dyn Fn(&Expr) -> f64) -> Link {
    let opt = |e: &Option<Expr>| e.as_ref().map_or(0.0, ev);
    Link {
        kind: j.kind,
        theta: ev(&j.theta),
        d: ev(&j.d),
        a: ev(&j.a),
        alpha: ev(&j.alpha),
        origin: transforms(&j.origin, ev),
        axis: j.axis,
        mass: ev(&j.mass),
        com: [ev(&j.com[0]), ev(&j.com[1]), ev(&j.com[2])],
        inertia: std::array::from_fn(|k| ev(&j.inertia[k])),
        viscous: opt(&j.viscous),
        coulomb: opt(&j.coulomb),
        rotor_inertia: opt(&j.rotor),
        limits: j.limits,
    }
}

fn transforms(ts: &[Elementary], ev: &dyn Fn(&Expr) -> f64) -> [[f64; 4]; 4] {
    let ts: Vec<model::Transform> = ts
        .iter()
        .map(|t| match t {
            Elementary::RotX(e) => model::Transform::RotX(ev(e)),
            Elementary::RotY(e) => model::Transform::RotY(ev(e)),
            Elementary::RotZ(e) => model::Transform::RotZ(ev(e)),
            Elementary::Trans(v) => model::Transform::Trans([ev(&v[0]), ev(&v[1]), ev(&v[2])]),
        })
        .collect();
    model::compose(&ts)
}

/// One state's comparisons.
struct Check<'a> {
    d: &'a Derivation,
    model: &'a Model,
    state: &'a State,
    /// The stage-2 variables at this state.
    vars: Vec<f64>,
    /// The smallest scale an error is measured against: 10⁻³ of the largest entry of
    /// M, g, C q̇ and τ here.
    floor: f64,
    /// `DYNGEN_TIMING` is set: each comparison's worst error goes to stderr.
    report: bool,
    /// The first state of a parameter set (where the largest closed forms are checked).
    first: bool,
}

/// The reference quantities of one state, from [`crate::numeric`].
struct Reference {
    mass: Vec<f64>,
    gravity: Vec<f64>,
    coriolis_vector: Vec<f64>,
    friction: Vec<f64>,
    /// τ without friction.
    tau: Vec<f64>,
}

impl Check<'_> {
    fn all(&mut self) -> Result<(), DeriveError> {
        let r = self.reference()?;
        self.floor = 1e-3
            * [&r.mass, &r.gravity, &r.coriolis_vector, &r.tau]
                .iter()
                .map(|x| largest(x))
                .fold(0.0, f64::max);
        let (d, n, v) = (self.d, self.d.joint_count(), &self.vars);
        let p = &d.programs;
        let nle: Vec<f64> = add(&r.coriolis_vector, &r.gravity);
        // The closed forms first: a disagreement there is in the coefficients.
        self.closed_forms(&r)?;
        self.compare("M(q)", &p.mass.eval(v), &r.mass)?;
        self.compare("g(q)", &p.gravity.eval(v), &r.gravity)?;
        self.compare("C(q, q̇) q̇", &p.coriolis_vector.eval(v), &r.coriolis_vector)?;
        self.compare("C(q, q̇) q̇ + g(q)", &p.nonlinear_effects.eval(v), &nle)?;
        let coriolis = p.coriolis.eval(v);
        self.compare(
            "C(q, q̇) (times q̇)",
            &mat_vec(&coriolis, &self.state.qd, n),
            &r.coriolis_vector,
        )?;
        self.compare("τ", &self.inverse_dynamics(), &r.tau)?;
        let friction: Vec<f64> = d.friction.iter().map(|f| poly(f, v)).collect();
        self.compare("the friction", &friction, &r.friction)?;
        if let Some(y) = &p.regressor {
            let y = y.eval(v);
            let a = &v[d.a_start()..];
            self.compare(
                "the regressor Y a",
                &mat_vec(&y, a, d.coefficient_count()),
                &r.tau,
            )?;
        }
        if let Some(f) = &p.forward {
            let out = f.eval(v);
            self.compare("M(q) (forward dynamics)", &out[..n * n], &r.mass)?;
            self.compare("C q̇ + g (forward dynamics)", &out[n * n..], &nle)?;
        }
        self.energies()?;
        if let Some(dp) = &p.derivatives {
            self.derivatives(&dp.inverse.eval(v), &dp.gravity.eval(v), &r)?;
        }
        Ok(())
    }

    /// The reference quantities at this state.
    fn reference(&self) -> Result<Reference, DeriveError> {
        let (m, s) = (self.model, self.state);
        let e = |e: numeric::NumericError| DeriveError::Invalid(format!("{e}"));
        let mass = numeric::mass_matrix(m, &s.q).map_err(e)?;
        let friction = numeric::friction(m, &s.qd).map_err(e)?;
        let tau = numeric::inverse_dynamics(m, &s.q, &s.qd, &s.qdd).map_err(e)?;
        Ok(Reference {
            mass: (0..self.d.joint_count() * self.d.joint_count())
                .map(|k| mass[(k / self.d.joint_count(), k % self.d.joint_count())])
                .collect(),
            gravity: numeric::gravity(m, &s.q).map_err(e)?,
            coriolis_vector: numeric::coriolis_vector(m, &s.q, &s.qd).map_err(e)?,
            tau: tau.iter().zip(&friction).map(|(t, f)| t - f).collect(),
            friction,
        })
    }

    /// τ without friction from the `inverse_dynamics` program: its outputs, or
    /// M q̈ + c + g assembled from M's upper triangle, c and g.
    fn inverse_dynamics(&self) -> Vec<f64> {
        let n = self.d.joint_count();
        let out = match &self.d.programs.inverse_dynamics {
            InverseDynamics::Direct(p) => return p.eval(&self.vars),
            InverseDynamics::Parts(p) => p.eval(&self.vars),
        };
        let upper = n * (n + 1) / 2;
        let entry = |i: usize, j: usize| {
            let (i, j) = if i <= j { (i, j) } else { (j, i) };
            out[i * n - i * (i + 1) / 2 + j]
        };
        (0..n)
            .map(|i| {
                (0..n).map(|j| entry(i, j) * self.state.qdd[j]).sum::<f64>()
                    + out[upper + i]
                    + out[upper + n + i]
            })
            .collect()
    }

    /// The expanded entries (the formulas, the monomial emitter, the regressor where
    /// Newton–Euler does not apply).
    fn closed_forms(&self, r: &Reference) -> Result<(), DeriveError> {
        let (d, v) = (self.d, &self.vars);
        let eval = |ps: &[PolyData]| ps.iter().map(|p| poly(p, v)).collect::<Vec<f64>>();
        self.compare("M(q) (closed form)", &eval(&d.mass), &r.mass)?;
        self.compare("g(q) (closed form)", &eval(&d.gravity), &r.gravity)?;
        if !self.first {
            // C q̇ and τ have the most terms; their programs are checked at every state.
            return Ok(());
        }
        self.compare(
            "C(q, q̇) q̇ (closed form)",
            &eval(&d.coriolis_vector),
            &r.coriolis_vector,
        )?;
        let tau_full: Vec<f64> = add(&r.tau, &r.friction);
        self.compare("τ (closed form)", &eval(&d.tau), &tau_full)
    }

    /// T = ½ q̇ᵀ M q̇ and the change of U between this state and another.
    fn energies(&self) -> Result<(), DeriveError> {
        let (d, m, s) = (self.d, self.model, self.state);
        let e = |e: numeric::NumericError| DeriveError::Invalid(format!("{e}"));
        let t = numeric::kinetic_energy(m, &s.q, &s.qd).map_err(e)?;
        self.compare("the kinetic energy", &[poly(&d.kinetic, &self.vars)], &[t])?;
        // Another configuration, for a difference of U (U is emitted up to a constant).
        let other = State {
            q: s.q.iter().map(|q| 0.5 - 0.7 * q).collect(),
            qd: s.qd.clone(),
            qdd: s.qdd.clone(),
        };
        let a = &self.vars[d.a_start()..];
        let u = |st: &State| -> Result<(f64, f64), DeriveError> {
            Ok((
                poly(&d.potential, &st.variables(d, a)),
                numeric::potential_energy(m, &st.q).map_err(e)?,
            ))
        };
        let ((u1, r1), (u2, r2)) = (u(s)?, u(&other)?);
        let scale = r1.abs().max(r2.abs());
        self.compare_scaled(
            "the potential energy",
            &[u1 - u2],
            &[r1 - r2],
            scale,
            TOLERANCE,
        )
    }

    /// ∂τ/∂q, ∂τ/∂q̇ (with τ) and ∂g/∂q against central differences of the reference.
    fn derivatives(
        &self,
        inverse: &[f64],
        gravity: &[f64],
        r: &Reference,
    ) -> Result<(), DeriveError> {
        let (n, m, s) = (self.d.joint_count(), self.model, self.state);
        let e = |e: numeric::NumericError| DeriveError::Invalid(format!("{e}"));
        let tau = |q: &[f64], qd: &[f64]| -> Result<Vec<f64>, DeriveError> {
            let t = numeric::inverse_dynamics(m, q, qd, &s.qdd).map_err(e)?;
            let f = numeric::friction(m, qd).map_err(e)?;
            Ok(t.iter().zip(&f).map(|(t, f)| t - f).collect())
        };
        let g = |q: &[f64]| numeric::gravity(m, q).map_err(e);
        let mut dtau_dq = vec![0.0; n * n];
        let mut dtau_dqd = vec![0.0; n * n];
        let mut dg_dq = vec![0.0; n * n];
        for j in 0..n {
            let h = 1e-6 * (1.0 + s.q[j].abs());
            let step = |x: &[f64], by: f64| {
                let mut x = x.to_vec();
                x[j] += by;
                x
            };
            let (tp, tm) = (tau(&step(&s.q, h), &s.qd)?, tau(&step(&s.q, -h), &s.qd)?);
            let (gp, gm) = (g(&step(&s.q, h))?, g(&step(&s.q, -h))?);
            let hd = 1e-6 * (1.0 + s.qd[j].abs());
            // Friction is left out, so τ is smooth in q̇ as well.
            let (vp, vm) = (tau(&s.q, &step(&s.qd, hd))?, tau(&s.q, &step(&s.qd, -hd))?);
            for i in 0..n {
                dtau_dq[i * n + j] = (tp[i] - tm[i]) / (2.0 * h);
                dg_dq[i * n + j] = (gp[i] - gm[i]) / (2.0 * h);
                dtau_dqd[i * n + j] = (vp[i] - vm[i]) / (2.0 * hd);
            }
        }
        // The derivatives' natural scale is τ's (per unit of q or q̇).
        let at = |x: &[f64]| largest(x).max(largest(&r.tau)).max(largest(&r.mass));
        let (nn, t) = (n * n, DERIVATIVE_TOLERANCE);
        self.compare_scaled("∂τ/∂q", &inverse[..nn], &dtau_dq, at(&dtau_dq), t)?;
        self.compare_scaled("∂τ/∂q̇", &inverse[nn..2 * nn], &dtau_dqd, at(&dtau_dqd), t)?;
        self.compare("τ (with its derivatives)", &inverse[2 * nn..], &r.tau)?;
        self.compare_scaled(
            "∂g/∂q",
            gravity,
            &dg_dq,
            at(&dg_dq).max(largest(&r.gravity)),
            t,
        )
    }

    /// `got` against `want` relative to `want`'s largest entry.
    fn compare(&self, what: &str, got: &[f64], want: &[f64]) -> Result<(), DeriveError> {
        self.compare_scaled(what, got, want, largest(want), TOLERANCE)
    }

    /// `got` against `want`, entry by entry, relative to `scale` (or absolutely where the
    /// reference is all but zero).
    fn compare_scaled(
        &self,
        what: &str,
        got: &[f64],
        want: &[f64],
        scale: f64,
        tolerance: f64,
    ) -> Result<(), DeriveError> {
        let n = self.d.joint_count();
        // A quantity that is all but zero here (g of a horizontal arm) is compared on
        // the scale of the state's other quantities.
        let scale = scale.max(self.floor).max(f64::MIN_POSITIVE);
        if self.report {
            let worst = got
                .iter()
                .zip(want)
                .map(|(g, w)| (g - w).abs() / scale)
                .fold(0.0, f64::max);
            eprintln!("dyngen:   check {what}: relative error {worst:.1e}");
        }
        for (i, (g, w)) in got.iter().zip(want).enumerate() {
            let err = (g - w).abs();
            if err <= tolerance * scale {
                continue;
            }
            let entry = match got.len() {
                1 => String::new(),
                l if l == n => format!(" at joint {} (row {})", i + 1, i + 1),
                l if l == n * n => format!(
                    " at entry ({}, {}) (joints {} and {})",
                    i / n + 1,
                    i % n + 1,
                    i / n + 1,
                    i % n + 1
                ),
                _ => format!(" at output {}", i + 1),
            };
            return Err(DeriveError::Unverified(format!(
                "{what} of the generated code disagrees with dyngen::numeric{entry}: {g:e} \
                 against {w:e} (relative error {:.1e}, tolerance {tolerance:.0e}) at q = {:?}; \
                 the code is not emitted. This is a bug in dyngen: please report it with the \
                 description",
                err / scale,
                self.state.q
            )));
        }
        Ok(())
    }
}

/// The largest magnitude among `x` (0 for none).
fn largest(x: &[f64]) -> f64 {
    x.iter().fold(0.0f64, |m, v| m.max(v.abs()))
}

fn add(x: &[f64], y: &[f64]) -> Vec<f64> {
    x.iter().zip(y).map(|(a, b)| a + b).collect()
}

/// A row-major r × `cols` matrix times a vector.
fn mat_vec(m: &[f64], x: &[f64], cols: usize) -> Vec<f64> {
    m.chunks(cols)
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::optimize::{Op, Program, Slot};
    use crate::symbolic::{derive, Budget};

    /// An RPR arm with a twist, an offset and friction: every kind of value slot.
    const ARM: &str = "
        robot Arm {
            gravity: [0, -g0, 0],
            joints: [
                revolute { theta: q1 + 0.3, d: d1, a: l1, alpha: 55deg, viscous: fv1 },
                prismatic { theta: 0, d: q2, a: 0, alpha: -90deg, coulomb: fc2 },
                revolute { theta: q3, d: 0, a: l3, alpha: 0, rotor: jm3 },
            ],
            links: [{}, {}, {}],
        }";

    fn derived() -> Derivation {
        let spec = crate::syntax::parse_str(ARM).expect("valid").spec;
        derive(&spec, Budget::default()).expect("derives and passes the check")
    }

    /// The first constant of a program, changed by one part in a thousand.
    fn nudge(p: &mut Program) {
        for ins in &mut p.instrs {
            let slots: Vec<&mut Slot> = match &mut ins.op {
                Op::Add(v) | Op::Mul(v) => v.iter_mut().collect(),
                Op::Sub(a, b) => vec![a, b],
                Op::Pow(a, _) | Op::Neg(a) | Op::Assign(a) => vec![a],
            };
            for s in slots {
                if let Slot::Const(c) = s {
                    *c *= 1.001;
                    return;
                }
            }
        }
        panic!("no constant in the program");
    }

    #[test]
    fn a_changed_program_or_coefficient_is_caught() {
        let d = derived();
        assert!(verify(&d).is_ok());
        let mut bad = d.clone();
        nudge(&mut bad.programs.gravity);
        let e = verify(&bad).expect_err("a wrong g(q)").to_string();
        assert!(e.contains("g(q)") && e.contains("at joint"), "{e}");
        let mut bad = d.clone();
        let t = &mut bad.coefficients[0].terms[0];
        t.coeff.num += t.coeff.den / 100 + 1;
        assert!(verify(&bad).is_err(), "a wrong a_1");
        let mut bad = d.clone();
        bad.programs.mass.instrs.pop();
        let e = verify(&bad).expect_err("a wrong M").to_string();
        assert!(e.contains("M(q)"), "{e}");
        let mut bad = d;
        bad.friction.swap(0, 1);
        let e = verify(&bad).expect_err("wrong friction").to_string();
        assert!(e.contains("friction"), "{e}");
    }

    #[test]
    fn states_and_values_are_spread_and_repeatable() {
        let d = derived();
        let (a, b) = (State::new(&d, 1), State::new(&d, 1));
        assert_eq!((a.q.clone(), a.qd.clone()), (b.q, b.qd));
        let c = State::new(&d, 2);
        assert!(a.q.iter().zip(&c.q).all(|(x, y)| x != y));
        assert!(a.q[1].abs() < 0.5 && a.q[0].abs() < std::f64::consts::PI);
        let v = parameter_values(&d.spec, 0);
        assert!(v.iter().all(|(_, x)| (0.5..1.5).contains(x)), "{v:?}");
        let w = parameter_values(&d.spec, 1);
        assert!(v
            .iter()
            .zip(&w)
            .all(|((_, x), (_, y))| x != y && (y / x - 1.0).abs() <= 0.25));
    }
}
