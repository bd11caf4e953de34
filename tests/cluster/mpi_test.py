"""subfdc-mpi under mpirun against subfdc: the same files byte for byte (campaigns, with a
calibration too, calibrate and evaluate), and a failing rank fails the job.

Usage: mpi_test.py MPIRUN SUBFDC_MPI SUBFDC   (CTest passes them where MPI was found)

For 1, 2 and 3 processes (--oversubscribe: more processes than cores is fine for a test), a
small sweep, a small noise study and a small parameter study give records CSV, figure and summary
identical to `subfdc` with 2 threads (the summary's wall-time line aside). CI runs as root, which
Open MPI refuses unless OMPI_ALLOW_RUN_AS_ROOT and OMPI_ALLOW_RUN_AS_ROOT_CONFIRM are set (its
documented switches); they are set here for every run. In a container (the image's build stage
runs these tests) Open MPI's shared-memory transport cannot use cross-memory attach for large
messages without ptrace rights; btl_vader_single_copy_mechanism=none makes it copy through the
shared segment instead (the usual setting in containers).
"""
import filecmp
import os
import subprocess
import sys
import tempfile
import unittest

MPIRUN = SUBFDC_MPI = SUBFDC = None
ENV = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
           OMPI_MCA_btl_vader_single_copy_mechanism="none")
ENV.pop("SUBFDC_MPI_TEST_FAIL", None)

CAMPAIGNS = {
    "sweep": ["sweep", "--kind", "stern_plane_jam", "--first-s", "50", "--last-s", "600",
              "--step-s", "25"],  # 23 runs
    "noise": ["noise-study", "--seeds", "3", "--first-seed", "11"],  # 9 runs
    "study": ["study", "--n-var-list", "1,2", "--extra-obsv-list", "10,25", "--alpha-list",
              "0.05"],  # 4 runs
}


def run(cmd, expect=0, env=ENV):
    proc = subprocess.run(cmd, capture_output=True, text=True, timeout=120, env=env)
    if expect is not None and proc.returncode != expect:
        raise AssertionError(f"{' '.join(cmd)} exited {proc.returncode}, expected {expect}\n"
                             f"stdout: {proc.stdout}\nstderr: {proc.stderr}")
    return proc


def mpirun(n, *args):
    return [MPIRUN, "--oversubscribe", "-n", str(n), SUBFDC_MPI, *args]


def without_wall_time(text):
    return [line for line in text.splitlines() if not line.startswith("wall time ")]


class SameFilesAsOneProcess(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="subfdc-mpi-")
        cls.reference = {}
        for name, args in CAMPAIGNS.items():
            cls.reference[name] = cls.outputs(name, "one", [SUBFDC, *args, "--threads", "2"])

    @classmethod
    def outputs(cls, name, tag, cmd):
        records = os.path.join(cls.dir, f"{name}-{tag}.csv")
        plot = os.path.join(cls.dir, f"{name}-{tag}.png")
        proc = run([*cmd, "--records-out", records, "--plot", plot, "--quiet"])
        return records, plot, proc.stdout

    def check(self, name, processes):
        records, plot, stdout = self.outputs(
            name, f"n{processes}", mpirun(processes, *CAMPAIGNS[name], "--threads", "1"))
        ref_records, ref_plot, ref_stdout = self.reference[name]
        self.assertTrue(filecmp.cmp(records, ref_records, shallow=False),
                        f"{name} records with {processes} processes differ")
        self.assertTrue(filecmp.cmp(plot, ref_plot, shallow=False),
                        f"{name} figure with {processes} processes differs")
        self.assertEqual(without_wall_time(stdout), without_wall_time(ref_stdout))
        self.assertIn(f"on {processes} processes of 1 threads" if processes > 1 else
                      "on 1 threads", stdout)
        self.assertRegex(stdout, r"; gathered [1-9][0-9]* bytes, [0-9.]+ per run")
        with open(ref_records) as f:
            rows = f.read().splitlines()
        self.assertEqual(len(rows) - 1, {"sweep": 23, "noise": 9, "study": 4}[name])

    def test_sweep(self):
        for n in (1, 2, 3):
            with self.subTest(processes=n):
                self.check("sweep", n)

    def test_noise_study(self):
        for n in (1, 2, 3):
            with self.subTest(processes=n):
                self.check("noise", n)

    def test_parameter_study(self):
        for n in (2, 3):
            with self.subTest(processes=n):
                self.check("study", n)

    def test_more_processes_than_runs(self):
        # Two runs on three ranks: rank 0's block is empty, it still gathers and writes.
        args = ["sweep", "--first-s", "100", "--last-s", "105", "--step-s", "5"]
        ref_records, _, ref_stdout = self.outputs("tiny", "one", [SUBFDC, *args])
        records, _, stdout = self.outputs("tiny", "n3", mpirun(3, *args, "--threads", "1"))
        self.assertTrue(filecmp.cmp(records, ref_records, shallow=False))
        self.assertEqual(without_wall_time(stdout), without_wall_time(ref_stdout))
        self.assertIn("runs 2", stdout)

    def test_a_sweep_with_recovery(self):
        # Every run flown to the end with its recovery section: the records' recovery columns
        # and the recovery summary travel from every rank unchanged.
        args = ["sweep", "--first-s", "100", "--last-s", "160", "--step-s", "20", "--duration-s",
                "400", "--recovery", "--recovery-speed-kn", "6"]
        ref_records, _, ref_stdout = self.outputs("recovery", "one", [SUBFDC, *args])
        records, _, stdout = self.outputs("recovery", "n2", mpirun(2, *args, "--threads", "1"))
        self.assertTrue(filecmp.cmp(records, ref_records, shallow=False))
        self.assertEqual(without_wall_time(stdout), without_wall_time(ref_stdout))
        self.assertIn("recovery: 4 runs, 4 switched", stdout)
        with open(records) as f:
            self.assertIn(",peak_depth_excursion_ft,", f.readline())


class CalibratedVerdictsAsOneProcess(unittest.TestCase):
    def test_noise_study_with_a_calibration(self):
        # A small calibration (20 + 20 no-fault runs), then a 3-seed noise study judged by it:
        # records, residual verdicts and summaries (--residual-out) and the summary identical.
        work = tempfile.mkdtemp(prefix="subfdc-mpi-cal-")
        cal = os.path.join(work, "cal.json")
        run([SUBFDC, "calibrate", "--depth-noise-ft", "0.224", "--model-runs", "20",
             "--threshold-runs", "20", "--out", cal, "--quiet"])
        args = ["noise-study", "--depth-noise-ft", "0.224", "--seeds", "3", "--calibration", cal]
        outputs = {}
        for tag, cmd in (("one", [SUBFDC, *args, "--threads", "2"]),
                         ("n3", mpirun(3, *args, "--threads", "1"))):
            records = os.path.join(work, f"{tag}.csv")
            verdicts = os.path.join(work, f"{tag}.json")
            proc = run([*cmd, "--records-out", records, "--residual-out", verdicts, "--quiet"])
            outputs[tag] = (records, verdicts, proc.stdout)
        self.assertTrue(filecmp.cmp(outputs["one"][0], outputs["n3"][0], shallow=False))
        self.assertTrue(filecmp.cmp(outputs["one"][1], outputs["n3"][1], shallow=False))
        self.assertEqual(without_wall_time(outputs["one"][2]), without_wall_time(outputs["n3"][2]))
        self.assertIn("residual methods of", outputs["n3"][2])
        with open(outputs["n3"][1]) as f:
            self.assertGreater(f.read().count('"index"'), 8)


# A short scenario and the smallest calibration the flags allow (model and threshold runs >= 10):
# every default method, so the run effects and their second pass over the model seeds are
# calibrated too (10 x 2 + 10 runs of 150 s).
SMALL_CALIBRATION = ["--duration-s", "150", "--depth-noise-ft", "0.224", "--model-runs", "10",
                     "--threshold-runs", "10", "--calibration-seed", "7"]
# Three evaluation seeds, the first with its three jams: 6 runs.
SMALL_EVALUATION = ["--seeds", "3", "--fault-seeds", "1", "--first-seed", "5001"]


def without_evaluation_wall_time(text):
    return [line for line in text.splitlines() if not line.startswith("calibration ")]


class CalibrationAndEvaluationAsOneProcess(unittest.TestCase):
    """subfdc-mpi calibrate and evaluate write subfdc's model, summary and report byte for byte
    with 1, 2 and 3 processes: 3 processes give ranks of 3 and 4 runs of each pass, and more
    processes than seeds would leave a rank without evaluation seeds."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.mkdtemp(prefix="subfdc-mpi-robust-")
        cls.model_one, cls.summary_one = cls.calibrate("one", [SUBFDC, "calibrate"], 2)
        cls.report_one, cls.stdout_one = cls.evaluate("one", [SUBFDC, "evaluate"], 2)

    @classmethod
    def calibrate(cls, tag, cmd, threads):
        model = os.path.join(cls.dir, f"model-{tag}.json")
        proc = run([*cmd, *SMALL_CALIBRATION, "--out", model, "--threads", str(threads),
                    "--quiet"])
        return model, proc.stdout

    @classmethod
    def evaluate(cls, tag, cmd, threads):
        report = os.path.join(cls.dir, f"report-{tag}.md")
        proc = run([*cmd, *SMALL_CALIBRATION, *SMALL_EVALUATION, "--report", report,
                    "--threads", str(threads), "--quiet"])
        return report, proc.stdout

    def test_calibrate(self):
        for n in (1, 2, 3):
            with self.subTest(processes=n):
                model, summary = self.calibrate(f"n{n}", mpirun(n, "calibrate"), 1)
                self.assertTrue(filecmp.cmp(model, self.model_one, shallow=False),
                                f"calibration model with {n} processes differs")
                self.assertEqual(summary, self.summary_one)
        with open(self.model_one) as f:
            self.assertIn('"run_effects"', f.read())
        self.assertIn('"threshold"', self.summary_one)

    def test_evaluate(self):
        for n in (1, 2, 3):
            with self.subTest(processes=n):
                report, stdout = self.evaluate(f"n{n}", mpirun(n, "evaluate"), 1)
                self.assertTrue(filecmp.cmp(report, self.report_one, shallow=False),
                                f"evaluation report with {n} processes differs")
                self.assertEqual(without_evaluation_wall_time(stdout),
                                 without_evaluation_wall_time(self.stdout_one))
                self.assertIn(f"on {n} processes of 1 threads" if n > 1 else "on 1 threads",
                              stdout)
                if n > 1:
                    self.assertRegex(stdout, r"; gathered [1-9][0-9]* bytes from [1-9][0-9]* "
                                     r"runs of other processes, broadcast [1-9][0-9]* bytes "
                                     r"to each")
        with open(self.report_one) as f:
            self.assertIn("paper", f.read())

    def test_evaluate_with_a_stored_calibration(self):
        args = ["evaluate", "--calibration", self.model_one, *SMALL_EVALUATION, "--quiet"]
        one = run([SUBFDC, *args, "--threads", "2"])
        three = run(mpirun(3, *args, "--threads", "1"))
        self.assertEqual(without_evaluation_wall_time(three.stdout),
                         without_evaluation_wall_time(one.stdout))
        self.assertIn("jam", one.stdout)


class FailuresFailTheJob(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="subfdc-mpi-fail-")
        self.records = os.path.join(self.dir, "records.csv")

    def failing(self, how):
        env = dict(ENV, SUBFDC_MPI_TEST_FAIL=f"1:{how}")
        return run(mpirun(2, *CAMPAIGNS["sweep"], "--threads", "1", "--records-out",
                          self.records), expect=None, env=env)

    def test_a_rank_that_dies_fails_the_job_without_records(self):
        proc = self.failing("abort")
        self.assertNotEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertFalse(os.path.exists(self.records))
        self.assertNotIn("runs 23", proc.stdout)

    def test_a_rank_that_throws_fails_the_job_naming_the_rank(self):
        proc = self.failing("throw")
        self.assertNotEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertIn("subfdc-mpi: rank 1 of 2: failed: SUBFDC_MPI_TEST_FAIL", proc.stderr)
        self.assertFalse(os.path.exists(self.records))

    def test_bad_flags_are_reported_once_with_status_2(self):
        proc = run(mpirun(2, "sweep", "--step-s", "-1"), expect=2)
        self.assertEqual(proc.stderr.count("sweep.step_s = -1"), 1, proc.stderr)
        proc = run(mpirun(2, "evaluate", "--seeds", "0"), expect=2)
        self.assertEqual(proc.stderr.count("EvaluationSettings.seeds = 0"), 1, proc.stderr)
        proc = run(mpirun(2, "calibrate", "--model-runs", "5", "--out", "x.json"), expect=2)
        self.assertEqual(proc.stderr.count("model_runs"), 1, proc.stderr)
        run(mpirun(1, "unknown"), expect=2)

    def test_a_rank_that_throws_fails_a_calibration(self):
        model = os.path.join(self.dir, "model.json")
        env = dict(ENV, SUBFDC_MPI_TEST_FAIL="2:throw")
        proc = run(mpirun(3, "calibrate", *SMALL_CALIBRATION, "--out", model, "--threads", "1"),
                   expect=None, env=env)
        self.assertNotEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertIn("subfdc-mpi: rank 2 of 3: failed: SUBFDC_MPI_TEST_FAIL", proc.stderr)
        self.assertFalse(os.path.exists(model))

    def test_a_rank_that_dies_fails_an_evaluation(self):
        model = os.path.join(self.dir, "model.json")
        report = os.path.join(self.dir, "report.md")
        run([SUBFDC, "calibrate", *SMALL_CALIBRATION, "--out", model, "--quiet"])
        env = dict(ENV, SUBFDC_MPI_TEST_FAIL="1:abort")
        proc = run(mpirun(2, "evaluate", "--calibration", model, *SMALL_EVALUATION, "--report",
                          report, "--threads", "1"), expect=None, env=env)
        self.assertNotEqual(proc.returncode, 0, proc.stdout + proc.stderr)
        self.assertFalse(os.path.exists(report))
        self.assertNotIn("paper", proc.stdout)


if __name__ == "__main__":
    MPIRUN, SUBFDC_MPI, SUBFDC = sys.argv[1:4]
    unittest.main(argv=sys.argv[:1], verbosity=2)
