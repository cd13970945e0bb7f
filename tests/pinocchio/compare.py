#!/usr/bin/env python3
"""Joins dyngen's and Pinocchio's timings of the Stanford arm into one Markdown table.

Usage: compare.py DYNGEN.csv PINOCCHIO.csv

DYNGEN.csv is written by `cargo bench -p robots --bench dynamics -- --csv ...`,
PINOCCHIO.csv by `stanford_pinocchio ... --csv ...`; both have the columns
robot,function,implementation,median_ns,min_ns (Pinocchio's adds `what`).
Ratios are dyngen's generated code over Pinocchio: below 1 means dyngen is faster.
Two tables: medians over batches, and minima over batches (the best batch of each,
which a busy, shared machine disturbs least).
"""

import csv
import sys

# (dyngen's function, Pinocchio's row name in its CSV, label, Pinocchio's call)
FUNCTIONS = [
    ("inverse_dynamics", "inverse_dynamics", "τ = M q̈ + C q̇ + g", "rnea"),
    ("mass_matrix", "mass_matrix", "M(q)", "crba"),
    ("gravity", "gravity", "g(q)", "computeGeneralizedGravity"),
    ("nonlinear_effects", "coriolis_vector + gravity", "C q̇ + g", "nonLinearEffects"),
]


def load(path):
    with open(path, newline="") as f:
        return [r for r in csv.DictReader(f) if r["robot"] == "Stanford"]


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
        if pc is None and key == "median_ns":
            notes.append(f"no Pinocchio codegen timing for {function}")


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    dyn, pin = load(sys.argv[1]), load(sys.argv[2])
    notes = []
    print("Median ns/call over batches:")
    print()
    table(dyn, pin, "median_ns", notes)
    print()
    print("Minimum ns/call over batches (the best batch of each):")
    print()
    table(dyn, pin, "min_ns", notes)
    print()
    print("Ratios below 1 mean dyngen's generated code is faster.")
    print("`nonlinear_effects` on dyngen's side is C q̇ + g in one generated program.")
    print("Pinocchio's crba fills the upper triangle only; dyngen's mass_matrix fills all 36 entries.")
    for note in notes:
        print(f"Note: {note}.")


if __name__ == "__main__":
    main()
