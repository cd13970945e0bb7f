//! The parsed input as plain types, with spans kept for error messages.
//!
//! Grammar (see the README for examples):
//!
//! ```text
//! input   := attr* vis 'robot' Ident '{' item (',' item)* ','? '}'
//! item    := 'gravity' ':' vector
//!          | 'convention' ':' ('standard' | 'modified')
//!          | ('base' | 'tool') ':' '[' transform (',' transform)* ','? ']'
//!          | 'joints'  ':' '[' joint (',' joint)* ','? ']'
//!          | 'links'   ':' '[' link  (',' link)*  ','? ']'
//!          | 'budget'  ':' '{' ('terms' | 'coefficients' | 'seconds') ':' value, ... '}'
//!          | 'urdf' ':' LitStr              (instead of joints, links and convention)
//!          | 'last_joint' ':' name  |  'lock' ':' '{' name ':' value, ... '}'
//!          | 'inertial' ':' ('parameters' | 'numbers')  |  'snap' ':' value
//!          | 'unchecked' ':' 'inertia'
//!          | 'derivatives' ':' ('true' | 'false')  (emit the derivative functions)
//! name    := Ident | LitStr                 (a joint of the URDF file)
//! transform := ('rotx' | 'roty' | 'rotz') '(' value ')' | 'trans' '(' value ',' value ',' value ')'
//! joint   := ('revolute' | 'prismatic') '{' field (',' field)* ','? '}'
//!            fields theta d a alpha, optional viscous coulomb rotor
//! link    := '{' field (',' field)* ','? '}' | '_'
//!            fields mass com inertia, and `unchecked: inertia` to skip the physical
//!            checks of a numeric inertia tensor
//! vector  := '[' value ',' value ',' value ']'
//! inertia := '[' value × 6 ']' | 'diag' '(' value × 3 ')'
//! value   := sum;  sum := product (('+'|'-') product)*;  product := unary (('*'|'/') unary)*
//! unary   := '-' unary | power;  power := atom ('^' Int)?
//! atom    := Int | Float | Int'deg' | Float'deg' | Ident | '(' value ')'
//! ```

use super::spec::Expr;
use crate::model::JointKind;
use proc_macro2::Span;

// The names of the grammar above, for messages and suggestions.
/// The robot's items.
pub const ITEMS: &[&str] = &[
    "gravity",
    "convention",
    "base",
    "tool",
    "joints",
    "links",
    "budget",
    "urdf",
    "last_joint",
    "lock",
    "inertial",
    "snap",
    "unchecked",
    "derivatives",
];
/// The items that only a URDF robot takes.
pub const URDF_ITEMS: &[&str] = &["last_joint", "lock", "inertial", "snap", "unchecked"];
/// Fields of a joint row.
pub const JOINT_FIELDS: &[&str] = &["theta", "d", "a", "alpha", "viscous", "coulomb", "rotor"];
/// Fields of a link entry.
pub const LINK_FIELDS: &[&str] = &["mass", "com", "inertia", "unchecked"];
/// Fields of `budget`.
pub const BUDGET_FIELDS: &[&str] = &["terms", "coefficients", "seconds"];

/// A value slot as written, with the spans of the names it uses.
#[derive(Clone, Debug)]
pub struct Value {
    /// What it means.
    pub expr: Expr,
    /// The value's first token.
    pub span: Span,
    /// The value's last token (errors about the whole value cover `span..end`).
    pub end: Span,
    /// Parameter names with where they occur.
    pub params: Vec<(String, Span)>,
    /// Joint-variable spellings (`q`, `q3`) with where they occur.
    pub joint_vars: Vec<(String, Span)>,
    /// Angle literals (`90deg`, `0.3rad`, `pi`) with where they occur.
    pub angles: Vec<(String, Span)>,
}

/// A named field `name: value` of a joint or link row.
#[derive(Clone, Debug)]
pub struct Field<T> {
    /// The field's name as written.
    pub name: syn::Ident,
    /// Its value.
    pub value: T,
}

/// What a link field holds.
#[derive(Clone, Debug)]
pub enum LinkValue {
    /// One value.
    Scalar(Value),
    /// A bracketed list `[v, ...]`.
    List(Vec<Value>, Span),
    /// `diag(v, v, v)`.
    Diag(Vec<Value>, Span),
    /// A bare word: `unchecked: inertia`.
    Word(syn::Ident),
}

/// One row of the DH table.
#[derive(Clone, Debug)]
pub struct JointRow {
    /// `revolute` or `prismatic`.
    pub kind: JointKind,
    /// The fields in the order written.
    pub fields: Vec<Field<Value>>,
    /// The row's braces.
    pub span: Span,
}

/// One link's inertial data (`_` or `{}` for all defaults).
#[derive(Clone, Debug)]
pub struct LinkRow {
    /// The fields in the order written (none for `_`).
    pub fields: Vec<Field<LinkValue>>,
}

/// One elementary transform of `base` or `tool`.
#[derive(Clone, Debug)]
pub struct TransformAst {
    /// `rotx`, `roty`, `rotz` or `trans`.
    pub kind: syn::Ident,
    /// The arguments.
    pub args: Vec<Value>,
    /// The parentheses.
    pub span: Span,
}

/// `budget: { terms: N, coefficients: N, seconds: S }`.
#[derive(Clone, Debug)]
pub struct BudgetAst {
    /// The fields in the order written.
    pub fields: Vec<Field<Value>>,
}

/// A joint of a URDF file, named as an identifier or a string literal.
#[derive(Clone, Debug)]
pub struct JointName {
    /// The name.
    pub name: String,
    /// Where it is written.
    pub span: Span,
}

/// The whole `dynamics!` input.
#[derive(Clone, Debug)]
pub struct Robot {
    /// Outer attributes (doc comments), carried to the generated type.
    pub attrs: Vec<syn::Attribute>,
    /// Visibility of the generated items.
    pub vis: syn::Visibility,
    /// The model's name.
    pub name: syn::Ident,
    /// `gravity: [..]` and its brackets.
    pub gravity: Option<(Vec<Value>, Span)>,
    /// `joints: [..]` and its brackets.
    pub joints: Option<(Vec<JointRow>, Span)>,
    /// `links: [..]` and its brackets.
    pub links: Option<(Vec<LinkRow>, Span)>,
    /// `convention: standard | modified`.
    pub convention: Option<syn::Ident>,
    /// `base: [..]` and its brackets.
    pub base: Option<(Vec<TransformAst>, Span)>,
    /// `tool: [..]` and its brackets.
    pub tool: Option<(Vec<TransformAst>, Span)>,
    /// `budget: { .. }`.
    pub budget: Option<BudgetAst>,
    /// `urdf: "path"`: the arm from a URDF file (relative to the crate's manifest
    /// directory, or the description file's directory in the command-line tool).
    pub urdf: Option<syn::LitStr>,
    /// `last_joint: name`: the chain's last moving joint.
    pub last_joint: Option<JointName>,
    /// `lock: { name: value, .. }`: joints held fixed, and the braces.
    pub lock: Option<(Vec<(JointName, Value)>, Span)>,
    /// `inertial: parameters | numbers`.
    pub inertial: Option<syn::Ident>,
    /// `snap: tolerance` (rad) for angles near multiples of π/2.
    pub snap: Option<Value>,
    /// `unchecked: inertia` (a URDF robot: no physical checks of its inertias).
    pub unchecked: Option<syn::Ident>,
    /// `derivatives: true | false`: whether the derivative functions are emitted.
    pub derivatives: Option<syn::Ident>,
}
