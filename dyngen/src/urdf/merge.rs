//! Step 4: every link rigidly attached to a chain link (through fixed or held joints)
//! merged into it, as Pinocchio merges the bodies of fixed joints: masses add, the
//! centre of mass is the mass-weighted mean, and each part's inertia is carried to the
//! common centre of mass by the parallel-axis theorem.
//!
//! The root link, and whatever is rigidly attached to it, is the fixed base: it never
//! moves, so it is left out.

use nalgebra::{Matrix3, Vector3};

use super::chain::{Role, Selection};
use super::error::UrdfError;
use super::frames::{self, Iso};
use super::tree::Tree;
use super::xml::RawInertial;
use super::Inertial;

/// One rigid part: mass, centre of mass and inertia about it, in some frame.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Part {
    m: f64,
    c: Vector3<f64>,
    i: Matrix3<f64>,
}

/// The merged inertial data of each moving joint's child link, in its frame. Every link
/// that enters a body must have a mass and diagonal moments of at least 0 (unless
/// `checked` is false: `unchecked: inertia`).
pub(super) fn bodies(
    tree: &Tree,
    sel: &Selection,
    checked: bool,
) -> Result<Vec<Inertial>, UrdfError> {
    let robot = tree.robot;
    // For each link: the moving joint whose child link it is merged into (None in the
    // fixed base), and its placement in that link's frame. Parents come first in
    // `tree.order`, so one pass fills both.
    let n = robot.links.len();
    let mut body: Vec<Option<usize>> = vec![None; n];
    let mut place: Vec<Iso> = vec![Iso::identity(); n];
    let mut transforms = Vec::new();
    for &l in &tree.order {
        let Some(&Some(j)) = tree.parent.get(l) else {
            continue;
        };
        let (Some(joint), Some(&role), Some(&(p, _))) =
            (robot.joints.get(j), sel.roles.get(j), tree.ends.get(j))
        else {
            continue;
        };
        let above = body.get(p).copied().flatten();
        let (b, x) = match (role, above) {
            (Role::Moving(k), _) => (Some(k), Iso::identity()),
            (_, None) => (None, Iso::identity()),
            (Role::Unsupported, Some(_)) => {
                return Err(UrdfError::UnsupportedJoint {
                    joint: joint.name.clone(),
                    kind: joint.kind.name().to_string(),
                    on_chain: false,
                    line: joint.line,
                })
            }
            (Role::Fixed | Role::Held(_), Some(k)) => {
                transforms.clear();
                frames::origin(joint, &mut transforms);
                if let Role::Held(v) = role {
                    frames::motion(joint, v, &mut transforms);
                }
                let parent = place.get(p).copied().unwrap_or_else(Iso::identity);
                (Some(k), parent.then(&Iso::of(&transforms)))
            }
        };
        if let Some(s) = body.get_mut(l) {
            *s = b;
        }
        if let Some(s) = place.get_mut(l) {
            *s = x;
        }
    }
    let chain_links: Vec<&str> = sel
        .path
        .iter()
        .filter(|&&j| matches!(sel.roles.get(j), Some(Role::Moving(_))))
        .filter_map(|&j| robot.joints.get(j).map(|j| j.child.as_str()))
        .collect();
    let mut parts: Vec<Vec<Part>> = vec![Vec::new(); sel.moving];
    for (l, link) in robot.links.iter().enumerate() {
        let (Some(&Some(k)), Some(x), Some(raw)) = (body.get(l), place.get(l), &link.inertial)
        else {
            continue;
        };
        if checked {
            let into = chain_links.get(k).copied().unwrap_or_default();
            physical(&link.name, raw, (into != link.name).then_some(into))?;
        }
        if let Some(ps) = parts.get_mut(k) {
            ps.push(carried(&own(raw), x));
        }
    }
    parts
        .iter()
        .zip(
            sel.path
                .iter()
                .filter(|&&j| matches!(sel.roles.get(j), Some(Role::Moving(_)))),
        )
        .map(|(ps, &j)| {
            let inertial = combine(ps);
            let finite = inertial.mass.is_finite()
                && inertial
                    .com
                    .iter()
                    .chain(&inertial.inertia)
                    .all(|x| x.is_finite());
            if finite {
                Ok(inertial)
            } else {
                Err(UrdfError::NotFinite {
                    link: robot
                        .joints
                        .get(j)
                        .map_or_else(String::new, |j| j.child.clone()),
                })
            }
        })
        .collect()
}

/// A link's mass and diagonal moments are at least 0; `merged_into` names the chain link
/// an off-chain link is merged into, for the message.
fn physical(link: &str, raw: &RawInertial, merged_into: Option<&str>) -> Result<(), UrdfError> {
    let merged_into = merged_into.map(str::to_string);
    if raw.mass < 0.0 {
        return Err(UrdfError::NegativeMass {
            link: link.to_string(),
            mass: raw.mass,
            line: raw.lines[0],
            merged_into,
        });
    }
    let names = ["ixx", "iyy", "izz"];
    for (&value, entry) in raw.inertia.iter().zip(names) {
        if value < 0.0 {
            return Err(UrdfError::NegativeInertia {
                link: link.to_string(),
                entry,
                value,
                line: raw.lines[1],
                merged_into,
            });
        }
    }
    Ok(())
}

/// A link's `<inertial>` in the link frame: com = xyz, inertia R(rpy)·I·R(rpy)ᵀ.
fn own(raw: &RawInertial) -> Part {
    let [xx, yy, zz, xy, xz, yz] = raw.inertia;
    let i = Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz);
    // Most files give no rpy: skip the (exact) identity rotation.
    let i = if raw.rpy == [0.0; 3] {
        i
    } else {
        let r = frames::rpy(raw.rpy);
        r * i * r.transpose()
    };
    Part {
        m: raw.mass,
        c: Vector3::from(raw.xyz),
        i,
    }
}

/// `part` given in a frame placed at `x`, expressed in the outer frame.
fn carried(part: &Part, x: &Iso) -> Part {
    // A moving joint's own child link is already in its frame.
    if *x == Iso::identity() {
        return *part;
    }
    Part {
        m: part.m,
        c: x.r * part.c + x.p,
        i: x.r * part.i * x.r.transpose(),
    }
}

/// The parts as one body: m = Σ m_k, c = Σ m_k c_k / m, I = Σ (I_k + m_k (|d_k|² 1 −
/// d_k d_kᵀ)) with d_k = c_k − c; all zero when m = 0.
fn combine(parts: &[Part]) -> Inertial {
    let m: f64 = parts.iter().map(|p| p.m).sum();
    if m == 0.0 {
        return Inertial {
            mass: 0.0,
            com: [0.0; 3],
            inertia: [0.0; 6],
        };
    }
    let c = parts.iter().fold(Vector3::zeros(), |s, p| s + p.c * p.m) / m;
    let i = parts.iter().fold(Matrix3::zeros(), |s, p| {
        let d = p.c - c;
        s + p.i + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * p.m
    });
    // The rotations leave rounding-level asymmetry: average the two halves.
    let off = |a: usize, b: usize| 0.5 * (i[(a, b)] + i[(b, a)]);
    Inertial {
        mass: m,
        com: [c.x, c.y, c.z],
        inertia: [
            i[(0, 0)],
            i[(1, 1)],
            i[(2, 2)],
            off(0, 1),
            off(0, 2),
            off(1, 2),
        ],
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Transform;

    fn part(m: f64, c: [f64; 3], i: [[f64; 3]; 3]) -> Part {
        Part {
            m,
            c: Vector3::from(c),
            i: Matrix3::from_fn(|a, b| i[a][b]),
        }
    }

    #[test]
    fn two_point_masses() {
        // 1 kg at x = 0 and 3 kg at x = 4: com at x = 3; Iyy = Izz = 1·3² + 3·1² = 12.
        let got = combine(&[
            part(1.0, [0.0; 3], [[0.0; 3]; 3]),
            part(3.0, [4.0, 0.0, 0.0], [[0.0; 3]; 3]),
        ]);
        assert_eq!(got.mass, 4.0);
        assert_eq!(got.com, [3.0, 0.0, 0.0]);
        assert_eq!(got.inertia, [0.0, 12.0, 12.0, 0.0, 0.0, 0.0]);
        // Off-diagonal terms: 2 kg at (1, 1, 0) and (−1, −1, 0): Ixy = −Σ m x y = −4.
        let got = combine(&[
            part(2.0, [1.0, 1.0, 0.0], [[0.0; 3]; 3]),
            part(2.0, [-1.0, -1.0, 0.0], [[0.0; 3]; 3]),
        ]);
        assert_eq!(got.inertia, [4.0, 4.0, 8.0, -4.0, 0.0, 0.0]);
    }

    #[test]
    fn zero_mass_is_all_zero() {
        let got = combine(&[part(
            0.0,
            [1.0, 2.0, 3.0],
            [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
        )]);
        assert_eq!((got.mass, got.com, got.inertia), (0.0, [0.0; 3], [0.0; 6]));
        assert_eq!(combine(&[]).mass, 0.0);
    }

    #[test]
    fn rotated_and_carried() {
        // A box with principal moments (1, 2, 3) turned 90° about z: x and y swap.
        let raw = RawInertial {
            lines: [0, 0],
            mass: 2.0,
            xyz: [0.1, 0.2, 0.3],
            rpy: [0.0, 0.0, std::f64::consts::FRAC_PI_2],
            inertia: [1.0, 2.0, 3.0, 0.0, 0.0, 0.0],
        };
        let p = own(&raw);
        assert!((p.i - Matrix3::from_diagonal(&Vector3::new(2.0, 1.0, 3.0))).norm() < 1e-15);
        // Carried by a 90° turn about x and a shift: the com moves with it, y and z swap.
        let x = Iso::of(&[
            Transform::Trans([1.0, 0.0, 0.0]),
            Transform::RotX(std::f64::consts::FRAC_PI_2),
        ]);
        let q = carried(&p, &x);
        assert!((q.c - Vector3::new(1.1, -0.3, 0.2)).norm() < 1e-15);
        assert!((q.i - Matrix3::from_diagonal(&Vector3::new(2.0, 3.0, 1.0))).norm() < 1e-15);
    }
}
