#!/usr/bin/env bash
# Instructions per call (callgrind) of the generated Stanford functions, sin/cos
# included: the difference between 100000 calls and none, divided by 100000.
# Needs valgrind. Not part of CI.
set -euo pipefail
cd "$(dirname "$0")/../.."
cargo build --release -q -p robots --example instructions
bin=target/release/examples/instructions
calls=100000
total() {
    valgrind --tool=callgrind --callgrind-out-file=/dev/null "$bin" "$1" "$2" 2>&1 \
        | sed -n 's/.*Collected : *\([0-9]*\).*/\1/p'
}
echo "| function | instructions per call |"
echo "| --- | ---: |"
for f in inverse_dynamics mass_matrix gravity coriolis_vector sin_cos; do
    base=$(total "$f" 0)
    full=$(total "$f" "$calls")
    echo "| \`$f\` | $(( (full - base) / calls )) |"
done
