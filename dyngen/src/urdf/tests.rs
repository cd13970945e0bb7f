//! Whole files through [`read`]: chains, origins, merging, the chain's errors, huge
//! inputs and random mutations.

use super::*;
use crate::model::compose;
use crate::test_kit::SplitMix64;
use std::f64::consts::FRAC_PI_2;

fn opts<'a>(last: Option<&'a str>, lock: &'a [(String, f64)]) -> Options<'a> {
    Options {
        last_joint: last,
        lock,
        unchecked_inertia: false,
    }
}

fn ok(text: &str, options: &Options) -> Chain {
    match read(text, options) {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    }
}

fn err(text: &str, options: &Options) -> UrdfError {
    match read(text, options) {
        Ok(c) => panic!("read: {c:?}"),
        Err(e) => e,
    }
}

fn lock(entries: &[(&str, f64)]) -> Vec<(String, f64)> {
    entries.iter().map(|&(n, v)| (n.to_string(), v)).collect()
}

fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
}

/// A link with a point mass (`m` at `xyz`) or no `<inertial>` (`m` = None).
fn link(name: &str, m: Option<(f64, &str)>) -> String {
    match m {
        None => format!("<link name=\"{name}\"/>\n"),
        Some((m, xyz)) => format!(
            "<link name=\"{name}\"><inertial><origin xyz=\"{xyz}\"/><mass value=\"{m}\"/>\
             <inertia ixx=\"0\" iyy=\"0\" izz=\"0\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
        ),
    }
}

fn joint(name: &str, kind: &str, parent: &str, child: &str, inner: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/>{inner}</joint>\n"
    )
}

fn robot(body: &str) -> String {
    format!("<?xml version=\"1.0\"?>\n<robot name=\"arm\">\n{body}</robot>\n")
}

/// base —j1 (revolute z)→ l1 —j2 (continuous, axis (0, 1, 1))→ l2.
fn two_joint_arm() -> String {
    robot(&format!(
        "<link name=\"base\"><inertial><mass value=\"5\"/>\
         <inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n\
         {}\
         <link name=\"l2\"><inertial><origin xyz=\"0.2 0 0\" rpy=\"0 0 0.5\"/><mass value=\"1\"/>\
         <inertia ixx=\"0.01\" iyy=\"0.02\" izz=\"0.03\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>\
         <visual><geometry><box size=\"1 1 1\"/></geometry></visual></link>\n\
         {}{}",
        link("l1", Some((2.0, "0 0 0.1"))),
        joint(
            "j1",
            "revolute",
            "base",
            "l1",
            "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/><axis xyz=\"0 0 1\"/>\
             <limit lower=\"-2\" upper=\"2.5\" velocity=\"3\" effort=\"40\"/><dynamics damping=\"1\"/>"
        ),
        joint(
            "j2",
            "continuous",
            "l1",
            "l2",
            "<origin xyz=\"0.5 0 0\" rpy=\"0.1 -0.2 0.3\"/><axis xyz=\"0 1 1\"/><limit effort=\"7\" velocity=\"2\"/>"
        ),
    ))
}

#[test]
fn two_joint_arm_origins_axes_limits() {
    let c = ok(&two_joint_arm(), &Options::default());
    assert_eq!((c.robot.as_str(), c.root.as_str()), ("arm", "base"));
    assert!(c.locked.is_empty());
    let [j1, j2] = c.joints.as_slice() else {
        panic!("{c:?}")
    };
    assert_eq!((j1.name.as_str(), j1.link.as_str()), ("j1", "l1"));
    assert_eq!((j1.kind, j1.continuous), (JointKind::Revolute, false));
    assert_eq!(j1.origin, vec![Transform::Trans([0.0, 0.0, 0.3])]);
    assert_eq!(j1.axis, [0.0, 0.0, 1.0]);
    assert_eq!(
        j1.limits,
        Limits {
            lower: -2.0,
            upper: 2.5,
            velocity: 3.0,
            effort: 40.0
        }
    );
    assert_eq!(
        j2.origin,
        vec![
            Transform::Trans([0.5, 0.0, 0.0]),
            Transform::RotZ(0.3),
            Transform::RotY(-0.2),
            Transform::RotX(0.1)
        ]
    );
    let h = 1.0 / 2f64.sqrt();
    assert_eq!(j2.axis, [0.0, h, h]);
    assert_eq!((j2.kind, j2.continuous), (JointKind::Revolute, true));
    assert_eq!(
        j2.limits,
        Limits {
            lower: f64::NEG_INFINITY,
            upper: f64::INFINITY,
            velocity: 2.0,
            effort: 7.0
        }
    );
    // The base's inertia stays out; l1 is a point mass.
    assert_eq!(
        j1.inertial,
        Inertial {
            mass: 2.0,
            com: [0.0, 0.0, 0.1],
            inertia: [0.0; 6]
        }
    );
    // l2's inertial frame is turned 0.5 rad about z: R diag(a, b, c) Rᵀ.
    let (s, co) = 0.5f64.sin_cos();
    let (a, b) = (0.01, 0.02);
    let want = [
        a * co * co + b * s * s,
        a * s * s + b * co * co,
        0.03,
        (a - b) * co * s,
        0.0,
        0.0,
    ];
    assert_eq!(j2.inertial.mass, 1.0);
    assert_eq!(j2.inertial.com, [0.2, 0.0, 0.0]);
    assert!(
        close(&j2.inertial.inertia, &want, 1e-17),
        "{:?}",
        j2.inertial
    );
}

#[test]
fn default_axis_and_prismatic() {
    let text = robot(&format!(
        "{}{}{}",
        link("a", None),
        link("b", None),
        joint(
            "slide",
            "prismatic",
            "a",
            "b",
            "<limit lower=\"0\" upper=\"0.5\"/>"
        )
    ));
    let c = ok(&text, &Options::default());
    let j = &c.joints[0];
    assert_eq!((j.kind, j.axis), (JointKind::Prismatic, [1.0, 0.0, 0.0]));
    assert!(j.origin.is_empty());
    assert_eq!(
        (j.limits.lower, j.limits.upper, j.limits.velocity),
        (0.0, 0.5, f64::INFINITY)
    );
    // Links without <inertial> are massless.
    assert_eq!(
        j.inertial,
        Inertial {
            mass: 0.0,
            com: [0.0; 3],
            inertia: [0.0; 6]
        }
    );
}

/// l2 (1 kg at its origin) with an end effector on a fixed joint turned 90° about z:
/// 3 kg at (0.1, 0, 0) of its frame with principal moments (1, 2, 3).
fn arm_with_end_effector(extra: &str) -> String {
    robot(&format!(
        "{}{}{}{}\
         <link name=\"ee\"><inertial><origin xyz=\"0.1 0 0\"/><mass value=\"3\"/>\
         <inertia ixx=\"1\" iyy=\"2\" izz=\"3\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>\n\
         {}{}{}{extra}",
        link("base", None),
        link("l1", Some((2.0, "0 0 0"))),
        link("l2", Some((1.0, "0 0 0"))),
        link("tool0", None),
        joint("j1", "revolute", "base", "l1", "<axis xyz=\"0 0 1\"/>"),
        joint(
            "j2",
            "revolute",
            "l1",
            "l2",
            "<origin xyz=\"1 0 0\"/><axis xyz=\"0 0 1\"/>"
        ),
        joint(
            "ee_joint",
            "fixed",
            "l2",
            "ee",
            &format!("<origin xyz=\"0.4 0 0\" rpy=\"0 0 {FRAC_PI_2}\"/>")
        ) + joint(
            "tool_joint",
            "fixed",
            "ee",
            "tool0",
            "<origin xyz=\"0 0 0.2\"/>"
        )
        .as_str(),
    ))
}

#[test]
fn fixed_end_effector_is_merged() {
    let c = ok(&arm_with_end_effector(""), &Options::default());
    assert_eq!(c.joints.len(), 2);
    let i = c.joints[1].inertial;
    // In l2's frame the effector's com is at (0.4, 0.1, 0) and its moments are (2, 1, 3).
    // m = 4, c = 3 (0.4, 0.1, 0) / 4 = (0.3, 0.075, 0); d₁ = (−0.3, −0.075, 0),
    // d₂ = (0.1, 0.025, 0): xx = 2 + 1·0.075² + 3·0.025² = 2.0075,
    // yy = 1 + 1·0.3² + 3·0.1² = 1.12, zz = 3 + 1·0.095625 + 3·0.010625 = 3.1275,
    // xy = −(1·0.3·0.075 + 3·0.1·0.025) = −0.03.
    assert_eq!(i.mass, 4.0);
    assert!(close(&i.com, &[0.3, 0.075, 0.0], 1e-15), "{i:?}");
    assert!(
        close(&i.inertia, &[2.0075, 1.12, 3.1275, -0.03, 0.0, 0.0], 1e-14),
        "{i:?}"
    );
    // The same arm ending at the fixed joint: nothing changes.
    assert_eq!(
        ok(&arm_with_end_effector(""), &opts(Some("tool_joint"), &[])),
        c
    );
}

#[test]
fn held_finger_is_merged_at_its_value() {
    // A prismatic finger along y and a revolute one about z on l2, both 0.5 kg, the
    // revolute one's com 0.1 m along its x.
    let fingers = format!(
        "{}{}{}{}",
        link("f1", Some((0.5, "0 0 0"))),
        link("f2", Some((0.5, "0.1 0 0"))),
        joint(
            "slide_finger",
            "prismatic",
            "l2",
            "f1",
            "<origin xyz=\"0.4 0 0\"/><axis xyz=\"0 1 0\"/>"
        ),
        joint(
            "turn_finger",
            "revolute",
            "l2",
            "f2",
            "<origin xyz=\"0 0 0.5\"/><axis xyz=\"0 0 -1\"/><mimic joint=\"slide_finger\"/>"
        ),
    );
    let text = arm_with_end_effector(&fingers);
    let l = lock(&[("slide_finger", 0.02), ("turn_finger", 0.3)]);
    let c = ok(&text, &opts(None, &l));
    assert_eq!(c.locked, l);
    let i = c.joints[1].inertial;
    // Parts in l2's frame: 1 kg at 0, 3 kg at (0.4, 0.1, 0), 0.5 kg at (0.4, 0.02, 0),
    // 0.5 kg at Rz(−0.3)·(0.1, 0, 0) + (0, 0, 0.5).
    let (s, co) = 0.3f64.sin_cos();
    let parts = [
        (1.0, [0.0; 3]),
        (3.0, [0.4, 0.1, 0.0]),
        (0.5, [0.4, 0.02, 0.0]),
        (0.5, [0.1 * co, -0.1 * s, 0.5]),
    ];
    let com: Vec<f64> = (0..3)
        .map(|k| parts.iter().map(|(m, c)| m * c[k]).sum::<f64>() / 5.0)
        .collect();
    assert_eq!(i.mass, 5.0);
    assert!(close(&i.com, &com, 1e-15), "{i:?} {com:?}");
    // Unlocked, with the arm's last joint given: held at 0.
    let c0 = ok(&text, &opts(Some("j2"), &[]));
    assert_eq!(
        c0.locked,
        lock(&[("slide_finger", 0.0), ("turn_finger", 0.0)])
    );
    let parts0 = [
        (1.0, [0.0; 3]),
        (3.0, [0.4, 0.1, 0.0]),
        (0.5, [0.4, 0.0, 0.0]),
        (0.5, [0.1, 0.0, 0.5]),
    ];
    let com0: Vec<f64> = (0..3)
        .map(|k| parts0.iter().map(|(m, c)| m * c[k]).sum::<f64>() / 5.0)
        .collect();
    assert!(close(&c0.joints[1].inertial.com, &com0, 1e-15));
    // Unlocked, without a last joint: two branches to choose from.
    let e = err(&text, &Options::default());
    assert_eq!(
        e,
        UrdfError::ManyBranches {
            tips: vec!["slide_finger".into(), "turn_finger".into()]
        }
    );
    assert!(
        e.to_string().contains("'slide_finger', 'turn_finger'"),
        "{e}"
    );
    assert_eq!(e.user_name(), None);
}

#[test]
fn held_chain_joint() {
    // j1, then a held joint about (1, 0, 1)/√2, then j2: j2's origin carries the held
    // joint's origin and motion, and the held joint's child rides on l1.
    let text = robot(&format!(
        "{}{}{}{}{}{}{}",
        link("base", None),
        link("l1", Some((1.0, "0 0 0"))),
        link("mid", Some((2.0, "0 0 0.1"))),
        link("l2", Some((1.0, "0 0 0"))),
        joint("j1", "revolute", "base", "l1", "<axis xyz=\"0 0 1\"/>"),
        joint(
            "held",
            "revolute",
            "l1",
            "mid",
            "<origin xyz=\"0 0 1\" rpy=\"0.2 0 0\"/><axis xyz=\"1 0 1\"/>"
        ),
        joint(
            "j2",
            "prismatic",
            "mid",
            "l2",
            "<origin xyz=\"0.5 0 0\"/><axis xyz=\"0 0 1\"/>"
        ),
    ));
    let l = lock(&[("held", 0.7)]);
    let c = ok(&text, &opts(None, &l));
    assert_eq!(
        c.joints.iter().map(|j| j.name.as_str()).collect::<Vec<_>>(),
        ["j1", "j2"]
    );
    assert_eq!(c.locked, l);
    let o = &c.joints[1].origin;
    let beta = (0.5f64.sqrt()).atan2(0.5f64.sqrt());
    assert_eq!(
        o,
        &vec![
            Transform::Trans([0.0, 0.0, 1.0]),
            Transform::RotX(0.2),
            Transform::RotY(beta),
            Transform::RotZ(0.7),
            Transform::RotY(-beta),
            Transform::Trans([0.5, 0.0, 0.0]),
        ]
    );
    // The mid link's com in l1: Trans(0, 0, 1)·Rx(0.2)·Rot(a, 0.7)·(0, 0, 0.1).
    let m = compose(&o[..5]);
    let want: Vec<f64> = (0..3).map(|r| m[r][2] * 0.1 + m[r][3]).collect();
    let i = c.joints[0].inertial;
    assert_eq!(i.mass, 3.0);
    let com: Vec<f64> = want.iter().map(|w| w * 2.0 / 3.0).collect();
    assert!(close(&i.com, &com, 1e-15), "{i:?} {com:?}");
    // Held at 0 the motion drops out.
    let l0 = lock(&[("held", 0.0)]);
    let c0 = ok(&text, &opts(Some("j2"), &l0));
    assert_eq!(c0.joints[1].origin.len(), 3);
    // The last joint itself held: the chain ends at j1 with everything on it.
    let l1 = lock(&[("j2", 0.25), ("held", 0.7)]);
    let c1 = ok(&text, &opts(Some("j2"), &l1));
    assert_eq!(c1.joints.len(), 1);
    assert_eq!(c1.joints[0].inertial.mass, 4.0);
    assert_eq!(c1.locked, lock(&[("held", 0.7), ("j2", 0.25)]));
}

#[test]
fn floating_and_unknown_joints() {
    let base = format!(
        "{}{}{}{}",
        link("base", None),
        link("l1", Some((1.0, "0 0 0"))),
        link("x", Some((1.0, "0 0 0"))),
        joint("j1", "revolute", "base", "l1", ""),
    );
    // In the fixed base: ignored.
    let c = ok(
        &robot(&(base.clone() + joint("free", "floating", "base", "x", "").as_str())),
        &Options::default(),
    );
    assert_eq!(c.joints[0].inertial.mass, 1.0);
    // On a merged body: refused.
    for kind in ["floating", "planar", "ball"] {
        let e = err(
            &robot(&(base.clone() + joint("odd", kind, "l1", "x", "").as_str())),
            &Options::default(),
        );
        assert!(
            matches!(&e, UrdfError::UnsupportedJoint { joint, on_chain: false, .. } if joint == "odd"),
            "{e:?}"
        );
        assert!(e.to_string().contains(&format!("'{kind}'")), "{e}");
        let e = err(
            &robot(&(base.clone() + joint("odd", kind, "l1", "x", "").as_str())),
            &opts(None, &lock(&[("odd", 1.0)])),
        );
        assert!(matches!(&e, UrdfError::LockNotMovable { .. }), "{e:?}");
    }
    // On the chain: refused.
    let e = err(
        &robot(&format!(
            "{}{}{}{}{}",
            link("base", None),
            link("a", None),
            link("b", None),
            joint("free", "floating", "base", "a", ""),
            joint("j", "revolute", "a", "b", "")
        )),
        &Options::default(),
    );
    assert!(
        matches!(&e, UrdfError::UnsupportedJoint { joint, on_chain: true, .. } if joint == "free"),
        "{e:?}"
    );
    assert!(e.to_string().contains("on the chain"), "{e}");
}

#[test]
fn unknown_names_suggest_close_ones() {
    let text = two_joint_arm();
    let e = err(&text, &opts(Some("J_2"), &[]));
    assert_eq!(
        e,
        UrdfError::UnknownJoint {
            name: "J_2".into(),
            source: NameSource::LastJoint,
            suggestions: vec!["j2".into()]
        }
    );
    assert_eq!(e.user_name(), Some("J_2"));
    assert!(
        e.to_string().contains("last joint 'J_2'") && e.to_string().contains("did you mean 'j2'"),
        "{e}"
    );
    // A link's name: the joint whose child it is. Two edits away: both joints.
    let l = lock(&[("l2", 0.0)]);
    let e = err(&text, &opts(None, &l));
    assert!(
        matches!(&e, UrdfError::UnknownJoint { source: NameSource::Lock, suggestions, .. } if suggestions == &["j2", "j1"]),
        "{e:?}"
    );
    assert_eq!(e.user_name(), Some("l2"));
    assert!(e.to_string().starts_with("locked joint 'l2'"), "{e}");
    let e = err(&text, &opts(Some("shoulder"), &[]));
    assert!(matches!(&e, UrdfError::UnknownJoint { suggestions, .. } if suggestions.is_empty()));
    assert!(!e.to_string().contains("did you mean"), "{e}");
}

#[test]
fn bad_locks() {
    let text = arm_with_end_effector("");
    let e = err(&text, &opts(None, &lock(&[("ee_joint", 0.1)])));
    assert!(
        matches!(&e, UrdfError::LockNotMovable { name, kind, .. } if name == "ee_joint" && kind == "fixed"),
        "{e:?}"
    );
    assert_eq!(e.user_name(), Some("ee_joint"));
    assert!(
        e.to_string().contains("'ee_joint'") && e.to_string().contains("'fixed'"),
        "{e}"
    );
    let e = err(&text, &opts(None, &lock(&[("j1", 0.1), ("j1", 0.2)])));
    assert_eq!(e, UrdfError::DuplicateLock { name: "j1".into() });
    assert_eq!(e.user_name(), Some("j1"));
    assert!(e.to_string().contains("'j1' is locked twice"), "{e}");
    let e = err(&text, &opts(None, &lock(&[("j2", f64::NAN)])));
    assert!(
        matches!(&e, UrdfError::BadLockValue { name, .. } if name == "j2"),
        "{e:?}"
    );
    assert_eq!(e.user_name(), Some("j2"));
    assert!(e.to_string().contains("'j2'"), "{e}");
}

#[test]
fn no_moving_joint() {
    let text = arm_with_end_effector("");
    let e = err(&text, &opts(None, &lock(&[("j1", 0.0), ("j2", 0.0)])));
    assert_eq!(e, UrdfError::NoMovingJoint { last_joint: None });
    assert_eq!(e.user_name(), None);
    assert!(e.to_string().contains("no moving joint"), "{e}");
    let e = err(&text, &opts(Some("j1"), &lock(&[("j1", 0.0)])));
    assert_eq!(
        e,
        UrdfError::NoMovingJoint {
            last_joint: Some("j1".into())
        }
    );
    assert_eq!(e.user_name(), Some("j1"));
    assert!(e.to_string().contains("last joint 'j1'"), "{e}");
    let fixed_only = robot(&format!(
        "{}{}{}",
        link("a", None),
        link("b", None),
        joint("f", "fixed", "a", "b", "")
    ));
    assert_eq!(
        err(&fixed_only, &Options::default()),
        UrdfError::NoMovingJoint { last_joint: None }
    );
}

#[test]
fn mimic_on_chain() {
    let text = robot(&format!(
        "{}{}{}{}{}",
        link("a", None),
        link("b", None),
        link("c", None),
        joint("j1", "revolute", "a", "b", ""),
        joint(
            "j2",
            "revolute",
            "b",
            "c",
            "<mimic joint=\"j1\" multiplier=\"2\"/>"
        ),
    ));
    let e = err(&text, &Options::default());
    assert!(
        matches!(&e, UrdfError::MimicOnChain { joint, line: 7 } if joint == "j2"),
        "{e:?}"
    );
    assert!(
        e.to_string().contains("joint 'j2'") && e.to_string().contains("mimic"),
        "{e}"
    );
    // Held, it is fine; so is ending the chain before it.
    assert_eq!(
        ok(&text, &opts(None, &lock(&[("j2", 0.1)]))).joints.len(),
        1
    );
    assert_eq!(
        ok(&text, &opts(Some("j1"), &[])).locked,
        lock(&[("j2", 0.0)])
    );
}

#[test]
fn merged_numbers_too_large() {
    let text = robot(&format!(
        "{}{}{}{}{}",
        link("a", None),
        link("b", Some((1e308, "0 0 0"))),
        link("c", Some((1e308, "0 0 0"))),
        joint("j", "revolute", "a", "b", ""),
        joint("f", "fixed", "b", "c", ""),
    ));
    let e = err(&text, &Options::default());
    assert_eq!(e, UrdfError::NotFinite { link: "b".into() });
    assert!(e.to_string().contains("link 'b'"), "{e}");
}

#[test]
fn file_errors_come_through_read() {
    let e = err("<robot name=\"r\"><link name=\"a\"/>", &Options::default());
    assert!(matches!(e, UrdfError::Xml { .. }), "{e:?}");
    assert_eq!(e.user_name(), None);
    let e = err(&robot(&link("a", None)), &Options::default());
    assert_eq!(e, UrdfError::NoMovingJoint { last_joint: None });
}

/// `n` + 1 links in one chain, 0.1 m apart along z, 1 kg each 0.1 m up its z but the
/// root; joint i (from 1) revolute about y when odd, fixed when even.
fn long_chain(n: usize) -> String {
    let mut body = String::with_capacity(n * 330);
    body.push_str("<link name=\"l0\"/>\n");
    for i in 1..=n {
        let kind = if i % 2 == 1 { "revolute" } else { "fixed" };
        body.push_str(&link(&format!("l{i}"), Some((1.0, "0 0 0.1"))));
        body.push_str(&joint(
            &format!("j{i}"),
            kind,
            &format!("l{}", i - 1),
            &format!("l{i}"),
            "<origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/>",
        ));
    }
    robot(&body)
}

#[test]
fn deep_file_does_not_overflow() {
    // 100,000 links, half of them merged: every step is iterative.
    let n = 100_000;
    let c = ok(&long_chain(n), &Options::default());
    assert_eq!(c.joints.len(), n / 2);
    let last = &c.joints[n / 2 - 1];
    assert_eq!(
        (last.name.as_str(), last.link.as_str()),
        ("j99999", "l99999")
    );
    assert_eq!(last.origin, vec![Transform::Trans([0.0, 0.0, 0.1]); 2]);
    // Each moving link carries the next: 2 kg, com halfway between 0.1 and 0.2.
    assert_eq!(last.inertial.mass, 2.0);
    assert!(close(&last.inertial.com, &[0.0, 0.0, 0.15], 1e-15));
    assert!(close(
        &last.inertial.inertia,
        &[0.005, 0.005, 0.0, 0.0, 0.0, 0.0],
        1e-15
    ));
}

/// The structs of a chain of `n` joints of one kind (no XML: the deep tests of the
/// later steps need not pay for parsing).
fn chain_structs(n: usize, kind: xml::Kind) -> xml::Robot {
    let inertial = xml::RawInertial {
        mass: 1.0,
        xyz: [0.0, 0.0, 0.1],
        rpy: [0.0; 3],
        inertia: [0.0; 6],
        lines: [0, 0],
    };
    xml::Robot {
        name: "r".into(),
        links: (0..=n)
            .map(|i| xml::Link {
                name: format!("l{i}"),
                line: i + 1,
                inertial: (i > 0).then(|| inertial.clone()),
            })
            .collect(),
        joints: (1..=n)
            .map(|i| xml::Joint {
                name: format!("j{i}"),
                line: i,
                kind: kind.clone(),
                parent: format!("l{}", i - 1),
                child: format!("l{i}"),
                xyz: [0.0, 0.0, 0.1],
                rpy: [0.0; 3],
                axis: [0.0, 0.0, 1.0],
                limits: Limits {
                    lower: f64::NEG_INFINITY,
                    upper: f64::INFINITY,
                    velocity: f64::INFINITY,
                    effort: f64::INFINITY,
                },
                mimic: false,
            })
            .collect(),
    }
}

#[test]
fn deep_held_tail_is_merged() {
    // The chain ends halfway: 50,000 prismatic joints beyond it, held at 0, all merge
    // into the last moving link.
    let n = 100_000;
    let r = chain_structs(n, xml::Kind::Prismatic);
    let t = tree::Tree::build(&r).unwrap();
    let sel = chain::select(&t, &opts(Some("j50000"), &[])).unwrap();
    assert_eq!((sel.moving, sel.path.len()), (50_000, 50_000));
    let bodies = merge::bodies(&t, &sel, true).unwrap();
    let last = bodies[49_999];
    assert_eq!(last.mass, 50_001.0);
    // Link l50000 + k sits 0.1 k above l50000, its com 0.1 higher: mean 0.1 (1 + 25,000).
    assert!((last.com[2] - 2500.1).abs() < 1e-6, "{last:?}");
    // Without a last joint the tip is searched bottom-up in one pass.
    let sel = chain::select(&t, &Options::default()).unwrap();
    assert_eq!(sel.moving, n);
}

/// Markup, names and numbers the mutations insert.
const TOKENS: &[&str] = &[
    "<",
    ">",
    "/>",
    "\"",
    "=",
    " ",
    "0",
    "-1",
    "1e309",
    "nan",
    "0 0 0",
    "é",
    "\n",
    "&amp;",
    "&bogus;",
    "<!--",
    "-->",
    "<link name=\"l1\"/>",
    "<link name=\"zz\"/>",
    "<joint name=\"j1\" type=\"revolute\">",
    "</joint>",
    "</robot>",
    "type=\"fixed\"",
    "type=\"floating\"",
    "type=\"continuous\"",
    "<mimic joint=\"j1\"/>",
    "<axis xyz=\"0 0 0\"/>",
    "link=\"base\"",
    "link=\"ee\"",
    "link=\"l1\"",
    "<inertial>",
    "</inertial>",
    "<mass value=\"-2\"/>",
];
const NUMBERS: &[&str] = &[
    "0", "-0", "1", "-1", "0.5", "3.14159", "-2.5", "1e-300", "1e300", "-1e300", "1e308",
];
const VALUES: &[&str] = &[
    "0",
    "1",
    "-1",
    "0 0 0",
    "1 0 0",
    "0 0 -1",
    "0.3 -0.2 1e-300",
    "1e308 1e308 1e308",
    "x",
    "",
    "nan",
    "1 2",
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "ball",
    "base",
    "l1",
    "l2",
    "ee",
    "tool0",
    "f1",
    "f2",
    "j1",
    "j2",
    "slide_finger",
];

/// The file the mutations start from: the arm with an end effector and two fingers,
/// one of them a mimic joint about a tilted axis.
fn mutation_seed() -> Vec<char> {
    let fingers = format!(
        "{}{}{}{}",
        link("f1", Some((0.5, "0 0 0"))),
        link("f2", Some((0.5, "0.1 0 0"))),
        joint(
            "slide_finger",
            "prismatic",
            "l2",
            "f1",
            "<origin xyz=\"0.4 0 0\"/><axis xyz=\"0 1 0\"/><limit lower=\"0\" upper=\"0.04\"/>"
        ),
        joint(
            "turn_finger",
            "revolute",
            "l2",
            "f2",
            "<origin rpy=\"0 0.5 0\"/><axis xyz=\"1 1 0\"/><mimic joint=\"slide_finger\"/>"
        ),
    );
    arm_with_end_effector(&fingers).chars().collect()
}

/// One random edit of `text` at a random place: a cut, an inserted token, a changed
/// character, a copied run, or (always, when `values_only`) an attribute's value
/// replaced, which keeps the XML well-formed so that the later steps see it.
fn mutate(text: &mut Vec<char>, rng: &mut SplitMix64, values_only: bool) {
    let at = rng.below(text.len() + 1);
    let len = 1 + rng.below(12);
    let end = (at + len).min(text.len());
    match if values_only { 4 } else { rng.below(5) } {
        0 => {
            text.drain(at..end);
        }
        1 => {
            let t = TOKENS[rng.below(TOKENS.len())];
            text.splice(at..at, t.chars());
        }
        2 => {
            if let Some(c) = text.get_mut(at) {
                *c = ['<', '>', '"', '/', ' ', '1', '.', '-', 'e', 'x', '\0', '\t'][rng.below(12)];
            }
        }
        3 => {
            let copy: Vec<char> = text[at..end].to_vec();
            let to = rng.below(text.len() + 1);
            text.splice(to..to, copy);
        }
        // An attribute's value replaced: the XML stays well-formed, so these
        // reach the later steps.
        _ => {
            let quotes: Vec<usize> = (0..text.len()).filter(|&i| text[i] == '"').collect();
            let k = rng.below(quotes.len() / 2) * 2;
            if let (Some(&a), Some(&b)) = (quotes.get(k), quotes.get(k + 1)) {
                let old: String = text[a + 1..b].iter().collect();
                let numeric = old.split_whitespace().all(|w| w.parse::<f64>().is_ok());
                // Numbers become other numbers (most of the time), names other names.
                let new = if numeric && rng.below(4) > 0 {
                    let words: Vec<&str> = old
                        .split_whitespace()
                        .map(|_| NUMBERS[rng.below(NUMBERS.len())])
                        .collect();
                    words.join(" ")
                } else {
                    VALUES[rng.below(VALUES.len())].to_string()
                };
                text.splice(a + 1..b, new.chars());
            }
        }
    }
}

#[test]
fn random_mutations_never_panic() {
    let seed = mutation_seed();
    let locks = [
        lock(&[]),
        lock(&[]),
        lock(&[("slide_finger", 0.01), ("turn_finger", -0.2)]),
        lock(&[("j2", 1.0)]),
        lock(&[("ee_joint", 0.0)]),
    ];
    let lasts = [
        None,
        Some("j2"),
        Some("j2"),
        Some("j1"),
        Some("slide_finger"),
        Some("tool_joint"),
        Some("nope"),
    ];
    // A fixed sequence, so a failure reproduces.
    let mut rng = SplitMix64(0x0BAD_0F11E5);
    let (mut oks, mut errs) = (0, 0);
    for round in 0..500 {
        let mut text = seed.clone();
        // Half the rounds change only attribute values, keeping the XML well-formed so
        // that the later steps see them; the others also break the markup.
        let values_only = round % 2 == 0;
        for _ in 0..1 + rng.below(3) {
            mutate(&mut text, &mut rng, values_only);
        }
        let text: String = text.into_iter().collect();
        let options = opts(
            lasts[rng.below(lasts.len())],
            &locks[rng.below(locks.len())],
        );
        let got = std::panic::catch_unwind(|| read(&text, &options).map_err(|e| e.to_string()));
        match got {
            Ok(Ok(_)) => oks += 1,
            Ok(Err(msg)) => {
                assert!(
                    !msg.is_empty() && !msg.contains('\n'),
                    "round {round}: {msg:?}"
                );
                errs += 1;
            }
            Err(_) => panic!("round {round}: read panicked on {options:?} and\n{text}"),
        }
    }
    // Both outcomes occur, so the mutations neither wreck every file nor miss them all.
    assert!(oks > 30 && errs > 100, "{oks} read, {errs} refused");
}

/// base —j1→ l1 (chain) —f (fixed)→ side, and base —h (revolute, off the chain)→ leg;
/// `side` and `leg` have the inertia `inertia`.
fn arm_with_side_links(inertia: &str) -> String {
    let body = |name: &str| {
        format!(
            "<link name=\"{name}\"><inertial><mass value=\"1\"/><inertia {inertia} ixy=\"0\" \
             ixz=\"0\" iyz=\"0\"/></inertial></link>\n"
        )
    };
    robot(&format!(
        "<link name=\"base\"/>\n{}{}{}{}{}{}",
        link("l1", Some((2.0, "0 0 0.1"))),
        body("side"),
        body("leg"),
        joint("j1", "revolute", "base", "l1", "<axis xyz=\"0 0 1\"/>"),
        joint("f", "fixed", "l1", "side", "<origin xyz=\"0.1 0 0\"/>"),
        joint("h", "revolute", "base", "leg", "<axis xyz=\"0 1 0\"/>"),
    ))
}

#[test]
fn negative_moments_are_checked_on_the_links_that_enter() {
    let last = opts(Some("j1"), &[]);
    // Rounding noise is zero, wherever the link is.
    let c = ok(
        &arm_with_side_links("ixx=\"-5.42101e-20\" iyy=\"0.01\" izz=\"0.01\""),
        &last,
    );
    assert!(
        c.joints[0].inertial.inertia.iter().all(|x| *x >= 0.0),
        "{c:?}"
    );
    // A real negative moment: `leg` hangs from the fixed base and never enters; `side`
    // is merged into l1, so the error names it as off the chain.
    let e = err(
        &arm_with_side_links("ixx=\"-0.5\" iyy=\"0.01\" izz=\"0.01\""),
        &last,
    );
    assert!(
        matches!(&e, UrdfError::NegativeInertia { link, entry: "ixx", merged_into: Some(into), .. }
            if link == "side" && into == "l1"),
        "{e:?}"
    );
    let text = e.to_string();
    assert!(
        text.contains("off the chain") && text.contains("unchecked: inertia"),
        "{text}"
    );
    // `unchecked: inertia` takes the file as it is.
    let unchecked = Options {
        unchecked_inertia: true,
        ..last
    };
    let c = ok(
        &arm_with_side_links("ixx=\"-0.5\" iyy=\"0.01\" izz=\"0.01\""),
        &unchecked,
    );
    assert_eq!(c.joints.len(), 1);
    // A chain link's own negative mass.
    let text = robot(&format!(
        "<link name=\"base\"/>\n{}{}",
        link("l1", Some((-2.0, "0 0 0.1"))),
        joint("j1", "revolute", "base", "l1", "<axis xyz=\"0 0 1\"/>"),
    ));
    let e = err(&text, &Options::default());
    assert!(
        matches!(&e, UrdfError::NegativeMass { link, merged_into: None, .. } if link == "l1"),
        "{e:?}"
    );
}
