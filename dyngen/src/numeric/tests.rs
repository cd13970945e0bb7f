//! Unit tests of the numeric reference: the 2R arm's closed forms, energies and power
//! balance, Christoffel C and Ṁ − 2C, the general joint model against DH and against
//! differentiated poses, and the typed errors.

use super::test_models::*;
use super::*;

fn states(n: usize, count: usize, seed: u64) -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let mut rng = SplitMix64(seed);
    (0..count)
        .map(|_| {
            (
                rng.vec(n, -3.0, 3.0),
                rng.vec(n, -2.0, 2.0),
                rng.vec(n, -5.0, 5.0),
            )
        })
        .collect()
}

/// The tool pose of the planar 2R arm, mounted turned and raised, with a tool
/// offset, in standard and in modified DH, against the closed form
/// base · (l₁c₁ + (l₂ + t)c₁₂, l₁s₁ + (l₂ + t)s₁₂, 0), orientation Rz(q₁ + q₂).
#[test]
fn tool_pose_of_the_planar_2r_arm() {
    use crate::model::{compose, Transform};
    let base = compose(&[Transform::Trans([0.0, 0.0, 1.0]), Transform::RotZ(0.5)]);
    let tool = compose(&[Transform::Trans([0.1, 0.0, 0.0])]);
    let standard = Model {
        base,
        tool,
        ..planar_2r()
    };
    // Modified DH: row i carries the preceding axis' a (a₀ = 0, a₁ = l₁); the last
    // length l₂ goes into the tool.
    let mut modified = planar_2r();
    modified.convention = Convention::Modified;
    modified.links[0].a = 0.0;
    modified.links[1].a = L1;
    modified.base = base;
    modified.tool = compose(&[Transform::Trans([L2 + 0.1, 0.0, 0.0])]);
    for (q, _, _) in states(2, 10, 3) {
        let (x, y) = (
            L1 * q[0].cos() + (L2 + 0.1) * (q[0] + q[1]).cos(),
            L1 * q[0].sin() + (L2 + 0.1) * (q[0] + q[1]).sin(),
        );
        let (c, s) = (0.5f64.cos(), 0.5f64.sin());
        let want = [c * x - s * y, s * x + c * y, 1.0];
        let phi = 0.5 + q[0] + q[1];
        for model in [&standard, &modified] {
            let t = tool_pose(model, &q).unwrap();
            for k in 0..3 {
                assert!(close(t[(k, 3)], want[k], 1e-14), "{t}");
            }
            assert!(close(t[(0, 0)], phi.cos(), 1e-14) && close(t[(1, 0)], phi.sin(), 1e-14));
            assert!(close(t[(2, 2)], 1.0, 1e-15) && t[(3, 3)] == 1.0);
        }
    }
    assert!(tool_pose(&standard, &[0.0]).is_err());
}

#[test]
fn planar_2r_forward_kinematics() {
    let model = planar_2r();
    for (q, _, _) in states(2, 10, 1) {
        let t = forward_kinematics(&model, &q).unwrap();
        let x = L1 * q[0].cos() + L2 * (q[0] + q[1]).cos();
        let y = L1 * q[0].sin() + L2 * (q[0] + q[1]).sin();
        assert!(close(t[1][(0, 3)], x, 1e-14) && close(t[1][(1, 3)], y, 1e-14));
        assert!(close(t[1][(0, 0)], (q[0] + q[1]).cos(), 1e-14));
    }
}

/// Planar 2R arm against the textbook closed forms (Siciliano et al. eq. 7.82).
#[test]
fn planar_2r_closed_forms() {
    let model = planar_2r();
    let a1 = IZZ1 + M1 * D1 * D1 + IZZ2 + M2 * D2 * D2 + M2 * L1 * L1;
    let a2 = M2 * L1 * D2;
    let a3 = IZZ2 + M2 * D2 * D2;
    let a4 = G0 * (M1 * D1 + M2 * L1);
    let a5 = G0 * M2 * D2;
    let mut st = states(2, 20, 2);
    st.push((vec![0.0, 0.0], vec![0.0, 0.0], vec![0.0, 0.0]));
    st.push((vec![0.4, -1.2], vec![1.5, -0.7], vec![0.3, 2.0]));
    for (q, qd, qdd) in st {
        let (s2, c2) = q[1].sin_cos();
        let m = [[a1 + 2.0 * a2 * c2, a3 + a2 * c2], [a3 + a2 * c2, a3]];
        let c = [
            -a2 * s2 * (qd[1] * qd[1] + 2.0 * qd[0] * qd[1]),
            a2 * s2 * qd[0] * qd[0],
        ];
        let g = [
            a4 * q[0].cos() + a5 * (q[0] + q[1]).cos(),
            a5 * (q[0] + q[1]).cos(),
        ];
        let tol = 1e-12;
        let mm = mass_matrix(&model, &q).unwrap();
        let mr = mass_matrix_rnea_columns(&model, &q).unwrap();
        let gg = gravity(&model, &q).unwrap();
        let cc = coriolis_vector(&model, &q, &qd).unwrap();
        let tau = inverse_dynamics(&model, &q, &qd, &qdd).unwrap();
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    close(mm[(i, j)], m[i][j], tol),
                    "M{i}{j}: {} vs {}",
                    mm[(i, j)],
                    m[i][j]
                );
                assert!(close(mr[(i, j)], m[i][j], tol), "M{i}{j} (rnea)");
            }
            assert!(close(gg[i], g[i], tol), "g{i}: {} vs {}", gg[i], g[i]);
            assert!(close(cc[i], c[i], tol), "c{i}: {} vs {}", cc[i], c[i]);
            let t = m[i][0] * qdd[0] + m[i][1] * qdd[1] + c[i] + g[i];
            assert!(close(tau[i], t, tol), "tau{i}: {} vs {}", tau[i], t);
        }
        let t = kinetic_energy(&model, &q, &qd).unwrap();
        let t_ref = 0.5
            * (m[0][0] * qd[0] * qd[0] + 2.0 * m[0][1] * qd[0] * qd[1] + m[1][1] * qd[1] * qd[1]);
        assert!(close(t, t_ref, tol));
        let u = potential_energy(&model, &q).unwrap();
        let u_ref = G0 * ((M1 * D1 + M2 * L1) * q[0].sin() + M2 * D2 * (q[0] + q[1]).sin());
        assert!(close(u, u_ref, tol), "U: {u} vs {u_ref}");
    }
}

/// The models the physics checks below run on: the 6-joint standard arm, the
/// hand-built general arm, and a random modified-DH arm (turned base, friction).
fn physics_models() -> Vec<Model> {
    vec![
        arm_6dof(),
        general_arm(),
        random_dh_arm(0xF00D, 5, Convention::Modified),
    ]
}

/// Kinetic energy from link velocities equals ½·q̇ᵀ·M(q)·q̇.
#[test]
fn kinetic_energy_matches_mass_matrix() {
    for model in physics_models() {
        let n = model.dof();
        for (q, qd, _) in states(n, 30, 3) {
            let m = mass_matrix(&model, &q).unwrap();
            let v = nalgebra::DVector::from_column_slice(&qd);
            let t_ref = 0.5 * v.dot(&(&m * &v));
            let t = kinetic_energy(&model, &q, &qd).unwrap();
            assert!(close(t, t_ref, 1e-12), "{t} vs {t_ref}");
        }
    }
}

/// Power balance along a smooth trajectory: d/dt (T + U) = q̇ᵀ·(τ − friction), with τ
/// from RNEA (with gravity and rotor inertia) and the time derivative by a central
/// difference.
#[test]
fn power_balance_along_trajectory() {
    for model in physics_models() {
        let n = model.dof();
        let mut rng = SplitMix64(4);
        let amp = rng.vec(n, 0.3, 1.5);
        let freq = rng.vec(n, 0.5, 2.0);
        let phase = rng.vec(n, 0.0, 6.0);
        let traj = |t: f64| {
            let q: Vec<f64> = (0..n)
                .map(|i| amp[i] * (freq[i] * t + phase[i]).sin())
                .collect();
            let qd: Vec<f64> = (0..n)
                .map(|i| amp[i] * freq[i] * (freq[i] * t + phase[i]).cos())
                .collect();
            let qdd: Vec<f64> = (0..n)
                .map(|i| -amp[i] * freq[i] * freq[i] * (freq[i] * t + phase[i]).sin())
                .collect();
            (q, qd, qdd)
        };
        let energy = |t: f64| {
            let (q, qd, _) = traj(t);
            kinetic_energy(&model, &q, &qd).unwrap() + potential_energy(&model, &q).unwrap()
        };
        let h = 1e-4;
        for k in 0..20 {
            let t = 0.37 * k as f64;
            let (q, qd, qdd) = traj(t);
            let tau = inverse_dynamics(&model, &q, &qd, &qdd).unwrap();
            let fr = friction(&model, &qd).unwrap();
            let power: f64 = (0..n).map(|i| qd[i] * (tau[i] - fr[i])).sum();
            let de = (energy(t + h) - energy(t - h)) / (2.0 * h);
            assert!(
                (de - power).abs() < 1e-6 * power.abs().max(1.0),
                "{de} vs {power}"
            );
        }
    }
}

/// g(q) = ∂U/∂q, by central differences.
#[test]
fn gravity_is_potential_gradient() {
    let h = 1e-5;
    for model in physics_models() {
        let n = model.dof();
        for (q, _, _) in states(n, 10, 5) {
            let g = gravity(&model, &q).unwrap();
            for i in 0..n {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[i] += h;
                qm[i] -= h;
                let du = (potential_energy(&model, &qp).unwrap()
                    - potential_energy(&model, &qm).unwrap())
                    / (2.0 * h);
                assert!(
                    (du - g[i]).abs() < 1e-7 * g[i].abs().max(1.0),
                    "{du} vs {}",
                    g[i]
                );
            }
        }
    }
}

/// ∂M/∂q_k by central differences of the CRBA.
fn mass_matrix_derivatives(model: &Model, q: &[f64], h: f64) -> Vec<DMatrix<f64>> {
    (0..q.len())
        .map(|k| {
            let mut qp = q.to_vec();
            let mut qm = q.to_vec();
            qp[k] += h;
            qm[k] -= h;
            (mass_matrix(model, &qp).unwrap() - mass_matrix(model, &qm).unwrap()) / (2.0 * h)
        })
        .collect()
}

/// C(q, q̇)·q̇ from RNEA equals the Christoffel form
/// c_i = Σ_jk (∂M_ij/∂q_k − ½·∂M_jk/∂q_i)·q̇_j·q̇_k with ∂M by central differences of
/// the CRBA.
#[test]
fn coriolis_matches_christoffel_symbols() {
    for model in physics_models() {
        let n = model.dof();
        for (q, qd, _) in states(n, 8, 6) {
            let dm = mass_matrix_derivatives(&model, &q, 1e-5);
            let c = coriolis_vector(&model, &q, &qd).unwrap();
            for i in 0..n {
                let mut ci = 0.0;
                for j in 0..n {
                    for k in 0..n {
                        ci += (dm[k][(i, j)] - 0.5 * dm[i][(j, k)]) * qd[j] * qd[k];
                    }
                }
                assert!(
                    (ci - c[i]).abs() < 1e-7 * c[i].abs().max(1.0),
                    "{ci} vs {}",
                    c[i]
                );
            }
        }
    }
}

/// q̇ᵀ(Ṁ − 2C)q̇ = 0, i.e. q̇ᵀṀq̇ = 2·q̇ᵀ(C q̇), with Ṁ = (M(q + h·q̇) − M(q − h·q̇))/2h.
#[test]
fn mdot_minus_2c_is_skew_along_the_velocity() {
    let h = 1e-6;
    for model in physics_models() {
        let n = model.dof();
        for (q, qd, _) in states(n, 10, 12) {
            let at = |s: f64| -> Vec<f64> { (0..n).map(|i| q[i] + s * qd[i]).collect() };
            let mdot = (mass_matrix(&model, &at(h)).unwrap()
                - mass_matrix(&model, &at(-h)).unwrap())
                / (2.0 * h);
            let v = nalgebra::DVector::from_column_slice(&qd);
            let lhs = v.dot(&(&mdot * &v));
            let c = coriolis_vector(&model, &q, &qd).unwrap();
            let rhs = 2.0 * v.dot(&nalgebra::DVector::from_column_slice(&c));
            assert!(
                (lhs - rhs).abs() < 1e-7 * rhs.abs().max(1.0),
                "{lhs} vs {rhs}"
            );
        }
    }
}

/// τ = M·q̈ + C·q̇ + g + friction, each piece computed separately.
#[test]
fn inverse_dynamics_decomposes() {
    for model in physics_models() {
        let n = model.dof();
        for (q, qd, qdd) in states(n, 20, 7) {
            let tau = inverse_dynamics(&model, &q, &qd, &qdd).unwrap();
            let m = mass_matrix(&model, &q).unwrap();
            let c = coriolis_vector(&model, &q, &qd).unwrap();
            let g = gravity(&model, &q).unwrap();
            let fr = friction(&model, &qd).unwrap();
            let mqdd = &m * nalgebra::DVector::from_column_slice(&qdd);
            let zero = vec![0.0; n];
            let full = rnea(&model, &q, &qd, &zero, base_gravity(&model)).unwrap();
            for i in 0..n {
                let sum = mqdd[i] + c[i] + g[i] + fr[i];
                assert!(close(tau[i], sum, 1e-12), "{} vs {sum}", tau[i]);
                assert!(close(full[i] - g[i], c[i], 1e-12));
            }
        }
    }
}

/// Worst |a − b| over max |b| (0 when both are zero): the relative error without a
/// floor.
fn rel(a: &[f64], b: &[f64]) -> f64 {
    crate::test_kit::relative_error(a, b, 0.0)
}

/// Random DH arms (3–7 joints, mixed revolute and prismatic, turned bases, tools,
/// friction, rotor inertias), each read as standard and as modified DH, give the
/// same τ, RNEA, M (both algorithms), g, C·q̇, friction, energies and tool pose as
/// their `general_form` (whose link frames, origins and, for standard DH, centres of
/// mass and inertias differ).
#[test]
fn general_form_gives_the_dh_dynamics() {
    let tol = 1e-12;
    let mut worst = 0.0f64;
    for (k, n) in [3, 4, 5, 6, 7, 4, 6].into_iter().enumerate() {
        for convention in [Convention::Standard, Convention::Modified] {
            let dh = random_dh_arm(0xA11 + k as u64, n, convention);
            let gen = dh.general_form();
            assert_eq!(gen.convention, Convention::General);
            for (q, qd, qdd) in states(n, 5, 40 + k as u64) {
                let mut check = |what: &str, a: &[f64], b: &[f64]| {
                    let e = rel(a, b);
                    worst = worst.max(e);
                    assert!(
                        e <= tol,
                        "{convention:?} n = {n}, {what}: {e:e}\n{a:?}\n{b:?}"
                    );
                };
                let flat = |m: DMatrix<f64>| m.as_slice().to_vec();
                let g0 = base_gravity(&dh);
                check(
                    "tau",
                    &inverse_dynamics(&gen, &q, &qd, &qdd).unwrap(),
                    &inverse_dynamics(&dh, &q, &qd, &qdd).unwrap(),
                );
                check(
                    "rnea",
                    &rnea(&gen, &q, &qd, &qdd, g0).unwrap(),
                    &rnea(&dh, &q, &qd, &qdd, g0).unwrap(),
                );
                check(
                    "M",
                    &flat(mass_matrix(&gen, &q).unwrap()),
                    &flat(mass_matrix(&dh, &q).unwrap()),
                );
                check(
                    "M (rnea columns)",
                    &flat(mass_matrix_rnea_columns(&gen, &q).unwrap()),
                    &flat(mass_matrix_crba(&dh, &q).unwrap()),
                );
                check("g", &gravity(&gen, &q).unwrap(), &gravity(&dh, &q).unwrap());
                check(
                    "C qd",
                    &coriolis_vector(&gen, &q, &qd).unwrap(),
                    &coriolis_vector(&dh, &q, &qd).unwrap(),
                );
                check(
                    "friction",
                    &friction(&gen, &qd).unwrap(),
                    &friction(&dh, &qd).unwrap(),
                );
                check(
                    "T",
                    &[kinetic_energy(&gen, &q, &qd).unwrap()],
                    &[kinetic_energy(&dh, &q, &qd).unwrap()],
                );
                check(
                    "tool pose",
                    tool_pose(&gen, &q).unwrap().as_slice(),
                    tool_pose(&dh, &q).unwrap().as_slice(),
                );
                // U may cross zero: compared on the scale of the weight times 1 m.
                let u = |m: &Model| potential_energy(m, &q).unwrap();
                let weight: f64 = dh.links.iter().map(|l| l.mass * 9.8).sum();
                let e = (u(&gen) - u(&dh)).abs() / weight;
                worst = worst.max(e);
                assert!(e <= tol, "{convention:?} n = {n}, U: {e:e}");
            }
        }
    }
    eprintln!("general form against DH: worst relative difference {worst:.1e}");
}

/// Centre of mass (in frame {0}) and rotation of every link, from the direct frames.
fn bodies(m: &Model, q: &[f64]) -> Vec<(Vector3<f64>, Matrix3<f64>)> {
    crate::model::tests::general_frames(m, q)
        .iter()
        .zip(&m.links)
        .map(|(t, l)| {
            let r: Matrix3<f64> = t.fixed_view::<3, 3>(0, 0).into_owned();
            let p: Vector3<f64> = t.fixed_view::<3, 1>(0, 3).into_owned();
            (p + r * Vector3::from(l.com), r)
        })
        .collect()
}

/// The angular velocity ω from Ṙ·Rᵀ = [ω]× (its skew part, against rounding).
fn vee(rdot: &Matrix3<f64>, r: &Matrix3<f64>) -> Vector3<f64> {
    let w = rdot * r.transpose();
    0.5 * Vector3::new(
        w[(2, 1)] - w[(1, 2)],
        w[(0, 2)] - w[(2, 0)],
        w[(1, 0)] - w[(0, 1)],
    )
}

/// Forward kinematics and the tool pose of the general arm against the direct
/// product of its origins and axis–angle motions.
#[test]
fn general_arm_kinematics() {
    let model = general_arm();
    for (q, _, _) in states(6, 10, 20) {
        let direct = crate::model::tests::general_frames(&model, &q);
        let fk = forward_kinematics(&model, &q).unwrap();
        for (a, b) in fk.iter().zip(&direct) {
            assert!((a - b).amax() < 1e-14, "{a}{b}");
        }
        let tool = hom(&model.base) * direct[5] * hom(&model.tool);
        assert!((tool_pose(&model, &q).unwrap() - tool).amax() < 1e-14);
    }
    assert!(forward_kinematics(&model, &[0.0; 5]).is_err());
}

/// M(q) of the general arm against M = Σ m·Jvᵀ·Jv + Jωᵀ·(R Ī Rᵀ)·Jω + diag(G²J_m),
/// with the Jacobians ∂p_ci/∂q_k and ω from ∂R_i/∂q_k by central differences of the
/// direct frames; both the CRBA and the RNEA columns; M symmetric positive definite.
#[test]
fn general_arm_mass_matrix_from_differentiated_poses() {
    let model = general_arm();
    let n = 6;
    let h = 1e-6;
    for (q, _, _) in states(n, 10, 21) {
        let at = bodies(&model, &q);
        let plus_minus: Vec<_> = (0..n)
            .map(|k| {
                let mut qp = q.clone();
                let mut qm = q.clone();
                qp[k] += h;
                qm[k] -= h;
                (bodies(&model, &qp), bodies(&model, &qm))
            })
            .collect();
        let mut m_ref = DMatrix::<f64>::zeros(n, n);
        for (i, link) in model.links.iter().enumerate() {
            let r = at[i].1;
            let i_world = r * link.inertia_matrix() * r.transpose();
            let jac: Vec<(Vector3<f64>, Vector3<f64>)> = plus_minus
                .iter()
                .map(|(p, m)| {
                    let jv = (p[i].0 - m[i].0) / (2.0 * h);
                    let jw = vee(&((p[i].1 - m[i].1) / (2.0 * h)), &r);
                    (jv, jw)
                })
                .collect();
            for a in 0..n {
                for b in 0..n {
                    m_ref[(a, b)] +=
                        link.mass * jac[a].0.dot(&jac[b].0) + jac[a].1.dot(&(i_world * jac[b].1));
                }
            }
            m_ref[(i, i)] += link.rotor_inertia;
        }
        let m = mass_matrix(&model, &q).unwrap();
        let mut mr = mass_matrix_rnea_columns(&model, &q).unwrap();
        for (i, l) in model.links.iter().enumerate() {
            mr[(i, i)] += l.rotor_inertia;
        }
        let scale = m_ref.amax();
        assert!((&m - &m_ref).amax() < 1e-8 * scale, "\n{m}{m_ref}");
        assert!((&mr - &m).amax() < 1e-12 * scale, "\n{mr}{m}");
        assert_eq!(m, m.transpose());
        assert!(m.clone().cholesky().is_some());
        assert!(m.symmetric_eigenvalues().min() > 0.0);
    }
}

/// The kinetic energy of the general arm against Σ ½·m·|v_c|² + ½·ωᵀ(R Ī Rᵀ)ω + ½·G²J_m·q̇²
/// with the body velocities from poses differentiated along the motion,
/// (pose(q + h·q̇) − pose(q − h·q̇))/2h.
#[test]
fn general_arm_kinetic_energy_from_differentiated_poses() {
    let model = general_arm();
    let h = 1e-6;
    for (q, qd, _) in states(6, 10, 22) {
        let shifted = |s: f64| -> Vec<f64> { (0..6).map(|i| q[i] + s * qd[i]).collect() };
        let (at, p, m) = (
            bodies(&model, &q),
            bodies(&model, &shifted(h)),
            bodies(&model, &shifted(-h)),
        );
        let t_ref: f64 = model
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let r = at[i].1;
                let v = (p[i].0 - m[i].0) / (2.0 * h);
                let w = vee(&((p[i].1 - m[i].1) / (2.0 * h)), &r);
                let iw = r * l.inertia_matrix() * r.transpose();
                0.5 * l.mass * v.dot(&v)
                    + 0.5 * w.dot(&(iw * w))
                    + 0.5 * l.rotor_inertia * qd[i] * qd[i]
            })
            .sum();
        let t = kinetic_energy(&model, &q, &qd).unwrap();
        assert!(close(t, t_ref, 1e-8), "{t} vs {t_ref}");
    }
}

/// U of the general arm against −Σ m·g₀ᵀ·p_c from the direct frames, and g(q) against
/// the central differences of that U.
#[test]
fn general_arm_gravity_from_direct_potential() {
    let model = general_arm();
    let g0 = Matrix3::from_fn(|i, j| model.base[i][j]).transpose() * Vector3::from(model.gravity);
    let u_ref = |q: &[f64]| -> f64 {
        bodies(&model, q)
            .iter()
            .zip(&model.links)
            .map(|((c, _), l)| -l.mass * g0.dot(c))
            .sum()
    };
    let h = 1e-5;
    for (q, _, _) in states(6, 10, 23) {
        let u = potential_energy(&model, &q).unwrap();
        assert!(close(u, u_ref(&q), 1e-13), "{u} vs {}", u_ref(&q));
        let g = gravity(&model, &q).unwrap();
        for i in 0..6 {
            let mut qp = q.clone();
            let mut qm = q.clone();
            qp[i] += h;
            qm[i] -= h;
            let du = (u_ref(&qp) - u_ref(&qm)) / (2.0 * h);
            assert!(
                (du - g[i]).abs() < 1e-7 * g[i].abs().max(1.0),
                "{du} vs {}",
                g[i]
            );
        }
    }
}

/// A general model ignores the DH fields: zeroing them changes nothing; and the
/// limits are not enforced.
#[test]
fn general_model_ignores_dh_fields_and_limits() {
    let model = general_arm();
    let mut clean = model.clone();
    for l in &mut clean.links {
        (l.theta, l.d, l.a, l.alpha) = (0.0, 0.0, 0.0, 0.0);
        l.limits = crate::model::JointLimits::UNLIMITED;
    }
    assert_eq!(model.general_form(), model);
    // Outside the limits on purpose.
    for (q, qd, qdd) in states(6, 5, 24) {
        assert_eq!(
            inverse_dynamics(&model, &q, &qd, &qdd).unwrap(),
            inverse_dynamics(&clean, &q, &qd, &qdd).unwrap()
        );
        assert_eq!(
            mass_matrix(&model, &q).unwrap(),
            mass_matrix(&clean, &q).unwrap()
        );
        assert_eq!(
            tool_pose(&model, &q).unwrap(),
            tool_pose(&clean, &q).unwrap()
        );
    }
}
#[test]
fn wrong_lengths_are_errors() {
    let model = arm_6dof();
    let ok = [0.1; 6];
    let short = [0.1; 5];
    let long = [0.1; 7];
    let err = |argument, found| NumericError::LengthMismatch {
        argument,
        expected: 6,
        found,
    };
    assert_eq!(inverse_dynamics(&model, &short, &ok, &ok), Err(err("q", 5)));
    assert_eq!(inverse_dynamics(&model, &ok, &long, &ok), Err(err("qd", 7)));
    assert_eq!(
        inverse_dynamics(&model, &ok, &ok, &short),
        Err(err("qdd", 5))
    );
    assert_eq!(gravity(&model, &long), Err(err("q", 7)));
    assert_eq!(coriolis_vector(&model, &ok, &short), Err(err("qd", 5)));
    assert_eq!(mass_matrix(&model, &short), Err(err("q", 5)));
    assert_eq!(mass_matrix_rnea_columns(&model, &long), Err(err("q", 7)));
    assert_eq!(kinetic_energy(&model, &ok, &long), Err(err("qd", 7)));
    assert_eq!(potential_energy(&model, &short), Err(err("q", 5)));
    assert_eq!(forward_kinematics(&model, &[]).unwrap_err(), err("q", 0));
    let msg = err("q", 5).to_string();
    assert!(
        msg.contains("`q`") && msg.contains('5') && msg.contains('6'),
        "{msg}"
    );
    let _: &dyn std::error::Error = &err("q", 5);
}

#[test]
fn empty_model() {
    let model = Model {
        links: vec![],
        gravity: [0.0, 0.0, -9.81],
        ..Default::default()
    };
    assert!(inverse_dynamics(&model, &[], &[], &[]).unwrap().is_empty());
    assert_eq!(mass_matrix(&model, &[]).unwrap().shape(), (0, 0));
    assert_eq!(kinetic_energy(&model, &[], &[]).unwrap(), 0.0);
}
