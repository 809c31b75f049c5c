#!/usr/bin/env bash
# Scaling of a distributed campaign on this machine (docs/nightly.md): the
# same campaign in one process, then under mpirun with 1..N ranks; per run
# the wall time, the simulations, simulations per second and the efficiency
# against one process; every campaign.csv is checked identical to the
# single process's apart from the wall-time column.
# Usage: scripts/nightly_scaling.sh BUILD_DIR OUT_DIR [MAX_RANKS] [campaign flags...]
# Environment: MPIRUN_FLAGS (default "--bind-to none": on a machine shared with
# other work a rank bound to a busy core runs at half speed; OpenMPI binds
# each rank to a core by default for up to 2 ranks).
set -euo pipefail
build=${1:?build dir}; out=${2:?out dir}; max=${3:-2}; shift $(( $# >= 3 ? 3 : $# ))
flags=("$@")
[ ${#flags[@]} -eq 0 ] && flags=(--runs 4 --budget 20 --duration 2.5 --seed 1)
bin="$build/bin/apverify"
here="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$out"
suite="$out/suite.txt"
for m in ap_plus_control ap_plus_moderate_rate ap_plus_energy_ceiling_above_bound; do
  echo "$here/analysis/scenarios/mutants/$m.yaml"
done > "$suite"
root=""; [ "$(id -u)" -eq 0 ] && root="--allow-run-as-root"
strip() { cut -d, -f1-7,9- "$1"; }   # campaign.csv without wall_time_s
sims() { awk -F, 'NR > 1 { s += $9 } END { print s }' "$1"; }
run() {  # name, command...
  local name=$1; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@" campaign "$suite" "${flags[@]}" --out "$out/$name" >"$out/$name.out" 2>"$out/$name.err"
  t1=$(date +%s.%N)
  echo "$name $(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }') $(sims "$out/$name/campaign.csv")"
}
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg); $(nproc) cores"
results=("$(run single "$bin")")
for n in $(seq 1 "$max"); do
  # shellcheck disable=SC2086
  results+=("$(run "np$n" mpirun -np "$n" --oversubscribe $root ${MPIRUN_FLAGS---bind-to none} "$bin")")
done
base=$(echo "${results[0]}" | cut -d' ' -f2)
printf "%-8s %10s %12s %8s %11s %s\n" config wall_s simulations sims/s efficiency table
for r in "${results[@]}"; do
  read -r name wall n <<<"$r"
  ranks=1; [[ $name == np* ]] && ranks=${name#np}
  same=identical
  cmp -s <(strip "$out/single/campaign.csv") <(strip "$out/$name/campaign.csv") || same=DIFFERS
  awk -v c="$name" -v w="$wall" -v n="$n" -v b="$base" -v r="$ranks" -v s="$same" \
    'BEGIN { printf "%-8s %10.1f %12d %8.2f %11.2f %s\n", c, w, n, n / w, b / (w * r), s }'
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
