"""A problem written in Python under every optimiser: batches handed over whole, on one thread,
results equal to the same problem in C++, constraints, metrics, errors and resume."""
import filecmp
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

import gaitlab


class Zdt1:
    """ZDT1 in NumPy, summed in the C++ problem's order (left to right), so every value is
    bitwise the built-in zdt1's."""
    name = "zdt1-numpy"
    lower = np.zeros(30)
    upper = np.ones(30)
    objectives = ["f1", "f2"]
    reference_point = [1.1, 1.1]  # the built-in's, so the closing hypervolume is the same

    def __init__(self):
        self.calls = []  # (batch size, thread id) per evaluate call

    def evaluate(self, X):
        self.calls.append((X.shape[0], threading.get_ident()))
        s = np.zeros(X.shape[0])
        for j in range(1, X.shape[1]):
            s = s + X[:, j]
        g = 1.0 + 9.0 * s / 29.0
        f1 = X[:, 0]
        return np.column_stack([f1, g * (1.0 - np.sqrt(f1 / g))])


class Sphere:
    """Two variables, one maximised objective, one metric bounded by a constraint."""
    lower = [-2.0, -2.0]
    upper = [2.0, 2.0]
    objectives = [("height", "max", "m")]
    metrics = ["radius"]
    constraints = ["radius>=0.5"]

    def evaluate(self, X):
        r = np.hypot(X[:, 0], X[:, 1])
        return (-(r ** 2))[:, None], r[:, None]


def test_every_optimiser_runs_a_python_problem():
    for name in gaitlab.optimiser_names():
        p = Zdt1()
        kwargs = {} if name.startswith("nlopt:") else {"population": 8}
        r = gaitlab.optimise(p, name, evaluations=40, seed=3, threads=2, **kwargs)
        assert r.evaluations == 40, name
        assert sum(n for n, _ in p.calls) <= 40, name  # the cache answers repeats
        assert r.F.shape == (len(r.X), 2) and r.X.shape[1] == 30, name
        assert np.all((r.X >= 0) & (r.X <= 1)), name


def test_batches_whole_on_the_calling_thread():
    p = Zdt1()
    r = gaitlab.optimise(p, "nsga2", population=20, generations=4, seed=1, threads=4, cache=False)
    assert [n for n, _ in p.calls] == [20] * 5  # one call per generation, the whole batch
    assert {t for _, t in p.calls} == {threading.get_ident()}
    assert r.generations == 4 and len(r.history) == 5


def test_same_results_as_the_builtin_problem(tmp_path):
    class Named(Zdt1):
        name = "zdt1"  # the files name their problem

    a = gaitlab.optimise(Named(), "nsga2", population=24, generations=6, seed=7,
                         out=tmp_path / "py")
    b = gaitlab.optimise("zdt1", "nsga2", population=24, generations=6, seed=7,
                         out=tmp_path / "cpp")
    np.testing.assert_array_equal(a.X, b.X)
    np.testing.assert_array_equal(a.F, b.F)
    np.testing.assert_array_equal(a.front, b.front)
    assert a.hypervolume == b.hypervolume and a.reference == b.reference
    for f in ("front.csv", "checkpoint/population.csv", "history.csv"):
        text = (tmp_path / "py" / f).read_text()
        assert text.count("\n") > 6
        if f == "history.csv":  # less its wall time
            text = "\n".join(line.rsplit(",", 1)[0] for line in text.splitlines())
            other = "\n".join(line.rsplit(",", 1)[0]
                              for line in (tmp_path / "cpp" / f).read_text().splitlines())
        else:
            other = (tmp_path / "cpp" / f).read_text()
        assert text == other, f


def test_constraints_metrics_and_senses():
    r = gaitlab.optimise(Sphere(), "ga", population=12, generations=15, seed=2)
    assert r.metric_names == ["radius"]
    assert r.best is not None
    radius = r.metrics[r.best, 0]
    assert radius >= 0.5 and r.best_value == pytest.approx(-radius ** 2)
    assert r.best_value > -0.5  # close to the constraint's edge, the best feasible height -0.25
    infeasible = ~r.feasible
    assert np.all(r.metrics[infeasible, 0] < 0.5)
    # The same bound given to optimise instead: a tighter one binds.
    r2 = gaitlab.optimise(Sphere(), "ga", population=12, generations=15, seed=2,
                          constraints=["radius>=1"])
    assert r2.metrics[r2.best, 0] >= 1.0


def test_errors_reach_python():
    class Broken(Zdt1):
        def evaluate(self, X):
            raise ZeroDivisionError("user bug")

    with pytest.raises(ZeroDivisionError, match="user bug"):
        gaitlab.optimise(Broken(), "nsga2", population=4, generations=1)

    class WrongShape(Zdt1):
        def evaluate(self, X):
            return np.zeros((X.shape[0], 3))

    with pytest.raises(gaitlab.InputError, match=r"shape \(4, 3\); expected \(4, 2\)"):
        gaitlab.optimise(WrongShape(), "nsga2", population=4, generations=1)

    class NoBounds:
        objectives = ["f"]

        def evaluate(self, X):
            return X[:, :1]

    with pytest.raises(gaitlab.InputError, match="has no 'lower'"):
        gaitlab.optimise(NoBounds(), "nsga2")
    with pytest.raises(gaitlab.InputError, match="'archive' does nothing for optimiser 'nsga2'"):
        gaitlab.optimise(Zdt1(), "nsga2", archive=10)
    with pytest.raises(gaitlab.InputError, match="unknown optimiser 'nsga4'"):
        gaitlab.optimise(Zdt1(), "nsga4")
    with pytest.raises(TypeError, match="unknown option"):
        gaitlab.optimise(Zdt1(), "nsga2", populaton=10)
    # A wrong type names its parameter (not pybind's "Unable to cast Python instance").
    with pytest.raises(TypeError, match="population must be an integer, got str"):
        gaitlab.optimise(Zdt1(), "nsga2", population="ten")
    with pytest.raises(TypeError, match="generations must be an integer, got float"):
        gaitlab.optimise(Zdt1(), "nsga2", generations=2.5)


@pytest.mark.parametrize("field, value, message", [
    ("objectives", ["f1", "f1"], "objective 'f1' is given twice"),
    ("objectives", ["f,1", "f2"], "objective 'f,1' is not a name"),
    ("objectives", ["f1", "f\n2"], "is not a name"),
    ("objectives", [("f1", "min", "m,s"), "f2"], "unit 'm,s'"),
    ("variable_names", ["x", "x"], "variable 'x' is given twice"),
    ("metrics", ["ok", "bad name"], "metric 'bad name' is not a name"),
    ("name", "a/b", "problem name 'a/b' is not a name"),
    # Beside the columns the run files add, an objective of their name would be a column twice.
    ("objectives", ["feasible", "f2"], "objective 'feasible' is a column the run files hold"),
    ("objectives", ["generation", "f2"], "objective 'generation' is a column"),
    ("objectives", ["f1", "x.x0"], "starts like a gene"),
])
def test_names_that_would_break_files_are_refused(tmp_path, field, value, message):
    # Names become CSV columns, TOML keys and folder names: each is checked where it enters,
    # so every run folder reads back (issue 34).
    p = Zdt1()
    if field == "variable_names":
        value = value + ["x%d" % i for i in range(len(p.lower) - 2)]
    setattr(p, field, value)
    with pytest.raises(gaitlab.InputError, match=message):
        gaitlab.optimise(p, "nsga2", population=4, generations=1, out=str(tmp_path / "run"))
    assert not (tmp_path / "run").exists()  # refused before anything is written


def test_non_finite_objective_is_infeasible():
    class Holes(Zdt1):
        def evaluate(self, X):
            F = super().evaluate(X)
            F[X[:, 0] > 0.5, 1] = np.nan
            return F

    r = gaitlab.optimise(Holes(), "random", population=50, generations=1, seed=4)
    assert np.all(r.feasible == (r.X[:, 0] <= 0.5))
    assert all(reason == "objective f2 is not finite" for reason in np.array(r.reason)[~r.feasible])


def test_resume_ends_as_an_uninterrupted_run(tmp_path):
    gaitlab.optimise(Zdt1(), "nsga2", population=10, generations=3, seed=5, out=tmp_path / "a")
    r = gaitlab.optimise(Zdt1(), "nsga2", population=10, generations=6, seed=5,
                         out=tmp_path / "a", resume=True)
    assert r.resumed and r.generations == 6
    gaitlab.optimise(Zdt1(), "nsga2", population=10, generations=6, seed=5, out=tmp_path / "b")
    for f in ("front.csv", "checkpoint/population.csv"):
        assert filecmp.cmp(tmp_path / "a" / f, tmp_path / "b" / f, shallow=False), f
    # A changed problem is refused, and the folder is left as it was.
    before = (tmp_path / "a/front.csv").read_bytes()

    other = Zdt1()
    other.upper = np.full(30, 2.0)
    with pytest.raises(gaitlab.InputError, match="upper = "):
        gaitlab.optimise(other, "nsga2", population=10, generations=8, seed=5,
                         out=tmp_path / "a", resume=True)
    assert (tmp_path / "a/front.csv").read_bytes() == before
    # A finished run is never overwritten.
    with pytest.raises(gaitlab.InputError):
        gaitlab.optimise(Zdt1(), "nsga2", population=10, generations=6, seed=5,
                         out=tmp_path / "a")


def test_gil_released_during_gaitlab_work():
    # While a C++ problem runs in another thread, this one keeps running Python: it ticks in
    # the middle half of the run (holding the GIL, the run would leave it no tick there).
    done = threading.Event()
    span = []

    def run():
        t0 = time.perf_counter()
        gaitlab.optimise("zdt1", "nsga2", population=100, generations=3000, seed=1, threads=1)
        span.extend([t0, time.perf_counter()])
        done.set()

    stamps = []
    t = threading.Thread(target=run)
    t.start()
    while not done.is_set():
        stamps.append(time.perf_counter())
        time.sleep(0.001)
    t.join()
    t0, t1 = span
    assert t1 - t0 > 0.1  # long enough for its middle half to hold ticks (about 0.6 s here)
    middle = [s for s in stamps if t0 + 0.25 * (t1 - t0) < s < t0 + 0.75 * (t1 - t0)]
    assert len(middle) >= 3  # a few, however loaded the machine: holding the GIL gives none


def test_ctrl_c_stops_a_run_that_then_resumes_to_the_same_end(tmp_path):
    # A C++ problem: the signal is seen after a checkpointed generation (no Python runs inside).
    script = f"""
import sys, gaitlab
print("started", flush=True)
try:
    gaitlab.optimise("zdt1", "nsga2", population=40, generations=1000, seed=2, threads=1,
                     out={str(tmp_path / 'a')!r}, checkpoint_seconds=0)  # every generation
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(0)
print("finished", flush=True)
"""
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True)
    assert child.stdout.readline().strip() == "started"
    history = tmp_path / "a/history.csv"
    while child.poll() is None and (not history.exists() or
                                    history.read_text().count("\n") < 20):
        time.sleep(0.01)
    child.send_signal(signal.SIGINT)  # some 20 generations in
    rest, _ = child.communicate(timeout=120)
    assert child.returncode == 0 and rest.strip() == "interrupted"
    r = gaitlab.optimise("zdt1", "nsga2", population=40, generations=1000, seed=2, threads=1,
                         out=tmp_path / "a", resume=True)
    assert r.resumed and 0 < r.session_evaluations < r.evaluations
    gaitlab.optimise("zdt1", "nsga2", population=40, generations=1000, seed=2, threads=1,
                     out=tmp_path / "b", checkpoint_every=500)
    for f in ("front.csv", "checkpoint/population.csv"):
        assert filecmp.cmp(tmp_path / "a" / f, tmp_path / "b" / f, shallow=False), f


def test_experiment_grid_runs_a_python_problem_beside_a_catalogue_one(tmp_path, cli):
    # A NumPy ZDT1 in the grid under its own name, next to the built-in zdt1: the experiment's
    # files hold both, and the NumPy one's runs equal the built-in's (the same arithmetic).
    r = gaitlab.experiment([Zdt1(), "zdt1"], ["nsga2", "random"], seeds=2, evaluations=200,
                           population=20, threads=2, out=tmp_path / "e")
    assert r["executed"] == 8 and r["skipped"] == 0
    by = {(x["problem"], x["optimiser"], x["seed"]): x for x in r["runs"]}
    assert {p for p, _, _ in by} == {"zdt1-numpy", "zdt1"}
    for opt in ("nsga2", "random"):
        for seed in (1, 2):
            a, b = by[("zdt1-numpy", opt, seed)], by[("zdt1", opt, seed)]
            assert a["evaluations"] == b["evaluations"] == 200
            assert a["hypervolume"] == b["hypervolume"]
    summary = (tmp_path / "e" / "summary.md").read_text()
    assert "## zdt1-numpy" in summary and "## zdt1" in summary
    assert (tmp_path / "e" / "summary.tex").exists()
    # Resumable: a second call runs nothing.
    again = gaitlab.experiment([Zdt1(), "zdt1"], ["nsga2", "random"], seeds=2, evaluations=200,
                               population=20, out=tmp_path / "e")
    assert again["executed"] == 0 and again["skipped"] == 8
    with pytest.raises(gaitlab.InputError, match="unknown problem 'nope'"):
        gaitlab.experiment(["nope"], ["nsga2"], seeds=1, evaluations=50, out=tmp_path / "bad")
