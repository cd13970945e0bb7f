//! The forward pass of the recursive Newton–Euler algorithm, from the base outwards:
//! per link, from its joint's transform and rates, the motion of its frame (ω, ω̇, v̇)
//! and from that the link's force and moment, as graded values.

use super::engine::Engine;
use super::graded::{Graded, GradedMatrix, GradedVector};
use super::graph::ONE;
use super::programs::Terms;
use super::transform::{dh_parameters, modified_transform, standard_transform};
use crate::model::{Convention, JointKind};
use crate::symbolic::ring::Poly;
use crate::symbolic::setup::JointPolys;
use crate::syntax::spec::Ratio;

/// What the backward pass needs of a link.
#[derive(Clone)]
pub(super) struct Link {
    pub(super) kind: JointKind,
    /// ⁱ⁻¹R_i.
    pub(super) rotation: GradedMatrix,
    /// Standard DH: r_i = (a_i, d_i sin α_i, d_i cos α_i) in frame i. Modified DH:
    /// ⁱ⁻¹p_i in frame i − 1.
    pub(super) offset: GradedVector,
    /// F_i = m_i v̇_ci.
    pub(super) force: GradedVector,
    /// N_i + c_i × F_i (moment about the link frame's origin).
    pub(super) moment: GradedVector,
    /// G² J_m q̈_i.
    pub(super) rotor: Graded,
}

/// The forward pass of the recursive Newton–Euler algorithm, from the base outwards:
/// per link its rotation ⁱ⁻¹R_i and offset, the angular velocity ω_i and acceleration
/// ω̇_i and the linear acceleration v̇_i of its frame, and from them its force F_i and
/// moment N_i + c_i × F_i (with the rotor's G² J_m q̈_i); only the velocity,
/// acceleration and gravity terms `terms` selects.
pub(super) fn forward_pass(
    engine: &mut Engine,
    joints: &[JointPolys],
    gravity: &[Poly; 3],
    convention: Convention,
    terms: Terms,
) -> Vec<Link> {
    let zero: GradedVector = [Graded::new(), Graded::new(), Graded::new()];
    let mut motion = FrameMotion {
        omega: zero.clone(),
        omega_dot: zero,
        v_dot: base_acceleration(engine, gravity, terms.gravity),
    };
    let mut links = Vec::with_capacity(joints.len());
    for (i, j) in joints.iter().enumerate() {
        let dh = dh_parameters(engine, j);
        let rates = joint_rates(engine, i, terms);
        let (rotation, offset) = match convention {
            Convention::Standard => standard_transform(engine, &dh),
            Convention::Modified | Convention::General => modified_transform(engine, &dh),
        };
        let joint = Joint {
            rotation: &rotation,
            offset: &offset,
            rates: &rates,
            revolute: j.kind == JointKind::Revolute,
        };
        motion = match convention {
            Convention::Standard => standard_motion(engine, &motion, &joint),
            Convention::Modified | Convention::General => modified_motion(engine, &motion, &joint),
        };
        let (force, moment) = link_wrench(engine, j, &motion);
        let rotor = rotor_torque(engine, j, &rates.qdd);
        links.push(Link {
            kind: j.kind,
            rotation,
            offset,
            force,
            moment,
            rotor,
        });
    }
    links
}

/// The motion of a link frame in its own coordinates: ω, ω̇ and v̇ of its origin.
struct FrameMotion {
    /// ω_i.
    omega: GradedVector,
    /// ω̇_i.
    omega_dot: GradedVector,
    /// v̇_i (with −g₀ where gravity is selected).
    v_dot: GradedVector,
}

/// v̇_0 = −g₀ where gravity is selected (gravity as an upward acceleration of the
/// base), else zero.
fn base_acceleration(engine: &mut Engine, gravity: &[Poly; 3], selected: bool) -> GradedVector {
    if selected {
        let l = engine.layout;
        let g: Vec<Graded> = gravity
            .iter()
            .map(|p| engine.lift(&(&l.zero() - p)))
            .collect();
        [g[0].clone(), g[1].clone(), g[2].clone()]
    } else {
        [Graded::new(), Graded::new(), Graded::new()]
    }
}

/// q̇_i and q̈_i of one joint, each zero unless its terms are selected.
struct JointRates {
    /// q̇_i.
    qd: Graded,
    /// q̈_i.
    qdd: Graded,
}

/// Joint `i`'s q̇ and q̈ where `terms` selects velocity and acceleration terms.
fn joint_rates(engine: &mut Engine, i: usize, terms: Terms) -> JointRates {
    let l = engine.layout;
    let qd = if terms.velocity {
        let v = engine.graph.variable(l.velocity_index(i));
        engine.scalar(v)
    } else {
        Graded::new()
    };
    let qdd = if terms.acceleration {
        let v = engine.graph.variable(l.acceleration_index(i));
        engine.scalar(v)
    } else {
        Graded::new()
    };
    JointRates { qd, qdd }
}

/// A joint as the motion of its link reads it.
struct Joint<'a> {
    /// ⁱ⁻¹R_i.
    rotation: &'a GradedMatrix,
    /// r_i (standard DH) or ⁱ⁻¹p_i (modified DH).
    offset: &'a GradedVector,
    rates: &'a JointRates,
    revolute: bool,
}

/// The unit joint axis z = (0, 0, 1).
fn unit_z(engine: &Engine) -> GradedVector {
    [Graded::new(), Graded::new(), engine.scalar(ONE)]
}

/// 2 as a graded value.
fn two(engine: &mut Engine) -> Graded {
    let two = engine.graph.constant(Some(Ratio::int(2)));
    engine.scalar(two)
}

/// Standard DH, the motion of frame i from that of frame i − 1 (joint axis z_{i−1}):
/// ω_i = Rᵀ(ω + q̇ z), ω̇_i = Rᵀ(ω̇ + q̈ z + q̇ ω × z) for a revolute joint, and
/// v̇_i = Rᵀ(v̇ [+ q̈ z]) + ω̇_i × r_i + ω_i × (ω_i × r_i) [+ 2 q̇ ω_i × Rᵀz].
fn standard_motion(engine: &mut Engine, parent: &FrameMotion, joint: &Joint) -> FrameMotion {
    let FrameMotion {
        omega,
        omega_dot,
        v_dot,
    } = parent;
    let Joint {
        rotation: r,
        offset,
        rates: JointRates { qd, qdd },
        revolute,
    } = *joint;
    let z = unit_z(engine);
    // ω_i = Rᵀ(ω + q̇ z), ω̇_i = Rᵀ(ω̇ + q̈ z + q̇ ω × z) (revolute).
    let (omega_in, omega_dot_in) = if revolute {
        let qz = engine.scale(qd, &z);
        let omega_in = engine.vector_sum(omega, &qz);
        let qddz = engine.scale(qdd, &z);
        let wxz = engine.cross(omega, &z);
        let qwxz = engine.scale(qd, &wxz);
        let t = engine.vector_sum(omega_dot, &qddz);
        (omega_in, engine.vector_sum(&t, &qwxz))
    } else {
        (omega.clone(), omega_dot.clone())
    };
    let w = engine.rotate_transpose(r, &omega_in);
    let wd = engine.rotate_transpose(r, &omega_dot_in);
    let v_dot_in = if revolute {
        v_dot.clone()
    } else {
        let qddz = engine.scale(qdd, &z);
        engine.vector_sum(v_dot, &qddz)
    };
    let rotated = engine.rotate_transpose(r, &v_dot_in);
    let mut vd = point_acceleration(engine, &rotated, &wd, &w, offset);
    if !revolute {
        // 2 q̇ ω_i × Rᵀz.
        let rz: GradedVector = [r[2][0].clone(), r[2][1].clone(), r[2][2].clone()];
        let wxz = engine.cross(&w, &rz);
        let two = two(engine);
        let tq = engine.product(&two, qd);
        let coriolis = engine.scale(&tq, &wxz);
        vd = engine.vector_sum(&vd, &coriolis);
    }
    FrameMotion {
        omega: w,
        omega_dot: wd,
        v_dot: vd,
    }
}

/// Modified DH, the motion of frame i from that of frame i − 1 (joint axis z_i):
/// ω_i = Rᵀω [+ q̇ z], ω̇_i = Rᵀω̇ [+ Rᵀω × q̇ z + q̈ z] for a revolute joint, and
/// v̇_i = Rᵀ(v̇ + ω̇ × p + ω × (ω × p)) [+ 2 ω_i × q̇ z + q̈ z] for a prismatic one.
fn modified_motion(engine: &mut Engine, parent: &FrameMotion, joint: &Joint) -> FrameMotion {
    let FrameMotion {
        omega,
        omega_dot,
        v_dot,
    } = parent;
    let Joint {
        rotation: r,
        offset,
        rates: JointRates { qd, qdd },
        revolute,
    } = *joint;
    let z = unit_z(engine);
    // v̇_i = Rᵀ(v̇ + ω̇ × p + ω × (ω × p)) [+ 2 ω_i × q̇ z + q̈ z].
    let t = point_acceleration(engine, v_dot, omega_dot, omega, offset);
    let mut vd = engine.rotate_transpose(r, &t);
    let mut w = engine.rotate_transpose(r, omega);
    let mut wd = engine.rotate_transpose(r, omega_dot);
    if revolute {
        let qz = engine.scale(qd, &z);
        let wxqz = engine.cross(&w, &qz);
        let qddz = engine.scale(qdd, &z);
        wd = engine.vector_sum(&wd, &wxqz);
        wd = engine.vector_sum(&wd, &qddz);
        w = engine.vector_sum(&w, &qz);
    } else {
        let qz = engine.scale(qd, &z);
        let wxqz = engine.cross(&w, &qz);
        let two = two(engine);
        let coriolis = engine.scale(&two, &wxqz);
        let qddz = engine.scale(qdd, &z);
        vd = engine.vector_sum(&vd, &coriolis);
        vd = engine.vector_sum(&vd, &qddz);
    }
    FrameMotion {
        omega: w,
        omega_dot: wd,
        v_dot: vd,
    }
}

/// The acceleration of a point p of a rigid body from that of its frame's origin:
/// v̇ + ω̇ × p + ω × (ω × p).
fn point_acceleration(
    engine: &mut Engine,
    v_dot: &GradedVector,
    omega_dot: &GradedVector,
    omega: &GradedVector,
    p: &GradedVector,
) -> GradedVector {
    let tangential = engine.cross(omega_dot, p);
    let wp = engine.cross(omega, p);
    let centripetal = engine.cross(omega, &wp);
    let sum = engine.vector_sum(v_dot, &tangential);
    engine.vector_sum(&sum, &centripetal)
}

/// The link's force F = m v̇_c, v̇_c = v̇ + ω̇ × c + ω × (ω × c), and its moment about
/// the frame's origin, N + c × F with Euler's N = I_c ω̇ + ω × I_c ω.
fn link_wrench(
    engine: &mut Engine,
    j: &JointPolys,
    motion: &FrameMotion,
) -> (GradedVector, GradedVector) {
    let FrameMotion {
        omega: w,
        omega_dot: wd,
        v_dot: vd,
    } = motion;
    let com: GradedVector = [
        engine.lift(&j.com[0]),
        engine.lift(&j.com[1]),
        engine.lift(&j.com[2]),
    ];
    let inertia: [Graded; 6] = std::array::from_fn(|k| engine.lift(&j.inertia[k]));
    let mass = engine.lift(&j.mass);
    let vc = point_acceleration(engine, vd, wd, w, &com);
    let force = engine.scale(&mass, &vc);
    let iwd = engine.inertia_times(&inertia, wd);
    let iw = engine.inertia_times(&inertia, w);
    let wiw = engine.cross(w, &iw);
    let cf = engine.cross(&com, &force);
    let moment = engine.vector_sum(&iwd, &wiw);
    let moment = engine.vector_sum(&moment, &cf);
    (force, moment)
}

/// The rotor's torque G² J_m q̈_i, where modelled.
fn rotor_torque(engine: &mut Engine, j: &JointPolys, qdd: &Graded) -> Graded {
    match &j.rotor {
        Some(p) => {
            let rotor_inertia = engine.lift(p);
            engine.product(&rotor_inertia, qdd)
        }
        None => Graded::new(),
    }
}
