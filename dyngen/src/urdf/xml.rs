//! Step 1: XML text → plain lists of links and joints, every number checked.
//!
//! Only what the dynamics need is read: the `<link>` and `<joint>` children of
//! `<robot>`, and in them `<inertial>`, `<origin>`, `<parent>`, `<child>`, `<axis>`,
//! `<limit>` and whether there is a `<mimic>`. Everything else is skipped unread, so
//! that a file's visuals, collisions, transmissions or simulator tags never make it
//! fail. Where an element appears twice, the first one counts (as in urdfdom, whose
//! parser Pinocchio uses).

use roxmltree::{Node, ParsingOptions};

use super::error::{Item, LimitProblem, NumberProblem, UrdfError};
use super::Limits;

/// The robot as written: links and joints in document order.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Robot {
    pub name: String,
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
}

/// A `<link>`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Link {
    pub name: String,
    pub line: usize,
    /// `None` without `<inertial>`: a massless link.
    pub inertial: Option<RawInertial>,
}

/// An `<inertial>` as written: the inertia is about the com, in the frame turned by
/// `rpy` from the link frame (merge.rs turns it into the link frame).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct RawInertial {
    pub mass: f64,
    pub xyz: [f64; 3],
    pub rpy: [f64; 3],
    /// `[ixx, iyy, izz, ixy, ixz, iyz]`; a diagonal moment below zero by rounding only
    /// is 0 ([`rounding_to_zero`]).
    pub inertia: [f64; 6],
    /// The lines of `<mass>` and `<inertia>`, for the checks of the links that enter
    /// the model (merge.rs): a link that stays in the fixed base is not checked.
    pub lines: [usize; 2],
}

/// A joint's `type`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    /// Any other word, kept for the message.
    Other(String),
}

impl Kind {
    /// Revolute, continuous or prismatic: a joint with one coordinate, so one that can
    /// move in the chain or be held at a value.
    pub fn movable(&self) -> bool {
        matches!(self, Kind::Revolute | Kind::Continuous | Kind::Prismatic)
    }

    /// The type as the file spells it.
    pub fn name(&self) -> &str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
            Kind::Floating => "floating",
            Kind::Planar => "planar",
            Kind::Other(s) => s,
        }
    }
}

/// A `<joint>`.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Joint {
    pub name: String,
    pub line: usize,
    pub kind: Kind,
    pub parent: String,
    pub child: String,
    /// `<origin xyz>`, default 0.
    pub xyz: [f64; 3],
    /// `<origin rpy>`, default 0.
    pub rpy: [f64; 3],
    /// Unit length; (1, 0, 0) without `<axis>` (and for types without an axis).
    pub axis: [f64; 3],
    /// Infinite where absent; lower/upper infinite for `continuous`.
    pub limits: Limits,
    pub mimic: bool,
}

/// Reads the file into plain structs.
pub(super) fn parse(text: &str) -> Result<Robot, UrdfError> {
    // DTDs are allowed (a file may start with `<!DOCTYPE robot>`); roxmltree bounds
    // entity expansion itself.
    let opts = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = roxmltree::Document::parse_with_options(text, opts).map_err(|e| {
        let pos = e.pos();
        UrdfError::Xml {
            // roxmltree quotes the offending character as it is, which may be a newline:
            // escaped, so the message stays one line.
            message: super::error::one_line(&e.to_string()),
            line: pos.row as usize,
            column: pos.col as usize,
        }
    })?;
    let lines = Lines::new(text);
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(UrdfError::NotRobot {
            found: root.tag_name().name().to_string(),
            line: lines.of(root),
        });
    }
    let name = required(&lines, root, &Item::Robot, "robot", "name")?.to_string();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for node in root.children().filter(Node::is_element) {
        match node.tag_name().name() {
            "link" => links.push(link(&lines, node)?),
            "joint" => joints.push(joint(&lines, node)?),
            _ => {}
        }
    }
    Ok(Robot {
        name,
        links,
        joints,
    })
}

fn link(lines: &Lines, node: Node) -> Result<Link, UrdfError> {
    let name = required(lines, node, &Item::Link(None), "link", "name")?.to_string();
    let item = Item::Link(Some(name.clone()));
    let inertial = match first(node, "inertial") {
        None => None,
        Some(inl) => Some(inertial(lines, inl, &item)?),
    };
    Ok(Link {
        name,
        line: lines.of(node),
        inertial,
    })
}

fn inertial(lines: &Lines, node: Node, item: &Item) -> Result<RawInertial, UrdfError> {
    let (xyz, rpy) = origin(lines, node, item)?;
    let missing = |element| UrdfError::MissingElement {
        item: item.clone(),
        element,
        parent: "inertial",
        line: lines.of(node),
    };
    let m = first(node, "mass").ok_or_else(|| missing("mass"))?;
    let mass = number(lines, m, item, "mass", "value")?.ok_or(UrdfError::MissingAttribute {
        item: item.clone(),
        element: "mass",
        attribute: "value",
        line: lines.of(m),
    })?;
    let i = first(node, "inertia").ok_or_else(|| missing("inertia"))?;
    let mut inertia = [0.0; 6];
    let names = ["ixx", "iyy", "izz", "ixy", "ixz", "iyz"];
    for (slot, attribute) in inertia.iter_mut().zip(names) {
        *slot =
            number(lines, i, item, "inertia", attribute)?.ok_or(UrdfError::MissingAttribute {
                item: item.clone(),
                element: "inertia",
                attribute,
                line: lines.of(i),
            })?;
    }
    rounding_to_zero(&mut inertia);
    Ok(RawInertial {
        mass,
        xyz,
        rpy,
        inertia,
        lines: [lines.of(m), lines.of(i)],
    })
}

/// Sets to 0 a diagonal moment that is negative by rounding only: above −10⁻¹² kg·m²,
/// or above −10⁻⁹ of the link's largest moment (CAD exports print −5.4·10⁻²⁰ for 0).
/// Anything more negative is kept, and rejected if the link enters the model.
fn rounding_to_zero(inertia: &mut [f64; 6]) {
    let largest = inertia[..3].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let noise = 1e-12f64.max(1e-9 * largest);
    for moment in &mut inertia[..3] {
        if *moment < 0.0 && *moment >= -noise {
            *moment = 0.0;
        }
    }
}

fn joint(lines: &Lines, node: Node) -> Result<Joint, UrdfError> {
    let name = required(lines, node, &Item::Joint(None), "joint", "name")?.to_string();
    let item = Item::Joint(Some(name.clone()));
    let kind = match required(lines, node, &item, "joint", "type")? {
        "revolute" => Kind::Revolute,
        "continuous" => Kind::Continuous,
        "prismatic" => Kind::Prismatic,
        "fixed" => Kind::Fixed,
        "floating" => Kind::Floating,
        "planar" => Kind::Planar,
        other => Kind::Other(other.to_string()),
    };
    let end = |element: &'static str| -> Result<String, UrdfError> {
        let e = first(node, element).ok_or_else(|| UrdfError::MissingElement {
            item: item.clone(),
            element,
            parent: "joint",
            line: lines.of(node),
        })?;
        Ok(required(lines, e, &item, element, "link")?.to_string())
    };
    let parent = end("parent")?;
    let child = end("child")?;
    let (xyz, rpy) = origin(lines, node, &item)?;
    // Like urdfdom: the axis of a fixed or floating joint (or one of unknown type) is
    // never used, so it is not read.
    let axis = match (&kind, first(node, "axis")) {
        (Kind::Fixed | Kind::Floating | Kind::Other(_), _) | (_, None) => [1.0, 0.0, 0.0],
        (_, Some(a)) => match vector(lines, a, &item, "axis", "xyz")? {
            None => [1.0, 0.0, 0.0],
            Some(v) => normalise(v).ok_or_else(|| UrdfError::ZeroAxis {
                joint: name.clone(),
                line: lines.of(a),
            })?,
        },
    };
    let limits = limits(lines, node, &item, &kind)?;
    Ok(Joint {
        line: lines.of(node),
        mimic: first(node, "mimic").is_some(),
        name,
        kind,
        parent,
        child,
        xyz,
        rpy,
        axis,
        limits,
    })
}

fn limits(lines: &Lines, node: Node, item: &Item, kind: &Kind) -> Result<Limits, UrdfError> {
    let mut l = Limits {
        lower: f64::NEG_INFINITY,
        upper: f64::INFINITY,
        velocity: f64::INFINITY,
        effort: f64::INFINITY,
    };
    let Some(e) = first(node, "limit") else {
        return Ok(l);
    };
    // Every number is checked, even where the type ignores it: a typo is a typo.
    let lower = number(lines, e, item, "limit", "lower")?;
    let upper = number(lines, e, item, "limit", "upper")?;
    l.velocity = number(lines, e, item, "limit", "velocity")?.unwrap_or(l.velocity);
    l.effort = number(lines, e, item, "limit", "effort")?.unwrap_or(l.effort);
    if !kind.movable() {
        return Ok(l);
    }
    let joint = match item {
        Item::Joint(Some(n)) => n.clone(),
        _ => String::new(),
    };
    let bad = |problem| UrdfError::BadLimits {
        joint: joint.clone(),
        problem,
        line: lines.of(e),
    };
    if *kind != Kind::Continuous {
        l.lower = lower.unwrap_or(l.lower);
        l.upper = upper.unwrap_or(l.upper);
        if l.lower > l.upper {
            return Err(bad(LimitProblem::LowerAboveUpper));
        }
    }
    if l.velocity < 0.0 {
        return Err(bad(LimitProblem::NegativeVelocity));
    }
    if l.effort < 0.0 {
        return Err(bad(LimitProblem::NegativeEffort));
    }
    Ok(l)
}

/// `<origin xyz rpy>` of `node` (both default 0, as is a missing `<origin>`).
fn origin(lines: &Lines, node: Node, item: &Item) -> Result<([f64; 3], [f64; 3]), UrdfError> {
    let Some(o) = first(node, "origin") else {
        return Ok(([0.0; 3], [0.0; 3]));
    };
    let xyz = vector(lines, o, item, "origin", "xyz")?.unwrap_or([0.0; 3]);
    let rpy = vector(lines, o, item, "origin", "rpy")?.unwrap_or([0.0; 3]);
    Ok((xyz, rpy))
}

/// `v / |v|`, `None` for the zero vector. Scaled by the largest entry first, so that
/// neither a tiny nor a huge (finite) vector under- or overflows.
pub(super) fn normalise(v: [f64; 3]) -> Option<[f64; 3]> {
    let m = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if m == 0.0 {
        return None;
    }
    let s = v.map(|x| x / m);
    let n = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt();
    Some(s.map(|x| x / n))
}

/// The first child element named `name`.
fn first<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

fn required<'a>(
    lines: &Lines,
    node: Node<'a, '_>,
    item: &Item,
    element: &'static str,
    attribute: &'static str,
) -> Result<&'a str, UrdfError> {
    node.attribute(attribute)
        .ok_or_else(|| UrdfError::MissingAttribute {
            item: item.clone(),
            element,
            attribute,
            line: lines.of(node),
        })
}

/// An attribute holding one finite number; `None` when absent.
fn number(
    lines: &Lines,
    node: Node,
    item: &Item,
    element: &'static str,
    attribute: &'static str,
) -> Result<Option<f64>, UrdfError> {
    let Some(text) = node.attribute(attribute) else {
        return Ok(None);
    };
    let bad = |problem| UrdfError::BadNumber {
        item: item.clone(),
        element,
        attribute,
        value: text.to_string(),
        problem,
        line: lines.of(node),
    };
    let mut words = text.split_whitespace();
    match (words.next(), words.next()) {
        (Some(w), None) => finite(w).map(Some).map_err(bad),
        (None, _) => Err(bad(NumberProblem::Count {
            expected: 1,
            found: 0,
        })),
        (Some(_), Some(_)) => Err(bad(NumberProblem::Count {
            expected: 1,
            found: 2 + words.count(),
        })),
    }
}

/// An attribute holding three finite numbers; `None` when absent.
fn vector(
    lines: &Lines,
    node: Node,
    item: &Item,
    element: &'static str,
    attribute: &'static str,
) -> Result<Option<[f64; 3]>, UrdfError> {
    let Some(text) = node.attribute(attribute) else {
        return Ok(None);
    };
    let bad = |problem| UrdfError::BadNumber {
        item: item.clone(),
        element,
        attribute,
        value: text.to_string(),
        problem,
        line: lines.of(node),
    };
    let mut v = [0.0; 3];
    let mut found = 0;
    for w in text.split_whitespace() {
        if let Some(slot) = v.get_mut(found) {
            *slot = finite(w).map_err(bad)?;
        }
        found += 1;
    }
    if found != 3 {
        return Err(bad(NumberProblem::Count { expected: 3, found }));
    }
    Ok(Some(v))
}

fn finite(word: &str) -> Result<f64, NumberProblem> {
    match word.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(NumberProblem::NotFinite),
        Err(_) => Err(NumberProblem::NotANumber),
    }
}

/// Line numbers of byte offsets. roxmltree's own `text_pos_at` scans the text from its
/// start on every call, which is quadratic over a file with many links.
struct Lines {
    /// Byte offsets of the newlines.
    newlines: Vec<usize>,
}

impl Lines {
    fn new(text: &str) -> Lines {
        Lines {
            newlines: text
                .bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i)
                .collect(),
        }
    }

    /// The 1-based line where `node` starts.
    fn of(&self, node: Node) -> usize {
        let pos = node.range().start;
        self.newlines.partition_point(|&nl| nl < pos) + 1
    }
}

#[cfg(test)]
mod tests {
    use super::super::error::{Item, LimitProblem, NumberProblem, UrdfError};
    use super::*;

    fn err(text: &str) -> UrdfError {
        match parse(text) {
            Ok(r) => panic!("parsed: {r:?}"),
            Err(e) => e,
        }
    }

    fn joint_xml(inner: &str) -> String {
        format!(
            "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n\
             <joint name=\"j\" type=\"revolute\">\n<parent link=\"a\"/><child link=\"b\"/>\n{inner}\n</joint>\n</robot>"
        )
    }

    fn inertial_xml(inner: &str) -> String {
        format!("<robot name=\"r\">\n<link name=\"a\">\n<inertial>\n{inner}\n</inertial>\n</link>\n</robot>")
    }

    #[test]
    fn reads_links_joints_and_defaults() {
        let r = parse(&joint_xml("")).unwrap();
        assert_eq!(r.name, "r");
        assert_eq!(r.links.len(), 2);
        let j = &r.joints[0];
        assert_eq!((j.kind.clone(), j.line), (Kind::Revolute, 4));
        assert_eq!((j.parent.as_str(), j.child.as_str()), ("a", "b"));
        assert_eq!(
            (j.xyz, j.rpy, j.axis),
            ([0.0; 3], [0.0; 3], [1.0, 0.0, 0.0])
        );
        assert_eq!(j.limits.lower, f64::NEG_INFINITY);
        assert_eq!(j.limits.effort, f64::INFINITY);
        assert!(!j.mimic);
    }

    #[test]
    fn axis_is_normalised_and_limits_read() {
        let r = parse(&joint_xml(
            "<axis xyz=\"0 3 4\"/><limit lower=\"-1\" upper=\"2\" velocity=\"3\" effort=\"4\"/><mimic joint=\"x\"/>",
        ))
        .unwrap();
        let j = &r.joints[0];
        assert_eq!(j.axis, [0.0, 0.6, 0.8]);
        assert_eq!(
            j.limits,
            Limits {
                lower: -1.0,
                upper: 2.0,
                velocity: 3.0,
                effort: 4.0
            }
        );
        assert!(j.mimic);
        // Tiny and huge axes normalise too.
        assert_eq!(normalise([0.0, 0.0, 1e-320]), Some([0.0, 0.0, 1.0]));
        assert_eq!(normalise([1e308, 0.0, 0.0]), Some([1.0, 0.0, 0.0]));
    }

    #[test]
    fn skips_unknown_elements() {
        let r = parse(
            "<robot name=\"r\"><material name=\"m\"/><gazebo><link name=\"x\"/></gazebo>\
             <link name=\"a\"><visual><origin xyz=\"oops\"/></visual></link>\
             <transmission name=\"t\"/><foo/></robot>",
        )
        .unwrap();
        assert_eq!(r.links.len(), 1);
    }

    #[test]
    fn doctype_and_entities() {
        let r = parse(
            "<?xml version=\"1.0\"?>\n<!DOCTYPE robot [<!ENTITY n \"base\">]>\n<robot name=\"r\"><link name=\"&n;\"/></robot>",
        )
        .unwrap();
        assert_eq!(r.links[0].name, "base");
        // Exponential entity expansion is refused by roxmltree.
        let mut dtd = String::from("<!ENTITY e0 \"xxxxxxxxxx\">");
        for i in 1..12 {
            let p = i - 1;
            dtd += &format!(
                "<!ENTITY e{i} \"&e{p};&e{p};&e{p};&e{p};&e{p};&e{p};&e{p};&e{p};&e{p};&e{p};\">"
            );
        }
        let e = err(&format!("<!DOCTYPE robot [{dtd}]><robot name=\"&e11;\"/>"));
        assert!(matches!(e, UrdfError::Xml { .. }), "{e:?}");
    }

    #[test]
    fn malformed_xml() {
        let e = err("<robot name=\"r\">\n<link name=\"a\">\n</robot>");
        assert!(matches!(e, UrdfError::Xml { line: 3, .. }), "{e:?}");
        assert!(e.to_string().contains("line 3"), "{e}");
    }

    #[test]
    fn not_robot() {
        let e = err("<?xml version=\"1.0\"?>\n<sdf/>");
        assert!(matches!(&e, UrdfError::NotRobot { found, line: 2 } if found == "sdf"));
        assert!(e.to_string().contains("'sdf'"), "{e}");
    }

    #[test]
    fn missing_attributes() {
        let cases = [
            ("<robot/>", "robot", "name"),
            ("<robot name=\"r\"><link/></robot>", "link", "name"),
            (
                "<robot name=\"r\"><joint type=\"fixed\"/></robot>",
                "joint",
                "name",
            ),
            (
                "<robot name=\"r\"><joint name=\"j\"/></robot>",
                "joint",
                "type",
            ),
        ];
        for (text, el, attr) in cases {
            let e = err(text);
            assert!(
                matches!(&e, UrdfError::MissingAttribute { element, attribute, .. } if *element == el && *attribute == attr),
                "{e:?}"
            );
            assert!(e.to_string().contains(&format!("'{attr}'")), "{e}");
        }
        let e = err(&joint_xml("").replace("<child link=\"b\"/>", "<child/>"));
        assert!(matches!(
            &e,
            UrdfError::MissingAttribute {
                element: "child",
                attribute: "link",
                ..
            }
        ));
        assert!(e.to_string().contains("joint 'j'"), "{e}");
        let e = err(&inertial_xml(
            "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/><mass/>",
        ));
        assert!(matches!(
            &e,
            UrdfError::MissingAttribute {
                element: "mass",
                attribute: "value",
                line: 4,
                ..
            }
        ));
        assert!(e.to_string().contains("link 'a'"), "{e}");
        let e = err(&inertial_xml(
            "<mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\"/>",
        ));
        assert!(matches!(
            &e,
            UrdfError::MissingAttribute {
                element: "inertia",
                attribute: "iyz",
                ..
            }
        ));
    }

    #[test]
    fn missing_elements() {
        let e = err(&joint_xml("").replace("<parent link=\"a\"/>", ""));
        assert!(
            matches!(
                &e,
                UrdfError::MissingElement {
                    element: "parent",
                    parent: "joint",
                    line: 4,
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("<parent>"), "{e}");
        let e = err(&inertial_xml("<mass value=\"1\"/>"));
        assert!(matches!(
            &e,
            UrdfError::MissingElement {
                element: "inertia",
                parent: "inertial",
                ..
            }
        ));
        let e = err(&inertial_xml(
            "<inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>",
        ));
        assert!(matches!(
            &e,
            UrdfError::MissingElement {
                element: "mass",
                ..
            }
        ));
        assert!(e.to_string().contains("link 'a'"), "{e}");
    }

    #[test]
    fn bad_numbers() {
        let cases = [
            (
                "<origin xyz=\"1 2\"/>",
                NumberProblem::Count {
                    expected: 3,
                    found: 2,
                },
            ),
            (
                "<origin rpy=\"1 2 3 4\"/>",
                NumberProblem::Count {
                    expected: 3,
                    found: 4,
                },
            ),
            ("<origin xyz=\"1 x 3\"/>", NumberProblem::NotANumber),
            ("<axis xyz=\"0 0 nan\"/>", NumberProblem::NotFinite),
            ("<limit lower=\"inf\"/>", NumberProblem::NotFinite),
            (
                "<limit effort=\"1 2\"/>",
                NumberProblem::Count {
                    expected: 1,
                    found: 2,
                },
            ),
            (
                "<limit velocity=\"\"/>",
                NumberProblem::Count {
                    expected: 1,
                    found: 0,
                },
            ),
            ("<limit velocity=\"1,5\"/>", NumberProblem::NotANumber),
        ];
        for (inner, want) in cases {
            let e = err(&joint_xml(inner));
            assert!(
                matches!(&e, UrdfError::BadNumber { item: Item::Joint(Some(j)), problem, line: 6, .. } if j == "j" && *problem == want),
                "{inner}: {e:?}"
            );
            assert!(e.to_string().starts_with("line 6: joint 'j': <"), "{e}");
        }
        let e = err(&inertial_xml("<mass value=\"1e999\"/>"));
        assert!(matches!(
            &e,
            UrdfError::BadNumber {
                element: "mass",
                problem: NumberProblem::NotFinite,
                ..
            }
        ));
        assert!(e.to_string().contains("not a finite number"), "{e}");
    }

    #[test]
    fn negative_values_are_kept_and_rounding_noise_is_zero() {
        // Checked later, for the links that enter the model (merge.rs).
        let r = parse(&inertial_xml(
            "<mass value=\"-1\"/><inertia ixx=\"1\" iyy=\"-2\" izz=\"1\" ixy=\"-5\" ixz=\"0\" iyz=\"0\"/>",
        ))
        .unwrap();
        let i = r.links[0].inertial.as_ref().unwrap();
        assert_eq!((i.mass, i.inertia[1], i.lines), (-1.0, -2.0, [4, 4]));
        let r = parse(&inertial_xml(
            "<mass value=\"1\"/><inertia ixx=\"-5.42101e-20\" iyy=\"0.5\" izz=\"-4e-10\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>",
        ))
        .unwrap();
        let i = r.links[0].inertial.as_ref().unwrap();
        assert_eq!(&i.inertia[..3], &[0.0, 0.5, 0.0]);
        // −10⁻⁸ against a largest moment of 10⁻³ is more than rounding: kept.
        let r = parse(&inertial_xml(
            "<mass value=\"1\"/><inertia ixx=\"-1e-8\" iyy=\"1e-3\" izz=\"1e-3\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/>",
        ))
        .unwrap();
        assert_eq!(r.links[0].inertial.as_ref().unwrap().inertia[0], -1e-8);
    }

    #[test]
    fn zero_axis() {
        let e = err(&joint_xml("<axis xyz=\"0 0 0\"/>"));
        assert!(matches!(&e, UrdfError::ZeroAxis { joint, line: 6 } if joint == "j"));
        assert!(e.to_string().contains("joint 'j'"), "{e}");
        // A fixed joint's axis is never read.
        assert!(parse(&joint_xml("<axis xyz=\"0 0 0\"/>").replace("revolute", "fixed")).is_ok());
    }

    #[test]
    fn bad_limits() {
        let cases = [
            ("lower=\"1\" upper=\"0\"", LimitProblem::LowerAboveUpper),
            ("velocity=\"-1\"", LimitProblem::NegativeVelocity),
            ("effort=\"-1\"", LimitProblem::NegativeEffort),
        ];
        for (attrs, want) in cases {
            let e = err(&joint_xml(&format!("<limit {attrs}/>")));
            assert!(
                matches!(&e, UrdfError::BadLimits { problem, .. } if *problem == want),
                "{e:?}"
            );
            assert!(e.to_string().contains("<limit>"), "{e}");
        }
        // Continuous joints ignore lower and upper.
        let r = parse(
            &joint_xml("<limit lower=\"1\" upper=\"0\" effort=\"3\"/>")
                .replace("revolute", "continuous"),
        )
        .unwrap();
        let l = &r.joints[0].limits;
        assert_eq!(
            (l.lower, l.upper, l.velocity, l.effort),
            (f64::NEG_INFINITY, f64::INFINITY, f64::INFINITY, 3.0)
        );
    }

    #[test]
    fn deeply_nested_xml_does_not_overflow() {
        let depth = 100_000;
        let text = format!(
            "<robot name=\"r\">{}{}</robot>",
            "<a>".repeat(depth),
            "</a>".repeat(depth)
        );
        // Whatever roxmltree makes of it, it must return.
        let _ = parse(&text);
    }
}
