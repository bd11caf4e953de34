#!/usr/bin/env bash
# Regenerates the figures the README shows, from real runs of the built tool:
#   docs/figures/{trajectory,statistics,timeseries}.png   a stern plane jam at 250 s
#   docs/figures/reproduction_*.png and docs/reproduction.md   every experiment of the paper
#   docs/figures/page.png   the browser page after that run (the screenshot of CTest's browser_tests)
# Usage: scripts/make-figures.sh   (after scripts/test.sh or a build into build/)
set -euo pipefail
cd "$(dirname "$0")/.."
subfdc=build/bin/subfdc
mkdir -p docs/figures
"$subfdc" run --fault stern_plane_jam@250 --plot-dir docs/figures
"$subfdc" reproduce --out docs/reproduction.md --figures-dir docs/figures
ctest --test-dir build -R '^browser_tests$' --output-on-failure
cp build/page.png docs/figures/page.png
