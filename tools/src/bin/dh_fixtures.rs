//! The DH arms that have sample parameters only (Planar2R, Anthropomorphic3R,
//! Cylindrical, Scara, CurvedWrist) as `rtb-dh-oracle/1` files
//! (`tests/data/<arm>_dyngen_dh.json`, schema in `tests/data/README.md`), the input of
//! `tests/data/pinocchio_dh.py`, which builds each arm in Pinocchio from that file's DH
//! table and inertial data alone and writes its derivatives at the file's states.
//!
//! Run: `cargo run -p dyngen-tools --bin dh_fixtures` (writes into `tests/data/`; a
//! directory as the first argument writes there instead).
//!
//! Each DH table is typed here from the robot's `dynamics!` block (lengths from its
//! `sample_params()`), in the toolbox's way: a revolute joint's constant angle is its
//! `offset` (θ = q + offset, `theta` 0), a prismatic joint's constant length is its
//! `offset` (d = q + offset, `d` 0). Per link the physical m, r (centre of mass in frame
//! {i}) and I (tensor about the centre of mass, in frame {i}) are read from the
//! `Params` fields. The example asserts that the table and the links agree with the
//! generated `model()` (angles to 1e-15, the rest exactly), so a typing slip here
//! cannot pass for a difference in the generated code.
//!
//! States: 50 per arm from SplitMix64 with a fixed seed per arm
//! (`dyngen_tests::random_state`); revolute q uniform in [−π, π), prismatic q in the
//! stroke the tests use (`tests/tests/derivatives.rs`), q̇ and q̈ in [−2, 2). tau, M, g and Cqd are dyngen's generated `inverse_dynamics`,
//! `mass_matrix`, `gravity` and `coriolis_vector` (not outside values: the Python script
//! checks that Pinocchio reproduces them). No motor inertia or friction (these arms have
//! none): Jm = 0, G = 1, B = 0, Tc = [0, 0]. Numbers are written in Rust's shortest
//! round-trip form, so they read back exactly; the output is the same on every run.

use dyngen::nalgebra::SMatrix;
use dyngen::{Dynamics, JointKind};
use dyngen_tests::{random_state, SplitMix64};
use robots::{anthropomorphic, curved_wrist, cylindrical, planar2r, scara};
use std::f64::consts::{FRAC_PI_2, PI};
use std::fmt::Write as _;

const STATES: usize = 50;

/// One DH row in the toolbox's form (see the module comment).
struct Row {
    prismatic: bool,
    theta: f64,
    d: f64,
    a: f64,
    alpha: f64,
    offset: f64,
}

fn r(d: f64, a: f64, alpha: f64, offset: f64) -> Row {
    Row {
        prismatic: false,
        theta: 0.0,
        d,
        a,
        alpha,
        offset,
    }
}

fn p(theta: f64, a: f64, alpha: f64, offset: f64) -> Row {
    Row {
        prismatic: true,
        theta,
        d: 0.0,
        a,
        alpha,
        offset,
    }
}

/// A link's mass, centre of mass and inertia tensor about it (rows), frame {i}.
struct Body {
    m: f64,
    r: [f64; 3],
    i: [[f64; 3]; 3],
}

/// The body from the Params' names: m, (cx, cy, cz), Ixx, Iyy, Izz, Ixy, Ixz, Iyz.
#[allow(clippy::too_many_arguments)]
fn body(m: f64, c: [f64; 3], xx: f64, yy: f64, zz: f64, xy: f64, xz: f64, yz: f64) -> Body {
    Body {
        m,
        r: c,
        i: [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
    }
}

fn deg(x: f64) -> f64 {
    x * PI / 180.0
}

fn num(out: &mut String, x: f64) {
    assert!(x.is_finite(), "{x}");
    write!(out, "{x:?}").expect("writing to a String");
}

fn list(out: &mut String, xs: impl IntoIterator<Item = f64>) {
    out.push('[');
    for (k, x) in xs.into_iter().enumerate() {
        if k > 0 {
            out.push_str(", ");
        }
        num(out, x);
    }
    out.push(']');
}

fn rows<const N: usize>(out: &mut String, m: &SMatrix<f64, N, N>) {
    out.push('[');
    for i in 0..N {
        if i > 0 {
            out.push_str(", ");
        }
        list(out, (0..N).map(|j| m[(i, j)]));
    }
    out.push(']');
}

/// Checks the typed table against `R::model`, then writes `<name>_dyngen_dh.json`.
#[allow(clippy::too_many_arguments)]
fn write<R: Dynamics<N, K>, const N: usize, const K: usize>(
    dir: &str,
    name: &str,
    params: &R::Params,
    gravity: [f64; 3],
    table: &[Row],
    bodies: &[Body],
    stroke: (f64, f64),
    seed: u64,
) {
    assert_eq!(table.len(), N);
    assert_eq!(bodies.len(), N);
    let model = R::model(params);
    assert_eq!(model.gravity, gravity, "{name}: gravity");
    assert_eq!(
        model.convention,
        dyngen::Convention::Standard,
        "{name}: convention"
    );
    for (i, ((row, b), link)) in table.iter().zip(bodies).zip(&model.links).enumerate() {
        let at = format!("{name} link {}", i + 1);
        let (theta, d) = if row.prismatic {
            assert_eq!(link.kind, JointKind::Prismatic, "{at}");
            (row.theta, row.offset)
        } else {
            assert_eq!(link.kind, JointKind::Revolute, "{at}");
            (row.offset, row.d)
        };
        assert!(
            (link.theta - theta).abs() <= 1e-15,
            "{at}: θ {}",
            link.theta
        );
        assert!(
            (link.alpha - row.alpha).abs() <= 1e-15,
            "{at}: α {}",
            link.alpha
        );
        assert_eq!((link.d, link.a), (d, row.a), "{at}: d, a");
        assert_eq!(link.mass, b.m, "{at}: mass");
        assert_eq!(link.com, b.r, "{at}: centre of mass");
        let i_model = link.inertia_matrix();
        for (j, row_i) in b.i.iter().enumerate() {
            for (k, x) in row_i.iter().enumerate() {
                assert_eq!(i_model[(j, k)], *x, "{at}: inertia ({j}, {k})");
            }
        }
        assert_eq!(
            (link.viscous, link.coulomb, link.rotor_inertia),
            (0.0, 0.0, 0.0),
            "{at}: friction or rotor"
        );
    }
    let a = R::coefficients(params);

    let mut out = String::new();
    out.push_str("{\n \"schema\": \"rtb-dh-oracle/1\",\n");
    writeln!(out, " \"model\": \"{name}\",").unwrap();
    // The program's path as the committed fixtures record it (the `_pinocchio_dh.json`
    // files written from them hold their sha256): kept, so that a run writes them
    // again byte for byte.
    out.push_str(
        " \"source\": \"robots/examples/dh_fixtures.rs: the DH table and sample_params() \
         of robots::",
    );
    writeln!(
        out,
        "{name}; tau, M, g, Cqd from dyngen's generated code (not outside values)\","
    )
    .unwrap();
    out.push_str(" \"modifications\": \"none (no motor inertia or friction in the model)\",\n");
    out.push_str(" \"convention\": \"standard_DH\",\n");
    writeln!(out, " \"n\": {N},").unwrap();
    out.push_str(" \"gravity\": ");
    list(&mut out, gravity);
    let identity =
        "[[1.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]]";
    writeln!(out, ",\n \"base\": {identity},\n \"tool\": {identity},").unwrap();
    writeln!(out, " \"seed\": {seed},").unwrap();
    out.push_str(
        " \"sampling\": \"SplitMix64(seed), per state q (revolute U[-pi, pi), prismatic U(qlim)), \
         then qd, then qdd, U[-2, 2)\",\n",
    );
    out.push_str(" \"links\": [\n");
    for (i, (row, b)) in table.iter().zip(bodies).enumerate() {
        let (kind, qlim) = if row.prismatic {
            ("P", [stroke.0, stroke.1])
        } else {
            ("R", [-PI, PI])
        };
        write!(out, "  {{\"joint_type\": \"{kind}\", \"theta\": ").unwrap();
        num(&mut out, row.theta);
        out.push_str(", \"d\": ");
        num(&mut out, row.d);
        out.push_str(", \"a\": ");
        num(&mut out, row.a);
        out.push_str(", \"alpha\": ");
        num(&mut out, row.alpha);
        out.push_str(", \"offset\": ");
        num(&mut out, row.offset);
        out.push_str(", \"qlim\": ");
        list(&mut out, qlim);
        out.push_str(",\n   \"m\": ");
        num(&mut out, b.m);
        out.push_str(", \"r\": ");
        list(&mut out, b.r);
        out.push_str(", \"I\": ");
        rows(&mut out, &SMatrix::<f64, 3, 3>::from_fn(|j, k| b.i[j][k]));
        out.push_str(", \"Jm\": 0.0, \"G\": 1.0, \"B\": 0.0, \"Tc\": [0.0, 0.0]}");
        out.push_str(if i + 1 < N { ",\n" } else { "\n" });
    }
    out.push_str(" ],\n \"states\": [\n");
    // The model's joint kinds, which the checks above found equal to the table's.
    let mut rng = SplitMix64(seed);
    for s in 0..STATES {
        let (q, qd, qdd) = random_state::<N>(&model, &mut rng, stroke);
        out.push_str("  {\"q\": ");
        list(&mut out, q.iter().copied());
        out.push_str(", \"qd\": ");
        list(&mut out, qd.iter().copied());
        out.push_str(", \"qdd\": ");
        list(&mut out, qdd.iter().copied());
        out.push_str(",\n   \"tau\": ");
        list(
            &mut out,
            R::inverse_dynamics(&q, &qd, &qdd, &a).iter().copied(),
        );
        out.push_str(",\n   \"M\": ");
        rows(&mut out, &R::mass_matrix(&q, &a));
        out.push_str(",\n   \"g\": ");
        list(&mut out, R::gravity(&q, &a).iter().copied());
        out.push_str(", \"Cqd\": ");
        list(&mut out, R::coriolis_vector(&q, &qd, &a).iter().copied());
        out.push_str(if s + 1 < STATES { "},\n" } else { "}\n" });
    }
    out.push_str(" ]\n}\n");
    let path = format!("{dir}/{name}_dyngen_dh.json");
    std::fs::write(&path, &out).unwrap_or_else(|e| panic!("writing {path}: {e}"));
    eprintln!(
        "wrote {path}: {N} joints, {STATES} states, {} bytes",
        out.len()
    );
}

fn all(dir: &str) {
    let g = |g0: f64| [0.0, 0.0, -g0];

    let s = planar2r::sample_params();
    write::<robots::Planar2R, 2, { robots::Planar2R::K }>(
        dir,
        "planar2r",
        &s,
        [0.0, -s.g0, 0.0],
        &[r(0.0, s.l1, 0.0, 0.0), r(0.0, s.l2, 0.0, 0.0)],
        &[
            body(
                s.m1,
                [s.d1 - s.l1, 0.0, 0.0],
                s.Ixx1,
                s.Iyy1,
                s.Izz1,
                0.0,
                0.0,
                0.0,
            ),
            body(
                s.m2,
                [s.d2 - s.l2, 0.0, 0.0],
                s.Ixx2,
                s.Iyy2,
                s.Izz2,
                0.0,
                0.0,
                0.0,
            ),
        ],
        (0.0, 0.0),
        0xD4_0001,
    );

    let s = anthropomorphic::sample_params();
    write::<robots::Anthropomorphic3R, 3, { robots::Anthropomorphic3R::K }>(
        dir,
        "anthropomorphic",
        &s,
        g(s.g0),
        &[
            r(0.0, 0.0, FRAC_PI_2, 0.0),
            r(0.0, s.l2, 0.0, 0.0),
            r(0.0, s.l3, 0.0, 0.0),
        ],
        &[
            body(
                s.m1,
                [s.cx1, s.cy1, s.cz1],
                s.Ixx1,
                s.Iyy1,
                s.Izz1,
                s.Ixy1,
                s.Ixz1,
                s.Iyz1,
            ),
            body(
                s.m2,
                [s.cx2, s.cy2, s.cz2],
                s.Ixx2,
                s.Iyy2,
                s.Izz2,
                s.Ixy2,
                s.Ixz2,
                s.Iyz2,
            ),
            body(
                s.m3,
                [s.cx3, s.cy3, s.cz3],
                s.Ixx3,
                s.Iyy3,
                s.Izz3,
                s.Ixy3,
                s.Ixz3,
                s.Iyz3,
            ),
        ],
        (0.0, 0.0),
        0xD4_0002,
    );

    let s = cylindrical::sample_params();
    write::<robots::Cylindrical, 3, { robots::Cylindrical::K }>(
        dir,
        "cylindrical",
        &s,
        g(s.g0),
        &[
            r(s.d1, 0.0, 0.0, 0.0),
            p(0.0, 0.0, -FRAC_PI_2, 0.0),
            p(0.0, 0.0, 0.0, 0.0),
        ],
        &[
            body(
                s.m1,
                [s.cx1, s.cy1, s.cz1],
                s.Ixx1,
                s.Iyy1,
                s.Izz1,
                s.Ixy1,
                s.Ixz1,
                s.Iyz1,
            ),
            body(
                s.m2,
                [s.cx2, s.cy2, s.cz2],
                s.Ixx2,
                s.Iyy2,
                s.Izz2,
                s.Ixy2,
                s.Ixz2,
                s.Iyz2,
            ),
            body(
                s.m3,
                [s.cx3, s.cy3, s.cz3],
                s.Ixx3,
                s.Iyy3,
                s.Izz3,
                s.Ixy3,
                s.Ixz3,
                s.Iyz3,
            ),
        ],
        (0.2, 1.0),
        0xD4_0003,
    );

    let s = scara::sample_params();
    write::<robots::Scara, 4, { robots::Scara::K }>(
        dir,
        "scara",
        &s,
        g(s.g0),
        &[
            r(s.d1, s.l1, 0.0, 0.0),
            r(0.0, s.l2, PI, 0.0),
            p(0.0, 0.0, 0.0, 0.0),
            r(s.d4, 0.0, 0.0, 0.0),
        ],
        &[
            body(
                s.m1,
                [s.cx1, s.cy1, s.cz1],
                s.Ixx1,
                s.Iyy1,
                s.Izz1,
                s.Ixy1,
                s.Ixz1,
                s.Iyz1,
            ),
            body(
                s.m2,
                [s.cx2, s.cy2, s.cz2],
                s.Ixx2,
                s.Iyy2,
                s.Izz2,
                s.Ixy2,
                s.Ixz2,
                s.Iyz2,
            ),
            body(
                s.m3,
                [s.cx3, s.cy3, s.cz3],
                s.Ixx3,
                s.Iyy3,
                s.Izz3,
                s.Ixy3,
                s.Ixz3,
                s.Iyz3,
            ),
            body(
                s.m4,
                [s.cx4, s.cy4, s.cz4],
                s.Ixx4,
                s.Iyy4,
                s.Izz4,
                s.Ixy4,
                s.Ixz4,
                s.Iyz4,
            ),
        ],
        (0.0, 0.3),
        0xD4_0004,
    );

    let s = curved_wrist::sample_params();
    write::<robots::CurvedWrist, 6, { robots::CurvedWrist::K }>(
        dir,
        "curved_wrist",
        &s,
        g(s.g0),
        &[
            r(0.2755, 0.0, FRAC_PI_2, 0.0),
            r(0.0, 0.41, PI, -FRAC_PI_2),
            r(-0.0098, 0.0, FRAC_PI_2, FRAC_PI_2),
            r(-0.25, 0.0, deg(55.0), 0.0),
            r(-0.086, 0.0, deg(55.0), PI),
            r(-0.2, 0.0, PI, deg(-100.0)),
        ],
        &[
            body(
                s.m1,
                [s.cx1, s.cy1, s.cz1],
                s.Ixx1,
                s.Iyy1,
                s.Izz1,
                s.Ixy1,
                s.Ixz1,
                s.Iyz1,
            ),
            body(
                s.m2,
                [s.cx2, s.cy2, s.cz2],
                s.Ixx2,
                s.Iyy2,
                s.Izz2,
                s.Ixy2,
                s.Ixz2,
                s.Iyz2,
            ),
            body(
                s.m3,
                [s.cx3, s.cy3, s.cz3],
                s.Ixx3,
                s.Iyy3,
                s.Izz3,
                s.Ixy3,
                s.Ixz3,
                s.Iyz3,
            ),
            body(
                s.m4,
                [s.cx4, s.cy4, s.cz4],
                s.Ixx4,
                s.Iyy4,
                s.Izz4,
                s.Ixy4,
                s.Ixz4,
                s.Iyz4,
            ),
            body(
                s.m5,
                [s.cx5, s.cy5, s.cz5],
                s.Ixx5,
                s.Iyy5,
                s.Izz5,
                s.Ixy5,
                s.Ixz5,
                s.Iyz5,
            ),
            body(
                s.m6,
                [s.cx6, s.cy6, s.cz6],
                s.Ixx6,
                s.Iyy6,
                s.Izz6,
                s.Ixy6,
                s.Ixz6,
                s.Iyz6,
            ),
        ],
        (0.0, 0.0),
        0xD4_0006,
    );
}

fn main() {
    let dir = std::env::args()
        .nth(1)
        .unwrap_or_else(|| concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data").to_string());
    // The unoptimised generated functions (a debug build) hold many locals: a large
    // stack, as the tests use.
    std::thread::Builder::new()
        .stack_size(256 << 20)
        .spawn(move || all(&dir))
        .expect("spawn")
        .join()
        .expect("the arms are written");
}
