//! An evaluator of emitted code for the emitter's unit tests: runs the statements and
//! expressions the emitter writes (`let` patterns, assignments, sums and products,
//! `cpu.mul_add` and its kin, sin/cos, the LDLᵀ pivot checks, `ArrayStorage`) over
//! `f64`, so that a test checks what the code computes, not how it is spelled.
//!
//! The CPU's operations are evaluated unfused (`a * b + c`): the baseline's results.

use proc_macro2::TokenStream;
use quote::quote;
use std::collections::HashMap;
use syn::{BinOp, Expr, Lit, Pat, Stmt, UnOp};

/// A value of emitted code.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Value {
    /// A scalar.
    Num(f64),
    /// A comparison's result.
    Bool(bool),
    /// An array or tuple; a matrix is its list of columns (`ArrayStorage`'s layout).
    List(Vec<Value>),
    /// `Err(NotPositiveDefinite { index, .. })`.
    NotPositiveDefinite(usize),
}

impl Value {
    /// The scalar.
    pub(super) fn num(&self) -> f64 {
        match self {
            Value::Num(x) => *x,
            other => panic!("not a number: {other:?}"),
        }
    }

    /// The entries of a list.
    pub(super) fn list(&self) -> &[Value] {
        match self {
            Value::List(v) => v,
            other => panic!("not a list: {other:?}"),
        }
    }

    /// The entries of an `SVector` (one column), or of a list of numbers.
    pub(super) fn vector(&self) -> Vec<f64> {
        match self.list() {
            [Value::List(column)] => column.iter().map(Value::num).collect(),
            entries => entries.iter().map(Value::num).collect(),
        }
    }

    /// The entries of an `SMatrix` (a list of columns), row-major.
    pub(super) fn matrix_rows(&self) -> Vec<Vec<f64>> {
        let columns: Vec<Vec<f64>> = self
            .list()
            .iter()
            .map(|c| c.list().iter().map(Value::num).collect())
            .collect();
        let rows = columns.first().map_or(0, Vec::len);
        (0..rows)
            .map(|i| columns.iter().map(|c| c[i]).collect())
            .collect()
    }
}

/// A vector input as the emitted code reads it (`x.data.0[0]`: one column).
pub(super) fn column(x: &[f64]) -> Value {
    Value::List(vec![Value::List(
        x.iter().copied().map(Value::Num).collect(),
    )])
}

/// The variables in scope.
#[derive(Default)]
pub(super) struct Machine {
    vars: HashMap<String, Value>,
}

/// Where evaluation goes on: `Err` carries the value of a `return`.
type Flow = Result<Value, Value>;

impl Machine {
    /// With these inputs in scope.
    pub(super) fn with(inputs: &[(&str, Value)]) -> Self {
        let vars = inputs
            .iter()
            .map(|(name, v)| (name.to_string(), v.clone()))
            .collect();
        Machine { vars }
    }

    /// A variable's value.
    pub(super) fn get(&self, name: &str) -> &Value {
        self.vars
            .get(name)
            .unwrap_or_else(|| panic!("`{name}` is not in scope"))
    }

    /// Runs `body` (statements, then the value of its last expression) as a block.
    pub(super) fn run(&mut self, body: &TokenStream) -> Value {
        let block: syn::Block =
            syn::parse2(quote!({ #body })).unwrap_or_else(|e| panic!("{e}: {body}"));
        self.block(&block).unwrap_or_else(|returned| returned)
    }

    fn block(&mut self, block: &syn::Block) -> Flow {
        let mut last = Value::List(Vec::new());
        for stmt in &block.stmts {
            last = Value::List(Vec::new());
            match stmt {
                Stmt::Local(local) => {
                    let value = match &local.init {
                        Some(init) => Some(self.expr(&init.expr)?),
                        None => None,
                    };
                    self.bind(&local.pat, value);
                }
                Stmt::Expr(e, semi) => {
                    let v = self.expr(e)?;
                    if semi.is_none() {
                        last = v;
                    }
                }
                other => panic!("a statement the evaluator does not know: {other:?}"),
            }
        }
        Ok(last)
    }

    /// Binds a `let` pattern; `None` declares its names (`let (mut w0,): (T,);`).
    fn bind(&mut self, pat: &Pat, value: Option<Value>) {
        match pat {
            Pat::Ident(p) => {
                let v = value.unwrap_or(Value::Num(f64::NAN));
                self.vars.insert(p.ident.to_string(), v);
            }
            Pat::Wild(_) => {}
            Pat::Type(p) => self.bind(&p.pat, value),
            Pat::Slice(syn::PatSlice { elems, .. }) | Pat::Tuple(syn::PatTuple { elems, .. }) => {
                for (i, p) in elems.iter().enumerate() {
                    let v = value.as_ref().map(|v| v.list()[i].clone());
                    self.bind(p, v);
                }
            }
            other => panic!("a pattern the evaluator does not know: {other:?}"),
        }
    }

    fn exprs<'e>(&mut self, es: impl IntoIterator<Item = &'e Expr>) -> Result<Vec<Value>, Value> {
        es.into_iter().map(|e| self.expr(e)).collect()
    }

    fn expr(&mut self, e: &Expr) -> Flow {
        Ok(match e {
            Expr::Lit(l) => match &l.lit {
                Lit::Float(x) => Value::Num(x.base10_parse().expect("a float")),
                Lit::Int(x) => Value::Num(x.base10_parse().expect("an integer")),
                other => panic!("a literal the evaluator does not know: {other:?}"),
            },
            Expr::Path(p) => {
                let name = p.path.segments.last().expect("a name").ident.to_string();
                self.get(&name).clone()
            }
            Expr::Paren(p) => self.expr(&p.expr)?,
            Expr::Group(g) => self.expr(&g.expr)?,
            Expr::Block(b) => self.block(&b.block)?,
            Expr::Array(a) => Value::List(self.exprs(&a.elems)?),
            Expr::Tuple(t) => Value::List(self.exprs(&t.elems)?),
            Expr::Repeat(r) => {
                let v = self.expr(&r.expr)?;
                let n = self.expr(&r.len)?.num() as usize;
                Value::List(vec![v; n])
            }
            Expr::Field(f) => self.expr(&f.base)?,
            Expr::Index(i) => {
                let base = self.expr(&i.expr)?;
                match self.expr(&i.index)? {
                    Value::Num(k) => base.list()[k as usize].clone(),
                    // `m[(i, j)]`: row i of column j.
                    Value::List(ij) => {
                        base.list()[ij[1].num() as usize].list()[ij[0].num() as usize].clone()
                    }
                    other => panic!("an index the evaluator does not know: {other:?}"),
                }
            }
            Expr::Unary(u) => match (u.op, self.expr(&u.expr)?) {
                (UnOp::Neg(_), Value::Num(x)) => Value::Num(-x),
                (UnOp::Not(_), Value::Bool(b)) => Value::Bool(!b),
                (op, v) => panic!("{op:?} of {v:?}"),
            },
            Expr::Binary(b) => {
                let (x, y) = (self.expr(&b.left)?.num(), self.expr(&b.right)?.num());
                match b.op {
                    BinOp::Add(_) => Value::Num(x + y),
                    BinOp::Sub(_) => Value::Num(x - y),
                    BinOp::Mul(_) => Value::Num(x * y),
                    BinOp::Div(_) => Value::Num(x / y),
                    BinOp::Gt(_) => Value::Bool(x > y),
                    BinOp::Lt(_) => Value::Bool(x < y),
                    BinOp::Eq(_) => Value::Bool(x == y),
                    op => panic!("an operator the evaluator does not know: {op:?}"),
                }
            }
            Expr::Assign(a) => {
                let v = self.expr(&a.right)?;
                self.assign(&a.left, v)?;
                Value::List(Vec::new())
            }
            Expr::If(i) => match self.expr(&i.cond)? {
                Value::Bool(true) => self.block(&i.then_branch)?,
                Value::Bool(false) => match &i.else_branch {
                    Some((_, e)) => self.expr(e)?,
                    None => Value::List(Vec::new()),
                },
                other => panic!("a condition that is not a comparison: {other:?}"),
            },
            Expr::Return(r) => {
                let v = match &r.expr {
                    Some(e) => self.expr(e)?,
                    None => Value::List(Vec::new()),
                };
                return Err(v);
            }
            Expr::Call(c) => self.call(c)?,
            Expr::MethodCall(m) => self.method(m)?,
            other => panic!(
                "an expression the evaluator does not know: {}",
                quote!(#other)
            ),
        })
    }

    fn assign(&mut self, place: &Expr, v: Value) -> Result<(), Value> {
        match place {
            Expr::Path(p) => {
                let name = p.path.get_ident().expect("a variable").to_string();
                self.vars.insert(name, v);
            }
            Expr::Index(i) => {
                let k = self.expr(&i.index)?.num() as usize;
                let Expr::Path(p) = &*i.expr else {
                    panic!("an assignment into {}", quote!(#i))
                };
                let name = p.path.get_ident().expect("an array").to_string();
                match self.vars.get_mut(&name) {
                    Some(Value::List(entries)) => entries[k] = v,
                    other => panic!("`{name}` is not an array: {other:?}"),
                }
            }
            other => panic!("an assignment into {}", quote!(#other)),
        }
        Ok(())
    }

    /// Calls by the last segment of the path: constants of `T`, conversions, the
    /// nalgebra constructors (their one argument), `Ok`, `Err`, `sin_cos`.
    fn call(&mut self, c: &syn::ExprCall) -> Flow {
        let Expr::Path(p) = &*c.func else {
            panic!("a call of {}", quote!(#c))
        };
        let name = p.path.segments.last().expect("a name").ident.to_string();
        Ok(match name.as_str() {
            "zero" => Value::Num(0.0),
            "one" => Value::Num(1.0),
            "convert" | "from_array_storage" | "ArrayStorage" | "Ok" => self.expr(&c.args[0])?,
            "Err" => {
                let Expr::Struct(s) = &c.args[0] else {
                    panic!("an error that is not NotPositiveDefinite: {}", quote!(#c))
                };
                let index = s
                    .fields
                    .iter()
                    .find(|f| matches!(&f.member, syn::Member::Named(m) if m == "index"))
                    .expect("an index");
                Value::NotPositiveDefinite(self.expr(&index.expr)?.num() as usize)
            }
            "sin_cos" => {
                let x = self.expr(&c.args[0])?.num();
                Value::List(vec![Value::Num(x.sin()), Value::Num(x.cos())])
            }
            other => panic!("a function the evaluator does not know: {other}"),
        })
    }

    /// `cpu.mul_add(a, b, c)` = a b + c, `cpu.mul_sub(a, b, c)` = a b − c,
    /// `cpu.neg_mul_add(a, b, c)` = c − a b, `cpu.sin_cos_all([x, …])`, `x.powi(e)`,
    /// `x.signum()`.
    fn method(&mut self, m: &syn::ExprMethodCall) -> Flow {
        let name = m.method.to_string();
        let args = self.exprs(&m.args)?;
        Ok(match (name.as_str(), args.as_slice()) {
            ("mul_add", [a, b, c]) => Value::Num(a.num() * b.num() + c.num()),
            ("mul_sub", [a, b, c]) => Value::Num(a.num() * b.num() - c.num()),
            ("neg_mul_add", [a, b, c]) => Value::Num(c.num() - a.num() * b.num()),
            ("sin_cos_all", [angles]) => {
                let x: Vec<f64> = angles.list().iter().map(Value::num).collect();
                let sin = x.iter().map(|x| Value::Num(x.sin())).collect();
                let cos = x.iter().map(|x| Value::Num(x.cos())).collect();
                Value::List(vec![Value::List(sin), Value::List(cos)])
            }
            ("powi", [e]) => Value::Num(self.expr(&m.receiver)?.num().powi(e.num() as i32)),
            ("signum", []) => Value::Num(self.expr(&m.receiver)?.num().signum()),
            _ => panic!("a method the evaluator does not know: {}", quote!(#m)),
        })
    }
}
