#!/usr/bin/env bash
# Installs the dependencies, builds subfdc with warnings as errors, and runs every test; then
# builds again with AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/, unity build,
# benchmarks off) and runs every test there too: unit, contract, CLI and fuzz-corpus replay.
# Usage: scripts/test.sh            (from the repository root; build output goes to build/)
#        SUBFDC_SANITIZE=0 scripts/test.sh    skips the sanitizer pass (about 6 min on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs="${SUBFDC_JOBS:-2}"
# Unity build here too: 440 s -> 254 s on two cores, and a name two files of one library both
# use privately breaks this pass as it would the sanitizer pass below.
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSUBFDC_WERROR=ON -DCMAKE_UNITY_BUILD=ON
cmake --build build -j"$jobs"
# The API contract tests' npm packages, exactly as locked in tests/contract/package-lock.json.
(cd tests/contract && npm ci --no-audit --no-fund --loglevel=error)
ctest --test-dir build --output-on-failure -j"$jobs"

if [[ "${SUBFDC_SANITIZE:-1}" != 0 ]]; then
  # -O1 keeps the instrumented build and its tests short; every UBSan finding is fatal. The
  # contract tests start this build's subfdc-server (SUBFDC_SERVER_BIN, set by CTest), so a leak
  # at its exit fails them too. Suppressed leaks: Mesa/LLVM only (tests/sanitizers/lsan.supp).
  # The unity build halves the compile time (Eigen, nlohmann/json and httplib parsed once per
  # target, not per file). -Wno-maybe-uninitialized: ASan makes GCC 12 report false positives
  # inside libstdc++'s <regex> (the GCC manual advises against -Werror with sanitizers); the
  # first pass above checks that warning on the same sources. The generated-document checks
  # (minutes of simulation, checked by the first pass) are left out here, and so is subfdc-mpi
  # under mpirun (label "mpi"): Open MPI 4.1's own MPI_Init/MPI_Finalize leave allocations that
  # LeakSanitizer reports from components already unloaded ("<unknown module>", so no library
  # suppression names them: an empty MPI program compiled with -fsanitize=address leaked 116 KB
  # in 3,339 allocations here). Its MPI-free parts (cluster_tests) run in this pass. With
  # ASAN_OPTIONS=detect_leaks=0 the mpi test does run here and still checks memory errors and UB
  # (`ctest --test-dir build-asan -L mpi` passed, and found a null memcpy that is fixed), but it
  # took 181 s at load 5-7 (95 CPU-s): too long for this pass, so it is left out.
  san="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=None -DSUBFDC_WERROR=ON -DCMAKE_UNITY_BUILD=ON \
    -DSUBFDC_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS="-O1 -g1 -Wno-maybe-uninitialized $san" \
    -DCMAKE_EXE_LINKER_FLAGS="$san" -DCMAKE_SHARED_LINKER_FLAGS="$san"
  cmake --build build-asan -j"$jobs"
  ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1" \
    LSAN_OPTIONS="suppressions=$PWD/tests/sanitizers/lsan.supp:print_suppressions=0" \
    UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1" \
    ctest --test-dir build-asan --output-on-failure -j"$jobs" --timeout 900 -LE "generated-docs|browser|mpi"
fi
