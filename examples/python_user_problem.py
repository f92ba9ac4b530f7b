#!/usr/bin/env python3
"""A problem written in Python, NSGA-II against random search at the same budget: hypervolume
over evaluations and both final fronts, plotted into --out (default
/tmp/gaitlab_python_user_problem.png, replaced each run; any other existing file is refused
unless --force). From the source root after `bash tools/setup.sh`:
    /usr/bin/python3 examples/python_user_problem.py [--evaluations 10000] [--out FILE]
"""
import argparse
import os
import pathlib
import sys

import numpy as np

try:
    import gaitlab
except ImportError:  # not installed: the build tree's package (build/python)
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "build" / "python"))
    import gaitlab


class Kursawe:
    """Kursawe (1991): 3 variables in [-5, 5], 2 minimised objectives, a disconnected front."""
    lower = np.full(3, -5.0)
    upper = np.full(3, 5.0)
    objectives = ["f1", "f2"]

    def evaluate(self, X):  # X: (n, 3), the whole batch at once
        f1 = np.sum(-10.0 * np.exp(-0.2 * np.hypot(X[:, :-1], X[:, 1:])), axis=1)
        f2 = np.sum(np.abs(X) ** 0.8 + 5.0 * np.sin(X ** 3), axis=1)
        return np.column_stack([f1, f2])


DEFAULT_OUT = "/tmp/gaitlab_python_user_problem.png"


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--evaluations", type=int, default=10000, help="budget per optimiser")
    ap.add_argument("--population", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--out", default=DEFAULT_OUT, help="PNG file to write")
    ap.add_argument("--force", action="store_true", help="replace an existing --out file")
    a = ap.parse_args()
    if a.evaluations < a.population or a.population < 1:
        _bad(f"--evaluations {a.evaluations} must be >= --population {a.population} >= 1")
    if os.path.exists(a.out) and not a.force and a.out != DEFAULT_OUT:
        _bad(f"--out '{a.out}' exists; give --force to replace it")
    if not os.path.isdir(os.path.dirname(os.path.abspath(a.out))):
        _bad(f"--out '{a.out}': no such folder")

    runs = {name: gaitlab.optimise(Kursawe(), name, population=a.population,
                                   evaluations=a.evaluations, seed=a.seed, threads=1)
            for name in ("nsga2", "random")}
    # One reference for both: the nadir of both final fronts + 10% of their range.
    fronts = {name: r.front_F for name, r in runs.items()}
    reference = gaitlab.nadir_reference(np.vstack(list(fronts.values())))
    print(f"Kursawe, {a.evaluations} evaluations each, seed {a.seed}; hypervolume against "
          f"({reference[0]:.4g}, {reference[1]:.4g})")
    print(f"{'optimiser':<10} {'front':>6} {'hypervolume':>12}")
    curves = {}
    for name, r in runs.items():
        curves[name] = r.hypervolume_history(reference)
        print(f"{name:<10} {len(r.front):>6} {gaitlab.hypervolume(fronts[name], reference):>12.4f}")

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (left, right) = plt.subplots(1, 2, figsize=(10, 4))
    for name, style in (("nsga2", "o"), ("random", "x")):
        F = fronts[name]
        left.plot(F[:, 0], F[:, 1], style, ms=3, label=f"{name} ({len(F)} points)")
        right.plot(*curves[name], label=name)
    left.set(xlabel="f1 (minimised)", ylabel="f2 (minimised)", title="Final fronts")
    right.set(xlabel="evaluations", ylabel="hypervolume", title="Hypervolume over evaluations")
    left.legend()
    right.legend()
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)
    print(f"plot: {a.out}")


def _bad(message):
    print(f"python_user_problem: {message}", file=sys.stderr)
    sys.exit(2)


if __name__ == "__main__":
    main()
