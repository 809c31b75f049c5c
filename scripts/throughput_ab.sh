#!/usr/bin/env bash
# Falsification throughput, one build against another in the same run
# (issue 20): for every scenario of the mutant suite, on the fast plant and on
# Simbody, `apverify falsify --optimizer random` of each build alternately
# (A B A B ..., one warm-up pair first; --keep-going, so that every run spends
# its whole budget), the CPU time (user + sys) of the whole process on one
# thread; then the AP+ control tick of simulation_bench
# (random states, and the states of a run in their order; a benchmark the old
# build lacks is skipped: build its simulation_bench from the new
# bench/simulation_bench.cc to compare). Prints per row the
# medians, simulations per CPU second and the median of the pair-by-pair
# ratios new/old (below 1: the new build is faster).
#
#   scripts/throughput_ab.sh OLD_BUILD_DIR NEW_BUILD_DIR [PAIRS]
#
# Environment: FAST_BUDGET (simulations per fast-plant run, default 50),
# SIMBODY_BUDGET (default 8), SCENARIOS (default every mutant), CPU (pin to
# this CPU with taskset, default none).
set -euo pipefail
if [ $# -lt 2 ]; then
  sed -n '2,16p' "$0" >&2
  exit 2
fi
here="$(cd "$(dirname "$0")/.." && pwd)"
old="$1"
new="$2"
pairs="${3:-5}"
for b in "$old" "$new"; do
  for exe in apverify simulation_bench; do
    [ -x "$b/bin/$exe" ] || { echo "throughput_ab: $b/bin/$exe is missing" >&2; exit 2; }
  done
done
fast_budget="${FAST_BUDGET:-50}"
simbody_budget="${SIMBODY_BUDGET:-8}"
pin=()
[ -n "${CPU:-}" ] && pin=(taskset -c "$CPU")
scenarios="${SCENARIOS:-$(ls "$here"/analysis/scenarios/mutants/*.yaml)}"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# CPU seconds of one falsify run of build $1 on scenario $2, plant $3, budget $4.
cpu_of() {
  "${pin[@]}" /usr/bin/time -f "%U %S" -o "$work/time" "$1/bin/apverify" falsify "$2" \
    --optimizer random --budget "$4" --plant "$3" --keep-going --threads 1 --out "$work/out" \
    --json \
    > /dev/null 2> "$work/err" || {
    # exit 1 (a violation found) and 3 (runs that failed numerically) are
    # results; 2 is bad input
    rc=$?
    [ "$rc" -eq 1 ] || [ "$rc" -eq 3 ] || { cat "$work/err" >&2; exit 2; }
  }
  # (time writes "Command exited with non-zero status 1" above the figures)
  tail -n 1 "$work/time" | awk '{ printf "%.4f\n", $1 + $2 }'
}

# Median of the numbers on stdin.
median() { sort -g | awk '{ v[NR] = $1 } END { if (NR % 2) print v[(NR + 1) / 2]; else print (v[NR / 2] + v[NR / 2 + 1]) / 2 }'; }

report() {  # name, per-run unit count, old times file, new times file
  local mo mn mr
  mo=$(median < "$3")
  mn=$(median < "$4")
  mr=$(paste "$3" "$4" | awk '{ print $2 / $1 }' | median)
  awk -v name="$1" -v n="$2" -v mo="$mo" -v mn="$mn" -v mr="$mr" 'BEGIN {
    if (n > 0) printf "%-44s %9.3f %9.3f %8.1f %8.1f %7.3f\n", name, mo, mn, n / mo, n / mn, mr;
    else printf "%-44s %9.3f %9.3f %8s %8s %7.3f\n", name, mo, mn, "-", "-", mr }'
}

printf "%-44s %9s %9s %8s %8s %7s\n" "row (${pairs} pairs)" "old" "new" "old/s" "new/s" "new/old"
for scenario in $scenarios; do
  for plant in fast scenario; do  # scenario: the scenario's own plant, Simbody
    budget=$fast_budget
    [ "$plant" = scenario ] && budget=$simbody_budget
    : > "$work/a"
    : > "$work/b"
    cpu_of "$old" "$scenario" "$plant" "$budget" > /dev/null  # warm-up
    cpu_of "$new" "$scenario" "$plant" "$budget" > /dev/null
    for _ in $(seq "$pairs"); do
      cpu_of "$old" "$scenario" "$plant" "$budget" >> "$work/a"
      cpu_of "$new" "$scenario" "$plant" "$budget" >> "$work/b"
    done
    name=$plant
    [ "$plant" = scenario ] && name=simbody
    report "$(basename "$scenario" .yaml), $name, CPU s per $budget" "$budget" "$work/a" "$work/b"
  done
done

# The tick [us], from Google Benchmark's CSV (cpu_time in ns).
tick_of() {
  "${pin[@]}" "$1/bin/simulation_bench" --benchmark_filter="^$2\$" --benchmark_format=csv \
    --benchmark_min_time=0.5 2> /dev/null | awk -F, -v b="\"$2\"" '$1 == b { printf "%.4f\n", $4 / 1000 }'
}
for bm in BM_TickApPlus BM_TickApPlusAlongRun; do
  : > "$work/a"
  : > "$work/b"
  for _ in $(seq "$pairs"); do
    tick_of "$old" "$bm" >> "$work/a"
    tick_of "$new" "$bm" >> "$work/b"
  done
  if [ ! -s "$work/a" ] || [ ! -s "$work/b" ]; then
    echo "$bm: not in both builds"
    continue
  fi
  report "$bm, us per tick" 0 "$work/a" "$work/b"
done
