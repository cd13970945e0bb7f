//! Instructions per call of the generated Stanford functions, for callgrind:
//!
//! ```sh
//! cargo build --release -p dyngen-tools --bin instructions
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null --toggle-collect='instructions::measured::inverse_dynamics' target/release/instructions inverse_dynamics 100000
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/instructions inverse_dynamics 0
//! valgrind --tool=callgrind --callgrind-out-file=/dev/null target/release/instructions inverse_dynamics 100000
//! ```
//!
//! The first total ("Collected : …") divided by the number of calls is the cost of one
//! call alone (sin/cos included); the difference of the other two, divided by the
//! number of calls, is the cost of one iteration of the loop around it.
//! `robots/benches/instructions.sh` does this for every function. The states are a
//! fixed ring of 64, as in the benchmark.

use dyngen::nalgebra::SVector;
use dyngen::test_kit::SplitMix64;
use robots::stanford::{rtb_params, Stanford};
use std::hint::black_box;

type V = SVector<f64, 6>;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(function), Some(calls)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: instructions <function> <calls>");
        std::process::exit(2);
    };
    let calls: usize = calls.parse().expect("a number of calls");
    let a = Stanford::coefficients(&rtb_params());
    // A seeded ring of states, the same in both runs.
    let mut rng = SplitMix64(1);
    let states: Vec<(V, V, V)> = (0..64)
        .map(|_| {
            let q = V::from_fn(|_, _| rng.uniform(-3.0, 3.0));
            let qd = V::from_fn(|_, _| rng.uniform(-2.0, 2.0));
            let qdd = V::from_fn(|_, _| rng.uniform(-5.0, 5.0));
            (q, qd, qdd)
        })
        .collect();
    let mut sink = 0.0;
    for i in 0..calls {
        let (q, qd, qdd) = black_box(&states[i % 64]);
        // Every output escapes (`escape`), so that nothing of a call is dead code.
        sink += match function.as_str() {
            "inverse_dynamics" => escape(measured::inverse_dynamics(q, qd, qdd, &a))[0],
            "mass_matrix" => escape(measured::mass_matrix(q, &a))[(0, 0)],
            "gravity" => escape(measured::gravity(q, &a))[1],
            "coriolis_vector" => escape(measured::coriolis_vector(q, qd, &a))[0],
            "forward_dynamics" => match measured::forward_dynamics(q, qd, qd, &a) {
                Ok(v) => escape(v)[0],
                Err(_) => 0.0,
            },
            "sin_cos" => escape(measured::sin_cos(q[0])).0,
            other => {
                eprintln!("unknown function {other}");
                std::process::exit(2);
            }
        };
    }
    black_box(sink);
}

/// The whole result escapes where the call wrote it, by reference (as the benchmark's
/// loop): `black_box(result)` by value made LLVM `memcpy` M into `black_box`'s slot.
#[inline(always)]
fn escape<O>(o: O) -> O {
    black_box(&o);
    o
}

/// Each measured function behind a call that is never inlined, so that callgrind can
/// count the instructions inside it alone (`--toggle-collect=measured::*`): the
/// loop, the choice of function by name and the escape stay outside. The results are
/// returned through the caller's slot, as from any out-of-line call.
mod measured {
    use super::V;
    use dyngen::nalgebra::{SMatrix, SVector};
    use robots::stanford::Stanford;

    type A = SVector<f64, 46>;

    #[inline(never)]
    pub fn inverse_dynamics(q: &V, qd: &V, qdd: &V, a: &A) -> V {
        Stanford::inverse_dynamics(q, qd, qdd, a)
    }
    #[inline(never)]
    pub fn mass_matrix(q: &V, a: &A) -> SMatrix<f64, 6, 6> {
        Stanford::mass_matrix(q, a)
    }
    #[inline(never)]
    pub fn gravity(q: &V, a: &A) -> V {
        Stanford::gravity(q, a)
    }
    #[inline(never)]
    pub fn coriolis_vector(q: &V, qd: &V, a: &A) -> V {
        Stanford::coriolis_vector(q, qd, a)
    }
    #[inline(never)]
    pub fn forward_dynamics(
        q: &V,
        qd: &V,
        tau: &V,
        a: &A,
    ) -> Result<V, dyngen::NotPositiveDefinite> {
        Stanford::forward_dynamics(q, qd, tau, a)
    }
    #[inline(never)]
    pub fn sin_cos(x: f64) -> (f64, f64) {
        dyngen::trig::sin_cos(x)
    }
}
