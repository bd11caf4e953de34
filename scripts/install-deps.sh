#!/usr/bin/env bash
# Installs every Debian 12 package that building, running and testing subfdc needs.
# Idempotent: packages already present are left as they are. Needs root (or sudo).
# Usage: scripts/install-deps.sh               what scripts/test.sh and scripts/serve.sh need
#        scripts/install-deps.sh --container   also the container tools tests/container/ uses
#        scripts/install-deps.sh --bench       also the HTTP load tools bench/http_throughput.py uses
set -euo pipefail

container=0
bench=0
for arg in "$@"; do
  case "$arg" in
    --container) container=1 ;;
    --bench) bench=1 ;;
    *) echo "install-deps: unknown option $arg (only --container, --bench)" >&2; exit 2 ;;
  esac
done

packages=(
  # toolchain
  build-essential cmake pkg-config git clang-format curl ca-certificates
  # sim/: linear algebra, ODE integration, Riccati equations
  libeigen3-dev libsundials-dev libslicot-dev
  # detect/: F-distribution quantiles; the leading eigenpairs of the run-effect fit
  libboost-dev libspectra-dev
  # render/: offscreen OpenGL, text, PNG
  libosmesa6-dev libfreetype-dev fonts-dejavu-core libpng-dev
  # api/ and server/: HTTP, JSON, metrics, durable jobs
  libcpp-httplib-dev nlohmann-json3-dev prometheus-cpp-dev libsqlite3-dev
  # cluster/: campaigns over the processes of an MPI job (subfdc-mpi and its tests)
  openmpi-bin libopenmpi-dev
  # tests and benchmarks
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-numpy python3-scipy
)
# Headless Chromium and Firefox run the browser test of the page at / (tests/contract/browser/
# page.js); CMake registers that test only where Chromium is installed, with Firefox if it is.
packages+=(chromium firefox-esr)
# Node.js (with npm) runs the API contract tests. Debian's nodejs and npm packages are used when no
# Node.js is installed; a machine that already has one (e.g. with npm bundled) keeps it.
if ! command -v node >/dev/null 2>&1; then packages+=(nodejs); fi
if ! command -v npm >/dev/null 2>&1; then packages+=(npm); fi
# The container test: podman with runc (crun cannot start containers on some hosts), netavark
# for the bridge network and iptables for its port forwarding, debootstrap for a local Debian
# base image when no registry is reachable, podman-compose for docker/compose.yaml.
if ((container)); then
  packages+=(podman runc netavark iptables debootstrap podman-compose)
fi
# The server throughput bench (bench/http_throughput.py) and the load test (tests/load/): wrk
# drives the load, nginx (its light build; the bench runs it on its own config, no service) is
# the static-file rate the server is compared with. No CTest test needs them.
if ((bench)); then
  packages+=(wrk nginx-light)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
