#!/usr/bin/env bash
# Sets apverify up (packages and build, see setup.sh) and runs every test.
# Environment: JOBS (parallel compile jobs and tests, default nproc).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j"${JOBS:-$(nproc 2>/dev/null || echo 2)}" --timeout 900
