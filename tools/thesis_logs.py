#!/usr/bin/env python3
"""The thesis's rotation and gyro logs read three ways, from `gaitlab walk --trace` files.

The thesis builds its fitness costs by "cumulatively adding" the robot's yaw rotation at every
time step (thesis.md line 599) and every rotation the gyro measures (line 605). The text leaves
open whether the values added are signed or absolute, and whether a rate is multiplied by the
step. gaitlab's rollouts use reading A (robots/steve/rollout.cpp); this tool shows what readings
B and C give on the same walks, and what eq. (19) becomes under each:

  A  rotation = sum |d yaw| (the yaw travelled, deg); gyro = sum (|wx|+|wy|+|wz|) dt (deg)
  B  rotation = |sum d yaw| (the net heading change, deg); gyro = |sum (wx+wy+wz) dt| (deg)
  C  rotation = sum |yaw_t| over the control steps (deg x steps); gyro = sum (|wx|+|wy|+|wz|)
     over the control steps without dt (deg/s x steps)

A time step is a control step, 5/720 s (line 525 fixes the unit: 5 s are two 360-unit cycles).
Usage: thesis_logs.py NAME=TRACE.csv [NAME=TRACE.csv ...] [--csv OUT.csv [--force]]
Prints a Markdown table (angles in degrees); --csv writes the same figures with a header.
Exit 2 on bad input, naming the file.
"""
import csv
import math
import os
import sys

DEG = 180.0 / math.pi


def fail(message):
    print("thesis_logs: " + message, file=sys.stderr)
    sys.exit(2)


def read_trace(path):
    try:
        with open(path, newline="") as f:
            rows = [line for line in f if not line.startswith("#")]
    except OSError as e:
        fail("cannot read '%s': %s" % (path, e.strerror))
    reader = csv.DictReader(rows)
    need = ["t_s", "base_x_m", "base_y_m", "yaw_rad", "gyro_x_radps", "gyro_y_radps",
            "gyro_z_radps"]
    if reader.fieldnames is None or any(n not in reader.fieldnames for n in need):
        fail("'%s' is not a gaitlab walk trace (needs columns %s)" % (path, ", ".join(need)))
    out = []
    for k, row in enumerate(reader):
        try:
            out.append({n: float(row[n]) for n in need})
        except (TypeError, ValueError):
            fail("'%s' row %d: a value is not a number" % (path, k + 1))
    if len(out) < 2:
        fail("'%s' holds fewer than two steps" % path)
    return out


def readings(trace):
    """(rotation, gyro) under readings A, B and C, and the walk's forward and lateral metres."""
    dt = trace[1]["t_s"] - trace[0]["t_s"]
    # The trace starts one control step in, from yaw 0 at rest.
    yaws = [0.0] + [r["yaw_rad"] for r in trace]
    dyaw = [b - a for a, b in zip(yaws, yaws[1:])]
    gyro_abs = [abs(r["gyro_x_radps"]) + abs(r["gyro_y_radps"]) + abs(r["gyro_z_radps"])
                for r in trace]
    gyro_signed = [r["gyro_x_radps"] + r["gyro_y_radps"] + r["gyro_z_radps"] for r in trace]
    return {
        "A": (sum(abs(d) for d in dyaw) * DEG, sum(gyro_abs) * dt * DEG),
        "B": (abs(sum(dyaw)) * DEG, abs(sum(gyro_signed) * dt) * DEG),
        "C": (sum(abs(y) for y in yaws[1:]) * DEG, sum(gyro_abs) * DEG),
        # Along and across the initial heading (+x forward in gaitlab; the thesis's Y and X).
        "forward": trace[-1]["base_x_m"],
        "lateral": trace[-1]["base_y_m"],
    }


def fitness(forward, lateral, rotation, gyro):
    return 1000.0 * forward - (10.0 * lateral) ** 2 - rotation - gyro / 2.0  # eq. (19)


def main(argv):
    args, out, force = [], None, False
    it = iter(argv)
    for a in it:
        if a == "--csv":
            out = next(it, None)
            if not out:
                fail("--csv needs a file")
        elif a == "--force":
            force = True
        elif a in ("-h", "--help"):
            print(__doc__)
            return 0
        else:
            args.append(a)
    if not args:
        fail("give at least one NAME=TRACE.csv")
    if out and os.path.exists(out) and not force:
        fail("--csv '%s' exists; give --force to replace it" % out)
    rows = []
    for a in args:
        name, sep, path = a.partition("=")
        if not sep or not name or not path:
            fail("'%s' is not NAME=TRACE.csv" % a)
        r = readings(read_trace(path))
        row = [name]
        for key in "ABC":
            rot, gyro = r[key]
            row += [rot, gyro, fitness(r["forward"], r["lateral"], rot, gyro)]
        rows.append(row)
    print("| walk | A rotation | A gyro | A fitness | B rotation | B gyro | B fitness | "
          "C rotation | C gyro | C fitness |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for row in rows:
        print("| " + row[0] + " | " + " | ".join("%.2f" % v for v in row[1:]) + " |")
    if out:
        header = ["walk"] + ["%s_%s" % (k, f) for k in "abc"
                             for f in ("rotation_deg", "gyro_deg", "fitness")]
        tmp = "%s.tmp.%d" % (out, os.getpid())
        with open(tmp, "w", newline="") as f:
            f.write("# the thesis's rotation and gyro logs read three ways (tools/thesis_logs.py):"
                    " a = gaitlab's (|d yaw| and |w| dt summed, deg), b = signed sums (deg), c ="
                    " values summed per control step without dt (deg x steps, deg/s x steps);"
                    " fitness eq. (19) under each\n")
            w = csv.writer(f)
            w.writerow(header)
            for row in rows:
                w.writerow([row[0]] + [repr(v) for v in row[1:]])
        os.replace(tmp, out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
