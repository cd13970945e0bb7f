//! Lowering an optimised [`Program`] (Symbolica's evaluator or the Newton–Euler form)
//! to statements: intermediates in the scalars `w0`, `w1`, …, outputs in the array `o`,
//! and products fused into the sum that reads them as multiply–adds (`cpu.mul_add`,
//! [`crate::fma`]).

use super::super::optimize::{reads, Chains, Op, Program, Slot};
use super::super::Derivation;
use super::body::{declare_temps, prologue, tlit, SUM_CHUNK};
use proc_macro2::{Literal, TokenStream};
use quote::{format_ident, quote};
use std::collections::BTreeSet;

/// A body from an optimised program: intermediates in `w0`, `w1`, …, outputs in `o`,
/// then `shape` builds the result from `o`'s entries.
pub(super) fn program_body(
    d: &Derivation,
    prog: &Program,
    inputs: &[&str],
    shape: impl Fn(&[TokenStream], &mut BTreeSet<usize>) -> TokenStream,
) -> TokenStream {
    let mut used = BTreeSet::new();
    let mut slot = |s: &Slot| -> TokenStream {
        match s {
            Slot::Var(v) => {
                used.insert(*v);
                let id = format_ident!("{}", d.var_name(*v));
                quote!(#id)
            }
            Slot::Const(c) => tlit(*c),
            Slot::Temp(i) => {
                let id = format_ident!("w{}", i);
                quote!(#id)
            }
            Slot::Out(i) => {
                let i = Literal::usize_unsuffixed(*i);
                quote!(o[#i])
            }
        }
    };
    let fuse = fused_products(prog);
    let mut stmts = Vec::with_capacity(prog.instrs.len());
    for (at, ins) in prog.instrs.iter().enumerate() {
        if fuse.into[at].is_some() {
            continue;
        }
        let out = slot(&ins.out);
        // The products fused into this instruction, by operand position.
        let factors = |k: usize| -> Option<(Slot, Slot)> {
            let i = fuse.from[at].iter().find(|(pos, _)| *pos == k)?.1;
            match &prog.instrs[i].op {
                Op::Mul(v) => Some((v[0].clone(), v[1].clone())),
                _ => None,
            }
        };
        let fused = !fuse.from[at].is_empty();
        // A long sum's partial sums go to its destination (same additions in the same
        // order), unless the instruction reads that slot itself.
        let reads_out = reads(&ins.op).into_iter().any(|r| *r == ins.out)
            || fuse.from[at].iter().any(|(_, i)| {
                reads(&prog.instrs[*i].op)
                    .into_iter()
                    .any(|r| *r == ins.out)
            });
        let mut partial = Vec::new();
        let dest = out.clone();
        let mut flush = |e: TokenStream| -> TokenStream {
            if reads_out {
                return e;
            }
            partial.push(quote!(#dest = #e;));
            dest.clone()
        };
        let rhs = match &ins.op {
            Op::Add(v) if fused => fused_sum(v, &factors, &mut slot, &mut flush),
            Op::Sub(a, b) if fused => fused_difference(a, b, &factors, &mut slot),
            op => plain(op, &mut slot, &mut flush),
        };
        stmts.extend(partial);
        stmts.push(quote!(#out = #rhs;));
    }
    let temps = prog.temps;
    let outs = prog.outputs;
    let outputs: Vec<TokenStream> = (0..outs)
        .map(|i| {
            let i = Literal::usize_unsuffixed(i);
            quote!(o[#i])
        })
        .collect();
    let result = shape(&outputs, &mut used);
    let pro = prologue(d, &used, inputs);
    let w = declare_temps(temps, quote!(T));
    quote!(#pro #w let mut o = [T::zero(); #outs]; #(#stmts)* #result)
}

/// A sum with products fused into it: the plain operands added, then each product by
/// `cpu.mul_add`.
fn fused_sum(
    v: &[Slot],
    factors: &dyn Fn(usize) -> Option<(Slot, Slot)>,
    slot: &mut dyn FnMut(&Slot) -> TokenStream,
    flush: &mut dyn FnMut(TokenStream) -> TokenStream,
) -> TokenStream {
    let mut plain = Vec::new();
    let mut products = Vec::new();
    for (k, part) in v.iter().enumerate() {
        match factors(k) {
            Some(pq) => products.push(pq),
            None => plain.push(slot(part)),
        }
    }
    let (mut steps, total) = (1, plain.len() + products.len());
    let mut bound = |e: TokenStream, steps: &mut usize| {
        *steps += 1;
        if steps.is_multiple_of(SUM_CHUNK) && *steps < total {
            flush(e)
        } else {
            e
        }
    };
    let mut expr = match plain.split_first() {
        Some((first, rest)) => {
            let mut e = first.clone();
            for part in rest {
                e = bound(quote!(#e + #part), &mut steps);
            }
            e
        }
        None => {
            let (p, q) = products.remove(0);
            let (p, q) = (slot(&p), slot(&q));
            quote!(#p * #q)
        }
    };
    for (p, q) in products {
        let (p, q) = (slot(&p), slot(&q));
        expr = bound(quote!(cpu.mul_add(#p, #q, #expr)), &mut steps);
    }
    expr
}

/// A difference with one or both operands a fused product: `cpu.mul_sub`, or
/// `cpu.neg_mul_add` when only the subtrahend is one.
fn fused_difference(
    a: &Slot,
    b: &Slot,
    factors: &dyn Fn(usize) -> Option<(Slot, Slot)>,
    slot: &mut dyn FnMut(&Slot) -> TokenStream,
) -> TokenStream {
    match (factors(0), factors(1)) {
        (Some((p, q)), other) => {
            let (p, q) = (slot(&p), slot(&q));
            let c = match other {
                Some((x, y)) => {
                    let (x, y) = (slot(&x), slot(&y));
                    quote!(#x * #y)
                }
                None => slot(b),
            };
            quote!(cpu.mul_sub(#p, #q, #c))
        }
        (None, Some((p, q))) => {
            let (p, q, c) = (slot(&p), slot(&q), slot(a));
            quote!(cpu.neg_mul_add(#p, #q, #c))
        }
        (None, None) => unreachable!("a fused instruction has a fused operand"),
    }
}

/// An instruction without fused products.
fn plain(
    op: &Op,
    slot: &mut dyn FnMut(&Slot) -> TokenStream,
    flush: &mut dyn FnMut(TokenStream) -> TokenStream,
) -> TokenStream {
    match op {
        Op::Add(v) | Op::Mul(v) => {
            let plus = matches!(op, Op::Add(_));
            let mut expr = TokenStream::new();
            for (k, part) in v.iter().map(&mut *slot).enumerate() {
                expr = match (k, plus) {
                    (0, _) => part,
                    (_, true) => quote!(#expr + #part),
                    (_, false) => quote!(#expr * #part),
                };
                if (k + 1).is_multiple_of(SUM_CHUNK) && k + 1 < v.len() {
                    expr = flush(expr);
                }
            }
            if v.is_empty() {
                expr = if plus {
                    quote!(T::zero())
                } else {
                    quote!(T::one())
                };
            }
            expr
        }
        Op::Pow(b, e) => {
            let b = slot(b);
            let e = *e as i32;
            match e {
                2 => quote!(#b * #b),
                3 => quote!(#b * #b * #b),
                -1 => quote!(T::one() / #b),
                _ => quote!(#b.powi(#e)),
            }
        }
        Op::Sub(a, b) => {
            let (a, b) = (slot(a), slot(b));
            quote!(#a - #b)
        }
        Op::Neg(a) => {
            let a = slot(a);
            quote!(-#a)
        }
        Op::Assign(v) => slot(v),
    }
}

/// Which products are fused into the sum that uses them ([`crate::fma`]).
struct Fusion {
    /// For a product instruction: the instruction it is fused into.
    into: Vec<Option<usize>>,
    /// For a sum or difference: (operand position, product instruction) fused into it.
    from: Vec<Vec<(usize, usize)>>,
}

/// A two-factor product into a temporary is fused into the sum or difference that
/// reads it when that is its only use and neither factor is overwritten in between
/// (the programs reuse temporaries; [`Chains`]).
fn fused_products(prog: &Program) -> Fusion {
    let n = prog.instrs.len();
    let mut fusion = Fusion {
        into: vec![None; n],
        from: vec![Vec::new(); n],
    };
    let ch = Chains::new(prog);
    for (i, ins) in prog.instrs.iter().enumerate() {
        let (Op::Mul(v), Slot::Temp(_)) = (&ins.op, &ins.out) else {
            continue;
        };
        let Some((j, k)) = ch.single_reader(i) else {
            continue;
        };
        // The factors move from instruction i to j: none may be rewritten in between
        // (output slots included; Symbolica's programs reuse them too).
        let moved = |s: &Slot| ch.overwritten(s, i, j);
        if v.len() != 2 || v.iter().any(moved) {
            continue;
        }
        let ok = match &prog.instrs[j].op {
            Op::Add(w) => w.len() >= 2,
            Op::Sub(..) => true,
            _ => false,
        };
        if ok {
            fusion.into[i] = Some(j);
            fusion.from[j].push((k, i));
        }
    }
    fusion
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(s: &Slot) -> TokenStream {
        match s {
            Slot::Var(i) => {
                let id = format_ident!("x{}", i);
                quote!(#id)
            }
            other => panic!("{other:?}"),
        }
    }

    /// A 1,000-operand sum (as Symbolica's evaluator may export for an expanded entry)
    /// leaves its partial sums every [`SUM_CHUNK`] operands, in order, so no emitted
    /// expression nests deeper than that; the same for a sum of fused products.
    #[test]
    fn long_sums_flush_their_partial_sums() {
        let v: Vec<Slot> = (0..1000).map(Slot::Var).collect();
        let mut parts = Vec::new();
        let mut flush = |e: TokenStream| {
            parts.push(e.to_string());
            quote!(acc)
        };
        let rhs = plain(&Op::Add(v.clone()), &mut var, &mut flush).to_string();
        assert_eq!(parts.len(), 3);
        assert!(parts[0].starts_with("x0 + x1 ") && parts[0].ends_with("+ x255"));
        assert!(parts[1].starts_with("acc + x256 ") && parts[1].ends_with("+ x511"));
        assert!(
            rhs.starts_with("acc + x768 ") && rhs.ends_with("+ x999"),
            "{rhs}"
        );
        for p in parts.iter().chain([&rhs]) {
            assert!(p.matches(" + ").count() <= SUM_CHUNK, "{p}");
        }
        // Every operand a fused product: nested mul_adds, flushed the same way.
        let factors = |k: usize| Some((Slot::Var(2 * k), Slot::Var(2 * k + 1)));
        let mut parts = Vec::new();
        let mut flush = |e: TokenStream| {
            parts.push(e.to_string());
            quote!(acc)
        };
        let rhs = fused_sum(&v[..600], &factors, &mut var, &mut flush).to_string();
        assert_eq!(parts.len(), 2);
        assert!(parts[1].contains("acc"), "{}", parts[1]);
        for p in parts.iter().chain([&rhs]) {
            assert!(p.matches("mul_add").count() <= SUM_CHUNK, "{p}");
        }
        assert!(rhs.contains("x1198 , x1199 , "), "{rhs}");
    }
}
