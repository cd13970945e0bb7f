//! The order in which [`lower`](super::lower::lower) emits a program's operations,
//! from its graph and the joints its nodes depend on. The compiler keeps much of the
//! order, and the order decides how many values are alive at once: with more than
//! the CPU's registers, each extra one is stored to the stack and loaded back. A
//! Newton–Euler program holds every link's forward-pass values until the backward
//! pass reads them, so on a 6-joint arm dozens are alive against 16 registers.
//!
//! Two orders are built and the one with the lower [`spill_cost`] is kept: depth
//! first from the outputs (operands just before their first use), and the same stage
//! by stage ([`staged`]), which finishes link i's own wrench while its kinematic
//! products are fresh. Which is better depends on the program. The estimate is
//! Belady's optimal eviction on 16 registers, not the compiler's allocator (whose
//! scheduler also moves instructions), so it only ranks the orders.

#[cfg(test)]
use super::graph::ZERO;
use super::graph::{Graph, Id, Node};

/// Each node's stage: the last joint (1-based) whose sine, cosine, q, q̇ or q̈ it
/// depends on, 0 for none. Emitting stage by stage completes link i's kinematics and
/// its own wrench before link i + 1 starts, so link i's kinematic products die there
/// instead of staying alive while the deeper links are computed.
pub(super) fn staged(g: &Graph, joints: usize) -> Vec<usize> {
    let mut stage = vec![0usize; g.nodes.len()];
    // Operands are interned before the nodes that use them.
    for (i, node) in g.nodes.iter().enumerate() {
        stage[i] = match node {
            Node::Variable(v) if *v < 5 * joints => v % joints + 1,
            Node::Variable(_) | Node::Constant(_) => 0,
            Node::Sum(a, b) | Node::Difference(a, b) | Node::Product(a, b) => {
                stage[a.index()].max(stage[b.index()])
            }
            Node::Negation(a) => stage[a.index()],
        };
    }
    stage
}

/// The live nodes in emission order: for each stage in turn, depth first from the
/// outputs, placing the nodes of that stage or an earlier one (operands just before
/// their first use, which keeps fewer values alive than creation order).
pub(super) fn emission_order(g: &Graph, outs: &[Id], stage: &[usize]) -> Vec<usize> {
    let last = stage.iter().copied().max().unwrap_or(0);
    let mut order: Vec<usize> = Vec::new();
    let mut placed = vec![false; g.nodes.len()];
    for s in 0..=last {
        let mut seen = vec![false; g.nodes.len()];
        for o in outs {
            let mut stack: Vec<(Id, bool)> = vec![(*o, false)];
            while let Some((id, expanded)) = stack.pop() {
                let i = id.index();
                if expanded {
                    if stage[i] <= s && !placed[i] {
                        placed[i] = true;
                        order.push(i);
                    }
                    continue;
                }
                if placed[i] || seen[i] {
                    continue;
                }
                seen[i] = true;
                stack.push((id, true));
                match g.nodes[i] {
                    Node::Sum(a, b) | Node::Difference(a, b) | Node::Product(a, b) => {
                        stack.push((b, false));
                        stack.push((a, false));
                    }
                    Node::Negation(a) => stack.push((a, false)),
                    Node::Constant(_) | Node::Variable(_) => {}
                }
            }
        }
    }
    order
}

/// Registers the spill estimate assumes: x86-64's sixteen vector
/// registers (AArch64 has more; the order that spills less at 16 spills no more there).
const REGISTERS: usize = 16;

/// Stores plus reloads of `order` (node indices, operands first) on [`REGISTERS`]
/// registers under Belady's rule (evict the value used furthest ahead): an estimate of
/// the stack traffic a register allocator must add. Variables and constants are read
/// from memory and take no register; the outputs are read at the end.
pub(super) fn spill_cost(g: &Graph, order: &[usize], outs: &[Id]) -> usize {
    let operands = |i: usize| -> [Option<usize>; 2] {
        let op = |x: &Id| match g.nodes[x.index()] {
            Node::Constant(_) | Node::Variable(_) => None,
            _ => Some(x.index()),
        };
        match &g.nodes[i] {
            Node::Sum(a, b) | Node::Difference(a, b) | Node::Product(a, b) => [op(a), op(b)],
            Node::Negation(a) => [op(a), None],
            Node::Constant(_) | Node::Variable(_) => [None, None],
        }
    };
    // Use positions of every node, in order; the outputs at the end.
    let mut uses: Vec<Vec<usize>> = vec![Vec::new(); g.nodes.len()];
    for (k, &i) in order.iter().enumerate() {
        for x in operands(i).into_iter().flatten() {
            uses[x].push(k);
        }
    }
    for o in outs {
        uses[o.index()].push(order.len());
    }
    // Per node, the index of its first use not yet passed (positions only grow).
    let mut cursor = vec![0usize; g.nodes.len()];
    let next_use = |x: usize, k: usize, cursor: &mut [usize]| -> usize {
        let u = &uses[x];
        let c = &mut cursor[x];
        while *c < u.len() && u[*c] <= k {
            *c += 1;
        }
        u.get(*c).copied().unwrap_or(usize::MAX)
    };
    let mut regs: Vec<usize> = Vec::with_capacity(REGISTERS);
    let mut stored = vec![false; g.nodes.len()];
    let (mut stores, mut reloads) = (0, 0);
    for (k, &i) in order.iter().enumerate() {
        let ops = operands(i);
        let mut take = |x: usize, regs: &mut Vec<usize>, cursor: &mut [usize]| {
            if regs.len() == REGISTERS {
                // Evict the value needed furthest ahead (not this instruction's operands).
                let (pos, far) = regs
                    .iter()
                    .enumerate()
                    .filter(|(_, r)| !ops.contains(&Some(**r)))
                    .map(|(p, r)| (p, next_use(*r, k.saturating_sub(1), cursor)))
                    .max_by_key(|(_, n)| *n)
                    .expect("an operand-free register");
                let r = regs.swap_remove(pos);
                if far != usize::MAX && !stored[r] {
                    stored[r] = true;
                    stores += 1;
                }
            }
            regs.push(x);
        };
        for x in ops.into_iter().flatten() {
            if !regs.contains(&x) {
                reloads += 1;
                take(x, &mut regs, &mut cursor);
            }
        }
        // Operands used for the last time free their registers.
        regs.retain(|r| next_use(*r, k, &mut cursor) != usize::MAX);
        if !matches!(g.nodes[i], Node::Constant(_) | Node::Variable(_)) {
            take(i, &mut regs, &mut cursor);
        }
    }
    stores + reloads
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every live node exactly once, each after its operands; nothing else.
    fn assert_topological(g: &Graph, order: &[usize], outs: &[Id]) {
        let mut at = vec![usize::MAX; g.nodes.len()];
        for (k, &i) in order.iter().enumerate() {
            assert_eq!(at[i], usize::MAX, "node {i} placed twice");
            at[i] = k;
        }
        let mut stack = outs.to_vec();
        let mut live = vec![false; g.nodes.len()];
        while let Some(id) = stack.pop() {
            let i = id.index();
            if std::mem::replace(&mut live[i], true) {
                continue;
            }
            assert_ne!(at[i], usize::MAX, "live node {i} not placed");
            if let Node::Sum(a, b) | Node::Difference(a, b) | Node::Product(a, b) = g.nodes[i] {
                assert!(at[a.index()] < at[i] && at[b.index()] < at[i]);
                stack.extend([a, b]);
            } else if let Node::Negation(a) = g.nodes[i] {
                assert!(at[a.index()] < at[i]);
                stack.push(a);
            }
        }
        for &i in order {
            assert!(live[i], "dead node {i} placed");
        }
    }

    /// Two joints (variables 0…9: s, c, q, q̇, q̈ of each), coefficients from 10 on,
    /// shaped like a link's torque: the output is Σ_j (E_j + D_j) over three
    /// components j, E_j = Σ_k a_jk x_k with products x_k of joint 1's variables
    /// shared by the three, and D_j a sum of joint 2's terms (the deeper links).
    fn two_stage_graph(products: usize) -> (Graph, Vec<Id>) {
        let mut g = Graph::new(false);
        let joint1: Vec<Id> = [0, 2, 4, 6, 8].iter().map(|&v| g.variable(v)).collect();
        let joint2: Vec<Id> = [1, 3, 5, 7, 9].iter().map(|&v| g.variable(v)).collect();
        let xs: Vec<Id> = (0..products)
            .map(|k| {
                let x = g.multiply(joint1[k % 5], joint1[(k / 5 + k + 1) % 5]);
                g.multiply(x, joint1[(k + 2) % 5])
            })
            .collect();
        let mut out = None;
        for j in 0..3 {
            let mut e = ZERO;
            for (k, x) in xs.iter().enumerate() {
                let a = g.variable(10 + j * products + k);
                let t = g.multiply(a, *x);
                e = g.add(e, t);
            }
            // D_j: a balanced sum of 64 products, 7 registers deep.
            let mut level: Vec<Id> = (0..64)
                .map(|i| {
                    let a = g.variable(10 + 3 * products + 64 * j + i);
                    g.multiply(joint2[i % 5], a)
                })
                .collect();
            while level.len() > 1 {
                level = level.chunks(2).map(|p| g.add(p[0], p[1])).collect();
            }
            let comp = g.add(e, level[0]);
            out = Some(match out {
                None => comp,
                Some(o) => g.add(o, comp),
            });
        }
        (g, vec![out.unwrap()])
    }

    #[test]
    fn stages_are_the_last_joint_read() {
        let mut g = Graph::new(false);
        // Joints 1 and 2 of two: s₁ = 0, s₂ = 1, c₁ = 2, …, q̈₂ = 9; a coefficient 10.
        let (s1, c2, qdd2, a) = (g.variable(0), g.variable(3), g.variable(9), g.variable(10));
        let x = g.multiply(s1, a);
        let y = g.multiply(c2, s1);
        let z = g.add(x, qdd2);
        let w = g.negate(a);
        let stages = staged(&g, 2);
        let stage = |id: Id| stages[id.index()];
        assert_eq!([stage(s1), stage(c2), stage(qdd2), stage(a)], [1, 2, 2, 0]);
        assert_eq!([stage(x), stage(y), stage(z), stage(w)], [1, 2, 2, 0]);
    }

    /// Both orders are orders of the same live nodes; staged, every joint-1 node comes
    /// before every joint-2 node.
    #[test]
    fn both_orders_are_topological_and_staged_goes_by_joint() {
        let (mut g, outs) = two_stage_graph(12);
        // A dead node: never placed.
        let v = g.variable(0);
        g.add(v, v);
        let stages = staged(&g, 2);
        let plain = emission_order(&g, &outs, &vec![0; g.nodes.len()]);
        let by_stage = emission_order(&g, &outs, &stages);
        assert_topological(&g, &plain, &outs);
        assert_topological(&g, &by_stage, &outs);
        assert_eq!(plain.len(), by_stage.len());
        let first2 = by_stage.iter().position(|&i| stages[i] == 2).unwrap();
        assert!(by_stage[first2..].iter().all(|&i| stages[i] == 2));
        // Depth first, D₀ (stage 2) comes before E₁ (stage 1).
        let first2_plain = plain.iter().position(|&i| stages[i] == 2).unwrap();
        let last1_plain = plain.iter().rposition(|&i| stages[i] == 1).unwrap();
        assert!(first2_plain < last1_plain);
    }

    /// Forty products summed: one at a time needs three registers and no spill;
    /// all products first, forty values are alive and all but 16 are spilled (stored
    /// and reloaded once each).
    #[test]
    fn spill_cost_counts_values_beyond_the_registers() {
        let mut g = Graph::new(false);
        let n = 40;
        let products: Vec<Id> = (0..n)
            .map(|k| {
                let (x, y) = (g.variable(2 * k), g.variable(2 * k + 1));
                g.multiply(x, y)
            })
            .collect();
        let mut sums = Vec::new();
        let mut acc = products[0];
        for p in &products[1..] {
            acc = g.add(acc, *p);
            sums.push(acc);
        }
        let idx = |id: &Id| id.index();
        let interleaved: Vec<usize> = std::iter::once(idx(&products[0]))
            .chain(
                products[1..]
                    .iter()
                    .zip(&sums)
                    .flat_map(|(p, s)| [idx(p), idx(s)]),
            )
            .collect();
        let products_first: Vec<usize> = products.iter().chain(&sums).map(idx).collect();
        assert_eq!(spill_cost(&g, &interleaved, &[acc]), 0);
        // 40 alive where 16 fit (the first sum needs one more: 25 out, each back once).
        let cost = spill_cost(&g, &products_first, &[acc]);
        assert!(
            (2 * (n - REGISTERS)..=2 * (n - REGISTERS + 1)).contains(&cost),
            "{cost}"
        );
    }

    /// With 10 joint-1 products shared by three components, depth first keeps them
    /// alive across D₀ and D₁ (7 registers deep: more than 16 values, spills); staged,
    /// they die before joint 2 starts, and nothing spills.
    #[test]
    fn staged_order_spills_less_where_early_values_are_shared() {
        let (g, outs) = two_stage_graph(10);
        let plain = emission_order(&g, &outs, &vec![0; g.nodes.len()]);
        let by_stage = emission_order(&g, &outs, &staged(&g, 2));
        let (p, s) = (
            spill_cost(&g, &plain, &outs),
            spill_cost(&g, &by_stage, &outs),
        );
        assert_eq!(s, 0);
        assert!(p > 0, "depth first {p}");
    }
}
