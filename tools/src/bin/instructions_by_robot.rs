//! Instructions per loop iteration of a generated function of any robot, for callgrind
//! (the difference of a run with `calls` calls and one with none, divided by `calls`):
//!
//! ```sh
//! cargo build --release -p dyngen-tools --bin instructions_by_robot
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/instructions_by_robot Ur5Urdf inverse_dynamics 100000
//! ```
//!
//! Used to compare the URDF arms with the same arms' DH models (BENCHMARKS.md); the
//! states are a fixed ring of 64, the same for every robot of a size.

use dyngen::nalgebra::SVector;
use dyngen::test_kit::SplitMix64;
use dyngen::Dynamics;
use std::hint::black_box;

fn run<R: Dynamics<N, K>, const N: usize, const K: usize>(
    params: &R::Params,
    function: &str,
    calls: usize,
) -> f64 {
    type V<const N: usize> = SVector<f64, N>;
    let a = R::coefficients(params);
    let mut rng = SplitMix64(1);
    let states: Vec<(V<N>, V<N>, V<N>)> = (0..64)
        .map(|_| {
            let q = V::<N>::from_fn(|_, _| rng.uniform(-3.0, 3.0));
            let qd = V::<N>::from_fn(|_, _| rng.uniform(-2.0, 2.0));
            let qdd = V::<N>::from_fn(|_, _| rng.uniform(-5.0, 5.0));
            (q, qd, qdd)
        })
        .collect();
    let mut sink = 0.0;
    for i in 0..calls {
        let (q, qd, qdd) = black_box(&states[i % 64]);
        let a = black_box(&a);
        sink += match function {
            "inverse_dynamics" => escape(R::inverse_dynamics(q, qd, qdd, a))[0],
            "mass_matrix" => escape(R::mass_matrix(q, a))[(0, 0)],
            "gravity" => escape(R::gravity(q, a))[0],
            "coriolis_vector" => escape(R::coriolis_vector(q, qd, a))[0],
            other => {
                eprintln!("unknown function {other}");
                std::process::exit(2);
            }
        };
    }
    sink
}

#[inline(always)]
fn escape<O>(o: O) -> O {
    black_box(&o);
    o
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(robot), Some(function), Some(calls)) = (args.get(1), args.get(2), args.get(3)) else {
        eprintln!("usage: instructions_by_robot <robot> <function> <calls>");
        std::process::exit(2);
    };
    let calls: usize = calls.parse().expect("a number of calls");
    use robots::*;
    let f = function.as_str();
    let sink = match robot.as_str() {
        "Ur5" => run::<Ur5, 6, { Ur5::K }>(&ur5::rtb_params(), f, calls),
        "Ur5Urdf" => run::<Ur5Urdf, 6, { Ur5Urdf::K }>(&Ur5UrdfParams::default(), f, calls),
        "Panda" => run::<Panda, 7, { Panda::K }>(&panda::rtb_params(), f, calls),
        "PandaUrdf" => run::<PandaUrdf, 7, { PandaUrdf::K }>(&PandaUrdfParams::default(), f, calls),
        "Z1" => run::<Z1, 6, { Z1::K }>(&Z1Params::default(), f, calls),
        other => {
            eprintln!("unknown robot {other}: Ur5, Ur5Urdf, Panda, PandaUrdf or Z1");
            std::process::exit(2);
        }
    };
    black_box(sink);
}
