"""bench/plot.py, the figures of a performance study, on a small stored run
(tests/data/bench/small.json: a few rows of tframe_bench, with its context).

    /usr/bin/python3 tests/plot_test.py [-k NAME]        (ctest: plot.*)
"""
import hashlib
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "bench", "plot.py")
SMALL = os.path.join(ROOT, "tests", "data", "bench", "small.json")
FIGURES = ["throughput.png", "isa.png", "threads.png", "precision.png", "peers.png", "roofline.png"]

spec = importlib.util.spec_from_file_location("plot", SCRIPT)
plot = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plot)


def run(*args):
    return subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)


def digests(folder):
    return {f: hashlib.sha256(open(os.path.join(folder, f), "rb").read()).hexdigest() for f in FIGURES}


class Draws(unittest.TestCase):
    """One run of the script, shared by the tests (drawing takes seconds)."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = cls.tmp.name
        cls.result = run(SMALL, "--out", cls.out)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_every_figure_is_a_png(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertEqual(sorted(os.listdir(self.out)), sorted(FIGURES))  # and nothing else
        for f in FIGURES:
            with open(os.path.join(self.out, f), "rb") as png:
                self.assertEqual(png.read(8), b"\x89PNG\r\n\x1a\n", f)

    def test_it_names_what_it_wrote(self):
        self.assertIn("throughput.png  (caches marked: L1d, L2)", self.result.stdout)

    def test_the_same_json_gives_the_same_bytes(self):
        with tempfile.TemporaryDirectory() as again:
            self.assertEqual(run(SMALL, "--out", again).returncode, 0)
            self.assertEqual(digests(self.out), digests(again))

    def test_no_software_or_date_in_the_png(self):
        data = open(os.path.join(self.out, "throughput.png"), "rb").read()
        for chunk in (b"Software", b"matplotlib", b"Creation"):
            self.assertNotIn(chunk, data)


class MarksTheCaches(unittest.TestCase):
    def setUp(self):
        self.study = plot.Study(plot.load(SMALL))

    def test_cache_sizes_come_from_the_context(self):
        ctx = json.load(open(SMALL))["context"]
        self.assertEqual(dict(self.study.caches)["L1d"], float(ctx["cache_L1d"]))
        self.assertEqual(dict(self.study.caches)["L2"], float(ctx["cache_L2"]))

    def test_a_line_where_the_arrays_fill_l1(self):
        fig, marks = plot.fig_throughput(self.study)
        self.assertIn("L1d", marks["transform"])
        ax = fig.axes[self.study.tframe_ops().index("transform")]
        lines = {l.get_label(): l for l in ax.get_lines()}
        self.assertIn("L1d full", lines)
        # 24 bytes per float point moved (12 read, 12 written)
        self.assertAlmostEqual(lines["L1d full"].get_xdata()[0], dict(self.study.caches)["L1d"] / 24)

    def test_without_cache_sizes_it_says_so_and_still_draws(self):
        data = json.load(open(SMALL))
        for k in ("cache_L1d", "cache_L2", "cache_L3"):
            data["context"].pop(k, None)
        data["context"]["caches"] = []
        with tempfile.TemporaryDirectory() as out:
            path = os.path.join(out, "nocache.json")
            json.dump(data, open(path, "w"))
            r = run(path, "--out", os.path.join(out, "fig"))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("no cache sizes in the context", r.stderr)


class RefusesMalformedFiles(unittest.TestCase):
    def refuse(self, text, message):
        with tempfile.TemporaryDirectory() as out:
            path = os.path.join(out, "bad.json")
            with open(path, "w") as f:
                f.write(text)
            r = run(path, "--out", os.path.join(out, "fig"))
            self.assertEqual(r.returncode, 1)
            self.assertIn(path, r.stderr)
            self.assertIn(message, r.stderr)
            self.assertNotIn("Traceback", r.stderr)
            self.assertFalse(os.path.exists(os.path.join(out, "fig")))  # nothing written

    def test_truncated_json(self):
        self.refuse(open(SMALL).read()[:1000], "not valid JSON")

    def test_json_that_is_not_a_benchmark_file(self):
        self.refuse("[1, 2, 3]", 'not a Google Benchmark JSON file (no "benchmarks" list')

    def test_a_row_without_a_name(self):
        self.refuse('{"context": {}, "benchmarks": [{"real_time": 1}]}', "benchmark entry 0 has no name")

    def test_no_tframe_rows(self):
        self.refuse('{"context": {}, "benchmarks": [{"name": "x", "real_time": 1}]}', "no tframe rows")

    def test_a_missing_file(self):
        r = run("/nonexistent/study.json")
        self.assertEqual(r.returncode, 1)
        self.assertIn("/nonexistent/study.json: cannot read", r.stderr)


class CommittedFigures(unittest.TestCase):
    """docs/figures are the figures of the newest bench/results/*.json, byte for byte."""

    def test_they_regenerate_identically(self):
        results = sorted(f for f in os.listdir(os.path.join(ROOT, "bench", "results")) if f.endswith(".json"))
        with tempfile.TemporaryDirectory() as out:
            r = run(os.path.join(ROOT, "bench", "results", results[-1]), "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(digests(out), digests(os.path.join(ROOT, "docs", "figures")),
                             f"docs/figures are not the figures of bench/results/{results[-1]}: "
                             f"python3 bench/plot.py bench/results/{results[-1]}")


if __name__ == "__main__":
    unittest.main()
