"""End-to-end tests of the subfdc command-line tool: run, sweep, study, noise-study, plot.

Usage: cli_test.py PATH/TO/subfdc   (CTest passes the built binary)
"""
import csv
import json
import os
import struct
import subprocess
import sys
import tempfile
import unittest

SUBFDC = None


def run(*args, expect=0):
    proc = subprocess.run([SUBFDC, *args], capture_output=True, text=True, timeout=600)
    if proc.returncode != expect:
        raise AssertionError(f"subfdc {' '.join(args)} exited {proc.returncode}, expected {expect}\n"
                             f"stdout: {proc.stdout}\nstderr: {proc.stderr}")
    return proc


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n", f"{path} is not a PNG"
    return struct.unpack(">II", head[16:24])


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


class RunAndPlot(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="subfdc-cli-")
        cls.samples = os.path.join(cls.dir, "samples.csv")
        cls.blocks = os.path.join(cls.dir, "blocks.csv")
        cls.plots = os.path.join(cls.dir, "plots")
        cls.proc = run("run", "--duration-s", "300", "--fault", "stern_plane_jam@250",
                       "--samples-out", cls.samples, "--blocks-out", cls.blocks,
                       "--plot-dir", cls.plots)

    def test_summary_reports_a_correct_detection_after_the_fault(self):
        out = self.proc.stdout
        self.assertIn("outcome: correct", out)
        detected_at = float(out.split("detection: stern_plane_jam at ")[1].split(" s")[0])
        self.assertGreaterEqual(detected_at, 250.0)
        self.assertLess(detected_at, 280.0)

    def test_samples_table_has_units_in_its_names_and_one_row_per_sample(self):
        rows = read_csv(self.samples)
        self.assertEqual(len(rows), 2401)
        self.assertAlmostEqual(float(rows[0]["basis_depth_ft"]), 200.0, places=9)
        self.assertAlmostEqual(float(rows[-1]["t_s"]), 300.0)
        # Identical until the fault, different after it.
        before = [r for r in rows if float(r["t_s"]) <= 250.0]
        self.assertTrue(all(r["basis_depth_ft"] == r["real_depth_ft"] for r in before))
        self.assertNotEqual(rows[-1]["basis_depth_ft"], rows[-1]["real_depth_ft"])

    def test_blocks_table_decides_the_stern_plane_jam(self):
        rows = read_csv(self.blocks)
        self.assertEqual(len(rows), 2401 // 17)
        faults = [r for r in rows if r["decision"] == "fault"]
        self.assertTrue(faults)
        self.assertEqual(faults[0]["decided_class"], "stern_plane_jam")

    def test_run_writes_three_figures(self):
        for name in ("trajectory.png", "statistics.png", "timeseries.png"):
            self.assertEqual(png_size(os.path.join(self.plots, name)), (1200, 800))

    def test_plot_renders_each_figure_from_the_csv(self):
        for figure, flag, source in (("trajectory", "--samples", self.samples),
                                     ("timeseries", "--samples", self.samples),
                                     ("statistics", "--blocks", self.blocks)):
            out = os.path.join(self.dir, f"{figure}-from-csv.png")
            run("plot", figure, flag, source, "--out", out, "--width-px", "1000",
                "--height-px", "700", "--fault-time-s", "250")
            self.assertEqual(png_size(out), (1000, 700))


class Campaigns(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="subfdc-cli-")

    def test_sweep_writes_one_record_per_fault_time_and_its_figure(self):
        records = os.path.join(self.dir, "sweep.csv")
        plot = os.path.join(self.dir, "sweep.png")
        proc = run("sweep", "--kind", "rudder_jam", "--first-s", "100", "--last-s", "110",
                   "--step-s", "5", "--records-out", records, "--plot", plot, "--threads", "2")
        rows = read_csv(records)
        self.assertEqual([float(r["fault_time_s"]) for r in rows], [100.0, 105.0, 110.0])
        for r in rows:
            self.assertEqual(r["outcome"], "correct")
            self.assertGreaterEqual(float(r["delay_s"]), 0.0)
        self.assertIn("correct", proc.stdout)
        self.assertEqual(png_size(plot), (1200, 800))
        again = os.path.join(self.dir, "sweep-from-csv.png")
        run("plot", "sweep", "--records", records, "--out", again)
        self.assertEqual(png_size(again), (1200, 800))

    def test_sweep_records_do_not_depend_on_the_thread_count(self):
        one, two = (os.path.join(self.dir, f"{n}.csv") for n in ("one", "two"))
        args = ("sweep", "--first-s", "200", "--last-s", "201", "--step-s", "0.5", "--quiet")
        run(*args, "--threads", "1", "--records-out", one)
        run(*args, "--threads", "2", "--records-out", two)
        with open(one) as a, open(two) as b:
            self.assertEqual(a.read(), b.read())

    def test_study_runs_the_grid(self):
        records = os.path.join(self.dir, "study.csv")
        run("study", "--n-var-list", "1,2", "--extra-obsv-list", "10,20", "--alpha-list", "0.05",
            "--records-out", records)
        rows = read_csv(records)
        self.assertEqual([(r["n_var"], r["n_obsv"]) for r in rows],
                         [("1", "11"), ("1", "21"), ("2", "12"), ("2", "22")])
        plot = os.path.join(self.dir, "study.png")
        run("plot", "study", "--records", records, "--out", plot)
        self.assertEqual(png_size(plot), (1200, 800))

    def test_noise_study_runs_three_cases_per_seed(self):
        records = os.path.join(self.dir, "noise.csv")
        run("noise-study", "--seeds", "2", "--n-var", "1", "--records-out", records)
        rows = read_csv(records)
        self.assertEqual([r["fault_kind"] for r in rows],
                         ["stern_plane_jam", "rudder_jam", ""] * 2)  # no fault: empty cell
        self.assertEqual([r["noise_seed"] for r in rows], ["1"] * 3 + ["2"] * 3)


class RequestDocuments(unittest.TestCase):
    def test_printed_request_runs_back_the_same(self):
        d = tempfile.mkdtemp(prefix="subfdc-cli-")
        doc = run("run", "--print-request", "--fault", "rudder_jam@120", "--duration-s", "150").stdout
        path = os.path.join(d, "request.json")
        with open(path, "w") as f:
            f.write(doc)
        self.assertEqual(run("run", "--request", path).stdout,
                         run("run", "--fault", "rudder_jam@120", "--duration-s", "150").stdout)

    def test_realistic_preset_sets_a_sensor_on_every_channel_and_5_percent_mismatch(self):
        doc = json.loads(run("run", "--preset", "realistic", "--print-request").stdout)
        scenario = doc["scenario"]
        self.assertEqual(scenario["name"], "realistic")
        self.assertEqual(len(scenario["noise"]["variables"]), 8)
        self.assertEqual(scenario["model_mismatch"]["coefficient_fraction"], 0.05)
        # Later flags change it; --preset paper goes back to the paper's scenario.
        doc = json.loads(run("run", "--preset", "realistic", "--coefficient-mismatch", "0.1",
                             "--model-seed", "5", "--print-request").stdout)
        self.assertEqual(doc["scenario"]["model_mismatch"],
                         {"coefficient_fraction": 0.1, "weight_offset_fraction": 0, "seed": 5})
        self.assertEqual(run("run", "--preset", "realistic", "--preset", "paper",
                             "--print-request").stdout, run("run", "--print-request").stdout)

    def test_sensor_flag_takes_a_step_and_a_bias(self):
        doc = json.loads(run("run", "--noise", "pitch:gaussian:0.01:0.001:0.02",
                             "--print-request").stdout)
        self.assertEqual(doc["scenario"]["noise"]["variables"][0],
                         {"variable": "pitch", "distribution": "gaussian", "amplitude_deg": 0.01,
                          "quantization_deg": 0.001, "bias_deg": 0.02})

    def test_bad_request_document_names_the_pointer(self):
        d = tempfile.mkdtemp(prefix="subfdc-cli-")
        path = os.path.join(d, "bad.json")
        with open(path, "w") as f:
            f.write('{"scenario": {"maneuver": {"speed_kn": -3}}}')
        proc = run("run", "--request", path, expect=2)
        self.assertIn("/scenario/maneuver/speed_kn", proc.stderr)
        with open(path, "w") as f:
            f.write('{"scenario": ')
        self.assertIn("not valid JSON", run("run", "--request", path, expect=2).stderr)


class Recovery(unittest.TestCase):
    def test_recovery_flags_switch_and_print_the_recovery_section(self):
        proc = run("run", "--duration-s", "400", "--fault", "stern_plane_jam@250", "--recovery",
                   "--recovery-delay-s", "10", "--recovery-speed-kn", "8",
                   "--recovery-ramp-kn-s", "0.5")
        lines = [l for l in proc.stdout.splitlines() if l.startswith("recovery: ")]
        self.assertEqual(len(lines), 1, proc.stdout)
        section = json.loads(lines[0][len("recovery: "):])
        self.assertEqual(section["controller"], "stern_plane_jam")
        detection = float(proc.stdout.split("detection: stern_plane_jam at ")[1].split(" s")[0])
        self.assertGreaterEqual(section["switch_t_s"], detection + 10)
        self.assertAlmostEqual(section["speed_kn_after"], 8.0, places=9)

    def test_a_run_without_recovery_prints_no_section(self):
        proc = run("run", "--duration-s", "300", "--fault", "stern_plane_jam@250")
        self.assertNotIn("recovery", proc.stdout)

    def test_a_sweep_with_recovery_writes_the_figures_per_run_and_their_summary(self):
        folder = tempfile.mkdtemp(prefix="subfdc-recovery-")
        records = os.path.join(folder, "sweep.csv")
        proc = run("sweep", "--first-s", "100", "--last-s", "120", "--step-s", "10",
                   "--duration-s", "400", "--recovery", "--recovery-speed-kn", "6", "--quiet",
                   "--records-out", records)
        self.assertIn("recovery: 3 runs, 3 switched", proc.stdout)
        self.assertIn("peak depth excursion", proc.stdout)
        rows = read_csv(records)
        self.assertEqual(len(rows), 3)
        for row in rows:
            self.assertEqual(row["controller"], "stern_plane_jam")
            self.assertGreaterEqual(float(row["peak_depth_excursion_ft"]),
                                    float(row["depth_excursion_before_switch_ft"]))
            self.assertGreater(float(row["switch_t_s"]), float(row["fault_time_s"]))

    def test_recovery_with_a_calibration_is_refused(self):
        proc = run("sweep", "--recovery", "--calibration", "none.json", expect=2)
        self.assertIn("--recovery with --calibration", proc.stderr)


class CalibrateAndEvaluate(unittest.TestCase):
    """A small calibration of a short noisy scenario written by `calibrate`, reused by `evaluate`."""

    def test_evaluate_reuses_the_written_calibration(self):
        folder = tempfile.mkdtemp(prefix="subfdc-cal-")
        model = os.path.join(folder, "cal.json")
        flags = ("--duration-s", "200", "--depth-noise-ft", "0.224", "--quiet", "--threads", "2")
        summary = json.loads(run("calibrate", *flags, "--model-runs", "20", "--threshold-runs", "10",
                                 "--false-alarm", "0.01", "--out", model).stdout)
        with open(model) as f:
            stored = json.load(f)
        self.assertEqual(stored["format"], "subfdc-calibration")
        self.assertEqual(stored["scenario_hash"], summary["scenario_hash"])
        self.assertEqual([m["threshold"] for m in stored["methods"]],
                         [m["threshold"] for m in summary["methods"]])
        # Without memory for the model runs' residuals, the model runs are simulated again for the
        # second pass (two default methods remove run effects): the same model.
        twice = os.path.join(folder, "twice.json")
        run("calibrate", *flags, "--model-runs", "20", "--threshold-runs", "10", "--false-alarm",
            "0.01", "--calibration-memory-bytes", "0", "--out", twice)
        with open(twice) as f:
            self.assertEqual(json.load(f), stored)
        evaluate = ("evaluate", "--quiet", "--threads", "2", "--first-seed", "5001", "--seeds", "2",
                    "--fault-seeds", "1")
        reused = run(*evaluate, "--calibration", model).stdout
        # The same calibration made again in the same command gives the same tables.
        fresh = run(*evaluate, *flags, "--model-runs", "20", "--threshold-runs", "10",
                    "--false-alarm", "0.01", "--calibration-memory-bytes", "0").stdout
        self.assertEqual(reused.split("\ncalibration ")[0], fresh.split("\ncalibration ")[0])
        broken = os.path.join(folder, "broken.json")
        with open(broken, "w") as f:
            json.dump({**stored, "version": 7}, f)
        self.assertIn("/version", run(*evaluate, "--calibration", broken, expect=1).stderr)
        # A noise study judged by the same calibration: one verdict per method for each run.
        residual = os.path.join(folder, "residual.json")
        study = ("noise-study", "--seeds", "1", "--first-seed", "7001", "--fault-time-s", "100",
                 "--calibration", model)
        printed = run(*study, *flags, "--residual-out", residual).stdout
        self.assertIn("residual methods of", printed)
        with open(residual) as f:
            judged = json.load(f)
        names = [m["name"] for m in stored["methods"]]
        self.assertEqual([m["name"] for m in judged["methods"]], names)
        self.assertEqual([r["index"] for r in judged["runs"]], [0, 1, 2])
        for r in judged["runs"]:
            self.assertEqual([v["method"] for v in r["verdicts"]], names)
        self.assertEqual(judged["methods"][0]["no_fault_runs"], 1)
        # Flags that give another scenario than the calibrated one are refused.
        other = run(*study, "--duration-s", "150", "--depth-noise-ft", "0.224", expect=2).stderr
        self.assertIn("another scenario", other)


class BadInput(unittest.TestCase):
    def expect_usage_error(self, args, *fragments):
        proc = run(*args, expect=2)
        for fragment in fragments:
            self.assertIn(fragment, proc.stderr, f"args {args}")

    def test_each_bad_input_names_what_is_wrong(self):
        cases = [
            (("run", "--bogus"), "unknown argument --bogus"),
            (("run", "--fault", "anchor_jam@3"), "--fault", "fault kind"),
            (("run", "--fault", "stern_plane_jam@2000"), "faults[0].time_s"),
            (("run", "--duration-s", "-4"), "maneuver.duration_s"),
            (("run", "--duration-s", "nan"), "--duration-s"),
            (("run", "--n-var", "5"), "n_var"),
            (("run", "--alpha", "1.5"), "alpha"),
            (("run", "--noise", "depth:pink:1"), "distribution"),
            (("run", "--noise", "depth:uniform:1:2:3:4"), "STEP[:BIAS]"),
            (("run", "--noise", "depth:uniform:1:-0.1"), "quantization"),
            (("run", "--preset", "arctic"), "preset must be paper or realistic"),
            (("run", "--coefficient-mismatch", "0.7"), "model_mismatch.coefficient_fraction"),
            (("run", "--weight-offset", "0.05"), "model_mismatch.weight_offset_fraction"),
            (("run", "--n-obsv"), "missing value"),
            (("run", "--recovery", "--recovery-speed-kn", "40"), "recovery.speed_after_m_s"),
            (("run", "--recovery", "--recovery-ramp-kn-s", "0"), "recovery.ramp_m_s2"),
            (("run", "--recovery-delay-s", "soon"), "--recovery-delay-s"),
            (("sweep", "--step-s", "0"), "step_s"),
            (("sweep", "--first-s", "50", "--last-s", "1e9", "--step-s", "0.001"), "at most"),
            (("study", "--n-var-list", "1,x"), "--n-var-list"),
            (("noise-study", "--seeds", "0"), "seeds"),
            (("plot", "sweep", "--records", "/nonexistent.csv", "--out", "/tmp/x.png"), "cannot open"),
            (("plot", "pie", "--out", "/tmp/x.png"), "figure must be"),
            (("plot", "trajectory"), "--out"),
            (("calibrate",), "--out"),
            (("calibrate", "--model-runs", "3", "--out", "/tmp/x.json"), "/calibration/model_runs"),
            (("calibrate", "--calibration-memory-bytes", "1099511627777", "--out", "/tmp/x.json"),
             "--calibration-memory-bytes", "must lie in [0, 1099511627776]"),
            (("calibrate", "--calibration-memory-bytes", "-1", "--out", "/tmp/x.json"),
             "--calibration-memory-bytes", "must lie in [0, 1099511627776]"),
            (("frobnicate",), "unknown command"),
        ]
        for args, *fragments in cases:
            with self.subTest(args=args):
                self.expect_usage_error(args, *fragments)

    def test_usage_errors_point_to_help_and_failures_say_failed(self):
        proc = run("sweep", "--threads", "0", expect=2)
        self.assertIn("subfdc sweep: --threads = '0': must lie in [1, 256]\n"
                      "(see subfdc sweep --help)\n", proc.stderr)
        # A rule of the libraries (the scenario's) is bad input too, without the hint.
        proc = run("run", "--duration-s", "-4", expect=2)
        self.assertTrue(proc.stderr.startswith("subfdc run: "), proc.stderr)
        self.assertNotIn("--help", proc.stderr)
        # Work that fails once it runs: status 1, "failed:".
        proc = run("run", "--duration-s", "60", "--plot-dir", "/proc/subfdc-no/such", expect=1)
        self.assertTrue(proc.stderr.startswith("subfdc run: failed: "), proc.stderr)

    def test_every_command_documents_itself(self):
        for command in ("run", "sweep", "study", "noise-study", "plot", "monitor", "reproduce",
                        "calibrate", "recovery-report"):
            with self.subTest(command=command):
                proc = run(command, "--help")
                self.assertIn("usage: subfdc " + command, proc.stdout)


if __name__ == "__main__":
    SUBFDC = sys.argv.pop(1)
    unittest.main(verbosity=2)
