//! The smallest program of a function over the variants it can be built in: each
//! pivot order with differences in either orientation, each graph as built, factored
//! or reassociated; the winner lowered in the emission order that spills least.

use super::engine::Engine;
use super::factor::factored;
use super::graph::{Graph, Id};
use super::lower::lower;
use super::pivots::choose_pivots;
use super::reassociate::reassociate;
use crate::symbolic::optimize::Program;
use crate::symbolic::ring::Poly;
use crate::symbolic::setup::Setup;

/// Pivot orders tried by [`smallest_form`].
const PIVOT_ORDERS: u8 = 4;

/// The smallest program of the outputs `build` makes (see [`smallest_form`]), in the
/// emission order [`lower`] chooses for it. `None` when the method does not apply
/// (parameters inside sines and cosines) or every variant overflows.
pub(super) fn smallest_program(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
    latency: bool,
    build: impl Fn(&mut Engine) -> Vec<Id>,
) -> Option<Program> {
    let best = smallest_form(setup, coefficients, a_start, latency, build)?;
    Some(lower(&best.graph, &best.outs, Some(setup.layout.n), &[]).fold_negations())
}

/// The outputs `build` makes under every variant (pivot order × canonical
/// differences; each costs milliseconds, and the choice changes the program's size),
/// the smallest [`best_form`] of them kept, its sums reassociated by when their terms
/// are ready if `latency`: the function's time is then its longest dependency chain.
/// Not so for the regressor, whose N·K outputs are independent work. `None` as for
/// [`smallest_program`].
pub(super) fn smallest_form(
    setup: &Setup,
    coefficients: &[Poly],
    a_start: usize,
    latency: bool,
    build: impl Fn(&mut Engine) -> Vec<Id>,
) -> Option<Form> {
    let l = &setup.layout;
    if !l.trig_pairs.is_empty() {
        return None;
    }
    let trig = latency.then_some(2 * l.n);
    let mut best: Option<Form> = None;
    // The two graph settings share each order's pivots.
    let orders: Vec<_> = (0..PIVOT_ORDERS)
        .map(|order| choose_pivots(l, coefficients, order))
        .collect();
    for variant in 0..2 * PIVOT_ORDERS {
        let Some(pivots) = orders[usize::from(variant % PIVOT_ORDERS)].clone() else {
            continue;
        };
        let mut engine = Engine::new(l, pivots, a_start, variant >= PIVOT_ORDERS);
        let outs = build(&mut engine);
        if engine.graph.overflow {
            continue;
        }
        let form = best_form(engine.graph, outs, trig);
        if best.as_ref().is_none_or(|b| form.size < b.size) {
            best = Some(form);
        }
    }
    best
}

/// A program's graph in one of its forms (as built, [`factored`] or
/// [`reassociate`]d), with the size of its program, negations folded.
pub(super) struct Form {
    pub(super) graph: Graph,
    pub(super) outs: Vec<Id>,
    pub(super) size: usize,
}

/// The smaller of the program as built and its [`factored`] form, negations folded
/// ([`Program::fold_negations`]); with `trig` (the number of leading variables that
/// are sines and cosines), its sums [`reassociate`]d where that costs no operation.
/// Sizes do not depend on the emission order, chosen for the winning form only.
fn best_form(graph: Graph, outs: Vec<Id>, trig: Option<usize>) -> Form {
    let size = |g: &Graph, outs: &[Id]| lower(g, outs, None, &[]).fold_negations().size();
    let plain = size(&graph, &outs);
    let (factored_graph, factored_outs) = factored(&graph, &outs);
    let f = size(&factored_graph, &factored_outs);
    let mut best = if f < plain {
        Form {
            graph: factored_graph,
            outs: factored_outs,
            size: f,
        }
    } else {
        Form {
            graph,
            outs,
            size: plain,
        }
    };
    if let Some(trig) = trig {
        let (graph, outs) = reassociate(&best.graph, &best.outs, trig);
        let size = size(&graph, &outs);
        if size <= best.size {
            best = Form { graph, outs, size };
        }
    }
    best
}
