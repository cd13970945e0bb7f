//! Real arms whose files write right angles as `1.5708` and `3.14159` (every constant
//! angle generic), against Pinocchio (`tests/data/pinocchio_urdf.py`): the generated
//! functions must be as accurate as `dyngen::numeric` on the same model, quantity by
//! quantity (within 10×, and 1e-12 of the quantity's largest entry; the forward
//! dynamics' derivatives 1e-9), with the inertial data as parameters, where long
//! rational coefficients make the regrouping's conditioning matter.

use dyngen::{numeric, Derivatives};
use dyngen_macros::dynamics;
use dyngen_tests::{json_matrix, pinocchio_fixture, relative_error, PinocchioState};
use nalgebra::{DMatrix, SMatrix};

dynamics! {
    /// The SO-100 (TheRobotStudio), inertial data as parameters (the file's defaults).
    robot So100Urdf { urdf: "data/urdf/so100.urdf", derivatives: true }
}

/// The worst relative difference of each quantity over the states, generated and numeric.
#[derive(Default)]
struct Worst {
    generated: Vec<(&'static str, f64)>,
    numeric: Vec<(&'static str, f64)>,
}

impl Worst {
    fn note(list: &mut Vec<(&'static str, f64)>, what: &'static str, e: f64) {
        let e = if e.is_nan() { f64::INFINITY } else { e };
        match list.iter_mut().find(|(w, _)| *w == what) {
            Some((_, x)) => *x = x.max(e),
            None => list.push((what, e)),
        }
    }
}

fn against_pinocchio<R: Derivatives<N, K>, const N: usize, const K: usize>(
    arm: &str,
    params: &R::Params,
) -> Worst {
    let data = pinocchio_fixture(arm);
    let a = R::coefficients(params);
    let model = R::model(params);
    let mut w = Worst::default();
    let rel = |x: &[f64], y: &[f64]| relative_error(x, y, 0.0);
    let dm = |m: DMatrix<f64>| SMatrix::<f64, N, N>::from_column_slice(m.as_slice());
    for s in data["states"].as_array().expect("states") {
        let PinocchioState {
            q,
            qd,
            qdd,
            tau,
            m,
            g,
            c,
        } = PinocchioState::<N>::read(s);
        let gen = &mut w.generated;
        let tau_gen = R::inverse_dynamics(&q, &qd, &qdd, &a);
        Worst::note(gen, "tau", rel(tau_gen.as_slice(), tau.as_slice()));
        Worst::note(
            gen,
            "M",
            rel(R::mass_matrix(&q, &a).as_slice(), m.as_slice()),
        );
        Worst::note(gen, "g", rel(R::gravity(&q, &a).as_slice(), g.as_slice()));
        let cv = R::coriolis_vector(&q, &qd, &a);
        Worst::note(gen, "C qd", rel(cv.as_slice(), c.as_slice()));
        let cm = R::coriolis_matrix(&q, &qd, &a) * qd;
        Worst::note(gen, "C(q, qd) qd", rel(cm.as_slice(), c.as_slice()));
        let (dq, dqd) = R::inverse_dynamics_derivatives(&q, &qd, &qdd, &a);
        let dtau_dq = json_matrix::<N>(&s["dtau_dq"]);
        Worst::note(gen, "dtau/dq", rel(dq.as_slice(), dtau_dq.as_slice()));
        let dtau_dqd = json_matrix::<N>(&s["dtau_dqd"]);
        Worst::note(gen, "dtau/dqd", rel(dqd.as_slice(), dtau_dqd.as_slice()));
        let dg = json_matrix::<N>(&s["dg_dq"]);
        let dg_gen = R::gravity_derivative(&q, &a);
        Worst::note(gen, "dg/dq", rel(dg_gen.as_slice(), dg.as_slice()));
        let fd = R::forward_dynamics_derivatives(&q, &qd, &tau, &a).expect("M > 0");
        Worst::note(gen, "qdd", rel(fd.qdd.as_slice(), qdd.as_slice()));
        let dqdd_dq = json_matrix::<N>(&s["dqdd_dq"]);
        Worst::note(
            gen,
            "dqdd/dq",
            rel(fd.dqdd_dq.as_slice(), dqdd_dq.as_slice()),
        );
        let minv = json_matrix::<N>(&s["Minv"]);
        Worst::note(gen, "Minv", rel(fd.dqdd_dtau.as_slice(), minv.as_slice()));

        let num = &mut w.numeric;
        let (qs, qds) = (q.as_slice(), qd.as_slice());
        let nt = numeric::inverse_dynamics(&model, qs, qds, qdd.as_slice()).expect("tau");
        Worst::note(num, "tau", rel(&nt, tau.as_slice()));
        let nm = dm(numeric::mass_matrix(&model, qs).expect("M"));
        Worst::note(num, "M", rel(nm.as_slice(), m.as_slice()));
        let ng = numeric::gravity(&model, qs).expect("g");
        Worst::note(num, "g", rel(&ng, g.as_slice()));
        let nc = numeric::coriolis_vector(&model, qs, qds).expect("c");
        Worst::note(num, "C qd", rel(&nc, c.as_slice()));
        Worst::note(num, "C(q, qd) qd", rel(&nc, c.as_slice()));
    }
    eprintln!("{arm} (K = {K}): generated {:?}", w.generated);
    eprintln!("{arm}: numeric {:?}", w.numeric);
    w
}

/// Every quantity within 1e-12 of Pinocchio's (the forward derivatives 1e-9), and τ, M,
/// g, C q̇ within 10× of `dyngen::numeric`'s own difference from Pinocchio.
fn assert_accurate(w: &Worst) {
    for (what, e) in &w.generated {
        let limit = if what.starts_with("dqdd") || *what == "Minv" {
            1e-9
        } else {
            1e-12
        };
        assert!(*e <= limit, "{what}: {e:e} > {limit:e}");
        if let Some((_, n)) = w.numeric.iter().find(|(x, _)| x == what) {
            // Both round at about 1e-16 of the largest entry: 10× that is the floor.
            assert!(
                *e <= 10.0 * n.max(1e-16),
                "{what}: {e:e} against numeric {n:e}"
            );
        }
    }
}

#[test]
fn so100_with_parameters_is_as_accurate_as_numeric() {
    let w =
        against_pinocchio::<So100Urdf, 6, { So100Urdf::K }>("so100", &So100UrdfParams::default());
    assert_accurate(&w);
}
