#!/usr/bin/env bash
# Installs the dependencies, builds subfdc-server and serves the API on 127.0.0.1:8080.
# Usage: scripts/serve.sh [server options]   e.g. --port 9000, --host 0.0.0.0 (see --help)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo
cmake --build build -j"${SUBFDC_JOBS:-2}" --target subfdc-server
exec build/bin/subfdc-server --port "${SUBFDC_PORT:-8080}" "$@"
