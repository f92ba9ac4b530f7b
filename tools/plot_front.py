#!/usr/bin/env python3
"""Figures from gaitlab CSV files: 2-D fronts, gait-objective scatter matrix and parallel
coordinates, indicator convergence over evaluations, and from walk traces (gaitlab walk --trace)
the gait diagram, joint angles and torques against their limits, body height and attitude, and
foot slip per stance phase.

Reads the gaitlab CSV layout (core/csv.hpp): '#' comment lines, one header row naming each
column once, data rows. A header that names a column twice, or a first row of numbers, is refused
(a reader would otherwise pick one of two same-named columns, or lose a row). Front files name
their objective columns in "# objectives: name:min,name:max,..."; gaitlab's front and population
files prefix genes with "x." and metrics with "m.", so an objective's plain name is the objective
(a gait's gene x.speed is the commanded speed, objective speed the achieved one). Units come
from "# units: col:unit,col:unit" lines, a third field in the objectives line
("speed:max:m/s"), or a unit suffix on the column name (forward_m, time_s, yaw_rad, ..._ratio).

The output format follows the --out extension (.png, or vector .svg or .pdf). Input errors print
one line "plot_front: error: ..." and exit 2; a missing matplotlib/numpy exits 1 saying how to
get them (tools/setup.sh installs them for Debian's /usr/bin/python3).
Standard library + numpy + matplotlib (Agg) only.
"""
import argparse
import fnmatch
import math
import os
import re
import sys

PROG = "plot_front"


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
        """{column or glob pattern: unit} from the file's comments. Three spellings are read:
        '# units: col:unit,col:unit', '# units: col unit; pattern_* unit (note); a/b/c unit'
        (gaitlab's table and trace files), and '# objective NAME: minimise, unit U' (run files),
        plus a third field in the objectives line ('speed:max:m/s')."""
        u = {}
        for c in self.comments:
            if c.startswith("units:"):
                body = c[6:]
                items = body.split(";") if ";" in body else body.split(",")
                for item in filter(None, (s.strip() for s in items)):
                    head = item.split(None, 1)[0]
                    if ":" in head:  # col:unit
                        k, v = item.split(":", 1)
                        u[k.strip()] = v.strip()
                    elif " " in item:  # col unit (note)
                        k, v = item.split(None, 1)
                        v = re.sub(r"\s*\(.*\)\s*$", "", v).strip()
                        for name in k.split("/"):
                            u[name] = v
            m = re.match(r"objective (\S+): (?:minimise|maximise), unit (.+)$", c)
            if m and m.group(2).strip() not in ("", "1"):
                u.setdefault(m.group(1), m.group(2).strip())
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


_SUFFIX_UNITS = [("_radps", "rad/s"), ("_rad_s", "rad/s"), ("_m_s", "m/s"), ("_mps", "m/s"),
                 ("_nm", "N m"), ("_rad", "rad"), ("_deg", "deg"), ("_m", "m"), ("_s", "s"),
                 ("_j", "J"), ("_w", "W"), ("_n", "N"), ("_kg", "kg"), ("_ratio", "-")]


def unit_of(name, units):
    if name in units:
        return units[name]
    for pattern, unit in units.items():
        if "*" in pattern and fnmatch.fnmatchcase(name, pattern):
            return unit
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


def split_list(text, flag):
    items = [s.strip() for s in text.split(",")]
    if not all(items):
        raise InputError("%s '%s': empty name in the list" % (flag, text))
    return items


# ---------------------------------------------------------------------------------------------
# matplotlib set-up and output

FIGURES = []  # every figure saved in this process, for tests that inspect the drawn artists


def _plt():
    import matplotlib
    matplotlib.use("Agg")
    matplotlib.rcParams.update({
        "svg.fonttype": "none",  # keep text as <text>: smaller files, searchable labels
        "svg.hashsalt": "gaitlab",  # deterministic ids: same inputs -> same bytes
        "pdf.fonttype": 42,  # TrueType in PDFs: editable text, accepted by paper templates
        "font.size": 9,
    })
    import matplotlib.pyplot as plt
    return plt


OUT_EXTS = (".png", ".svg", ".pdf")


FORCE = False  # --force: an existing output file may be replaced (set by main)


def check_out(path):
    ext = os.path.splitext(path)[1].lower()
    if ext not in OUT_EXTS:
        raise InputError("--out '%s': extension must be .png, .svg or .pdf" % path)
    d = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(d):
        raise InputError("--out '%s': directory '%s' does not exist" % (path, d))
    if os.path.lexists(path) and not FORCE:
        raise InputError("--out '%s' exists; give --force to replace it" % path)
    return ext


def parse_size(text, default):
    """--size W,H (or WxH) in inches; None keeps the kind's default."""
    if text is None:
        return default
    parts = re.split(r"[,x]", text)
    try:
        w, h = (float(p) for p in parts)
    except ValueError:
        raise InputError("--size '%s': want W,H in inches, e.g. 6.4,4.8" % text)
    if not (1 <= w <= 50 and 1 <= h <= 50):
        raise InputError("--size '%s': width and height must be 1..50 inches" % text)
    return (w, h)


def save(fig, path):
    ext = check_out(path)
    # No date/version metadata so identical inputs give identical files.
    meta = {".svg": {"Date": None}, ".png": {"Software": None},
            ".pdf": {"CreationDate": None, "Producer": None, "Creator": None}}[ext]
    fig.savefig(path, dpi=150, metadata=meta)
    FIGURES.append(fig)
    print(path)


# Colours differ in lightness as well as hue, and every series also has its own marker shape
# (fronts: small plain shapes; named points: large outlined ones; no shape in both sets) or line
# style, so a greyscale print still tells them apart.
COLOURS = ["#0072b2", "#d55e00", "#009e73", "#cc79a7", "#e69f00", "#56b4e9", "#000000",
           "#999933", "#7f7f7f", "#8c564b"]
FRONT_MARKS = ["o", "s", "^", "v", "<", ">"]
MARKS = ["*", "D", "P", "X", "p", "h", "8", "d", "H"]
LINESTYLES = ["-", "--", "-.", ":", (0, (5, 1, 1, 1, 1, 1)), (0, (1, 3))]


def run_name(path, table):
    """A front's legend name: its '# run:' or '# optimiser:' comment, else the run folder's name
    when the file is a run folder's front.csv, else the file stem."""
    for key in ("run", "optimiser"):
        v = table.comment_value(key)
        if v:
            return v
    stem = os.path.splitext(os.path.basename(path))[0]
    if stem == "front":
        parent = os.path.basename(os.path.dirname(os.path.abspath(path)))
        if parent:
            return parent
    return stem


def labels_for(fronts, labels, tables):
    if labels and len(labels) > len(fronts):
        raise InputError("%d --label values for %d --front files" % (len(labels), len(fronts)))
    out = list(labels or [])
    for f, t in zip(fronts[len(out):], tables[len(out):]):
        out.append(run_name(f, t))
    return out


def read_marks(path, objs):
    mt = read_csv(path, "named points")
    names = mt.strings("name")
    cols = [mt.numbers(o) for o in objs]
    return [(n, [c[i] for c in cols]) for i, n in enumerate(names)]


def _overlap(a, b):
    """Overlap area of two (x0, y0, x1, y1) boxes in pixels."""
    w = min(a[2], b[2]) - max(a[0], b[0])
    h = min(a[3], b[3]) - max(a[1], b[1])
    return w * h if w > 0 and h > 0 else 0.0


def place_labels(ax, items, fontsize, marker_pt=6.0):
    """Names the points items = [(x, y, text, colour)] without overlaps: each label goes to the
    first offset, on rings of growing radius around its point, whose box overlaps no label
    placed before it, no named point's marker and stays inside the axes; a label moved past the
    nearest ring gets a leader line to its point. Call after the layout is final (the boxes are
    measured in pixels). Returns the annotations."""
    fig = ax.figure
    renderer = fig.canvas.get_renderer()
    px_per_pt = fig.dpi / 72.0
    frame = ax.get_window_extent(renderer)
    frame = (frame.x0, frame.y0, frame.x1, frame.y1)
    pts = [tuple(ax.transData.transform((x, y))) for x, y, _, _ in items]
    r = marker_pt * px_per_pt
    blocked = [(px - r, py - r, px + r, py + r) for px, py in pts]
    directions = [(1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (-1, 0), (0, 1), (0, -1)]
    placed, out = [], []
    for (x, y, text, colour), (px, py) in zip(items, pts):
        probe = ax.text(0, 0, text, fontsize=fontsize)
        box = probe.get_window_extent(renderer)
        probe.remove()
        w, h = box.width + 2, box.height + 2
        best = None
        for ring, radius in enumerate((6, 12, 20, 30, 42, 56, 72)):
            for dx, dy in directions:
                norm = math.hypot(dx, dy)
                ox, oy = dx / norm * radius, dy / norm * radius
                ax_, ay_ = px + ox * px_per_pt, py + oy * px_per_pt
                x0 = ax_ if dx > 0 else ax_ - w if dx < 0 else ax_ - w / 2
                y0 = ay_ if dy > 0 else ay_ - h if dy < 0 else ay_ - h / 2
                cand = (x0, y0, x0 + w, y0 + h)
                cost = sum(_overlap(cand, b) for b in blocked + placed)
                inside = _overlap(cand, frame)
                cost += (w * h - inside) * 4  # leaving the axes is worse than a small overlap
                key = (cost, ring)
                if best is None or key < best[0]:
                    best = (key, ring, ox, oy, dx, dy, cand)
            if best[0][0] == 0:
                break
        _, ring, ox, oy, dx, dy, cand = best
        placed.append(cand)
        arrow = dict(arrowstyle="-", color="0.35", lw=0.5, shrinkA=0,
                     shrinkB=marker_pt * 0.8) if ring > 0 else None
        ann = ax.annotate(text, (x, y), xytext=(ox, oy), textcoords="offset points",
                          fontsize=fontsize, color="k",
                          ha="left" if dx > 0 else "right" if dx < 0 else "center",
                          va="bottom" if dy > 0 else "top" if dy < 0 else "center",
                          arrowprops=arrow, zorder=6)
        ann.set_in_layout(False)  # placed after the layout; keep panel spacing
        out.append(ann)
    return out


# ---------------------------------------------------------------------------------------------
# front2d


def front2d_axes(a, first):
    """The two columns to draw: --objectives a,b, else --x/--y, else the front's two objectives.
    A front of three or more objectives has no single 2-D picture: its projection is asked for,
    never chosen silently (a projected front is not a front: points of it look dominated)."""
    names = default_objectives(first)
    if a.objectives:
        if a.x or a.y:
            raise InputError("give --objectives or --x/--y, not both")
        objs = split_list(a.objectives, "--objectives")
        if len(objs) != 2:
            raise InputError("--objectives '%s': front2d draws two objectives, got %d" %
                             (a.objectives, len(objs)))
        x, y = objs
    elif a.x or a.y:
        if not (a.x and a.y) and len(first.objectives()) > 2:
            raise InputError("'%s' has %d objectives (%s): give both --x and --y" %
                             (first.path, len(names), ",".join(names)))
        if len(names) < 2 and not (a.x and a.y):
            raise InputError("'%s': need two columns to plot, found %s" % (first.path, names))
        x = a.x or names[0]
        y = a.y or (names[1] if names[1] != x else names[0])
    else:
        if len(first.objectives()) > 2:
            raise InputError("'%s' has %d objectives (%s): front2d draws two; choose the "
                             "projection with --objectives A,B (or use 'matrix' for all pairs)"
                             % (first.path, len(names), ",".join(names)))
        if len(names) < 2:
            raise InputError("'%s': need two columns to plot, found %s" % (first.path, names))
        x, y = names[0], names[1]
    if x == y:
        raise InputError("both axes are '%s'" % x)
    return x, y


def cmd_front2d(a):
    check_out(a.out)
    size = parse_size(a.size, (6.4, 4.8))
    tables = [read_csv(f, "front") for f in a.front]
    labels = labels_for(a.front, a.label, tables)
    first = tables[0]
    x, y = front2d_axes(a, first)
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
    marks = read_marks(a.mark, [x, y]) if a.mark else []

    plt = _plt()
    fig, ax = plt.subplots(figsize=size)
    if truth:
        order = sorted(range(len(truth[0])), key=lambda i: truth[0][i])
        ax.plot([truth[0][i] for i in order], [truth[1][i] for i in order], "-", lw=1.0,
                color="0.55", label="true front (%d pts)" % len(order), zorder=1)
    for k, ((xs, ys), lab) in enumerate(zip(data, labels)):
        ax.scatter(xs, ys, s=18, color=COLOURS[k % len(COLOURS)],
                   marker=FRONT_MARKS[k % len(FRONT_MARKS)], alpha=0.85, edgecolors="none",
                   label="%s (%d pts)" % (lab, len(xs)), zorder=2 + k)
    for m, (name, v) in enumerate(marks):
        ax.scatter([v[0]], [v[1]], s=80, marker=MARKS[m % len(MARKS)],
                   color=COLOURS[(m + 2) % len(COLOURS)], edgecolors="k", linewidths=0.6,
                   label=name, zorder=10)
    ax.set_xlabel(axis_label(x, units, senses.get(x)))
    ax.set_ylabel(axis_label(y, units, senses.get(y)))
    problem = first.comment_value("problem")
    k_obj = len(first.objectives())
    title = "Front: %s vs %s%s" % (y, x, " on " + problem if problem else "")
    if k_obj > 2:
        title += " (projection of %d objectives)" % k_obj
    ax.set_title(a.title if a.title is not None else title)
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    if marks:
        place_labels(ax, [(v[0], v[1], n, None) for n, v in marks], 7.5, marker_pt=7)
    save(fig, a.out)


# ---------------------------------------------------------------------------------------------
# matrix (scatter matrix + parallel coordinates)


def matrix_paths(out):
    """The scatter matrix is --out itself; the parallel coordinates go beside it."""
    base, ext = os.path.splitext(out)
    return out, base + "_parallel" + ext


def cmd_matrix(a):
    for path in matrix_paths(a.out):  # both refused before either is drawn
        check_out(path)
    tables = [read_csv(f, "front") for f in a.front]
    labels = labels_for(a.front, a.label, tables)
    first = tables[0]
    objs = split_list(a.objectives, "--objectives") if a.objectives else \
        default_objectives(first)
    if len(objs) < 2:
        raise InputError("need at least two objectives for a matrix, got %s" % objs)
    units = first.units()
    senses = senses_of(first)
    fronts = []
    for t in tables:
        rows = feasible_rows(t)
        fronts.append([t.numbers(o, rows) for o in objs])
    marks = read_marks(a.mark, objs) if a.mark else []

    plt = _plt()
    from matplotlib.ticker import MaxNLocator
    import numpy as np
    k = len(objs)
    mpath, ppath = matrix_paths(a.out)
    problem = first.comment_value("problem")
    suffix = " on " + problem if problem else ""

    # Scatter matrix: off-diagonal pairs, diagonal histograms (count axis on the right); named
    # points on every pair, labelled in the lower triangle.
    def padded(i):
        v = [x for f in fronts for x in f[i]] + [m[1][i] for m in marks]
        lo_, hi_ = min(v), max(v)
        pad = 0.05 * (hi_ - lo_) if hi_ > lo_ else max(abs(lo_) * 0.05, 1e-9)
        return lo_ - pad, hi_ + pad

    ranges = [padded(i) for i in range(k)]
    side = max(1.9 * k, 5.0)
    size = parse_size(a.size, (side / 0.82, side))
    fig, axes = plt.subplots(k, k, figsize=size, squeeze=False)
    for i in range(k):
        for j in range(k):
            ax = axes[i][j]
            if i == j:
                # Counts on a twin axis at the right; the left axis keeps the row's objective,
                # so the first row's values are read off the first panel as in the others.
                counts = ax.twinx()
                for f, vals in enumerate(fronts):
                    counts.hist(vals[i], bins=15, range=ranges[i], histtype="step",
                                color=COLOURS[f % len(COLOURS)], ls=LINESTYLES[f % 6])
                counts.yaxis.set_major_locator(MaxNLocator(nbins=3, integer=True))
                counts.tick_params(labelsize=6)
                counts.set_ylabel("count", fontsize=6.5, labelpad=1)
            else:
                for f, vals in enumerate(fronts):
                    ax.scatter(vals[j], vals[i], s=7, color=COLOURS[f % len(COLOURS)],
                               marker=FRONT_MARKS[f % len(FRONT_MARKS)], alpha=0.6,
                               edgecolors="none")
                for m, (name, v) in enumerate(marks):
                    ax.scatter([v[j]], [v[i]], s=70, marker=MARKS[m % len(MARKS)],
                               color=COLOURS[(m + 2) % len(COLOURS)], edgecolors="k",
                               linewidths=0.5, zorder=5)
            ax.set_xlim(ranges[j])  # same range down a column, diagonal included
            ax.set_ylim(ranges[i])  # same range along a row
            ax.tick_params(labelsize=6.5)
            if i == k - 1:
                ax.set_xlabel(axis_label(objs[j], units, senses.get(objs[j])), fontsize=7.5)
            else:
                ax.set_xticklabels([])
            if j == 0:
                ax.set_ylabel(axis_label(objs[i], units, senses.get(objs[i])), fontsize=7.5)
            else:
                ax.set_yticklabels([])
    handles = [plt.Line2D([], [], ls="", marker=FRONT_MARKS[f % len(FRONT_MARKS)],
                          color=COLOURS[f % len(COLOURS)],
                          label="%s (%d pts)" % (lab, len(fronts[f][0])))
               for f, lab in enumerate(labels)]
    handles += [plt.Line2D([], [], ls="", marker=MARKS[m % len(MARKS)], ms=9,
                           color=COLOURS[(m + 2) % len(COLOURS)], markeredgecolor="k",
                           label=name) for m, (name, _) in enumerate(marks)]
    fig.legend(handles=handles, loc="center right", fontsize=7.5, frameon=True)
    fig.suptitle(a.title if a.title is not None else
                 "Objective scatter matrix%s (diagonal: histograms)" % suffix)
    fig.tight_layout(rect=(0, 0, 0.82, 0.96))
    if marks:
        for i in range(k):
            for j in range(i):
                place_labels(axes[i][j], [(v[j], v[i], n, None) for n, v in marks], 6.5)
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

    fig, ax = plt.subplots(figsize=parse_size(a.size, (max(6.4, 1.6 * k + 2.5), 4.8)))
    xs = np.arange(k)
    for f, vals in enumerate(fronts):
        ys = np.vstack([scale(i, vals[i]) for i in range(k)])
        ls = LINESTYLES[f % len(LINESTYLES)]
        ax.plot(xs, ys, color=COLOURS[f % len(COLOURS)], lw=0.6, alpha=0.35, ls=ls)
        ax.plot([], [], color=COLOURS[f % len(COLOURS)], ls=ls,
                label="%s (%d pts)" % (labels[f], ys.shape[1]))
    ends = []
    for m, (name, v) in enumerate(marks):
        ys = [float(scale(i, v[i])[0]) for i in range(k)]
        c = COLOURS[(m + 2) % len(COLOURS)]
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
        # The axis line spans the scaled range only, so the range's end values written past
        # its ends are never crossed by it.
        ax.plot([i, i], [0.0, 1.0], color="k", lw=0.8, zorder=4)
        top, bottom = (hi[i], lo[i]) if senses.get(objs[i]) == "max" else (lo[i], hi[i])
        ax.text(i, 1.04, "%.4g" % top, ha="center", va="bottom", fontsize=7)
        ax.text(i, -0.04, "%.4g" % bottom, ha="center", va="top", fontsize=7)
    ax.set_xticks(xs)
    ax.set_xticklabels([axis_label(o, units) + "\n" + ("max" if senses.get(o) == "max" else
                                                      "min") for o in objs], fontsize=8)
    ax.tick_params(axis="x", length=0)
    ax.set_yticks([])
    ax.set_ylim(-0.16, 1.16)
    ax.set_xlim(-0.3, k - 1 + 0.8)
    for side_ in ("top", "bottom", "left", "right"):
        ax.spines[side_].set_visible(False)
    ax.set_ylabel("scaled objective (top = better)")
    ax.set_title(a.title if a.title is not None else "Parallel coordinates%s" % suffix)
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


def parse_renames(labels):
    """--label OPT=TEXT (repeatable) -> {OPT: TEXT}."""
    out = {}
    for item in labels or []:
        if "=" not in item or not item.split("=", 1)[0]:
            raise InputError("--label '%s': want OPTIMISER=TEXT" % item)
        k, v = item.split("=", 1)
        out[k] = v
    return out


def cmd_convergence(a):
    check_out(a.out)
    size = parse_size(a.size, (6.4, 4.8))
    renames = parse_renames(a.label)
    t = read_csv(a.history, "history")
    groups = runs_by_optimiser(t, a.indicator, a.problem)
    unknown = sorted(set(renames) - set(groups))
    if unknown:
        raise InputError("--label names optimiser '%s', not in '%s' (optimisers: %s)" %
                         (unknown[0], t.path, ",".join(groups)))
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
    fig, ax = plt.subplots(figsize=size)
    banded = False
    for k, (o, (g, q25, med, q75)) in enumerate(summaries.items()):
        c = COLOURS[k % len(COLOURS)]
        n = len(groups[o])
        name = renames.get(o, o)
        style = dict(color=c, ls=LINESTYLES[k % len(LINESTYLES)],
                     marker=FRONT_MARKS[k % len(FRONT_MARKS)], ms=4)
        if n == 1:  # one run: its own curve, no quartiles to show
            ax.plot(g, med, lw=1.6, markevery=max(1, len(g) // 8), label="%s (1 seed)" % name,
                    **style)
            continue
        if len(g) == 1:
            ax.errorbar(g, med, yerr=[med - q25, q75 - med], capsize=3,
                        label="%s (median of %d seeds)" % (name, n), **style)
            banded = True
            continue
        ax.fill_between(g, q25, q75, color=c, alpha=0.2, lw=0)
        banded = True
        ax.plot(g, med, lw=1.6, markevery=max(1, len(g) // 8),
                label="%s (median of %d seeds)" % (name, n), **style)
    if banded:  # the legend explains the bands only when some are drawn
        ax.fill_between([], [], [], color="0.6", alpha=0.4, lw=0,
                        label="interquartile range over seeds")
    ax.set_xlabel("evaluations [count]")
    ax.set_ylabel(axis_label(a.indicator, units))
    problem = a.problem or (t.strings("problem")[0] if "problem" in t.columns else "")
    ax.set_title(a.title if a.title is not None else
                 "%s against evaluations%s" % (a.indicator, " on " + problem if problem else ""))
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="best", fontsize=8)
    fig.tight_layout()
    save(fig, a.out)


# ---------------------------------------------------------------------------------------------
# walk traces (gaitlab walk --trace FILE): gait diagram, joints, body, foot slip

DEFAULT_URDF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "robots", "steve",
                            "steve.urdf")
JOINTS = ("hip_yaw", "hip_pitch", "knee")


class Trace:
    def __init__(self, path):
        self.table = t = read_csv(path, "trace")
        self.path = path
        self.t = t.numbers("t_s")
        if any(b <= a for a, b in zip(self.t, self.t[1:])):
            raise InputError("'%s': column 't_s' is not increasing" % path)
        self.legs = [c[len("contact_"):] for c in t.columns if c.startswith("contact_")]
        if not self.legs:
            raise InputError("'%s' has no contact_<leg> columns: not a gaitlab walk trace" % path)
        # Each row is the state at the end of one control step: it stands for (t - dt, t].
        self.dt = (self.t[-1] - self.t[0]) / (len(self.t) - 1) if len(self.t) > 1 else self.t[0]
        if not self.dt > 0:
            raise InputError("'%s': cannot tell the control step from column 't_s'" % path)

    def _flags(self, column):
        vals = self.table.strings(column)
        bad = [v for v in vals if v not in ("0", "1")]
        if bad:
            raise InputError("'%s', column '%s': '%s' is not 0 or 1" % (self.path, column, bad[0]))
        return [v == "1" for v in vals]

    def contact(self, leg):
        return self._flags("contact_" + leg)

    def controller_stance(self, leg):
        """The controller's phase per row (True: stance) from column stance_<leg>, or None for a
        trace written before gaitlab recorded it."""
        if "stance_" + leg not in self.table.columns:
            return None
        return self._flags("stance_" + leg)

    def stance_phases(self, leg):
        """[(first row, last row)] of each run of rows in contact (the gait diagram's stance:
        the foot's button pressed)."""
        return self._runs(self.contact(leg))

    def slip_phases(self, leg):
        """[(first row, last row)] of each run of rows with the foot in contact while the
        controller has the leg in stance, as slip_ratio counts them (a foot dragged along the
        ground in swing is not standing); contact alone for a trace without stance_ columns."""
        c = self.contact(leg)
        phase = self.controller_stance(leg)
        if phase is not None:
            c = [a and b for a, b in zip(c, phase)]
        return self._runs(c)

    @staticmethod
    def _runs(c):
        out, start = [], None
        for i, on in enumerate(c + [False]):
            if on and start is None:
                start = i
            elif not on and start is not None:
                out.append((start, i - 1))
                start = None
        return out

    def span(self, first, last):
        return self.t[first] - self.dt, self.t[last]


def trace_labels(paths, labels, what="--trace"):
    if labels and len(labels) > len(paths):
        raise InputError("%d --label values for %d %s files" % (len(labels), len(paths), what))
    out = list(labels or [])
    out += [os.path.splitext(os.path.basename(p))[0] for p in paths[len(out):]]
    return out


def check_legs(trace, legs_arg):
    if not legs_arg:
        return trace.legs
    legs = split_list(legs_arg, "--legs")
    for leg in legs:
        if leg not in trace.legs:
            raise InputError("--legs: '%s' has no leg '%s' (legs: %s)" %
                             (trace.path, leg, ",".join(trace.legs)))
    return legs


def cmd_gait(a):
    """Gait diagram: one row per leg, a bar over each stance phase (foot in contact), the gaps
    between them the swing phases; one panel per trace."""
    check_out(a.out)
    traces = [Trace(p) for p in a.trace]
    labels = trace_labels(a.trace, a.label)
    n = len(traces)
    plt = _plt()
    fig, axes = plt.subplots(n, 1, figsize=parse_size(a.size, (7.0, 0.6 + 2.2 * n)),
                             squeeze=False, sharex=True)
    for ax, tr, lab in zip(axes[:, 0], traces, labels):
        legs = check_legs(tr, a.legs)
        ticks = []
        for row, leg in enumerate(legs):
            y = len(legs) - 1 - row  # first leg on top, as in the thesis's gait figures
            phases = [tr.span(f, l) for f, l in tr.stance_phases(leg)]
            bars = ax.broken_barh([(s, e - s) for s, e in phases], (y - 0.35, 0.7),
                                  facecolors="0.2", edgecolors="none", label="stance " + leg)
            bars.set_gid("stance " + leg)
            duty = sum(e - s for s, e in phases) / (tr.t[-1] - tr.t[0] + tr.dt)
            ticks.append((y, "%s  %.0f%%" % (leg, 100 * duty)))
        ax.set_yticks([y for y, _ in ticks])
        ax.set_yticklabels([s for _, s in ticks], fontsize=7.5)
        ax.set_ylim(-0.6, len(legs) - 0.4)
        ax.set_xlim(tr.t[0] - tr.dt, tr.t[-1])
        ax.set_ylabel("leg, duty factor")
        ax.set_title(lab, fontsize=9)
        ax.grid(True, axis="x", lw=0.4, alpha=0.5)
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(a.title if a.title is not None else
                 "Gait diagram: bars = stance (foot contact), gaps = swing", fontsize=10)
    fig.tight_layout()
    save(fig, a.out)


def urdf_joints(path):
    """{joint name: element} of a URDF, refusing a file that does not parse."""
    import xml.etree.ElementTree as ET
    if not os.path.isfile(path):
        raise InputError("--urdf file not found: '%s'" % path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise InputError("--urdf '%s' does not parse: %s" % (path, e))
    return root, {j.get("name"): j for j in root.iter("joint")}


def joint_limits(path, legs):
    """{(leg, joint): (lower rad, upper rad, effort N m)} from the URDF's <limit> elements."""
    _, joints = urdf_joints(path)
    out = {}
    for leg in legs:
        for j in JOINTS:
            el = joints.get("%s_%s" % (leg, j))
            lim = el.find("limit") if el is not None else None
            if lim is None:
                raise InputError("--urdf '%s' has no <limit> for joint '%s_%s'" % (path, leg, j))
            try:
                out[(leg, j)] = tuple(float(lim.get(k)) for k in ("lower", "upper", "effort"))
            except (TypeError, ValueError):
                raise InputError("--urdf '%s', joint '%s_%s': <limit> needs numeric lower, "
                                 "upper and effort" % (path, leg, j))
    return out


def cmd_joints(a):
    """Joint angles (top row) and torques (bottom row) per joint type, each leg a line, against
    the URDF's position limits and torque limit (dashed)."""
    check_out(a.out)
    tr = Trace(a.trace)
    legs = check_legs(tr, a.legs)
    limits = joint_limits(a.urdf, legs)
    units = tr.table.units()
    plt = _plt()
    fig, axes = plt.subplots(2, 3, figsize=parse_size(a.size, (10.0, 5.6)), sharex=True,
                             squeeze=False)
    for col, j in enumerate(JOINTS):
        for row, kind in enumerate(("q", "tau")):
            ax = axes[row][col]
            at_limit = 0
            for k, leg in enumerate(legs):
                name = "%s_%s_%s_%s" % (kind, leg, j, "rad" if kind == "q" else "Nm")
                vals = tr.table.numbers(name)
                lo, hi, effort = limits[(leg, j)]
                if kind == "tau":
                    lo, hi = -effort, effort
                at_limit += sum(1 for v in vals if v <= lo + 1e-3 * (hi - lo) or
                                v >= hi - 1e-3 * (hi - lo))
                ax.plot(tr.t, vals, lw=0.8, color=COLOURS[k % len(COLOURS)],
                        ls=LINESTYLES[k % 4], label=leg)
            bounds = sorted({limits[(leg, j)][:2] if kind == "q" else
                             (-limits[(leg, j)][2], limits[(leg, j)][2]) for leg in legs})
            for lo, hi in bounds:
                for v in (lo, hi):
                    ax.axhline(v, color="k", ls="--", lw=0.9, gid="limit")
            share = at_limit / float(len(tr.t) * len(legs))
            what = "angle" if kind == "q" else "torque"
            ax.set_title("%s %s (at limit %.1f%% of steps)" % (j, what, 100 * share), fontsize=8.5)
            unit = unit_of(name, units) or ("rad" if kind == "q" else "N m")
            ax.set_ylabel("%s [%s]" % (what, unit), fontsize=8)
            ax.grid(True, lw=0.4, alpha=0.5)
            ax.tick_params(labelsize=7)
            if row == 1:
                ax.set_xlabel("time [s]")
    handles, names = axes[0][0].get_legend_handles_labels()
    handles.append(plt.Line2D([], [], color="k", ls="--", lw=0.9))
    names.append("limit (URDF)")
    fig.legend(handles, names, loc="center right", fontsize=7.5)
    fig.suptitle(a.title if a.title is not None else
                 "Joint angles and torques against their limits: %s" %
                 os.path.basename(tr.path), fontsize=10)
    fig.tight_layout(rect=(0, 0, 0.9, 0.95))
    save(fig, a.out)


def cmd_body(a):
    """Body height and roll, pitch, yaw over time, one panel each; several traces overlaid."""
    check_out(a.out)
    traces = [Trace(p) for p in a.trace]
    labels = trace_labels(a.trace, a.label)
    cols = ["base_z_m", "roll_rad", "pitch_rad", "yaw_rad"]
    names = ["body height", "roll", "pitch", "yaw (unwrapped)"]
    plt = _plt()
    fig, axes = plt.subplots(4, 1, figsize=parse_size(a.size, (7.0, 7.0)), sharex=True,
                             squeeze=False)
    for k, (tr, lab) in enumerate(zip(traces, labels)):
        units = tr.table.units()
        for ax, c, nm in zip(axes[:, 0], cols, names):
            ax.plot(tr.t, tr.table.numbers(c), lw=1.0, color=COLOURS[k % len(COLOURS)],
                    ls=LINESTYLES[k % len(LINESTYLES)], label=lab)
            ax.set_ylabel("%s [%s]" % (nm, unit_of(c, units)), fontsize=8)
    for ax in axes[:, 0]:
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.tick_params(labelsize=7)
    axes[0, 0].legend(fontsize=7.5, loc="best")
    axes[-1, 0].set_xlabel("time [s]")
    fig.suptitle(a.title if a.title is not None else "Body height and attitude", fontsize=10)
    fig.tight_layout()
    save(fig, a.out)


def _rpy(r, p, y):
    import numpy as np
    cr, sr, cp, sp, cy, sy = (math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y),
                              math.sin(y))
    # URDF / ROS convention: R = Rz(yaw) Ry(pitch) Rx(roll).
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _axis_angle(axis, angle):
    import numpy as np
    x, y, z = axis
    c, s = math.cos(angle), math.sin(angle)
    C = 1 - c
    return np.array([[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
                     [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
                     [z * x * C - y * s, z * y * C + x * s, c + z * z * C]])


def foot_chains(urdf, legs):
    """Per leg: the joints from the base link to link '<leg>_foot', each as (name, type, origin
    rotation, origin translation, unit axis), and the foot sphere's radius."""
    import numpy as np
    root, joints = urdf_joints(urdf)
    by_child = {j.find("child").get("link"): j for j in joints.values()
                if j.find("child") is not None}
    out = {}
    for leg in legs:
        link, chain = leg + "_foot", []
        if link not in by_child:
            raise InputError("--urdf '%s' has no link '%s' (a joint whose child it is)" %
                             (urdf, link))
        while link in by_child:
            j = by_child[link]
            o = j.find("origin")
            xyz = [float(v) for v in (o.get("xyz", "0 0 0") if o is not None else "0 0 0").split()]
            rpy = [float(v) for v in (o.get("rpy", "0 0 0") if o is not None else "0 0 0").split()]
            ax_el = j.find("axis")
            axis = np.array([float(v) for v in (ax_el.get("xyz") if ax_el is not None
                                                else "1 0 0").split()])
            axis = axis / np.linalg.norm(axis)
            chain.append((j.get("name"), j.get("type"), _rpy(*rpy), np.array(xyz), axis))
            link = j.find("parent").get("link")
        radius = 0.0
        for el in root.iter("link"):
            if el.get("name") == leg + "_foot":
                s = el.find("collision/geometry/sphere")
                radius = float(s.get("radius")) if s is not None else 0.0
        out[leg] = (list(reversed(chain)), radius)
    return out


def foot_positions(tr, urdf, legs):
    """{leg: [(x, y, z) world, m]} of each foot link's origin (the foot sphere's centre) per row,
    by forward kinematics of the URDF from the trace's base pose and joint angles."""
    import numpy as np
    chains = foot_chains(urdf, legs)
    base = np.column_stack([tr.table.numbers(c) for c in ("base_x_m", "base_y_m", "base_z_m")])
    att = np.column_stack([tr.table.numbers(c) for c in ("roll_rad", "pitch_rad", "yaw_rad")])
    out = {}
    for leg in legs:
        chain, _ = chains[leg]
        q = {}
        for name, kind, _, _, _ in chain:
            if kind in ("revolute", "continuous", "prismatic"):
                col = "q_%s_rad" % name
                q[name] = tr.table.numbers(col)
        pts = []
        for r in range(len(tr.t)):
            R, p = _rpy(*att[r]), base[r].copy()
            for name, kind, Ro, po, axis in chain:
                p = p + R @ po
                R = R @ Ro
                if kind in ("revolute", "continuous"):
                    R = R @ _axis_angle(axis, q[name][r])
                elif kind == "prismatic":
                    p = p + R @ (axis * q[name][r])
            pts.append(p)
        out[leg] = np.array(pts)
    return out, {leg: chains[leg][1] for leg in legs}


def stance_slip(tr, feet, legs):
    """[(leg, start s, end s, rows, slip m)]: per stance phase (Trace.slip_phases: in contact
    and in the controller's stance), the foot's horizontal travel summed over its consecutive
    rows (0 for a planted foot)."""
    import numpy as np
    out = []
    for leg in legs:
        f = feet[leg]
        for first, last in tr.slip_phases(leg):
            d = np.diff(f[first:last + 1, :2], axis=0)
            slip = float(np.sum(np.hypot(d[:, 0], d[:, 1]))) if len(d) else 0.0
            s, e = tr.span(first, last)
            out.append((leg, s, e, last - first + 1, slip))
    return out


def cmd_slip(a):
    """Foot slip per stance phase: one row per leg, a bar over each stance phase whose height is
    the foot's horizontal travel while in contact (feet by forward kinematics of the URDF)."""
    check_out(a.out)
    tr = Trace(a.trace)
    legs = check_legs(tr, a.legs)
    feet, _ = foot_positions(tr, a.urdf, legs)
    phases = stance_slip(tr, feet, legs)
    if a.table:
        lines = ["# gaitlab foot slip per stance phase of '%s': horizontal travel of the foot "
                 "sphere's centre (URDF forward kinematics) summed over rows in contact and in "
                 "the controller's stance (stance_<leg>; contact alone in an older trace)" %
                 os.path.basename(tr.path),
                 "# units: leg -; start_s s; end_s s; rows count; slip_m m",
                 "leg,start_s,end_s,rows,slip_m"]
        lines += ["%s,%r,%r,%d,%r" % p for p in phases]
        try:
            with open(a.table, "w", encoding="utf-8") as f:
                f.write("\n".join(lines) + "\n")
        except OSError as e:
            raise InputError("cannot write --table '%s': %s" % (a.table, e))
    plt = _plt()
    fig, axes = plt.subplots(len(legs), 1, figsize=parse_size(a.size, (7.0, 0.8 + 0.7 * len(legs))),
                             sharex=True, sharey=True, squeeze=False)
    top = max([p[4] for p in phases] + [1e-6])
    for ax, leg in zip(axes[:, 0], legs):
        mine = [p for p in phases if p[0] == leg]
        ax.bar([p[1] for p in mine], [p[4] for p in mine], width=[p[2] - p[1] for p in mine],
               align="edge", color="0.35", edgecolor="k", linewidth=0.4)
        ax.set_ylim(0, top * 1.15)
        ax.set_ylabel(leg, rotation=0, ha="right", va="center", fontsize=8)
        ax.tick_params(labelsize=6.5)
        ax.grid(True, axis="y", lw=0.4, alpha=0.5)
    axes[-1, 0].set_xlim(tr.t[0] - tr.dt, tr.t[-1])
    axes[-1, 0].set_xlabel("time [s]")
    fig.supylabel("slip per stance phase [m]", fontsize=8)
    fig.suptitle(a.title if a.title is not None else
                 "Foot slip per stance phase: %s (total %.4g m)" %
                 (os.path.basename(tr.path), sum(p[4] for p in phases)), fontsize=10)
    fig.tight_layout()
    save(fig, a.out)


# ---------------------------------------------------------------------------------------------
# command line


class Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, exit 2 (argparse's usage block is noise here)
        self.exit(2, "%s: error: %s (see --help)\n" % (self.prog, message))


def _common(p, out_meta="P.png|P.svg|P.pdf"):
    p.add_argument("--out", required=True, metavar=out_meta,
                   help="output image; the extension picks the format (PNG, or vector SVG/PDF)")
    p.add_argument("--title", metavar="TEXT", help="figure title (default: a descriptive one)")
    p.add_argument("--size", metavar="W,H", help="figure size in inches (default: the kind's)")
    p.add_argument("--force", action="store_true",
                   help="replace an output file that exists (default: refuse, exit 2)")


def build_parser():
    p = Parser(prog=PROG, description=__doc__.split("\n\n")[0],
               formatter_class=argparse.RawDescriptionHelpFormatter)
    kinds = "{front2d,matrix,convergence,gait,joints,body,slip}"
    sub = p.add_subparsers(dest="cmd", metavar=kinds, parser_class=Parser)
    sub.required = True

    f = sub.add_parser("front2d", help="2-D fronts, optionally over the true front",
                       description="Scatter of one or more fronts in two objective columns, "
                       "with the true front (CSV of objective columns from 'gaitlab truefront')"
                       " drawn beneath. Only rows with feasible=1 are drawn when the column "
                       "exists. Default axes: the front's two '# objectives:' columns; a front "
                       "of three or more objectives needs --objectives A,B (the projection).")
    f.add_argument("--front", action="append", required=True, metavar="F.csv",
                   help="front CSV; repeat for several fronts")
    f.add_argument("--label", action="append", metavar="TEXT",
                   help="legend label for the matching --front, in order (default: the CSV's "
                   "run/optimiser comment, else the run folder's name, else the file stem)")
    f.add_argument("--true-front", metavar="T.csv", help="true front CSV (objective columns)")
    f.add_argument("--objectives", metavar="A,B", help="the two columns to draw (x,y)")
    f.add_argument("--x", metavar="COL", help="column on the horizontal axis")
    f.add_argument("--y", metavar="COL", help="column on the vertical axis")
    f.add_argument("--mark", metavar="NAMED.csv",
                   help="CSV with a 'name' column plus the two columns: points marked and named")
    _common(f)
    f.set_defaults(func=cmd_front2d)

    m = sub.add_parser("matrix", help="scatter matrix + parallel coordinates of objectives",
                       description="Writes TWO files: --out DIR/base.png itself (scatter "
                       "matrix of every objective pair, histograms "
                       "with a count axis on the diagonal) and DIR/base_parallel.png (parallel "
                       "coordinates, each axis scaled to the drawn range with better at the "
                       "top). Points of --mark are marked and labelled on both. Only feasible "
                       "rows are drawn.")
    m.add_argument("--front", action="append", required=True, metavar="F.csv",
                   help="front CSV; repeat for several fronts")
    m.add_argument("--label", action="append", metavar="TEXT",
                   help="legend label for the matching --front, in order (default: the CSV's "
                   "run/optimiser comment, else the run folder's name, else the file stem)")
    m.add_argument("--objectives", metavar="A,B,...",
                   help="objective columns to show (default: the first front's '# objectives:'"
                   " columns, e.g. speed,lateral,rotation,gyro)")
    m.add_argument("--mark", metavar="NAMED.csv",
                   help="CSV with a 'name' column plus the objective columns (e.g. basic, "
                   "trained_basic, tripod, trained_tripod)")
    _common(m, "BASE.png|BASE.svg|BASE.pdf")
    m.set_defaults(func=cmd_matrix)

    c = sub.add_parser("convergence", help="indicator against evaluations per optimiser",
                       description="Per optimiser: median over seeds (line) and interquartile "
                       "range (band) of an indicator column against 'evaluations'; an optimiser "
                       "with one seed is drawn as its own curve, without a band. Each run "
                       "(optimiser, seed) is linearly interpolated onto a common grid spanning "
                       "only the evaluations every run of that optimiser reached. Columns used: "
                       "evaluations, the indicator, and optimiser/seed/problem when present.")
    c.add_argument("--history", required=True, metavar="H.csv", help="history CSV")
    c.add_argument("--indicator", default="hypervolume", metavar="COL",
                   help="indicator column (default: hypervolume)")
    c.add_argument("--problem", metavar="NAME",
                   help="rows of this problem only (required when the file holds several)")
    c.add_argument("--label", action="append", metavar="OPT=TEXT",
                   help="legend name for optimiser OPT (repeatable; default: its name)")
    c.add_argument("--table", metavar="S.csv",
                   help="also write the plotted grid: optimiser,runs,evaluations,q25,median,q75")
    _common(c)
    c.set_defaults(func=cmd_convergence)

    trace_help = "trace CSV from 'gaitlab walk --trace FILE'"
    g = sub.add_parser("gait", help="gait diagram (stance/swing bars per leg) of walk traces",
                       description="Gait diagram of 'gaitlab walk --trace' files: one row per "
                       "leg (L1..L4, R1..R4, first on top), a bar over each stance phase (foot "
                       "button in contact), gaps for swing; each leg's duty factor beside its "
                       "name. One panel per --trace.")
    g.add_argument("--trace", action="append", required=True, metavar="T.csv",
                   help=trace_help + "; repeat for one panel each")
    g.add_argument("--label", action="append", metavar="TEXT",
                   help="panel title for the matching --trace (default: file stem)")
    g.add_argument("--legs", metavar="L1,R1,...", help="legs to show (default: all, in order)")
    _common(g)
    g.set_defaults(func=cmd_gait)

    j = sub.add_parser("joints", help="joint angles and torques of a trace against their limits",
                       description="Angles (top) and torques (bottom) of hip yaw, hip pitch and "
                       "knee over time, a line per leg, with the URDF's position limits and its "
                       "torque limit (effort) dashed; each panel's title gives the share of "
                       "steps at a limit.")
    j.add_argument("--trace", required=True, metavar="T.csv", help=trace_help)
    j.add_argument("--urdf", default=DEFAULT_URDF, metavar="ROBOT.urdf",
                   help="URDF the limits come from (default: robots/steve/steve.urdf)")
    j.add_argument("--legs", metavar="L1,R1,...", help="legs to show (default: all)")
    _common(j)
    j.set_defaults(func=cmd_joints)

    b = sub.add_parser("body", help="body height and roll/pitch/yaw of walk traces",
                       description="Body height (base_z_m) and roll, pitch and unwrapped yaw "
                       "over time, one panel each; several --trace files are overlaid.")
    b.add_argument("--trace", action="append", required=True, metavar="T.csv",
                   help=trace_help + "; repeat to overlay")
    b.add_argument("--label", action="append", metavar="TEXT",
                   help="legend name for the matching --trace (default: file stem)")
    _common(b)
    b.set_defaults(func=cmd_body)

    s = sub.add_parser("slip", help="foot slip per stance phase of a trace",
                       description="Per leg, a bar over each stance phase (foot in contact) "
                       "whose height is the foot's horizontal travel during it. The trace holds "
                       "no foot positions: they are computed by forward kinematics of the URDF "
                       "from the trace's base pose and joint angles (the foot sphere's centre, "
                       "as the rollout's slip metric uses).")
    s.add_argument("--trace", required=True, metavar="T.csv", help=trace_help)
    s.add_argument("--urdf", default=DEFAULT_URDF, metavar="ROBOT.urdf",
                   help="URDF for the forward kinematics (default: robots/steve/steve.urdf)")
    s.add_argument("--legs", metavar="L1,R1,...", help="legs to show (default: all)")
    s.add_argument("--table", metavar="S.csv",
                   help="also write the phases: leg,start_s,end_s,rows,slip_m")
    _common(s)
    s.set_defaults(func=cmd_slip)
    return p


def _ensure_libraries():
    """Refuse, in one line, when this interpreter lacks matplotlib or numpy: say how to get
    them. (No re-running under another interpreter: the user's python3 is the one that runs.)"""
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        sys.stderr.write("%s: error: %s under %s: run 'bash tools/setup.sh' (installs "
                         "python3-matplotlib python3-numpy for Debian's /usr/bin/python3, then "
                         "run this with /usr/bin/python3) or 'python3 -m pip install matplotlib "
                         "numpy' for this interpreter\n" % (PROG, e, sys.executable))
        sys.exit(1)


def main(argv=None):
    global FORCE
    args = build_parser().parse_args(argv)  # --help works without matplotlib
    FORCE = getattr(args, "force", False)
    _ensure_libraries()
    try:
        args.func(args)
    except InputError as e:
        sys.stderr.write("%s: error: %s\n" % (PROG, e))
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
