#!/usr/bin/env python3
"""Runs per second of a noise study or a calibration with subfdc-mpi on 1 and 2 processes of one
thread each, beside subfdc on 1 and 2 threads, in one command; and the bytes gathered per run.

Each repetition runs the four configurations in turn (so a change of the machine's load touches
them alike) and records the load average (1 min) just before each, the command's own wall time
where it prints one (a noise study's "wall time" line: planning done, runs and gathering, outputs
not yet written; a calibration prints none) and the whole command's elapsed time (process
start-up and, for mpirun, MPI start-up included), and the CPU time (user + system) of the
command and every process it started (mpirun's daemon included). Runs/s are runs / time, runs
per CPU-s runs / CPU time; medians over the repetitions. On a machine shared with other work the
CPU time is the steadier figure: it is what a dedicated core would take. The first repetition
also checks that every configuration wrote the same output byte for byte (the records CSV, or
the calibration model).

A calibration (with the paper's depth noise, 0.224 ft) of M model and T threshold runs simulates
2 M + T runs (the default methods remove run effects, which takes a second pass over the model
seeds); rank 0 gathers each model run's residuals (samples x 8 channels x 2 residuals, as
doubles) from the other processes, twice.

usage: bench/mpi_scaling.py [--command noise-study] [--seeds 3000] [--repetitions 5]
                            [--build build] [--mpirun-args "--bind-to none"]
       bench/mpi_scaling.py --command calibrate [--model-runs 100] [--threshold-runs 100]
                            [--duration-s 1000] ...
       (OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 when run as root)
"""
import argparse
import filecmp
import os
import re
import resource
import shutil
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--command", choices=["noise-study", "calibrate"], default="noise-study")
    ap.add_argument("--seeds", type=int, default=3000, help="noise study: seeds (3 runs each)")
    ap.add_argument("--model-runs", type=int, default=100, help="calibrate: model runs")
    ap.add_argument("--threshold-runs", type=int, default=100, help="calibrate: threshold runs")
    ap.add_argument("--duration-s", type=float, default=1000.0,
                    help="calibrate: run length (the paper's 1000 s)")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--mpirun", default=shutil.which("mpirun") or "mpirun")
    ap.add_argument("--mpirun-args", default="",
                    help='more mpirun options, e.g. "--bind-to none" (mpirun binds each rank to '
                    'a core by default)')
    args = ap.parse_args()
    subfdc = os.path.join(args.build, "bin", "subfdc")
    subfdc_mpi = os.path.join(args.build, "bin", "subfdc-mpi")
    if args.command == "noise-study":
        study = ["noise-study", "--seeds", str(args.seeds), "--quiet"]
        runs = 3 * args.seeds
        what = f"noise study of {args.seeds} seeds ({runs} runs)"
    else:
        # The paper's depth noise: without noise the no-fault runs do not vary.
        study = ["calibrate", "--depth-noise-ft", "0.224", "--model-runs", str(args.model_runs),
                 "--threshold-runs", str(args.threshold_runs), "--duration-s",
                 f"{args.duration_s:g}", "--quiet"]
        runs = 2 * args.model_runs + args.threshold_runs
        what = (f"calibration of {args.model_runs} + {args.threshold_runs} runs of "
                f"{args.duration_s:g} s ({runs} simulated)")
    mpirun = [args.mpirun, *args.mpirun_args.split()]
    configs = [
        ("subfdc, 1 thread", [subfdc, *study, "--threads", "1"]),
        ("subfdc, 2 threads", [subfdc, *study, "--threads", "2"]),
        ("mpirun -n 1, 1 thread", [*mpirun, "-n", "1", subfdc_mpi, *study, "--threads", "1"]),
        ("mpirun -n 2, 1 thread each", [*mpirun, "-n", "2", subfdc_mpi, *study, "--threads", "1"]),
    ]
    workdir = tempfile.mkdtemp(prefix="mpi-scaling-")
    results = {name: [] for name, _ in configs}
    gathered = {}
    print(f"{what}, {args.repetitions} repetitions")
    output = "records-out" if args.command == "noise-study" else "out"
    suffix = "csv" if args.command == "noise-study" else "json"
    print(f"{'configuration':30} {'load':>5} {'wall s':>10} {'runs/s':>8} "
          f"{'command s':>9} {'runs/s':>8} {'CPU s':>7} {'runs/CPU-s':>10}")
    for rep in range(args.repetitions):
        for i, (name, cmd) in enumerate(configs):
            if rep == 0 or args.command == "calibrate":  # calibrate needs its --out
                cmd = [*cmd, f"--{output}", os.path.join(workdir, f"output-{i}.{suffix}")]
            load = os.getloadavg()[0]
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            start = time.perf_counter()
            proc = subprocess.run(cmd, capture_output=True, text=True, check=True)
            elapsed = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            match = re.search(r"^wall time ([0-9.e+-]+) s", proc.stdout, re.M)
            wall = float(match.group(1)) if match else elapsed
            match = re.search(r"gathered (\d+) bytes", proc.stdout)
            if match:
                gathered[name] = int(match.group(1))
            results[name].append((load, wall, elapsed, cpu))
            print(f"{name:30} {load:5.2f} {wall:10.3f} {runs / wall:8.0f} {elapsed:9.3f} "
                  f"{runs / elapsed:8.0f} {cpu:7.2f} {runs / cpu:10.0f}", flush=True)
        if rep == 0:
            first = os.path.join(workdir, f"output-0.{suffix}")
            for i in range(1, len(configs)):
                if not filecmp.cmp(first, os.path.join(workdir, f"output-{i}.{suffix}"),
                                   shallow=False):
                    raise SystemExit(f"{configs[i][0]} wrote another --{output} than "
                                     f"{configs[0][0]}")
            print(f"--{output} identical in every configuration")
    print("\nmedians")
    base = None
    for name, _ in configs:
        loads = [r[0] for r in results[name]]
        wall = statistics.median(r[1] for r in results[name])
        elapsed = statistics.median(r[2] for r in results[name])
        cpu = statistics.median(r[3] for r in results[name])
        base = base or wall
        print(f"{name:30} load {min(loads):.2f}-{max(loads):.2f}  wall {wall:.3f} s "
              f"({runs / wall:.0f} runs/s, x{base / wall:.2f})  command {elapsed:.3f} s "
              f"({runs / elapsed:.0f} runs/s)  CPU {cpu:.2f} s ({runs / cpu:.0f} runs/CPU-s)")
    for name, total in gathered.items():
        print(f"{name}: gathered {total} bytes, {total / runs:.1f} per run")
    shutil.rmtree(workdir)


if __name__ == "__main__":
    main()
