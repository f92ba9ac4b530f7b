"""Catalogue problems from Python: names, descriptions, batch evaluation, errors."""
import numpy as np
import pytest

import gaitlab


def test_catalogue_names():
    names = gaitlab.problem_names()
    for n in ("zdt1", "zdt6", "dtlz1", "dtlz7", "sum-of-values", "gait-basic", "gait-tripod"):
        assert n in names
    assert "nsga2" in gaitlab.optimiser_names()
    assert any(n.startswith("nlopt:") for n in gaitlab.optimiser_names())


def test_the_registry_declares_kinds_and_options():
    kinds = {n: gaitlab.optimiser_kind(n) for n in gaitlab.optimiser_names()}
    assert kinds["ga"] == "single_objective" and kinds["nsga2"] == "multi_objective"
    assert all(kinds[n] == "single_objective" for n in kinds if n.startswith("nlopt:"))
    assert gaitlab.optimisers_taking("weights") == "nlopt:*"
    with pytest.raises(gaitlab.InputError, match="unknown optimiser 'nsga4'"):
        gaitlab.optimiser_kind("nsga4")


def test_zdt1_description_and_values():
    p = gaitlab.problem("zdt1")
    assert p.name == "zdt1" and p.dimension == 30
    assert p.lower.dtype == np.float64 and np.all(p.lower == 0) and np.all(p.upper == 1)
    assert p.objectives == [("f1", "min", "-"), ("f2", "min", "-")]
    np.testing.assert_array_equal(p.reference_point, [1.1, 1.1])
    X = np.zeros((3, 30))
    X[:, 0] = [0.0, 0.25, 1.0]
    X[2, 1:] = 1.0  # g = 10
    F = p.evaluate(X, threads=2)
    assert F.shape == (3, 2) and F.dtype == np.float64
    np.testing.assert_allclose(F, [[0, 1], [0.25, 0.5], [1, 10 * (1 - np.sqrt(0.1))]], rtol=1e-15)


def test_dtlz_objectives_and_true_front():
    p = gaitlab.problem("dtlz2", objectives=4)
    assert len(p.objectives) == 4
    truth = p.true_front(100)
    assert truth.shape[1] == 4
    np.testing.assert_allclose(np.sum(truth ** 2, axis=1), 1.0, rtol=1e-12)  # the unit sphere


def test_wfg_and_constrained_problems_take_their_settings():
    # Any scalable benchmark takes M (as the CLI's NAME:M does), WFG also k and l.
    p = gaitlab.problem("wfg4", objectives=5, position=8, distance=10)
    assert len(p.objectives) == 5 and len(p.lower) == 18
    assert len(gaitlab.problem("wfg4:5").objectives) == 5
    assert len(gaitlab.problem("c2-dtlz2", objectives=4).objectives) == 4
    assert gaitlab.problem("wfg2", objectives=3).true_front(50).shape[1] == 3


def test_gait_problem_evaluates_its_default_walk():
    p = gaitlab.problem("gait-basic", gait_objectives=["speed", "gyro"], seconds=1.0)
    assert [o[:2] for o in p.objectives] == [("speed", "max"), ("gyro", "min")]
    assert "slip_ratio" in p.metric_names
    x = np.array([(lo + hi) / 2 for lo, hi in zip(p.lower, p.upper)])
    out = p.evaluate_all(np.vstack([x, x]))
    assert out["F"].shape == (2, 2) and out["metrics"].shape == (2, len(p.metric_names))
    np.testing.assert_array_equal(out["F"][0], out["F"][1])  # seeded rollouts


def test_bad_input_is_input_error():
    with pytest.raises(gaitlab.InputError, match="unknown problem 'zdt9'"):
        gaitlab.problem("zdt9")
    with pytest.raises(ValueError, match="zdt1 has exactly 2 objectives"):  # InputError is one
        gaitlab.problem("zdt1", objectives=3)
    with pytest.raises(gaitlab.InputError, match="objectives applies to the benchmark problems"):
        gaitlab.problem("sum-of-values", objectives=3)
    with pytest.raises(gaitlab.InputError, match="position"):
        gaitlab.problem("zdt1", position=3)
    with pytest.raises(gaitlab.InputError, match="X has 2 columns"):
        gaitlab.problem("zdt1").evaluate(np.zeros((1, 2)))
    with pytest.raises(gaitlab.InputError, match="2-D array"):
        gaitlab.problem("zdt1").evaluate(np.zeros(30))
