#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (clang,
# leak detection on, dependencies' findings suppressed by
# tests/sanitizer/*.supp, each with its reason). docs/hardening.md records
# the last full run.
#
#   bash scripts/sanitize.sh           # every test (build-asan/; about 40 min on 2 cores)
#   bash scripts/sanitize.sh --fast    # the loaders', geometry's and the safety
#                                      # library's tests only (what .ci/run runs)
# Environment: BUILD_DIR (build-asan; .ci/run shares build-fuzz with the fuzzers),
# JOBS (parallel compile jobs and tests, default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
fast=0
[ "${1:-}" = "--fast" ] && fast=1
build=${BUILD_DIR:-build-asan}

extra=() fuzz_pkgs=()
if [ "$build" = build-fuzz ] || [ "${APVERIFY_FUZZ:-0}" = 1 ]; then
  extra+=(-DAPVERIFY_FUZZ=ON)
  fuzz_pkgs+=(libfuzzer-14-dev)  # installed here too: one apt-get update for both scripts
fi
need=()
for p in clang-14 libclang-rt-14-dev "${fuzz_pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${need[@]}"
fi

export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:symbolize=1:detect_stack_use_after_return=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:suppressions=$root/tests/sanitizer/ubsan.supp"
export LSAN_OPTIONS="suppressions=$root/tests/sanitizer/lsan.supp:print_suppressions=0"

# The fast tests: every loader's (robot descriptions, URDF, meshes,
# scenarios, counterexamples), geometry's and the safety library's. They are
# built as one target (apverify_fast_tests), so that make compiles them all
# in parallel.
fast_tests=(geometry_test model_test robot_import_test model_input_limits_test model_mesh_findings_test
            safety_test scenario_test counterexample_io_test)
mkdir -p "$build"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=clang++-14 \
  -DAPVERIFY_SANITIZE=ON -DAPVERIFY_BUILD_BENCH=OFF "${extra[@]}" \
  -DAPVERIFY_FAST_TESTS="$(IFS=';'; echo "${fast_tests[*]}")" > "$build/configure.log"
jobs=${JOBS:-$(nproc 2>/dev/null || echo 2)}
start=$(date +%s)
if [ $fast -eq 1 ]; then
  cmake --build "$build" -j"$jobs" --target apverify_fast_tests
  label="^($(IFS='|'; echo "${fast_tests[*]}"))\$"
  ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 900 -L "$label"
else
  cmake --build "$build" -j"$jobs"
  ctest --test-dir "$build" --output-on-failure -j"$jobs" --timeout 3600
fi
echo "sanitize: $(( $(date +%s) - start )) s (build and tests)"
