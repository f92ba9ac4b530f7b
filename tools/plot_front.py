#!/usr/bin/env python3
"""Figures from gaitlab CSV files: 2-D fronts, gait-objective scatter matrix and parallel
coordinates, and indicator convergence over evaluations.

Reads the gaitlab CSV layout (core/csv.hpp): '#' comment lines, one header row naming each
column once, data rows. A header that names a column twice, or a first row of numbers, is refused
(a reader would otherwise pick one of two same-named columns, or lose a row). Front files name
their objective columns in "# objectives: name:min,name:max,..."; gaitlab's front and population
files prefix genes with "x." and metrics with "m.", so an objective's plain name is the objective
(a gait's gene x.speed is the commanded speed, objective speed the achieved one). Units come
from "# units: col:unit,col:unit" lines, a third field in the objectives line
("speed:max:m/s"), or a unit suffix on the column name (forward_m, time_s, yaw_rad, ..._ratio).

The output format follows the --out extension (.png or .svg). Input errors print one line
"plot_front: error: ..." and exit 2; a missing matplotlib/numpy exits 1.
Standard library + numpy + matplotlib (Agg) only.
"""
import argparse
import math
import os
import sys

PROG = "plot_front"
DEBIAN_PYTHON = "/usr/bin/python3"


class InputError(Exception):
    """The user's fault (bad file, column, value): one line, exit 2."""


# ---------------------------------------------------------------------------------------------
# CSV reading (mirrors core/csv.cpp read_csv)


class Table:
    def __init__(self, path, comments, columns, rows):
        self.path = path
        self.comments = comments  # without the leading "# "
        self.columns = columns
        self.rows = rows

    def comment_value(self, key):
        prefix = key + ":"
        for c in self.comments:
            if c.startswith(prefix):
                return c[len(prefix):].strip()
        return ""

    def col(self, name):
        if name not in self.columns:
            raise InputError("'%s' has no column '%s' (columns: %s)" %
                             (self.path, name, ",".join(self.columns)))
        return self.columns.index(name)

    def numbers(self, name, rows=None):
        """Column `name` as finite floats over `rows` (default all)."""
        i = self.col(name)
        out = []
        for r in (range(len(self.rows)) if rows is None else rows):
            s = self.rows[r][i]
            try:
                v = float(s)
            except ValueError:
                v = None
            if v is None or not math.isfinite(v):
                raise InputError("'%s' row %d, column '%s': '%s' is not a finite number" %
                                 (self.path, r + 1, name, s))
            out.append(v)
        return out

    def strings(self, name, rows=None):
        i = self.col(name)
        return [self.rows[r][i] for r in (range(len(self.rows)) if rows is None else rows)]

    def objectives(self):
        """[(name, sense, unit-or-'')] from the '# objectives:' line; [] when absent."""
        line = self.comment_value("objectives")
        out = []
        for item in filter(None, (s.strip() for s in line.split(","))):
            parts = item.split(":")
            if len(parts) < 2 or parts[1] not in ("min", "max"):
                raise InputError("'%s': bad '# objectives:' entry '%s' (want name:min or name:max)"
                                 % (self.path, item))
            out.append((parts[0], parts[1], ":".join(parts[2:])))
        return out

    def units(self):
        """{column: unit} from '# units:' lines and the objectives line."""
        u = {}
        for c in self.comments:
            if c.startswith("units:"):
                for item in filter(None, (s.strip() for s in c[6:].split(","))):
                    if ":" in item:
                        k, v = item.split(":", 1)
                        u[k.strip()] = v.strip()
        for name, _, unit in self.objectives():
            if unit and name not in u:
                u[name] = unit
        return u


def _is_number(s):
    try:
        float(s)
        return True
    except ValueError:
        return False


def read_csv(path, what):
    if not os.path.isfile(path):
        raise InputError("%s file not found: '%s'" % (what, path))
    comments, columns, rows = [], None, []
    try:
        with open(path, encoding="utf-8") as f:
            for lineno, line in enumerate(f, 1):
                line = line.rstrip("\r\n")
                if not line:
                    continue
                if line.startswith("#"):
                    c = line[1:]
                    comments.append(c[1:] if c.startswith(" ") else c)
                    continue
                cells = [s.strip() for s in line.split(",")]
                if columns is None:
                    if all(_is_number(c) for c in cells):
                        raise InputError("'%s' line %d: the first row is numbers, not a header "
                                         "naming the columns" % (path, lineno))
                    seen = {}
                    for k, c in enumerate(cells):
                        if c in seen:
                            raise InputError("'%s': column '%s' appears twice in the header "
                                             "(columns %d and %d)"
                                             % (path, c, seen[c] + 1, k + 1))
                        seen[c] = k
                    columns = cells
                    continue
                if len(cells) != len(columns):
                    raise InputError("'%s' line %d: %d fields, header has %d" %
                                     (path, lineno, len(cells), len(columns)))
                rows.append(cells)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError("cannot read %s file '%s': %s" % (what, path, e))
    if columns is None:
        raise InputError("%s file '%s' has no header row" % (what, path))
    if not rows:
        raise InputError("%s file '%s' has no data rows" % (what, path))
    return Table(path, comments, columns, rows)


def feasible_rows(t):
    """Row indices to plot: all rows, or those with feasible true when the column exists."""
    if "feasible" not in t.columns:
        return list(range(len(t.rows)))
    i = t.col("feasible")
    keep = []
    for r, row in enumerate(t.rows):
        v = row[i].strip().lower()
        if v in ("1", "true", "yes"):
            keep.append(r)
        elif v not in ("0", "false", "no"):
            raise InputError("'%s' row %d, column 'feasible': '%s' is not 0/1/true/false" %
                             (t.path, r + 1, row[i]))
    if not keep:
        raise InputError("'%s' has no feasible rows (of %d)" % (t.path, len(t.rows)))
    return keep


_SUFFIX_UNITS = [("_rad_s", "rad/s"), ("_m_s", "m/s"), ("_mps", "m/s"), ("_rad", "rad"),
                 ("_deg", "deg"), ("_m", "m"), ("_s", "s"), ("_j", "J"), ("_w", "W"),
                 ("_n", "N"), ("_kg", "kg"), ("_ratio", "-")]


def unit_of(name, units):
    if name in units:
        return units[name]
    low = name.lower()
    for suffix, unit in _SUFFIX_UNITS:
        if low.endswith(suffix) and len(low) > len(suffix):
            return unit
    return ""


def axis_label(name, units, sense=None):
    u = unit_of(name, units)
    text = name + (" [%s]" % u if u else "")
    if sense:
        text += " (%s)" % ("maximise" if sense == "max" else "minimise")
    return text


def default_objectives(t):
    obj = t.objectives()
    if obj:
        return [n for n, _, _ in obj]
    return list(t.columns)


def senses_of(t):
    return {n: s for n, s, _ in t.objectives()}


# ---------------------------------------------------------------------------------------------
# matplotlib set-up and output


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams.update({
        "svg.fonttype": "none",  # keep text as <text>: smaller files, searchable labels
        "svg.hashsalt": "gaitlab",  # deterministic ids: same inputs -> same bytes
        "font.size": 9,
    })
    import matplotlib.pyplot as plt
    return plt


def check_out(path):
    ext = os.path.splitext(path)[1].lower()
    if ext not in (".png", ".svg"):
        raise InputError("--out '%s': extension must be .png or .svg" % path)
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise InputError("--out '%s': directory '%s' does not exist" % (path, d))
    return ext


def save(fig, path):
    ext = check_out(path)
    # No date/version metadata so identical inputs give identical files.
    meta = {"Date": None} if ext == ".svg" else {"Software": None}
    fig.savefig(path, dpi=150, metadata=meta)
    print(path)


COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#17becf", "#7f7f7f", "#bcbd22"]
MARKS = ["*", "D", "P", "X", "^", "v", "s", "h"]


def labels_for(fronts, labels):
    if labels and len(labels) > len(fronts):
        raise InputError("%d --label values for %d --front files" % (len(labels), len(fronts)))
    out = list(labels or [])
    for f in fronts[len(out):]:
        out.append(os.path.splitext(os.path.basename(f))[0])
    return out


# ---------------------------------------------------------------------------------------------
# front2d


def cmd_front2d(a):
    labels = labels_for(a.front, a.label)
    check_out(a.out)
    tables = [read_csv(f, "front") for f in a.front]
    first = tables[0]
    names = default_objectives(first)
    if len(names) < 2 and not (a.x and a.y):
        raise InputError("'%s': need two columns to plot, found %s" % (first.path, names))
    x = a.x or names[0]
    y = a.y or names[1]
    if x == y:
        raise InputError("--x and --y are both '%s'" % x)
    units = first.units()
    senses = senses_of(first)
    data = []
    for t in tables:
        rows = feasible_rows(t)
        data.append((t.numbers(x, rows), t.numbers(y, rows)))
    truth = None
    if a.true_front:
        tt = read_csv(a.true_front, "true front")
        truth = (tt.numbers(x), tt.numbers(y))

    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    if truth:
        order = sorted(range(len(truth[0])), key=lambda i: truth[0][i])
        ax.plot([truth[0][i] for i in order], [truth[1][i] for i in order], ".", ms=2,
                color="0.55", label="true front (%d pts)" % len(order), zorder=1)
    for k, ((xs, ys), lab) in enumerate(zip(data, labels)):
        ax.scatter(xs, ys, s=16, color=COLOURS[k % len(COLOURS)], marker="o", alpha=0.85,
                   edgecolors="none", label="%s (%d pts)" % (lab, len(xs)), zorder=2 + k)
    ax.set_xlabel(axis_label(x, units, senses.get(x)))
    ax.set_ylabel(axis_label(y, units, senses.get(y)))
    problem = first.comment_value("problem")
    ax.set_title("Front: %s vs %s%s" % (y, x, " on " + problem if problem else ""))
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    save(fig, a.out)


# ---------------------------------------------------------------------------------------------
# matrix (scatter matrix + parallel coordinates)


def matrix_paths(out):
    base, ext = os.path.splitext(out)
    return base + "_matrix" + ext, base + "_parallel" + ext


def cmd_matrix(a):
    labels = labels_for(a.front, a.label)
    check_out(a.out)
    tables = [read_csv(f, "front") for f in a.front]
    first = tables[0]
    objs = [s.strip() for s in a.objectives.split(",")] if a.objectives else \
        default_objectives(first)
    objs = [o for o in objs if o]
    if len(objs) < 2:
        raise InputError("need at least two objectives for a matrix, got %s" % objs)
    units = first.units()
    senses = senses_of(first)
    fronts = []
    for t in tables:
        rows = feasible_rows(t)
        fronts.append([t.numbers(o, rows) for o in objs])
    marks = []
    if a.mark:
        mt = read_csv(a.mark, "named points")
        names = mt.strings("name")
        cols = [mt.numbers(o) for o in objs]
        marks = [(n, [c[i] for c in cols]) for i, n in enumerate(names)]

    plt = _plt()
    import numpy as np
    k = len(objs)
    mpath, ppath = matrix_paths(a.out)
    problem = first.comment_value("problem")
    suffix = " on " + problem if problem else ""

    # Scatter matrix: off-diagonal pairs, diagonal histograms; named points on every pair,
    # labelled in the lower triangle.
    def padded(i):
        v = [x for f in fronts for x in f[i]] + [m[1][i] for m in marks]
        lo_, hi_ = min(v), max(v)
        pad = 0.05 * (hi_ - lo_) if hi_ > lo_ else max(abs(lo_) * 0.05, 1e-9)
        return lo_ - pad, hi_ + pad

    ranges = [padded(i) for i in range(k)]
    side = max(1.8 * k, 5.0)
    fig_w = side / 0.85
    fig, axes = plt.subplots(k, k, figsize=(fig_w, side), squeeze=False)
    for i in range(k):
        for j in range(k):
            ax = axes[i][j]
            if i == j:
                for f, vals in enumerate(fronts):
                    ax.hist(vals[i], bins=15, histtype="step", color=COLOURS[f % len(COLOURS)])
                ax.set_yticks([])
            else:
                for f, vals in enumerate(fronts):
                    ax.scatter(vals[j], vals[i], s=6, color=COLOURS[f % len(COLOURS)],
                               alpha=0.6, edgecolors="none")
                for m, (name, v) in enumerate(marks):
                    ax.scatter([v[j]], [v[i]], s=70, marker=MARKS[m % len(MARKS)],
                               color=COLOURS[(m + 3) % len(COLOURS)], edgecolors="k",
                               linewidths=0.5, zorder=5)
                    if i > j:
                        right = v[j] > 0.5 * (ranges[j][0] + ranges[j][1])
                        ax.annotate(name, (v[j], v[i]), xytext=(-5 if right else 5, 3),
                                    textcoords="offset points", fontsize=6.5,
                                    ha="right" if right else "left",
                                    zorder=6).set_in_layout(False)  # keep panel spacing
            ax.set_xlim(ranges[j])  # same range down a column, diagonal included
            if i != j:
                ax.set_ylim(ranges[i])
            ax.tick_params(labelsize=6.5)
            if i == k - 1:
                ax.set_xlabel(axis_label(objs[j], units, senses.get(objs[j])), fontsize=7.5)
            else:
                ax.set_xticklabels([])
            if j == 0:
                ax.set_ylabel(axis_label(objs[i], units, senses.get(objs[i])), fontsize=7.5)
            elif i != j:
                ax.set_yticklabels([])
    handles = [plt.Line2D([], [], ls="", marker="o", color=COLOURS[f % len(COLOURS)],
                          label="%s (%d pts)" % (lab, len(fronts[f][0])))
               for f, lab in enumerate(labels)]
    handles += [plt.Line2D([], [], ls="", marker=MARKS[m % len(MARKS)], ms=9,
                           color=COLOURS[(m + 3) % len(COLOURS)], markeredgecolor="k",
                           label=name) for m, (name, _) in enumerate(marks)]
    fig.legend(handles=handles, loc="center right", fontsize=7.5, frameon=True)
    fig.suptitle("Objective scatter matrix%s (diagonal: histograms)" % suffix)
    fig.tight_layout(rect=(0, 0, 0.85, 0.96))
    save(fig, mpath)
    plt.close(fig)

    # Parallel coordinates: each objective scaled to [0, 1] over everything drawn, flipped for
    # minimised objectives so that up is better on every axis.
    allv = [np.concatenate([np.asarray(f[i]) for f in fronts] +
                           [np.asarray([v[i] for _, v in marks])]) for i in range(k)]
    lo = [float(v.min()) for v in allv]
    hi = [float(v.max()) for v in allv]

    def scale(i, v):
        v = np.atleast_1d(np.asarray(v, dtype=float))
        span = hi[i] - lo[i]
        s = (v - lo[i]) / span if span > 0 else np.full(v.shape, 0.5)
        return s if senses.get(objs[i]) == "max" else 1.0 - s

    fig, ax = plt.subplots(figsize=(max(6.4, 1.6 * k + 2.5), 4.8))
    xs = np.arange(k)
    for f, vals in enumerate(fronts):
        ys = np.vstack([scale(i, vals[i]) for i in range(k)])
        ax.plot(xs, ys, color=COLOURS[f % len(COLOURS)], lw=0.6, alpha=0.35)
        ax.plot([], [], color=COLOURS[f % len(COLOURS)],
                label="%s (%d pts)" % (labels[f], ys.shape[1]))
    ends = []
    for m, (name, v) in enumerate(marks):
        ys = [float(scale(i, v[i])[0]) for i in range(k)]
        c = COLOURS[(m + 3) % len(COLOURS)]
        ax.plot(xs, ys, color=c, lw=2.2, marker=MARKS[m % len(MARKS)], ms=8,
                markeredgecolor="k", label=name, zorder=5)
        ends.append([ys[-1], name, c])
    # Name each marked line beside the last axis, nudged apart so close names stay legible.
    ends.sort()
    for e in range(1, len(ends)):
        ends[e][0] = max(ends[e][0], ends[e - 1][0] + 0.06)
    if ends and ends[-1][0] > 1.0:  # pushed past the top: shift the stack back down
        ends[-1][0] = 1.0
        for e in range(len(ends) - 2, -1, -1):
            ends[e][0] = min(ends[e][0], ends[e + 1][0] - 0.06)
    for y, name, c in ends:
        ax.annotate(name, (xs[-1] + 0.08, y), fontsize=7.5, va="center", color=c, zorder=6)
    for i in range(k):
        ax.axvline(i, color="k", lw=0.8)
        top, bottom = (hi[i], lo[i]) if senses.get(objs[i]) == "max" else (lo[i], hi[i])
        ax.text(i, 1.06, "%.4g" % top, ha="center", va="bottom", fontsize=7)
        ax.text(i, -0.06, "%.4g" % bottom, ha="center", va="top", fontsize=7)
    ax.set_xticks(xs)
    ax.set_xticklabels([axis_label(o, units) + "\n" + ("max" if senses.get(o) == "max" else
                                                      "min") for o in objs], fontsize=8)
    ax.tick_params(axis="x", length=0)
    ax.set_yticks([])
    ax.set_ylim(-0.16, 1.16)
    ax.set_xlim(-0.3, k - 1 + 0.8)
    ax.set_ylabel("scaled objective (top = better)")
    ax.set_title("Parallel coordinates%s" % suffix)
    ax.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=7.5)
    fig.tight_layout()
    save(fig, ppath)
    plt.close(fig)


# ---------------------------------------------------------------------------------------------
# convergence


def runs_by_optimiser(t, indicator, problem):
    """{optimiser: [(evals, values) per seed]} with evaluations sorted and de-duplicated."""
    rows = list(range(len(t.rows)))
    if "problem" in t.columns:
        probs = t.strings("problem")
        present = sorted(set(probs))
        if problem is None:
            if len(present) > 1:
                raise InputError("'%s' holds problems %s: choose one with --problem" %
                                 (t.path, ",".join(present)))
        else:
            rows = [r for r in rows if probs[r] == problem]
            if not rows:
                raise InputError("'%s' has no rows for problem '%s' (problems: %s)" %
                                 (t.path, problem, ",".join(present)))
    elif problem is not None:
        raise InputError("'%s' has no column 'problem' to select '%s' from" % (t.path, problem))
    ev = t.numbers("evaluations", rows)
    val = t.numbers(indicator, rows)
    opt = t.strings("optimiser", rows) if "optimiser" in t.columns else ["all"] * len(rows)
    seed = t.strings("seed", rows) if "seed" in t.columns else ["0"] * len(rows)
    runs = {}
    for e, v, o, s in zip(ev, val, opt, seed):
        runs.setdefault(o, {}).setdefault(s, {})[e] = v  # later row wins on repeated evals
    out = {}
    for o in sorted(runs):
        out[o] = []
        for s in sorted(runs[o]):
            pts = sorted(runs[o][s].items())
            out[o].append(([p[0] for p in pts], [p[1] for p in pts]))
    return out


def summarise(runs, points=200):
    """Median and quartiles over runs on a common evaluations grid.

    The grid spans only the evaluations every run covers (largest first point to smallest last
    point) so nothing is extrapolated; each run is linearly interpolated onto it.
    Returns (grid, q25, median, q75) as numpy arrays.
    """
    import numpy as np
    start = max(r[0][0] for r in runs)
    stop = min(r[0][-1] for r in runs)
    if stop < start:
        raise InputError("runs share no common evaluations range (%g..%g)" % (start, stop))
    grid = np.linspace(start, stop, points) if stop > start else np.array([start])
    # Also keep every recorded evaluation count inside the range, so the curve hits real points.
    recorded = np.unique(np.concatenate([np.asarray(r[0]) for r in runs]))
    grid = np.unique(np.concatenate([grid, recorded[(recorded >= start) & (recorded <= stop)]]))
    ys = np.vstack([np.interp(grid, r[0], r[1]) for r in runs])
    q25, med, q75 = np.percentile(ys, [25, 50, 75], axis=0)
    return grid, q25, med, q75


def cmd_convergence(a):
    check_out(a.out)
    t = read_csv(a.history, "history")
    groups = runs_by_optimiser(t, a.indicator, a.problem)
    units = t.units()
    summaries = {o: summarise(r) for o, r in groups.items()}

    if a.table:
        lines = ["# convergence summary of '%s': median and quartiles over seeds of %s, "
                 "each run linearly interpolated onto a common evaluations grid" %
                 (os.path.basename(t.path), a.indicator),
                 "# units: evaluations:-,q25:%s,median:%s,q75:%s" %
                 (((unit_of(a.indicator, units) or "-"),) * 3),
                 "optimiser,runs,evaluations,q25,median,q75"]
        for o, (g, q25, med, q75) in summaries.items():
            for i in range(len(g)):
                lines.append("%s,%d,%r,%r,%r,%r" % (o, len(groups[o]), float(g[i]),
                                                    float(q25[i]), float(med[i]),
                                                    float(q75[i])))
        try:
            with open(a.table, "w", encoding="utf-8") as f:
                f.write("\n".join(lines) + "\n")
        except OSError as e:
            raise InputError("cannot write --table '%s': %s" % (a.table, e))

    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.4, 4.8))
    for k, (o, (g, q25, med, q75)) in enumerate(summaries.items()):
        c = COLOURS[k % len(COLOURS)]
        n = len(groups[o])
        if len(g) == 1:
            ax.errorbar(g, med, yerr=[med - q25, q75 - med], fmt="o", color=c,
                        label="%s (%d seed%s)" % (o, n, "" if n == 1 else "s"))
            continue
        ax.fill_between(g, q25, q75, color=c, alpha=0.2, lw=0)
        ax.plot(g, med, color=c, lw=1.6, label="%s (median of %d seed%s)" %
                (o, n, "" if n == 1 else "s"))
    ax.plot([], [], color="0.6", lw=6, alpha=0.4, label="interquartile range")
    ax.set_xlabel("evaluations [count]")
    ax.set_ylabel(axis_label(a.indicator, units))
    problem = a.problem or (t.strings("problem")[0] if "problem" in t.columns else "")
    ax.set_title("%s against evaluations%s" % (a.indicator, " on " + problem if problem else ""))
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    save(fig, a.out)


# ---------------------------------------------------------------------------------------------
# command line


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse's usage block is noise here)
        self.exit(2, "%s: error: %s (see --help)\n" % (self.prog, message))


def build_parser():
    p = Parser(prog=PROG, description=__doc__.split("\n\n")[0],
               formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="cmd", metavar="{front2d,matrix,convergence}", parser_class=Parser)
    sub.required = True

    f = sub.add_parser("front2d", help="2-D fronts, optionally over the true front",
                       description="Scatter of one or more fronts in two objective columns, "
                       "with the true front (CSV of objective columns from 'gaitlab truefront')"
                       " drawn beneath. Only rows with feasible=1 are drawn when the column "
                       "exists. Default axes: the first two '# objectives:' columns of the "
                       "first front, else its first two columns.")
    f.add_argument("--front", action="append", required=True, metavar="F.csv",
                   help="front CSV; repeat for several fronts")
    f.add_argument("--label", action="append", metavar="TEXT",
                   help="legend label for the matching --front, in order (default: file stem)")
    f.add_argument("--true-front", metavar="T.csv", help="true front CSV (objective columns)")
    f.add_argument("--x", metavar="COL", help="column on the horizontal axis")
    f.add_argument("--y", metavar="COL", help="column on the vertical axis")
    f.add_argument("--out", required=True, metavar="P.png|P.svg", help="output image")
    f.set_defaults(func=cmd_front2d)

    m = sub.add_parser("matrix", help="scatter matrix + parallel coordinates of objectives",
                       description="Writes TWO files: for --out DIR/base.png, "
                       "DIR/base_matrix.png (scatter matrix of every objective pair, histograms "
                       "on the diagonal) and DIR/base_parallel.png (parallel coordinates, each "
                       "axis scaled to the drawn range with better at the top). Points of --mark"
                       " are marked and labelled on both. Only feasible rows are drawn.")
    m.add_argument("--front", action="append", required=True, metavar="F.csv",
                   help="front CSV; repeat for several fronts")
    m.add_argument("--label", action="append", metavar="TEXT",
                   help="legend label for the matching --front, in order (default: file stem)")
    m.add_argument("--objectives", metavar="A,B,...",
                   help="objective columns to show (default: the first front's '# objectives:'"
                   " columns, e.g. speed,lateral,rotation,gyro)")
    m.add_argument("--mark", metavar="NAMED.csv",
                   help="CSV with a 'name' column plus the objective columns (e.g. basic, "
                   "trained_basic, tripod, trained_tripod)")
    m.add_argument("--out", required=True, metavar="BASE.png|BASE.svg",
                   help="output base name: writes BASE_matrix.EXT and BASE_parallel.EXT")
    m.set_defaults(func=cmd_matrix)

    c = sub.add_parser("convergence", help="indicator against evaluations per optimiser",
                       description="Per optimiser: median over seeds (line) and interquartile "
                       "range (band) of an indicator column against 'evaluations'. Each run "
                       "(optimiser, seed) is linearly interpolated onto a common grid spanning "
                       "only the evaluations every run of that optimiser reached. Columns used: "
                       "evaluations, the indicator, and optimiser/seed/problem when present.")
    c.add_argument("--history", required=True, metavar="H.csv", help="history CSV")
    c.add_argument("--indicator", default="hypervolume", metavar="COL",
                   help="indicator column (default: hypervolume)")
    c.add_argument("--problem", metavar="NAME",
                   help="rows of this problem only (required when the file holds several)")
    c.add_argument("--table", metavar="S.csv",
                   help="also write the plotted grid: optimiser,runs,evaluations,q25,median,q75")
    c.add_argument("--out", required=True, metavar="P.png|P.svg", help="output image")
    c.set_defaults(func=cmd_convergence)
    return p


def _ensure_libraries():
    """Re-run under Debian's python3 when this interpreter (e.g. a pyenv one) lacks matplotlib."""
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
        return
    except ImportError as e:
        missing = e
    if (os.environ.get("GAITLAB_PLOT_REEXEC") != "1" and os.path.exists(DEBIAN_PYTHON) and
            os.path.realpath(sys.executable) != os.path.realpath(DEBIAN_PYTHON)):
        os.environ["GAITLAB_PLOT_REEXEC"] = "1"
        sys.stdout.flush()
        os.execv(DEBIAN_PYTHON, [DEBIAN_PYTHON, os.path.abspath(__file__)] + sys.argv[1:])
    sys.stderr.write("%s: error: %s (install python3-matplotlib python3-numpy)\n" %
                     (PROG, missing))
    sys.exit(1)


def main(argv=None):
    args = build_parser().parse_args(argv)  # --help works without matplotlib
    _ensure_libraries()
    try:
        args.func(args)
    except InputError as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
