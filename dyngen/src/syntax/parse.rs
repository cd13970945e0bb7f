//! Tokens → [`ast::Robot`]. Syntax errors only; meaning is checked in `valid`.
//!
//! [`ast::Robot`]: super::ast::Robot

use super::ast::*;
use super::diagnostics::{one_of, range_error, suggest};
use super::spec::{Expr, Ratio};
use crate::model::JointKind;
use proc_macro2::Span;
use syn::ext::IdentExt;
use syn::parse::{Parse, ParseStream};
use syn::{braced, bracketed, parenthesized, Ident, Token};

/// Most levels of parentheses and unary signs in one value.
pub const MAX_DEPTH: usize = 32;
/// Most operators in one value.
pub const MAX_OPERATORS: usize = 256;

/// Most levels of nested brackets, braces and parentheses in a whole description.
pub const MAX_GROUP_DEPTH: usize = 48;

/// Parses a whole description from tokens. Unlike `syn::parse2` it first checks, without
/// recursion, that the tokens are not nested deeper than [`MAX_GROUP_DEPTH`]: syn builds
/// its token buffer recursively, so absurd nesting would overflow the stack.
pub fn parse_tokens(tokens: proc_macro2::TokenStream) -> syn::Result<Robot> {
    let mut stack = vec![tokens.clone().into_iter()];
    while let Some(top) = stack.last_mut() {
        match top.next() {
            Some(proc_macro2::TokenTree::Group(g)) => {
                if stack.len() >= MAX_GROUP_DEPTH {
                    return Err(syn::Error::new(
                        g.span_open(),
                        format!("nested too deeply: at most {MAX_GROUP_DEPTH} levels of brackets, braces and parentheses"),
                    ));
                }
                stack.push(g.stream().into_iter());
            }
            Some(_) => {}
            None => {
                stack.pop();
            }
        }
    }
    syn::parse2(tokens)
}

/// A field name followed by `:`.
fn field_name(input: ParseStream, what: &str, known: &[&str]) -> syn::Result<Ident> {
    let name = Ident::parse_any(input).map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("expected a field of {what}: {}", one_of(known)),
        )
    })?;
    if !input.peek(Token![:]) {
        return Err(input.error(format!("expected `:` after `{name}`")));
    }
    input.parse::<Token![:]>()?;
    Ok(name)
}

/// After an entry of a comma-separated list: the end, or a comma.
fn list_comma(input: ParseStream, what: &str) -> syn::Result<bool> {
    if input.is_empty() {
        return Ok(false);
    }
    if input.peek(Token![,]) {
        input.parse::<Token![,]>()?;
        return Ok(!input.is_empty());
    }
    Err(input.error(format!(
        "expected `,` or the end of {what} (values combine with + - * / ^)"
    )))
}

/// Entries of a comma-separated list up to the end of `content` (a trailing comma
/// allowed); `what` names the list in errors.
fn comma_separated<T>(
    content: ParseStream,
    what: &str,
    mut entry: impl FnMut(ParseStream) -> syn::Result<T>,
) -> syn::Result<Vec<T>> {
    let mut entries = Vec::new();
    while !content.is_empty() {
        entries.push(entry(content)?);
        if !list_comma(content, what)? {
            break;
        }
    }
    Ok(entries)
}

/// `name: value` in a joint or `budget` (`what`, whose fields are `known`).
fn value_field(input: ParseStream, what: &str, known: &[&str]) -> syn::Result<Field<Value>> {
    let name = field_name(input, what, known)?;
    let value = parse_value(input)?;
    Ok(Field { name, value })
}

impl Parse for Robot {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(syn::Attribute::parse_outer)?;
        let vis: syn::Visibility = input.parse()?;
        let name = robot_name(input)?;
        if !input.peek(syn::token::Brace) {
            return Err(input.error(format!("expected `{{` after `robot {name}`")));
        }
        let body;
        braced!(body in input);
        let mut robot = Robot {
            attrs,
            vis,
            name,
            gravity: None,
            joints: None,
            links: None,
            convention: None,
            base: None,
            tool: None,
            budget: None,
            urdf: None,
            last_joint: None,
            lock: None,
            inertial: None,
            snap: None,
            unchecked: None,
            derivatives: None,
        };
        while !body.is_empty() {
            let key = item_key(&body)?;
            item(&body, &key, &mut robot)?;
            if body.is_empty() {
                break;
            }
            if !body.peek(Token![,]) {
                return Err(body.error(format!("expected `,` after the `{key}` item")));
            }
            body.parse::<Token![,]>()?;
        }
        if !input.is_empty() {
            return Err(input.error("unexpected tokens after the robot's `{ ... }`"));
        }
        Ok(robot)
    }
}

/// `robot Name`: the name.
fn robot_name(input: ParseStream) -> syn::Result<Ident> {
    let keyword: Ident = Ident::parse_any(input).map_err(|e| {
        syn::Error::new(
            e.span(),
            "expected `robot Name { ... }` (optionally `pub robot`)",
        )
    })?;
    if keyword != "robot" {
        return Err(syn::Error::new(
            keyword.span(),
            "expected the keyword `robot`: `robot Name { ... }`",
        ));
    }
    input
        .parse()
        .map_err(|e| syn::Error::new(e.span(), "expected the robot's name after `robot`"))
}

/// An item's name (one of [`ITEMS`]) and its `:`.
fn item_key(body: ParseStream) -> syn::Result<Ident> {
    let key = Ident::parse_any(body)
        .map_err(|e| syn::Error::new(e.span(), format!("expected an item: {}", one_of(ITEMS))))?;
    let key_name = key.to_string();
    if !ITEMS.contains(&key_name.as_str()) {
        return Err(syn::Error::new(
            key.span(),
            format!(
                "unknown item `{key_name}`: expected {}{}",
                one_of(ITEMS),
                suggest(&key_name, ITEMS)
            ),
        ));
    }
    if !body.peek(Token![:]) {
        return Err(body.error(format!("expected `:` after `{key_name}`")));
    }
    body.parse::<Token![:]>()?;
    Ok(key)
}

/// The value of the item `key` (after its `:`), into its place in `robot`.
fn item(body: ParseStream, key: &Ident, robot: &mut Robot) -> syn::Result<()> {
    match key.to_string().as_str() {
        "gravity" => once(&mut robot.gravity, key, || {
            parse_list(body, "`gravity: [x, y, z]`")
        }),
        "joints" => once(&mut robot.joints, key, || parse_joints(body)),
        "convention" => once(&mut robot.convention, key, || parse_convention(body)),
        "base" => once(&mut robot.base, key, || parse_transforms(body, "base")),
        "tool" => once(&mut robot.tool, key, || parse_transforms(body, "tool")),
        "links" => once(&mut robot.links, key, || parse_links(body)),
        "urdf" => once(&mut robot.urdf, key, || {
            body.parse::<syn::LitStr>().map_err(|e| {
                syn::Error::new(
                    e.span(),
                    "expected the URDF file's path as a string: `urdf: \"arm.urdf\"`",
                )
            })
        }),
        "last_joint" => once(&mut robot.last_joint, key, || parse_joint_name(body)),
        "lock" => once(&mut robot.lock, key, || parse_lock(body)),
        "inertial" => once(&mut robot.inertial, key, || {
            parse_word(body, &["parameters", "numbers"], "`inertial: parameters` (the file's numbers as defaults of parameters) or `inertial: numbers` (as constants)")
        }),
        "snap" => once(&mut robot.snap, key, || parse_value(body)),
        "unchecked" => once(&mut robot.unchecked, key, || {
            parse_word(body, &["inertia"], "`unchecked: inertia`")
        }),
        "derivatives" => once(&mut robot.derivatives, key, || {
            parse_word(
                body,
                &["true", "false"],
                "`derivatives: true` (emit ∂τ/∂q, ∂τ/∂q̇, ∂q̈/∂(q, q̇, τ) and ∂g/∂q) or `derivatives: false`",
            )
        }),
        _ => once(&mut robot.budget, key, || parse_budget(body)),
    }
}

/// A joint of the URDF file: an identifier or a string literal.
fn parse_joint_name(body: ParseStream) -> syn::Result<JointName> {
    if body.peek(syn::LitStr) {
        let s: syn::LitStr = body.parse()?;
        return Ok(JointName {
            name: s.value(),
            span: s.span(),
        });
    }
    let id = Ident::parse_any(body).map_err(|e| {
        syn::Error::new(
            e.span(),
            "expected a joint of the URDF file, as a name or a string: `panda_joint7` or `\"joint-7\"`",
        )
    })?;
    Ok(JointName {
        name: id.to_string(),
        span: id.span(),
    })
}

/// `lock: { name: value, ... }`.
fn parse_lock(body: ParseStream) -> syn::Result<(Vec<(JointName, Value)>, Span)> {
    if !body.peek(syn::token::Brace) {
        return Err(body.error("expected `{ joint: value, ... }` after `lock:`"));
    }
    let content;
    let braces = braced!(content in body);
    let entries = comma_separated(&content, "`lock`", |c| {
        let name = parse_joint_name(c)?;
        if !c.peek(Token![:]) {
            return Err(c.error(format!(
                "expected `:` and the held value after `{}`",
                name.name
            )));
        }
        c.parse::<Token![:]>()?;
        Ok((name, parse_value(c)?))
    })?;
    Ok((entries, braces.span.join()))
}

/// One of `words`, or an error that says `expected`.
fn parse_word(body: ParseStream, words: &[&str], expected: &str) -> syn::Result<Ident> {
    let word: Ident = Ident::parse_any(body)
        .map_err(|e| syn::Error::new(e.span(), format!("expected {expected}")))?;
    if !words.contains(&word.to_string().as_str()) {
        return Err(syn::Error::new(
            word.span(),
            format!(
                "unknown `{word}`: expected {expected}{}",
                suggest(&word.to_string(), words)
            ),
        ));
    }
    Ok(word)
}

/// Fills `slot` with `parse()`, unless the item `key` has been given before.
fn once<T>(
    slot: &mut Option<T>,
    key: &Ident,
    parse: impl FnOnce() -> syn::Result<T>,
) -> syn::Result<()> {
    if slot.is_some() {
        return Err(syn::Error::new(key.span(), format!("`{key}` given twice")));
    }
    *slot = Some(parse()?);
    Ok(())
}

/// `joints: [revolute { ... }, ...]`.
fn parse_joints(body: ParseStream) -> syn::Result<(Vec<JointRow>, Span)> {
    let (content, span) = bracketed_after(body, "joints", "[revolute { ... }, ...]")?;
    let rows = comma_separated(&content, "the joint list", JointRow::parse)?;
    Ok((rows, span))
}

/// `convention: standard` or `convention: modified`.
fn parse_convention(body: ParseStream) -> syn::Result<Ident> {
    let word: Ident = body
        .parse()
        .map_err(|e| syn::Error::new(e.span(), "expected `standard` or `modified`"))?;
    if word != "standard" && word != "modified" {
        return Err(syn::Error::new(
            word.span(),
            format!("unknown convention `{word}`: expected `standard` (distal DH) or `modified` (Craig's proximal DH){}", suggest(&word.to_string(), &["standard", "modified"])),
        ));
    }
    Ok(word)
}

/// `base: [..]` or `tool: [..]` (`key`).
fn parse_transforms(body: ParseStream, key: &str) -> syn::Result<(Vec<TransformAst>, Span)> {
    let (content, span) = bracketed_after(body, key, "[rotx(..), trans(..)]")?;
    let transforms = comma_separated(&content, "the transform list", TransformAst::parse)?;
    Ok((transforms, span))
}

/// `links: [{ ... }, _, ...]`.
fn parse_links(body: ParseStream) -> syn::Result<(Vec<LinkRow>, Span)> {
    let (content, span) = bracketed_after(
        body,
        "links",
        "[{ mass: .., com: .., inertia: .. }, _, ...]",
    )?;
    let rows = comma_separated(&content, "the link list", LinkRow::parse)?;
    Ok((rows, span))
}

/// `budget: { terms: N, coefficients: N, seconds: S }`.
fn parse_budget(body: ParseStream) -> syn::Result<BudgetAst> {
    if !body.peek(syn::token::Brace) {
        return Err(
            body.error("expected `{ terms: N, coefficients: N, seconds: S }` after `budget:`")
        );
    }
    let content;
    braced!(content in body);
    let fields = comma_separated(&content, "`budget`", |c| {
        value_field(c, "`budget`", BUDGET_FIELDS)
    })?;
    Ok(BudgetAst { fields })
}

/// `[ ... ]` after `key:`, with the brackets' span.
fn bracketed_after<'a>(
    input: ParseStream<'a>,
    key: &str,
    example: &str,
) -> syn::Result<(syn::parse::ParseBuffer<'a>, Span)> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error(format!("expected `{key}: {example}`")));
    }
    let content;
    let brackets = bracketed!(content in input);
    Ok((content, brackets.span.join()))
}

impl Parse for TransformAst {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        const KINDS: &[&str] = &["rotx", "roty", "rotz", "trans"];
        let kind = Ident::parse_any(input).map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected `rotx(angle)`, `roty(angle)`, `rotz(angle)` or `trans(x, y, z)`",
            )
        })?;
        let kind_name = kind.to_string();
        if !KINDS.contains(&kind_name.as_str()) {
            return Err(syn::Error::new(
                kind.span(),
                format!(
                    "unknown transform `{kind_name}`: expected `rotx`, `roty`, `rotz` or `trans`{}",
                    suggest(&kind_name, KINDS)
                ),
            ));
        }
        if !input.peek(syn::token::Paren) {
            return Err(input.error(format!("expected `(` after `{kind_name}`")));
        }
        let args;
        let parens = parenthesized!(args in input);
        let args = comma_separated(&args, &format!("`{kind_name}(..)`"), parse_value)?;
        Ok(TransformAst {
            kind,
            args,
            span: parens.span.join(),
        })
    }
}

impl Parse for JointRow {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        const KINDS: &[&str] = &["revolute", "prismatic"];
        let kind_ident = Ident::parse_any(input).map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected a joint: `revolute { ... }` or `prismatic { ... }`",
            )
        })?;
        let name = kind_ident.to_string();
        let kind = match name.as_str() {
            "revolute" => JointKind::Revolute,
            "prismatic" => JointKind::Prismatic,
            other => {
                return Err(syn::Error::new(
                    kind_ident.span(),
                    format!(
                        "unknown joint kind `{other}`: expected `revolute` or `prismatic`{}",
                        suggest(other, KINDS)
                    ),
                ))
            }
        };
        if !input.peek(syn::token::Brace) {
            return Err(input.error(format!(
                "expected `{{ theta: .., d: .., a: .., alpha: .. }}` after `{name}`"
            )));
        }
        let content;
        let braces = braced!(content in input);
        let fields = comma_separated(&content, "the joint's fields", |c| {
            value_field(c, "a joint", JOINT_FIELDS)
        })?;
        Ok(JointRow {
            kind,
            fields,
            span: braces.span.join(),
        })
    }
}

impl Parse for LinkRow {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        if input.peek(Token![_]) {
            input.parse::<Token![_]>()?;
            return Ok(LinkRow { fields: Vec::new() });
        }
        if !input.peek(syn::token::Brace) {
            return Err(
                input.error("expected a link: `{ mass: .., com: [..], inertia: .. }` or `_`")
            );
        }
        let content;
        braced!(content in input);
        let fields = comma_separated(&content, "the link's fields", |c| {
            let name = field_name(c, "a link", LINK_FIELDS)?;
            let value = link_value(c, &name)?;
            Ok(Field { name, value })
        })?;
        Ok(LinkRow { fields })
    }
}

/// The value of the link field `name`: a word after `unchecked`, else a list, a
/// `diag(..)` or one value.
fn link_value(content: ParseStream, name: &Ident) -> syn::Result<LinkValue> {
    if name == "unchecked" {
        let w = Ident::parse_any(content).map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected `unchecked: inertia` (skips the physical checks of this link's inertia tensor)",
            )
        })?;
        return Ok(LinkValue::Word(w));
    }
    if content.peek(syn::token::Bracket) {
        let (v, span) = parse_list(content, "a list")?;
        return Ok(LinkValue::List(v, span));
    }
    if content.peek(Ident) && content.peek2(syn::token::Paren) && {
        let fork = content.fork();
        let id: Ident = fork.parse()?;
        id == "diag"
    } {
        content.parse::<Ident>()?; // `diag`
        let args;
        let parens = parenthesized!(args in content);
        let vals = comma_separated(&args, "`diag(..)`", parse_value)?;
        return Ok(LinkValue::Diag(vals, parens.span.join()));
    }
    Ok(LinkValue::Scalar(parse_value(content)?))
}

/// `[v, v, ...]`.
fn parse_list(input: ParseStream, what: &str) -> syn::Result<(Vec<Value>, Span)> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error(format!("expected {what} `[.., .., ..]`")));
    }
    let content;
    let brackets = bracketed!(content in input);
    let vals = comma_separated(&content, "the list", parse_value)?;
    Ok((vals, brackets.span.join()))
}

/// What parsing one value gathers besides its expression (passed down as `c`): the
/// names it uses, where it ends, and the counts that bound its size.
struct Collect {
    params: Vec<(String, Span)>,
    joint_vars: Vec<(String, Span)>,
    angles: Vec<(String, Span)>,
    /// The last token consumed.
    last: Span,
    /// Open parentheses and unary signs, at most [`MAX_DEPTH`].
    depth: usize,
    /// Operators so far, at most [`MAX_OPERATORS`].
    operators: usize,
}

impl Collect {
    /// Notes a number written as an angle (`90deg`, `0.3rad`).
    fn angle_literal(&mut self, text: &str, suffix: &str, span: Span) {
        if suffix == "deg" || suffix == "rad" {
            self.angles.push((text.to_string(), span));
        }
    }

    fn operator(&mut self, span: Span) -> syn::Result<()> {
        self.operators += 1;
        if self.operators > MAX_OPERATORS {
            return Err(syn::Error::new(
                span,
                format!("this value is too long: at most {MAX_OPERATORS} operators"),
            ));
        }
        Ok(())
    }
    fn enter(&mut self, span: Span) -> syn::Result<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(syn::Error::new(
                span,
                format!("this value is nested too deeply: at most {MAX_DEPTH} levels of parentheses and signs"),
            ));
        }
        Ok(())
    }
}

const EXPECTED_VALUE: &str =
    "expected a value (a number, an angle, a parameter name or an expression)";

/// A value: the small expression language of the README.
pub fn parse_value(input: ParseStream) -> syn::Result<Value> {
    let start = input.span();
    let mut c = Collect {
        params: Vec::new(),
        joint_vars: Vec::new(),
        angles: Vec::new(),
        last: start,
        depth: 0,
        operators: 0,
    };
    if input.is_empty() || input.peek(Token![,]) {
        return Err(input.error(EXPECTED_VALUE));
    }
    let expr = sum(input, &mut c)?;
    Ok(Value {
        expr,
        span: start,
        end: c.last,
        params: c.params,
        joint_vars: c.joint_vars,
        angles: c.angles,
    })
}

fn sum(input: ParseStream, c: &mut Collect) -> syn::Result<Expr> {
    let mut lhs = product(input, c)?;
    loop {
        if input.peek(Token![+]) {
            let t: Token![+] = input.parse()?;
            c.operator(t.span)?;
            lhs = Expr::Add(Box::new(lhs), Box::new(product(input, c)?));
        } else if input.peek(Token![-]) {
            let t: Token![-] = input.parse()?;
            c.operator(t.span)?;
            lhs = Expr::Sub(Box::new(lhs), Box::new(product(input, c)?));
        } else {
            return Ok(lhs);
        }
    }
}

fn product(input: ParseStream, c: &mut Collect) -> syn::Result<Expr> {
    let mut lhs = unary(input, c)?;
    loop {
        if input.peek(Token![*]) {
            let t: Token![*] = input.parse()?;
            c.operator(t.span)?;
            lhs = Expr::Mul(Box::new(lhs), Box::new(unary(input, c)?));
        } else if input.peek(Token![/]) {
            let slash: Token![/] = input.parse()?;
            c.operator(slash.span)?;
            let divisor_start = input.span();
            let rhs = unary(input, c)?;
            if let Some((r, p)) = rhs.as_rational_plus_pi() {
                if r.is_zero() && p.is_zero() {
                    return Err(range_error(
                        divisor_start,
                        c.last,
                        "division by zero: this divisor is 0",
                    ));
                }
            }
            lhs = Expr::Div(Box::new(lhs), Box::new(rhs));
        } else {
            return Ok(lhs);
        }
    }
}

fn unary(input: ParseStream, c: &mut Collect) -> syn::Result<Expr> {
    if input.peek(Token![-]) || input.peek(Token![+]) {
        let neg = input.peek(Token![-]);
        let span = input.span();
        if neg {
            input.parse::<Token![-]>()?;
        } else {
            input.parse::<Token![+]>()?;
        }
        c.operator(span)?;
        c.enter(span)?;
        let x = unary(input, c)?;
        c.depth -= 1;
        return Ok(if neg { Expr::Neg(Box::new(x)) } else { x });
    }
    let base = atom(input, c)?;
    if input.peek(Token![^]) {
        let t: Token![^] = input.parse()?;
        c.operator(t.span)?;
        let lit: syn::LitInt = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected an integer exponent from 0 to 16 after `^`",
            )
        })?;
        c.last = lit.span();
        if !lit.suffix().is_empty() {
            return Err(syn::Error::new(lit.span(), "an exponent takes no suffix"));
        }
        let n: u32 = lit
            .base10_parse()
            .ok()
            .filter(|n| *n <= 16)
            .ok_or_else(|| syn::Error::new(lit.span(), "exponents are integers from 0 to 16"))?;
        return Ok(Expr::Pow(Box::new(base), n));
    }
    Ok(base)
}

fn number(text: &str, suffix: &str, span: Span) -> syn::Result<Expr> {
    let digits = &text[..text.len() - suffix.len()];
    let r = match Ratio::parse_decimal(digits) {
        Some(r) => r,
        None if digits.starts_with("0x") || digits.starts_with("0o") || digits.starts_with("0b") => {
            return Err(syn::Error::new(
                span,
                format!("`{text}`: write numbers in decimal (hexadecimal, octal and binary are not taken)"),
            ))
        }
        None => {
            return Err(syn::Error::new(
                span,
                format!(
                    "`{text}` is too large or too precise to be taken exactly \
                     (numbers are exact rationals with at most 38 digits)"
                ),
            ))
        }
    };
    match suffix {
        "" => Ok(Expr::Num(r)),
        "deg" => {
            let per_deg = Ratio::new(1, 180).expect("nonzero");
            Ok(Expr::Mul(
                Box::new(Expr::Num(
                    r.checked_mul(per_deg)
                        .ok_or_else(|| syn::Error::new(span, "number too large"))?,
                )),
                Box::new(Expr::Pi),
            ))
        }
        "rad" => Ok(Expr::Num(r)),
        other => Err(syn::Error::new(
            span,
            format!("unknown suffix `{other}`: numbers are plain, or angles with `deg` or `rad`"),
        )),
    }
}

fn atom(input: ParseStream, c: &mut Collect) -> syn::Result<Expr> {
    if input.peek(syn::token::Paren) {
        let content;
        let p = parenthesized!(content in input);
        c.enter(p.span.open())?;
        if content.is_empty() {
            return Err(syn::Error::new(p.span.join(), EXPECTED_VALUE));
        }
        let e = sum(&content, c)?;
        if !content.is_empty() {
            return Err(content.error("expected `)` or an operator (+ - * / ^)"));
        }
        c.depth -= 1;
        c.last = p.span.close();
        return Ok(e);
    }
    if input.peek(syn::LitInt) {
        let lit: syn::LitInt = input.parse()?;
        c.last = lit.span();
        c.angle_literal(&lit.to_string(), lit.suffix(), lit.span());
        return number(&lit.to_string(), lit.suffix(), lit.span());
    }
    if input.peek(syn::LitFloat) {
        let lit: syn::LitFloat = input.parse()?;
        c.last = lit.span();
        c.angle_literal(&lit.to_string(), lit.suffix(), lit.span());
        return number(&lit.to_string(), lit.suffix(), lit.span());
    }
    if input.peek(Ident::peek_any) {
        let id = Ident::parse_any(input)?;
        c.last = id.span();
        let name = id.to_string();
        if input.peek(syn::token::Paren) {
            return Err(syn::Error::new(
                id.span(),
                format!(
                    "unknown function `{name}`: values are numbers, angles (`30deg`, `pi/6`), \
                     parameter names and + - * / ^ (no functions; `diag(..)` is only an inertia)"
                ),
            ));
        }
        if name == "pi" || name == "PI" {
            c.angles.push((name, id.span()));
            return Ok(Expr::Pi);
        }
        if is_joint_var(&name) {
            c.joint_vars.push((name, id.span()));
            return Ok(Expr::JointVar);
        }
        c.params.push((name.clone(), id.span()));
        return Ok(Expr::Param(name));
    }
    if input.peek(syn::Lit) {
        let lit: syn::Lit = input.parse()?;
        return Err(syn::Error::new(
            lit.span(),
            "expected a number, an angle or a parameter name",
        ));
    }
    Err(input.error(EXPECTED_VALUE))
}

/// `q` or `q<digits>`.
pub fn is_joint_var(name: &str) -> bool {
    name == "q"
        || (name.len() > 1
            && name.starts_with('q')
            && name[1..].chars().all(|c| c.is_ascii_digit()))
}
