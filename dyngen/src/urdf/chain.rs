//! Step 3: which joints move. The options' names are checked, the chain is the path
//! from the root to `last_joint` (or to the tip of the only branch with moving
//! joints), and every joint gets its role: moving, held at a value, fixed, or of a
//! type the reader cannot hold.

use std::collections::HashMap;

use super::error::{NameSource, UrdfError};
use super::tree::Tree;
use super::xml::Kind;
use super::Options;

/// What a joint does in the chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Role {
    /// The k-th moving joint of the chain (0 = nearest the root).
    Moving(usize),
    /// A movable joint held at this value (locked, or off the chain).
    Held(f64),
    /// A `fixed` joint.
    Fixed,
    /// `floating`, `planar` or an unknown type off the chain: fine in the fixed base,
    /// an error where its child would be merged into a chain link.
    Unsupported,
}

/// The joints' roles.
#[derive(Debug)]
pub(super) struct Selection {
    /// The joints from the root to the last joint.
    pub path: Vec<usize>,
    /// Each joint's role, by index.
    pub roles: Vec<Role>,
    /// How many joints are moving.
    pub moving: usize,
}

/// Chooses the chain and the joints' roles.
pub(super) fn select(tree: &Tree, options: &Options) -> Result<Selection, UrdfError> {
    let robot = tree.robot;
    let tip = match options.last_joint {
        Some(name) => lookup(tree, name, NameSource::LastJoint)?,
        None => None,
    };
    let locks = locks(tree, options)?;
    let tip = match tip {
        Some(t) => t,
        None => only_tip(tree, &locks)?,
    };
    let path = tree.path_to(tip);
    let mut roles: Vec<Role> = robot
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| match &j.kind {
            k if k.movable() => Role::Held(locks.get(&i).copied().unwrap_or(0.0)),
            Kind::Fixed => Role::Fixed,
            _ => Role::Unsupported,
        })
        .collect();
    let mut moving = 0;
    for &i in &path {
        let (Some(j), Some(role)) = (robot.joints.get(i), roles.get_mut(i)) else {
            continue;
        };
        match role {
            Role::Unsupported => {
                return Err(UrdfError::UnsupportedJoint {
                    joint: j.name.clone(),
                    kind: j.kind.name().to_string(),
                    on_chain: true,
                    line: j.line,
                })
            }
            Role::Held(_) if !locks.contains_key(&i) => {
                if j.mimic {
                    return Err(UrdfError::MimicOnChain {
                        joint: j.name.clone(),
                        line: j.line,
                    });
                }
                *role = Role::Moving(moving);
                moving += 1;
            }
            _ => {}
        }
    }
    if moving == 0 {
        return Err(UrdfError::NoMovingJoint {
            last_joint: options.last_joint.map(str::to_string),
        });
    }
    Ok(Selection {
        path,
        roles,
        moving,
    })
}

/// The joint named `name`, or an error with close names.
fn lookup(tree: &Tree, name: &str, source: NameSource) -> Result<Option<usize>, UrdfError> {
    match tree.joints.get(name) {
        Some(&i) => Ok(Some(i)),
        None => Err(UrdfError::UnknownJoint {
            name: name.to_string(),
            source,
            suggestions: suggestions(tree, name),
        }),
    }
}

/// The locks by joint index, checked.
fn locks(tree: &Tree, options: &Options) -> Result<HashMap<usize, f64>, UrdfError> {
    let mut locks = HashMap::new();
    for (name, value) in options.lock {
        let Some(i) = lookup(tree, name, NameSource::Lock)? else {
            continue;
        };
        let Some(j) = tree.robot.joints.get(i) else {
            continue;
        };
        if !j.kind.movable() {
            return Err(UrdfError::LockNotMovable {
                name: name.clone(),
                kind: j.kind.name().to_string(),
                line: j.line,
            });
        }
        if !value.is_finite() {
            return Err(UrdfError::BadLockValue {
                name: name.clone(),
                value: *value,
            });
        }
        if locks.insert(i, *value).is_some() {
            return Err(UrdfError::DuplicateLock { name: name.clone() });
        }
    }
    Ok(locks)
}

/// Without `last_joint`: the one movable, unlocked joint below which no other is.
fn only_tip(tree: &Tree, locks: &HashMap<usize, f64>) -> Result<usize, UrdfError> {
    let joints = &tree.robot.joints;
    let candidate =
        |i: usize| joints.get(i).is_some_and(|j| j.kind.movable()) && !locks.contains_key(&i);
    // Whether a candidate lies below each link: children before parents, in one pass.
    let mut below = vec![false; tree.parent.len()];
    for &l in tree.order.iter().rev() {
        let Some(&Some(j)) = tree.parent.get(l) else {
            continue;
        };
        let here = candidate(j) || below.get(l).copied().unwrap_or(false);
        if let Some(b) = tree.ends.get(j).and_then(|e| below.get_mut(e.0)) {
            *b |= here;
        }
    }
    let tips: Vec<usize> = (0..joints.len())
        .filter(|&i| candidate(i) && !below.get(tree.child(i)).copied().unwrap_or(false))
        .collect();
    match tips.as_slice() {
        [] => Err(UrdfError::NoMovingJoint { last_joint: None }),
        [t] => Ok(*t),
        _ => Err(UrdfError::ManyBranches {
            tips: tips
                .iter()
                .filter_map(|&i| joints.get(i).map(|j| j.name.clone()))
                .collect(),
        }),
    }
}

/// Joints whose names are close to `name`: at most two edits away, or equal ignoring
/// case and underscores; first, when `name` is a link, the joint whose child it is
/// (a common slip: naming the link for the joint).
fn suggestions(tree: &Tree, name: &str) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(&Some(j)) = tree.links.get(name).and_then(|&l| tree.parent.get(l)) {
        if let Some(j) = tree.robot.joints.get(j) {
            out.push(j.name.clone());
        }
    }
    // Same name but for case and underscores first: those are the likelier meant.
    let key = loose(name);
    let mut near = Vec::new();
    for j in &tree.robot.joints {
        if out.contains(&j.name) {
            continue;
        }
        if loose(&j.name) == key {
            out.push(j.name.clone());
        } else if within_two_edits(name, &j.name) {
            near.push(j.name.clone());
        }
    }
    out.extend(near);
    out
}

fn loose(s: &str) -> String {
    s.chars()
        .filter(|&c| c != '_')
        .flat_map(char::to_lowercase)
        .collect()
}

/// Whether the edit (Levenshtein) distance of `a` and `b` is at most 2. Names longer
/// than 64 characters are not compared (the cost is quadratic in their length).
fn within_two_edits(a: &str, b: &str) -> bool {
    let a: Vec<char> = a.chars().take(65).collect();
    let b: Vec<char> = b.chars().take(65).collect();
    if a.len() > 64 || b.len() > 64 || a.len().abs_diff(b.len()) > 2 {
        return false;
    }
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut row = Vec::with_capacity(b.len() + 1);
        row.push(i + 1);
        for (k, cb) in b.iter().enumerate() {
            let sub = prev
                .get(k)
                .map_or(usize::MAX, |&d| d + usize::from(ca != cb));
            let del = prev.get(k + 1).map_or(usize::MAX, |&d| d + 1);
            let ins = row.get(k).map_or(usize::MAX, |&d| d + 1);
            row.push(sub.min(del).min(ins));
        }
        prev = row;
    }
    prev.last().is_some_and(|&d| d <= 2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance() {
        assert!(within_two_edits("elbow", "elbow"));
        assert!(within_two_edits("elbow", "elbo"));
        assert!(within_two_edits("elbow", "ebolw"));
        assert!(!within_two_edits("elbow", "ebloww"));
        assert!(!within_two_edits("elbow", "wrist"));
        assert!(!within_two_edits("", "abc"));
        assert!(within_two_edits("", "ab"));
        let long = "x".repeat(100);
        assert!(!within_two_edits(&long, &long));
        assert_eq!(loose("Panda_Joint_1"), "pandajoint1");
    }
}
