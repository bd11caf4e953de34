#!/usr/bin/python3
"""CTest driver: `subfdc monitor` on bad input exits 2 with a message naming the problem.

Usage: monitor_bad_input.py SUBFDC_BINARY WORK_DIR
"""
import os
import subprocess
import sys


def main(argv):
    subfdc, work = argv[1], argv[2]
    os.makedirs(work, exist_ok=True)

    def write(name, text):
        path = os.path.join(work, name)
        with open(path, "w") as f:
            f.write(text)
        return path

    lines = [f"{0.125 * i},{i * i % 7},{(3 * i) % 5},{i % 4}\n" for i in range(60)]
    rows = "".join(lines)
    head, tail = "".join(lines[:40]), "".join(lines[40:])
    good = write("good.csv", "t_s,a,b,c\n" + rows)
    ragged = write("ragged.csv", "t_s,a,b,c\n" + head + "1,2,3\n" + tail)
    text = write("text.csv", "t_s,a,b,c\n" + head + "1,2,x,4\n" + tail)
    nan = write("nan.csv", "t_s,a,b,c\n" + head + "1,2,nan,4\n" + tail)
    short = write("short.csv", "t_s,a,b,c\n" + "".join(lines[:50]))
    dup = write("dup.csv", "t_s,a,a,c\n" + rows)
    back = write("backwards.csv", "t_s,a,b,c\n" + rows.replace("0.125,", "9.0,", 1))
    empty = write("empty.csv", "")
    base = ["--group", "g=k:a,b", "--n-obsv", "11", "--n-var", "2", "--alpha", "0.05"]

    def files(b, d):
        return ["--basis", b, "--data", d]

    cases = [
        (files(good, "/nonexistent.csv") + base, "cannot open"),
        (files(good, ragged) + base, "fields"),
        (files(good, text) + base, "not a finite number"),
        (files(nan, good) + base, "not a finite number"),
        (files(good, short) + base, "rows"),
        (files(dup, good) + base, "twice"),
        (files(empty, good) + base, "empty"),
        (files(good, back) + base + ["--time-column", "t_s"], "strictly increasing"),
        (files(good, good) + base + ["--time-column", "when"], "no column named"),
        (files(good, good) + ["--group", "g=k:a,zz"] + base[2:], "no column named \"zz\""),
        (files(good, good) + ["--group", "g:a,b"] + base[2:], "NAME=CLASS"),
        (files(good, good) + base[:2] + ["--group", "g=k:c"] + base[2:], "duplicates"),
        (files(good, good) + base[:2] + ["--n-obsv", "2", "--n-var", "2", "--alpha", "0.05"],
         "n_obsv"),
        (files(good, good) + base[:2] + ["--n-obsv", "11", "--n-var", "3", "--alpha", "0.05"],
         "n_var"),
        (files(good, good) + base[:-1] + ["1.5"], "alpha"),
        (files(good, good) + base[:-1] + ["0"], "alpha"),
        (files(good, good) + base[:-1] + ["abc"], "not a valid number"),
        (files(good, good) + base + ["--parallel-analysis"], "exactly one"),
        (files(good, good) + base[:6], "--alpha"),
        (files(good, good) + base + ["--format", "xml"], "csv or json"),
        (files(good, good) + base + ["--std-floor", "a=-1"], "std_floor"),
        (files(good, good) + base + ["--std-floor", "c=1"], "not in any --group"),
        (files(good, good) + base + ["--resolution", "a=-1"], "resolution"),
        (files(good, good) + base + ["--resolution", "a=nan"], "resolution"),
        (files(good, good) + base + ["--resolution", "c=1"], "not in any --group"),
        (files(good, good) + base + ["--resolution", "a"], "expected COLUMN=VALUE"),
        (files(good, good) + base + ["--rows-out", "/nonexistent/dir/x.csv"], "cannot open"),
        (files(good, good) + base + ["--bogus"], "unknown argument"),
        (files(good, good) + base + ["--n-obsv"], "missing value"),
    ]
    failures = 0
    for args, expected in cases:
        proc = subprocess.run([subfdc, "monitor", *args], capture_output=True, text=True)
        if proc.returncode != 2 or expected not in proc.stderr:
            failures += 1
            print(f"FAIL {args}: exit {proc.returncode}, stderr {proc.stderr!r}; "
                  f"expected exit 2 and {expected!r}")
    ok = subprocess.run([subfdc, "monitor", *files(good, good), *base], capture_output=True,
                        text=True)
    if ok.returncode != 0 or not ok.stdout.startswith("index,first_sample,last_sample,"):
        failures += 1
        print("FAIL: the good invocation did not succeed:", ok.returncode, ok.stderr)
    helped = subprocess.run([subfdc, "monitor", "--help"], capture_output=True, text=True)
    if helped.returncode != 0 or "--parallel-analysis" not in helped.stdout:
        failures += 1
        print("FAIL: monitor --help")
    print(f"{len(cases)} bad invocations checked, {failures} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
