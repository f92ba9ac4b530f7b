"""gaitlab from Python: the C++ core's problems, optimisers, run driver and indicators.

Import from the build tree with ``PYTHONPATH=build/python /usr/bin/python3``; ``cmake --install``
puts the package in PREFIX/lib/python3/dist-packages. Matrices are float64 NumPy arrays with one
row per point. Indicators and sorting take *minimised* objective vectors (maximised objectives
negated). docs/python.md describes a problem written in Python.
"""

import json
import os
import tempfile

import numpy as np

# Installed (PREFIX/lib/python3/dist-packages/gaitlab), the robot data is PREFIX/share/gaitlab;
# the C++ side looks beside the running executable (python3 itself), so name it unless the user
# did. From the build tree the package has no such neighbour and the source tree is used.
_installed_data = os.path.normpath(os.path.join(os.path.dirname(__file__), "..", "..", "..", "..",
                                                "share", "gaitlab"))
if "GAITLAB_DATA" not in os.environ and os.path.isfile(
        os.path.join(_installed_data, "robots", "steve", "steve.urdf")):
    os.environ["GAITLAB_DATA"] = _installed_data

from . import _gaitlab  # noqa: E402  (after the data root is set)
from ._gaitlab import (  # noqa: F401,E402  (re-exported)
    InputError,
    Problem,
    convergence,
    crowding_distances,
    gd,
    hypervolume,
    igd,
    igd_plus,
    nadir_reference,
    non_dominated_sort,
    nondominated,
    optimiser_kind,
    optimiser_names,
    optimiser_options,
    optimiser_settings,
    optimisers_taking,
    problem,
    problem_names,
    spread,
)

__all__ = [
    "InputError", "Problem", "Result", "convergence", "crowding_distances", "experiment", "gd",
    "hypervolume",
    "igd", "igd_plus", "nadir_reference", "non_dominated_sort", "nondominated", "optimise",
    "optimiser_kind", "optimiser_names", "optimiser_options", "optimiser_settings",
    "optimisers_taking", "problem", "problem_names",
    "spread", "walk",
]


def _setting_texts(settings, what):
    """{key: value} as the "KEY=VALUE" texts the registry checks (bools refused: no setting is
    one)."""
    if settings is None:
        return []
    if not isinstance(settings, dict):
        raise InputError(f"{what}: expected a dict {{key: value}}, got {type(settings).__name__}")
    texts = []
    for key, value in settings.items():
        if isinstance(value, bool) or not isinstance(value, (int, float, str)):
            raise InputError(f"{what}: {key} must be a number or a name, got {value!r}")
        texts.append(f"{key}={value!r}" if isinstance(value, float) else f"{key}={value}")
    return texts

# Optimiser options beyond the budget and seed; each optimiser takes the ones
# optimiser_options(name) lists, and giving another is an InputError (it would do nothing).
_OPTIMISER_OPTIONS = ("objective", "target", "archive", "evaluations_per_generation", "weights",
                      "around_start")


class Result:
    """One run's outcome, as `gaitlab optimise` reports it.

    X, F, feasible, violation, metrics, reason: the final population (F raw, in the objectives'
    senses). front: indices of X in front.csv's row order (multi-objective: the feasible
    non-dominated points, best first objective first). best / best_value: the run's best by its
    criterion (None when no point meets the constraints). history: per generation of this
    session, a dict of generation, evaluations (total so far), F (population, minimised) and
    feasible. out: the run folder, None when the run went to a temporary one.
    """

    def __init__(self, record, out):
        self.__dict__.update(record)
        self.out = out

    @property
    def front_X(self):
        return self.X[self.front]

    @property
    def front_F(self):
        return self.F[self.front]

    def minimised(self, F=None):
        """F (default: the population's) with maximised objectives negated."""
        F = self.F if F is None else np.asarray(F, dtype=np.float64)
        signs = np.array([-1.0 if sense == "max" else 1.0 for _, sense, _ in self.objectives])
        return F * signs

    def hypervolume_history(self, reference):
        """(evaluations, hypervolume) per generation: each generation's feasible points (a
        random search's population is its archive) against `reference` (minimised)."""
        evals, hv = [], []
        for row in self.history:
            evals.append(row["evaluations"])
            hv.append(hypervolume(row["F"][row["feasible"]], reference))
        return np.array(evals), np.array(hv)

    def __repr__(self):
        return (f"<gaitlab.Result {self.optimiser} on {self.problem}: {self.generations} "
                f"generations, {self.evaluations} evaluations; {self.summary}>")


def experiment(problems, optimisers, *, seeds, out, evaluations=0, generations=0, population=0,
               baseline="", threads=0, quiet=True, variants=None):
    """The grid of `gaitlab experiment` (problem x optimiser x seed, resumable) into the folder
    `out`: runs.csv, history.csv, summary.md/.csv/.tex, references.csv. `problems` holds catalogue
    names, gaitlab.problem(...) objects or problems written in Python (each runs under its
    name); exactly one of evaluations and generations is the budget per run. Returns a dict:
    runs (one dict per run: problem, optimiser, seed, generations, evaluations, front_size and
    the indicators), executed, resumed, skipped, out. variants: {name: (optimiser, {key: value})},
    an optimiser under a name of its own with its own settings (optimiser_settings(optimiser)),
    to list in `optimisers` beside others; "dtlz2:5" names a scalable benchmark with 5
    objectives."""
    texts = {}
    for name, spec in (variants or {}).items():
        if not (isinstance(spec, (tuple, list)) and len(spec) == 2):
            raise InputError(f"variants['{name}']: expected (optimiser, {{key: value}})")
        texts[name] = (spec[0], _setting_texts(spec[1], f"variants['{name}']"))
    if isinstance(problems, (str, bytes)) or not hasattr(problems, "__iter__"):
        problems = [problems]
    if isinstance(optimisers, str):
        optimisers = [optimisers]
    return _gaitlab._experiment(list(problems), list(optimisers), seeds, evaluations, generations,
                                population, baseline, threads, os.fspath(out), quiet, texts)


def optimise(problem, optimiser="nsga2", *, population=None, generations=None, evaluations=None,
             seed=1, threads=0, out=None, resume=False, constraints=(), start=None, quiet=True,
             cache=True, checkpoint_every=0, checkpoint_seconds=1.0, settings=None, **options):
    """Run `optimiser` (a registry name: gaitlab.optimiser_names()) on `problem` (a catalogue
    name, a gaitlab.problem(...) or a problem object written in Python).

    The budget is `gaitlab optimise`'s: generations alone (default 10), evaluations alone (run
    to exactly that many), or both (whichever comes first). `out` is the run folder (the CLI's
    --out: front.csv, history.csv, best.toml for gaits, checkpoint/); resume=True continues it.
    out=None runs in a temporary folder that is removed afterwards (checkpointing only the
    first and last generations). constraints: "NAME<=V" or
    "NAME>=V" on an objective or metric. threads: evaluator threads (0 = all cores), results
    never depend on it. checkpoint_every / checkpoint_seconds: the CLI's --checkpoint-every /
    --checkpoint-seconds (default: a checkpoint once a second of wall time has passed, no
    generation rule; 0 seconds: every generation). Options of the optimiser (see optimiser_options(name)): objective,
    target, archive, evaluations_per_generation, weights, around_start. settings: the optimiser's
    own, {key: value} (optimiser_settings(name); the CLI's --set). Returns a Result.
    """
    unknown = sorted(set(options) - set(_OPTIMISER_OPTIONS))
    if unknown:
        raise TypeError(f"optimise() got unknown option(s) {', '.join(unknown)}; optimiser "
                        f"options are {', '.join(_OPTIMISER_OPTIONS)}")
    if isinstance(constraints, str):
        constraints = [constraints]
    args = dict(population=population, generations=generations, evaluations=evaluations,
                seed=seed, threads=threads, resume=resume, constraints=list(constraints),
                start="" if start is None else os.fspath(start), quiet=quiet, cache=cache,
                checkpoint_every=checkpoint_every, checkpoint_seconds=checkpoint_seconds,
                settings=_setting_texts(settings, "settings"))
    args.update({k: options.get(k) for k in _OPTIMISER_OPTIONS})
    if out is None:
        if resume:
            raise InputError("resume=True needs out= (the run folder to continue)")
        # Nobody resumes a folder removed afterwards: checkpoint only the first and last
        # generations (the results do not depend on the cadence).
        args["checkpoint_every"] = 0
        args["checkpoint_seconds"] = float("inf")
        with tempfile.TemporaryDirectory(prefix="gaitlab-run-") as tmp:
            record = _gaitlab._optimise(problem, optimiser, out=os.path.join(tmp, "run"), **args)
        return Result(record, None)
    out = os.fspath(out)
    return Result(_gaitlab._optimise(problem, optimiser, out=out, **args), out)


def walk(gait=None, params=None, direction=None, speed=None, turn=None, rotation_path="thesis",
         seconds=5.0, engine="bullet"):
    """One rollout of STEVE's walk controller, as `gaitlab walk`: gait "basic" or "tripod"
    (default: the params file's gait, else basic), params a walk-parameters file (TOML) over the
    preset, direction in degrees CCW from forward, speed in m/s, turn in deg/s CCW, engine
    "bullet" or "mujoco". Returns the record `gaitlab walk --json` prints, as a dict."""
    text = _gaitlab._walk(gait, "" if params is None else os.fspath(params), direction, speed,
                          turn, rotation_path, seconds, engine)
    return json.loads(text)
