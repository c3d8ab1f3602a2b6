"""C++ errors arrive as Python exceptions with the library's messages; wrong shapes and dtypes are
refused with the expected shape in the message."""
import re

import numpy as np
import pytest
import scipy.sparse as sp

import sqe
from meshes import planar_grid


def test_exception_hierarchy():
    assert issubclass(sqe.InvalidArgument, sqe.Error) and issubclass(sqe.InvalidArgument, ValueError)
    assert issubclass(sqe.MeshError, ValueError) and issubclass(sqe.ParseError, ValueError)
    assert issubclass(sqe.SolverError, RuntimeError) and issubclass(sqe.SolverError, sqe.Error)


def test_wrong_shapes_name_the_expected_shape():
    V, F = planar_grid(2, 2)
    with pytest.raises(sqe.InvalidArgument, match=re.escape("F must be an integer array of shape (T, 3) or (T, 4), got (10, 5)")):
        sqe.deform(V, np.zeros((10, 5), dtype=int), [0], [[0, 0]])
    with pytest.raises(sqe.MeshError, match="tetrahedra need 3D vertices"):
        sqe.deform(V, np.zeros((10, 4), dtype=int), [0], [[0, 0]])
    with pytest.raises(ValueError, match=re.escape("F must be an integer array of shape (T, 3) or (T, 4), got an array of dtype float64")):
        sqe.deform(V, F.astype(float), [0], [[0, 0]])
    with pytest.raises(ValueError, match=re.escape("V must be a real array of shape (N, 2) or (N, 3), got (9, 4)")):
        sqe.deform(np.zeros((9, 4)), F, [0], [[0, 0]])
    with pytest.raises(ValueError, match=re.escape("targets must be a real array of shape (H, 2) with H = len(handles) = 2, got (2, 3)")):
        sqe.deform(V, F, [0, 8], np.zeros((2, 3)))
    with pytest.raises(ValueError, match=re.escape("handles: index 9 at position 1 is out of range [0, 9)")):
        sqe.deform(V, F, [0, 9], np.zeros((2, 2)))
    with pytest.raises(ValueError, match=re.escape("F: index 12 at position 0 is out of range [0, 9)")):
        sqe.SmoothingNorm(V, np.full((1, 3), 12), 0.1)
    with pytest.raises(ValueError, match="NaN or infinite"):
        sqe.deform(V * np.nan, F, [0], [[0, 0]])


def test_library_messages_come_through():
    V, F = planar_grid(2, 2)
    with pytest.raises(ValueError, match=re.escape("unknown energy 'asp'; known energies: asap, larap, arap, poisson")):
        sqe.deform(V, F, [0, 8], V[[0, 8]], energy="asp")
    with pytest.raises(sqe.InvalidArgument, match="beta"):
        sqe.SmoothingNorm(V, F, 1.5)
    with pytest.raises(sqe.InvalidArgument, match="unknown solver|solver"):
        sqe.deform(V, F, [0, 8], V[[0, 8]], solver="nosuch")
    # One handle leaves ASAP's similarities free: the library refuses, naming the component.
    with pytest.raises(sqe.InvalidArgument, match="component"):
        sqe.deform(V, F, [0], V[[0]], energy="asap")
    # parametrize needs a disk: a closed tetrahedron's surface is refused with the library's words.
    with pytest.raises(sqe.MeshError, match="closed"):
        sqe.parametrize(np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]]),
                        np.array([[0, 2, 1], [0, 1, 3], [1, 2, 3], [0, 3, 2]]))


def test_read_errors_name_file_and_line(tmp_path):
    path = tmp_path / "bad.obj"
    path.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
    with pytest.raises(sqe.ParseError, match=re.escape(str(path)) + ":4"):
        sqe.read_mesh(str(path))
    with pytest.raises(sqe.ParseError):
        sqe.read_mesh(str(tmp_path / "missing.obj"))


def test_failed_factorisation_is_a_solver_error():
    V, F = planar_grid(2, 2)
    norm = sqe.SmoothingNorm(V, F, 0.0)
    E = sp.csr_matrix((2 * len(F), len(V)))  # zero energy: E^T W E = 0 is singular
    with pytest.raises(sqe.SolverError, match="factorisation"):
        sqe.QuadraticProblem(E, norm, [0], solver="ldlt")
