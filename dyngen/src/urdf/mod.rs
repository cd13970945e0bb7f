//! A URDF reader: a robot file → the serial chain of moving joints that dyngen
//! derives, with every rigidly attached body merged into the link it rides on.
//!
//! [`read`] runs four steps, one private module each: `xml` (text → plain lists of
//! links and joints, every number checked), `tree` (one root, no loop, one parent per
//! link), `chain` (which joints move, which are held, which are fixed) and `merge`
//! (the inertial data of each moving link with its attached bodies); `frames` writes
//! the joint placements, `error` holds [`UrdfError`]. The meaning of a
//! file follows Pinocchio's URDF parser (and urdfdom's, which it uses):
//!
//! - A joint's frame is its child link's frame, placed in the parent link's frame by
//!   `<origin xyz rpy>` as Trans(xyz)·Rz(yaw)·Ry(pitch)·Rx(roll) at q = 0.
//! - `<axis xyz>` (default (1, 0, 0)) is normalised; `continuous` is a revolute joint
//!   without position limits.
//! - `fixed` joints, and movable joints held at a value ([`Options::lock`], or any
//!   movable joint off the chain, at 0), are merged: their child bodies join the link
//!   they hang from (Pinocchio's merging of fixed joints). The fixed base (the root
//!   link and what is rigidly attached to it) is left out: it never moves.
//! - `floating`, `planar` and unknown joint types are refused on the chain and on any
//!   body that would be merged into it; in the fixed base they are ignored (nothing
//!   there moves the chain). A `<mimic>` joint is refused on the chain (its motion is
//!   another joint's) and held like any other joint off it.
//!
//! Where urdfdom and this reader differ: an absent `lower`/`upper` of `<limit>` is
//! unbounded (urdfdom reads 0), `<limit>` is optional for revolute and prismatic joints,
//! and `lower > upper` or a negative `velocity`/`effort` is an error.
//!
//! Nothing here panics on any input, and nothing recurses: a chain of 100,000 links
//! reads like a short one.

mod chain;
mod error;
mod frames;
mod merge;
mod tree;
mod xml;

pub use error::{Item, LimitProblem, NameSource, NumberProblem, UrdfError};

use crate::model::{JointKind, Transform};
use chain::Role;

/// What to take out of the file.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Options<'a> {
    /// The last moving joint of the arm; None = the tip of the only branch that has
    /// moving joints.
    pub last_joint: Option<&'a str>,
    /// Joints held fixed at a value (rad or m); every movable joint off the chain that
    /// is not listed is held at 0. A chain joint listed here is held too (it leaves the
    /// chain's moving joints).
    pub lock: &'a [(String, f64)],
    /// `unchecked: inertia`: the file's masses and moments taken as they are. Otherwise
    /// (the default) every link that enters the model must have a mass and diagonal
    /// moments of at least 0.
    pub unchecked_inertia: bool,
}

/// The serial chain read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    /// `<robot name>`.
    pub robot: String,
    /// The root link.
    pub root: String,
    /// The moving joints, root to tip.
    pub joints: Vec<Joint>,
    /// Every movable joint held fixed, with its value, in document order.
    pub locked: Vec<(String, f64)>,
}

/// A moving joint of the chain and the link it moves.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The joint's name.
    pub name: String,
    /// Revolute for `revolute` and `continuous`, Prismatic for `prismatic`.
    pub kind: JointKind,
    /// Whether the file says `continuous`.
    pub continuous: bool,
    /// The placement of this joint's frame at q = 0 in the frame of the previous moving
    /// joint's child link (the root link for the first joint), as a product of
    /// elementary transforms, left to right: for every fixed or held joint passed
    /// between them, its origin Trans(xyz)·RotZ(yaw)·RotY(pitch)·RotX(roll) followed
    /// (for a held joint) by its motion at the held value; then this joint's own origin
    /// Trans(xyz)·RotZ(yaw)·RotY(pitch)·RotX(roll). Elementary transforms that are
    /// exactly the identity (zero angle, zero translation) are left out. Angles are the
    /// file's numbers untouched (no rounding, no snapping).
    pub origin: Vec<Transform>,
    /// The joint axis in the joint frame (= child link frame), normalised to unit
    /// length; (1, 0, 0) when the file has no `<axis>`.
    pub axis: [f64; 3],
    /// The joint's limits.
    pub limits: Limits,
    /// The child link's name.
    pub link: String,
    /// The child link with everything rigidly attached to it merged in (fixed joints,
    /// held joints, links beyond the last moving joint for the last joint): mass,
    /// centre of mass and inertia about the centre of mass, all in the child link
    /// frame (the joint frame).
    pub inertial: Inertial,
}

/// A joint's `<limit>`: an absent value is unbounded.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Limits {
    /// Lowest position (rad or m); −∞ when absent and for `continuous`.
    pub lower: f64,
    /// Highest position; +∞ when absent and for `continuous`.
    pub upper: f64,
    /// Largest speed; +∞ when absent.
    pub velocity: f64,
    /// Largest torque or force; +∞ when absent.
    pub effort: f64,
}

/// A body's mass properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass (m).
    pub com: [f64; 3],
    /// `[xx, yy, zz, xy, xz, yz]` entries of the inertia tensor about the centre of
    /// mass (kg m²).
    pub inertia: [f64; 6],
}

/// Reads a URDF file's text into the chain selected by `options`.
pub fn read(xml: &str, options: &Options) -> Result<Chain, UrdfError> {
    let robot = xml::parse(xml)?;
    let tree = tree::Tree::build(&robot)?;
    let sel = chain::select(&tree, options)?;
    let bodies = merge::bodies(&tree, &sel, !options.unchecked_inertia)?;
    let mut joints = Vec::with_capacity(sel.moving);
    let mut origin = Vec::new();
    for &i in &sel.path {
        let (Some(j), Some(&role)) = (robot.joints.get(i), sel.roles.get(i)) else {
            continue;
        };
        frames::origin(j, &mut origin);
        match role {
            Role::Held(v) => frames::motion(j, v, &mut origin),
            Role::Moving(k) => joints.push(Joint {
                name: j.name.clone(),
                kind: if j.kind == xml::Kind::Prismatic {
                    JointKind::Prismatic
                } else {
                    JointKind::Revolute
                },
                continuous: j.kind == xml::Kind::Continuous,
                origin: std::mem::take(&mut origin),
                axis: j.axis,
                limits: j.limits,
                link: j.child.clone(),
                inertial: bodies.get(k).copied().unwrap_or(Inertial {
                    mass: 0.0,
                    com: [0.0; 3],
                    inertia: [0.0; 6],
                }),
            }),
            Role::Fixed | Role::Unsupported => {}
        }
    }
    let locked = robot
        .joints
        .iter()
        .zip(&sel.roles)
        .filter_map(|(j, role)| match role {
            Role::Held(v) => Some((j.name.clone(), *v)),
            _ => None,
        })
        .collect();
    Ok(Chain {
        robot: robot.name.clone(),
        root: robot
            .links
            .get(tree.root)
            .map_or_else(String::new, |l| l.name.clone()),
        joints,
        locked,
    })
}

#[cfg(test)]
mod tests;
