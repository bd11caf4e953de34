#!/usr/bin/env python3
"""Two builds of one Google Benchmark program, compared in one command.

On a shared 2-core machine a benchmark's median moves by 20 % from one minute to the next, so a
ratio of two figures taken minutes apart says little. This runs the baseline and the candidate
alternately, round after round, each round a few repetitions of every selected benchmark, and
prints per benchmark the median CPU time of each and the median of the per-round ratios
(candidate / baseline): both programs see the same machine within a round, and which goes first
alternates from round to round.

    python3 bench/ab_compare.py OLD/build/bin/campaign_bench build/bin/campaign_bench \\
        --filter 'BM_VehicleRhs$|Sample/method:3|FullRun/method:3' --rounds 5

A baseline is any earlier build: `git worktree add ../base REV`, then build the same target there.
"""

import argparse
import json
import statistics
import subprocess
import sys


def run_once(binary, benchmark_filter, repetitions, min_time_s):
    """Median CPU time [ns] of each benchmark of one run of `binary`."""
    out = subprocess.run(
        [binary, f"--benchmark_filter={benchmark_filter}",
         f"--benchmark_repetitions={repetitions}", "--benchmark_report_aggregates_only=true",
         f"--benchmark_min_time={min_time_s}", "--benchmark_format=json"],
        check=True, capture_output=True, text=True).stdout
    medians = {}
    for b in json.loads(out)["benchmarks"]:
        wanted = b.get("aggregate_name") == "median" if repetitions > 1 else \
            b.get("run_type") == "iteration"
        if not wanted:
            continue
        scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b["time_unit"]]
        medians[b["run_name"]] = b["cpu_time"] * scale
    return medians


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("baseline")
    parser.add_argument("candidate")
    parser.add_argument("--filter", default=".", help="--benchmark_filter of both programs")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--repetitions", type=int, default=3, help="per program and round")
    parser.add_argument("--min-time", type=float, default=0.5,
                        help="--benchmark_min_time [s]: shorter rounds follow the machine closer")
    args = parser.parse_args()
    if args.rounds < 1 or args.repetitions < 1 or not args.min_time > 0:
        parser.error("--rounds and --repetitions must be at least 1, --min-time positive")

    old, new, ratios = {}, {}, {}
    for round_index in range(args.rounds):
        # Which program goes first alternates, so that a drift within a round favours neither.
        if round_index % 2 == 0:
            a = run_once(args.baseline, args.filter, args.repetitions, args.min_time)
            b = run_once(args.candidate, args.filter, args.repetitions, args.min_time)
        else:
            b = run_once(args.candidate, args.filter, args.repetitions, args.min_time)
            a = run_once(args.baseline, args.filter, args.repetitions, args.min_time)
        for name in a.keys() & b.keys():
            old.setdefault(name, []).append(a[name])
            new.setdefault(name, []).append(b[name])
            ratios.setdefault(name, []).append(b[name] / a[name])
    if not ratios:
        sys.exit("no benchmark ran in both programs")

    def show(ns):
        return f"{ns / 1e6:.2f} ms" if ns >= 1e6 else f"{ns / 1e3:.3f} us" if ns >= 1e3 \
            else f"{ns:.1f} ns"

    print(f"{args.rounds} rounds x {args.repetitions} repetitions of >= {args.min_time} s, "
          "CPU time, medians")
    print(f"{'benchmark':45s} {'baseline':>12s} {'candidate':>12s} {'ratio':>7s} {'range':>13s}")
    for name in sorted(ratios):
        r = ratios[name]
        print(f"{name:45s} {show(statistics.median(old[name])):>12s} "
              f"{show(statistics.median(new[name])):>12s} {statistics.median(r):7.3f} "
              f"{min(r):6.3f}-{max(r):.3f}")


if __name__ == "__main__":
    main()
