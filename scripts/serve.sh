#!/usr/bin/env bash
# Installs the dependencies, builds subfdc-server and serves the API on 127.0.0.1:8080, keeping
# its jobs in var/subfdc-server/ (a restart, even after kill -9, gives them back).
# Usage: scripts/serve.sh [server options]   e.g. --port 9000, --data-dir DIR (see --help)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"${SUBFDC_JOBS:-2}" --target subfdc-server
export SUBFDC_DATA_DIR="${SUBFDC_DATA_DIR:-$PWD/var/subfdc-server}"  # --data-dir wins
exec build/bin/subfdc-server --port "${SUBFDC_PORT:-8080}" "$@"
