//! [`ast::Robot`] → [`RobotSpec`]: every user mistake becomes a spanned error.
//!
//! Beyond the shape of the input this checks names (a parameter must be a usable,
//! unambiguous field name that means one thing) and numeric inertial data (no negative
//! mass; an inertia tensor must be positive semidefinite and satisfy the triangle
//! inequality unless the link says `unchecked: inertia`).

use super::ast::*;
use super::diagnostics::{range_error, suggest};
use super::spec::{Elementary, Expr, JointSpec, Ratio, RobotSpec};
use crate::model::{Convention, JointKind};
use proc_macro2::Span;

/// Most joints the derivation accepts.
pub const MAX_JOINTS: usize = 12;

/// The derivation's limits as the input sets them (`budget: { ... }`); `None` keeps
/// the default.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Limits {
    /// Most terms in any single polynomial of the derivation.
    pub terms: Option<usize>,
    /// Most dynamic coefficients.
    pub coefficients: Option<usize>,
    /// Most seconds of derivation (waiting for the Symbolica lock not counted).
    pub seconds: Option<f64>,
}

/// A checked description: what the derivation needs.
#[derive(Clone, Debug)]
pub struct Validated {
    /// The robot.
    pub spec: RobotSpec,
    /// The derivation's limits.
    pub limits: Limits,
}

/// Collects errors so the user sees all of them at once.
#[derive(Default)]
struct Errors(Option<syn::Error>);

impl Errors {
    fn add(&mut self, e: syn::Error) {
        match &mut self.0 {
            Some(all) => all.combine(e),
            None => self.0 = Some(e),
        }
    }
    fn push(&mut self, span: Span, msg: impl std::fmt::Display) {
        self.add(syn::Error::new(span, msg));
    }
    /// An error covering a whole value.
    fn at(&mut self, v: &Value, msg: impl std::fmt::Display) {
        self.add(range_error(v.span, v.end, msg));
    }
}

const RUST_KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen",
];

/// What physical quantity a slot holds, for telling apart two uses of one name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Quantity {
    Length,
    Angle,
    Mass,
    Inertia,
    Gravity,
    Viscous,
    Coulomb,
    Rotor,
}

impl Quantity {
    fn describe(self) -> &'static str {
        match self {
            Quantity::Length => "a length",
            Quantity::Angle => "an angle",
            Quantity::Mass => "a mass",
            Quantity::Inertia => "a moment of inertia",
            Quantity::Gravity => "a component of gravity",
            Quantity::Viscous => "a viscous friction coefficient",
            Quantity::Coulomb => "a Coulomb friction",
            Quantity::Rotor => "a rotor inertia",
        }
    }
}

/// A name written as a whole value (up to sign), or generated for an omitted slot.
struct Use {
    name: String,
    quantity: Quantity,
    /// The slot, for messages: "the mass of link 2".
    slot: String,
    /// The slot's systematic default name (`m2`), if it has one.
    own: Option<String>,
    /// Where it is written; `None` when dyngen generates it.
    at: Option<(Span, Span)>,
}

/// The inertial slots' systematic names: prefix and what they are.
const SYSTEMATIC: [(&str, &str); 10] = [
    ("m", "the mass"),
    ("cx", "the x coordinate of the centre of mass"),
    ("cy", "the y coordinate of the centre of mass"),
    ("cz", "the z coordinate of the centre of mass"),
    ("Ixx", "the inertia xx"),
    ("Iyy", "the inertia yy"),
    ("Izz", "the inertia zz"),
    ("Ixy", "the inertia xy"),
    ("Ixz", "the inertia xz"),
    ("Iyz", "the inertia yz"),
];

/// The slot a systematic name stands for in an `n`-joint robot: `m2` → "the mass of
/// link 2".
fn systematic(name: &str, n: usize) -> Option<String> {
    SYSTEMATIC.iter().find_map(|(prefix, what)| {
        let digits = name.strip_prefix(prefix)?;
        let i: usize = digits.parse().ok()?;
        (format!("{prefix}{i}") == name && (1..=n).contains(&i))
            .then(|| format!("{what} of link {i}"))
    })
}

/// The name a whole value consists of (up to sign), if it is one name.
fn bare(e: &Expr) -> Option<&str> {
    match e {
        Expr::Param(p) => Some(p),
        Expr::Neg(x) => bare(x),
        _ => None,
    }
}

/// The value as an exact rational, when it is a plain number (no parameter, no π).
fn constant(e: &Expr) -> Option<Ratio> {
    match e.as_rational_plus_pi() {
        Some((r, p)) if p.is_zero() => Some(r),
        _ => None,
    }
}

fn show(r: Ratio) -> String {
    if r.den == 1 {
        r.num.to_string()
    } else {
        format!("{}", r.to_f64())
    }
}

/// Validates and lowers the parsed input.
pub fn validate(robot: &Robot) -> syn::Result<Validated> {
    let mut errs = Errors::default();
    let Some((rows, rows_span)) = &robot.joints else {
        return Err(syn::Error::new(
            robot.name.span(),
            format!(
                "robot `{}` has no `joints: [ ... ]`: give one `revolute {{ theta, d, a, alpha }}` \
                 or `prismatic {{ ... }}` per joint",
                robot.name
            ),
        ));
    };
    if rows.is_empty() {
        errs.push(
            *rows_span,
            "a robot needs at least one joint: `joints: [revolute { theta: q1, d: .., a: .., alpha: .. }, ...]`",
        );
    }
    if rows.len() > MAX_JOINTS {
        errs.push(
            *rows_span,
            format!(
                "{} joints given; dyngen derives chains of 1 to {MAX_JOINTS} joints",
                rows.len()
            ),
        );
    }
    if let Some(e) = errs.0.take() {
        return Err(e);
    }
    let n_joints = rows.len();
    let links: Vec<Option<&LinkRow>> = match &robot.links {
        Some((l, span)) => {
            if l.len() != rows.len() {
                errs.push(
                    *span,
                    format!(
                        "{} link{} given for {} joints: give one per joint (`_` for all-symbolic)",
                        l.len(),
                        if l.len() == 1 { "" } else { "s" },
                        rows.len()
                    ),
                );
            }
            (0..rows.len()).map(|i| l.get(i)).collect()
        }
        None => vec![None; rows.len()],
    };

    let mut uses: Vec<Use> = Vec::new();
    let mut generated: Vec<String> = Vec::new();
    let mut note = |v: &Value, e: &Expr, quantity: Quantity, slot: String, own: Option<String>| {
        if let Some(name) = bare(e) {
            uses.push(Use {
                name: name.to_string(),
                quantity,
                slot,
                own,
                at: Some((v.span, v.end)),
            });
        }
    };

    let mut joints = Vec::new();
    for (i, row) in rows.iter().enumerate() {
        let n = i + 1;
        let mut slots: [Option<&Value>; 4] = [None; 4];
        const NAMES: [&str; 4] = ["theta", "d", "a", "alpha"];
        const EXTRA: [&str; 3] = ["viscous", "coulomb", "rotor"];
        const EXTRA_KIND: [Quantity; 3] = [Quantity::Viscous, Quantity::Coulomb, Quantity::Rotor];
        let mut extra: [Option<&Value>; 3] = [None; 3];
        for f in &row.fields {
            let key = f.name.to_string();
            if let Some(k) = EXTRA.iter().position(|k| *k == key) {
                if extra[k].is_some() {
                    errs.push(f.name.span(), format!("`{key}` given twice in joint {n}"));
                } else {
                    check_value(&f.value, &mut errs);
                    no_joint_var(&f.value, &mut errs);
                    note(
                        &f.value,
                        &f.value.expr,
                        EXTRA_KIND[k],
                        format!("`{key}` of joint {n}"),
                        None,
                    );
                    extra[k] = Some(&f.value);
                }
                continue;
            }
            match NAMES.iter().position(|k| *k == key) {
                Some(k) if slots[k].is_some() => {
                    errs.push(f.name.span(), format!("`{key}` given twice in joint {n}"))
                }
                Some(k) => slots[k] = Some(&f.value),
                None => errs.push(
                    f.name.span(),
                    format!(
                        "unknown field `{key}` in joint {n}: a joint has `theta`, `d`, `a`, `alpha` \
                         and optionally `viscous`, `coulomb`, `rotor`{}",
                        suggest(&key, JOINT_FIELDS)
                    ),
                ),
            }
        }
        let missing: Vec<String> = (0..4)
            .filter(|k| slots[*k].is_none())
            .map(|k| format!("`{}`", NAMES[k]))
            .collect();
        if !missing.is_empty() {
            errs.push(
                row.span,
                format!(
                    "joint {n} is missing {}: a joint has all four of `theta`, `d`, `a`, `alpha`",
                    missing.join(", ")
                ),
            );
        }
        let [viscous, coulomb, rotor] = extra.map(|v| v.map(|v| v.expr.clone()));
        let (var_slot, kind_name) = match row.kind {
            JointKind::Revolute => (0, "revolute"),
            JointKind::Prismatic => (1, "prismatic"),
        };
        // The variable written in another slot: reported there, once.
        let var_elsewhere = slots
            .iter()
            .enumerate()
            .any(|(k, s)| k != var_slot && s.is_some_and(|v| !v.joint_vars.is_empty()));
        let mut vals: Vec<Expr> = Vec::new();
        for (k, s) in slots.iter().enumerate() {
            let Some(v) = s else {
                vals.push(Expr::zero());
                continue;
            };
            for (spelled, span) in &v.joint_vars {
                if spelled != "q" && *spelled != format!("q{n}") {
                    errs.push(
                        *span,
                        format!(
                            "`{spelled}` is not joint {n}'s variable: write `q{n}` (or `q`) in joint {n}"
                        ),
                    );
                }
            }
            check_value(v, &mut errs);
            let quantity = if k == 0 || k == 3 {
                Quantity::Angle
            } else {
                Quantity::Length
            };
            if k == var_slot {
                match v.expr.joint_offset() {
                    Some(off) => {
                        note(
                            v,
                            &off,
                            quantity,
                            format!("the offset in `{}` of joint {n}", NAMES[k]),
                            None,
                        );
                        vals.push(off)
                    }
                    None if v.joint_vars.is_empty() => {
                        if !var_elsewhere {
                            errs.at(
                                v,
                                format!(
                                    "`{}` of {kind_name} joint {n} must contain its variable: write `q{n}` \
                                     (plus a constant offset if any, e.g. `q{n} - 90deg`)",
                                    NAMES[k],
                                ),
                            );
                        }
                        vals.push(Expr::zero());
                    }
                    None => {
                        errs.at(
                            v,
                            format!(
                                "`{}` of {kind_name} joint {n} must be its variable plus a constant offset, \
                                 e.g. `q{n}` or `q{n} - 90deg`",
                                NAMES[k],
                            ),
                        );
                        vals.push(Expr::zero());
                    }
                }
            } else {
                if let Some((_, span)) = v.joint_vars.first() {
                    errs.push(
                        *span,
                        format!(
                            "the joint variable of a {kind_name} joint belongs in `{}`, not in `{}`: \
                             write `{}: q{n}` and a constant `{}`",
                            NAMES[var_slot], NAMES[k], NAMES[var_slot], NAMES[k]
                        ),
                    );
                }
                note(
                    v,
                    &v.expr,
                    quantity,
                    format!("`{}` of joint {n}", NAMES[k]),
                    None,
                );
                vals.push(v.expr.clone());
            }
        }
        // Inertial data, with systematic symbolic defaults.
        let sys = |prefix: &str| format!("{prefix}{n}");
        let mut mass = Expr::Param(sys("m"));
        let mut com = ["cx", "cy", "cz"].map(|c| Expr::Param(sys(c)));
        let mut inertia = ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"].map(|c| Expr::Param(sys(c)));
        let mut given = [false; 10];
        // Where each inertia component is written, and the whole tensor.
        let mut inertia_at: Option<([(Span, Span); 6], Span)> = None;
        let mut unchecked = false;
        if let Some(link) = links[i] {
            let mut seen: Vec<String> = Vec::new();
            for f in &link.fields {
                let key = f.name.to_string();
                if seen.contains(&key) {
                    errs.push(f.name.span(), format!("`{key}` given twice in link {n}"));
                    continue;
                }
                seen.push(key.clone());
                match (key.as_str(), &f.value) {
                    ("mass", LinkValue::Scalar(v)) => {
                        check_value(v, &mut errs);
                        no_joint_var(v, &mut errs);
                        if let Some(r) = constant(&v.expr) {
                            if r.num < 0 {
                                errs.at(
                                    v,
                                    format!(
                                        "link {n} has a negative mass ({}): masses are zero or positive",
                                        show(r)
                                    ),
                                );
                            }
                        }
                        note(
                            v,
                            &v.expr,
                            Quantity::Mass,
                            format!("the mass of link {n}"),
                            Some(sys("m")),
                        );
                        given[0] = true;
                        mass = v.expr.clone();
                    }
                    ("com", LinkValue::List(vs, span)) => {
                        if vs.len() != 3 {
                            errs.push(
                                *span,
                                format!(
                                    "`com` takes 3 values [x, y, z] (the centre of mass in frame {n}), got {}",
                                    vs.len()
                                ),
                            );
                        } else {
                            for (k, v) in vs.iter().enumerate() {
                                check_value(v, &mut errs);
                                no_joint_var(v, &mut errs);
                                note(
                                    v,
                                    &v.expr,
                                    Quantity::Length,
                                    format!("{} of link {n}", SYSTEMATIC[1 + k].1),
                                    Some(sys(SYSTEMATIC[1 + k].0)),
                                );
                                given[1 + k] = true;
                                com[k] = v.expr.clone();
                            }
                        }
                    }
                    ("inertia", LinkValue::List(vs, span)) => {
                        if vs.len() != 6 {
                            errs.push(
                                *span,
                                format!("`inertia` takes 6 values [xx, yy, zz, xy, xz, yz] (or `diag(xx, yy, zz)`), got {}", vs.len()),
                            );
                        } else {
                            let mut at = [(*span, *span); 6];
                            for (k, v) in vs.iter().enumerate() {
                                check_value(v, &mut errs);
                                no_joint_var(v, &mut errs);
                                note(
                                    v,
                                    &v.expr,
                                    Quantity::Inertia,
                                    format!("{} of link {n}", SYSTEMATIC[4 + k].1),
                                    Some(sys(SYSTEMATIC[4 + k].0)),
                                );
                                given[4 + k] = true;
                                inertia[k] = v.expr.clone();
                                at[k] = (v.span, v.end);
                            }
                            inertia_at = Some((at, *span));
                        }
                    }
                    ("inertia", LinkValue::Diag(vs, span)) => {
                        if vs.len() != 3 {
                            errs.push(
                                *span,
                                format!("`diag` takes 3 values (xx, yy, zz), got {}", vs.len()),
                            );
                        } else {
                            let mut at = [(*span, *span); 6];
                            for (k, v) in vs.iter().enumerate() {
                                check_value(v, &mut errs);
                                no_joint_var(v, &mut errs);
                                note(
                                    v,
                                    &v.expr,
                                    Quantity::Inertia,
                                    format!("{} of link {n}", SYSTEMATIC[4 + k].1),
                                    Some(sys(SYSTEMATIC[4 + k].0)),
                                );
                                inertia[k] = v.expr.clone();
                                at[k] = (v.span, v.end);
                            }
                            for (k, e) in inertia.iter_mut().enumerate().skip(3) {
                                *e = Expr::zero();
                                at[k] = (*span, *span);
                            }
                            given[4..].iter_mut().for_each(|g| *g = true);
                            inertia_at = Some((at, *span));
                        }
                    }
                    ("unchecked", LinkValue::Word(w)) => {
                        if w == "inertia" {
                            unchecked = true;
                        } else {
                            errs.push(
                                w.span(),
                                format!(
                                    "`unchecked` takes `inertia` (take this link's inertia tensor as given, \
                                     without the positive-semidefinite and triangle-inequality checks), not `{w}`"
                                ),
                            );
                        }
                    }
                    ("mass", _) => errs.push(f.name.span(), "`mass` takes one value"),
                    ("com", _) => errs.push(f.name.span(), "`com` takes a list `[x, y, z]`"),
                    ("inertia", _) => errs.push(
                        f.name.span(),
                        "`inertia` takes `[xx, yy, zz, xy, xz, yz]` or `diag(xx, yy, zz)`",
                    ),
                    _ => errs.push(
                        f.name.span(),
                        format!(
                            "unknown field `{key}` in link {n}: a link has `mass`, `com`, `inertia` \
                             and optionally `unchecked: inertia`{}",
                            suggest(&key, LINK_FIELDS)
                        ),
                    ),
                }
            }
        }
        for (k, g) in given.iter().enumerate() {
            if !g {
                generated.push(sys(SYSTEMATIC[k].0));
            }
        }
        if let (Some((at, whole)), false) = (inertia_at, unchecked) {
            check_inertia(n, &inertia, &at, whole, &mut errs);
        }
        let mut it = vals.into_iter();
        let (theta, d, a, alpha) = (
            it.next().unwrap_or_else(Expr::zero),
            it.next().unwrap_or_else(Expr::zero),
            it.next().unwrap_or_else(Expr::zero),
            it.next().unwrap_or_else(Expr::zero),
        );
        joints.push(JointSpec {
            kind: row.kind,
            theta,
            d,
            a,
            alpha,
            mass,
            com,
            inertia,
            viscous,
            coulomb,
            rotor,
        });
    }

    let gravity = match &robot.gravity {
        Some((vs, span)) => {
            if vs.len() != 3 {
                errs.push(
                    *span,
                    format!(
                        "`gravity` takes 3 values [x, y, z] (the gravitational acceleration in the base frame), got {}",
                        vs.len()
                    ),
                );
                [Expr::zero(), Expr::zero(), Expr::zero()]
            } else {
                for (k, v) in vs.iter().enumerate() {
                    check_value(v, &mut errs);
                    no_joint_var(v, &mut errs);
                    note(
                        v,
                        &v.expr,
                        Quantity::Gravity,
                        format!("gravity {}", ["x", "y", "z"][k]),
                        None,
                    );
                }
                [vs[0].expr.clone(), vs[1].expr.clone(), vs[2].expr.clone()]
            }
        }
        None => {
            uses.push(Use {
                name: "g0".into(),
                quantity: Quantity::Gravity,
                slot: "gravity's magnitude (`gravity` is omitted, so it is [0, 0, -g0])".into(),
                own: None,
                at: None,
            });
            [
                Expr::zero(),
                Expr::zero(),
                Expr::Neg(Box::new(Expr::Param("g0".into()))),
            ]
        }
    };

    let convention = match &robot.convention {
        Some(c) if c == "modified" => Convention::Modified,
        _ => Convention::Standard,
    };
    let mut transforms = |which: &str, t: &Option<(Vec<TransformAst>, Span)>| -> Vec<Elementary> {
        let Some((ts, _)) = t else { return Vec::new() };
        ts.iter()
            .filter_map(|t| {
                let k = t.kind.to_string();
                let want = if k == "trans" { 3 } else { 1 };
                if t.args.len() != want {
                    errs.push(
                        t.span,
                        format!(
                            "`{k}` takes {want} value{}, got {}",
                            if want == 1 { "" } else { "s" },
                            t.args.len()
                        ),
                    );
                    return None;
                }
                for v in &t.args {
                    check_value(v, &mut errs);
                    no_joint_var(v, &mut errs);
                    let q = if want == 3 {
                        Quantity::Length
                    } else {
                        Quantity::Angle
                    };
                    uses.extend(bare(&v.expr).map(|name| Use {
                        name: name.to_string(),
                        quantity: q,
                        slot: format!("`{k}` of `{which}`"),
                        own: None,
                        at: Some((v.span, v.end)),
                    }));
                }
                let e = |i: usize| t.args[i].expr.clone();
                Some(match k.as_str() {
                    "rotx" => Elementary::RotX(e(0)),
                    "roty" => Elementary::RotY(e(0)),
                    "rotz" => Elementary::RotZ(e(0)),
                    _ => Elementary::Trans([e(0), e(1), e(2)]),
                })
            })
            .collect()
    };
    let base = transforms("base", &robot.base);
    let tool = transforms("tool", &robot.tool);

    let limits = budget(robot.budget.as_ref(), &mut errs);

    // Names: a parameter must be a usable field name...
    let mut all_params: Vec<(String, Span)> = Vec::new();
    let mut visit = |v: &Value| all_params.extend(v.params.iter().cloned());
    for row in rows {
        row.fields.iter().for_each(|f| visit(&f.value));
    }
    if let Some((ls, _)) = &robot.links {
        for l in ls {
            for f in &l.fields {
                match &f.value {
                    LinkValue::Scalar(v) => visit(v),
                    LinkValue::List(vs, _) | LinkValue::Diag(vs, _) => {
                        vs.iter().for_each(&mut visit)
                    }
                    LinkValue::Word(_) => {}
                }
            }
        }
    }
    if let Some((vs, _)) = &robot.gravity {
        vs.iter().for_each(&mut visit);
    }
    for (ts, _) in robot.base.iter().chain(robot.tool.iter()) {
        ts.iter().for_each(|t| t.args.iter().for_each(&mut visit));
    }
    let mut bad_names: Vec<String> = Vec::new();
    for (name, span) in &all_params {
        let why = if RUST_KEYWORDS.contains(&name.as_str()) {
            format!("`{name}` is a Rust keyword and cannot name a parameter")
        } else if name == "_" {
            "`_` cannot name a parameter (it is no field name)".to_string()
        } else if name.starts_with("r#") {
            format!("`{name}`: raw identifiers cannot name a parameter; choose a plain name")
        } else if name.starts_with("__") || name.starts_with("dyngen") {
            format!(
                "`{name}`: names starting with `__` or `dyngen` are reserved for generated code"
            )
        } else if let Some(meaning) = reserved(name) {
            format!(
                "`{name}` is reserved: the generated code and its formulas use it for {meaning}; \
                 choose another parameter name"
            )
        } else {
            continue;
        };
        bad_names.push(name.clone());
        errs.push(*span, why);
    }

    // ...that means one thing.
    for (k, u) in uses.iter().enumerate() {
        let Some((start, end)) = u.at else { continue };
        if bad_names.contains(&u.name) {
            continue;
        }
        if let Some(meaning) = systematic(&u.name, n_joints) {
            if u.own.as_deref() != Some(u.name.as_str()) {
                let omitted = if generated.contains(&u.name) {
                    format!(
                        " (omitted in this description, so `{}` is that parameter)",
                        u.name
                    )
                } else {
                    String::new()
                };
                let instead = match &u.own {
                    Some(own) => format!("name this one `{own}` or choose another name"),
                    None => "choose another name".into(),
                };
                errs.add(range_error(
                    start,
                    end,
                    format!(
                        "`{}` is dyngen's name for {meaning}{omitted}; using it also for {} would make \
                         one name mean two things: {instead}",
                        u.name, u.slot
                    ),
                ));
                continue;
            }
        }
        if let Some(first) = uses[..k]
            .iter()
            .find(|o| o.name == u.name && o.quantity != u.quantity)
        {
            errs.add(range_error(
                start,
                end,
                format!(
                    "`{}` is {} here ({}) but {} in {}: one name cannot be two different quantities; rename one",
                    u.name,
                    u.quantity.describe(),
                    u.slot,
                    first.quantity.describe(),
                    first.slot
                ),
            ));
        } else if let Some(later) = uses[k + 1..]
            .iter()
            .find(|o| o.at.is_none() && o.name == u.name && o.quantity != u.quantity)
        {
            errs.add(range_error(
                start,
                end,
                format!(
                    "`{}` is {} here ({}) but also {}: one name cannot be two different quantities; \
                     rename it (or write `gravity` explicitly)",
                    u.name,
                    u.quantity.describe(),
                    u.slot,
                    later.slot
                ),
            ));
        }
    }

    if let Some(e) = errs.0 {
        return Err(e);
    }
    Ok(Validated {
        spec: RobotSpec {
            name: robot.name.to_string(),
            joints,
            gravity,
            convention,
            base,
            tool,
        },
        limits,
    })
}

/// `budget: { terms: N, coefficients: N, seconds: S }`.
fn budget(b: Option<&BudgetAst>, errs: &mut Errors) -> Limits {
    let mut limits = Limits::default();
    let Some(b) = b else { return limits };
    let mut seen: Vec<String> = Vec::new();
    for f in &b.fields {
        let key = f.name.to_string();
        if seen.contains(&key) {
            errs.push(f.name.span(), format!("`{key}` given twice in `budget`"));
            continue;
        }
        seen.push(key.clone());
        let v = &f.value;
        let value = constant(&v.expr);
        match key.as_str() {
            "terms" | "coefficients" => {
                let count = value
                    .filter(|r| r.den == 1 && r.num >= 1)
                    .and_then(|r| usize::try_from(r.num).ok());
                match count {
                    Some(c) if key == "terms" => limits.terms = Some(c),
                    Some(c) => limits.coefficients = Some(c),
                    None => errs.at(
                        v,
                        format!("`{key}` takes a whole number of at least 1 (e.g. `{key}: 100000`)"),
                    ),
                }
            }
            "seconds" => match value.filter(|r| r.num >= 0) {
                Some(r) => limits.seconds = Some(r.to_f64()),
                None => errs.at(
                    v,
                    "`seconds` takes a number of seconds, zero or more (e.g. `seconds: 300`)",
                ),
            },
            _ => errs.push(
                f.name.span(),
                format!(
                    "unknown field `{key}` in `budget`: it has `terms` (most terms of any polynomial), \
                     `coefficients` (most dynamic coefficients) and `seconds` (most time deriving){}",
                    suggest(&key, BUDGET_FIELDS)
                ),
            ),
        }
    }
    limits
}

/// A numeric inertia tensor must be one a rigid body can have: positive semidefinite
/// and with each diagonal entry at most the sum of the other two.
fn check_inertia(
    n: usize,
    inertia: &[Expr; 6],
    at: &[(Span, Span); 6],
    whole: Span,
    errs: &mut Errors,
) {
    const NAMES: [&str; 6] = ["Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz"];
    const AXES: [&str; 3] = ["x", "y", "z"];
    const OPT_OUT: &str =
        "if the data set really is like this, add `unchecked: inertia` to the link";
    let c: Vec<Option<Ratio>> = inertia.iter().map(constant).collect();
    let mut negative = false;
    for k in 0..3 {
        if let Some(r) = c[k].filter(|r| r.num < 0) {
            negative = true;
            errs.add(range_error(
                at[k].0,
                at[k].1,
                format!(
                    "the inertia tensor of link {n} is not positive semidefinite: {} = {} < 0 \
                     (a moment of inertia cannot be negative); {OPT_OUT}",
                    NAMES[k],
                    show(r)
                ),
            ));
        }
    }
    if negative {
        return;
    }
    let (Some(xx), Some(yy), Some(zz)) = (c[0], c[1], c[2]) else {
        return;
    };
    let diagonal = [xx, yy, zz];
    for (k, i, j) in [(0, 1, 2), (1, 0, 2), (2, 0, 1)] {
        let (lhs, a, b) = (diagonal[k], diagonal[i], diagonal[j]);
        let violated = match a.checked_add(b) {
            Some(s) => compare(lhs, s) == std::cmp::Ordering::Greater,
            None => lhs.to_f64() > a.to_f64() + b.to_f64(),
        };
        if violated {
            errs.add(range_error(
                at[k].0,
                at[k].1,
                format!(
                    "the inertia tensor of link {n} violates the triangle inequality {} ≤ {} + {}: \
                     {} > {} + {} (in a rigid body, {} = ∫({}² + {}²) dm never exceeds {} + {} = \
                     ∫({}² + 2{}² + {}²) dm); {OPT_OUT}",
                    NAMES[k],
                    NAMES[i],
                    NAMES[j],
                    show(lhs),
                    show(a),
                    show(b),
                    NAMES[k],
                    AXES[i],
                    AXES[j],
                    NAMES[i],
                    NAMES[j],
                    AXES[i],
                    AXES[k],
                    AXES[j]
                ),
            ));
            return;
        }
    }
    let (Some(xy), Some(xz), Some(yz)) = (c[3], c[4], c[5]) else {
        return;
    };
    // All principal minors of a positive-semidefinite matrix are non-negative.
    for (d1, d2, off, k) in [(xx, yy, xy, 3), (xx, zz, xz, 4), (yy, zz, yz, 5)] {
        let minor = minor2(d1, d2, off);
        if minor.is_some_and(|m| m.num < 0)
            || (minor.is_none() && d1.to_f64() * d2.to_f64() < off.to_f64().powi(2))
        {
            let (a, b) = match k {
                3 => ("Ixx", "Iyy"),
                4 => ("Ixx", "Izz"),
                _ => ("Iyy", "Izz"),
            };
            errs.add(range_error(
                at[k].0,
                at[k].1,
                format!(
                    "the inertia tensor of link {n} is not positive semidefinite: \
                     {a}·{b} − {}² = {}·{} − {}² = {} < 0; {OPT_OUT}",
                    NAMES[k],
                    show(d1),
                    show(d2),
                    show(off),
                    minor.map(show).unwrap_or_else(|| format!(
                        "{}",
                        d1.to_f64() * d2.to_f64() - off.to_f64().powi(2)
                    ))
                ),
            ));
            return;
        }
    }
    let det = determinant([xx, yy, zz, xy, xz, yz]);
    let negative = match det {
        Some(d) => d.num < 0,
        None => {
            let m = nalgebra::Matrix3::new(
                xx.to_f64(),
                xy.to_f64(),
                xz.to_f64(),
                xy.to_f64(),
                yy.to_f64(),
                yz.to_f64(),
                xz.to_f64(),
                yz.to_f64(),
                zz.to_f64(),
            );
            m.symmetric_eigenvalues().min() < -1e-12 * m.amax()
        }
    };
    if negative {
        errs.push(
            whole,
            format!(
                "the inertia tensor of link {n} is not positive semidefinite: its determinant is {} < 0; {OPT_OUT}",
                det.map(show).unwrap_or_else(|| "negative".into())
            ),
        );
    }
}

fn compare(a: Ratio, b: Ratio) -> std::cmp::Ordering {
    match (a.num.checked_mul(b.den), b.num.checked_mul(a.den)) {
        (Some(x), Some(y)) => x.cmp(&y),
        _ => a.to_f64().total_cmp(&b.to_f64()),
    }
}

/// d1·d2 − off², exactly (`None` on overflow).
fn minor2(d1: Ratio, d2: Ratio, off: Ratio) -> Option<Ratio> {
    d1.checked_mul(d2)?
        .checked_add(off.checked_mul(off)?.checked_neg()?)
}

/// det [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], exactly (`None` on overflow).
fn determinant([xx, yy, zz, xy, xz, yz]: [Ratio; 6]) -> Option<Ratio> {
    let m = |a: Ratio, b: Ratio| a.checked_mul(b);
    let t1 = m(xx, minor2(yy, zz, yz)?)?;
    let t2 = m(xy, m(xy, zz)?.checked_add(m(yz, xz)?.checked_neg()?)?)?;
    let t3 = m(xz, m(xy, yz)?.checked_add(m(yy, xz)?.checked_neg()?)?)?;
    t1.checked_add(t2.checked_neg()?)?.checked_add(t3)
}

/// What the generated code and its formulas use a reserved name for.
fn reserved(name: &str) -> Option<String> {
    let fixed = match name {
        "q" => Some("the joint positions"),
        "qd" => Some("the joint velocities"),
        "qdd" => Some("the joint accelerations"),
        "tau" => Some("the joint torques"),
        "a" => Some("the vector of dynamic coefficients"),
        "p" => Some("the parameter struct"),
        _ => None,
    };
    if let Some(f) = fixed {
        return Some(f.to_string());
    }
    const INDEXED: [(&str, &str); 6] = [
        ("qdd", "the acceleration of joint"),
        ("qd", "the velocity of joint"),
        ("q", "the position of joint"),
        ("sg", "the sign of the velocity of joint"),
        ("s", "the sine of the angle of joint"),
        ("c", "the cosine of the angle of joint"),
    ];
    INDEXED.iter().find_map(|(prefix, what)| {
        let digits = name.strip_prefix(prefix)?;
        (!digits.is_empty() && digits.chars().all(|c| c.is_ascii_digit()))
            .then(|| format!("{what} {digits}"))
    })
}

fn no_joint_var(v: &Value, errs: &mut Errors) {
    if let Some((spelled, span)) = v.joint_vars.first() {
        errs.push(
            *span,
            format!("`{spelled}` is a joint variable; inertial data, friction, gravity and the base and tool transforms are constant"),
        );
    }
}

/// Checks that a value is a polynomial in its parameters (division only by nonzero
/// constants).
fn check_value(v: &Value, errs: &mut Errors) {
    fn walk(e: &Expr, v: &Value, errs: &mut Errors) {
        match e {
            Expr::Div(x, y) => {
                walk(x, v, errs);
                match y.as_rational_plus_pi() {
                    Some((r, p)) if p.is_zero() && r.is_zero() => errs.at(v, "division by zero"),
                    Some((_, p)) if p.is_zero() => {}
                    _ => errs.at(
                        v,
                        format!("cannot divide by `{y}`: divide only by a nonzero number (not by a parameter or by pi)"),
                    ),
                }
            }
            Expr::Neg(x) | Expr::Pow(x, _) => walk(x, v, errs),
            Expr::Add(x, y) | Expr::Sub(x, y) | Expr::Mul(x, y) => {
                walk(x, v, errs);
                walk(y, v, errs);
            }
            Expr::Num(_) | Expr::Pi | Expr::Param(_) | Expr::JointVar => {}
        }
    }
    walk(&v.expr, v, errs);
}
