//! Tokens → [`ast::Robot`]. Syntax errors only; meaning is checked in `valid`.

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

impl Parse for Robot {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let attrs = input.call(syn::Attribute::parse_outer)?;
        let vis: syn::Visibility = input.parse()?;
        let kw: Ident = Ident::parse_any(input).map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected `robot Name { ... }` (optionally `pub robot`)",
            )
        })?;
        if kw != "robot" {
            return Err(syn::Error::new(
                kw.span(),
                "expected the keyword `robot`: `robot Name { ... }`",
            ));
        }
        let name: Ident = input
            .parse()
            .map_err(|e| syn::Error::new(e.span(), "expected the robot's name after `robot`"))?;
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
        };
        while !body.is_empty() {
            let key = Ident::parse_any(&body).map_err(|e| {
                syn::Error::new(e.span(), format!("expected an item: {}", one_of(ITEMS)))
            })?;
            let key_s = key.to_string();
            if !ITEMS.contains(&key_s.as_str()) {
                return Err(syn::Error::new(
                    key.span(),
                    format!(
                        "unknown item `{key_s}`: expected {}{}",
                        one_of(ITEMS),
                        suggest(&key_s, ITEMS)
                    ),
                ));
            }
            if !body.peek(Token![:]) {
                return Err(body.error(format!("expected `:` after `{key_s}`")));
            }
            body.parse::<Token![:]>()?;
            let twice = || syn::Error::new(key.span(), format!("`{key_s}` given twice"));
            match key_s.as_str() {
                "gravity" => {
                    if robot.gravity.is_some() {
                        return Err(twice());
                    }
                    robot.gravity = Some(parse_list(&body, "`gravity: [x, y, z]`")?);
                }
                "joints" => {
                    if robot.joints.is_some() {
                        return Err(twice());
                    }
                    let content = bracketed_after(&body, "joints", "[revolute { ... }, ...]")?;
                    let (content, span) = content;
                    let mut rows = Vec::new();
                    while !content.is_empty() {
                        rows.push(content.parse::<JointRow>()?);
                        if !list_comma(&content, "the joint list")? {
                            break;
                        }
                    }
                    robot.joints = Some((rows, span));
                }
                "convention" => {
                    if robot.convention.is_some() {
                        return Err(twice());
                    }
                    let v: Ident = body.parse().map_err(|e| {
                        syn::Error::new(e.span(), "expected `standard` or `modified`")
                    })?;
                    if v != "standard" && v != "modified" {
                        return Err(syn::Error::new(
                            v.span(),
                            format!("unknown convention `{v}`: expected `standard` (distal DH) or `modified` (Craig's proximal DH){}", suggest(&v.to_string(), &["standard", "modified"])),
                        ));
                    }
                    robot.convention = Some(v);
                }
                "base" | "tool" => {
                    let slot = if key_s == "base" {
                        &mut robot.base
                    } else {
                        &mut robot.tool
                    };
                    if slot.is_some() {
                        return Err(twice());
                    }
                    let (content, span) = bracketed_after(&body, &key_s, "[rotx(..), trans(..)]")?;
                    let mut ts = Vec::new();
                    while !content.is_empty() {
                        ts.push(content.parse::<TransformAst>()?);
                        if !list_comma(&content, "the transform list")? {
                            break;
                        }
                    }
                    *slot = Some((ts, span));
                }
                "links" => {
                    if robot.links.is_some() {
                        return Err(twice());
                    }
                    let (content, span) = bracketed_after(
                        &body,
                        "links",
                        "[{ mass: .., com: .., inertia: .. }, _, ...]",
                    )?;
                    let mut rows = Vec::new();
                    while !content.is_empty() {
                        rows.push(content.parse::<LinkRow>()?);
                        if !list_comma(&content, "the link list")? {
                            break;
                        }
                    }
                    robot.links = Some((rows, span));
                }
                _ => {
                    if robot.budget.is_some() {
                        return Err(twice());
                    }
                    if !body.peek(syn::token::Brace) {
                        return Err(body.error(
                            "expected `{ terms: N, coefficients: N, seconds: S }` after `budget:`",
                        ));
                    }
                    let content;
                    braced!(content in body);
                    let mut fields = Vec::new();
                    while !content.is_empty() {
                        let name = field_name(&content, "`budget`", BUDGET_FIELDS)?;
                        let value = parse_value(&content)?;
                        fields.push(Field { name, value });
                        if !list_comma(&content, "`budget`")? {
                            break;
                        }
                    }
                    robot.budget = Some(BudgetAst { fields });
                }
            }
            if body.is_empty() {
                break;
            }
            if !body.peek(Token![,]) {
                return Err(body.error(format!("expected `,` after the `{key_s}` item")));
            }
            body.parse::<Token![,]>()?;
        }
        if !input.is_empty() {
            return Err(input.error("unexpected tokens after the robot's `{ ... }`"));
        }
        Ok(robot)
    }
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
    let br = bracketed!(content in input);
    Ok((content, br.span.join()))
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
        let k = kind.to_string();
        if !KINDS.contains(&k.as_str()) {
            return Err(syn::Error::new(
                kind.span(),
                format!(
                    "unknown transform `{k}`: expected `rotx`, `roty`, `rotz` or `trans`{}",
                    suggest(&k, KINDS)
                ),
            ));
        }
        if !input.peek(syn::token::Paren) {
            return Err(input.error(format!("expected `(` after `{k}`")));
        }
        let args;
        let p = parenthesized!(args in input);
        let mut vals = Vec::new();
        while !args.is_empty() {
            vals.push(parse_value(&args)?);
            if !list_comma(&args, &format!("`{k}(..)`"))? {
                break;
            }
        }
        Ok(TransformAst {
            kind,
            args: vals,
            span: p.span.join(),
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
        let br = braced!(content in input);
        let mut fields = Vec::new();
        while !content.is_empty() {
            let name = field_name(&content, "a joint", JOINT_FIELDS)?;
            let value = parse_value(&content)?;
            fields.push(Field { name, value });
            if !list_comma(&content, "the joint's fields")? {
                break;
            }
        }
        Ok(JointRow {
            kind,
            fields,
            span: br.span.join(),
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
        let mut fields = Vec::new();
        while !content.is_empty() {
            let name = field_name(&content, "a link", LINK_FIELDS)?;
            let value = if name == "unchecked" {
                let w = Ident::parse_any(&content).map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        "expected `unchecked: inertia` (skips the physical checks of this link's inertia tensor)",
                    )
                })?;
                LinkValue::Word(w)
            } else if content.peek(syn::token::Bracket) {
                let (v, span) = parse_list(&content, "a list")?;
                LinkValue::List(v, span)
            } else if content.peek(Ident) && content.peek2(syn::token::Paren) && {
                let fork = content.fork();
                let id: Ident = fork.parse()?;
                id == "diag"
            } {
                let id: Ident = content.parse()?;
                let args;
                let p = parenthesized!(args in content);
                let mut vals = Vec::new();
                while !args.is_empty() {
                    vals.push(parse_value(&args)?);
                    if !list_comma(&args, "`diag(..)`")? {
                        break;
                    }
                }
                let _ = id;
                LinkValue::Diag(vals, p.span.join())
            } else {
                LinkValue::Scalar(parse_value(&content)?)
            };
            fields.push(Field { name, value });
            if !list_comma(&content, "the link's fields")? {
                break;
            }
        }
        Ok(LinkRow { fields })
    }
}

/// `[v, v, ...]`.
fn parse_list(input: ParseStream, what: &str) -> syn::Result<(Vec<Value>, Span)> {
    if !input.peek(syn::token::Bracket) {
        return Err(input.error(format!("expected {what} `[.., .., ..]`")));
    }
    let content;
    let br = bracketed!(content in input);
    let mut vals = Vec::new();
    while !content.is_empty() {
        vals.push(parse_value(&content)?);
        if !list_comma(&content, "the list")? {
            break;
        }
    }
    Ok((vals, br.span.join()))
}

struct Collect {
    params: Vec<(String, Span)>,
    joint_vars: Vec<(String, Span)>,
    /// The last token consumed.
    last: Span,
    depth: usize,
    operators: usize,
}

impl Collect {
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
        return number(&lit.to_string(), lit.suffix(), lit.span());
    }
    if input.peek(syn::LitFloat) {
        let lit: syn::LitFloat = input.parse()?;
        c.last = lit.span();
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
