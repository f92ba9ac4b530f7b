#!/usr/bin/env python3
"""Overhead per evaluation of a problem written in Python against the same problem in C++:
NSGA-II on ZDT1 (30 variables), once with the built-in zdt1 and once with a NumPy ZDT1 whose
values are bitwise the built-in's (so both runs take the same path, checked), one thread each.
    PYTHONPATH=build/python /usr/bin/python3 perf/python_overhead.py [--generations 200]
Prints the wall time of both runs (best of --repeats), the time spent inside the NumPy
evaluate, and per evaluation: the total overhead and the binding's share (total minus NumPy).
"""
import argparse
import time

import numpy as np

import gaitlab


class Zdt1:
    name = "zdt1-numpy"
    lower = np.zeros(30)
    upper = np.ones(30)
    objectives = ["f1", "f2"]
    reference_point = [1.1, 1.1]

    def __init__(self):
        self.seconds = 0.0  # inside evaluate

    def evaluate(self, X):
        t0 = time.perf_counter()
        s = np.zeros(X.shape[0])
        for j in range(1, X.shape[1]):  # left to right, as the C++ sum
            s = s + X[:, j]
        g = 1.0 + 9.0 * s / 29.0
        f1 = X[:, 0]
        F = np.column_stack([f1, g * (1.0 - np.sqrt(f1 / g))])
        self.seconds += time.perf_counter() - t0
        return F


def timed(problem, a):
    t0 = time.perf_counter()
    r = gaitlab.optimise(problem, "nsga2", population=a.population, generations=a.generations,
                         seed=1, threads=1, cache=False, checkpoint_every=a.generations)
    return time.perf_counter() - t0, r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--population", type=int, default=100)
    ap.add_argument("--generations", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    best_c = best_p = best_np = float("inf")
    for _ in range(a.repeats):
        tc, rc = timed("zdt1", a)
        p = Zdt1()
        tp, rp = timed(p, a)
        assert np.array_equal(rc.X, rp.X) and np.array_equal(rc.F, rp.F), "runs differ"
        best_c, best_p, best_np = min(best_c, tc), min(best_p, tp), min(best_np, p.seconds)
    n = rc.evaluations
    us = 1e6 / n
    print(f"NSGA-II on ZDT1, population {a.population}, {a.generations} generations, {n} "
          f"evaluations, 1 thread, best of {a.repeats}; identical results")
    print(f"  built-in zdt1 (C++)   {best_c:8.3f} s  {best_c * us:7.2f} us/evaluation")
    print(f"  zdt1 in NumPy         {best_p:8.3f} s  {best_p * us:7.2f} us/evaluation")
    print(f"    of which evaluate() {best_np:8.3f} s  {best_np * us:7.2f} us/evaluation")
    print(f"  overhead              {(best_p - best_c) * us:7.2f} us/evaluation "
          f"(binding, without NumPy's own work: {(best_p - best_c - best_np) * us:.2f})")


if __name__ == "__main__":
    main()
