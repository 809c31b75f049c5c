#!/usr/bin/env bash
# The falsification benchmark (ARCH-COMP protocol): every mutant of
# analysis/scenarios/mutants falsified 10 times with a budget of 300
# simulations, by the best NLopt configuration and by uniform random search,
# and the correct AP+ (the control case) searched 10 x 300 by both; writes
# OUT/{nlopt,random}/ (campaign.csv, summary.json, counterexamples) and
# OUT/table.md.
#
#   [SEED=1] [PLANT=fast|scenario] scripts/campaign_bench.sh [BUILD_DIR] [OUT] [RUNS] [BUDGET]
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
# Both searches run on the fast plant (the same model, checked against
# Simbody; counterexamples replay on Simbody). PLANT=scenario runs them on
# each scenario's own plant (Simbody), about 30x slower.
# The NLopt configuration, coarse to fine: Nelder-Mead from one uniform
# sample, restarted after 10 simulations; the first 2 runs search constant
# schedules only (5 dims); the initial simplex spans the whole coordinate
# range and NLopt may step 0.5 past each face (clamped into the box); where
# the actuators saturate, rho is shaped by 0.05 per unit of saturation.
common=(--runs "$runs" --budget "$budget" --seed "${SEED:-1}" --control-points 3 --interpolation linear
        --effort-fraction 0.5 --plant "${PLANT:-fast}")
nlopt=(--optimizer neldermead --init-samples 1 --restart-after 10 --initial-step 1.0
       --box-margin 0.5 --coarse-restarts 2 --saturation-weight 0.05)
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

# Every counterexample replayed on its scenario's own plant (Simbody) at 10x
# tighter accuracy: OUT/replays.txt, one "search scenario reproduced" line each.
if [ "${ONLY:-}" != table ] || [ ! -f "$out/replays.txt" ]; then
  : > "$out/replays.txt"
  for search in nlopt random; do
    for f in "$out/$search"/*/run*_counterexample.json; do
      [ -f "$f" ] || continue
      ok=$("$bin" replay "$f" --json 2>/dev/null | jq -r '.reproduced' || echo false)
      echo "$search $(basename "$(dirname "$f")") $ok" >> "$out/replays.txt"
    done
  done
fi

# One row per scenario: rate, mean and median simulations to falsify (of the
# falsified runs), classes, best rho; the bound from random search's samples.
{
  echo "| scenario | NLopt falsified | NLopt mean / median sims | random falsified | random mean / median sims | median ratio random/NLopt | classes (NLopt) | best rho (NLopt / random) | replayed on Simbody |"
  echo "|---|---:|---:|---:|---:|---:|---|---:|---:|"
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
    rep_ok=$(grep -c " $name true$" "$out/replays.txt" || true)
    rep_all=$(grep -c " $name " "$out/replays.txt" || true)
    echo "| $name | $nf | $nm | $rf | $rm | $ratio | $cls | $br | $rep_ok/$rep_all |"
  done
  echo
  for name in $(jq -r '.scenarios | to_entries[] | select(.value.falsified_runs == 0) | .key' "$out/random/summary.json"); do
    jq -r --arg s "$name" '.scenarios[$s] | "\($s): no violation in \(.uniform_samples) uniform samples; Clopper-Pearson 95% upper bound on the violation probability \(.clopper_pearson_upper_95)"' "$out/random/summary.json"
  done
  echo
  echo "runs $runs, budget $budget, seed ${SEED:-1}, K = 3 linear, effort fraction 0.5, plant ${PLANT:-fast}; NLopt: ${nlopt[*]}; wall time ${wall} s"
} > "$out/table.md"
cat "$out/table.md"
