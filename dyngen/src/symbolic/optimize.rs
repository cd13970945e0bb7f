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
    })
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
