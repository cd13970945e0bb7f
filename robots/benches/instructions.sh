#!/usr/bin/env bash
# Instructions per call (callgrind) of the generated Stanford functions, sin/cos
# included: inside the call alone, and per iteration of the calling loop.
# Needs valgrind. Not part of CI.
set -euo pipefail
cd "$(dirname "$0")/../.."
# DYNGEN_INSTR_RUSTFLAGS="-C target-cpu=x86-64-v3" measures an AVX2 build (valgrind
# 3.19 has no AVX-512, so not target-cpu=native on such a CPU).
if [[ -n "${DYNGEN_INSTR_RUSTFLAGS:-}" ]]; then
    host="$(rustc -vV | sed -n 's/^host: //p')"
    RUSTFLAGS="$DYNGEN_INSTR_RUSTFLAGS" cargo build --release -q --target "$host" -p dyngen-tools --bin instructions
    bin="target/$host/release/instructions"
else
    cargo build --release -q -p dyngen-tools --bin instructions
    bin=target/release/instructions
fi
calls=100000
total() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$@" 2>&1 \
        | sed -n 's/.*Collected : *\([0-9]*\).*/\1/p'
}
# Two figures per function: the instructions inside the (never inlined) call alone,
# counted with callgrind's --toggle-collect, and a whole loop iteration (the call,
# the choice of function by name, the escape of the result), the difference of
# 100000 calls and none.
echo "| function | instructions per call | per loop iteration |"
echo "| --- | ---: | ---: |"
for f in inverse_dynamics mass_matrix gravity coriolis_vector forward_dynamics sin_cos; do
    inside=$(total --toggle-collect="instructions::measured::$f" "$bin" "$f" "$calls")
    base=$(total "$bin" "$f" 0)
    full=$(total "$bin" "$f" "$calls")
    echo "| \`$f\` | $(( inside / calls )) | $(( (full - base) / calls )) |"
done
