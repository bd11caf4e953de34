#!/usr/bin/env python3
"""Time of the first figure a freshly started subfdc-server draws, with and without the renderer
warm-up (--warm-renderers on / off), in one command.

Per start: a fresh server (its own data directory) is started; once GET /readyz answers 200 with
"rendering": "ready" (with the warm-up, when it has ended) a 60 s run is posted and its block
stream read to the end; then GET .../plots/statistics.png is timed from the request to the last
byte (the server renders it on this first request), then trajectory.png and timeseries.png the
same way. Medians over the starts, and the ratio off / on. As a check, the script counts the
starts whose log had the warm-up's "renderers_warm" line before the first plot request.

usage: bench/first_figure.py [--server build/bin/subfdc-server] [--starts 7]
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
FIGURES = ["statistics.png", "trajectory.png", "timeseries.png"]
RUN = json.dumps({"scenario": {"maneuver": {"duration_s": 60},
                               "faults": [{"kind": "stern_plane_jam", "time_s": 30}]}})


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def get(conn, path):
    start = time.perf_counter()
    conn.request("GET", path)
    res = conn.getresponse()
    body = res.read()
    return res.status, body, time.perf_counter() - start


def one_start(server, warm):
    port = free_port()
    data_dir = tempfile.mkdtemp(prefix="subfdc-first-figure-")
    log_path = os.path.join(data_dir, "server.log")
    with open(log_path, "w") as log:
        proc = subprocess.Popen([server, "--port", str(port), "--data-dir", data_dir,
                                 "--warm-renderers", warm], stdout=log, stderr=log)
    try:
        conn = None
        for _ in range(2000):
            try:
                conn = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
                status, body, _ = get(conn, "/readyz")
                if status == 200 and json.loads(body)["rendering"] == "ready":
                    break
            except OSError:
                pass
            time.sleep(0.01)
        conn.request("POST", "/v1/runs", body=RUN, headers={"Content-Type": "application/json"})
        res = conn.getresponse()
        location = res.getheader("Location")
        res.read()
        assert res.status == 201, res.status
        status, _, _ = get(conn, location + "/blocks")  # the whole stream: the run has ended
        assert status == 200, status
        with open(log_path) as log:
            warm_before_plot = '"renderers_warm"' in log.read()
        times = {}
        for figure in FIGURES:
            status, body, seconds = get(conn, f"{location}/plots/{figure}")
            assert status == 200 and body[:4] == b"\x89PNG", (figure, status)
            times[figure] = seconds * 1000
        conn.close()
    finally:
        proc.terminate()
        proc.wait()
    shutil.rmtree(data_dir, True)
    return times, warm_before_plot


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", default=os.path.join(ROOT, "build", "bin", "subfdc-server"))
    ap.add_argument("--starts", type=int, default=7)
    args = ap.parse_args()
    medians = {}
    for warm in ["on", "off"]:
        starts = [one_start(args.server, warm) for _ in range(args.starts)]
        samples = [t for t, _ in starts]
        if warm == "on":
            print(f"warm-up had ended before the first plot request in "
                  f"{sum(w for _, w in starts)} of {len(starts)} starts")
        medians[warm] = {f: statistics.median(s[f] for s in samples) for f in FIGURES}
        for f in FIGURES:
            values = ", ".join(f"{s[f]:.0f}" for s in samples)
            print(f"--warm-renderers {warm:3s} {f:15s} median {medians[warm][f]:7.1f} ms"
                  f"  ({values})")
    for f in FIGURES:
        print(f"{f}: off / on = {medians['off'][f] / medians['on'][f]:.2f}x")


if __name__ == "__main__":
    main()
