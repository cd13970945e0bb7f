//! The reader's errors: one variant per kind of mistake, each with what its message needs.

use std::fmt;

/// Lists longer than this are cut in messages (a generated file can have thousands of
/// roots or candidates; the error value still holds them all).
const MAX_LISTED: usize = 8;
/// Values quoted from the file are cut to this many characters in messages.
const MAX_QUOTED: usize = 40;

/// The element of the file an error is in.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Item {
    /// The `<robot>` element itself.
    Robot,
    /// A `<link>`, by name (`None` when its name is what is missing).
    Link(Option<String>),
    /// A `<joint>`, by name (`None` when its name is what is missing).
    Joint(Option<String>),
}

/// Where a joint name given in [`Options`](super::Options) came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NameSource {
    /// `Options::last_joint`.
    LastJoint,
    /// An entry of `Options::lock`.
    Lock,
}

/// What is wrong with a number (or a list of numbers) in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NumberProblem {
    /// A word that is not a decimal number.
    NotANumber,
    /// `nan` or `inf`.
    NotFinite,
    /// A list with the wrong number of entries.
    Count {
        /// How many the attribute needs.
        expected: usize,
        /// How many it has.
        found: usize,
    },
}

/// What is wrong with a joint's `<limit>`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitProblem {
    /// `lower` is above `upper`.
    LowerAboveUpper,
    /// `velocity` is below zero.
    NegativeVelocity,
    /// `effort` is below zero.
    NegativeEffort,
}

/// Why [`read`](super::read) refused a file (or the options it was given).
#[derive(Clone, Debug, PartialEq)]
pub enum UrdfError {
    /// The text is not well-formed XML.
    Xml {
        /// roxmltree's description.
        message: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// The document's root element is not `<robot>`.
    NotRobot {
        /// The root element's name.
        found: String,
        /// Its line.
        line: usize,
    },
    /// An element lacks an attribute the reader needs.
    MissingAttribute {
        /// The link or joint (or robot) it belongs to.
        item: Item,
        /// The element's name.
        element: &'static str,
        /// The attribute's name.
        attribute: &'static str,
        /// The element's line.
        line: usize,
    },
    /// A link or joint lacks a child element the reader needs (`<parent>`, `<child>`,
    /// `<mass>` or `<inertia>` of an `<inertial>`).
    MissingElement {
        /// The link or joint it belongs to.
        item: Item,
        /// The missing element's name.
        element: &'static str,
        /// The element it should be in.
        parent: &'static str,
        /// The line of the element it should be in.
        line: usize,
    },
    /// A number that does not parse, is not finite, or a list of the wrong length.
    BadNumber {
        /// The link or joint it belongs to.
        item: Item,
        /// The element's name.
        element: &'static str,
        /// The attribute's name.
        attribute: &'static str,
        /// The attribute's text.
        value: String,
        /// What is wrong with it.
        problem: NumberProblem,
        /// The element's line.
        line: usize,
    },
    /// `<mass value>` below zero.
    NegativeMass {
        /// The link.
        link: String,
        /// The mass.
        mass: f64,
        /// The `<mass>` element's line.
        line: usize,
        /// The chain link it is merged into, when it is off the chain.
        merged_into: Option<String>,
    },
    /// A diagonal entry of `<inertia>` (`ixx`, `iyy`, `izz`) below zero.
    NegativeInertia {
        /// The link.
        link: String,
        /// `"ixx"`, `"iyy"` or `"izz"`.
        entry: &'static str,
        /// Its value.
        value: f64,
        /// The `<inertia>` element's line.
        line: usize,
        /// The chain link it is merged into, when it is off the chain.
        merged_into: Option<String>,
    },
    /// `<axis xyz="0 0 0">`: a joint axis needs a direction.
    ZeroAxis {
        /// The joint.
        joint: String,
        /// The `<axis>` element's line.
        line: usize,
    },
    /// A revolute or prismatic joint whose `<limit>` has `lower` above `upper`, or a
    /// negative `velocity` or `effort`.
    BadLimits {
        /// The joint.
        joint: String,
        /// What is wrong.
        problem: LimitProblem,
        /// The `<limit>` element's line.
        line: usize,
    },
    /// Two `<link>`s with one name.
    DuplicateLink {
        /// The name.
        name: String,
        /// The first one's line.
        first_line: usize,
        /// The second one's line.
        line: usize,
    },
    /// Two `<joint>`s with one name.
    DuplicateJoint {
        /// The name.
        name: String,
        /// The first one's line.
        first_line: usize,
        /// The second one's line.
        line: usize,
    },
    /// A joint names a parent or child link that the file does not have.
    MissingLink {
        /// The joint.
        joint: String,
        /// The link name it gives.
        link: String,
        /// `"parent"` or `"child"`.
        role: &'static str,
        /// The joint's line.
        line: usize,
    },
    /// A link that is the child of two joints (a URDF is a tree).
    TwoParents {
        /// The link.
        link: String,
        /// The first joint naming it as child.
        first: String,
        /// The second one.
        second: String,
        /// The second joint's line.
        line: usize,
    },
    /// The robot has no `<link>` at all, so no root link.
    NoRoot,
    /// More than one link is no joint's child.
    ManyRoots {
        /// Those links, in document order.
        links: Vec<String>,
    },
    /// Joints that form a loop (each one's child is the next one's parent).
    Loop {
        /// The joints of the loop, each the parent joint of the next one's parent link.
        joints: Vec<String>,
    },
    /// A joint name given in the options that is no joint of the file.
    UnknownJoint {
        /// The name as given.
        name: String,
        /// Which option gave it.
        source: NameSource,
        /// Joints of the file with a close name (and, when `name` is a link, the joint
        /// whose child it is).
        suggestions: Vec<String>,
    },
    /// A lock on a joint that has no motion to hold (`fixed`), or whose motion the
    /// reader cannot hold (`floating`, `planar`, an unknown type).
    LockNotMovable {
        /// The joint, as given in the lock.
        name: String,
        /// Its type in the file.
        kind: String,
        /// The joint's line.
        line: usize,
    },
    /// One joint locked twice.
    DuplicateLock {
        /// The joint.
        name: String,
    },
    /// A lock value that is NaN or infinite.
    BadLockValue {
        /// The joint.
        name: String,
        /// The value.
        value: f64,
    },
    /// The chain has no moving joint: everything on it is fixed or held (or the file
    /// has no movable joint that is not held, when `last_joint` is `None`).
    NoMovingJoint {
        /// `Options::last_joint`.
        last_joint: Option<String>,
    },
    /// `last_joint` is `None` but moving joints lie on more than one branch.
    ManyBranches {
        /// The tip joint of each branch (the moving joints with no moving joint
        /// below them), in document order: one of them is the `last_joint` to give.
        tips: Vec<String>,
    },
    /// A `floating`, `planar` or unknown-type joint on the chain, or on a body that
    /// would have to be merged into a chain link.
    UnsupportedJoint {
        /// The joint.
        joint: String,
        /// Its type in the file.
        kind: String,
        /// Whether it is on the chain (else on a merged body).
        on_chain: bool,
        /// The joint's line.
        line: usize,
    },
    /// A moving joint of the chain has a `<mimic>` (its motion is not its own).
    MimicOnChain {
        /// The joint.
        joint: String,
        /// The joint's line.
        line: usize,
    },
    /// Merging produced an infinite or NaN mass, centre of mass or inertia (numbers in
    /// the file too large to combine).
    NotFinite {
        /// The chain link whose merged data it is.
        link: String,
    },
}

impl UrdfError {
    /// The user-given joint name this error is about (from Options: last_joint or a
    /// lock entry), so a caller can point at that name in its own input; None when the
    /// error is about the file itself.
    pub fn user_name(&self) -> Option<&str> {
        match self {
            UrdfError::UnknownJoint { name, .. }
            | UrdfError::LockNotMovable { name, .. }
            | UrdfError::DuplicateLock { name }
            | UrdfError::BadLockValue { name, .. } => Some(name),
            UrdfError::NoMovingJoint { last_joint } => last_joint.as_deref(),
            _ => None,
        }
    }
}

impl fmt::Display for Item {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Item::Robot => write!(f, "<robot>"),
            Item::Link(Some(n)) => write!(f, "link {}", Quoted(n)),
            Item::Link(None) => write!(f, "a <link>"),
            Item::Joint(Some(n)) => write!(f, "joint {}", Quoted(n)),
            Item::Joint(None) => write!(f, "a <joint>"),
        }
    }
}

/// A name or value in quotes, cut to [`MAX_QUOTED`] characters and with control
/// characters escaped, so that every message stays one short line.
struct Quoted<'a>(&'a str);

impl fmt::Display for Quoted<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("'")?;
        for (i, c) in self.0.chars().enumerate() {
            if i == MAX_QUOTED {
                return f.write_str("…'");
            }
            if c.is_control() {
                write!(f, "{}", c.escape_default())?;
            } else {
                write!(f, "{c}")?;
            }
        }
        f.write_str("'")
    }
}

/// `s` with its control characters (newlines, tabs) escaped.
pub(super) fn one_line(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

/// Quoted names joined by commas, at most [`MAX_LISTED`] of them.
struct List<'a>(&'a [String]);

impl fmt::Display for List<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, n) in self.0.iter().take(MAX_LISTED).enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "{}", Quoted(n))?;
        }
        if self.0.len() > MAX_LISTED {
            write!(f, " and {} more", self.0.len() - MAX_LISTED)?;
        }
        Ok(())
    }
}

impl fmt::Display for NameSource {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            NameSource::LastJoint => "last joint",
            NameSource::Lock => "locked joint",
        })
    }
}

impl fmt::Display for UrdfError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UrdfError as E;
        match self {
            E::Xml { .. }
            | E::NotRobot { .. }
            | E::MissingAttribute { .. }
            | E::MissingElement { .. }
            | E::BadNumber { .. } => self.document(f),
            E::NegativeMass { .. }
            | E::NegativeInertia { .. }
            | E::ZeroAxis { .. }
            | E::BadLimits { .. }
            | E::NotFinite { .. } => self.values(f),
            E::DuplicateLink { .. }
            | E::DuplicateJoint { .. }
            | E::MissingLink { .. }
            | E::TwoParents { .. }
            | E::NoRoot
            | E::ManyRoots { .. }
            | E::Loop { .. } => self.tree(f),
            E::UnknownJoint { .. }
            | E::LockNotMovable { .. }
            | E::DuplicateLock { .. }
            | E::BadLockValue { .. } => self.options(f),
            E::NoMovingJoint { .. }
            | E::ManyBranches { .. }
            | E::UnsupportedJoint { .. }
            | E::MimicOnChain { .. } => self.chain(f),
        }
    }
}

/// The messages, one function per family of errors ([`fmt::Display`] picks the family).
impl UrdfError {
    /// The message of an error in the file's form: its XML, elements, attributes and
    /// numbers.
    fn document(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UrdfError as E;
        match self {
            E::Xml {
                message,
                line,
                column,
            } => {
                write!(
                    f,
                    "line {line}, column {column}: not well-formed XML: {message}"
                )
            }
            E::NotRobot { found, line } => write!(
                f,
                "line {line}: the root element is {}, not <robot>: not a URDF file",
                Quoted(found)
            ),
            E::MissingAttribute {
                item,
                element,
                attribute,
                line,
            } => {
                write!(
                    f,
                    "line {line}: {item}: <{element}> has no '{attribute}' attribute"
                )
            }
            E::MissingElement {
                item,
                element,
                parent,
                line,
            } => {
                write!(f, "line {line}: {item}: <{parent}> has no <{element}>")
            }
            E::BadNumber {
                item,
                element,
                attribute,
                value,
                problem,
                line,
            } => {
                write!(
                    f,
                    "line {line}: {item}: <{element} {attribute}={}>: ",
                    Quoted(value)
                )?;
                match problem {
                    NumberProblem::NotANumber => f.write_str("not a number"),
                    NumberProblem::NotFinite => f.write_str("not a finite number"),
                    NumberProblem::Count { expected, found } => {
                        write!(f, "{found} numbers where {expected} are needed")
                    }
                }
            }
            // `fmt` sends only this family here.
            other => write!(f, "{other:?}"),
        }
    }

    /// The message of a value that is not physical: a mass, an inertia, an axis, limits,
    /// a merged body.
    fn values(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UrdfError as E;
        match self {
            E::NegativeMass { link, mass, line, merged_into } => {
                write!(f, "line {line}: link {}: negative mass {mass}", Quoted(link))?;
                off_chain(f, merged_into)
            }
            E::NegativeInertia { link, entry, value, line, merged_into } => {
                write!(
                    f,
                    "line {line}: link {}: <inertia {entry}> is negative ({value}); a moment of inertia is at least 0",
                    Quoted(link)
                )?;
                off_chain(f, merged_into)
            }
            E::ZeroAxis { joint, line } => write!(
                f,
                "line {line}: joint {}: <axis> is the zero vector; a joint axis needs a direction",
                Quoted(joint)
            ),
            E::BadLimits { joint, problem, line } => {
                let what = match problem {
                    LimitProblem::LowerAboveUpper => "lower is above upper",
                    LimitProblem::NegativeVelocity => "negative velocity",
                    LimitProblem::NegativeEffort => "negative effort",
                };
                write!(f, "line {line}: joint {}: <limit>: {what}", Quoted(joint))
            }
            E::NotFinite { link } => write!(
                f,
                "link {}: its merged mass, centre of mass or inertia is not finite (numbers too large)",
                Quoted(link)
            ),
            // `fmt` sends only this family here.
            other => write!(f, "{other:?}"),
        }
    }

    /// The message of links and joints that do not form one tree.
    fn tree(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UrdfError as E;
        match self {
            E::DuplicateLink {
                name,
                first_line,
                line,
            } => write!(
                f,
                "line {line}: a second link named {} (the first is on line {first_line})",
                Quoted(name)
            ),
            E::DuplicateJoint {
                name,
                first_line,
                line,
            } => write!(
                f,
                "line {line}: a second joint named {} (the first is on line {first_line})",
                Quoted(name)
            ),
            E::MissingLink {
                joint,
                link,
                role,
                line,
            } => write!(
                f,
                "line {line}: joint {}: its {role} link {} is not in the file",
                Quoted(joint),
                Quoted(link)
            ),
            E::TwoParents {
                link,
                first,
                second,
                line,
            } => write!(
                f,
                "line {line}: link {} is the child of two joints, {} and {}; a URDF is a tree",
                Quoted(link),
                Quoted(first),
                Quoted(second)
            ),
            E::NoRoot => f.write_str("the robot has no <link>, so no root link"),
            E::ManyRoots { links } => write!(
                f,
                "{} root links (links that are no joint's child): {}; a URDF has exactly one",
                links.len(),
                List(links)
            ),
            E::Loop { joints } => write!(
                f,
                "the joints {} form a loop; a URDF is a tree",
                List(joints)
            ),
            // `fmt` sends only this family here.
            other => write!(f, "{other:?}"),
        }
    }

    /// The message of a wrong joint name or lock value in the options: no such joint,
    /// one that cannot be held or is held twice, a value that is not finite.
    fn options(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UrdfError as E;
        match self {
            E::UnknownJoint { name, source, suggestions } => {
                write!(f, "{source} {}: the file has no joint of that name", Quoted(name))?;
                if !suggestions.is_empty() {
                    write!(f, " (did you mean {}?)", List(suggestions))?;
                }
                Ok(())
            }
            E::LockNotMovable { name, kind, line } => write!(
                f,
                "locked joint {} (line {line}) is {}: only revolute, continuous and prismatic joints can be held",
                Quoted(name),
                Quoted(kind)
            ),
            E::DuplicateLock { name } => {
                write!(f, "locked joint {} is locked twice", Quoted(name))
            }
            E::BadLockValue { name, value } => write!(
                f,
                "locked joint {}: the value {value} is not a finite number",
                Quoted(name)
            ),
            // `fmt` sends only this family here.
            other => write!(f, "{other:?}"),
        }
    }

    /// The message of a chain that cannot be derived: no moving joint, several
    /// branches, a joint on it that the reader does not support or that mimics another.
    fn chain(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use UrdfError as E;
        match self {
            E::NoMovingJoint { last_joint: Some(n) } => write!(
                f,
                "no moving joint up to last joint {}: every joint from the root to it is fixed or held",
                Quoted(n)
            ),
            E::NoMovingJoint { last_joint: None } => f.write_str(
                "the robot has no moving joint (every joint is fixed or held)",
            ),
            E::ManyBranches { tips } => write!(
                f,
                "moving joints lie on {} branches; choose the last joint: one of {}",
                tips.len(),
                List(tips)
            ),
            E::UnsupportedJoint { joint, kind, on_chain, line } => write!(
                f,
                "line {line}: joint {} is of type {}, which the reader does not support {}",
                Quoted(joint),
                Quoted(kind),
                if *on_chain {
                    "on the chain"
                } else {
                    "on a body merged into the chain"
                }
            ),
            E::MimicOnChain { joint, line } => write!(
                f,
                "line {line}: joint {} on the chain is a <mimic> joint; lock it or end the chain before it",
                Quoted(joint)
            ),
            // `fmt` sends only this family here.
            other => write!(f, "{other:?}"),
        }
    }
}

impl std::error::Error for UrdfError {}

/// For a link off the chain whose body is merged into a chain link: says so, and how to
/// take the file as it is.
fn off_chain(f: &mut fmt::Formatter<'_>, merged_into: &Option<String>) -> fmt::Result {
    match merged_into {
        Some(into) => write!(
            f,
            " (the link is off the chain: its joints are held and it is merged into link {}; \
             `unchecked: inertia` takes the file's values as they are)",
            Quoted(into)
        ),
        None => f.write_str(" (`unchecked: inertia` takes the file's values as they are)"),
    }
}
