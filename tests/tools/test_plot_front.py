#!/usr/bin/env python3
"""Tests of tools/plot_front.py: renders each figure kind from small CSVs written here, checks
the images are valid (PNG signature + IHDR size read from the bytes, SVG parses with an <svg>
root and carries the expected labels), the convergence summary numbers, determinism, and that
input errors exit 2 with one line. Standard library only (the tool itself needs matplotlib).
Run: python3 tests/tools/test_plot_front.py
"""
import math
import os
import struct
import subprocess
import sys
import tempfile
import unittest
import xml.etree.ElementTree as ET

SOURCE = os.environ.get("GAITLAB_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(SOURCE, "tools", "plot_front.py")


def run(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True,
                          timeout=120)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(33)
    if head[:8] != b"\x89PNG\r\n\x1a\n":
        raise AssertionError("%s: no PNG signature" % path)
    length, kind = struct.unpack(">I4s", head[8:16])
    if kind != b"IHDR" or length != 13:
        raise AssertionError("%s: first chunk is %r, not IHDR" % (path, kind))
    return struct.unpack(">II", head[16:24])


def svg_texts(path):
    root = ET.parse(path).getroot()
    if root.tag not in ("svg", "{http://www.w3.org/2000/svg}svg"):
        raise AssertionError("%s: root element is %s" % (path, root.tag))
    return " ".join(t for t in root.itertext())


def write(path, comments, header, rows):
    with open(path, "w") as f:
        for c in comments:
            f.write("# %s\n" % c)
        f.write(",".join(header) + "\n")
        for r in rows:
            f.write(",".join(str(v) for v in r) + "\n")


class PlotFrontTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.d = cls.tmp.name
        # 2-objective front (ZDT1-like, f2 = 1 - sqrt(f1) + noise) with one infeasible row.
        rows = []
        for i in range(25):
            f1 = i / 24.0
            rows.append([round(f1 * 0.3, 4), 0.5, f1, 1 - math.sqrt(f1) + 0.05, 1, ""])
        rows.append([0.1, 0.2, "nan", "nan", 0, "fell"])
        cls.front = os.path.join(d, "front.csv")
        write(cls.front, ["front of nsga2 on zdt1", "problem: zdt1",
                          "objectives: f1:min,f2:min", "units: x0:-,x1:-"],
              ["x0", "x1", "f1", "f2", "feasible", "reason"], rows)
        cls.front_b = os.path.join(d, "front_b.csv")
        write(cls.front_b, ["objectives: f1:min,f2:min"], ["f1", "f2", "feasible", "reason"],
              [[i / 9.0, 1 - math.sqrt(i / 9.0) + 0.15, 1, ""] for i in range(10)])
        cls.truth = os.path.join(d, "true.csv")
        write(cls.truth, ["true front of zdt1"], ["f1", "f2"],
              [[i / 99.0, 1 - math.sqrt(i / 99.0)] for i in range(100)])
        # Gait front: 4 objectives with senses and units, plus metrics.
        gait = []
        for i in range(30):
            t = i / 29.0
            gait.append([0.1 * i, 0.05 * t + 0.01, 0.02 * (1 - t), 0.1 * t * t, 0.3 + t,
                         0.3 * t, 0.05, 0.8, 1, ""])
        cls.gait = os.path.join(d, "gait.csv")
        write(cls.gait, ["front of steve", "objectives: speed:max,lateral:min,rotation:min,"
                         "gyro:min", "units: speed:m/s,lateral:m,rotation:rad,gyro:rad/s"],
              ["g0", "speed", "lateral", "rotation", "gyro", "fitness", "slip_ratio",
               "support_ratio", "feasible", "reason"], gait)
        cls.named = os.path.join(d, "named.csv")
        write(cls.named, ["thesis-protocol walks"], ["name", "speed", "lateral", "rotation",
                                                     "gyro"],
              [["basic", 0.02, 0.03, 0.01, 0.05], ["trained_basic", 0.04, 0.02, 0.01, 0.04],
               ["tripod", 0.06, 0.05, 0.02, 0.09], ["trained_tripod", 0.09, 0.03, 0.01, 0.06]])
        # History: 2 optimisers x 3 seeds, seeds record at different evaluation counts.
        hist = []
        for opt, rate in (("nsga2", 1.0), ("moead", 0.5)):
            for seed in (1, 2, 3):
                step = 100 + 10 * seed
                for e in range(0, 2001, step):
                    hv = rate * seed * e / 2000.0  # linear in e: interpolation is exact
                    hist.append(["zdt1", opt, seed, e, hv, 0.1])
                for e in range(0, 1001, 250):
                    hist.append(["zdt2", opt, seed, e, 0.1 * e, 0.2])
        cls.history = os.path.join(d, "history.csv")
        write(cls.history, ["combined history", "units: hypervolume:-,igd:-"],
              ["problem", "optimiser", "seed", "evaluations", "hypervolume", "igd"], hist)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def out(self, name):
        return os.path.join(self.d, name)

    def assertPng(self, path, min_kb=10):
        self.assertTrue(os.path.isfile(path), path)
        w, h = png_size(path)
        self.assertTrue(300 <= w <= 4000 and 300 <= h <= 4000, "%s is %dx%d" % (path, w, h))
        self.assertGreater(os.path.getsize(path), min_kb * 1024, path)

    def assertOk(self, r):
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_front2d_png(self):
        p = self.out("f2d.png")
        r = run("front2d", "--front", self.front, "--label", "nsga2", "--front", self.front_b,
                "--true-front", self.truth, "--out", p)
        self.assertOk(r)
        self.assertPng(p)
        w, h = png_size(p)
        self.assertEqual((w, h), (960, 720))  # 6.4 x 4.8 in at 150 dpi

    def test_front2d_svg_labels_and_feasible_filter(self):
        p = self.out("f2d.svg")
        self.assertOk(run("front2d", "--front", self.front, "--label", "nsga2",
                          "--true-front", self.truth, "--x", "f2", "--y", "f1", "--out", p))
        text = svg_texts(p)
        self.assertGreater(os.path.getsize(p), 5 * 1024)
        self.assertIn("f2 (minimise)", text)
        self.assertIn("nsga2 (25 pts)", text)  # the infeasible 26th row is left out
        self.assertIn("true front (100 pts)", text)
        self.assertIn("on zdt1", text)

    def test_front2d_deterministic(self):
        a, b = self.out("det_a.svg"), self.out("det_b.svg")
        for p in (a, b):
            self.assertOk(run("front2d", "--front", self.front, "--out", p))
        with open(a, "rb") as fa, open(b, "rb") as fb:
            self.assertEqual(fa.read(), fb.read())

    def test_matrix_png(self):
        base = self.out("gait.png")
        r = run("matrix", "--front", self.gait, "--mark", self.named, "--out", base)
        self.assertOk(r)
        self.assertPng(self.out("gait_matrix.png"), min_kb=40)
        self.assertPng(self.out("gait_parallel.png"), min_kb=20)
        self.assertFalse(os.path.exists(base))

    def test_matrix_svg_names_and_units(self):
        base = self.out("gait.svg")
        self.assertOk(run("matrix", "--front", self.gait, "--label", "nsga2", "--front",
                          self.gait, "--objectives", "speed,lateral,gyro", "--mark",
                          self.named, "--out", base))
        for kind in ("matrix", "parallel"):
            text = svg_texts(self.out("gait_%s.svg" % kind))
            for name in ("basic", "trained_basic", "tripod", "trained_tripod", "nsga2 (30 pts)",
                         "speed [m/s]", "gyro [rad/s]"):
                self.assertIn(name, text, kind)
            self.assertNotIn("rotation", text, kind)  # not among --objectives

    def test_convergence_png_and_table(self):
        p, t = self.out("conv.png"), self.out("conv.csv")
        self.assertOk(run("convergence", "--history", self.history, "--problem", "zdt1",
                          "--table", t, "--out", p))
        self.assertPng(p)
        with open(t) as f:
            lines = [l for l in f.read().splitlines() if not l.startswith("#")]
        self.assertEqual(lines[0], "optimiser,runs,evaluations,q25,median,q75")
        rows = [l.split(",") for l in lines[1:]]
        self.assertEqual(sorted({r[0] for r in rows}), ["moead", "nsga2"])
        # Steps 110/120/130 end at 1980/1920/1950: the common grid spans 0..1920 exactly.
        self.assertEqual(min(float(r[2]) for r in rows), 0.0)
        self.assertEqual(max(float(r[2]) for r in rows), 1920.0)
        checked = 0
        for o, n, e, q25, med, q75 in rows:
            e, q25, med, q75 = float(e), float(q25), float(med), float(q75)
            rate = 1.0 if o == "nsga2" else 0.5
            self.assertEqual(n, "3")
            # Seed s gives rate*s*e/2000, linear in e, so interpolation is exact.
            # Median over seeds 1,2,3 is seed 2; numpy's linear quartiles are 1.5 and 2.5.
            self.assertAlmostEqual(med, rate * 2 * e / 2000.0, places=9)
            self.assertAlmostEqual(q25, rate * 1.5 * e / 2000.0, places=9)
            self.assertAlmostEqual(q75, rate * 2.5 * e / 2000.0, places=9)
            checked += 1
        self.assertGreater(checked, 300)

    def test_convergence_svg_other_indicator(self):
        p = self.out("conv.svg")
        self.assertOk(run("convergence", "--history", self.history, "--problem", "zdt2",
                          "--indicator", "igd", "--out", p))
        text = svg_texts(p)
        for s in ("nsga2 (median of 3 seeds)", "moead (median of 3 seeds)", "evaluations",
                  "igd [-]", "on zdt2"):
            self.assertIn(s, text)

    def assertFails(self, args, *fragments):
        r = run(*args)
        self.assertEqual(r.returncode, 2, (args, r.stdout, r.stderr))
        lines = r.stderr.strip().splitlines()
        self.assertEqual(len(lines), 1, r.stderr)
        for frag in fragments:
            self.assertIn(frag, lines[0])

    def test_errors_exit_2(self):
        missing = self.out("missing.csv")
        self.assertFails(["front2d", "--front", missing, "--out", self.out("e.png")],
                         "not found", "missing.csv")
        self.assertFails(["front2d", "--front", self.front, "--x", "speed", "--out",
                          self.out("e.png")], "no column 'speed'")
        self.assertFails(["matrix", "--front", self.gait, "--mark", self.front, "--out",
                          self.out("e.png")], "no column 'name'")
        self.assertFails(["convergence", "--history", self.history, "--problem", "zdt1",
                          "--indicator", "spread", "--out", self.out("e.png")],
                         "no column 'spread'")
        self.assertFails(["convergence", "--history", self.history, "--out", self.out("e.png")],
                         "--problem")
        empty = self.out("empty.csv")
        write(empty, ["objectives: f1:min,f2:min"], ["f1", "f2"], [])
        self.assertFails(["front2d", "--front", empty, "--out", self.out("e.png")], "no data rows")
        bad = self.out("bad.csv")
        write(bad, ["objectives: f1:min,f2:min"], ["f1", "f2"], [[0.1, 0.2], [0.3, "abc"]])
        self.assertFails(["front2d", "--front", bad, "--out", self.out("e.png")],
                         "row 2", "'f2'", "'abc'")
        self.assertFails(["front2d", "--front", self.front, "--out", self.out("e.jpg")],
                         "extension")
        self.assertFails(["front2d", "--out", self.out("e.png")], "--front")  # argparse
        self.assertFalse(os.path.exists(self.out("e.png")))

    def gait_layout_front(self, name, header):
        """A 2-row gait front whose gene speed (commanded) differs from objective speed
        (achieved); header[1] names the gene column."""
        path = self.out(name)
        write(path, ["objectives: speed:max,lateral:min,rotation:min,gyro:min"], header,
              [[0, 0.30, 0.2, 0.011, 0.02, 4.0, 1, ""], [1, 0.25, 0.1, 0.001, 0.03, 5.0, 1, ""]])
        return path

    def test_objective_columns_not_the_gene_of_the_same_name(self):
        sys.path.insert(0, os.path.join(SOURCE, "tools"))
        import plot_front
        path = self.gait_layout_front("g.csv", ["individual", "x.speed", "speed", "lateral",
                                                 "rotation", "gyro", "feasible", "reason"])
        t = plot_front.read_csv(path, "front")
        self.assertEqual(plot_front.default_objectives(t), ["speed", "lateral", "rotation",
                                                            "gyro"])
        self.assertEqual(t.numbers("speed"), [0.2, 0.1])  # achieved, not 0.30/0.25 commanded
        r = run("front2d", "--front", path, "--out", self.out("g.svg"))
        self.assertOk(r)
        # The old layout named gene and objective both "speed"; reading the first of them
        # plotted the commanded speed. It is refused, naming the file and the column.
        old = self.gait_layout_front("old.csv", ["individual", "speed", "speed", "lateral",
                                                 "rotation", "gyro", "feasible", "reason"])
        for cmd in ("front2d", "matrix"):
            self.assertFails([cmd, "--front", old, "--out", self.out("old.png")],
                             old, "'speed' appears twice")
        with self.assertRaises(plot_front.InputError):
            plot_front.read_csv(old, "front")

    def test_numeric_first_row_is_not_a_header(self):
        path = self.out("numbers.csv")
        write(path, [], ["0.1", "0.2"], [[0.3, 0.4], [0.5, 0.6]])
        self.assertFails(["front2d", "--front", path, "--out", self.out("n.png")],
                         path, "line 1", "not a header")

    def test_help_on_every_subcommand(self):
        for cmd, word in (("front2d", "--true-front"), ("matrix", "_parallel"),
                          ("convergence", "--indicator")):
            r = run(cmd, "--help")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn(word, r.stdout)


if __name__ == "__main__":
    unittest.main(verbosity=2)
