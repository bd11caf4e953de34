#!/usr/bin/env bash
# Regenerates docs/reproduction.md and every figure of docs/figures/ it and the README show, from
# real runs of the built tool (CTest docs.reproduction_is_current fails when the committed copies
# differ from what it writes):
#   docs/figures/{trajectory,statistics,timeseries}.png   a stern plane jam at 250 s
#   docs/figures/reproduction_*.png and docs/reproduction.md   every experiment of the paper
#   docs/figures/page.png   the browser page after that run (the screenshot of CTest's browser_tests)
# The operating-curve figures robust_*.png belong to `subfdc robust-report` (docs/robust-detection.md).
# Usage: scripts/make-figures.sh   (after scripts/test.sh or a build into build/)
set -euo pipefail
cd "$(dirname "$0")/.."
build/bin/subfdc reproduce --out docs/reproduction.md --figures-dir docs/figures
ctest --test-dir build -R '^browser_tests$' --output-on-failure
cp build/page.png docs/figures/page.png
