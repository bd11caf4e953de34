#!/usr/bin/env python3
"""Latency of subfdc-server on loopback, with the jobs database on and off, in one command.

For each configuration a fresh server is started (its own data directory) and, per repetition,
one run is posted and its block stream read: POST -> 201, POST -> first streamed block, POST ->
end of the stream (the result). Medians over the repetitions, and the ratio persist on / off.

usage: bench/server_latency.py [--server build/bin/subfdc-server] [--repetitions 21]
                               [--duration-s 60]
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


def measure(server, persist, repetitions, body):
    port = free_port()
    data_dir = tempfile.mkdtemp(prefix="subfdc-latency-")
    proc = subprocess.Popen([server, "--port", str(port), "--data-dir", data_dir, "--persist",
                             persist, "--max-retained-jobs", "1000"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        for _ in range(200):
            try:
                socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
                break
            except OSError:
                time.sleep(0.05)
        one_run(port, body)  # warm-up (first renderer-free run, caches)
        samples = [one_run(port, body) for _ in range(repetitions)]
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
    a = ap.parse_args()
    body = json.dumps({"scenario": {"maneuver": {"duration_s": a.duration_s},
                                    "faults": [{"kind": "stern_plane_jam",
                                                "time_s": a.duration_s / 2}]}})
    off = measure(a.server, "off", a.repetitions, body)
    on = measure(a.server, "on", a.repetitions, body)
    print(f"{a.duration_s:g} s run, median of {a.repetitions} (ms)")
    print(f"{'':28} {'persist off':>12} {'persist on':>12} {'on/off':>8}")
    for name, x, y in zip(["POST -> 201", "POST -> first block", "POST -> result"], off, on):
        print(f"{name:28} {x:12.2f} {y:12.2f} {y / x:8.2f}")


if __name__ == "__main__":
    main()
