#!/usr/bin/env python3
"""Tests of tools/thesis_logs.py on a trace written here: the three readings of the thesis's
rotation and gyro logs by hand, eq. (19) under each, the CSV output's header, and input errors
(exit 2, one line naming the file; an existing --csv kept without --force)."""
import math
import os
import subprocess
import sys
import tempfile
import unittest

SOURCE = os.environ.get("GAITLAB_SOURCE_DIR") or os.path.abspath(
    os.path.join(os.path.dirname(__file__), "..", ".."))
TOOL = os.path.join(SOURCE, "tools", "thesis_logs.py")
DEG = 180 / math.pi


def run(*args):
    return subprocess.run([sys.executable, TOOL] + list(args), capture_output=True, text=True,
                          timeout=60)


class ThesisLogs(unittest.TestCase):
    def setUp(self):
        self.dir = tempfile.mkdtemp()
        self.trace = os.path.join(self.dir, "walk.csv")
        dt = 5 / 720
        rows = [  # t, x, y, yaw, gyro x y z
            (dt, 0.001, 0.0, 0.01, 1.0, -1.0, 0.5),
            (2 * dt, 0.002, 0.001, 0.0, 0.0, 0.0, -0.5),
            (3 * dt, 0.003, 0.002, 0.02, 0.25, 0.0, 0.0),
        ]
        with open(self.trace, "w") as f:
            f.write("# gaitlab walk trace\n# units: ...\n")
            f.write("t_s,base_x_m,base_y_m,base_z_m,roll_rad,pitch_rad,yaw_rad,gyro_x_radps,"
                    "gyro_y_radps,gyro_z_radps\n")
            for t, x, y, yaw, gx, gy, gz in rows:
                f.write("%r,%r,%r,0.1,0,0,%r,%r,%r,%r\n" % (t, x, y, yaw, gx, gy, gz))
        self.dt = dt

    def test_three_readings_by_hand(self):
        out = os.path.join(self.dir, "logs.csv")
        r = run("w=" + self.trace, "--csv", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(out) as f:
            lines = [l for l in f if not l.startswith("#")]
        header = lines[0].strip().split(",")
        self.assertEqual(len(header), len(set(header)))
        v = dict(zip(header, lines[1].strip().split(",")))
        rot_a, rot_b, rot_c = 0.04 * DEG, 0.02 * DEG, 0.03 * DEG
        gyro_a = (2.5 + 0.5 + 0.25) * self.dt * DEG
        gyro_b = abs((0.5 - 0.5 + 0.25) * self.dt) * DEG
        gyro_c = (2.5 + 0.5 + 0.25) * DEG
        for key, want in (("a_rotation_deg", rot_a), ("b_rotation_deg", rot_b),
                          ("c_rotation_deg", rot_c), ("a_gyro_deg", gyro_a),
                          ("b_gyro_deg", gyro_b), ("c_gyro_deg", gyro_c)):
            self.assertAlmostEqual(float(v[key]), want, places=12, msg=key)
        fit_a = 1000 * 0.003 - (10 * 0.002) ** 2 - rot_a - gyro_a / 2
        self.assertAlmostEqual(float(v["a_fitness"]), fit_a, places=12)
        self.assertIn("| w |", r.stdout)

    def test_bad_input_exits_two_and_keeps_files(self):
        bad = os.path.join(self.dir, "bad.csv")
        with open(bad, "w") as f:
            f.write("a,b\n1,2\n")
        r = run("w=" + bad)
        self.assertEqual(r.returncode, 2)
        self.assertIn(bad, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1)
        self.assertEqual(run("nonsense").returncode, 2)
        out = os.path.join(self.dir, "keep.csv")
        with open(out, "w") as f:
            f.write("mine\n")
        r = run("w=" + self.trace, "--csv", out)
        self.assertEqual(r.returncode, 2)
        with open(out) as f:
            self.assertEqual(f.read(), "mine\n")
        self.assertEqual(run("w=" + self.trace, "--csv", out, "--force").returncode, 0)


if __name__ == "__main__":
    unittest.main()
