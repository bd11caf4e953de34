#!/usr/bin/env python3
"""Latency of subfdc-server on loopback in two configurations, in one command.

--compare persist (the default): the jobs database off and on. --compare basis-cache: the cache
of recorded basis runs off (--basis-cache-bytes 0) and on (its default); each repetition then
jams the stern plane at another time (duration / 4 + 0.5 s per repetition), so the runs share
their scenario's basis run but not their results. --compare judge: runs judged by a calibration
(one made first, on each server: the run's scenario with the paper's depth noise, 20 + 10 runs);
"off" alternates the run's detector alpha between 0.05 and 0.04 so that the calibration's kept
judge is rebuilt for every run, as it was for each before the judge was kept, "on" keeps alpha.

For each configuration a fresh server is started (its own data directory) and, per repetition,
one run is posted and its block stream read: POST -> 201, POST -> first streamed block, POST ->
end of the stream (the result). Medians over the repetitions, and the ratio on / off.

usage: bench/server_latency.py [--server build/bin/subfdc-server] [--repetitions 21]
                               [--duration-s 60] [--compare persist|basis-cache|judge]
"""
import argparse
import http.client
import json
import os
import shutil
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
    return created, first, done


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


def measure(server, options, repetitions, bodies, calibrated=None):
    port = free_port()
    data_dir = tempfile.mkdtemp(prefix="subfdc-latency-")
    proc = subprocess.Popen([server, "--port", str(port), "--data-dir", data_dir,
                             "--max-retained-jobs", "1000", *options],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(200):
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError:
                time.sleep(0.05)
        if calibrated is not None:
            calibration_id = calibrate(port, calibrated)
            bodies = (lambda b: lambda i: b(i, calibration_id))(bodies)
        one_run(port, bodies(-1))  # warm-up (first renderer-free run, caches)
        samples = [one_run(port, bodies(i)) for i in range(repetitions)]
    finally:
        proc.terminate()
        proc.wait()
        shutil.rmtree(data_dir, True)
    return [statistics.median(s[i] for s in samples) * 1000 for i in range(3)]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", default=os.path.join(ROOT, "build", "bin", "subfdc-server"))
    ap.add_argument("--repetitions", type=int, default=21)
    ap.add_argument("--duration-s", type=float, default=60)
    ap.add_argument("--compare", choices=["persist", "basis-cache", "judge"], default="persist")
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
    else:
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
    off = measure(a.server, configurations[0], a.repetitions, bodies[0], calibrated)
    on = measure(a.server, configurations[1], a.repetitions, bodies[1], calibrated)
    print(f"{a.duration_s:g} s run, median of {a.repetitions} (ms)")
    print(f"{'':28} {a.compare + ' off':>18} {a.compare + ' on':>18} {'on/off':>8}")
    for name, x, y in zip(["POST -> 201", "POST -> first block", "POST -> result"], off, on):
        print(f"{name:28} {x:18.2f} {y:18.2f} {y / x:8.2f}")


if __name__ == "__main__":
    main()
