#!/usr/bin/env bash
# Installs the dependencies, builds subfdc with warnings as errors, and runs every test.
# Usage: scripts/test.sh            (from the repository root; build output goes to build/)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs="${SUBFDC_JOBS:-2}"
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSUBFDC_WERROR=ON
cmake --build build -j"$jobs"
# The API contract tests' npm packages, exactly as locked in tests/contract/package-lock.json.
(cd tests/contract && npm ci --no-audit --no-fund --loglevel=error)
ctest --test-dir build --output-on-failure -j"$jobs"
