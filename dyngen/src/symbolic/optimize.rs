//! Straight-line programs from Symbolica's expression evaluator: the outputs of one
//! generated function, optimised together (Horner schemes, common-subexpression and
//! common-pair elimination), exported as an instruction stream that [`super::emit`]
//! turns into Rust. Runs inside the Symbolica session; the result is plain data.

use super::ring::{Layout, Poly};
use super::DeriveError;
use symbolica::evaluate::{Instruction, Slot as SSlot};
use symbolica::prelude::*;

/// Where an instruction reads or writes.
#[derive(Clone, Debug, PartialEq)]
pub enum Slot {
    /// A stage-2 variable (s_i, c_i, q_i, q̇_i, q̈_i, sign q̇_i, a_k) by layout index.
    Var(usize),
    /// A numeric constant.
    Const(f64),
    /// Temporary `w[i]`.
    Temp(usize),
    /// Output `i`.
    Out(usize),
}

/// One operation.
#[derive(Clone, Debug, PartialEq)]
pub enum Op {
    /// Sum of the slots.
    Add(Vec<Slot>),
    /// Product of the slots.
    Mul(Vec<Slot>),
    /// Integer power.
    Pow(Slot, i64),
    /// Difference of two slots.
    Sub(Slot, Slot),
    /// Negation (counted as an addition).
    Neg(Slot),
    /// Copy.
    Assign(Slot),
}

/// An instruction `out = op`.
#[derive(Clone, Debug, PartialEq)]
pub struct Instr {
    /// Destination.
    pub out: Slot,
    /// Operation.
    pub op: Op,
}

/// A straight-line program.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Program {
    /// Instructions in order.
    pub instrs: Vec<Instr>,
    /// Temporaries needed.
    pub temps: usize,
    /// Number of outputs.
    pub outputs: usize,
}

/// Operation counts of a program.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications (integer powers counted as repeated products).
    pub mul: usize,
    /// Divisions (negative integer powers).
    pub div: usize,
}

impl Program {
    /// The outputs at `vars` (the stage-2 variables by layout index), in `f64`, in the
    /// order of the instructions.
    pub fn eval(&self, vars: &[f64]) -> Vec<f64> {
        let mut temps = vec![0.0; self.temps];
        let mut outs = vec![0.0; self.outputs];
        for ins in &self.instrs {
            let read = |s: &Slot, temps: &[f64], outs: &[f64]| match s {
                Slot::Var(v) => vars[*v],
                Slot::Const(c) => *c,
                Slot::Temp(i) => temps[*i],
                Slot::Out(i) => outs[*i],
            };
            let x = match &ins.op {
                Op::Add(v) => v.iter().map(|s| read(s, &temps, &outs)).sum(),
                Op::Mul(v) => v.iter().map(|s| read(s, &temps, &outs)).product(),
                Op::Pow(s, e) => read(s, &temps, &outs).powi(*e as i32),
                Op::Sub(a, b) => read(a, &temps, &outs) - read(b, &temps, &outs),
                Op::Neg(s) => -read(s, &temps, &outs),
                Op::Assign(s) => read(s, &temps, &outs),
            };
            match ins.out {
                Slot::Temp(i) => temps[i] = x,
                Slot::Out(i) => outs[i] = x,
                Slot::Var(_) | Slot::Const(_) => {}
            }
        }
        outs
    }

    /// Multiplications plus additions: how programs are compared.
    pub fn size(&self) -> usize {
        let c = self.counts();
        c.mul + c.add
    }

    /// Counts additions and multiplications.
    pub fn counts(&self) -> Counts {
        let mut c = Counts::default();
        for i in &self.instrs {
            match &i.op {
                Op::Add(v) => c.add += v.len().saturating_sub(1),
                Op::Mul(v) => c.mul += v.len().saturating_sub(1),
                Op::Pow(_, e) => {
                    c.mul += (e.unsigned_abs() as usize).saturating_sub(1);
                    if *e < 0 {
                        c.div += 1;
                    }
                }
                Op::Sub(..) | Op::Neg(_) => c.add += 1,
                Op::Assign(_) => {}
            }
        }
        c
    }
}

/// A slot that instructions write: (kind, index).
fn written(s: &Slot) -> Option<(u8, usize)> {
    match s {
        Slot::Var(_) | Slot::Const(_) => None,
        Slot::Temp(i) => Some((0, *i)),
        Slot::Out(i) => Some((1, *i)),
    }
}

/// The operands an operation reads, in order.
pub fn reads(op: &Op) -> Vec<&Slot> {
    match op {
        Op::Add(v) | Op::Mul(v) => v.iter().collect(),
        Op::Sub(a, b) => vec![a, b],
        Op::Pow(a, _) | Op::Neg(a) | Op::Assign(a) => vec![a],
    }
}

/// Def–use chains of a program whose instructions reuse slots (as Symbolica's
/// exports do): which instruction's result each operand reads, and who reads each
/// result. What the rewrites that move an operand from one instruction to another
/// (negation folding here, fused multiply–adds in `emit`) need to stay exact.
pub struct Chains {
    /// Readers of each instruction's result, (instruction, operand position);
    /// `(usize::MAX, 0)` for the final value of an output.
    pub uses: Vec<Vec<(usize, usize)>>,
    /// For each instruction and operand, the instruction whose result it reads.
    pub def_of: Vec<Vec<Option<usize>>>,
    /// The instructions writing each slot, in order, indexed by [`Chains::index`].
    writes: Vec<Vec<usize>>,
    /// Temporaries before outputs in that index.
    temps: usize,
}

impl Chains {
    /// The chains of `p`.
    pub fn new(p: &Program) -> Chains {
        let n = p.instrs.len();
        // Slots indexed densely (temporaries, then outputs): these chains are built
        // for every candidate program of a derivation, and hashing was their cost.
        let (mut temps, mut outs) = (p.temps, p.outputs);
        for ins in &p.instrs {
            for s in reads(&ins.op).into_iter().chain([&ins.out]) {
                match written(s) {
                    Some((0, i)) => temps = temps.max(i + 1),
                    Some((_, i)) => outs = outs.max(i + 1),
                    None => {}
                }
            }
        }
        let index = |w: (u8, usize)| if w.0 == 0 { w.1 } else { temps + w.1 };
        let mut uses: Vec<Vec<(usize, usize)>> = vec![Vec::new(); n];
        let mut def_of = Vec::with_capacity(n);
        let mut last: Vec<Option<usize>> = vec![None; temps + outs];
        let mut writes: Vec<Vec<usize>> = vec![Vec::new(); temps + outs];
        for (j, ins) in p.instrs.iter().enumerate() {
            let mut seen = Vec::new();
            for (k, s) in reads(&ins.op).into_iter().enumerate() {
                let d = written(s).and_then(|w| last[index(w)]);
                if let Some(d) = d {
                    uses[d].push((j, k));
                }
                seen.push(d);
            }
            def_of.push(seen);
            if let Some(w) = written(&ins.out) {
                last[index(w)] = Some(j);
                writes[index(w)].push(j);
            }
        }
        for d in last[temps..].iter().flatten() {
            uses[*d].push((usize::MAX, 0));
        }
        Chains {
            uses,
            def_of,
            writes,
            temps,
        }
    }

    /// Index of a written slot in [`Chains::writes`].
    fn index(&self, w: (u8, usize)) -> usize {
        if w.0 == 0 {
            w.1
        } else {
            self.temps + w.1
        }
    }

    /// Whether slot `s` is written strictly between instructions `from` and `to`.
    pub fn overwritten(&self, s: &Slot, from: usize, to: usize) -> bool {
        written(s).is_some_and(|w| {
            self.writes
                .get(self.index(w))
                .is_some_and(|at| at.iter().any(|&i| i > from && i < to))
        })
    }

    /// The one reader of instruction `i`'s result, if it has exactly one and that is
    /// an instruction (not the final value of an output).
    pub fn single_reader(&self, i: usize) -> Option<(usize, usize)> {
        match self.uses[i][..] {
            [(j, k)] if j != usize::MAX => Some((j, k)),
            _ => None,
        }
    }
}

impl Program {
    /// Removes negations another instruction can absorb at no cost (each is counted
    /// as an addition): t = −x read only by u + t or u − t becomes u − x or u + x;
    /// t = −x of an x = a − b read only there becomes t = b − a. The programs reuse
    /// slots, so a rewrite applies only where no operand it moves is overwritten in
    /// between.
    pub fn fold_negations(mut self) -> Program {
        // Each pass applies the rewrites that touch disjoint instructions.
        while self.fold_pass() {}
        self
    }

    fn fold_pass(&mut self) -> bool {
        let n = self.instrs.len();
        let ch = Chains::new(self);
        let mut touched = vec![false; n];
        let mut removed = vec![false; n];
        let mut changed = false;
        for j in 0..n {
            let Op::Neg(x) = self.instrs[j].op.clone() else {
                continue;
            };
            if touched[j] {
                continue;
            }
            let t = self.instrs[j].out.clone();
            // −x absorbed by its one reader.
            if let Some((k, _)) = ch.single_reader(j) {
                if !touched[k] && !ch.overwritten(&x, j, k) {
                    let new = match &self.instrs[k].op {
                        Op::Add(v) if v.len() == 2 && (v[0] == t) != (v[1] == t) => {
                            let u = if v[0] == t { &v[1] } else { &v[0] };
                            Some(Op::Sub(u.clone(), x.clone()))
                        }
                        Op::Sub(u, b) if *b == t && *u != t => {
                            Some(Op::Add(vec![u.clone(), x.clone()]))
                        }
                        _ => None,
                    };
                    if let Some(op) = new {
                        self.instrs[k].op = op;
                        removed[j] = true;
                        (touched[j], touched[k], changed) = (true, true, true);
                        continue;
                    }
                }
            }
            // −(a − b) = b − a, the difference read only here.
            if let Some(i) = ch.def_of[j][0] {
                if let Op::Sub(a, b) = self.instrs[i].op.clone() {
                    let single = ch.single_reader(i).is_some_and(|(r, _)| r == j);
                    // a and b as they were at i: not overwritten by i itself either.
                    let out_i = written(&self.instrs[i].out);
                    let kept = |s: &Slot| written(s).is_none() || written(s) != out_i;
                    let kept = kept(&a) && kept(&b);
                    let kept = kept && !ch.overwritten(&a, i, j) && !ch.overwritten(&b, i, j);
                    if single && !touched[i] && kept {
                        self.instrs[j].op = Op::Sub(b, a);
                        removed[i] = true;
                        (touched[i], touched[j], changed) = (true, true, true);
                    }
                }
            }
        }
        let mut k = 0;
        self.instrs.retain(|_| {
            k += 1;
            !removed[k - 1]
        });
        changed
    }
}

/// Optimises `outputs` (stage-2 polynomials) jointly into one program.
pub fn program(l: &Layout, outputs: &[Poly]) -> Result<Program, DeriveError> {
    if outputs.iter().all(|p| p.is_zero()) {
        return Ok(Program {
            instrs: Vec::new(),
            temps: 0,
            outputs: outputs.len(),
        });
    }
    // Inputs: the variables any output uses.
    let mut used = vec![false; l.nvars()];
    for p in outputs {
        for t in p {
            for (i, e) in t.exponents.iter().enumerate() {
                if *e > 0 {
                    used[i] = true;
                }
            }
        }
    }
    let inputs: Vec<usize> = (0..l.nvars()).filter(|i| used[*i]).collect();
    let params: Vec<Atom> = inputs.iter().map(|&i| l.atom(i)).collect();
    let exprs: Vec<Atom> = outputs.iter().map(|p| p.to_expression()).collect();
    // Horner-scheme search is the expensive part; large programs get fewer tries.
    let terms: usize = outputs.iter().map(|p| p.nterms()).sum();
    let iterations = if terms > 20_000 {
        1
    } else if terms > 5_000 {
        3
    } else {
        10
    };
    let evaluator = Atom::evaluator_multiple(&exprs, &params)
        .cores(1)
        .horner_iterations(iterations)
        .build()
        .map_err(|e| DeriveError::Invalid(format!("evaluator: {e:?}")))?;
    let exported = evaluator.export_instructions();
    let constants: Vec<f64> = exported.constants.iter().map(|c| c.re.to_f64()).collect();
    let slot = |s: &SSlot| -> Slot {
        match *s {
            SSlot::Param(i) => Slot::Var(inputs[i]),
            SSlot::Const(i) => Slot::Const(constants[i]),
            SSlot::Temp(i) => Slot::Temp(i),
            SSlot::Out(i) => Slot::Out(i),
        }
    };
    let mut instrs = Vec::with_capacity(exported.instructions.len());
    for ins in &exported.instructions {
        let (out, op) = match ins {
            Instruction::Add(o, args, _) => (slot(o), Op::Add(args.iter().map(slot).collect())),
            Instruction::Mul(o, args, _) => (slot(o), Op::Mul(args.iter().map(slot).collect())),
            Instruction::Pow(o, b, e, _) => (slot(o), Op::Pow(slot(b), *e)),
            Instruction::Assign(o, v) => (slot(o), Op::Assign(slot(v))),
            other => {
                return Err(DeriveError::Invalid(format!(
                    "unexpected instruction in a polynomial program: {other}"
                )))
            }
        };
        push_normalised(&mut instrs, out, op);
    }
    Ok(Program {
        instrs,
        temps: exported.temporary_count,
        outputs: exported.output_count,
    }
    .fold_negations())
}

/// Appends `out = op`, with a factor −1 of a product written as a negation (Symbolica
/// exports −x as (−1)·x): `out = −x`, or `out = x·y…; out = −out`. A negation is
/// counted as an addition, so a product's count is its real multiplications.
fn push_normalised(instrs: &mut Vec<Instr>, out: Slot, op: Op) {
    if let Op::Mul(v) = &op {
        if let Some(k) = v.iter().position(|s| *s == Slot::Const(-1.0)) {
            let mut rest = v.clone();
            rest.remove(k);
            match rest.len() {
                0 => {}
                1 => {
                    let x = rest.pop().expect("one factor");
                    instrs.push(Instr {
                        out,
                        op: Op::Neg(x),
                    });
                    return;
                }
                _ => {
                    instrs.push(Instr {
                        out: out.clone(),
                        op: Op::Mul(rest),
                    });
                    instrs.push(Instr {
                        out: out.clone(),
                        op: Op::Neg(out),
                    });
                    return;
                }
            }
        }
    }
    instrs.push(Instr { out, op });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(p: &Program, vars: &[f64]) -> Vec<f64> {
        p.eval(vars)
    }

    fn ins(out: Slot, op: Op) -> Instr {
        Instr { out, op }
    }

    /// The chains index slots densely, sized by scanning the program: a program whose
    /// `temps` and `outputs` understate its slots gets the same chains as with them
    /// right, and the chains follow slots that are written twice.
    #[test]
    fn chains_size_their_slots_from_the_program() {
        use Slot::{Out as O, Temp as T, Var as V};
        let instrs = vec![
            ins(T(3), Op::Neg(V(0))),
            ins(O(2), Op::Sub(V(1), T(3))),
            ins(T(3), Op::Mul(vec![V(0), V(1)])),
            ins(O(0), Op::Assign(T(3))),
        ];
        let right = Program {
            instrs: instrs.clone(),
            temps: 4,
            outputs: 3,
        };
        let under = Program {
            instrs,
            temps: 0,
            outputs: 0,
        };
        let (a, b) = (Chains::new(&right), Chains::new(&under));
        assert_eq!(a.uses, b.uses);
        assert_eq!(a.def_of, b.def_of);
        // −v0 is read by the difference; the second w3 by the copy into o0.
        assert_eq!(a.uses[0], vec![(1, 1)]);
        assert_eq!(a.uses[2], vec![(3, 0)]);
        assert_eq!(a.def_of[3], vec![Some(2)]);
        // o2 and o0 are final values.
        assert_eq!(a.uses[1], vec![(usize::MAX, 0)]);
        assert_eq!(a.uses[3], vec![(usize::MAX, 0)]);
        // w3 is rewritten at instruction 2: between 0 and 3, not between 0 and 2.
        assert!(a.overwritten(&T(3), 0, 3) && b.overwritten(&T(3), 0, 3));
        assert!(!a.overwritten(&T(3), 0, 2) && !b.overwritten(&T(3), 0, 2));
        assert!(!a.overwritten(&V(0), 0, 3));
    }

    /// The patterns of Symbolica's exports (slots reused, negations in place, an
    /// output negated and then overwritten) and of the Newton–Euler programs: the
    /// folded program computes the same outputs with fewer negations, and leaves
    /// alone those it cannot absorb.
    #[test]
    fn folded_negations_keep_the_values() {
        use Slot::{Out as O, Temp as T, Var as V};
        let p = Program {
            instrs: vec![
                // w0 = −v0; w0 = w0 + v1 (→ v1 − v0)
                ins(T(0), Op::Neg(V(0))),
                ins(T(0), Op::Add(vec![T(0), V(1)])),
                // o1 = v2 − v1; o1 = −o1 (→ v1 − v2)
                ins(O(1), Op::Sub(V(2), V(1))),
                ins(O(1), Op::Neg(O(1))),
                // o0 = v3 · v4; o0 = −o0; w1 = w0 − o0 (→ w0 + o0); o0 overwritten
                ins(O(0), Op::Mul(vec![V(3), V(4)])),
                ins(O(0), Op::Neg(O(0))),
                ins(T(1), Op::Sub(T(0), O(0))),
                ins(O(0), Op::Mul(vec![T(1), V(2)])),
                // w2 = −v1 read twice: kept.
                ins(T(2), Op::Neg(V(1))),
                ins(O(2), Op::Mul(vec![T(2), T(2)])),
                // w3 = −v0 in a sum of three terms: kept.
                ins(T(3), Op::Neg(V(0))),
                ins(O(3), Op::Add(vec![T(3), V(1), V(2)])),
                // w4 = w4 − v1 with w4 = v2 first: −(w4 − v1) must not read the new w4.
                ins(T(4), Op::Assign(V(2))),
                ins(T(4), Op::Sub(T(4), V(1))),
                ins(O(4), Op::Neg(T(4))),
                // w5 = −v3 read by o5 = v0 − w5 (→ v0 + v3).
                ins(T(5), Op::Neg(V(3))),
                ins(O(5), Op::Sub(V(0), T(5))),
            ],
            temps: 6,
            outputs: 6,
        };
        let negs = |p: &Program| {
            p.instrs
                .iter()
                .filter(|i| matches!(i.op, Op::Neg(_)))
                .count()
        };
        let f = p.clone().fold_negations();
        assert_eq!(negs(&p), 7);
        // Kept: w2 (read twice), w3 (three-term sum), and o4 = −(w4 − v1), whose
        // difference overwrote its own operand w4.
        assert_eq!(negs(&f), 3, "{:#?}", f.instrs);
        assert!(f.size() < p.size());
        for vars in [[0.3, -1.2, 2.5, 0.7, -0.4], [1.0, 2.0, 3.0, 4.0, 5.0]] {
            assert_eq!(run(&p, &vars), run(&f, &vars));
        }
    }
}
