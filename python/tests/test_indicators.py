"""Indicators and sorting on NumPy arrays, against values worked out by hand."""
import numpy as np
import pytest

import gaitlab


def test_hypervolume_two_points():
    # [0,2]x[1,2] and [1,2]x[0,2] overlap in [1,2]x[1,2]: 2 + 2 - 1.
    assert gaitlab.hypervolume(np.array([[0.0, 1.0], [1.0, 0.0]]), [2.0, 2.0]) == 3.0
    assert gaitlab.hypervolume(np.zeros((0, 2)), [1.0, 1.0]) == 0.0
    with pytest.raises(gaitlab.InputError, match="reference 3"):
        gaitlab.hypervolume([[0.0, 1.0]], [1.0, 1.0, 1.0])


def test_non_finite_points_are_refused_not_dropped():
    # A NaN row used to vanish from the hypervolume silently (issue 34).
    with pytest.raises(gaitlab.InputError, match="points row 1 column 0 is nan"):
        gaitlab.hypervolume(np.array([[0.0, 1.0], [np.nan, 0.0]]), [2.0, 2.0])
    with pytest.raises(gaitlab.InputError, match="front row 0 column 1 is inf"):
        gaitlab.igd(np.array([[0.0, np.inf]]), np.array([[0.0, 1.0]]))
    with pytest.raises(gaitlab.InputError, match="points row 0"):
        gaitlab.nadir_reference(np.array([[np.nan, 1.0]]))


def test_distances_to_the_true_front():
    truth = gaitlab.problem("zdt1").true_front(101)
    assert gaitlab.igd(truth, truth) == 0.0
    assert gaitlab.gd(truth, truth) == 0.0
    shifted = truth + 0.1  # every point 0.1 worse in both objectives
    assert gaitlab.igd_plus(truth, truth) == 0.0
    # Each truth point's own shifted copy is 0.1 sqrt(2) away; a neighbour may be nearer.
    assert 0.0 < gaitlab.igd_plus(shifted, truth) <= 0.1 * np.sqrt(2) + 1e-12
    assert 0.0 < gaitlab.convergence(shifted, truth) <= 0.1 * np.sqrt(2) + 1e-12
    line = np.column_stack([np.linspace(0, 1, 11), 1 - np.linspace(0, 1, 11)])
    assert gaitlab.spread(line, line) < 1e-9  # evenly spaced, ends on the extremes
    assert gaitlab.spread(line[::2], line) == pytest.approx(0.0, abs=1e-9)
    assert gaitlab.spread(line[:6], line) > 0.3  # misses the lower half's end


def test_sorting():
    P = np.array([[1.0, 1.0], [0.0, 2.0], [2.0, 2.0], [2.0, 0.0], [3.0, 3.0], [1.0, 1.0]])
    fronts = gaitlab.non_dominated_sort(P)
    assert [f.tolist() for f in fronts] == [[0, 1, 3, 5], [2], [4]]
    np.testing.assert_array_equal(gaitlab.nondominated(P), [[0, 2], [1, 1], [2, 0]])
    cd = gaitlab.crowding_distances(P)
    assert np.isinf(cd[1]) and np.isinf(cd[3]) and np.isfinite(cd[0])
    np.testing.assert_allclose(gaitlab.nadir_reference(P[[1, 3]]), [2.2, 2.2])
