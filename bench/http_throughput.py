#!/usr/bin/env python3
"""Requests per second of subfdc-server beside nginx serving a static file, in one command.

Starts nginx on its own configuration (a temporary prefix, a free loopback port, no root needed)
serving one small static file, and subfdc-server on a free loopback port with a data directory of
its own; posts one run to the server (--runs: more) and waits for each to succeed, so
/v1/runs/{id} exists (the first) and GET /v1/runs lists them. Then,
per repetition, wrk holds CONNECTIONS keep-alive connections with THREADS threads for DURATION
seconds on each target in turn: nginx's file, GET /healthz, GET /v1/runs/{id}, GET /v1/runs.
Prints each repetition, then the medians over the repetitions: requests/s, wrk's p50/p99/max
latency, errors (socket errors plus answers other than 2xx/3xx), and requests/s against nginx's
in the same repetition (median of those ratios). The load average is printed beside each
repetition, since every process here (wrk, nginx, the server) shares the machine's cores.

nginx runs with worker_processes auto (one per core) and its access log on (to a file), as
Debian's default configuration has them; the file is the body /healthz answers
({"status":"ok"}, application/json), so both answer the same bytes.

Needs wrk and nginx (scripts/install-deps.sh --bench).
usage: bench/http_throughput.py [--server build/bin/subfdc-server] [--repetitions 5]
       [--duration 10] [--connections 256] [--threads 2] [--targets nginx,healthz,run,runs]
       [--runs 1] [-- extra server options]
"""
import argparse
import json
import os
import shutil
import socket
import statistics
import subprocess
import sys
import tempfile
import time
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BODY = b'{"status":"ok"}'


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port, proc, what):
    for _ in range(400):
        if proc.poll() is not None:
            sys.exit(f"http_throughput: {what} exited with {proc.returncode}")
        try:
            socket.create_connection(("127.0.0.1", port), timeout=0.2).close()
            return
        except OSError:
            time.sleep(0.05)
    sys.exit(f"http_throughput: {what} does not listen on port {port}")


def start_nginx(nginx, root):
    """nginx on a free port under `root` (config, pid, logs, temp folders, the file)."""
    port = free_port()
    html = os.path.join(root, "html")
    os.makedirs(html)
    with open(os.path.join(html, "status.json"), "wb") as f:
        f.write(BODY)
    # Workers run as nobody when started by root: they must reach the file (mkdtemp makes 0700).
    for d in (os.path.dirname(root), root, html):
        os.chmod(d, 0o755)
    conf = os.path.join(root, "nginx.conf")
    with open(conf, "w") as f:
        f.write(f"""daemon off;
worker_processes auto;
pid {root}/nginx.pid;
error_log {root}/error.log warn;
events {{ worker_connections 4096; }}
http {{
  types {{ application/json json; }}
  access_log {root}/access.log;
  client_body_temp_path {root}/client_body;
  proxy_temp_path {root}/proxy;
  fastcgi_temp_path {root}/fastcgi;
  uwsgi_temp_path {root}/uwsgi;
  scgi_temp_path {root}/scgi;
  server {{
    listen 127.0.0.1:{port};
    root {html};
  }}
}}
""")
    proc = subprocess.Popen([nginx, "-p", root, "-e", os.path.join(root, "error.log"), "-c", conf],
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wait_for_port(port, proc, "nginx")
    return proc, port


def start_server(server, data_dir, extra):
    port = free_port()
    log = open(os.path.join(data_dir, "server.log"), "w")
    proc = subprocess.Popen([server, "--port", str(port), "--data-dir", data_dir, *extra],
                            stdout=subprocess.DEVNULL, stderr=log)
    wait_for_port(port, proc, "subfdc-server")
    return proc, port


def submit_run(port):
    """Posts a 60 s run with a stern plane jam; returns its path once it succeeded."""
    base = f"http://127.0.0.1:{port}"
    body = json.dumps({"scenario": {"maneuver": {"duration_s": 60},
                                    "faults": [{"kind": "stern_plane_jam", "time_s": 30}]}})
    req = urllib.request.Request(base + "/v1/runs", data=body.encode(), method="POST",
                                 headers={"Content-Type": "application/json"})
    with urllib.request.urlopen(req, timeout=10) as r:
        location = r.headers["Location"]
    for _ in range(600):
        with urllib.request.urlopen(base + location, timeout=10) as r:
            status = json.loads(r.read())
        if status["state"] == "succeeded":
            return location
        if status["state"] in ("failed", "cancelled"):
            sys.exit(f"http_throughput: the run ended {status['state']}")
        time.sleep(0.05)
    sys.exit("http_throughput: the run did not finish in 30 s")


def body_bytes(url):
    with urllib.request.urlopen(url, timeout=10) as r:
        return len(r.read())


def run_wrk(wrk, url, a):
    out = subprocess.run([wrk, f"-t{a.threads}", f"-c{a.connections}", f"-d{a.duration}s",
                          "--timeout", "10s", "-s", os.path.join(HERE, "http_summary.lua"), url],
                         capture_output=True, text=True, check=True).stdout
    line = next(l for l in out.splitlines() if l.startswith("WRK_JSON "))
    r = json.loads(line[len("WRK_JSON "):])
    r["rps"] = r["requests"] / r["duration_s"]
    r["errors"] = r["connect"] + r["read"] + r["write"] + r["timeout"] + r["status"]
    return r


def fmt_row(name, r, nginx_rps):
    ratio = f"{r['rps'] / nginx_rps:6.2f}" if nginx_rps else "     -"
    return (f"{name:18} {r['rps']:10.0f} {r['p50_ms']:8.2f} {r['p99_ms']:8.2f} {r['max_ms']:8.1f}"
            f" {r['errors']:7d} {ratio}")


HEADER = f"{'target':18} {'requests/s':>10} {'p50 ms':>8} {'p99 ms':>8} {'max ms':>8} " \
         f"{'errors':>7} {'/nginx':>6}"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--server", default=os.path.join(ROOT, "build", "bin", "subfdc-server"))
    ap.add_argument("--nginx", default=shutil.which("nginx") or "/usr/sbin/nginx")
    ap.add_argument("--wrk", default=shutil.which("wrk") or "wrk")
    ap.add_argument("--repetitions", type=int, default=5)
    ap.add_argument("--duration", type=int, default=10, help="seconds per wrk run")
    ap.add_argument("--connections", type=int, default=256)
    ap.add_argument("--threads", type=int, default=2, help="wrk threads")
    ap.add_argument("--targets", default="nginx,healthz,run,runs")
    ap.add_argument("--runs", type=int, default=1, help="runs posted before the load")
    ap.add_argument("server_args", nargs="*", help="extra subfdc-server options (after --)")
    a = ap.parse_args()
    for tool in (a.nginx, a.wrk, a.server):
        if not shutil.which(tool):
            sys.exit(f"http_throughput: {tool} not found (scripts/install-deps.sh --bench)")

    root = tempfile.mkdtemp(prefix="subfdc-http-bench-")
    procs = []
    try:
        nginx, nginx_port = start_nginx(a.nginx, os.path.join(root, "nginx"))
        procs.append(nginx)
        data_dir = os.path.join(root, "server")
        os.makedirs(data_dir)
        server, port = start_server(a.server, data_dir, a.server_args)
        procs.append(server)
        run = submit_run(port)
        for _ in range(a.runs - 1):  # more entries for GET /v1/runs to list
            submit_run(port)
        base = f"http://127.0.0.1:{port}"
        urls = {"nginx": f"http://127.0.0.1:{nginx_port}/status.json",
                "healthz": base + "/healthz", "run": base + run, "runs": base + "/v1/runs"}
        names = {"nginx": "nginx static file", "healthz": "GET /healthz",
                 "run": "GET /v1/runs/{id}", "runs": "GET /v1/runs"}
        targets = a.targets.split(",")
        for t in targets:
            if t not in urls:
                sys.exit(f"http_throughput: unknown target {t} (nginx, healthz, run, runs)")
        print(f"wrk -t{a.threads} -c{a.connections} -d{a.duration}s, {a.repetitions} "
              f"repetitions, {a.runs} run(s) posted; server options: "
              f"{' '.join(a.server_args) or '(defaults)'}")
        print("body bytes: " + ", ".join(f"{names[t]} {body_bytes(urls[t])}" for t in targets))
        results = {t: [] for t in targets}
        ratios = {t: [] for t in targets}
        for i in range(a.repetitions):
            print(f"\nrepetition {i + 1}, load average {os.getloadavg()[0]:.2f} at its start")
            print(HEADER)
            rep = {}
            for t in targets:
                rep[t] = run_wrk(a.wrk, urls[t], a)
                results[t].append(rep[t])
            nginx_rps = rep["nginx"]["rps"] if "nginx" in rep else 0
            for t in targets:
                if nginx_rps:
                    ratios[t].append(rep[t]["rps"] / nginx_rps)
                print(fmt_row(names[t], rep[t], nginx_rps))
        print(f"\nmedians of {a.repetitions} (errors: the sum), load average "
              f"{os.getloadavg()[0]:.2f} at the end")
        print(HEADER)
        for t in targets:
            m = {k: statistics.median(r[k] for r in results[t])
                 for k in ("rps", "p50_ms", "p99_ms", "max_ms")}
            m["errors"] = sum(r["errors"] for r in results[t])
            ratio = f"{statistics.median(ratios[t]):6.2f}" if ratios[t] else "     -"
            print(fmt_row(names[t], m, 0)[:-6] + ratio)
        if server.poll() is not None:
            sys.exit(f"http_throughput: the server exited with {server.returncode}")
    finally:
        for p in procs:
            p.terminate()
            try:
                p.wait(timeout=15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        shutil.rmtree(root, True)


if __name__ == "__main__":
    main()
