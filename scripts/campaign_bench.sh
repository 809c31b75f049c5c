#!/usr/bin/env bash
# The falsification benchmark (ARCH-COMP protocol): every mutant of
# analysis/scenarios/mutants falsified 10 times with a budget of 300
# simulations, by the best NLopt configuration and by uniform random search,
# and the correct AP+ (the control case) searched 10 x 300 by both; writes
# OUT/{nlopt,random}/ (campaign.csv, summary.json, counterexamples) and
# OUT/table.md.
#
#   scripts/campaign_bench.sh [BUILD_DIR] [OUT] [RUNS] [BUDGET]
#
# The two searches run as two processes at once (one thread each); set
# PARALLEL=0 to run them one after the other, ONLY=nlopt or ONLY=random to
# run one of them, ONLY=table to rewrite the table from existing results.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
out="${2:-$here/out/campaign_bench}"
runs="${3:-10}"
budget="${4:-300}"
bin="$build/bin/apverify"
[ -x "$bin" ] || { echo "error: $bin not found (build the apverify target first)" >&2; exit 2; }
command -v jq >/dev/null || { echo "error: jq is needed to write the table" >&2; exit 2; }
suite="$here/analysis/scenarios/mutants"
mkdir -p "$out"
# The NLopt configuration: Nelder-Mead from the best of 5 uniform samples,
# initial simplex step 0.25 of each coordinate's range, restarted (5 fresh
# samples, a new start) after 25 simulations.
common=(--runs "$runs" --budget "$budget" --seed 1 --control-points 3 --interpolation linear
        --effort-fraction 0.5)
nlopt=(--optimizer neldermead --init-samples 5 --restart-after 25 --initial-step 0.25)
random=(--optimizer random)
start=$(date +%s)
if [ "${ONLY:-}" = nlopt ]; then
  "$bin" campaign "$suite" "${common[@]}" "${nlopt[@]}" --out "$out/nlopt" > "$out/nlopt.log" 2> "$out/nlopt.err"
elif [ "${ONLY:-}" = random ]; then
  "$bin" campaign "$suite" "${common[@]}" "${random[@]}" --out "$out/random" > "$out/random.log" 2> "$out/random.err"
elif [ "${ONLY:-}" = table ]; then
  :
elif [ "${PARALLEL:-1}" = 1 ]; then
  "$bin" campaign "$suite" "${common[@]}" "${nlopt[@]}" --out "$out/nlopt" > "$out/nlopt.log" 2> "$out/nlopt.err" &
  p1=$!
  "$bin" campaign "$suite" "${common[@]}" "${random[@]}" --out "$out/random" > "$out/random.log" 2> "$out/random.err" &
  p2=$!
  wait "$p1"; wait "$p2"
else
  "$bin" campaign "$suite" "${common[@]}" "${nlopt[@]}" --out "$out/nlopt" > "$out/nlopt.log" 2> "$out/nlopt.err"
  "$bin" campaign "$suite" "${common[@]}" "${random[@]}" --out "$out/random" > "$out/random.log" 2> "$out/random.err"
fi
wall=$(( $(date +%s) - start ))

# One row per scenario: rate, mean and median simulations to falsify (of the
# falsified runs), classes, best rho; the bound from random search's samples.
{
  echo "| scenario | NLopt falsified | NLopt mean / median sims | random falsified | random mean / median sims | median ratio random/NLopt | classes (NLopt) | best rho (NLopt / random) |"
  echo "|---|---:|---:|---:|---:|---:|---|---:|"
  for name in $(jq -r '.scenarios | keys[]' "$out/nlopt/summary.json"); do
    n=$(jq -c --arg s "$name" '.scenarios[$s]' "$out/nlopt/summary.json")
    r=$(jq -c --arg s "$name" '.scenarios[$s]' "$out/random/summary.json")
    fmt='def f: if . == null then "-" else (. * 10 | round / 10 | tostring) end;'
    nf=$(jq -r '"\(.falsified_runs)/'"$runs"'"' <<<"$n")
    rf=$(jq -r '"\(.falsified_runs)/'"$runs"'"' <<<"$r")
    nm=$(jq -r "$fmt"' "\(.mean_simulations | f) / \(.median_simulations | f)"' <<<"$n")
    rm=$(jq -r "$fmt"' "\(.mean_simulations | f) / \(.median_simulations | f)"' <<<"$r")
    ratio=$(jq -rn --argjson a "$(jq '.median_simulations' <<<"$r")" --argjson b "$(jq '.median_simulations' <<<"$n")" \
      'if $a == null or $b == null then "-" else ($a / $b * 10 | round / 10 | tostring) end')
    cls=$(jq -r '.classifications | to_entries | map("\(.key) \(.value)") | join(", ") | if . == "" then "none" else . end' <<<"$n")
    br=$(jq -r '"\(.best_robustness * 10000 | round / 10000) / "' <<<"$n")$(jq -r '"\(.best_robustness * 10000 | round / 10000)"' <<<"$r")
    echo "| $name | $nf | $nm | $rf | $rm | $ratio | $cls | $br |"
  done
  echo
  for name in $(jq -r '.scenarios | to_entries[] | select(.value.falsified_runs == 0) | .key' "$out/random/summary.json"); do
    jq -r --arg s "$name" '.scenarios[$s] | "\($s): no violation in \(.uniform_samples) uniform samples; Clopper-Pearson 95% upper bound on the violation probability \(.clopper_pearson_upper_95)"' "$out/random/summary.json"
  done
  echo
  echo "runs $runs, budget $budget, seed 1, K = 3 linear, effort fraction 0.5; NLopt: ${nlopt[*]}; wall time ${wall} s"
} > "$out/table.md"
cat "$out/table.md"
