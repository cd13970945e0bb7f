//! The programs of the generated functions, from the setup and the coefficients'
//! definitions: τ and its parts, M and C as derivatives of τ, the derivatives of τ
//! and g, and the regressor, each the smallest of its variants.

use super::backward::joint_torques;
use super::engine::Engine;
use super::forward::forward_pass;
use super::graph::{Id, ONE, ZERO};
use super::hash::HashMap;
use super::lower::lower;
use super::variants::{smallest_form, smallest_program};
use crate::model::JointKind;
use crate::symbolic::optimize::Program;
use crate::symbolic::ring::Poly;
use crate::symbolic::setup::Setup;
use crate::syntax::spec::Ratio;

/// Which terms of τ = M q̈ + C q̇ + g + (rotor) to build.
#[derive(Clone, Copy, Debug)]
pub struct Terms {
    /// Velocity terms (C q̇).
    pub velocity: bool,
    /// Acceleration terms (M q̈, with rotor inertia).
    pub acceleration: bool,
    /// Gravity.
    pub gravity: bool,
}

impl Terms {
    /// Every term: τ.
    const ALL: Terms = Terms {
        velocity: true,
        acceleration: true,
        gravity: true,
    };
}

/// τ_1 … τ_N of the selected terms, by the forward then the backward pass.
pub(super) fn torques(engine: &mut Engine, setup: &Setup, terms: Terms) -> Vec<Id> {
    let links = forward_pass(
        engine,
        &setup.joints,
        &setup.gravity,
        setup.convention,
        terms,
    );
    joint_torques(engine, &links, setup.convention)
}

/// The Newton–Euler program for the selected terms of τ (without friction), outputs
/// τ_1 … τ_N; `None` when the method does not apply to this model (parameters inside
/// trigonometric functions, where monomials are not independent) or numbers overflow.
pub fn program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
    terms: Terms,
) -> Option<Program> {
    smallest_program(setup, coefficients, a_start, true, |engine| {
        torques(engine, setup, terms)
    })
}

/// M(q) (N² outputs, row-major) as ∂τ/∂q̈ of the acceleration-only Newton–Euler τ,
/// and C(q, q̇) as ½ ∂c/∂q̇ of its velocity-only c: c = Σ_ij Γ_kij q̇_i q̇_j with the
/// Christoffel symbols Γ_kij symmetric in i, j, so ∂c_k/∂q̇_j = 2 Σ_i Γ_kij q̇_i =
/// 2 C_kj. `None` as for [`program`].
pub fn matrix_program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
    coriolis: bool,
) -> Option<Program> {
    let l = &setup.layout;
    let terms = Terms {
        velocity: coriolis,
        acceleration: !coriolis,
        gravity: false,
    };
    smallest_program(setup, coefficients, a_start, true, |engine| {
        let outs = torques(engine, setup, terms);
        let n = outs.len();
        let half = engine.graph.constant(Ratio::new(1, 2));
        let mut m = vec![ZERO; n * n];
        for j in 0..n {
            let var = if coriolis {
                l.velocity_index(j)
            } else {
                l.acceleration_index(j)
            };
            let mut memo = HashMap::default();
            for i in 0..n {
                if !coriolis && i > j {
                    continue;
                }
                let d = engine.graph.derivative(outs[i], var, &mut memo);
                if coriolis {
                    m[i * n + j] = engine.graph.multiply(half, d);
                } else {
                    m[i * n + j] = d;
                    m[j * n + i] = d;
                }
            }
        }
        m
    })
}

/// The rates of the configuration variables along q_j: (s_j, c_j) turn at (c_j, −s_j)
/// for a revolute joint; q_j itself moves for a prismatic one.
fn q_direction(engine: &mut Engine, j: usize) -> Vec<(usize, Id)> {
    let l = engine.layout;
    match l.kinds[j] {
        JointKind::Revolute => {
            let (s, c) = (
                engine.graph.variable(l.sin_index(j)),
                engine.graph.variable(l.cos_index(j)),
            );
            let minus_s = engine.graph.negate(s);
            vec![(l.sin_index(j), c), (l.cos_index(j), minus_s)]
        }
        JointKind::Prismatic => vec![(l.position_index(j), ONE)],
    }
}

/// ∂τ/∂q and ∂τ/∂q̇ (N² outputs each, row-major: entry (i, j) is ∂τ_i/∂x_j), then τ
/// (N outputs), all without friction, by differentiation of the Newton–Euler τ's
/// graph, forward (along each q_j and q̇_j) or reverse (the gradient of each τ_i,
/// with ∂τ_i/∂q_j = c_j ∂τ_i/∂s_j − s_j ∂τ_i/∂c_j for a revolute joint), whichever
/// program is smaller: the derivatives share the forward pass's nodes with τ and
/// with each other. `None` as for [`program`].
///
/// Forward differentiation takes 2N sweeps (one per q_j and q̇_j), each over the part
/// of the forward pass the joint moves and the whole backward pass; reverse
/// differentiation takes N (one per τ_i, giving its row of both matrices), each over
/// the backward pass from link i outwards and the whole forward pass. Which is
/// smaller depends on the arm, so both are built. Mixing them (q by one, q̇ by the
/// other) shares less between the two matrices.
pub fn derivatives_program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
) -> Option<Program> {
    let build = |engine: &mut Engine, reverse: bool| {
        let tau = torques(engine, setup, Terms::ALL);
        let mut outs = if reverse {
            reverse_derivatives(engine, &tau)
        } else {
            forward_derivatives(engine, &tau)
        };
        outs.extend(tau);
        outs
    };
    let forward_mode = smallest_form(setup, coefficients, a_start, true, |engine| {
        build(engine, false)
    });
    let reverse_mode = smallest_form(setup, coefficients, a_start, true, |engine| {
        build(engine, true)
    });
    let best = match (forward_mode, reverse_mode) {
        (Some(f), Some(r)) => {
            if r.size < f.size {
                r
            } else {
                f
            }
        }
        (f, r) => f.or(r)?,
    };
    let n = setup.layout.n;
    let visits = derivative_visits(n);
    Some(lower(&best.graph, &best.outs, Some(n), &visits).fold_negations())
}

/// ∂τ/∂q then ∂τ/∂q̇ (row-major) by forward differentiation along each q_j and q̇_j.
fn forward_derivatives(engine: &mut Engine, tau: &[Id]) -> Vec<Id> {
    let l = engine.layout;
    let n = tau.len();
    let mut outs = vec![ZERO; 2 * n * n];
    for j in 0..n {
        let along_q = q_direction(engine, j);
        let along_qd = [(l.velocity_index(j), ONE)];
        let (mut memo_q, mut memo_qd) = (HashMap::default(), HashMap::default());
        for i in 0..n {
            outs[i * n + j] = engine.graph.derivative_along(tau[i], &along_q, &mut memo_q);
            outs[n * n + i * n + j] =
                engine
                    .graph
                    .derivative_along(tau[i], &along_qd, &mut memo_qd);
        }
    }
    outs
}

/// ∂τ/∂q then ∂τ/∂q̇ (row-major) from the gradient of each τ_i.
fn reverse_derivatives(engine: &mut Engine, tau: &[Id]) -> Vec<Id> {
    let l = engine.layout;
    let n = tau.len();
    let mut outs = vec![ZERO; 2 * n * n];
    for i in 0..n {
        let gradient = engine.graph.gradient(tau[i]);
        let adjoint = |v: usize| gradient.get(&v).copied().unwrap_or(ZERO);
        for j in 0..n {
            let mut d = ZERO;
            for (v, rate) in q_direction(engine, j) {
                let term = engine.graph.multiply(rate, adjoint(v));
                d = engine.graph.add(d, term);
            }
            outs[i * n + j] = d;
            outs[n * n + i * n + j] = adjoint(l.velocity_index(j));
        }
    }
    outs
}

/// The orders [`lower`] may visit the derivative program's outputs in besides the
/// written one: by direction (column by column, as forward differentiation builds
/// them), by τ_i (row by row, as the reverse sweeps do), and τ first. Which keeps
/// fewer values alive depends on how the outputs were built.
fn derivative_visits(n: usize) -> [Vec<usize>; 3] {
    let (dq, dqd) = (
        |i: usize, j: usize| i * n + j,
        |i: usize, j: usize| n * n + i * n + j,
    );
    let taus = 2 * n * n..2 * n * n + n;
    let by_column: Vec<usize> = (0..n)
        .flat_map(|j| {
            (0..n)
                .map(move |i| dq(i, j))
                .chain((0..n).map(move |i| dqd(i, j)))
        })
        .chain(taus.clone())
        .collect();
    let by_row: Vec<usize> = (0..n)
        .flat_map(|i| {
            (0..n)
                .map(move |j| dq(i, j))
                .chain((0..n).map(move |j| dqd(i, j)))
        })
        .chain(taus.clone())
        .collect();
    let tau_first: Vec<usize> = taus.chain(0..2 * n * n).collect();
    [by_column, by_row, tau_first]
}

/// ∂g/∂q (N² outputs, row-major), the Hessian of the potential energy: the upper
/// triangle by forward differentiation of the gravity-only Newton–Euler τ along each
/// q_j, mirrored. `None` as for [`program`].
pub fn gravity_derivative_program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
) -> Option<Program> {
    let gravity = Terms {
        velocity: false,
        acceleration: false,
        gravity: true,
    };
    smallest_program(setup, coefficients, a_start, true, |engine| {
        let g = torques(engine, setup, gravity);
        let n = g.len();
        let mut outs = vec![ZERO; n * n];
        for j in 0..n {
            let along_q = q_direction(engine, j);
            let mut memo = HashMap::default();
            for i in 0..=j {
                let d = engine.graph.derivative_along(g[i], &along_q, &mut memo);
                outs[i * n + j] = d;
                outs[j * n + i] = d;
            }
        }
        outs
    })
}

/// The regressor Y (τ = Y a without friction) as one program with N·`columns`
/// outputs, row-major; column k is the Newton–Euler τ under L with a = e_k, all
/// columns sharing the forward pass. `None` as for [`program`].
pub fn regressor_program(setup: &Setup, coefficients: &[Poly], columns: usize) -> Option<Program> {
    smallest_program(setup, coefficients, 0, false, |engine| {
        let links = forward_pass(
            engine,
            &setup.joints,
            &setup.gravity,
            setup.convention,
            Terms::ALL,
        );
        let n = links.len();
        let mut outs = vec![ZERO; n * columns];
        for k in 0..coefficients.len().min(columns) {
            engine.set_regressor_column(k);
            let torques = joint_torques(engine, &links, setup.convention);
            for (i, id) in torques.into_iter().enumerate() {
                outs[i * columns + k] = id;
            }
        }
        outs
    })
}
