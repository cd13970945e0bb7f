//! A graph's outputs as a straight-line program: one temporary per live node, in the
//! emission order of [`super::schedule`] that spills least, the outputs assigned at
//! the end.

use super::graph::{Graph, Id, Node};
use super::schedule::{emission_order, spill_cost, staged};
use crate::symbolic::optimize::{Instr, Op, Program, Slot};

/// The reachable part of the graph as a program, one temporary per node, the outputs
/// assigned at the end: depth first from the outputs, or, given the number of joints,
/// whichever of that and the same by stages ([`staged`]) [`spill_cost`] rates lower;
/// each also with the outputs visited in the orders `visits` (permutations of the
/// output indices) instead of their own.
pub(super) fn lower(
    g: &Graph,
    outs: &[Id],
    joints: Option<usize>,
    visits: &[Vec<usize>],
) -> Program {
    let order = match joints {
        Some(joints) => cheapest_order(g, outs, joints, visits),
        None => emission_order(g, outs, &vec![0; g.nodes.len()]),
    };
    let mut slot_of: Vec<Option<Slot>> = vec![None; g.nodes.len()];
    let mut instrs = Vec::new();
    let mut temps = 0;
    for i in order {
        let slot = |id: &Id, slots: &[Option<Slot>]| {
            slots[id.index()].clone().expect("operand before use")
        };
        let op = match &g.nodes[i] {
            Node::Constant(r) => {
                slot_of[i] = Some(Slot::Const(r.to_f64()));
                continue;
            }
            Node::Variable(v) => {
                slot_of[i] = Some(Slot::Var(*v));
                continue;
            }
            Node::Sum(a, b) => Op::Add(vec![slot(a, &slot_of), slot(b, &slot_of)]),
            Node::Product(a, b) => Op::Mul(vec![slot(a, &slot_of), slot(b, &slot_of)]),
            Node::Difference(a, b) => Op::Sub(slot(a, &slot_of), slot(b, &slot_of)),
            Node::Negation(a) => Op::Neg(slot(a, &slot_of)),
        };
        let out = Slot::Temp(temps);
        temps += 1;
        instrs.push(Instr {
            out: out.clone(),
            op,
        });
        slot_of[i] = Some(out);
    }
    for (k, id) in outs.iter().enumerate() {
        let v = slot_of[id.index()].clone().unwrap_or(Slot::Const(0.0));
        instrs.push(Instr {
            out: Slot::Out(k),
            op: Op::Assign(v),
        });
    }
    Program {
        instrs,
        temps,
        outputs: outs.len(),
    }
}

/// The emission order with the lowest [`spill_cost`] among depth first and by stages,
/// each from the outputs in their own order and in each of `visits`; the first
/// found wins a tie.
fn cheapest_order(g: &Graph, outs: &[Id], joints: usize, visits: &[Vec<usize>]) -> Vec<usize> {
    let unstaged = vec![0; g.nodes.len()];
    let stages = staged(g, joints);
    let plain = emission_order(g, outs, &unstaged);
    let by_stage = emission_order(g, outs, &stages);
    let mut best = [plain, by_stage]
        .into_iter()
        .map(|o| (spill_cost(g, &o, outs), o))
        .min_by_key(|(cost, _)| *cost)
        .expect("two orders");
    for visit in visits {
        let visited: Vec<Id> = visit.iter().map(|&k| outs[k]).collect();
        for stage in [&unstaged, &stages] {
            let o = emission_order(g, &visited, stage);
            let cost = spill_cost(g, &o, outs);
            if cost < best.0 {
                best = (cost, o);
            }
        }
    }
    best.1
}
