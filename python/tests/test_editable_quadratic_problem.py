"""sqe.EditableQuadraticProblem: after add_hard / remove_hard its solutions equal a new
sqe.QuadraticProblem's with the edited constraints, without a new factorisation."""
import numpy as np
import pytest

import sqe
from meshes import planar_grid
from test_quadratic_problem import gradient_operator


def test_edits_match_a_fresh_problem_without_refactorising():
    V, F = planar_grid(8, 6)
    norm = sqe.SmoothingNorm(V, F, 0.3)
    E = gradient_operator(V, F)
    problem = sqe.EditableQuadraticProblem(E, norm, [0, 8], solver="cholmod")
    rng = np.random.default_rng(4)
    for edit, unknowns in (("add", [30, 40]), ("remove", [0]), ("add", [62]), ("remove", [40, 8])):
        getattr(problem, edit + "_hard")(unknowns)
        c = rng.normal(size=(E.shape[0], 2))
        h = rng.normal(size=(len(problem.hard), 2))
        fresh = sqe.QuadraticProblem(E, norm, problem.hard, solver="cholmod")
        expected = fresh.solve(c, h)
        np.testing.assert_allclose(problem.solve(c, h), expected, rtol=0, atol=1e-9 * abs(expected).max())
    assert problem.hard == [30, 62] and problem.factorization_count == 1


def test_bad_edits_raise():
    V, F = planar_grid(4, 4)
    norm = sqe.SmoothingNorm(V, F, 0.0)
    problem = sqe.EditableQuadraticProblem(gradient_operator(V, F), norm, [0])
    with pytest.raises(ValueError, match="unknown 0 is hard already"):
        problem.add_hard([0])
    with pytest.raises(ValueError, match="unknown 3 is not hard"):
        problem.remove_hard([3])
    with pytest.raises(ValueError, match="do not fix the energy's kernel"):
        problem.remove_hard([0])
