//! Step 2: the links and joints as a tree, checked to be one: unique names, every
//! joint's links present, one parent per link, one root, no loop.
//!
//! Everything here is iterative (a file may have 100,000 links in one chain, deeper
//! than any stack).

use std::collections::HashMap;

use super::error::UrdfError;
use super::xml::Robot;

/// The tree of a [`Robot`], by indices into its `links` and `joints`.
#[derive(Debug)]
pub(super) struct Tree<'r> {
    pub robot: &'r Robot,
    /// The root link.
    pub root: usize,
    /// Each link's parent joint (`None` for the root).
    pub parent: Vec<Option<usize>>,
    /// Each joint's (parent link, child link).
    pub ends: Vec<(usize, usize)>,
    /// Every link, each after its parent (breadth first from the root).
    pub order: Vec<usize>,
    /// Joint names to indices.
    pub joints: HashMap<&'r str, usize>,
    /// Link names to indices.
    pub links: HashMap<&'r str, usize>,
}

impl<'r> Tree<'r> {
    /// Checks that `robot` is a tree and indexes it.
    pub fn build(robot: &'r Robot) -> Result<Tree<'r>, UrdfError> {
        let links = index_links(robot)?;
        let Joints {
            names: joints,
            parent,
            ends,
        } = index_joints(robot, &links)?;
        let root = only_root(robot, &parent, &ends)?;
        let order = breadth_first(robot, root, &parent, &ends)?;
        Ok(Tree {
            robot,
            root,
            parent,
            ends,
            order,
            joints,
            links,
        })
    }

    /// The joint's child link.
    pub fn child(&self, joint: usize) -> usize {
        self.ends.get(joint).map_or(self.root, |e| e.1)
    }

    /// The joints from the root down to (and with) `joint`.
    pub fn path_to(&self, joint: usize) -> Vec<usize> {
        let mut path = vec![joint];
        let mut link = self.ends.get(joint).map_or(self.root, |e| e.0);
        // At most one step per link: the tree has no loop, so this ends at the root.
        while let Some(&Some(j)) = self.parent.get(link) {
            path.push(j);
            link = self.ends.get(j).map_or(self.root, |e| e.0);
        }
        path.reverse();
        path
    }
}

/// Link names to indices, each name once.
fn index_links(robot: &Robot) -> Result<HashMap<&str, usize>, UrdfError> {
    let mut links: HashMap<&str, usize> = HashMap::with_capacity(robot.links.len());
    for (i, l) in robot.links.iter().enumerate() {
        if let Some(&first) = links.get(l.name.as_str()) {
            return Err(UrdfError::DuplicateLink {
                name: l.name.clone(),
                first_line: robot.links.get(first).map_or(0, |f| f.line),
                line: l.line,
            });
        }
        links.insert(l.name.as_str(), i);
    }
    Ok(links)
}

/// The joints of a [`Robot`], indexed.
struct Joints<'r> {
    /// Joint names to indices.
    names: HashMap<&'r str, usize>,
    /// Each link's parent joint (`None` for a link that is no joint's child).
    parent: Vec<Option<usize>>,
    /// Each joint's (parent link, child link).
    ends: Vec<(usize, usize)>,
}

/// The joints indexed, checked: each name once, both links of each joint in the file,
/// each link the child of one joint at most.
fn index_joints<'r>(
    robot: &'r Robot,
    links: &HashMap<&str, usize>,
) -> Result<Joints<'r>, UrdfError> {
    let mut joints: HashMap<&str, usize> = HashMap::with_capacity(robot.joints.len());
    let mut parent: Vec<Option<usize>> = vec![None; robot.links.len()];
    let mut ends = Vec::with_capacity(robot.joints.len());
    for (i, j) in robot.joints.iter().enumerate() {
        if let Some(&first) = joints.get(j.name.as_str()) {
            return Err(UrdfError::DuplicateJoint {
                name: j.name.clone(),
                first_line: robot.joints.get(first).map_or(0, |f| f.line),
                line: j.line,
            });
        }
        joints.insert(j.name.as_str(), i);
        let find = |name: &str, role| {
            links
                .get(name)
                .copied()
                .ok_or_else(|| UrdfError::MissingLink {
                    joint: j.name.clone(),
                    link: name.to_string(),
                    role,
                    line: j.line,
                })
        };
        let p = find(&j.parent, "parent")?;
        let c = find(&j.child, "child")?;
        match parent.get_mut(c) {
            Some(Some(first)) => {
                return Err(UrdfError::TwoParents {
                    link: j.child.clone(),
                    first: robot
                        .joints
                        .get(*first)
                        .map_or_else(String::new, |f| f.name.clone()),
                    second: j.name.clone(),
                    line: j.line,
                })
            }
            Some(slot) => *slot = Some(i),
            None => {}
        }
        ends.push((p, c));
    }
    Ok(Joints {
        names: joints,
        parent,
        ends,
    })
}

/// The one link that is no joint's child.
fn only_root(
    robot: &Robot,
    parent: &[Option<usize>],
    ends: &[(usize, usize)],
) -> Result<usize, UrdfError> {
    let roots: Vec<usize> = (0..robot.links.len())
        .filter(|&l| parent.get(l) == Some(&None))
        .collect();
    match roots.as_slice() {
        [] if robot.links.is_empty() => Err(UrdfError::NoRoot),
        // Links but no root: every link has a parent, so there is a loop.
        [] => Err(loop_from(robot, parent, ends, 0)),
        [r] => Ok(*r),
        _ => Err(UrdfError::ManyRoots {
            links: roots
                .iter()
                .filter_map(|&l| robot.links.get(l).map(|l| l.name.clone()))
                .collect(),
        }),
    }
}

/// Every link, each after its parent, breadth first from `root`; a loop where the root
/// does not reach every link.
fn breadth_first(
    robot: &Robot,
    root: usize,
    parent: &[Option<usize>],
    ends: &[(usize, usize)],
) -> Result<Vec<usize>, UrdfError> {
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
    for (j, &(p, _)) in ends.iter().enumerate() {
        if let Some(c) = children.get_mut(p) {
            c.push(j);
        }
    }
    let mut order = Vec::with_capacity(robot.links.len());
    let mut seen = vec![false; robot.links.len()];
    order.push(root);
    if let Some(s) = seen.get_mut(root) {
        *s = true;
    }
    let mut next = 0;
    while let Some(&l) = order.get(next) {
        next += 1;
        for &j in children.get(l).map_or(&[][..], Vec::as_slice) {
            if let Some(&(_, c)) = ends.get(j) {
                if let Some(s) = seen.get_mut(c).filter(|s| !**s) {
                    *s = true;
                    order.push(c);
                }
            }
        }
    }
    if let Some(unreached) = seen.iter().position(|s| !s) {
        // One root, yet links it does not reach: they hang from a loop.
        return Err(loop_from(robot, parent, ends, unreached));
    }
    Ok(order)
}

/// The loop above `start`, a link with no way up to a root: follow parents until a link
/// repeats. The joints are listed so that each one's child is the next one's parent,
/// starting at the one first in the file.
fn loop_from(
    robot: &Robot,
    parent: &[Option<usize>],
    ends: &[(usize, usize)],
    start: usize,
) -> UrdfError {
    let mut step_of = HashMap::new();
    let mut up = Vec::new();
    let mut link = start;
    while let Some(&Some(j)) = parent.get(link) {
        if let Some(&s) = step_of.get(&link) {
            up.drain(..s);
            break;
        }
        step_of.insert(link, up.len());
        up.push(j);
        link = ends.get(j).map_or(start, |e| e.0);
    }
    up.reverse();
    if let Some(first) = up
        .iter()
        .enumerate()
        .min_by_key(|&(_, j)| *j)
        .map(|(i, _)| i)
    {
        up.rotate_left(first);
    }
    UrdfError::Loop {
        joints: up
            .iter()
            .filter_map(|&j| robot.joints.get(j).map(|j| j.name.clone()))
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::super::{error::UrdfError, xml};
    use super::*;

    fn robot(body: &str) -> Robot {
        xml::parse(&format!("<robot name=\"r\">\n{body}\n</robot>")).unwrap()
    }

    fn j(name: &str, parent: &str, child: &str) -> String {
        format!("<joint name=\"{name}\" type=\"fixed\"><parent link=\"{parent}\"/><child link=\"{child}\"/></joint>\n")
    }

    fn links(names: &[&str]) -> String {
        names
            .iter()
            .map(|n| format!("<link name=\"{n}\"/>\n"))
            .collect()
    }

    fn err(body: &str) -> UrdfError {
        let r = robot(body);
        match Tree::build(&r) {
            Ok(t) => panic!("built: {t:?}"),
            Err(e) => e,
        }
    }

    #[test]
    fn builds_and_orders() {
        let r = robot(&format!(
            "{}{}{}{}",
            links(&["c", "a", "b"]),
            j("jb", "a", "b"),
            j("jc", "b", "c"),
            ""
        ));
        let t = Tree::build(&r).unwrap();
        assert_eq!(t.root, 1);
        assert_eq!(t.order, vec![1, 2, 0]);
        assert_eq!(t.path_to(1), vec![0, 1]);
        assert_eq!(t.child(1), 0);
    }

    #[test]
    fn duplicate_names() {
        let e = err(&links(&["a", "b", "a"]));
        assert!(
            matches!(&e, UrdfError::DuplicateLink { name, first_line: 2, line: 4 } if name == "a"),
            "{e:?}"
        );
        assert!(e.to_string().contains("link named 'a'"), "{e}");
        let e = err(&format!(
            "{}{}{}",
            links(&["a", "b", "c"]),
            j("j", "a", "b"),
            j("j", "a", "c")
        ));
        assert!(
            matches!(&e, UrdfError::DuplicateJoint { name, .. } if name == "j"),
            "{e:?}"
        );
        assert!(e.to_string().contains("joint named 'j'"), "{e}");
    }

    #[test]
    fn missing_link() {
        let e = err(&format!("{}{}", links(&["a"]), j("j", "a", "nope")));
        assert!(
            matches!(&e, UrdfError::MissingLink { joint, link, role: "child", line: 3 } if joint == "j" && link == "nope"),
            "{e:?}"
        );
        assert!(e.to_string().contains("child link 'nope'"), "{e}");
        let e = err(&format!("{}{}", links(&["a"]), j("j", "nope", "a")));
        assert!(
            matches!(&e, UrdfError::MissingLink { role: "parent", .. }),
            "{e:?}"
        );
    }

    #[test]
    fn two_parents() {
        let e = err(&format!(
            "{}{}{}",
            links(&["a", "b", "c"]),
            j("j1", "a", "c"),
            j("j2", "b", "c")
        ));
        assert!(
            matches!(&e, UrdfError::TwoParents { link, first, second, .. } if link == "c" && first == "j1" && second == "j2"),
            "{e:?}"
        );
        assert!(e.to_string().contains("'j1' and 'j2'"), "{e}");
    }

    #[test]
    fn roots() {
        assert_eq!(err(""), UrdfError::NoRoot);
        assert!(err("").to_string().contains("no <link>"));
        let e = err(&format!("{}{}", links(&["a", "b", "c"]), j("j", "a", "b")));
        assert!(
            matches!(&e, UrdfError::ManyRoots { links } if links == &["a", "c"]),
            "{e:?}"
        );
        assert!(e.to_string().contains("'a', 'c'"), "{e}");
    }

    #[test]
    fn loops() {
        // No root at all.
        let e = err(&format!(
            "{}{}{}",
            links(&["a", "b"]),
            j("ab", "a", "b"),
            j("ba", "b", "a")
        ));
        assert_eq!(
            e,
            UrdfError::Loop {
                joints: vec!["ab".into(), "ba".into()]
            }
        );
        assert!(e.to_string().contains("'ab', 'ba' form a loop"), "{e}");
        // A root, and a loop beside it with a link hanging from it.
        let body = format!(
            "{}{}{}{}{}",
            links(&["root", "x", "y", "z", "w"]),
            j("zw", "z", "w"),
            j("xy", "x", "y"),
            j("yz", "y", "z"),
            j("zx", "z", "x"),
        );
        assert_eq!(
            err(&body),
            UrdfError::Loop {
                joints: vec!["xy".into(), "yz".into(), "zx".into()]
            }
        );
        // A joint that is its own parent.
        let e = err(&format!("{}{}", links(&["root", "a"]), j("aa", "a", "a")));
        assert_eq!(
            e,
            UrdfError::Loop {
                joints: vec!["aa".into()]
            }
        );
    }

    #[test]
    fn long_loop_does_not_overflow() {
        let n = 100_000;
        let one = robot(&format!("{}{}", links(&["a"]), j("aa", "a", "a")));
        let (link, joint) = (one.links[0].clone(), one.joints[0].clone());
        let r = Robot {
            name: "r".into(),
            links: (0..n)
                .map(|i| xml::Link {
                    name: format!("l{i}"),
                    ..link.clone()
                })
                .collect(),
            joints: (0..n)
                .map(|i| xml::Joint {
                    name: format!("j{i}"),
                    parent: format!("l{i}"),
                    child: format!("l{}", (i + 1) % n),
                    ..joint.clone()
                })
                .collect(),
        };
        let e = Tree::build(&r).unwrap_err();
        assert!(
            matches!(&e, UrdfError::Loop { joints } if joints.len() == n && joints[0] == "j0"),
            "{e}"
        );
        assert!(e.to_string().contains("and 99992 more"), "{e}");
    }
}
