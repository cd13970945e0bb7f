#!/usr/bin/env bash
# dyngen side by side with Pinocchio (numeric and CppADCodeGen code generation; the
# dynamics and their derivatives) on the Stanford arm with the Robotics Toolbox
# parameters, and on the Franka Panda built from tests/data/urdf/panda.urdf on both
# sides. Not part of CI; nothing in the product depends on it. See README.md beside
# this file.
#
#   bash tests/pinocchio/run.sh                  # Stanford arm, full timing
#   bash tests/pinocchio/run.sh --quick          # quick timing (also DYNGEN_BENCH_QUICK=1)
#   bash tests/pinocchio/run.sh --robot Panda    # the Panda from its URDF
#   bash tests/pinocchio/run.sh --robot all      # both, one table each
#
# Environment:
#   DYNGEN_PIN_VENV   the Python venv to create/reuse   (default /tmp/dyngen-pinocchio-venv)
#   DYNGEN_PIN_WORK   build and output directory        (default /tmp/dyngen-pinocchio)
#   DYNGEN_PIN_PACKAGES  what pip installs (default "pin cmeel-eigen cmeel-cppad
#                     cmeel-cppadcodegen cmeel-urdfdom-headers")
#   PYTHON            the Python that creates the venv  (default python3)
#   CXX               the C++ compiler                  (default g++)
#   PIN_CG_FLAGS      flags for the generated C code    (default "-O3 -march=native")
#   DYNGEN_PIN_RUSTFLAGS  RUSTFLAGS for dyngen's benchmark (default "-C target-cpu=native")
set -euo pipefail

HERE="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$HERE/../.." && pwd)"
VENV="${DYNGEN_PIN_VENV:-/tmp/dyngen-pinocchio-venv}"
WORK="${DYNGEN_PIN_WORK:-/tmp/dyngen-pinocchio}"
PACKAGES="${DYNGEN_PIN_PACKAGES:-pin cmeel-eigen cmeel-cppad cmeel-cppadcodegen cmeel-urdfdom-headers}"
PY="${PYTHON:-python3}"
CXX="${CXX:-g++}"

QUICK=()
[[ "${DYNGEN_BENCH_QUICK:-0}" != "0" ]] && QUICK=(--quick)
ROBOT_ARG=Stanford
while [[ $# -gt 0 ]]; do
    case "$1" in
        --quick) QUICK=(--quick) ;;
        --robot) ROBOT_ARG="${2:?--robot needs Stanford, Panda or all}"; shift ;;
        --robot=*) ROBOT_ARG="${1#--robot=}" ;;
        *) echo "usage: $0 [--robot Stanford|Panda|all] [--quick]" >&2; exit 2 ;;
    esac
    shift
done
# dyngen's robot names (robots::Stanford, robots::PandaUrdf): the states example's and
# the benchmark's --robot, and the robot column of both CSV files.
case "${ROBOT_ARG,,}" in
    stanford) ROBOTS=(Stanford) ;;
    panda | pandaurdf) ROBOTS=(PandaUrdf) ;;
    all) ROBOTS=(Stanford PandaUrdf) ;;
    *) echo "--robot: Stanford, Panda or all, not $ROBOT_ARG" >&2; exit 2 ;;
esac
PANDA_URDF="$(cd "$(dirname "$0")/../data/urdf" && pwd)/panda.urdf"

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
say "building $WORK/pinocchio_bench (takes a few minutes the first time)"
mkdir -p "$WORK"
FLAGS=(-std=c++17 -O3 -march=native -DNDEBUG -Wno-deprecated-declarations
    -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
    -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
    -I"$PREFIX/include" -I"$PREFIX/include/eigen3")
[[ "$CODEGEN" == 1 ]] || FLAGS+=(-DDYNGEN_NO_CODEGEN)
LIBS=(-L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -ldl)
CMD="$CXX ${FLAGS[*]} $HERE/pinocchio_bench.cpp -o $WORK/pinocchio_bench ${LIBS[*]}"
if [[ ! -x "$WORK/pinocchio_bench" || "$HERE/pinocchio_bench.cpp" -nt "$WORK/pinocchio_bench" \
      || "$(cat "$WORK/build-command" 2>/dev/null)" != "$CMD" ]]; then
    echo "$CMD"
    "$CXX" "${FLAGS[@]}" "$HERE/pinocchio_bench.cpp" -o "$WORK/pinocchio_bench" "${LIBS[@]}"
    echo "$CMD" > "$WORK/build-command"
else
    echo "up to date"
fi

# 2b. The Panda's URDF helper: pinocchio::urdf::buildModel + buildReducedModel, linked
#     against the wheel's libpinocchio_parsers.so and compiled with the wheel's flags
#     (no -march: that library fills the Model itself, so the layouts must agree; see
#     pinocchio_urdf_model.cpp). pinocchio_bench runs it and rebuilds the model from
#     its exact text output.
if [[ " ${ROBOTS[*]} " == *" PandaUrdf "* ]]; then
    say "building $WORK/pinocchio_urdf_model (the URDF parser helper)"
    for f in include/urdfdom_headers/urdf_model/model.h include/pinocchio/parsers/urdf.hpp \
             lib/libpinocchio_parsers.so; do
        if [[ ! -e "$PREFIX/$f" ]]; then
            echo "error: $PREFIX/$f not found (pip install cmeel-urdfdom-headers for the first)" >&2
            exit 1
        fi
    done
    UFLAGS=(-std=c++17 -O2 -DNDEBUG -Wno-deprecated-declarations
        -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
        -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12
        -I"$PREFIX/include" -I"$PREFIX/include/eigen3" -I"$PREFIX/include/urdfdom_headers")
    ULIBS=(-L"$PREFIX/lib" -Wl,-rpath,"$PREFIX/lib" -lpinocchio_parsers)
    UCMD="$CXX ${UFLAGS[*]} $HERE/pinocchio_urdf_model.cpp -o $WORK/pinocchio_urdf_model ${ULIBS[*]}"
    if [[ ! -x "$WORK/pinocchio_urdf_model" \
          || "$HERE/pinocchio_urdf_model.cpp" -nt "$WORK/pinocchio_urdf_model" \
          || "$(cat "$WORK/build-command-urdf" 2>/dev/null)" != "$UCMD" ]]; then
        echo "$UCMD"
        "$CXX" "${UFLAGS[@]}" "$HERE/pinocchio_urdf_model.cpp" -o "$WORK/pinocchio_urdf_model" "${ULIBS[@]}"
        echo "$UCMD" > "$WORK/build-command-urdf"
    else
        echo "up to date"
    fi
fi

HOST="$(rustc -vV | sed -n 's/^host: //p')"
for R in "${ROBOTS[@]}"; do
    if [[ "$R" == PandaUrdf ]]; then
        PIN_ROBOT=(--robot panda --urdf "$PANDA_URDF" --last-joint panda_joint7)
    else
        PIN_ROBOT=(--robot stanford)
    fi

    # 3. dyngen's states and generated values.
    say "dyngen ($R): states and generated tau, M, g, C qd and their derivatives"
    cd "$ROOT"
    cargo run --release -q -p dyngen-tools --bin pinocchio_states -- --robot "$R" "$WORK/states-$R.csv"

    # 4. Pinocchio: check against dyngen, then time (the generated libraries land in
    #    $WORK, named cg_<function>_eval_<model name>: stanford, panda).
    say "Pinocchio ($R)"
    (cd "$WORK" && ./pinocchio_bench "states-$R.csv" "${PIN_ROBOT[@]}" --csv "pinocchio-$R.csv" "${QUICK[@]}")

    # 5. dyngen's benchmark on the same 64 states, for this CPU like Pinocchio's
    #    -march=native (DYNGEN_PIN_RUSTFLAGS; an explicit --target keeps the flags off the
    #    macro's host build, so Symbolica is not rebuilt). --robot matches names that
    #    contain it: Stanford and PandaUrdf each match one robot.
    say "dyngen benchmark ($R)"
    RUSTFLAGS="${DYNGEN_PIN_RUSTFLAGS--C target-cpu=native}" \
        cargo bench -q --target "$HOST" -p robots --bench dynamics -- \
        --robot "$R" --csv "$WORK/dyngen-$R.csv" "${QUICK[@]}"
done

# 6. Side by side: the per-robot CSV files joined (one header), one table per robot.
for side in dyngen pinocchio; do
    first=1
    for R in "${ROBOTS[@]}"; do
        if [[ $first == 1 ]]; then cat "$WORK/$side-$R.csv"; first=0; else tail -n +2 "$WORK/$side-$R.csv"; fi
    done > "$WORK/$side.csv"
done
say "dyngen vs Pinocchio (${ROBOTS[*]}), ns/call"
echo "load average now: $(cut -d' ' -f1-3 /proc/loadavg)"
"$VENV/bin/python" "$HERE/compare.py" "$WORK/dyngen.csv" "$WORK/pinocchio.csv" | tee "$WORK/comparison.md"
echo
echo "(also in $WORK/comparison.md)"
