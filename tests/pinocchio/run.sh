#!/usr/bin/env bash
# dyngen side by side with Pinocchio (numeric and CppADCodeGen code generation; the
# dynamics and their derivatives) on the Stanford arm with the Robotics Toolbox
# parameters. Not part of CI; nothing in the product depends on it. See README.md
# beside this file.
#
#   bash tests/pinocchio/run.sh            # full timing
#   bash tests/pinocchio/run.sh --quick    # quick timing (also DYNGEN_BENCH_QUICK=1)
#
# Environment:
#   DYNGEN_PIN_VENV   the Python venv to create/reuse   (default /tmp/dyngen-pinocchio-venv)
#   DYNGEN_PIN_WORK   build and output directory        (default /tmp/dyngen-pinocchio)
#   DYNGEN_PIN_PACKAGES  what pip installs (default "pin cmeel-eigen cmeel-cppad cmeel-cppadcodegen")
#   PYTHON            the Python that creates the venv  (default python3)
#   CXX               the C++ compiler                  (default g++)
#   PIN_CG_FLAGS      flags for the generated C code    (default "-O3 -march=native")
#   DYNGEN_PIN_RUSTFLAGS  RUSTFLAGS for dyngen's benchmark (default "-C target-cpu=native")
set -euo pipefail

HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
VENV="${DYNGEN_PIN_VENV:-/tmp/dyngen-pinocchio-venv}"
WORK="${DYNGEN_PIN_WORK:-/tmp/dyngen-pinocchio}"
PACKAGES="${DYNGEN_PIN_PACKAGES:-pin cmeel-eigen cmeel-cppad cmeel-cppadcodegen}"
PY="${PYTHON:-python3}"
CXX="${CXX:-g++}"

QUICK=()
if [[ "${1:-}" == "--quick" || "${DYNGEN_BENCH_QUICK:-0}" != "0" ]]; then
    QUICK=(--quick)
fi

say() { printf '\n== %s\n' "$*"; }

say "machine"
echo "nproc: $(nproc)"
echo "CPU: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//')"
echo "load average: $(cut -d' ' -f1-3 /proc/loadavg)"
"$CXX" --version | head -n1
rustc --version

# 1. The venv with Pinocchio's wheels (C++ headers and shared libraries included).
say "Python venv $VENV"
if [[ ! -x "$VENV/bin/python" ]]; then
    "$PY" -m venv "$VENV"
fi
# shellcheck disable=SC2086
"$VENV/bin/python" -m pip install -q --disable-pip-version-check $PACKAGES
"$VENV/bin/python" -m pip list --disable-pip-version-check 2>/dev/null \
    | grep -Ei '^(pin|libpinocchio|cmeel-eigen|cmeel-cppad|cmeel-cppadcodegen|cmeel-boost) ' || true

SITE="$("$VENV/bin/python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
PREFIX="$SITE/cmeel.prefix"
for f in include/pinocchio/algorithm/rnea.hpp include/eigen3/Eigen/Core lib/libpinocchio_default.so; do
    if [[ ! -e "$PREFIX/$f" ]]; then
        echo "error: $PREFIX/$f not found: the wheels' layout is not the expected one" >&2
        exit 1
    fi
done
CODEGEN=1
for f in include/pinocchio/codegen/cppadcg-algo.hpp include/cppad/cg.hpp; do
    if [[ ! -e "$PREFIX/$f" ]]; then
        echo "warning: $PREFIX/$f not found: building without code generation" >&2
        CODEGEN=0
    fi
done

# 2. The C++ program: header-only Pinocchio, compiled for this CPU.
say "building $WORK/stanford_pinocchio (takes a few minutes the first time)"
mkdir -p "$WORK"
FLAGS=(-std=c++17 -O3 -march=native -DNDEBUG -Wno-deprecated-declarations
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
    -I"$PREFIX/include" -I"$PREFIX/include/eigen3")
[[ "$CODEGEN" == 1 ]] || FLAGS+=(-DDYNGEN_NO_CODEGEN)
LIBS=(-L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -ldl)
CMD="$CXX ${FLAGS[*]} $HERE/stanford_pinocchio.cpp -o $WORK/stanford_pinocchio ${LIBS[*]}"
if [[ ! -x "$WORK/stanford_pinocchio" || "$HERE/stanford_pinocchio.cpp" -nt "$WORK/stanford_pinocchio" \
      || "$(cat "$WORK/build-command" 2>/dev/null)" != "$CMD" ]]; then
    echo "$CMD"
    "$CXX" "${FLAGS[@]}" "$HERE/stanford_pinocchio.cpp" -o "$WORK/stanford_pinocchio" "${LIBS[@]}"
    echo "$CMD" > "$WORK/build-command"
else
    echo "up to date"
fi

# 3. dyngen's states and generated values.
say "dyngen: states and generated tau, M, g, C qd and their derivatives"
cd "$ROOT"
cargo run --release -q -p robots --example pinocchio_states -- "$WORK/states.csv"

# 4. Pinocchio: check against dyngen, then time (the generated libraries land in $WORK).
say "Pinocchio"
(cd "$WORK" && ./stanford_pinocchio states.csv --csv pinocchio.csv "${QUICK[@]}")

# 5. dyngen's benchmark on the same 64 states, for this CPU like Pinocchio's
#    -march=native (DYNGEN_PIN_RUSTFLAGS; an explicit --target keeps the flags off the
#    macro's host build, so Symbolica is not rebuilt).
say "dyngen benchmark (Stanford)"
HOST="$(rustc -vV | sed -n 's/^host: //p')"
RUSTFLAGS="${DYNGEN_PIN_RUSTFLAGS--C target-cpu=native}" \
    cargo bench -q --target "$HOST" -p robots --bench dynamics -- \
    --robot Stanford --csv "$WORK/dyngen.csv" "${QUICK[@]}"

# 6. Side by side.
say "dyngen vs Pinocchio, Stanford arm, median ns/call"
"$VENV/bin/python" "$HERE/compare.py" "$WORK/dyngen.csv" "$WORK/pinocchio.csv" | tee "$WORK/comparison.md"
echo
echo "(also in $WORK/comparison.md)"
