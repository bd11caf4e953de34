#!/usr/bin/python3
"""CTest driver: `subfdc monitor` against the numpy/scipy reference t2_reference.py.

Generates basis and real-vehicle data (seeded numpy), runs both on several configurations, and
requires every per-row T^2, every T2_sum and every threshold to agree to a relative 1e-9, with the
same status and n_var in every block and group; the per-row T^2 are read from the --rows-out CSV
(the JSON document, the one POST /v1/monitor answers, carries the block sums). Exits non-zero on
the first disagreement.

Usage: monitor_vs_reference.py SUBFDC_BINARY WORK_DIR
"""
import csv
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REL = 1e-9
COLUMNS = ["t_s", "depth_m", "pitch_rad", "roll_rad", "yaw_rad", "speed_mps"]


def make_data(seed, n, fault_row, noise, constant_until=0):
    rng = np.random.default_rng(seed)
    t = 0.125 * np.arange(n)
    basis = np.column_stack([
        t,
        60 + 20 * np.sin(0.011 * t) + 0.5 * np.cos(0.13 * t),
        -0.05 * np.cos(0.011 * t) + 0.01 * np.sin(0.29 * t),
        0.02 * np.sin(0.021 * t) + 0.003 * np.cos(0.41 * t),
        1.2 * np.sin(0.007 * t) + 0.05 * np.sin(0.17 * t),
        6.0 + 0.01 * np.sin(0.05 * t),
    ])
    basis[:, 1:] += noise * rng.standard_normal((n, 5)) * [0.1, 0.001, 0.001, 0.001, 0.001]
    if constant_until:
        basis[:constant_until, 1:] = basis[0, 1:]
    real = basis.copy()
    real[:, 1:] += noise * rng.standard_normal((n, 5)) * [0.1, 0.001, 0.001, 0.001, 0.001]
    dt = np.maximum(t - t[fault_row], 0.0)
    real[:, 1] += 0.02 * dt ** 2
    real[:, 2] += 0.001 * dt
    return basis, real


def write_csv(path, m):
    with open(path, "w") as f:
        f.write(",".join(COLUMNS) + "\n")
        for row in m:
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def close(a, b):
    return abs(a - b) <= REL * max(abs(a), abs(b))


def fail(msg):
    print("FAIL:", msg)
    sys.exit(1)


def compare(name, ours, ref, rows_csv):
    if len(ours["blocks"]) != len(ref["blocks"]):
        fail(f"{name}: {len(ours['blocks'])} blocks vs reference {len(ref['blocks'])}")
    checked = 0
    for b, (ob, rb) in enumerate(zip(ours["blocks"], ref["blocks"])):
        if (ob["first_sample"], ob["last_sample"]) != (rb["first_sample"], rb["last_sample"]):
            fail(f"{name} block {b}: rows {ob['first_sample']}-{ob['last_sample']} vs reference")
        for og, rg in zip(ob["groups"], rb["groups"]):
            where = f"{name} block {b} group {og['name']}"
            for key in ("status", "n_var"):
                if og[key] != rg[key]:
                    fail(f"{where}: {key} {og[key]} vs reference {rg[key]}")
            if (og["threshold"] is None) != (rg["threshold"] is None) or (
                    og["threshold"] is not None and not close(og["threshold"], rg["threshold"])):
                fail(f"{where}: threshold {og['threshold']!r} vs {rg['threshold']!r}")
            cells = [rows_csv[r][og["name"] + "_t2"]
                     for r in range(ob["first_sample"], ob["last_sample"] + 1)]
            if og["status"] != "ok":
                if og["t2_sum"] is not None or any(cells):
                    fail(f"{where}: undefined group reports numbers")
                continue
            if not close(og["t2_sum"], rg["t2_sum"]):
                fail(f"{where}: t2_sum {og['t2_sum']!r} vs {rg['t2_sum']!r}")
            # The per-row T^2 (Eq. 4) of the --rows-out table against the reference's.
            for i, (cell, r) in enumerate(zip(cells, rg["row_t2"])):
                if not close(float(cell), r):
                    fail(f"{where} row {i}: T2 {cell} vs {r!r}")
                checked += 1
    return checked


def run_case(subfdc, work, name, basis, real, monitor_args, ref_args):
    b_path, d_path = os.path.join(work, name + "_basis.csv"), os.path.join(work, name + "_data.csv")
    rows_path, json_path = os.path.join(work, name + "_rows.csv"), os.path.join(work, name + ".json")
    write_csv(b_path, basis)
    write_csv(d_path, real)
    files = ["--basis", b_path, "--data", d_path]
    proc = subprocess.run([subfdc, "monitor", *files, *monitor_args, "--time-column", "t_s",
                           "--format", "json", "--rows-out", rows_path],
                          capture_output=True, text=True)
    if proc.returncode != 0:
        fail(f"{name}: subfdc monitor exited {proc.returncode}: {proc.stderr}")
    with open(json_path, "w") as f:
        f.write(proc.stdout)
    ours = json.loads(proc.stdout)
    extra = ["--n-var-from", json_path] if "--parallel-analysis" in monitor_args else []
    ref_proc = subprocess.run([sys.executable, os.path.join(HERE, "t2_reference.py"), *files,
                               *ref_args, *extra], capture_output=True, text=True)
    if ref_proc.returncode != 0:
        fail(f"{name}: reference failed: {ref_proc.stderr}")
    with open(rows_path) as f:
        rows_csv = {int(r["row"]): r for r in csv.DictReader(f)}
    checked = compare(name, ours, json.loads(ref_proc.stdout), rows_csv)
    statuses = {g["status"] for b in ours["blocks"] for g in b["groups"]}
    print(f"{name}: {len(ours['blocks'])} blocks, {checked} row T2 agree to {REL}; statuses "
          f"{sorted(statuses)}; detection {ours['detection']}")
    return ours


def main(argv):
    subfdc, work = argv[1], argv[2]
    os.makedirs(work, exist_ok=True)
    paper_groups = ["--group", "vertical=stern_plane_jam:depth_m,pitch_rad",
                    "--group", "horizontal=rudder_jam:roll_rad,yaw_rad"]

    basis, real = make_data(1, 1200, 700, 0.0)
    common = [*paper_groups, "--n-obsv", "17", "--alpha", "0.05"]
    ours = run_case(subfdc, work, "paper", basis, real, [*common, "--n-var", "2"],
                    [*common, "--n-var", "2"])
    if not ours["detection"] or ours["detection"]["fault_class"] != "stern_plane_jam":
        fail("paper: the vertical fault was not classified as a stern plane jam")

    basis, real = make_data(2, 900, 500, 1.0, constant_until=40)
    groups3 = ["--group", "vertical=stern_plane_jam:depth_m,pitch_rad",
               "--group", "horizontal=rudder_jam:roll_rad,yaw_rad",
               "--group", "wide=other:depth_m,yaw_rad,speed_mps"]
    common = [*groups3, "--n-obsv", "11", "--alpha", "0.01", "--first-block-start", "3"]
    ours = run_case(subfdc, work, "noisy_three_groups", basis, real,
                    [*common, "--n-var", "1", "--std-floor", "speed_mps=1e-3"],
                    [*common, "--n-var", "1", "--std-floor", "speed_mps=1e-3"])
    if ours["blocks"][0]["groups"][0]["status"] != "zero_variance":
        fail("noisy_three_groups: the constant opening block was not flagged zero_variance")

    # Measurement-resolution regularization: the constant opening block becomes decidable, one
    # column keeps r = 0 (mixed group), and a floor above the regularized scale acts on another.
    resolution = ["--resolution", "depth_m=0.05", "--resolution", "pitch_rad=2e-4",
                  "--resolution", "roll_rad=1e-3", "--std-floor", "yaw_rad=1e-3",
                  "--std-floor", "depth_m=0.5"]
    for n_var in ("1", "2"):
        ours = run_case(subfdc, work, "resolution_n_var_" + n_var, basis, real,
                        [*common, "--n-var", n_var, *resolution],
                        [*common, "--n-var", n_var, *resolution])
        if ours["blocks"][0]["groups"][0]["status"] != "ok":
            fail("resolution: the constant opening block was not decided with r > 0")

    common = [*paper_groups, "--n-obsv", "25", "--alpha", "0.05"]
    ours = run_case(subfdc, work, "parallel_analysis", basis, real,
                    [*common, "--parallel-analysis", "--pa-matrices", "10", "--pa-seed", "7"],
                    common)
    n_vars = {g["n_var"] for b in ours["blocks"] for g in b["groups"]}
    print("parallel analysis chose n_var in", sorted(n_vars))
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
