#!/usr/bin/env python3
"""Re-measures the simulation figures that docs/design-notes.md rests on, from the samples CSV of
`subfdc run` (deterministic: the same binary gives the same figures).

- Vehicle length: for each length, the largest rudder, stern plane and bow plane angle, roll and
  pitch of the basis vehicle on the paper's maneuver, the last time any surface moved by more
  than 1e-5 deg in one sample (the rule of tests/sim/test_twin_simulation.cpp) and the final
  depth (its offset from 600 ft is what the missing integral action leaves).
- Noise: with the paper's depth noise (uniform +-0.224 ft) and no fault, the standard deviation
  of real minus basis pitch, roll and yaw over the whole run, and its autocorrelation at a lag
  of 1 s, for each seed.
- Jam signatures: real minus basis yaw 1, 2 and 5 s after a noise-free rudder jam at 250 s, and
  real minus basis pitch at the same times after a noise-free stern plane jam at 250 s.
- Jam size under noise: with the depth noise and a stern plane jam at 250 s, the angle the real
  vehicle's stern plane is frozen at minus the noise-free basis vehicle's stern plane at that
  sample, for each seed.

usage: bench/design_findings.py [--build build] [--lengths 5.3,53,106] [--seeds 1,2,3]
"""
import argparse
import csv
import os
import statistics
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SURFACES = ("rudder", "stern_plane", "bow_plane")
SAMPLES_PER_SECOND = 8  # the paper's 0.125 s sample time


def run_samples(subfdc, folder, name, args):
    path = os.path.join(folder, name + ".csv")
    subprocess.run([subfdc, "run", *args, "--samples-out", path], check=True,
                   stdout=subprocess.DEVNULL)
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return [float(r[name]) for r in rows]


def length_figures(rows):
    largest = {s: max(abs(v) for v in column(rows, "basis_%s_deg" % s)) for s in SURFACES}
    last_move_s = 0.0
    for before, now in zip(rows, rows[1:]):
        if any(abs(float(now["basis_%s_deg" % s]) - float(before["basis_%s_deg" % s])) > 1e-5
               for s in SURFACES):
            last_move_s = float(now["t_s"])
    return (largest, max(abs(v) for v in column(rows, "basis_roll_deg")),
            max(abs(v) for v in column(rows, "basis_pitch_deg")), last_move_s,
            float(rows[-1]["basis_depth_ft"]))


def difference(rows, variable):
    return [r - b for r, b in zip(column(rows, "real_" + variable),
                                  column(rows, "basis_" + variable))]


def autocorrelation(values, lag):
    mean = statistics.fmean(values)
    centred = [v - mean for v in values]
    return (sum(a * b for a, b in zip(centred, centred[lag:])) /
            sum(a * a for a in centred))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--lengths", default="5.3,53,106")
    parser.add_argument("--seeds", default="1,2,3")
    args = parser.parse_args()
    subfdc = os.path.join(args.build, "bin", "subfdc")

    with tempfile.TemporaryDirectory() as folder:
        print("vehicle length (basis vehicle, paper maneuver, no fault):")
        for length in args.lengths.split(","):
            rows = run_samples(subfdc, folder, "length", ["--length-m", length])
            largest, roll, pitch, last_move_s, depth_ft = length_figures(rows)
            print("  %6s m: max rudder %.2f deg, stern plane %.2f deg, bow plane %.2f deg; "
                  "max roll %.2f deg, pitch %.2f deg; surfaces last move at %.3f s; "
                  "final depth %.3f ft" % (length, largest["rudder"], largest["stern_plane"],
                                           largest["bow_plane"], roll, pitch, last_move_s,
                                           depth_ft))

        print("real minus basis, depth noise +-0.224 ft, no fault (whole run; "
              "autocorrelation at 1 s):")
        for seed in args.seeds.split(","):
            rows = run_samples(subfdc, folder, "noise",
                               ["--depth-noise-ft", "0.224", "--seed", seed])
            parts = []
            for variable in ("pitch_deg", "roll_deg", "yaw_deg"):
                d = difference(rows, variable)
                parts.append("%s sd %.2e (%.2f)" % (variable, statistics.pstdev(d),
                                                    autocorrelation(d, SAMPLES_PER_SECOND)))
            print("  seed %s: %s" % (seed, ", ".join(parts)))

        for kind, variable in (("rudder_jam", "yaw_deg"), ("stern_plane_jam", "pitch_deg")):
            rows = run_samples(subfdc, folder, kind, ["--fault", kind + "@250"])
            d = dict(zip(column(rows, "t_s"), difference(rows, variable)))
            print("%s at 250 s, no noise: real minus basis %s " % (kind, variable) +
                  ", ".join("%.3e at %g s" % (d[t], t) for t in (251.0, 252.0, 255.0)))

        offsets = []
        for seed in args.seeds.split(","):
            rows = run_samples(subfdc, folder, "stern", ["--depth-noise-ft", "0.224", "--seed", seed,
                                                         "--fault", "stern_plane_jam@250"])
            at_jam = next(r for r in rows if float(r["t_s"]) == 250.0)
            offsets.append(float(at_jam["real_stern_plane_deg"]) -
                           float(at_jam["basis_stern_plane_deg"]))
        print("stern plane jam at 250 s under the depth noise: frozen angle minus basis angle, "
              "per seed: " + ", ".join("%+.3f deg" % o for o in offsets))


if __name__ == "__main__":
    main()
