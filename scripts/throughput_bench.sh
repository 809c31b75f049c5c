#!/usr/bin/env bash
# Falsification throughput on the fast plant (issue 20): simulations per CPU
# second (per core) of `apverify falsify` on the control scenario, 50
# simulations of 2.5 s at 1 kHz, the whole process timed (start-up included),
# then the in-process benchmark over four mutants.
#
#   scripts/throughput_bench.sh [BUILD_DIR]
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
budget=50
/usr/bin/time -f "%U %S" -o "$out/time" "$build/bin/apverify" falsify \
  "$here/analysis/scenarios/mutants/ap_plus_control.yaml" --optimizer random --budget "$budget" \
  --plant fast --out "$out/falsify" --json > /dev/null
awk -v n="$budget" '{ printf "falsify, %d simulations: %.2f s CPU, %.1f simulations per CPU second\n", n, $1 + $2, n / ($1 + $2) }' "$out/time"
"$build/bin/falsify_bench" --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
