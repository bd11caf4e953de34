#!/usr/bin/env python3
"""Bounded load test of subfdc-server on loopback (docs/reliability.md, "Load and faults").

wrk holds CONNECTIONS connections on the read endpoints for DURATION seconds while a second
client submits one short run every SUBMIT_INTERVAL seconds; a probe times /healthz every 100 ms
and a sampler reads the server's resident memory every second. Prints one JSON summary and
exits 1 when a request failed other than with a documented 429/503 carrying Retry-After, or
/healthz ever took 100 ms or more.

Not run in CI (it takes a minute and both cores); see docs/reliability.md for the figures.
usage: tests/load/load_test.py [--server build/bin/subfdc-server] [--duration 60]
       [--connections 256] [--submit-interval 0.5] [-- extra server options]
"""
import argparse
import atexit
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import threading
import time
import urllib.error
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def request(base, method, path, body=None, timeout=10):
    data = json.dumps(body).encode() if body is not None else None
    req = urllib.request.Request(base + path, data=data, method=method,
                                 headers={"Content-Type": "application/json"} if data else {})
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            return r.status, dict(r.headers), r.read()
    except urllib.error.HTTPError as e:
        return e.code, dict(e.headers), e.read()


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def percentile(values, q):
    values = sorted(values)
    return values[min(len(values) - 1, int(q * len(values)))] if values else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--server", default=os.path.join(ROOT, "build", "bin", "subfdc-server"))
    ap.add_argument("--duration", type=int, default=60)
    ap.add_argument("--connections", type=int, default=256)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--submit-interval", type=float, default=0.5)
    ap.add_argument("server_args", nargs="*")
    a = ap.parse_args()

    port = free_port()
    base = f"http://127.0.0.1:{port}"
    log = open(os.path.join(os.environ.get("TMPDIR", "/tmp"), f"subfdc-load-{port}.log"), "w")
    # A data directory of its own (the jobs database), removed at the end.
    data_dir = tempfile.mkdtemp(prefix="subfdc-load-")
    atexit.register(shutil.rmtree, data_dir, True)
    server = subprocess.Popen([a.server, "--port", str(port), "--data-dir", data_dir,
                               *a.server_args],
                              stdout=subprocess.DEVNULL, stderr=log)
    try:
        for _ in range(200):
            try:
                if request(base, "GET", "/healthz", timeout=1)[0] == 200:
                    break
            except OSError:
                time.sleep(0.05)
        run = {"scenario": {"maneuver": {"duration_s": 60},
                            "faults": [{"kind": "stern_plane_jam", "time_s": 30}]}}
        status, _, body = request(base, "POST", "/v1/runs", run)
        assert status == 201, (status, body)
        run_id = json.loads(body)["id"]
        while json.loads(request(base, "GET", f"/v1/runs/{run_id}")[2])["state"] in ("queued", "running"):
            time.sleep(0.1)

        stop = threading.Event()
        submissions, health_ms, rss = {}, [], []
        bad = []

        def submitter():
            while not stop.is_set():
                try:
                    st, headers, _ = request(base, "POST", "/v1/runs", run)
                except OSError as e:
                    st, headers = f"error: {e}", {}
                submissions[st] = submissions.get(st, 0) + 1
                if st not in (201, 429, 503) or (st in (429, 503) and "Retry-After" not in headers):
                    bad.append(("POST /v1/runs", st))
                stop.wait(a.submit_interval)

        def prober():
            while not stop.is_set():
                start = time.perf_counter()
                try:
                    st = request(base, "GET", "/healthz", timeout=5)[0]
                except OSError as e:
                    st = f"error: {e}"
                health_ms.append((time.perf_counter() - start) * 1000.0)
                if st != 200:
                    bad.append(("GET /healthz", st))
                stop.wait(0.1)

        def sampler():
            t0 = time.monotonic()
            while not stop.is_set():
                rss.append((round(time.monotonic() - t0, 1), rss_kib(server.pid)))
                stop.wait(1.0)

        workers = [threading.Thread(target=f) for f in (submitter, prober, sampler)]
        for w in workers:
            w.start()
        wrk_cmd = ["wrk", f"-t{a.threads}", f"-c{a.connections}", f"-d{a.duration}s", "--timeout", "10s",
                   "-s", os.path.join(HERE, "reads.lua"), base]
        out = subprocess.run(wrk_cmd, capture_output=True, text=True,
                             env={**os.environ, "RUN_ID": run_id}).stdout
        stop.set()
        for w in workers:
            w.join()
        wrk = json.loads(next(l for l in out.splitlines() if l.startswith("WRK_JSON "))[9:])
        # The run the reads name is the oldest finished job: once the retention limit removed it,
        # its paths answer the documented 404. Any other status is a failure.
        evicted = request(base, "GET", f"/v1/runs/{run_id}")[0] == 404
        for st, n in wrk["statuses"].items():
            if st == "404" and evicted:
                continue
            if st == "no-retry-after" or not (st.startswith("2") or st in ("429", "503")):
                bad.append(("wrk", st, n))
        if any(wrk["socket_errors"].values()):
            bad.append(("wrk socket errors", wrk["socket_errors"]))
        third = len(rss) // 3
        summary = {
            "command": " ".join(wrk_cmd),
            "server_args": a.server_args,
            "wrk": wrk,
            "submissions": {str(k): v for k, v in submissions.items()},
            "healthz_ms": {"n": len(health_ms), "p50": percentile(health_ms, 0.5),
                           "p99": percentile(health_ms, 0.99), "max": max(health_ms)},
            "rss_mib": {"start": rss[0][1] / 1024, "max": max(r for _, r in rss) / 1024,
                        "last_third_min": min(r for _, r in rss[-third:]) / 1024 if third else None,
                        "last_third_max": max(r for _, r in rss[-third:]) / 1024 if third else None,
                        "samples": [(t, round(r / 1024, 1)) for t, r in rss[::5]]},
            "read_run_evicted": evicted,
            "load_average": os.getloadavg(),
            "failures": bad,
        }
        if summary["healthz_ms"]["max"] >= 100.0:
            bad.append(("healthz slower than 100 ms", summary["healthz_ms"]["max"]))
        print(json.dumps(summary, indent=1, default=str))
        return 1 if bad else 0
    finally:
        server.terminate()
        server.wait(timeout=60)
        log.close()


if __name__ == "__main__":
    sys.exit(main())
