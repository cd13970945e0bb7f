//! Validate, last step: every parameter is a usable field name (not a keyword, not
//! reserved for the generated code) that means one thing (one quantity, and not a slot's
//! systematic name such as `m2` used for another slot). The steps before it record
//! the names they meet in [`Uses`].

use super::ErrorList;
use crate::syntax::ast::{LinkValue, Robot, Value};
use crate::syntax::diagnostics::range_error;
use crate::syntax::spec::Expr;
use proc_macro2::Span;

const RUST_KEYWORDS: &[&str] = &[
    "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn", "for",
    "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref", "return",
    "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use", "where",
    "while", "async", "await", "dyn", "abstract", "become", "box", "do", "final", "macro",
    "override", "priv", "typeof", "unsized", "virtual", "yield", "try", "gen",
];

/// What physical quantity a slot holds, for telling apart two uses of one name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Quantity {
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

/// What the earlier steps tell the names check.
#[derive(Default)]
pub(super) struct Uses {
    /// Every name written as a whole value, and the ones dyngen writes itself (`g0`),
    /// in the order the steps meet them.
    all: Vec<Use>,
    /// The systematic names of omitted link data (`m2` when link 2 gives no mass).
    pub(super) generated: Vec<String>,
}

impl Uses {
    /// Records `e` if it is one name (up to sign), written as the value `v` in `slot`;
    /// `own` is the slot's systematic name, if it has one.
    pub(super) fn note(
        &mut self,
        v: &Value,
        e: &Expr,
        quantity: Quantity,
        slot: String,
        own: Option<String>,
    ) {
        if let Some(name) = bare(e) {
            self.all.push(Use {
                name: name.to_string(),
                quantity,
                slot,
                own,
                at: Some((v.span, v.end)),
            });
        }
    }

    /// Records a name that dyngen writes itself (`g0` for an omitted `gravity`).
    pub(super) fn implied(&mut self, name: &str, quantity: Quantity, slot: &str) {
        self.all.push(Use {
            name: name.into(),
            quantity,
            slot: slot.into(),
            own: None,
            at: None,
        });
    }
}

/// The inertial slots' systematic names: prefix and what they are.
pub(super) const SYSTEMATIC: [(&str, &str); 10] = [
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

/// Reports each parameter that cannot be a field name, where it is written; returns
/// their names (the meaning check skips them).
pub(super) fn check_usable(robot: &Robot, errs: &mut ErrorList) -> Vec<String> {
    let mut unusable: Vec<String> = Vec::new();
    for (name, span) in &written_parameters(robot) {
        if let Some(why) = why_unusable(name) {
            unusable.push(name.clone());
            errs.push(*span, why);
        }
    }
    unusable
}

/// Every parameter written anywhere (not only as a whole value), in the order written.
fn written_parameters(robot: &Robot) -> Vec<(String, Span)> {
    let mut all_params: Vec<(String, Span)> = Vec::new();
    let mut visit = |v: &Value| all_params.extend(v.params.iter().cloned());
    if let Some((rows, _)) = &robot.joints {
        for row in rows {
            row.fields.iter().for_each(|f| visit(&f.value));
        }
    }
    if let Some((links, _)) = &robot.links {
        for link in links {
            for f in &link.fields {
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
    all_params
}

/// Why `name` cannot name a parameter, if it cannot.
fn why_unusable(name: &str) -> Option<String> {
    Some(if RUST_KEYWORDS.contains(&name) {
        format!("`{name}` is a Rust keyword and cannot name a parameter")
    } else if name == "_" {
        "`_` cannot name a parameter (it is no field name)".to_string()
    } else if name.starts_with("r#") {
        format!("`{name}`: raw identifiers cannot name a parameter; choose a plain name")
    } else if name.starts_with("__") || name.starts_with("dyngen") {
        format!("`{name}`: names starting with `__` or `dyngen` are reserved for generated code")
    } else if let Some(meaning) = reserved(name) {
        format!(
            "`{name}` is reserved: the generated code and its formulas use it for {meaning}; \
             choose another parameter name"
        )
    } else {
        return None;
    })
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

/// Reports each written name that means two things: a systematic name used for another
/// slot, or one name for two quantities. Names already reported as unusable are skipped.
pub(super) fn check_one_meaning(
    uses: &Uses,
    unusable: &[String],
    n_joints: usize,
    errs: &mut ErrorList,
) {
    for (k, u) in uses.all.iter().enumerate() {
        let Some((start, end)) = u.at else { continue };
        if unusable.contains(&u.name) {
            continue;
        }
        let clash =
            systematic_clash(u, n_joints, &uses.generated).or_else(|| quantity_clash(&uses.all, k));
        if let Some(msg) = clash {
            errs.add(range_error(start, end, msg));
        }
    }
}

/// The message when `u` is the systematic name of another slot (`m2` for anything but
/// the mass of link 2).
fn systematic_clash(u: &Use, n_joints: usize, generated: &[String]) -> Option<String> {
    let meaning = systematic(&u.name, n_joints)?;
    if u.own.as_deref() == Some(u.name.as_str()) {
        return None;
    }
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
    Some(format!(
        "`{}` is dyngen's name for {meaning}{omitted}; using it also for {} would make \
         one name mean two things: {instead}",
        u.name, u.slot
    ))
}

/// The message when the `k`th use's name is another quantity in an earlier use, or in
/// a later one that dyngen writes itself (`g0`).
fn quantity_clash(all: &[Use], k: usize) -> Option<String> {
    let u = &all[k];
    if let Some(first) = all[..k]
        .iter()
        .find(|other| other.name == u.name && other.quantity != u.quantity)
    {
        Some(format!(
            "`{}` is {} here ({}) but {} in {}: one name cannot be two different quantities; rename one",
            u.name,
            u.quantity.describe(),
            u.slot,
            first.quantity.describe(),
            first.slot
        ))
    } else {
        let later = all[k + 1..].iter().find(|other| {
            other.at.is_none() && other.name == u.name && other.quantity != u.quantity
        })?;
        Some(format!(
            "`{}` is {} here ({}) but also {}: one name cannot be two different quantities; \
             rename it (or write `gravity` explicitly)",
            u.name,
            u.quantity.describe(),
            u.slot,
            later.slot
        ))
    }
}
