#!/usr/bin/env bash
# Builds the libFuzzer targets (clang, ASan + UBSan, build-fuzz/) and runs
# each for SECONDS (default 60) over a seed corpus made from the shipped
# files, with its dictionary (fuzz/dict/). Fails on any crash, leak, UBSan
# report, timeout (an input over 10 s) or non-finite number in an output;
# the artifacts are kept in build-fuzz/fuzz-artifacts/. Prints one line per
# target: runs, new corpus size, findings.
#
#   bash scripts/fuzz.sh [SECONDS] [TARGET...]    # TARGET: robot_yaml urdf mesh
#                                                 # scenario certify_config
#                                                 # tune_config counterexample
# Environment: FUZZ_JOBS (parallel targets, default 1), BUILD_DIR (build-fuzz),
# JOBS (parallel compile jobs, default nproc), FUZZ_NO_BUILD=1 (use the tree as it is).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
seconds=${1:-60}
shift || true
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=(robot_yaml urdf mesh scenario certify_config tune_config counterexample)
build=${BUILD_DIR:-build-fuzz}
jobs=${FUZZ_JOBS:-1}

# clang and libFuzzer (Debian's), only for this script: the normal build uses g++.
need=()
for p in clang-14 libclang-rt-14-dev libfuzzer-14-dev; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:symbolize=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="halt_on_error=1:abort_on_error=1:print_stacktrace=1:suppressions=$root/tests/sanitizer/ubsan.supp"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0"

if [ "${FUZZ_NO_BUILD:-0}" != 1 ]; then
  mkdir -p "$build"
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 \
    -DAPVERIFY_FUZZ=ON -DAPVERIFY_BUILD_BENCH=OFF > "$build/configure.log"
  # Every target at once (apverify_fuzzers) builds in parallel; named ones one by one.
  goal=apverify_fuzzers
  [ $# -gt 0 ] && goal=$(printf '%s_fuzzer ' "${targets[@]}")
  cmake --build "$build" -j"${JOBS:-$(nproc 2>/dev/null || echo 2)}" --target $goal
fi

# Seed corpora from the shipped files (and fuzz/seeds/), made afresh.
seeds="$build/fuzz-seeds"
rm -rf "$seeds"
mkdir -p "$seeds"/{robot_yaml,urdf,mesh,scenario,certify_config,tune_config,counterexample}
cp model/data/*.yaml "$seeds/robot_yaml/"
cp tests/data/urdf/*.urdf "$seeds/urdf/"
find analysis/scenarios -maxdepth 2 -name '*.yaml' ! -path '*/certify/*' ! -path '*/tune/*' \
  -exec cp {} "$seeds/scenario/" \;
cp analysis/scenarios/certify/*.yaml tests/data/certify/*.yaml "$seeds/certify_config/"
cp analysis/scenarios/tune/*.yaml "$seeds/tune_config/"
cp fuzz/seeds/counterexample/*.json "$seeds/counterexample/"
# The mesh target's first byte picks the format: A stl, B obj, C off, D ply, E dae.
i=0
for f in $(find tests/data fuzz/seeds/mesh -type f \( -name '*.stl' -o -name '*.obj' -o -name '*.off' -o -name '*.ply' -o -name '*.dae' \)); do
  case "${f##*.}" in stl) p=A;; obj) p=B;; off) p=C;; ply) p=D;; dae) p=E;; esac
  { printf '%s' "$p"; cat "$f"; } > "$seeds/mesh/seed$i"; i=$((i + 1))
done

artifacts="$build/fuzz-artifacts"
mkdir -p "$artifacts"
run_one() {
  local t=$1 corpus="$build/fuzz-corpus/$1" log="$build/fuzz-$1.log"
  mkdir -p "$corpus"
  local status=0
  "$build/bin/${t}_fuzzer" "$corpus" "$seeds/$t" -dict="fuzz/dict/$t.dict" \
    -max_total_time="$seconds" -timeout=10 -rss_limit_mb=4096 -max_len=65536 \
    -print_final_stats=1 -artifact_prefix="$artifacts/$t-" > "$log" 2>&1 || status=$?
  local runs
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo 0)
  if [ $status -ne 0 ]; then
    echo "fuzz $t: FAILED after $runs inputs (exit $status); see $log and $artifacts/"
    tail -40 "$log"
    return 1
  fi
  echo "fuzz $t: $runs inputs in ${seconds} s, corpus $(ls "$corpus" | wc -l) files, 0 crashes, 0 timeouts"
}
export -f run_one
export build seeds artifacts seconds
failed=0
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'run_one {}' || failed=1
[ $failed -eq 0 ] && echo "fuzz: ${#targets[@]} passed, 0 failed" || { echo "fuzz: a target failed"; exit 1; }
