//! [`ast::Robot`] → [`RobotSpec`]: every user mistake becomes a spanned error.
//!
//! Beyond the shape of the input this checks names (a parameter must be a usable,
//! unambiguous field name that means one thing) and numeric inertial data (no negative
//! mass; an inertia tensor must be positive semidefinite and satisfy the triangle
//! inequality unless the link says `unchecked: inertia`).
//!
//! [`validate`] is the list of steps, one module each; every step after the first
//! reports all it finds, and the errors reach the user in the order of the steps.
//!
//! [`ast::Robot`]: super::ast::Robot

mod budget;
mod frames;
mod inertia;
mod joints;
mod links;
mod names;
mod urdf;
mod values;

use super::ast::{JointRow, LinkRow, Robot, Value};
use super::diagnostics::range_error;
use super::spec::{JointSpec, RobotSpec};
use crate::model::JointKind;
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
    /// The files the description read (a URDF file): a build must be redone when they
    /// change.
    pub files: Vec<std::path::PathBuf>,
}

/// Collects errors so the user sees all of them at once.
#[derive(Default)]
struct ErrorList(Option<syn::Error>);

impl ErrorList {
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
    fn on_value(&mut self, v: &Value, msg: impl std::fmt::Display) {
        self.add(range_error(v.span, v.end, msg));
    }
    /// All the errors collected, as one.
    fn finish(self) -> syn::Result<()> {
        self.0.map_or(Ok(()), Err)
    }
}

/// Validates and lowers the parsed input, with a `urdf:` path relative to the current
/// directory.
pub fn validate(robot: &Robot) -> syn::Result<Validated> {
    validate_in(robot, std::path::Path::new("."))
}

/// Validates and lowers the parsed input, with a `urdf:` path relative to `dir` (the
/// macro passes the crate's manifest directory).
pub fn validate_in(robot: &Robot, dir: &std::path::Path) -> syn::Result<Validated> {
    if let Some(lit) = &robot.urdf {
        return urdf::validate(robot, lit, dir);
    }
    urdf_items_without_file(robot)?;
    let rows = joint_rows(robot)?;
    let mut errs = ErrorList::default();
    let links = links_per_joint(robot, rows.len(), &mut errs);
    // The names written as whole values, for the last step.
    let mut uses = names::Uses::default();
    let mut joints = Vec::new();
    for (i, (row, link)) in rows.iter().zip(links).enumerate() {
        let dh = joints::joint_row(i + 1, row, &mut errs, &mut uses);
        let inertial = links::link_data(i + 1, link, &mut errs, &mut uses);
        joints.push(joint_spec(row.kind, dh, inertial));
    }
    let body = Body {
        joints,
        convention: frames::convention(robot.convention.as_ref()),
        default_gravity: None,
        defaults: Vec::new(),
        files: Vec::new(),
    };
    finish(robot, body, errs, uses)
}

/// The chain as a DH table or a URDF file gives it, for [`finish`].
struct Body {
    joints: Vec<JointSpec>,
    convention: crate::model::Convention,
    /// Gravity when `gravity` is omitted (`None`: `[0, 0, -g0]`).
    default_gravity: Option<[super::spec::Expr; 3]>,
    defaults: Vec<(String, f64)>,
    files: Vec<std::path::PathBuf>,
}

/// The steps after the chain, the same for both: gravity, base, tool, budget and the
/// names; then the spec.
fn finish(
    robot: &Robot,
    body: Body,
    mut errs: ErrorList,
    mut uses: names::Uses,
) -> syn::Result<Validated> {
    let gravity = match (&robot.gravity, body.default_gravity) {
        (None, Some(g)) => g,
        _ => frames::gravity(robot.gravity.as_ref(), &mut errs, &mut uses),
    };
    let base = frames::transforms("base", robot.base.as_ref(), &mut errs, &mut uses);
    let tool = frames::transforms("tool", robot.tool.as_ref(), &mut errs, &mut uses);
    let limits = budget::budget(robot.budget.as_ref(), &mut errs);
    let unusable = names::check_usable(robot, &mut errs);
    names::check_one_meaning(&uses, &unusable, body.joints.len(), &mut errs);
    errs.finish()?;
    Ok(Validated {
        spec: RobotSpec {
            name: robot.name.to_string(),
            joints: body.joints,
            gravity,
            convention: body.convention,
            base,
            tool,
            defaults: body.defaults,
            derivatives: robot.derivatives.as_ref().is_some_and(|w| w == "true"),
        },
        limits,
        files: body.files,
    })
}

/// `last_joint`, `lock`, `inertial`, `snap` and `unchecked` belong to a URDF robot.
fn urdf_items_without_file(robot: &Robot) -> syn::Result<()> {
    let span = robot
        .last_joint
        .as_ref()
        .map(|n| n.span)
        .or(robot.lock.as_ref().map(|l| l.1))
        .or(robot.inertial.as_ref().map(|w| w.span()))
        .or(robot.snap.as_ref().map(|v| v.span))
        .or(robot.unchecked.as_ref().map(|w| w.span()));
    match span {
        Some(span) => Err(syn::Error::new(
            span,
            "only a robot read from a URDF file (`urdf: \"arm.urdf\"`) takes `last_joint`, \
             `lock`, `inertial`, `snap` and a robot-wide `unchecked`",
        )),
        None => Ok(()),
    }
}

/// The first step: `joints: [ ... ]` with 1 to [`MAX_JOINTS`] rows. Without them
/// nothing else is checked.
fn joint_rows(robot: &Robot) -> syn::Result<&[JointRow]> {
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
        return Err(syn::Error::new(
            *rows_span,
            "a robot needs at least one joint: `joints: [revolute { theta: q1, d: .., a: .., alpha: .. }, ...]`",
        ));
    }
    if rows.len() > MAX_JOINTS {
        return Err(syn::Error::new(
            *rows_span,
            format!(
                "{} joints given; dyngen derives chains of 1 to {MAX_JOINTS} joints",
                rows.len()
            ),
        ));
    }
    Ok(rows)
}

/// `links: [ ... ]`, one per joint (`None` where there is none: all symbolic).
fn links_per_joint<'a>(
    robot: &'a Robot,
    n_joints: usize,
    errs: &mut ErrorList,
) -> Vec<Option<&'a LinkRow>> {
    let Some((links, span)) = &robot.links else {
        return vec![None; n_joints];
    };
    if links.len() != n_joints {
        errs.push(
            *span,
            format!(
                "{} link{} given for {} joints: give one per joint (`_` for all-symbolic)",
                links.len(),
                if links.len() == 1 { "" } else { "s" },
                n_joints
            ),
        );
    }
    (0..n_joints).map(|i| links.get(i)).collect()
}

/// A joint as the derivation sees it: its row of the table and its link.
fn joint_spec(kind: JointKind, row: joints::Row, link: links::Inertial) -> JointSpec {
    let [theta, d, a, alpha] = row.dh;
    let [viscous, coulomb, rotor] = row.friction;
    JointSpec {
        kind,
        theta,
        d,
        a,
        alpha,
        mass: link.mass,
        com: link.com,
        inertia: link.inertia,
        viscous,
        coulomb,
        rotor,
        origin: Vec::new(),
        axis: [0.0, 0.0, 1.0],
        limits: crate::model::JointLimits::UNLIMITED,
    }
}
