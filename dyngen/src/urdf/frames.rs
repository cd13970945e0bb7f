//! Joint placements as elementary transforms, and their numeric value for merging.
//!
//! The chain's origins and the transforms that merge bodies both come from the same
//! lists, so what the generated model sees and what the merged inertia assumes cannot
//! drift apart.

use nalgebra::{Matrix3, Vector3};

use super::xml::{Joint, Kind};
use crate::model::{compose, Transform};

/// Appends `<origin>`: Trans(xyz)·RotZ(yaw)·RotY(pitch)·RotX(roll) (Pinocchio's and
/// urdfdom's reading of rpy), leaving out the factors that are exactly the identity.
pub(super) fn origin(j: &Joint, out: &mut Vec<Transform>) {
    if j.xyz != [0.0; 3] {
        out.push(Transform::Trans(j.xyz));
    }
    let [roll, pitch, yaw] = j.rpy;
    push_rot(out, Transform::RotZ(yaw));
    push_rot(out, Transform::RotY(pitch));
    push_rot(out, Transform::RotX(roll));
}

/// Appends the motion of a movable joint held at `value`: a rotation about its axis
/// (revolute, continuous) or a translation along it (prismatic). Nothing for 0.
pub(super) fn motion(j: &Joint, value: f64, out: &mut Vec<Transform>) {
    if value == 0.0 {
        return;
    }
    let a = j.axis;
    if j.kind == Kind::Prismatic {
        out.push(Transform::Trans(a.map(|x| x * value)));
        return;
    }
    // An axis along x, y or z (either sign) is one elementary rotation.
    let single = match a {
        [x, 0.0, 0.0] if x.abs() == 1.0 => Some(Transform::RotX(x * value)),
        [0.0, y, 0.0] if y.abs() == 1.0 => Some(Transform::RotY(y * value)),
        [0.0, 0.0, z] if z.abs() == 1.0 => Some(Transform::RotZ(z * value)),
        _ => None,
    };
    if let Some(t) = single {
        out.push(t);
        return;
    }
    // Rot(a, v) = R·Rz(v)·Rᵀ with R = Rz(γ)·Ry(β), which takes z to a: β and γ are
    // the axis' polar and azimuthal angles.
    let beta = (a[0].hypot(a[1])).atan2(a[2]);
    let gamma = a[1].atan2(a[0]);
    for t in [
        Transform::RotZ(gamma),
        Transform::RotY(beta),
        Transform::RotZ(value),
        Transform::RotY(-beta),
        Transform::RotZ(-gamma),
    ] {
        push_rot(out, t);
    }
}

fn push_rot(out: &mut Vec<Transform>, t: Transform) {
    if let Transform::RotX(a) | Transform::RotY(a) | Transform::RotZ(a) = t {
        if a == 0.0 {
            return;
        }
    }
    out.push(t);
}

/// A rigid transform x ↦ r·x + p.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Iso {
    pub r: Matrix3<f64>,
    pub p: Vector3<f64>,
}

impl Iso {
    pub fn identity() -> Iso {
        Iso {
            r: Matrix3::identity(),
            p: Vector3::zeros(),
        }
    }

    /// The product of `ts`, left to right.
    pub fn of(ts: &[Transform]) -> Iso {
        let m = compose(ts);
        Iso {
            r: Matrix3::from_fn(|i, j| m[i][j]),
            p: Vector3::new(m[0][3], m[1][3], m[2][3]),
        }
    }

    /// self · other.
    pub fn then(&self, other: &Iso) -> Iso {
        Iso {
            r: self.r * other.r,
            p: self.r * other.p + self.p,
        }
    }
}

/// The rotation Rz(yaw)·Ry(pitch)·Rx(roll) of an `rpy` triple.
pub(super) fn rpy(rpy: [f64; 3]) -> Matrix3<f64> {
    let [roll, pitch, yaw] = rpy;
    Iso::of(&[
        Transform::RotZ(yaw),
        Transform::RotY(pitch),
        Transform::RotX(roll),
    ])
    .r
}

#[cfg(test)]
mod tests {
    use super::super::Limits;
    use super::*;

    fn joint(kind: Kind, axis: [f64; 3]) -> Joint {
        Joint {
            name: "j".into(),
            line: 1,
            kind,
            parent: "a".into(),
            child: "b".into(),
            xyz: [0.0; 3],
            rpy: [0.0; 3],
            axis,
            limits: Limits {
                lower: 0.0,
                upper: 0.0,
                velocity: 0.0,
                effort: 0.0,
            },
            mimic: false,
        }
    }

    fn rotation_about(a: [f64; 3], v: f64) -> Matrix3<f64> {
        let a = Vector3::from(a);
        let k = a.cross_matrix();
        Matrix3::identity() + k * v.sin() + k * k * (1.0 - v.cos())
    }

    #[test]
    fn origin_leaves_out_identities() {
        let mut j = joint(Kind::Fixed, [1.0, 0.0, 0.0]);
        let mut out = Vec::new();
        origin(&j, &mut out);
        assert!(out.is_empty());
        j.xyz = [0.0, 0.0, 0.5];
        j.rpy = [0.1, 0.0, -0.3];
        origin(&j, &mut out);
        assert_eq!(
            out,
            vec![
                Transform::Trans([0.0, 0.0, 0.5]),
                Transform::RotZ(-0.3),
                Transform::RotX(0.1)
            ]
        );
    }

    #[test]
    fn held_motion() {
        let mut out = Vec::new();
        motion(&joint(Kind::Revolute, [0.0, -1.0, 0.0]), 0.7, &mut out);
        assert_eq!(out, vec![Transform::RotY(-0.7)]);
        out.clear();
        motion(&joint(Kind::Prismatic, [0.0, 0.6, 0.8]), 2.0, &mut out);
        assert_eq!(out, vec![Transform::Trans([0.0, 1.2, 1.6])]);
        out.clear();
        motion(&joint(Kind::Revolute, [0.0, 0.6, 0.8]), 0.0, &mut out);
        assert!(out.is_empty());
        // A general axis: Rz(γ)·Ry(β)·Rz(v)·Ry(−β)·Rz(−γ) is the rotation about it.
        for a in [
            [0.0, 0.6, 0.8],
            [0.48, -0.6, 0.64],
            [-0.6, 0.0, -0.8],
            [0.6, 0.8, 0.0],
        ] {
            out.clear();
            motion(&joint(Kind::Continuous, a), 0.9, &mut out);
            let got = Iso::of(&out);
            assert!(
                (got.r - rotation_about(a, 0.9)).norm() < 1e-15,
                "{a:?}: {out:?}"
            );
            assert_eq!(got.p, Vector3::zeros());
        }
        // (1, 0, 1)/√2 in the xz-plane: no azimuth.
        out.clear();
        let a = [0.5f64.sqrt(), 0.0, 0.5f64.sqrt()];
        motion(&joint(Kind::Revolute, a), 0.4, &mut out);
        assert_eq!(out.len(), 3, "{out:?}");
    }

    #[test]
    fn iso_products() {
        let a = Iso::of(&[Transform::Trans([1.0, 0.0, 0.0]), Transform::RotZ(0.5)]);
        let b = Iso::of(&[Transform::Trans([0.0, 2.0, 0.0]), Transform::RotX(-0.2)]);
        let ab = Iso::of(&[
            Transform::Trans([1.0, 0.0, 0.0]),
            Transform::RotZ(0.5),
            Transform::Trans([0.0, 2.0, 0.0]),
            Transform::RotX(-0.2),
        ]);
        let got = a.then(&b);
        assert!((got.r - ab.r).norm() < 1e-15 && (got.p - ab.p).norm() < 1e-15);
        assert_eq!(Iso::identity().then(&a), a);
        let r = rpy([0.1, 0.2, 0.3]);
        let want = rotation_about([0.0, 0.0, 1.0], 0.3)
            * rotation_about([0.0, 1.0, 0.0], 0.2)
            * rotation_about([1.0, 0.0, 0.0], 0.1);
        assert!((r - want).norm() < 1e-15);
    }
}
