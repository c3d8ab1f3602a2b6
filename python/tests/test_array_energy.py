"""A user's energy by arrays equals the built-in energy of the same local operators: ASAP
(coupled, n = 4, P H_t) and Poisson (per-coordinate, G_t with the rest gradients as targets)."""
import numpy as np
import pytest

import sqe
from meshes import planar_grid

ASAP_P = 0.5 * np.array([[1, 0, 0, -1], [0, 1, 1, 0], [0, 1, 1, 0], [-1, 0, 0, 1]], dtype=float)


def element_gradients(V, F):
    """G_t: T x 2 x 3, column c = gradient of the hat function of vertex F[t, c]."""
    G = np.empty((len(F), 2, 3))
    for t, (i, j, k) in enumerate(F):
        g = np.linalg.inv(np.column_stack([V[j] - V[i], V[k] - V[i]])).T
        G[t] = np.column_stack([-g[:, 0] - g[:, 1], g[:, 0], g[:, 1]])
    return G


def asap_operators(V, F):
    """P H_t with vec(F_t) = H_t (u_i, u_j, u_k), F_t = G_t U_t, vec column-wise."""
    G = element_gradients(V, F)
    H = np.zeros((len(F), 4, 6))
    for a in range(2):
        for b in range(2):
            for j in range(3):
                H[:, a + 2 * b, 2 * j + b] = G[:, a, j]
    return np.einsum("ij,tjk->tik", ASAP_P, H)


def case():
    V, F = planar_grid(7, 5, 3.5, 2.5)
    left, right = np.flatnonzero(V[:, 0] == 0.0), np.flatnonzero(V[:, 0] == 3.5)
    handles = np.concatenate([left, right])
    targets = np.vstack([V[left], V[right] @ np.array([[0.6, 0.8], [-0.8, 0.6]]) + [1.0, 0.5]])
    return V, F, handles, targets


@pytest.mark.parametrize("beta", [0.0, 0.3])
def test_asap_by_arrays_equals_builtin_asap(beta):
    V, F, handles, targets = case()
    energy = sqe.ArrayEnergy(V, F, asap_operators(V, F), np.zeros((len(F), 4)), constrained_vertices_needed=2)
    assert energy.coupled and energy.components == 4 and energy.coordinates == 2
    minimizer = sqe.Minimizer(energy, sqe.SmoothingNorm(V, F, beta), handles)
    U, report = minimizer.solve(targets)
    expected, builtin = sqe.deform(V, F, handles, targets, energy="asap", beta=beta)
    np.testing.assert_allclose(U, expected, rtol=0, atol=1e-11 * np.abs(expected).max())
    assert report["E_P"] == pytest.approx(builtin["E_P"], rel=1e-9, abs=1e-15)
    assert report["E_R"] == pytest.approx(builtin["E_R"], rel=1e-9, abs=1e-15)
    assert np.abs(U - V).max() > 0.5  # a real deformation


def test_poisson_by_arrays_equals_builtin_poisson_and_new_targets_reuse_the_factorisation():
    V, F, handles, targets = case()
    G = element_gradients(V, F)
    rest_gradients = np.einsum("tak,tkd->tad", G, V[F])  # T x 2 x 2: F_t of the identity map
    energy = sqe.ArrayEnergy(V, F, G, rest_gradients)
    assert not energy.coupled and energy.coordinates == 2
    minimizer = sqe.Minimizer(energy, sqe.SmoothingNorm(V, F, 0.2), handles)
    U, _ = minimizer.solve(targets)
    expected, _ = sqe.deform(V, F, handles, targets, energy="poisson", beta=0.2)
    np.testing.assert_allclose(U, expected, rtol=0, atol=1e-11 * np.abs(expected).max())

    # New targets: gradients of the map x -> 2x, with handles on 2x: the solution is exactly 2x.
    U2, report = minimizer.solve(2 * V[handles], targets=2 * rest_gradients)
    np.testing.assert_allclose(U2, 2 * V, rtol=0, atol=1e-11)
    assert report["E"] == pytest.approx(0.0, abs=1e-20)
    assert minimizer.factorization_count == 1
    assert minimizer.energy_operator.shape == (2 * len(F), len(V))

    # Prepared for many solves: the same solutions to rounding, no new factorisation.
    minimizer.prepare_repeated_solves()
    U3, _ = minimizer.solve(targets)
    np.testing.assert_allclose(U3, U, rtol=0, atol=1e-12 * np.abs(U).max())
    U4, _ = minimizer.solve(2 * V[handles], targets=2 * rest_gradients)
    np.testing.assert_allclose(U4, 2 * V, rtol=0, atol=1e-11)
    assert minimizer.factorization_count == 1


def test_operator_shapes_are_checked():
    V, F, _, _ = case()
    with pytest.raises(ValueError, match=r"operators must be a real array of shape \(T, n, k\) = \(70, 2, 3\)"):
        sqe.ArrayEnergy(V, F, np.zeros((len(F), 2, 4)), np.zeros((len(F), 2, 2)))
    with pytest.raises(ValueError, match=r"operators must be a real array of shape \(T, n, k\*d\)"):
        sqe.ArrayEnergy(V, F, np.zeros((len(F), 4, 5)), np.zeros((len(F), 4)))
    with pytest.raises(ValueError, match=r"targets must be a real array of shape \(T, n\)"):
        sqe.ArrayEnergy(V, F, np.zeros((len(F), 4, 6)), np.zeros(len(F)))
