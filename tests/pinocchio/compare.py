#!/usr/bin/env python3
"""Joins dyngen's and Pinocchio's timings into Markdown tables, per robot.

Usage: compare.py DYNGEN.csv PINOCCHIO.csv

DYNGEN.csv is written by `cargo bench -p robots --bench dynamics -- --csv ...`,
PINOCCHIO.csv by `pinocchio_bench ... --csv ...`; both have the columns
robot,function,implementation,median_ns,min_ns (Pinocchio's adds `what`). The robot
column holds dyngen's robot name (Stanford, PandaUrdf); every robot of PINOCCHIO.csv
gets its own section, in the order of that file, with a header line naming it.
Ratios are dyngen's generated code over Pinocchio: below 1 means dyngen is faster.
Two tables per robot: medians over batches, and minima over batches (the best batch
of each, which a busy, shared machine disturbs least).

The derivative rows (inverse_dynamics_derivatives, inverse_dynamics_with_derivatives,
forward_dynamics_derivatives, gravity_derivative) show n/a where either CSV lacks them
(a dyngen benchmark without derivative rows, a Pinocchio build without code
generation); after the tables, dyngen's generated derivatives against its own
dual-number baseline (implementation `dyngen_dual`) where the benchmark has it.
"""

import csv
import sys

# (dyngen's function, Pinocchio's row name in its CSV, label, Pinocchio's call)
FUNCTIONS = [
    ("inverse_dynamics", "inverse_dynamics", "τ = M q̈ + C q̇ + g", "rnea"),
    ("mass_matrix", "mass_matrix", "M(q)", "crba"),
    ("gravity", "gravity", "g(q)", "computeGeneralizedGravity"),
    ("nonlinear_effects", "coriolis_vector + gravity", "C q̇ + g", "nonLinearEffects"),
    ("inverse_dynamics_derivatives", "inverse_dynamics_derivatives", "∂τ/∂q, ∂τ/∂q̇",
     "computeRNEADerivatives"),
    ("inverse_dynamics_with_derivatives", "inverse_dynamics_derivatives", "τ, ∂τ/∂q, ∂τ/∂q̇",
     "computeRNEADerivatives"),
    ("forward_dynamics_derivatives", "forward_dynamics_derivatives", "q̈, ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹",
     "computeABADerivatives"),
    ("gravity_derivative", "gravity_derivative", "∂g/∂q", "computeGeneralizedGravityDerivatives"),
]

# dyngen's derivative functions, for the lines against the dual-number baseline.
DERIVATIVES = [f for f, *_ in FUNCTIONS if "deriv" in f]


# dyngen's robot name -> (the header line's label, number of joints)
ROBOTS = {
    "Stanford": ("Stanford arm (Robotics Toolbox parameters; Pinocchio model from the DH table)", 6),
    "PandaUrdf": ("Franka Panda from tests/data/urdf/panda.urdf up to panda_joint7 (dyngen"
                  " `robots::PandaUrdf`; Pinocchio `urdf::buildModel` + `buildReducedModel`,"
                  " fingers locked at 0)", 7),
}


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def best(rows, function, implementation):
    """The fastest (by median) row of an implementation, e.g. crba LOCAL vs WORLD."""
    cands = [r for r in rows if r["function"] == function and r["implementation"] == implementation]
    return min(cands, key=lambda r: float(r["median_ns"])) if cands else None


def ns(row, key):
    return f"{float(row[key]):.1f}" if row else "n/a"


def ratio(a, b, key):
    if not a or not b:
        return "n/a"
    return f"{float(a[key]) / float(b[key]):.3f}"


def table(dyn, pin, key, notes):
    print("| quantity | Pinocchio | dyngen generated | dyngen::numeric | Pinocchio numeric"
          " | Pinocchio codegen (evalFunction) | Pinocchio codegen (raw C) | dyngen / Pin. numeric"
          " | dyngen / Pin. codegen | dyngen / Pin. codegen raw |")
    print("| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for function, pin_function, label, pin_name in FUNCTIONS:
        g = best(dyn, function, "dyngen_generated")
        n = best(dyn, function, "dyngen_numeric")
        pn = best(pin, pin_function, "pinocchio_numeric")
        pc = best(pin, pin_function, "pinocchio_codegen")
        pr = best(pin, pin_function, "pinocchio_codegen_raw")
        if pn is not None and pn.get("what"):
            name = pn["what"]
        else:
            name = pin_name
        print(f"| `{function}` ({label}) | {name} | {ns(g, key)} | {ns(n, key)} | {ns(pn, key)}"
              f" | {ns(pc, key)} | {ns(pr, key)} | {ratio(g, pn, key)} | {ratio(g, pc, key)}"
              f" | {ratio(g, pr, key)} |")
        if key == "median_ns":
            for side, row in (("dyngen generated", g), ("Pinocchio numeric", pn),
                              ("Pinocchio codegen", pc)):
                if row is None:
                    notes.setdefault(f"no {side} timing for", []).append(f"`{function}`")


def duals(dyn):
    """dyngen's generated derivatives against its dual-number baseline, where timed."""
    lines = []
    for function in DERIVATIVES:
        g = best(dyn, function, "dyngen_generated")
        d = best(dyn, function, "dyngen_dual")
        if d is None:
            continue
        lines.append(f"| `{function}` | {ns(g, 'median_ns')} | {ns(d, 'median_ns')}"
                     f" | {ratio(g, d, 'median_ns')} | {ns(g, 'min_ns')} | {ns(d, 'min_ns')}"
                     f" | {ratio(g, d, 'min_ns')} |")
    if not lines:
        return False
    print("dyngen's generated derivatives against dyngen's dual-number baseline"
          " (`dyngen_dual`), ns/call:")
    print()
    print("| function | generated (median) | dual (median) | generated / dual"
          " | generated (min) | dual (min) | generated / dual (min) |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: |")
    for line in lines:
        print(line)
    print()
    return True


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    dyn_all, pin_all = load(sys.argv[1]), load(sys.argv[2])
    robots = list(dict.fromkeys(r["robot"] for r in pin_all))
    if not robots:
        sys.exit(f"{sys.argv[2]}: no rows")
    for k, robot in enumerate(robots):
        if k:
            print()
        section(robot, [r for r in dyn_all if r["robot"] == robot],
                [r for r in pin_all if r["robot"] == robot])


def section(robot, dyn, pin):
    label, n = ROBOTS.get(robot, (robot, None))
    print(f"## {robot}: {label}")
    print()
    notes = {}
    if not dyn:
        notes[f"no dyngen rows for robot {robot} in the dyngen CSV"] = []
    print("Median ns/call over batches:")
    print()
    table(dyn, pin, "median_ns", notes)
    print()
    print("Minimum ns/call over batches (the best batch of each):")
    print()
    table(dyn, pin, "min_ns", notes)
    print()
    if not duals(dyn):
        notes["no dyngen_dual rows in the dyngen CSV (no dual-number baseline timed)"] = []
    print("Ratios below 1 mean dyngen's generated code is faster.")
    print("`nonlinear_effects` on dyngen's side is C q̇ + g in one generated program.")
    entries = f"all {n * n}" if n else "all N²"
    print(f"Pinocchio's crba fills the upper triangle only; dyngen's mass_matrix fills {entries} entries.")
    print("Derivatives: computeRNEADerivatives also gives τ and ∂τ/∂q̈ = M (upper triangle), so it"
          " stands against both `inverse_dynamics_derivatives` and"
          " `inverse_dynamics_with_derivatives`; CodeGenRNEADerivatives gives ∂τ/∂q, ∂τ/∂q̇, M"
          " (no τ). computeABADerivatives gives q̈, ∂q̈/∂q, ∂q̈/∂q̇, M⁻¹ like dyngen's"
          " `forward_dynamics_derivatives`; CodeGenABADerivatives the three matrices (no q̈)."
          " The gravity derivative's generator is ours (CodeGenBase subclass).")
    for note, functions in notes.items():
        print(f"Note: {note} {', '.join(functions)}.".replace(" .", "."))


if __name__ == "__main__":
    main()
