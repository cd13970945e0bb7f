//! The emitter's unit tests: the generated items of two derived arms, read back with
//! `syn`, and what emitted bodies compute, run by [`super::test_eval`] against the
//! programs and polynomials they come from.

use super::super::optimize::{Instr, Op, Program, Slot};
use super::super::spec::Ratio;
use super::super::test_arms::PLANAR_2R;
use super::super::{derive, Budget, Derivation, PolyData, Term};
use super::body::{by_coefficient, finish, rectangular, symmetric, var_ident, vector, Body};
use super::derivatives::d_dvar;
use super::dispatch::worth_dispatching;
use super::program::program_body;
use super::solve::{ldlt_factor, ldlt_inverse, ldlt_solve, Pattern};
use super::test_eval::{column, Machine, Value};
use super::{emit, Names};
use crate::model::JointKind;
use proc_macro2::TokenStream;
use quote::{format_ident, quote, ToTokens};
use std::sync::OnceLock;

/// An RPR arm with a twist, an absorbed offset, friction and a rotor, with the
/// derivative functions.
const ARM: &str = "
    robot Arm {
        gravity: [0, -g0, 0],
        joints: [
            revolute { theta: q1 + 0.3, d: d1, a: l1, alpha: 55deg, viscous: fv1 },
            prismatic { theta: 0, d: q2, a: 0, alpha: -90deg, coulomb: fc2 },
            revolute { theta: q3, d: 0, a: l3, alpha: 0, rotor: jm3 },
        ],
        links: [{}, {}, {}],
        derivatives: true,
    }";

fn derived(text: &str) -> Derivation {
    let spec = crate::syntax::parse_str(text).expect("valid").spec;
    derive(&spec, Budget::default()).expect("derives")
}

fn arm() -> &'static Derivation {
    static ARM_DERIVATION: OnceLock<Derivation> = OnceLock::new();
    ARM_DERIVATION.get_or_init(|| derived(ARM))
}

fn planar() -> &'static Derivation {
    static PLANAR_DERIVATION: OnceLock<Derivation> = OnceLock::new();
    PLANAR_DERIVATION.get_or_init(|| derived(PLANAR_2R))
}

/// Every generated item of `d` as model `Arm`, parsed.
fn emitted(d: &Derivation) -> syn::File {
    let names = Names {
        model: format_ident!("Arm"),
        params: format_ident!("ArmParams"),
        vis: quote!(pub),
        attrs: quote!(),
    };
    syn::parse2(emit(d, &names)).expect("the emitted items parse")
}

/// The inherent `impl Arm` blocks' items.
fn inherent(file: &syn::File) -> Vec<&syn::ImplItem> {
    file.items
        .iter()
        .filter_map(|item| match item {
            syn::Item::Impl(i) if i.trait_.is_none() => Some(i),
            _ => None,
        })
        .filter(|i| i.self_ty.to_token_stream().to_string() == "Arm")
        .flat_map(|i| &i.items)
        .collect()
}

/// The functions of the inherent blocks: name, argument names, body, in order.
fn functions(file: &syn::File) -> Vec<(String, Vec<String>, String)> {
    inherent(file)
        .into_iter()
        .filter_map(|item| match item {
            syn::ImplItem::Fn(f) => Some(f),
            _ => None,
        })
        .map(|f| {
            let args = f
                .sig
                .inputs
                .iter()
                .map(|a| match a {
                    syn::FnArg::Typed(t) => t.pat.to_token_stream().to_string(),
                    syn::FnArg::Receiver(_) => "self".to_string(),
                })
                .collect();
            (
                f.sig.ident.to_string(),
                args,
                f.block.to_token_stream().to_string(),
            )
        })
        .collect()
}

/// The inherent constants: name and value.
fn constants(file: &syn::File) -> Vec<(String, &syn::ImplItemConst)> {
    inherent(file)
        .into_iter()
        .filter_map(|item| match item {
            syn::ImplItem::Const(c) => Some((c.ident.to_string(), c)),
            _ => None,
        })
        .collect()
}

/// A constant array's string entries.
fn strings(c: &syn::ImplItemConst) -> Vec<String> {
    let syn::Expr::Array(a) = &c.expr else {
        panic!("{} is not an array", c.ident)
    };
    a.elems
        .iter()
        .map(|e| match e {
            syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Str(s),
                ..
            }) => s.value(),
            other => panic!("not a string: {}", other.to_token_stream()),
        })
        .collect()
}

/// A constant's integer value.
fn integer(c: &syn::ImplItemConst) -> usize {
    match &c.expr {
        syn::Expr::Lit(syn::ExprLit {
            lit: syn::Lit::Int(i),
            ..
        }) => i.base10_parse().expect("an integer"),
        other => panic!("not an integer: {}", other.to_token_stream()),
    }
}

/// The functions of every model, with their arguments, as docs/generated-code.md
/// lists them.
const FUNCTIONS: [(&str, &[&str]); 12] = [
    ("coefficients", &["p"]),
    ("mass_matrix", &["q", "a"]),
    ("coriolis_matrix", &["q", "qd", "a"]),
    ("coriolis_vector", &["q", "qd", "a"]),
    ("gravity", &["q", "a"]),
    ("nonlinear_effects", &["q", "qd", "a"]),
    ("inverse_dynamics", &["q", "qd", "qdd", "a"]),
    ("friction", &["qd", "a"]),
    ("kinetic_energy", &["q", "qd", "a"]),
    ("potential_energy", &["q", "a"]),
    ("regressor", &["q", "qd", "qdd"]),
    ("forward_dynamics", &["q", "qd", "tau", "a"]),
];

/// The functions of `derivatives: true`.
const DERIVATIVE_FUNCTIONS: [(&str, &[&str]); 5] = [
    (
        "inverse_dynamics_with_derivatives",
        &["q", "qd", "qdd", "a"],
    ),
    ("inverse_dynamics_derivatives", &["q", "qd", "qdd", "a"]),
    ("gravity_derivative", &["q", "a"]),
    ("forward_dynamics_factored", &["q", "qd", "tau", "a"]),
    ("forward_dynamics_derivatives", &["q", "qd", "tau", "a"]),
];

/// Each function once with its arguments, and its hidden `__name` body (taking `cpu`
/// first) where it has one; `CPU_DISPATCHED` names exactly the functions that call
/// `dispatch`, in emission order, and follows the calls between them.
fn check_items(d: &Derivation, with_derivatives: bool) {
    let file = emitted(d);
    let fns = functions(&file);
    let mut expected: Vec<(&str, &[&str])> = FUNCTIONS.to_vec();
    if with_derivatives {
        expected.extend(DERIVATIVE_FUNCTIONS);
    }
    let public: Vec<&(String, Vec<String>, String)> =
        fns.iter().filter(|f| !f.0.starts_with("__")).collect();
    let mut names: Vec<&str> = public.iter().map(|f| f.0.as_str()).collect();
    names.sort_unstable();
    let mut wanted: Vec<&str> = expected.iter().map(|e| e.0).collect();
    wanted.sort_unstable();
    assert_eq!(names, wanted, "each generated function once");
    for (name, args) in &expected {
        let f = public.iter().find(|f| f.0 == *name).expect("listed");
        assert_eq!(f.1, *args, "{name}'s arguments");
        let hidden: Vec<_> = fns.iter().filter(|h| h.0 == format!("__{name}")).collect();
        if ["coefficients", "friction"].contains(name) {
            assert!(hidden.is_empty(), "{name} has no hidden body");
            continue;
        }
        assert_eq!(hidden.len(), 1, "one __{name}");
        assert_eq!(hidden[0].1[0], "cpu");
        assert_eq!(&hidden[0].1[1..], *args, "__{name}'s arguments");
    }
    let consts = constants(&file);
    let dispatched = strings(consts.iter().find(|c| c.0 == "CPU_DISPATCHED").unwrap().1);
    let calling: Vec<&str> = public
        .iter()
        .filter(|f| f.2.contains(":: dyngen :: cpu :: dispatch"))
        .map(|f| f.0.as_str())
        .collect();
    assert_eq!(dispatched, calling, "CPU_DISPATCHED, in emission order");
    let has = |name: &str| dispatched.iter().any(|n| n == name);
    if d.programs.forward.is_none() && (has("mass_matrix") || has("inverse_dynamics")) {
        assert!(has("forward_dynamics"), "it runs a function with a copy");
    }
    if with_derivatives {
        let group = [
            "inverse_dynamics_with_derivatives",
            "forward_dynamics_factored",
            "forward_dynamics_derivatives",
        ];
        assert!(
            group.iter().all(|n| has(n)) || !group.iter().any(|n| has(n)),
            "the forward derivatives' group has a copy together: {dispatched:?}"
        );
        assert_eq!(
            has("inverse_dynamics_derivatives"),
            has("inverse_dynamics_with_derivatives")
        );
    }
    // `model` is behind `__with_alloc!`; the trait impls call the inherent functions.
    let macros: Vec<String> = inherent(&file)
        .into_iter()
        .filter_map(|i| match i {
            syn::ImplItem::Macro(m) => Some(m.to_token_stream().to_string()),
            _ => None,
        })
        .collect();
    assert_eq!(macros.len(), 1);
    assert!(
        macros[0].contains("fn model (p : & ArmParams)"),
        "{}",
        macros[0]
    );
    let traits: Vec<String> = file
        .items
        .iter()
        .filter_map(|item| match item {
            syn::Item::Impl(i) if i.self_ty.to_token_stream().to_string() == "Arm" => i
                .trait_
                .as_ref()
                .and_then(|t| t.1.segments.last())
                .map(|s| s.ident.to_string()),
            _ => None,
        })
        .collect();
    let wanted_traits: &[&str] = if with_derivatives {
        &["Dynamics", "Derivatives"]
    } else {
        &["Dynamics"]
    };
    assert_eq!(traits, wanted_traits);
}

#[test]
fn every_function_once_with_its_arguments_and_copy() {
    check_items(arm(), true);
    check_items(planar(), false);
}

/// The sizes, names and arrays of the constants agree with the derivation, and every
/// array constant holds as many entries as its type says.
#[test]
fn constants_agree_with_the_derivation() {
    let d = arm();
    let file = emitted(d);
    let consts = constants(&file);
    let get = |name: &str| consts.iter().find(|c| c.0 == name).expect(name).1;
    assert_eq!(integer(get("N")), 3);
    assert_eq!(integer(get("K")), d.coefficient_count());
    assert_eq!(integer(get("K_DYNAMICS")), d.k_dynamics);
    assert_eq!(integer(get("SIN_COS_CALLS")), 2, "two revolute joints");
    let names: Vec<String> = (1..=d.coefficient_count())
        .map(|i| format!("a{i}"))
        .collect();
    assert_eq!(strings(get("COEFFICIENT_NAMES")), names);
    assert_eq!(strings(get("PARAMETER_NAMES")), d.params);
    for (name, c) in &consts {
        let (syn::Type::Array(t), syn::Expr::Array(a)) = (&c.ty, &c.expr) else {
            continue;
        };
        let len: usize = match &t.len {
            syn::Expr::Lit(syn::ExprLit {
                lit: syn::Lit::Int(i),
                ..
            }) => i.base10_parse().expect("a length"),
            other => panic!("{name}: {}", other.to_token_stream()),
        };
        assert_eq!(a.elems.len(), len, "{name}");
    }
    // M is symmetric: so are its formulas and their LaTeX.
    for name in ["MASS_MATRIX_FORMULAS", "MASS_MATRIX_LATEX"] {
        let m = strings(get(name));
        for i in 0..3 {
            for j in 0..3 {
                assert_eq!(m[i * 3 + j], m[j * 3 + i], "{name} ({i}, {j})");
            }
        }
    }
    // OPERATION_COUNTS: the first five rows of OPERATIONS, each a generated function.
    let rows = |name: &str| -> Vec<String> {
        let syn::Expr::Array(a) = &get(name).expr else {
            panic!("{name}")
        };
        a.elems
            .iter()
            .map(|e| match e {
                syn::Expr::Tuple(t) => t.elems[0].to_token_stream().to_string(),
                other => panic!("{}", other.to_token_stream()),
            })
            .collect()
    };
    let (counts, operations) = (rows("OPERATION_COUNTS"), rows("OPERATIONS"));
    assert_eq!(counts[..], operations[..5]);
    let fns = functions(&file);
    for name in &operations {
        let name = name.trim_matches('"');
        assert!(fns.iter().any(|f| f.0 == name), "{name} is generated");
    }
}

/// The stage-2 variables of `d` at a state: s_i, c_i of the derivation's angle
/// (q_i with its absorbed offset), q, q̇, q̈, sign q̇ (sign 0 = 0), then a.
fn layout_values(d: &Derivation, q: &[f64], qd: &[f64], qdd: &[f64], a: &[f64]) -> Vec<f64> {
    let n = d.joint_count();
    let angle = |i: usize| q[i] + d.absorbed_offset(i).unwrap_or(0.0);
    let sign = |x: f64| if x == 0.0 { 0.0 } else { x.signum() };
    let mut v = Vec::new();
    v.extend((0..n).map(|i| angle(i).sin()));
    v.extend((0..n).map(|i| angle(i).cos()));
    v.extend_from_slice(q);
    v.extend_from_slice(qd);
    v.extend_from_slice(qdd);
    v.extend(qd.iter().map(|&x| sign(x)));
    v.extend_from_slice(a);
    v
}

/// A spread of values: x_i = offset + i·step, folded into about ±1.
fn values(count: usize, offset: f64, step: f64) -> Vec<f64> {
    (0..count)
        .map(|i| ((offset + step * i as f64) * 1.7).sin() * 1.3)
        .collect()
}

/// Runs `body` (reading q, q̇, q̈, a) and returns the vector it ends in.
fn run(body: &TokenStream, q: &[f64], qd: &[f64], qdd: &[f64], a: &[f64]) -> Vec<f64> {
    let inputs = [
        ("q", column(q)),
        ("qd", column(qd)),
        ("qdd", column(qdd)),
        ("a", column(a)),
    ];
    Machine::with(&inputs).run(body).vector()
}

fn assert_close(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
            "{what}[{i}]: {g} where the program gives {w}"
        );
    }
}

/// Every program of the arm, lowered (fused products, sin/cos prologue, inputs read
/// from `q.data`), computes what the program does.
#[test]
fn lowered_programs_compute_their_programs() {
    let d = arm();
    let n = d.joint_count();
    let (q, qd) = (values(n, 0.4, 0.9), values(n, -0.7, 1.3));
    let (qdd, a) = (
        values(n, 1.1, 0.6),
        values(d.coefficient_count(), 0.2, 0.37),
    );
    let vars = layout_values(d, &q, &qd, &qdd, &a);
    let pr = &d.programs;
    let derivatives = pr.derivatives.as_ref().expect("derivatives: true");
    let mut programs: Vec<(&str, &Program)> = vec![
        ("mass", &pr.mass),
        ("coriolis", &pr.coriolis),
        ("coriolis_vector", &pr.coriolis_vector),
        ("gravity", &pr.gravity),
        ("nonlinear_effects", &pr.nonlinear_effects),
        ("inverse_dynamics", pr.inverse_dynamics.program()),
        ("inverse derivatives", &derivatives.inverse),
        ("gravity derivative", &derivatives.gravity),
    ];
    programs.extend(pr.regressor.iter().map(|p| ("regressor", p)));
    programs.extend(pr.forward.iter().map(|p| ("forward", p)));
    let inputs = ["q", "qd", "qdd", "a"];
    for (name, prog) in programs {
        let body = program_body(d, prog, &inputs, |o, _| vector(o));
        assert_close(&run(&body, &q, &qd, &qdd, &a), &prog.eval(&vars), name);
    }
}

/// A hand-built program with every operation, products fused into sums and
/// differences, temporaries reused (a product whose factor is overwritten before its
/// reader must not be fused) and an output read by its own instruction.
#[test]
fn a_hand_built_program_is_lowered_as_it_computes() {
    let d = arm();
    let a = |k: usize| Slot::Var(d.a_start() + k);
    let (t, o) = (Slot::Temp, Slot::Out);
    let ins = |out: Slot, op: Op| Instr { out, op };
    let prog = Program {
        instrs: vec![
            ins(t(0), Op::Mul(vec![a(0), a(1)])),
            ins(t(1), Op::Add(vec![t(0), a(2)])),
            ins(t(0), Op::Mul(vec![t(1), a(3)])),
            ins(t(1), Op::Neg(a(4))),
            ins(o(0), Op::Sub(t(1), t(0))),
            ins(o(1), Op::Pow(t(1), 3)),
            ins(t(2), Op::Mul(vec![a(0), a(5)])),
            ins(o(2), Op::Sub(t(2), a(1))),
            ins(t(3), Op::Mul(vec![a(2), a(3)])),
            ins(o(3), Op::Sub(a(4), t(3))),
            ins(o(4), Op::Pow(a(5), -1)),
            ins(o(5), Op::Pow(a(0), 5)),
            ins(o(6), Op::Assign(Slot::Const(2.5))),
            ins(o(6), Op::Add(vec![o(6), Slot::Const(-1.5), a(1)])),
            ins(t(4), Op::Mul(vec![a(2), a(2)])),
            ins(t(5), Op::Mul(vec![a(3), a(4)])),
            ins(o(7), Op::Add(vec![a(0), t(4), t(5)])),
            ins(o(8), Op::Pow(a(1), 2)),
        ],
        temps: 6,
        outputs: 9,
    };
    let body = program_body(d, &prog, &["a"], |o, _| vector(o));
    let text = body.to_string();
    for op in ["cpu . mul_add", "cpu . mul_sub", "cpu . neg_mul_add"] {
        assert!(text.contains(op), "{op} in {text}");
    }
    let n = d.joint_count();
    let zero = vec![0.0; n];
    let a = values(d.coefficient_count(), 0.3, 0.71);
    let vars = layout_values(d, &zero, &zero, &zero, &a);
    assert_close(
        &run(&body, &zero, &zero, &zero, &a),
        &prog.eval(&vars),
        "program",
    );
}

/// Σ coeff·Π x^e at `vars`.
fn evaluate(p: &PolyData, vars: &[f64]) -> f64 {
    p.terms
        .iter()
        .map(|t| {
            let mono: f64 = t
                .vars
                .iter()
                .map(|&(v, e)| vars[v].powi(e.into()))
                .product();
            t.coeff.to_f64() * mono
        })
        .sum()
}

fn term(num: i128, den: i128, vars: &[(usize, u16)]) -> Term {
    Term {
        coeff: Ratio::new(num, den).expect("a ratio"),
        vars: vars.to_vec(),
    }
}

/// `Body::linear` writes Σ_k a_k P_k as it evaluates, sharing monomials and repeated
/// sub-polynomials; `finish` reads the inputs and sin/cos it needs.
#[test]
fn linear_bodies_compute_their_polynomials() {
    let d = planar();
    let n = d.joint_count();
    let (s2, c2, qd1, qd2, sg1) = (1, n + 1, 3 * n, 3 * n + 1, 5 * n);
    let ak = |k: usize| d.a_start() + k;
    let entry = |extra: i128| PolyData {
        terms: vec![
            term(1, 1, &[(ak(0), 1)]),
            term(2, 1, &[(c2, 1), (ak(1), 1)]),
            term(-3, 4, &[(s2, 1), (qd1, 2), (qd2, 1), (ak(1), 1)]),
            term(5, 2, &[(qd1, 2), (qd2, 1), (ak(2), 1)]),
            term(extra, 3, &[(c2, 2), (sg1, 1), (ak(3), 1)]),
            term(7, 1, &[(s2, 1)]),
        ],
    };
    let entries = [entry(1), entry(-2), entry(1)];
    let vi = var_ident(d);
    let mut body = Body::new(&vi);
    let exprs: Vec<TokenStream> = entries
        .iter()
        .map(|p| body.linear(p, d.a_start()))
        .collect();
    // Entries 0 and 2 are the same polynomial: their groups are shared.
    assert_eq!(exprs[0].to_string(), exprs[2].to_string());
    let tokens = finish(d, body, &["q", "qd", "a"], vector(&exprs));
    let (q, qd) = (values(n, 0.2, 1.1), [0.8, -1.3]);
    let a = values(d.coefficient_count(), 0.5, 0.3);
    let vars = layout_values(d, &q, &qd, &[0.0; 2], &a);
    let want: Vec<f64> = entries.iter().map(|p| evaluate(p, &vars)).collect();
    assert_close(&run(&tokens, &q, &qd, &[0.0; 2], &a), &want, "linear");
    // The groups by coefficient, in order of first appearance, a_k taken out.
    let groups = by_coefficient(&entries[0], d.a_start());
    let keys: Vec<usize> = groups.iter().map(|g| g.0).collect();
    assert_eq!(keys, [ak(0), ak(1), ak(2), ak(3), usize::MAX]);
    assert!(groups
        .iter()
        .flat_map(|g| &g.1)
        .all(|t| t.vars.iter().all(|&(v, _)| v < d.a_start())));
}

/// `symmetric` mirrors the upper triangle through one intermediate per entry;
/// `rectangular` lays out row-major entries as `ArrayStorage`'s columns.
#[test]
fn matrices_are_laid_out_by_columns() {
    let d = planar();
    let vi = var_ident(d);
    let mut body = Body::new(&vi);
    let lit = |x: f64| {
        let l = proc_macro2::Literal::f64_unsuffixed(x);
        quote!(#l)
    };
    let upper: Vec<TokenStream> = (0..9)
        .map(|e| {
            if e % 3 >= e / 3 {
                lit(e as f64)
            } else {
                quote!()
            }
        })
        .collect();
    let m = symmetric(3, upper, &mut body);
    assert_eq!(body.next, 3, "one intermediate per off-diagonal pair");
    let mut lets = TokenStream::new();
    lets.extend(body.lets.iter().cloned());
    let matrix = rectangular(3, 3, &m);
    let rows = Machine::default()
        .run(&quote!(let (mut w0, mut w1, mut w2): (T, T, T); #lets #matrix))
        .matrix_rows();
    let upper_value = |i: usize, j: usize| (i.min(j) * 3 + i.max(j)) as f64;
    for (i, row) in rows.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            assert_eq!(*x, upper_value(i, j), "({i}, {j})");
        }
    }
    let wide: Vec<TokenStream> = (0..6).map(|e| lit(e as f64)).collect();
    let rows = Machine::default()
        .run(&rectangular(2, 3, &wide))
        .matrix_rows();
    assert_eq!(rows, [[0.0, 1.0, 2.0], [3.0, 4.0, 5.0]]);
}

/// Two symmetric positive definite 4×4 matrices with zeros: M_02 = M_13 = 0, so L_31
/// is a fill-in and M⁻¹ is dense; and two 2×2 blocks, so L and M⁻¹ are block-diagonal.
const SPARSE: [[[f64; 4]; 4]; 2] = [
    [
        [4.0, 1.0, 0.0, 0.5],
        [1.0, 3.0, 0.7, 0.0],
        [0.0, 0.7, 2.5, 0.3],
        [0.5, 0.0, 0.3, 2.0],
    ],
    [
        [4.0, 1.0, 0.0, 0.0],
        [1.0, 3.0, 0.0, 0.0],
        [0.0, 0.0, 2.5, 0.3],
        [0.0, 0.0, 0.3, 2.0],
    ],
];

/// M's entries as emitted code reads them: a name where M can be nonzero, zero
/// elsewhere (the program never writes those).
fn entry_names(nonzero: &[bool]) -> Vec<TokenStream> {
    (0..16)
        .map(|e| {
            if nonzero[e] {
                let v = format_ident!("m{}_{}", e / 4, e % 4);
                quote!(#v)
            } else {
                quote!(T::zero())
            }
        })
        .collect()
}

fn machine_with(m: &[[f64; 4]; 4], b: &[f64]) -> Machine {
    let mut inputs: Vec<(String, Value)> = Vec::new();
    for (i, row) in m.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            inputs.push((format!("m{i}_{j}"), Value::Num(*x)));
        }
    }
    for (i, x) in b.iter().enumerate() {
        inputs.push((format!("b{i}"), Value::Num(*x)));
    }
    let named: Vec<(&str, Value)> = inputs
        .iter()
        .map(|(n, v)| (n.as_str(), v.clone()))
        .collect();
    Machine::with(&named)
}

/// The unrolled LDLᵀ solves M x = b and inverts M, leaving out the entries its
/// pattern proves zero (the inverse is zero exactly there), and stops at the first
/// pivot that is not positive.
#[test]
fn the_unrolled_ldlt_solves_and_inverts() {
    let b = [1.0, -2.0, 0.5, 3.0];
    let rhs: Vec<TokenStream> = (0..4usize)
        .map(|i| {
            let v = format_ident!("b{}", i);
            quote!(#v)
        })
        .collect();
    for (which, m) in SPARSE.iter().enumerate() {
        let nonzero: Vec<bool> = m.iter().flatten().map(|x| *x != 0.0).collect();
        let p = Pattern::new(4, &nonzero);
        assert_eq!(p.l(3, 1), which == 0, "L_31 fills in in the first");
        assert!(!p.l(2, 0), "L_20 stays zero");
        let names = entry_names(&nonzero);
        let x = machine_with(m, &b)
            .run(&ldlt_solve(&p, &names, &rhs))
            .vector();
        for (i, row) in m.iter().enumerate() {
            let mx: f64 = row.iter().zip(&x).map(|(a, x)| a * x).sum();
            assert!(
                (mx - b[i]).abs() < 1e-12,
                "{which}, row {i}: {mx} for {}",
                b[i]
            );
        }
        let factor = ldlt_factor(&p, &names);
        let (inverse, matrix) = ldlt_inverse(&p);
        let inv = machine_with(m, &b)
            .run(&quote!(#factor #inverse #matrix))
            .matrix_rows();
        let reference = nalgebra::Matrix4::from_fn(|i, j| m[i][j])
            .try_inverse()
            .expect("invertible");
        let mut left_out = 0;
        for (i, row) in inv.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                assert!((x - reference[(i, j)]).abs() < 1e-12, "{which}: ({i}, {j})");
                assert_eq!(p.inv(i, j), reference[(i, j)].abs() > 1e-15, "({i}, {j})");
                left_out += usize::from(!p.inv(i, j));
            }
        }
        assert_eq!(left_out, [0, 8][which], "the zeros of M⁻¹ left out");
    }
    // Pivot 2 is M_22 − 0.7²/(3 − 1/4) ≈ M_22 − 0.18: negative for M_22 = 0.1.
    let mut bad = SPARSE[0];
    bad[2][2] = 0.1;
    let nonzero: Vec<bool> = bad.iter().flatten().map(|x| *x != 0.0).collect();
    let p = Pattern::new(4, &nonzero);
    let out = machine_with(&bad, &b).run(&ldlt_solve(&p, &entry_names(&nonzero), &rhs));
    assert_eq!(out, Value::NotPositiveDefinite(2));
}

/// ∂p/∂x term by term agrees with a central difference.
#[test]
fn polynomial_derivatives_match_differences() {
    let p = PolyData {
        terms: vec![
            term(3, 1, &[(0, 2), (1, 1)]),
            term(5, 2, &[(1, 1)]),
            term(-2, 1, &[]),
            term(1, 3, &[(0, 3), (2, 2)]),
        ],
    };
    let x = [0.7, -1.2, 0.4];
    for v in 0..3 {
        let dp = d_dvar(&p, v);
        let h = 1e-5;
        let (mut up, mut down) = (x, x);
        up[v] += h;
        down[v] -= h;
        let difference = (evaluate(&p, &up) - evaluate(&p, &down)) / (2.0 * h);
        assert!(
            (evaluate(&dp, &x) - difference).abs() < 1e-8,
            "∂/∂x{v}: {} against {difference}",
            evaluate(&dp, &x)
        );
    }
    assert!(d_dvar(&p, 3).terms.is_empty(), "no term has x3");
}

/// A body has a copy from [`worth_dispatching`]'s 32 fused multiply–adds (counted in
/// nested groups too), or with `sin_cos_all`.
#[test]
fn dispatch_needs_sin_cos_or_enough_fused_products() {
    let fused = |count: usize| -> TokenStream {
        let calls = (0..count).map(|i| {
            let w = format_ident!("w{}", i);
            if i % 2 == 0 {
                quote!(#w = cpu.mul_add(x, y, z);)
            } else {
                quote!(#w = { cpu.neg_mul_add(x, y, z) };)
            }
        });
        quote!(#(#calls)*)
    };
    assert!(!worth_dispatching(&fused(31)));
    assert!(worth_dispatching(&fused(32)));
    assert!(!worth_dispatching(
        &quote!(x.mul_add(y, z); mul_add(x, y, z))
    ));
    assert!(worth_dispatching(
        &quote!(let ([s1, s2], [c1, c2]) = cpu.sin_cos_all([q1, q2]);)
    ));
    assert!(!worth_dispatching(
        &quote!(let (s1, c1) = ::dyngen::trig::sin_cos(q1);)
    ));
}

/// The joint kinds the tests' arms have, so the prologue's paths are covered.
#[test]
fn the_arms_have_the_joints_the_tests_need() {
    assert_eq!(
        arm().kinds,
        [
            JointKind::Revolute,
            JointKind::Prismatic,
            JointKind::Revolute
        ]
    );
    assert!(arm().absorbed_offset(0).is_some(), "q1 + 0.3 is absorbed");
    assert!(
        arm().coefficient_count() >= 6,
        "the hand-built program reads a1 … a6"
    );
    assert!(planar().coefficient_count() >= 4);
}
