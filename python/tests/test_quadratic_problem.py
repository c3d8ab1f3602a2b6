"""sqe.QuadraticProblem factorises once and solves for new targets by back-substitution; its
solutions equal scipy's solve of the eliminated normal equations."""
import numpy as np
import pytest
import scipy.sparse as sp
import scipy.sparse.linalg as spla

import sqe
from meshes import planar_grid


def gradient_operator(V, F):
    """Per-coordinate gradient G: 2T x |V|, rows 2t + a = d/dx_a on triangle t (P1 basis)."""
    rows, cols, vals = [], [], []
    for t, (i, j, k) in enumerate(F):
        J = np.column_stack([V[j] - V[i], V[k] - V[i]])
        g = np.linalg.inv(J).T  # columns: gradients of the barycentric coordinates of j and k
        G = np.column_stack([-g[:, 0] - g[:, 1], g[:, 0], g[:, 1]])
        for a in range(2):
            for c, v in enumerate((i, j, k)):
                rows.append(2 * t + a), cols.append(v), vals.append(G[a, c])
    return sp.csr_matrix((vals, (rows, cols)), shape=(2 * len(F), len(V)))


@pytest.mark.parametrize("solver", ["ldlt", "auto", "cg"])
def test_solves_for_new_targets_without_refactorising(solver):
    V, F = planar_grid(6, 5)
    norm = sqe.SmoothingNorm(V, F, 0.4)
    E = gradient_operator(V, F)
    hard = np.flatnonzero(V[:, 0] == 0.0)
    problem = sqe.QuadraticProblem(E, norm, hard, solver=solver)
    assert problem.factorization_count == 1 and problem.unknowns == len(V)

    W = norm.matrix(2)
    Q = (E.T @ W @ E).tocsc()
    free = np.setdiff1d(np.arange(len(V)), hard)
    rng = np.random.default_rng(2)
    for _ in range(3):
        c = rng.normal(size=(E.shape[0], 2))
        h = rng.normal(size=(len(hard), 2))
        u = problem.solve(c, h)
        b = (E.T @ (W @ c))[free] - Q[free][:, hard] @ h
        expected = spla.spsolve(Q[free][:, free], b)
        np.testing.assert_allclose(u[hard], h, rtol=0, atol=0)
        np.testing.assert_allclose(u[free], expected, rtol=1e-7 if solver == "cg" else 1e-10, atol=1e-9)
    assert problem.factorization_count == 1
    assert abs(problem.normal_matrix - Q).max() <= 1e-12 * abs(Q).max()
    # One column may be given flat.
    assert problem.solve(c[:, 0], h[:, 0]).shape == (len(V),)


def test_soft_constraints_pull_towards_their_targets():
    V, F = planar_grid(4, 4)
    norm = sqe.SmoothingNorm(V, F, 0.0)
    E = gradient_operator(V, F)
    c = np.zeros((E.shape[0], 1))
    # u = 1 hard at vertex 0, pulled to 3 at the last vertex: a constant field is free of energy,
    # so a stronger pull brings that vertex closer to 3.
    gaps = []
    for w in (1.0, 100.0):
        problem = sqe.QuadraticProblem(E, norm, [0], soft=[len(V) - 1], soft_weights=[w])
        u = problem.solve(c, [[1.0]], [[3.0]])
        gaps.append(3.0 - u[-1, 0])
    assert 0 < gaps[1] < gaps[0] < 2
