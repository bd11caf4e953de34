#!/usr/bin/env bash
# Regenerates the figures the README shows, from real runs of the built tool:
#   docs/figures/{trajectory,statistics,timeseries}.png  a stern plane jam at 250 s
#   docs/figures/sweep.png                               the paper's B.1 sweep (2,201 runs)
#   docs/figures/study.png                               the Fig. 4 parameter study
# Usage: scripts/make-figures.sh   (after scripts/test.sh or a build into build/)
set -euo pipefail
cd "$(dirname "$0")/.."
subfdc=build/bin/subfdc
mkdir -p docs/figures
"$subfdc" run --fault stern_plane_jam@250 --plot-dir docs/figures
"$subfdc" sweep --kind stern_plane_jam --first-s 50 --last-s 600 --step-s 0.25 --plot docs/figures/sweep.png
"$subfdc" study --kind stern_plane_jam --fault-time-s 250 --plot docs/figures/study.png
