//! ns/call of every function the macro generates (`coefficients`, `mass_matrix`,
//! `coriolis_matrix`, `coriolis_vector`, `gravity`, `inverse_dynamics`, and also
//! `regressor` and `forward_dynamics`), next to the numeric reference
//! (`dyngen::numeric`, textbook RNEA/CRBA) in the same run where it has one, for every
//! robot in `robots` and the constant-angle arms of `tests/tests/constant_angles.rs`;
//! and the derivative functions against dual numbers. Prints a Markdown table.
//!
//! ```sh
//! cargo bench -p robots --bench dynamics                  # full run (~70 s)
//! cargo bench -p robots --bench dynamics -- --quick       # quick run (~5 s)
//! DYNGEN_BENCH_QUICK=1 cargo bench -p robots --bench dynamics
//! cargo bench -p robots --bench dynamics -- --robot Stanford --csv /tmp/dyngen.csv
//! ```
//!
//! Options (also as environment variables): `--quick` (`DYNGEN_BENCH_QUICK=1`),
//! `--robot NAME` (`DYNGEN_BENCH_ROBOT`: only robots whose name contains NAME),
//! `--csv PATH` (`DYNGEN_BENCH_CSV`: also write `robot,function,implementation,
//! median_ns,min_ns` rows, used by `tests/pinocchio/run.sh`).
//!
//! Method: for each function, a warm-up (full: 300 ms, quick: 20 ms) during which the
//! number of calls per batch is calibrated so that one batch takes about 2 ms (quick:
//! 0.5 ms); then 101 batches (quick: 21), each timed with `Instant` around its loop;
//! reported are the median and the minimum over batches of (batch time / calls).
//! Every call reads its state from a ring of 64 pre-generated random states
//! (SplitMix64, fixed seed; the same states `tools/src/bin/pinocchio_states.rs` writes
//! for the Stanford arm and for PandaUrdf) through `std::hint::black_box`, the coefficient vector a and
//! the parameters go through `black_box` on every call too, and every output escapes
//! through `black_box(&output)` where the call wrote it (as the Pinocchio program's
//! `escape(data.M.data())`), so nothing can be hoisted or constant-folded. The loop and
//! `black_box` overhead is measured the same way (returning q itself) and printed;
//! it is included in every number. The numeric reference allocates its results
//! (`Vec`, `DMatrix`), which its numbers include: that is its real cost.
//!
//! Before timing, every generated function that has a numeric counterpart is
//! compared with it on all 64 states; the worst relative difference is printed.
//!
//! Adding a robot is one line in `main`.

use dyngen::nalgebra::{SMatrix, SVector};
use dyngen::{Derivatives, Dynamics, JointKind};
// The constant-angle arms of `tests/tests/constant_angles.rs` (angles that are not
// multiples of 90°), and the tests' dual numbers, for the derivative functions'
// baseline: the generated generic τ evaluated on them, one direction per call.
use dyngen_tests::constant_angle_arms::{
    Mod4, Mod4Params, Odd5, Odd5Inertia, Odd5InertiaParams, Odd5Params, Odd5Right, Odd5RightParams,
    Seven, SevenParams,
};
use dyngen_tests::dual::Dual;
use dyngen_tests::{relative_error, SplitMix64, BENCHMARK_SEED};
use robots::planar2r::{self, Planar2R};
use robots::{
    anthropomorphic, curved_wrist, cylindrical, panda, puma560, scara, stanford, ur5,
    Anthropomorphic3R, CurvedWrist, Cylindrical, Panda, PandaUrdf, PandaUrdfParams, Puma560, Scara,
    Stanford, Ur5, Ur5Urdf, Ur5UrdfParams, Z1Params, Z1,
};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Number of pre-generated states each function cycles through (a power of two).
const RING: usize = 64;

/// Illustrative inertial values by parameter name, for the arms above whose inertia is
/// symbolic: 1.5 kg links, centres of mass a few cm off the joint, inertia tensors
/// positive definite and within the triangle inequality, g₀ = 9.81 m/s².
fn plausible(names: &[&str]) -> Vec<f64> {
    names
        .iter()
        .map(|name| {
            if *name == "g0" {
                return 9.81;
            }
            match name.trim_end_matches(|c: char| c.is_ascii_digit()) {
                "m" => 1.5,
                "cx" => 0.04,
                "cy" => -0.03,
                "cz" => 0.05,
                "Ixx" => 0.02,
                "Iyy" => 0.018,
                "Izz" => 0.012,
                "Ixy" => 0.001,
                "Ixz" => -0.0008,
                "Iyz" => 0.0005,
                other => panic!("no illustrative value for `{other}`"),
            }
        })
        .collect()
}

fn main() {
    let cfg = Config::from_env_and_args();
    let mut bench = Bench::new(cfg);
    bench.header();

    // One line per robot: type, N, K, parameters, stroke of its prismatic joints (m;
    // the ranges of the tests).
    bench.robot::<Planar2R, 2, { Planar2R::K }>(&planar2r::sample_params(), (0.0, 0.0));
    bench.robot::<Anthropomorphic3R, 3, { Anthropomorphic3R::K }>(
        &anthropomorphic::sample_params(),
        (0.0, 0.0),
    );
    bench.robot::<Cylindrical, 3, { Cylindrical::K }>(&cylindrical::sample_params(), (0.2, 1.0));
    bench.robot::<Scara, 4, { Scara::K }>(&scara::sample_params(), (0.0, 0.3));
    bench.robot::<Puma560, 6, { Puma560::K }>(&puma560::rtb_params(), (0.0, 0.0));
    bench.robot::<Ur5, 6, { Ur5::K }>(&ur5::rtb_params(), (0.0, 0.0));
    bench.robot::<Stanford, 6, { Stanford::K }>(&stanford::rtb_params(), (0.3, 1.3));
    bench.robot::<CurvedWrist, 6, { CurvedWrist::K }>(&curved_wrist::sample_params(), (0.0, 0.0));
    bench.robot::<Panda, 7, { Panda::K }>(&panda::rtb_params(), (0.0, 0.0));
    bench.robot::<Ur5Urdf, 6, { Ur5Urdf::K }>(&Ur5UrdfParams::default(), (0.0, 0.0));
    bench.robot::<PandaUrdf, 7, { PandaUrdf::K }>(&PandaUrdfParams::default(), (0.0, 0.0));
    bench.robot::<Z1, 6, { Z1::K }>(&Z1Params::default(), (0.0, 0.0));
    // Constant angles that are not multiples of 90° (and Odd5 at right angles).
    bench.robot::<Odd5, 5, { Odd5::K }>(&Odd5Params::default(), (0.0, 0.5));
    bench.robot::<Odd5Right, 5, { Odd5Right::K }>(&Odd5RightParams::default(), (0.0, 0.5));
    let odd5_inertia = plausible(&Odd5Inertia::PARAMETER_NAMES).try_into();
    bench.robot::<Odd5Inertia, 5, { Odd5Inertia::K }>(
        &Odd5InertiaParams::from_values(odd5_inertia.expect("length")),
        (0.0, 0.5),
    );
    let mod4 = plausible(&Mod4::PARAMETER_NAMES).try_into();
    bench
        .robot::<Mod4, 4, { Mod4::K }>(&Mod4Params::from_values(mod4.expect("length")), (0.0, 0.5));
    bench.robot::<Seven, 7, { Seven::K }>(&SevenParams::default(), (0.0, 0.0));

    // The derivative functions (every robot here has `derivatives: true`), against
    // the generated generic functions on dual numbers, one direction per call.
    derivatives!(bench, Planar2R, 2, &planar2r::sample_params(), (0.0, 0.0));
    derivatives!(
        bench,
        Anthropomorphic3R,
        3,
        &anthropomorphic::sample_params(),
        (0.0, 0.0)
    );
    derivatives!(
        bench,
        Cylindrical,
        3,
        &cylindrical::sample_params(),
        (0.2, 1.0)
    );
    derivatives!(bench, Scara, 4, &scara::sample_params(), (0.0, 0.3));
    derivatives!(bench, Puma560, 6, &puma560::rtb_params(), (0.0, 0.0));
    derivatives!(bench, Ur5, 6, &ur5::rtb_params(), (0.0, 0.0));
    derivatives!(bench, Stanford, 6, &stanford::rtb_params(), (0.3, 1.3));
    derivatives!(
        bench,
        CurvedWrist,
        6,
        &curved_wrist::sample_params(),
        (0.0, 0.0)
    );
    derivatives!(bench, Panda, 7, &panda::rtb_params(), (0.0, 0.0));
    derivatives!(bench, Ur5Urdf, 6, &Ur5UrdfParams::default(), (0.0, 0.0));
    derivatives!(bench, PandaUrdf, 7, &PandaUrdfParams::default(), (0.0, 0.0));
    derivatives!(bench, Z1, 6, &Z1Params::default(), (0.0, 0.0));

    bench.finish();
}

/// Times robot `$r`'s derivative functions ([`Bench::derivatives`]) with its generic
/// functions on dual numbers as the baseline (a macro: those are inherent, not in the
/// trait).
macro_rules! derivatives {
    ($bench:ident, $r:ident, $n:literal, $params:expr, $stroke:expr) => {{
        type D = Dual<1>;
        let a = <$r as Dynamics<$n, { $r::K }>>::coefficients($params);
        let ad = a.map(D::constant);
        let seeded = |v: &SVector<f64, $n>, j: usize| -> SVector<D, $n> {
            SVector::from_fn(|k, _| {
                if k == j {
                    D::variable(v[k], 0)
                } else {
                    D::constant(v[k])
                }
            })
        };
        let plain = |v: &SVector<f64, $n>| v.map(D::constant);
        let column = |m: &mut SMatrix<f64, $n, $n>, j: usize, y: SVector<D, $n>| {
            for i in 0..$n {
                m[(i, j)] = y[i].eps[0];
            }
        };
        let by_duals = Duals::<$n> {
            inverse: &|q, qd, qdd| {
                let (mut dq, mut dqd) = (SMatrix::zeros(), SMatrix::zeros());
                let (qs, qds, qdds) = (plain(q), plain(qd), plain(qdd));
                for j in 0..$n {
                    column(
                        &mut dq,
                        j,
                        $r::inverse_dynamics(&seeded(q, j), &qds, &qdds, &ad),
                    );
                    column(
                        &mut dqd,
                        j,
                        $r::inverse_dynamics(&qs, &seeded(qd, j), &qdds, &ad),
                    );
                }
                (dq, dqd)
            },
            gravity: &|q| {
                let mut dg = SMatrix::zeros();
                for j in 0..$n {
                    column(&mut dg, j, $r::gravity(&seeded(q, j), &ad));
                }
                dg
            },
            forward: &|q, qd, tau| {
                let (mut dq, mut dqd, mut dtau) =
                    (SMatrix::zeros(), SMatrix::zeros(), SMatrix::zeros());
                let (qs, qds, taus) = (plain(q), plain(qd), plain(tau));
                let f = |q: &SVector<D, $n>, qd: &SVector<D, $n>, t: &SVector<D, $n>| {
                    $r::forward_dynamics(q, qd, t, &ad).expect("M > 0")
                };
                for j in 0..$n {
                    column(&mut dq, j, f(&seeded(q, j), &qds, &taus));
                    column(&mut dqd, j, f(&qs, &seeded(qd, j), &taus));
                    column(&mut dtau, j, f(&qs, &qds, &seeded(tau, j)));
                }
                (dq, dqd, dtau)
            },
        };
        $bench.derivatives::<$r, $n, { $r::K }>($params, $stroke, &by_duals);
    }};
}
use derivatives;

/// A robot's derivatives from its generated functions on dual numbers, one direction
/// per call: (∂τ/∂q, ∂τ/∂q̇) in 2N τ calls, ∂g/∂q in N g calls, and
/// (∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ) in 3N forward-dynamics calls.
#[allow(clippy::type_complexity)]
struct Duals<'a, const N: usize> {
    inverse: &'a dyn Fn(
        &SVector<f64, N>,
        &SVector<f64, N>,
        &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>),
    gravity: &'a dyn Fn(&SVector<f64, N>) -> SMatrix<f64, N, N>,
    forward: &'a dyn Fn(
        &SVector<f64, N>,
        &SVector<f64, N>,
        &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SMatrix<f64, N, N>),
}

// ---------------------------------------------------------------------------------
// Configuration

struct Config {
    quick: bool,
    warmup: Duration,
    batch: Duration,
    batches: usize,
    filter: Option<String>,
    csv: Option<String>,
}

impl Config {
    fn from_env_and_args() -> Config {
        let env = |k: &str| std::env::var(k).ok().filter(|v| !v.is_empty());
        let mut quick = env("DYNGEN_BENCH_QUICK").is_some_and(|v| v != "0");
        let mut filter = env("DYNGEN_BENCH_ROBOT");
        let mut csv = env("DYNGEN_BENCH_CSV");
        let mut args = std::env::args().skip(1);
        while let Some(arg) = args.next() {
            match arg.as_str() {
                "--quick" | "-q" => quick = true,
                "--robot" => filter = args.next(),
                "--csv" => csv = args.next(),
                // `cargo bench` passes `--bench`; test-harness flags are ignored too.
                a if a.starts_with('-') => {}
                // A bare word filters robots, like a test filter.
                a => filter = Some(a.to_string()),
            }
        }
        let (warmup, batch, batches) = if quick {
            (Duration::from_millis(20), Duration::from_micros(500), 21)
        } else {
            (Duration::from_millis(300), Duration::from_millis(2), 101)
        };
        Config {
            quick,
            warmup,
            batch,
            batches,
            filter,
            csv,
        }
    }
}

// ---------------------------------------------------------------------------------
// Timing

/// One measurement: ns per call over the batches.
#[derive(Clone, Copy)]
struct Timing {
    median_ns: f64,
    min_ns: f64,
}

/// Times `f` on the ring: warm-up with calibration, then `cfg.batches` batches.
fn time<S, O>(cfg: &Config, ring: &[S; RING], mut f: impl FnMut(&S) -> O) -> Timing {
    let mut run = |calls: u64| -> Duration {
        let start = Instant::now();
        let mut k = 0usize;
        for _ in 0..calls {
            // By reference, not `black_box(f(..))`: moving a large result (M, C, Y)
            // into `black_box` made LLVM copy it with `memcpy`, whose wide loads then
            // wait for the call's fresh 8-byte stores (no store forwarding), about
            // 24 ns of Stanford's M: a cost of this loop, not of the function.
            let out = f(black_box(&ring[k]));
            black_box(&out);
            k = (k + 1) & (RING - 1);
        }
        start.elapsed()
    };
    // Warm-up: grow the batch until it takes `cfg.batch`, and keep running for at
    // least `cfg.warmup` in total.
    let warm_start = Instant::now();
    let mut calls: u64 = 1;
    loop {
        let t = run(calls);
        if t < cfg.batch {
            let grow = (cfg.batch.as_secs_f64() / t.as_secs_f64().max(1e-9)).clamp(1.5, 10.0);
            calls = ((calls as f64) * grow).ceil() as u64;
        } else if warm_start.elapsed() >= cfg.warmup {
            break;
        }
    }
    let mut per_call: Vec<f64> = (0..cfg.batches)
        .map(|_| run(calls).as_secs_f64() * 1e9 / calls as f64)
        .collect();
    per_call.sort_by(f64::total_cmp);
    Timing {
        median_ns: per_call[per_call.len() / 2],
        min_ns: per_call[0],
    }
}

// ---------------------------------------------------------------------------------
// States

/// One state (q, q̇, q̈).
#[derive(Clone, Copy)]
struct State<const N: usize> {
    q: SVector<f64, N>,
    qd: SVector<f64, N>,
    qdd: SVector<f64, N>,
}

/// The ring: [`SplitMix64::state`] `RING` times from [`BENCHMARK_SEED`]
/// (`tools/src/bin/pinocchio_states.rs` draws the same states).
fn ring<const N: usize>(kinds: &[JointKind], stroke: (f64, f64)) -> [State<N>; RING] {
    let mut rng = SplitMix64(BENCHMARK_SEED);
    std::array::from_fn(|_| {
        let [q, qd, qdd] = rng.state::<N>(kinds, stroke);
        State { q, qd, qdd }
    })
}

// ---------------------------------------------------------------------------------
// The benchmark

struct Row {
    robot: &'static str,
    function: &'static str,
    generated: Timing,
    /// The numeric counterpart: its name, timing and the worst relative difference.
    numeric: Option<(&'static str, Timing, f64)>,
}

struct Bench {
    cfg: Config,
    rows: Vec<Row>,
    overhead: Vec<(&'static str, Timing)>,
    started: Instant,
}

impl Bench {
    fn new(cfg: Config) -> Bench {
        Bench {
            cfg,
            rows: Vec::new(),
            overhead: Vec::new(),
            started: Instant::now(),
        }
    }

    fn header(&self) {
        let cpu = std::fs::read_to_string("/proc/cpuinfo")
            .ok()
            .and_then(|s| {
                s.lines()
                    .find(|l| l.starts_with("model name"))
                    .and_then(|l| l.split(':').nth(1))
                    .map(|m| m.trim().to_string())
            })
            .unwrap_or_else(|| "unknown".into());
        let par = std::thread::available_parallelism().map_or(0, |n| n.get());
        println!("# dyngen: generated code vs dyngen::numeric\n");
        println!(
            "CPU: {cpu}; available parallelism: {par}; mode: {} ({} batches of ~{:?} after a {:?} warm-up; ring of {RING} states)\n",
            if self.cfg.quick { "quick" } else { "full" },
            self.cfg.batches,
            self.cfg.batch,
            self.cfg.warmup,
        );
    }

    /// Benchmarks every generated function of robot `R` with parameters `params`
    /// (prismatic joints move within `stroke`).
    fn robot<R: Dynamics<N, K>, const N: usize, const K: usize>(
        &mut self,
        params: &R::Params,
        stroke: (f64, f64),
    ) {
        if let Some(f) = &self.cfg.filter {
            if !R::NAME.to_lowercase().contains(&f.to_lowercase()) {
                return;
            }
        }
        eprintln!("benchmarking {} (N = {N}, K = {K}) ...", R::NAME);
        let model = R::model(params);
        let kinds: Vec<JointKind> = model.links.iter().map(|l| l.kind).collect();
        let ring = ring::<N>(&kinds, stroke);
        let a = R::coefficients(params);
        let zero = [0.0f64; N];
        let cfg = &self.cfg;
        let robot = R::NAME;

        // The worst relative difference of generated against numeric over the ring.
        #[allow(clippy::type_complexity)]
        let worst = |f: &dyn Fn(&State<N>) -> (Vec<f64>, Vec<f64>)| {
            ring.iter().fold(0.0f64, |m, s| {
                let (gen, num) = f(s);
                m.max(relative_error(&gen, &num, 1e-300))
            })
        };
        let num = |r: Result<Vec<f64>, dyngen::numeric::NumericError>| r.expect("lengths");

        self.overhead.push((robot, time(cfg, &ring, |s| s.q)));

        let t = time(cfg, &ring, |_| R::coefficients(black_box(params)));
        self.rows.push(Row {
            robot,
            function: "coefficients",
            generated: t,
            numeric: None,
        });

        let t = time(cfg, &ring, |s| R::mass_matrix(&s.q, black_box(&a)));
        let tn = time(cfg, &ring, |s| {
            dyngen::numeric::mass_matrix(black_box(&model), s.q.as_slice())
        });
        let e = worst(&|s| {
            (
                R::mass_matrix(&s.q, &a).as_slice().to_vec(),
                dyngen::numeric::mass_matrix(&model, s.q.as_slice())
                    .expect("lengths")
                    .as_slice()
                    .to_vec(),
            )
        });
        self.rows.push(Row {
            robot,
            function: "mass_matrix",
            generated: t,
            numeric: Some(("numeric::mass_matrix (CRBA)", tn, e)),
        });

        let t = time(cfg, &ring, |s| {
            R::coriolis_matrix(&s.q, &s.qd, black_box(&a))
        });
        self.rows.push(Row {
            robot,
            function: "coriolis_matrix",
            generated: t,
            numeric: None,
        });

        let t = time(cfg, &ring, |s| {
            R::coriolis_vector(&s.q, &s.qd, black_box(&a))
        });
        let tn = time(cfg, &ring, |s| {
            dyngen::numeric::coriolis_vector(black_box(&model), s.q.as_slice(), s.qd.as_slice())
        });
        let e = worst(&|s| {
            (
                R::coriolis_vector(&s.q, &s.qd, &a).as_slice().to_vec(),
                num(dyngen::numeric::coriolis_vector(
                    &model,
                    s.q.as_slice(),
                    s.qd.as_slice(),
                )),
            )
        });
        self.rows.push(Row {
            robot,
            function: "coriolis_vector",
            generated: t,
            numeric: Some(("numeric::coriolis_vector (RNEA)", tn, e)),
        });

        let t = time(cfg, &ring, |s| R::gravity(&s.q, black_box(&a)));
        let tn = time(cfg, &ring, |s| {
            dyngen::numeric::gravity(black_box(&model), s.q.as_slice())
        });
        let e = worst(&|s| {
            (
                R::gravity(&s.q, &a).as_slice().to_vec(),
                num(dyngen::numeric::gravity(&model, s.q.as_slice())),
            )
        });
        self.rows.push(Row {
            robot,
            function: "gravity",
            generated: t,
            numeric: Some(("numeric::gravity (RNEA)", tn, e)),
        });

        let t = time(cfg, &ring, |s| {
            R::inverse_dynamics(&s.q, &s.qd, &s.qdd, black_box(&a))
        });
        let tn = time(cfg, &ring, |s| {
            dyngen::numeric::inverse_dynamics(
                black_box(&model),
                s.q.as_slice(),
                s.qd.as_slice(),
                s.qdd.as_slice(),
            )
        });
        let e = worst(&|s| {
            (
                R::inverse_dynamics(&s.q, &s.qd, &s.qdd, &a)
                    .as_slice()
                    .to_vec(),
                num(dyngen::numeric::inverse_dynamics(
                    &model,
                    s.q.as_slice(),
                    s.qd.as_slice(),
                    s.qdd.as_slice(),
                )),
            )
        });
        self.rows.push(Row {
            robot,
            function: "inverse_dynamics",
            generated: t,
            numeric: Some(("numeric::inverse_dynamics (RNEA)", tn, e)),
        });

        // Beyond the six: the regressor Y(q, q̇, q̈) (τ = Y a) and forward dynamics
        // (generated τ and M, then an LDLᵀ solve); no numeric counterparts.
        let t = time(cfg, &ring, |s| R::regressor(&s.q, &s.qd, &s.qdd));
        self.rows.push(Row {
            robot,
            function: "regressor",
            generated: t,
            numeric: None,
        });
        let t = time(cfg, &ring, |s| {
            R::forward_dynamics(&s.q, &s.qd, &s.qdd, black_box(&a))
        });
        self.rows.push(Row {
            robot,
            function: "forward_dynamics",
            generated: t,
            numeric: None,
        });

        // C q̇ + g (Pinocchio's nonLinearEffects): `nonlinear_effects`, one program,
        // against RNEA with q̈ = 0.
        let t = time(cfg, &ring, |s| {
            R::nonlinear_effects(&s.q, &s.qd, black_box(&a))
        });
        let tn = time(cfg, &ring, |s| {
            dyngen::numeric::inverse_dynamics(
                black_box(&model),
                s.q.as_slice(),
                s.qd.as_slice(),
                black_box(&zero),
            )
        });
        let e = worst(&|s| {
            (
                R::nonlinear_effects(&s.q, &s.qd, &a).as_slice().to_vec(),
                num(dyngen::numeric::inverse_dynamics(
                    &model,
                    s.q.as_slice(),
                    s.qd.as_slice(),
                    &zero,
                )),
            )
        });
        self.rows.push(Row {
            robot,
            function: "nonlinear_effects",
            generated: t,
            numeric: Some(("numeric::inverse_dynamics, q̈ = 0 (RNEA)", tn, e)),
        });
    }

    /// Benchmarks robot `R`'s derivative functions against `duals` (which is compared
    /// with them on every state of the ring first), and beside them τ and forward
    /// dynamics alone.
    fn derivatives<R: Derivatives<N, K>, const N: usize, const K: usize>(
        &mut self,
        params: &R::Params,
        stroke: (f64, f64),
        duals: &Duals<N>,
    ) {
        if let Some(f) = &self.cfg.filter {
            if !R::NAME.to_lowercase().contains(&f.to_lowercase()) {
                return;
            }
        }
        eprintln!("benchmarking {}'s derivatives ...", R::NAME);
        let model = R::model(params);
        let kinds: Vec<JointKind> = model.links.iter().map(|l| l.kind).collect();
        let ring = ring::<N>(&kinds, stroke);
        let a = R::coefficients(params);
        let cfg = &self.cfg;
        let robot = R::NAME;
        // τ at the ring's q̈, for forward dynamics (q̈ back).
        let taus: Vec<SVector<f64, N>> = ring
            .iter()
            .map(|s| R::inverse_dynamics(&s.q, &s.qd, &s.qdd, &a))
            .collect();
        let fwd_ring: [State<N>; RING] = std::array::from_fn(|k| State {
            qdd: taus[k],
            ..ring[k]
        });
        #[allow(clippy::type_complexity)]
        let worst = |f: &dyn Fn(&State<N>) -> (Vec<f64>, Vec<f64>), ring: &[State<N>; RING]| {
            ring.iter().fold(0.0f64, |m, s| {
                let (gen, reference) = f(s);
                m.max(relative_error(&gen, &reference, 1e-300))
            })
        };
        let flat = |ms: &[&SMatrix<f64, N, N>]| -> Vec<f64> {
            ms.iter().flat_map(|m| m.iter().copied()).collect()
        };

        let t = time(cfg, &ring, |s| {
            R::inverse_dynamics_derivatives(&s.q, &s.qd, &s.qdd, black_box(&a))
        });
        let td = time(cfg, &ring, |s| (duals.inverse)(&s.q, &s.qd, &s.qdd));
        let e = worst(
            &|s| {
                let (dq, dqd) = R::inverse_dynamics_derivatives(&s.q, &s.qd, &s.qdd, &a);
                let (rq, rqd) = (duals.inverse)(&s.q, &s.qd, &s.qdd);
                (flat(&[&dq, &dqd]), flat(&[&rq, &rqd]))
            },
            &ring,
        );
        self.rows.push(Row {
            robot,
            function: "inverse_dynamics_derivatives",
            generated: t,
            numeric: Some(("τ on dual numbers, 2N calls", td, e)),
        });
        let t = time(cfg, &ring, |s| {
            R::inverse_dynamics_with_derivatives(&s.q, &s.qd, &s.qdd, black_box(&a))
        });
        self.rows.push(Row {
            robot,
            function: "inverse_dynamics_with_derivatives",
            generated: t,
            numeric: None,
        });

        let t = time(cfg, &ring, |s| R::gravity_derivative(&s.q, black_box(&a)));
        let td = time(cfg, &ring, |s| (duals.gravity)(&s.q));
        let e = worst(
            &|s| {
                (
                    flat(&[&R::gravity_derivative(&s.q, &a)]),
                    flat(&[&(duals.gravity)(&s.q)]),
                )
            },
            &ring,
        );
        self.rows.push(Row {
            robot,
            function: "gravity_derivative",
            generated: t,
            numeric: Some(("g on dual numbers, N calls", td, e)),
        });

        // The ring's q̈ slot holds τ here.
        let t = time(cfg, &fwd_ring, |s| {
            R::forward_dynamics_derivatives(&s.q, &s.qd, &s.qdd, black_box(&a))
        });
        let td = time(cfg, &fwd_ring, |s| (duals.forward)(&s.q, &s.qd, &s.qdd));
        let e = worst(
            &|s| {
                let f = R::forward_dynamics_derivatives(&s.q, &s.qd, &s.qdd, &a).expect("M > 0");
                let (rq, rqd, rtau) = (duals.forward)(&s.q, &s.qd, &s.qdd);
                (
                    flat(&[&f.dqdd_dq, &f.dqdd_dqd, &f.dqdd_dtau]),
                    flat(&[&rq, &rqd, &rtau]),
                )
            },
            &fwd_ring,
        );
        self.rows.push(Row {
            robot,
            function: "forward_dynamics_derivatives",
            generated: t,
            numeric: Some(("forward dynamics on dual numbers, 3N calls", td, e)),
        });
    }

    fn finish(self) {
        println!("| robot | function | generated ns/call (median) | min | numeric reference | numeric ns/call (median) | min | numeric / generated | max rel. diff |");
        println!("| --- | --- | ---: | ---: | --- | ---: | ---: | ---: | ---: |");
        for r in &self.rows {
            let (name, tn, ratio, err) = match r.numeric {
                Some((name, tn, e)) => (
                    name.to_string(),
                    format!("{:.1} | {:.1}", tn.median_ns, tn.min_ns),
                    format!("{:.1}×", tn.median_ns / r.generated.median_ns),
                    format!("{e:.1e}"),
                ),
                None => ("—".into(), "— | —".into(), "—".into(), "—".into()),
            };
            println!(
                "| {} | `{}` | {:.1} | {:.1} | {} | {} | {} | {} |",
                r.robot,
                r.function,
                r.generated.median_ns,
                r.generated.min_ns,
                name,
                tn,
                ratio,
                err
            );
        }
        println!();
        for (robot, t) in &self.overhead {
            println!(
                "Loop + black_box overhead ({robot}, returning q): {:.1} ns/call median, {:.1} min (included above).",
                t.median_ns, t.min_ns
            );
        }
        println!(
            "`nonlinear_effects` is C(q, q̇) q̇ + g(q) in one generated program (Pinocchio's nonLinearEffects); \
             its reference is numeric RNEA with q̈ = 0. Total time {:.1} s.",
            self.started.elapsed().as_secs_f64()
        );

        if let Some(path) = &self.cfg.csv {
            let mut out = String::from("robot,function,implementation,median_ns,min_ns\n");
            for r in &self.rows {
                out += &format!(
                    "{},{},dyngen_generated,{:.3},{:.3}\n",
                    r.robot, r.function, r.generated.median_ns, r.generated.min_ns
                );
                if let Some((name, tn, _)) = r.numeric {
                    let kind = if name.contains("dual") {
                        "dyngen_dual"
                    } else {
                        "dyngen_numeric"
                    };
                    out += &format!(
                        "{},{},{kind},{:.3},{:.3}\n",
                        r.robot, r.function, tn.median_ns, tn.min_ns
                    );
                }
            }
            std::fs::write(path, out).unwrap_or_else(|e| panic!("writing {path}: {e}"));
            eprintln!("wrote {path}");
        }
    }
}
