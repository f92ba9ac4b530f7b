#!/usr/bin/env python3
"""Tests of tools/plot_front.py: renders each figure kind from small CSVs written here, checks
the images are valid (PNG signature + IHDR size read from the bytes, SVG parses with an <svg>
root and carries the expected labels, PDF signature), the convergence summary numbers,
determinism, and that input errors exit 2 with one line. The layout tests (labels that must not
overlap, axes and bars counted) run the tool in this process and measure the drawn artists, so
this file needs matplotlib too: run it with the interpreter tools/setup.sh equips,
/usr/bin/python3 tests/tools/test_plot_front.py (ctest does).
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
        self.assertPng(base, min_kb=40)  # --out itself, the parallel plot beside it
        self.assertPng(self.out("gait_parallel.png"), min_kb=20)
        # An existing output is not replaced without --force, and nothing is drawn then.
        r = run("matrix", "--front", self.gait, "--out", base)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("exists; give --force", r.stderr)
        self.assertOk(run("matrix", "--front", self.gait, "--out", base, "--force"))

    def test_matrix_svg_names_and_units(self):
        base = self.out("gait.svg")
        self.assertOk(run("matrix", "--front", self.gait, "--label", "nsga2", "--front",
                          self.gait, "--objectives", "speed,lateral,gyro", "--mark",
                          self.named, "--out", base))
        for kind in ("", "_parallel"):
            text = svg_texts(self.out("gait%s.svg" % kind))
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
        r = run("front2d", "--front", path, "--objectives", "speed,lateral", "--out",
                self.out("g.svg"))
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


def in_process(*args):
    """Runs the tool in this process; returns (exit code, figures it saved)."""
    sys.path.insert(0, os.path.join(SOURCE, "tools"))
    import plot_front
    del plot_front.FIGURES[:]
    import contextlib
    import io
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        code = plot_front.main(list(args))
    return code, list(plot_front.FIGURES)


class Result:
    def __init__(self, returncode, stdout, stderr):
        self.returncode, self.stdout, self.stderr = returncode, stdout, stderr


def run_here(*args):
    """Like run(), in this process (no interpreter start-up and matplotlib import per call):
    exit code, stdout and stderr as the command line would give them."""
    sys.path.insert(0, os.path.join(SOURCE, "tools"))
    import plot_front
    import contextlib
    import io
    import matplotlib.pyplot as plt
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = plot_front.main(list(args))
        except SystemExit as e:  # argparse
            code = e.code
    plt.close("all")
    del plot_front.FIGURES[:]
    return Result(code, out.getvalue(), err.getvalue())


def boxes_overlap(a, b):
    return min(a.x1, b.x1) > max(a.x0, b.x0) and min(a.y1, b.y1) > max(a.y0, b.y0)


# Thesis-table-like outcomes: basic, tripod and the honest rows sit almost on one point in most
# pairs, which is where the committed results/thesis/front.png had its labels on top of each
# other.
CLUSTER = [["basic", 0.0513, 0.00045, 4.60, 27.3], ["trained_basic", 0.111, 0.0136, 50.0, 273.2],
           ["tripod", 0.0465, 0.0004, 1.84, 8.86], ["trained_tripod", 0.212, 0.113, 55.6, 264.9],
           ["honest_basic", 0.0857, 0.0016, 11.0, 40.5], ["honest_tripod", 0.0838, 0.0004,
                                                             4.73, 17.3]]
TABLE_UNITS = "units: speed m/s; lateral m (|drift|); rotation deg; gyro deg; fitness eq. (19)"


class FigureFixesTest(unittest.TestCase):
    """Issue 17's figure fixes; each of these failed on the tool before the fix."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        d = cls.d = cls.tmp.name
        rows = []
        for i in range(40):
            t = i / 39.0
            rows.append([i % 5 + 1, 0.02 + 0.19 * t, 0.15 * t * t, 65 * t ** 1.5, 320 * t, 0.06])
        cls.table_front = os.path.join(d, "nsga2_basic_front.csv")
        write(cls.table_front, ["gaitlab table: NSGA-II fronts on gait basic",
                                "objectives: speed:max,lateral:min,rotation:min,gyro:min",
                                TABLE_UNITS], ["seed", "speed", "lateral", "rotation", "gyro",
                                               "slip_ratio"], rows)
        cls.outcomes = os.path.join(d, "outcomes.csv")
        write(cls.outcomes, ["gaitlab table: outcomes", "units: speed m/s; lateral m (|drift|); "
                             "rotation deg; gyro deg"], ["name", "speed", "lateral", "rotation",
                                                         "gyro"], CLUSTER)
        # A run folder's front.csv, as gaitlab optimise writes it (units in 'objective' lines).
        cls.run_dir = os.path.join(d, "tripod_seed3")
        os.mkdir(cls.run_dir)
        cls.run_front = os.path.join(cls.run_dir, "front.csv")
        write(cls.run_front, ["gaitlab front: the final non-dominated feasible individuals of "
                              "problem gait-tripod, best first objective first",
                              "objectives: speed:max,lateral:min,rotation:min,gyro:min",
                              "objective speed: maximise, unit m/s",
                              "objective lateral: minimise, unit m",
                              "objective rotation: minimise, unit deg",
                              "objective gyro: minimise, unit deg"],
              ["individual", "x.speed", "speed", "lateral", "rotation", "gyro", "feasible",
               "violation", "reason"],
              [[i, 0.05, 0.03 + 0.01 * i, 0.01 * i, 2.0 * i, 10.0 * i, 1, 0, ""]
               for i in range(12)])

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def out(self, name):
        return os.path.join(self.d, name)

    def test_axis_labels_carry_units_from_the_headers(self):
        base = self.out("units.svg")
        self.assertEqual(run_here("matrix", "--front", self.table_front, "--out", base).returncode, 0)
        text = svg_texts(self.out("units.svg"))
        for s in ("speed [m/s] (maximise)", "lateral [m] (minimise)", "rotation [deg]",
                  "gyro [deg]"):
            self.assertIn(s, text)
        p = self.out("units_run.svg")
        r = run_here("front2d", "--front", self.run_front, "--objectives", "speed,rotation", "--out", p)
        self.assertEqual(r.returncode, 0, r.stderr)
        text = svg_texts(p)
        self.assertIn("speed [m/s] (maximise)", text)
        self.assertIn("rotation [deg] (minimise)", text)

    def test_legend_names_the_run_not_the_file_stem(self):
        p = self.out("legend.svg")
        r = run_here("front2d", "--front", self.run_front, "--objectives", "speed,gyro", "--out", p)
        self.assertEqual(r.returncode, 0, r.stderr)
        text = svg_texts(p)
        self.assertIn("tripod_seed3 (12 pts)", text)
        self.assertNotIn("front (12 pts)", text)
        named = self.out("named_front.csv")
        write(named, ["optimiser: nsga2", "objectives: f1:min,f2:min"], ["f1", "f2"],
              [[0.1, 0.9], [0.5, 0.4], [0.9, 0.1]])
        r = run_here("front2d", "--front", named, "--out", p, "--force")  # p exists: replace it
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("nsga2 (3 pts)", svg_texts(p))

    def test_markers_distinct_without_colour(self):
        code, figs = in_process("matrix", "--front", self.table_front, "--front", self.run_front,
                                "--mark", self.outcomes, "--out", self.out("grey.png"))
        self.assertEqual(code, 0)
        handles = figs[0].legends[0].legend_handles if hasattr(figs[0].legends[0],
                                                                "legend_handles") \
            else figs[0].legends[0].legendHandles
        markers = [h.get_marker() for h in handles]
        self.assertEqual(len(markers), 2 + len(CLUSTER))
        self.assertEqual(len(set(markers)), len(markers), markers)
        # Parallel coordinates: the two fronts' lines differ in style too.
        styles = [h.get_linestyle() for h in figs[1].axes[0].get_legend().legend_handles[:2]] \
            if hasattr(figs[1].axes[0].get_legend(), "legend_handles") else \
            [h.get_linestyle() for h in figs[1].axes[0].get_legend().legendHandles[:2]]
        self.assertNotEqual(styles[0], styles[1])

    def assertLabelsApart(self, ax, names):
        renderer = ax.figure.canvas.get_renderer()
        labels = [t for t in ax.texts if t.get_text() in names]
        self.assertEqual(sorted(t.get_text() for t in labels), sorted(names))
        from matplotlib.text import Text
        # The text's own box (an Annotation's extent also spans its leader line).
        boxes = [Text.get_window_extent(t, renderer) for t in labels]
        for i in range(len(boxes)):
            for j in range(i):
                self.assertFalse(boxes_overlap(boxes[i], boxes[j]),
                                 "labels '%s' and '%s' overlap" % (labels[i].get_text(),
                                                                   labels[j].get_text()))
        # No label covers a named point's marker (its centre).
        for t, b in zip(labels, boxes):
            for c in CLUSTER:
                if c[0] not in names:
                    continue
                px, py = t.axes.transData.transform(t.xy)
                for other in labels:
                    ox, oy = other.axes.transData.transform(other.xy)
                    self.assertFalse(b.contains(ox, oy), "label '%s' covers point '%s'" %
                                     (t.get_text(), other.get_text()))

    def test_point_labels_do_not_overlap(self):
        names = [c[0] for c in CLUSTER]
        code, figs = in_process("matrix", "--front", self.table_front, "--mark", self.outcomes,
                                "--out", self.out("labels.png"))
        self.assertEqual(code, 0)
        k = 4
        grid = [ax for ax in figs[0].axes[:k * k]]
        labelled = 0
        for i in range(k):
            for j in range(i):
                self.assertLabelsApart(grid[i * k + j], names)
                labelled += 1
        self.assertEqual(labelled, 6)
        code, figs = in_process("front2d", "--front", self.table_front, "--objectives",
                                "speed,lateral", "--mark", self.outcomes, "--out",
                                self.out("labels2d.png"))
        self.assertEqual(code, 0)
        self.assertLabelsApart(figs[0].axes[0], names)

    def test_title_and_size(self):
        p = self.out("sized.png")
        r = run_here("front2d", "--front", self.table_front, "--objectives", "speed,gyro", "--title",
                "Speed against gyro", "--size", "5,3", "--out", p)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(png_size(p), (750, 450))  # 5 x 3 in at 150 dpi
        s = self.out("sized.svg")
        self.assertEqual(run_here("front2d", "--front", self.table_front, "--objectives",
                             "speed,gyro", "--title", "Speed against gyro", "--out",
                             s).returncode, 0)
        self.assertIn("Speed against gyro", svg_texts(s))
        r = run_here("front2d", "--front", self.table_front, "--objectives", "speed,gyro", "--size",
                "big", "--out", self.out("bad_size.png"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("--size", r.stderr)
        self.assertFalse(os.path.exists(self.out("bad_size.png")))

    def test_pdf_output_deterministic(self):
        a, b = self.out("v_a.pdf"), self.out("v_b.pdf")
        for p in (a, b):
            r = run_here("front2d", "--front", self.table_front, "--objectives", "speed,lateral",
                    "--mark", self.outcomes, "--out", p)
            self.assertEqual(r.returncode, 0, r.stderr)
        with open(a, "rb") as fa, open(b, "rb") as fb:
            da, db = fa.read(), fb.read()
        self.assertTrue(da.startswith(b"%PDF-"))
        self.assertGreater(len(da), 5000)
        self.assertEqual(da, db)

    def test_front2d_asks_for_a_projection(self):
        r = run_here("front2d", "--front", self.table_front, "--out", self.out("proj.png"))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1)
        self.assertIn("4 objectives", r.stderr)
        self.assertIn("--objectives", r.stderr)
        self.assertFalse(os.path.exists(self.out("proj.png")))
        r = run_here("front2d", "--front", self.table_front, "--objectives", "speed", "--out",
                self.out("proj.png"))
        self.assertEqual(r.returncode, 2)
        p = self.out("proj.svg")
        r = run_here("front2d", "--front", self.table_front, "--objectives", "gyro,speed", "--out", p)
        self.assertEqual(r.returncode, 0, r.stderr)
        text = svg_texts(p)
        self.assertIn("projection of 4 objectives", text)
        self.assertIn("gyro [deg] (minimise)", text)

    def test_convergence_one_seed_has_no_band_legend(self):
        one = self.out("one_seed.csv")
        write(one, ["units: hypervolume:-"], ["optimiser", "seed", "evaluations", "hypervolume"],
              [["nsga2", 1, e, e / 100.0] for e in range(0, 1001, 100)])
        p = self.out("one.svg")
        r = run_here("convergence", "--history", one, "--out", p)
        self.assertEqual(r.returncode, 0, r.stderr)
        text = svg_texts(p)
        self.assertIn("nsga2 (1 seed)", text)
        self.assertNotIn("interquartile", text)
        code, figs = in_process("convergence", "--history", one, "--out", self.out("one.png"))
        self.assertEqual(code, 0)
        self.assertEqual(len(figs[0].axes[0].collections), 0)  # no band drawn
        two = self.out("two_seeds.csv")
        write(two, [], ["optimiser", "seed", "evaluations", "hypervolume"],
              [["nsga2", s, e, s * e / 100.0] for s in (1, 2) for e in range(0, 1001, 100)])
        p2 = self.out("two.svg")
        self.assertEqual(run_here("convergence", "--history", two, "--label", "nsga2=NSGA-II",
                             "--out", p2).returncode, 0)
        text = svg_texts(p2)
        self.assertIn("interquartile range over seeds", text)
        self.assertIn("NSGA-II (median of 2 seeds)", text)

    def test_matrix_histograms_have_a_count_axis(self):
        code, figs = in_process("matrix", "--front", self.table_front, "--front",
                                self.run_front, "--out", self.out("counts.png"))
        self.assertEqual(code, 0)
        counts = [ax for ax in figs[0].axes if ax.get_ylabel() == "count"]
        self.assertEqual(len(counts), 4)
        for ax in counts:
            ticks = [t for t in ax.get_yticks() if ax.get_ylim()[0] <= t <= ax.get_ylim()[1]]
            self.assertGreaterEqual(len(ticks), 2)
            self.assertTrue(all(float(t).is_integer() for t in ticks), ticks)
            # The tallest bar is a whole count reached by the data (40 rows, 15 bins).
            self.assertGreaterEqual(ax.get_ylim()[1], 3)

    def test_parallel_value_labels_clear_of_the_axes(self):
        code, figs = in_process("matrix", "--front", self.table_front, "--mark", self.outcomes,
                                "--out", self.out("par.png"))
        self.assertEqual(code, 0)
        ax = figs[1].axes[0]
        renderer = figs[1].canvas.get_renderer()
        verticals = [ln for ln in ax.get_lines()
                     if len(ln.get_xdata()) == 2 and ln.get_xdata()[0] == ln.get_xdata()[1]]
        self.assertEqual(len(verticals), 4)
        values = [t for t in ax.texts if _is_float(t.get_text())]
        self.assertEqual(len(values), 8)  # top and bottom of four axes
        for t in values:
            tb = t.get_window_extent(renderer)
            for ln in verticals:
                lb = ln.get_window_extent(renderer)  # zero width: widen to the line's width
                half = ln.get_linewidth() * figs[1].dpi / 72.0 / 2
                from matplotlib.transforms import Bbox
                lb = Bbox.from_extents(lb.x0 - half, lb.y0, lb.x1 + half, lb.y1)
                self.assertFalse(boxes_overlap(tb, lb), "value '%s' sits on an axis line" %
                                 t.get_text())


def _is_float(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


LEGS = ["L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4"]
DT = 5.0 / 720.0


def write_trace(path, rows=60, period=None, move=0.001, stance=None):
    """A synthetic 'gaitlab walk --trace' file: the base moves `move` m along x per row, the
    joints stay at 0 (so each foot moves with the base), and leg k is in contact while
    (row // period[k]) is even; the attitude is constant. stance(row) gives the stance_<leg>
    columns (the controller's phase, every leg alike); None writes none, as traces before
    them. Returns the expected contact phases per leg."""
    period = period or {leg: 6 + k for k, leg in enumerate(LEGS)}
    cols = ["t_s", "base_x_m", "base_y_m", "base_z_m", "roll_rad", "pitch_rad", "yaw_rad",
            "gyro_x_radps", "gyro_y_radps", "gyro_z_radps"]
    cols += ["contact_" + l for l in LEGS]
    if stance:
        cols += ["stance_" + l for l in LEGS]
    cols += ["q_%s_%s_rad" % (l, j) for l in LEGS for j in ("hip_yaw", "hip_pitch", "knee")]
    cols += ["tau_%s_%s_Nm" % (l, j) for l in LEGS for j in ("hip_yaw", "hip_pitch", "knee")]
    data, phases = [], {l: [] for l in LEGS}
    for r in range(rows):
        row = [(r + 1) * DT, move * r, 0.0, 0.1 + 0.001 * (r % 3), 0.01, -0.02, 0.3, 0, 0, 0]
        row += [1 if (r // period[l]) % 2 == 0 else 0 for l in LEGS]
        if stance:
            row += [1 if stance(r) else 0] * len(LEGS)
        row += [0.0] * 24
        row += [1.0 if r == 5 else 0.2] * 24  # every torque at its limit in one row of 60
        data.append(row)
    for l in LEGS:
        start = None
        for r in range(rows + 1):
            on = r < rows and (r // period[l]) % 2 == 0
            if on and start is None:
                start = r
            elif not on and start is not None:
                phases[l].append((start, r - 1))
                start = None
    write(path, ["gaitlab walk trace: one row per control step (5/720 s)",
                 "units: t_s s; base_* m (world); roll/pitch/yaw rad (yaw unwrapped); gyro_* "
                 "rad/s (body frame); contact_* 0/1 foot button; q_* rad; tau_* N m"],
          cols, data)
    return phases


class TraceFiguresTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.trace = os.path.join(cls.tmp.name, "walk.csv")
        cls.phases = write_trace(cls.trace)
        cls.trace_b = os.path.join(cls.tmp.name, "other.csv")
        cls.phases_b = write_trace(cls.trace_b, rows=40,
                                   period={l: 4 for l in LEGS})

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def out(self, name):
        return os.path.join(self.tmp.name, name)

    def test_gait_diagram_bars_per_leg(self):
        code, figs = in_process("gait", "--trace", self.trace, "--out", self.out("gait.png"))
        self.assertEqual(code, 0)
        self.assertEqual(len(figs[0].axes), 1)
        ax = figs[0].axes[0]
        bars = {c.get_gid(): c for c in ax.collections}
        self.assertEqual(sorted(bars), sorted("stance " + l for l in LEGS))
        for l in LEGS:
            paths = bars["stance " + l].get_paths()
            self.assertEqual(len(paths), len(self.phases[l]), l)
            # The first bar starts where the first stance row's step starts (t = 0).
            x0 = min(v[0] for v in paths[0].vertices)
            self.assertAlmostEqual(x0, self.phases[l][0][0] * DT, places=9)
        # First leg on top, as in the thesis's gait figures; duty factor in the tick label.
        labels = [t.get_text() for t in ax.get_yticklabels()]
        ys = list(ax.get_yticks())
        self.assertTrue(labels[ys.index(max(ys))].startswith("L1"), labels)
        self.assertTrue(all("%" in s for s in labels))
        self.assertTrue(os.path.getsize(self.out("gait.png")) > 10000)

    def test_gait_diagram_one_panel_per_trace(self):
        p = self.out("gait2.svg")
        code, figs = in_process("gait", "--trace", self.trace, "--label", "default tripod",
                                "--trace", self.trace_b, "--label", "trained tripod",
                                "--out", p)
        self.assertEqual(code, 0)
        self.assertEqual(len(figs[0].axes), 2)
        text = svg_texts(p)
        self.assertIn("default tripod", text)
        self.assertIn("trained tripod", text)
        second = {c.get_gid(): c for c in figs[0].axes[1].collections}
        self.assertEqual(len(second["stance R4"].get_paths()), len(self.phases_b["R4"]))

    def test_joints_against_urdf_limits(self):
        code, figs = in_process("joints", "--trace", self.trace, "--out", self.out("j.png"))
        self.assertEqual(code, 0)
        axes = figs[0].axes
        self.assertEqual(len(axes), 6)

        def limits(ax):
            return sorted(round(ln.get_ydata()[0], 6) for ln in ax.get_lines()
                          if ln.get_gid() == "limit")
        # robots/steve/steve.urdf: hip yaw +-pi/4, hip pitch +-pi/2, knee -2.6..0.5, effort 1.
        self.assertEqual(limits(axes[0]), [round(-math.pi / 4, 6), round(math.pi / 4, 6)])
        # Angles on the top row, torques below.
        self.assertEqual(limits(axes[1]), [round(-math.pi / 2, 6), round(math.pi / 2, 6)])
        self.assertEqual(limits(axes[2]), [-2.6, 0.5])
        for ax in axes[3:]:
            self.assertEqual(limits(ax), [-1.0, 1.0])
            self.assertIn("at limit 1.7% of steps", ax.get_title())  # 1 row of 60
            self.assertEqual(len([ln for ln in ax.get_lines() if ln.get_gid() != "limit"]), 8)
        # The limits come from the URDF given: change one and the line moves.
        with open(os.path.join(SOURCE, "robots", "steve", "steve.urdf")) as f:
            urdf = f.read()
        changed = self.out("changed.urdf")
        with open(changed, "w") as f:
            f.write(urdf.replace('lower="-2.6" upper="0.5"', 'lower="-2.0" upper="0.3"'))
        code, figs = in_process("joints", "--trace", self.trace, "--urdf", changed, "--out",
                                self.out("j2.png"))
        self.assertEqual(code, 0)
        self.assertEqual(limits(figs[0].axes[2]), [-2.0, 0.3])

    def test_body_height_and_attitude(self):
        p = self.out("body.svg")
        code, figs = in_process("body", "--trace", self.trace, "--trace", self.trace_b,
                                "--out", p)
        self.assertEqual(code, 0)
        axes = figs[0].axes
        self.assertEqual(len(axes), 4)
        self.assertEqual([len(ax.get_lines()) for ax in axes], [2, 2, 2, 2])
        text = svg_texts(p)
        for s in ("body height [m]", "roll [rad]", "pitch [rad]", "yaw (unwrapped) [rad]",
                  "walk", "other"):
            self.assertIn(s, text)

    def test_slip_per_stance_phase(self):
        table = self.out("slip.csv")
        code, figs = in_process("slip", "--trace", self.trace, "--table", table, "--out",
                                self.out("slip.png"))
        self.assertEqual(code, 0)
        self.assertEqual(len(figs[0].axes), 8)
        with open(table) as f:
            lines = [l for l in f.read().splitlines() if not l.startswith("#")]
        self.assertEqual(lines[0], "leg,start_s,end_s,rows,slip_m")
        rows = [l.split(",") for l in lines[1:]]
        self.assertEqual(len(rows), sum(len(p) for p in self.phases.values()))
        for leg, start, end, n, slip in rows:
            # Joints at 0 and no rotation: the foot moves with the base, 1 mm per row.
            self.assertAlmostEqual(float(slip), 0.001 * (int(n) - 1), places=12)
        for ax, leg in zip(figs[0].axes, LEGS):
            bars = [p for p in ax.patches]
            self.assertEqual(len(bars), len(self.phases[leg]), leg)

    def test_slip_counts_the_controllers_stance_only(self):
        # Every foot down for all 60 rows, but the controller swings every leg in rows 20-29
        # (a foot dragged along in swing): slip counts rows 0-19 and 30-59, as slip_ratio does,
        # while the gait diagram's phases (the button) stay one run per leg.
        trace = self.out("stance.csv")
        write_trace(trace, period={l: 100 for l in LEGS}, stance=lambda r: not 20 <= r < 30)
        table = self.out("stance_slip.csv")
        self.assertEqual(in_process("slip", "--trace", trace, "--table", table, "--out",
                                    self.out("stance.png"))[0], 0)
        with open(table) as f:
            rows = [l.split(",") for l in f.read().splitlines()[3:]]
        self.assertEqual(len(rows), 2 * len(LEGS))
        for leg, start, end, n, slip in rows:
            self.assertIn(int(n), (20, 30))
            self.assertAlmostEqual(float(slip), 0.001 * (int(n) - 1), places=12)
        sys.path.insert(0, os.path.join(SOURCE, "tools"))
        import plot_front
        self.assertEqual(plot_front.Trace(trace).stance_phases("L1"), [(0, 59)])
        bad = self.out("badstance.csv")
        write_trace(bad, stance=lambda r: True)
        with open(bad) as f:
            lines = f.read().splitlines()
        cells = lines[5].split(",")
        cells[18] = "2"  # stance_L1 (10 state columns, 8 contact columns, then stance)
        lines[5] = ",".join(cells)
        with open(bad, "w") as f:
            f.write("\n".join(lines) + "\n")
        r = run_here("slip", "--trace", bad, "--out", self.out("bad.png"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("column 'stance_L1'", r.stderr)

    def test_slip_feet_on_the_ground_in_a_real_walk(self):
        binary = os.environ.get("GAITLAB_BINARY", os.path.join(SOURCE, "build", "gaitlab"))
        if not os.path.exists(binary):
            self.skipTest("no gaitlab binary at %s" % binary)
        trace = self.out("real.csv")
        r = subprocess.run([binary, "walk", "--gait", "tripod", "--seconds", "2", "--trace",
                            trace], capture_output=True, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        sys.path.insert(0, os.path.join(SOURCE, "tools"))
        import plot_front
        tr = plot_front.Trace(trace)
        feet, radius = plot_front.foot_positions(tr, plot_front.DEFAULT_URDF, tr.legs)
        # Forward kinematics from the trace puts every foot in contact on the ground (its
        # sphere's bottom within 2 mm of z = 0) and every foot in swing above it.
        touching = 0
        for leg in tr.legs:
            for on, p in zip(tr.contact(leg), feet[leg]):
                if on:
                    self.assertLess(abs(p[2] - radius[leg]), 0.002, leg)
                    touching += 1
        self.assertGreater(touching, 100)
        self.assertEqual(in_process("slip", "--trace", trace, "--out",
                                    self.out("real.png"))[0], 0)

    def test_trace_errors_exit_2(self):
        r = run_here("gait", "--trace", self.out("none.csv"), "--out", self.out("e.png"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("trace file not found", r.stderr)
        notrace = self.out("notrace.csv")
        write(notrace, [], ["t_s", "base_z_m"], [[0.1, 0.1], [0.2, 0.1]])
        r = run_here("gait", "--trace", notrace, "--out", self.out("e.png"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("no contact_<leg> columns", r.stderr)
        r = run_here("gait", "--trace", self.trace, "--legs", "L1,X9", "--out", self.out("e.png"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("no leg 'X9'", r.stderr)
        r = run_here("joints", "--trace", self.trace, "--urdf", self.out("none.urdf"), "--out",
                self.out("e.png"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("--urdf", r.stderr)
        self.assertFalse(os.path.exists(self.out("e.png")))


class InterpreterTest(unittest.TestCase):
    def test_missing_matplotlib_says_how_to_get_it(self):
        # -S leaves out site-packages, where Debian's matplotlib lives: an interpreter without it.
        with tempfile.TemporaryDirectory() as d:
            out = os.path.join(d, "x.png")
            r = subprocess.run([sys.executable, "-S", TOOL, "front2d", "--front", TOOL, "--out",
                                out], capture_output=True, text=True, timeout=60)
            self.assertEqual(r.returncode, 1, r.stderr)
            lines = r.stderr.strip().splitlines()
            self.assertEqual(len(lines), 1, r.stderr)
            self.assertIn("matplotlib", lines[0])
            self.assertIn("tools/setup.sh", lines[0])
            self.assertFalse(os.path.exists(out))

    def test_no_rerun_under_another_interpreter(self):
        # A python3 on PATH without matplotlib (a pyenv one, say) must fail saying so, not
        # quietly hand the job to /usr/bin/python3.
        import shutil
        other = shutil.which("python3")
        if not other or os.path.realpath(other) == os.path.realpath(sys.executable):
            self.skipTest("no second python3 on PATH")
        probe = subprocess.run([other, "-c", "import matplotlib"], capture_output=True)
        if probe.returncode == 0:
            self.skipTest("%s has matplotlib" % other)
        with tempfile.TemporaryDirectory() as d:
            r = subprocess.run([other, TOOL, "front2d", "--front", TOOL, "--out",
                                os.path.join(d, "x.png")], capture_output=True, text=True,
                               timeout=60)
            self.assertEqual(r.returncode, 1, r.stderr)
            self.assertIn("tools/setup.sh", r.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)
