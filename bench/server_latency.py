#!/usr/bin/env python3
"""Latency of subfdc-server on loopback in two configurations, in one command.

--compare persist (the default): the jobs database off and on. --compare basis-cache: the cache
of recorded basis runs off (--basis-cache-bytes 0) and on (its default); each repetition then
jams the stern plane at another time (duration / 4 + 0.5 s per repetition), so the runs share
their scenario's basis run but not their results. --compare judge: runs judged by a calibration
(one made first, on each server: the run's scenario with the paper's depth noise, 20 + 10 runs);
"off" alternates the run's detector alpha between 0.05 and 0.04 so that the calibration's kept
judge is rebuilt for every run, as it was for each before the judge was kept, "on" keeps alpha.
--compare judge-monitor: calibrated POST /v1/monitor requests on one server, each repetition with
a new calibration (as above) and the record of one judged run with a rudder jam: "off" is the
calibration's first request, which builds its judge, "on" the second, which finds it kept.

Except with judge-monitor, a fresh server is started for each configuration (its own data
directory) and, per repetition, one run is posted and its block stream read: POST -> 201, POST ->
first streamed block, POST -> end of the stream (the result). Medians over the repetitions, and
the ratio on / off. --cpu adds the server's page faults and CPU time per run over the
repetitions (`perf stat` attached to it; not with judge-monitor), --sends its sendto and sendmsg
calls per run (the POST's reply, and the stream's chunks, its header going with the first);
--pause-s idles after each run, so that the next POST does not meet the server still finishing
the last job; --max-retained-jobs (1000 unless given, so that no run is evicted) is passed to
every server started.

usage: bench/server_latency.py [--server build/bin/subfdc-server] [--repetitions 21]
                               [--duration-s 60] [--cpu] [--sends] [--pause-s 0]
                               [--max-retained-jobs 1000]
                               [--compare persist|basis-cache|judge|judge-monitor]
"""
import argparse
import http.client
import json
import os
import shutil
import signal
import socket
import statistics
import subprocess
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def one_run(port, body):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
    start = time.perf_counter()
    conn.request("POST", "/v1/runs", body=body, headers={"Content-Type": "application/json"})
    res = conn.getresponse()
    location = res.getheader("Location")
    res.read()
    created = time.perf_counter() - start
    assert res.status == 201, res.status
    conn.request("GET", location + "/blocks")
    res = conn.getresponse()
    first = None
    while True:
        line = res.readline()
        if not line:
            break
        if first is None:
            first = time.perf_counter() - start
        if json.loads(line)["type"] == "end":
            break
    done = time.perf_counter() - start
    conn.close()
    return created, first, done, location


def calibrate(port, scenario):
    """Posts a calibration of `scenario` and waits for it; returns its id."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=300)
    body = {"scenario": scenario,
            "calibration": {"model_runs": 20, "threshold_runs": 10, "false_alarm_per_run": 0.01}}
    conn.request("POST", "/v1/calibrations", body=json.dumps(body),
                 headers={"Content-Type": "application/json"})
    res = conn.getresponse()
    created = json.loads(res.read())
    assert res.status == 201, (res.status, created)
    for _ in range(6000):
        conn.request("GET", "/v1/calibrations/" + created["id"])
        res = conn.getresponse()
        state = json.loads(res.read())["state"]
        if state not in ("queued", "running"):
            assert state == "succeeded", state
            return created["id"]
        time.sleep(0.05)
    raise RuntimeError("the calibration did not finish")


def start_server(server, options, max_retained_jobs):
    """A fresh server on a free port with its own data directory, once it accepts connections."""
    port = free_port()
    data_dir = tempfile.mkdtemp(prefix="subfdc-latency-")
    proc = subprocess.Popen([server, "--port", str(port), "--data-dir", data_dir,
                             "--max-retained-jobs", str(max_retained_jobs), *options],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    for _ in range(200):
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
            break
        except OSError:
            time.sleep(0.05)
    return port, proc, data_dir


def stop_server(proc, data_dir):
    proc.terminate()
    proc.wait()
    shutil.rmtree(data_dir, True)


MONITOR_COLUMNS = ["depth_ft", "pitch_deg", "depth_rate_ft_s", "pitch_rate_deg_s", "roll_deg",
                   "yaw_deg", "roll_rate_deg_s", "yaw_rate_deg_s", "rudder_command_deg",
                   "stern_plane_command_deg", "bow_plane_command_deg"]


def monitor_record(port, run_body):
    """The monitor columns of a finished run's real vehicle, one row per sample."""
    location = one_run(port, run_body)[3]
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    conn.request("GET", location + "/samples")
    res = conn.getresponse()
    samples = json.loads(res.read())
    assert res.status == 200, (res.status, samples)
    conn.close()
    at = [samples["columns"].index("real_" + c) for c in MONITOR_COLUMNS]
    return [[row[i] for i in at] for row in samples["rows"]]


def one_monitor(port, body):
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
    start = time.perf_counter()
    conn.request("POST", "/v1/monitor", body=body, headers={"Content-Type": "application/json"})
    res = conn.getresponse()
    res.read()
    done = time.perf_counter() - start
    conn.close()
    assert res.status == 200, res.status
    return done


def measure_monitor(server, repetitions, calibrated, run_body, max_retained_jobs):
    """Medians (ms) of each new calibration's first and second monitor request."""
    port, proc, data_dir = start_server(server, [], max_retained_jobs)
    try:
        record = monitor_record(port, run_body(0, calibrate(port, calibrated)))
        first, second = [], []
        for i in range(-1, repetitions):  # -1: warm-up
            body = json.dumps({"calibration_id": calibrate(port, calibrated),
                               "columns": MONITOR_COLUMNS, "new": record})
            built, kept = one_monitor(port, body), one_monitor(port, body)
            if i >= 0:
                first.append(built)
                second.append(kept)
    finally:
        stop_server(proc, data_dir)
    return [statistics.median(first) * 1000], [statistics.median(second) * 1000]


class Counts:
    """A group of perf events and the rows made of their counts per run."""

    def __init__(self, events, rows):
        self.events = events
        self.rows = rows  # [(name, function of the events' counts per run, in events' order)]


CPU = Counts(["page-faults", "task-clock"],
             [("server page faults per run", lambda c: c[0]),
              ("server CPU ms per run", lambda c: c[1])])
# The server's sockets are written by ConnectionStream::write (server/connection.cpp) with send
# and sendmsg only; its write calls are log lines and an eventfd's wake-up.
SENDS = Counts(["syscalls:sys_enter_sendto", "syscalls:sys_enter_sendmsg"],
               [("server send calls per run", sum)])


def perf_stat(pid, path, events):
    """`perf stat` of the server's `events` into `path`, until SIGINT."""
    if shutil.which("perf") is None:
        raise SystemExit("--cpu and --sends need perf (Debian: linux-perf)")
    proc = subprocess.Popen(["perf", "stat", "-x", ",", "-e", ",".join(events),
                             "-p", str(pid), "-o", path],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    time.sleep(0.3)  # perf attaches
    if proc.poll() is not None:
        raise SystemExit("perf stat failed: " + proc.stderr.read().strip())
    return proc


def perf_report(proc, path, events, repetitions):
    """Each of `events` counted by perf_stat, per repetition."""
    proc.send_signal(signal.SIGINT)
    proc.wait()
    counts = {}
    with open(path) as f:
        for line in f:
            fields = line.strip().split(",")
            # value, unit, event (":u" appended when perf may count user space only)
            if len(fields) > 2 and not line.startswith("#") and fields[0][:1].isdigit():
                for event in events:
                    if fields[2] == event or fields[2].startswith(event + ":u"):
                        counts[event] = float(fields[0])
    if len(counts) < len(events):
        raise SystemExit("perf stat did not count " + ", ".join(e for e in events if e not in counts)
                         + ": " + open(path).read().strip())
    return [counts[e] / repetitions for e in events]


def measure(server, options, repetitions, bodies, max_retained_jobs, calibrated=None, counts=(),
            pause_s=0.0):
    """The three medians in ms, then the rows of each group of `counts` (means per run)."""
    port, proc, data_dir = start_server(server, options, max_retained_jobs)
    try:
        if calibrated is not None:
            calibration_id = calibrate(port, calibrated)
            bodies = (lambda b: lambda i: b(i, calibration_id))(bodies)
        one_run(port, bodies(-1))  # warm-up (first renderer-free run, caches)
        perf_path = os.path.join(data_dir, "perf.csv")
        flat = [e for group in counts for e in group.events]
        stat = perf_stat(proc.pid, perf_path, flat) if flat else None
        samples = []
        for i in range(repetitions):
            samples.append(one_run(port, bodies(i)))
            time.sleep(pause_s)
        per_run = perf_report(stat, perf_path, flat, repetitions) if stat else []
    finally:
        stop_server(proc, data_dir)
    medians = [statistics.median(s[i] for s in samples) * 1000 for i in range(3)]
    counted = dict(zip(flat, per_run))
    for group in counts:
        values = [counted[e] for e in group.events]
        medians += [row(values) for _, row in group.rows]
    return medians


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", default=os.path.join(ROOT, "build", "bin", "subfdc-server"))
    ap.add_argument("--repetitions", type=int, default=21)
    ap.add_argument("--duration-s", type=float, default=60)
    ap.add_argument("--compare", choices=["persist", "basis-cache", "judge", "judge-monitor"], default="persist")
    ap.add_argument("--cpu", action="store_true",
                    help="also the server's page faults and CPU ms per run (perf stat)")
    ap.add_argument("--sends", action="store_true",
                    help="also the server's send system calls per run (perf stat, tracepoints)")
    ap.add_argument("--max-retained-jobs", type=int, default=1000,
                    help="the server's --max-retained-jobs: below the repetitions, runs are "
                         "evicted as new ones come (its default is 64)")
    ap.add_argument("--pause-s", type=float, default=0.0,
                    help="idle time after each run, so that a run does not meet the last one's end")

    a = ap.parse_args()

    def body(fault_s):
        return json.dumps({"scenario": {"maneuver": {"duration_s": a.duration_s},
                                        "faults": [{"kind": "stern_plane_jam",
                                                    "time_s": fault_s}]}})

    calibrated = None
    if a.compare == "persist":
        configurations = (["--persist", "off"], ["--persist", "on"])
        bodies = (lambda i: body(a.duration_s / 2),) * 2
    elif a.compare == "basis-cache":
        configurations = (["--basis-cache-bytes", "0"], [])
        bodies = (lambda i: body(a.duration_s / 4 + 0.5 * (i + 1)),) * 2
    else:  # judge, judge-monitor
        calibrated = {"maneuver": {"duration_s": a.duration_s},
                      "noise": {"variables": [{"variable": "depth", "distribution": "uniform",
                                               "amplitude_ft": 0.224}]}}

        def judged(alpha):
            def make(i, calibration_id):
                faults = [{"kind": "rudder_jam", "time_s": a.duration_s / 2}]
                return json.dumps({"scenario": {**calibrated, "faults": faults},
                                   "detector": {"calibration_id": calibration_id,
                                                "alpha": alpha(i)}})
            return make

        configurations = ([], [])
        bodies = (judged(lambda i: 0.05 if i % 2 else 0.04), judged(lambda i: 0.05))
    if a.compare == "judge-monitor":
        off, on = measure_monitor(a.server, a.repetitions, calibrated, bodies[1],
                                  a.max_retained_jobs)
        rows = ["POST /v1/monitor -> 200"]
    else:
        counts = ([CPU] if a.cpu else []) + ([SENDS] if a.sends else [])
        off, on = (measure(a.server, configurations[i], a.repetitions, bodies[i],
                           a.max_retained_jobs, calibrated, counts, a.pause_s) for i in (0, 1))
        rows = ["POST -> 201", "POST -> first block", "POST -> result"]
        rows += [name for group in counts for name, _ in group.rows]
    print(f"{a.duration_s:g} s run: ms, medians of {a.repetitions}; counts, means per run")
    print(f"{'':28} {a.compare + ' off':>18} {a.compare + ' on':>18} {'on/off':>8}")
    for name, x, y in zip(rows, off, on):
        print(f"{name:28} {x:18.2f} {y:18.2f} {y / x:8.2f}")


if __name__ == "__main__":
    main()
