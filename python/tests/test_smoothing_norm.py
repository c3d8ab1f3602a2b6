"""sqe.SmoothingNorm from Python: the paper's identity E^T W_n E = (1-beta) E^T A_n E +
beta (D_n E)^T B_n (D_n E) (sec. 4.1, eq. 9), and A, B, D of a regular grid known in closed form."""
import numpy as np
import pytest
import scipy.sparse as sp

import sqe
from meshes import curved_patch, planar_grid


def max_abs(m):
    m = sp.csr_matrix(m)
    return np.abs(m.data).max() if m.nnz else 0.0


@pytest.mark.parametrize("beta,n", [(0.0, 1), (0.25, 4), (0.7, 3)])
@pytest.mark.parametrize("mesh", ["planar", "surface", "tets"])
def test_paper_identity(beta, n, mesh):
    V, F = {"planar": lambda: planar_grid(7, 5), "surface": lambda: curved_patch(5, 5),
            "tets": lambda: sqe.tet_box(2, 3, 2, 1.0, 1.5, 0.5)}[mesh]()
    norm = sqe.SmoothingNorm(V, F, beta)
    T = F.shape[0]
    A, B, D = norm.A, norm.B, norm.D
    assert sp.issparse(A) and sp.issparse(B) and sp.issparse(D)
    assert A.shape == (T, T) and D.shape == (norm.interior_facets, T) and B.shape == (D.shape[0],) * 2

    E = sp.random(n * T, 2 * V.shape[0], density=0.05, random_state=3, format="csr")
    I = sp.identity(n)
    An, Bn, Dn = sp.kron(A, I), sp.kron(B, I), sp.kron(D, I)
    expected = (1 - beta) * (E.T @ An @ E) + beta * ((Dn @ E).T @ Bn @ (Dn @ E))
    W = norm.matrix(n)
    scale = max_abs(expected)
    assert max_abs(E.T @ W @ E - expected) <= 1e-13 * scale
    assert max_abs(norm.normal_matrix(E) - expected) <= 1e-13 * scale
    assert max_abs(norm.difference_operator(n) - Dn) == 0.0
    # W_n itself: (1-beta) A_n + beta D_n^T B_n D_n.
    assert max_abs(W - ((1 - beta) * An + beta * Dn.T @ Bn @ Dn)) <= 1e-14 * max_abs(W)
    # ||r||^2_W = r^T W r, split into E_P and E_R.
    r = np.random.default_rng(5).normal(size=(n * T, 2))
    assert norm.squared_norm(r) == pytest.approx(np.sum(r * (W @ r)), rel=1e-12)
    assert norm.integral_part(r) == pytest.approx(np.sum(r * (An @ r)), rel=1e-12)
    assert norm.variation_part(r) == pytest.approx(np.sum((Dn @ r) * (Bn @ (Dn @ r))), rel=1e-12)


def test_regular_grid_weights():
    nx, ny = 5, 3
    V, F = planar_grid(nx, ny, float(nx), float(ny), jitter=0.0)
    norm = sqe.SmoothingNorm(V, F, 0.5)
    np.testing.assert_allclose(norm.element_weights, 0.5)  # unit squares split in two
    assert norm.A.diagonal().sum() == pytest.approx(nx * ny)
    # interior edges: (ny-1) nx horizontal + (nx-1) ny vertical of length 1, nx ny diagonals.
    assert norm.interior_facets == (ny - 1) * nx + (nx - 1) * ny + nx * ny
    assert norm.B.diagonal().sum() == pytest.approx((ny - 1) * nx + (nx - 1) * ny + np.sqrt(2) * nx * ny)
    D = sp.csr_matrix(norm.D)
    assert np.all(np.abs(D @ np.ones(F.shape[0])) == 0)  # a jump of a constant is zero
    assert sorted(set(D.data)) == [-1.0, 1.0] and np.all(np.diff(D.indptr) == 2)


def test_tet_box_weights():
    V, F = sqe.tet_box(2, 2, 3, 2.0, 1.0, 1.5)
    norm = sqe.SmoothingNorm(V, F, 0.1)
    assert F.shape == (6 * 12, 4)
    assert norm.A.diagonal().sum() == pytest.approx(3.0)  # volume of the box
    # Every interior face has two tets; every tet has 4 faces; boundary faces: 2 per square of the
    # box's surface (2*(2*2 + 2*3 + 2*3) squares).
    boundary = 2 * 2 * (2 * 2 + 2 * 3 + 2 * 3)
    assert norm.interior_facets == (4 * F.shape[0] - boundary) // 2


def test_scale_invariant_beta_means_the_same_on_a_scaled_copy():
    V, F = planar_grid(4, 4)
    a = sqe.SmoothingNorm(V, F, 0.3, scale_invariant=True)
    b = sqe.SmoothingNorm(10 * V, F, 0.3, scale_invariant=True)
    # W_n scales by a constant factor (100 for areas): the same minimisers.
    ratio = b.matrix(2).toarray() / np.where(a.matrix(2).toarray() == 0, 1, a.matrix(2).toarray())
    nonzero = a.matrix(2).toarray() != 0
    np.testing.assert_allclose(ratio[nonzero], 100.0, rtol=1e-10)
