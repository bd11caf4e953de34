#!/usr/bin/env bash
# Installs the dependencies, builds subfdc and runs the paper's default scenario.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"${SUBFDC_JOBS:-2}"
exec build/bin/subfdc run --paper "$@"
