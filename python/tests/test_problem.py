"""sqe.Problem: a deformation kept between calls gives what sqe.deform gives for the state of the
moment (targets moved, beta changed, handles added and removed), on tets too; its progress
callback sees every step and stops the solve; an exception raised in it reaches the caller."""
import numpy as np
import pytest

import sqe
from meshes import curved_patch, planar_grid


def planar():
    V, F = planar_grid(10, 8, 3.0, 2.0)
    handles = np.array([0, 10, 98])
    targets = V[handles, :2] + np.array([[0.0, 0.0], [0.3, 0.1], [-0.2, 0.4]])
    return V, F, handles, targets


def test_targets_beta_and_handle_edits_match_deform():
    V, F, handles, targets = planar()
    p = sqe.Problem(V, F, handles, targets, energy="asap", beta=0.2, solver="cholmod")
    U, report = p.solve()
    expected, _ = sqe.deform(V, F, handles, targets, energy="asap", beta=0.2, solver="cholmod")
    assert np.abs(U - expected).max() < 1e-12 * np.abs(expected).max()
    assert report["mesh_kind"] == "planar" and report["stopped"] is False

    moved = targets + 0.1
    p.set_targets(moved)
    p.set_beta(0.4)
    p.add_handles([44], V[[44], :2] + 0.2)
    p.remove_handles([10])
    assert list(p.handles) == [0, 98, 44]
    U, report = p.solve()
    expected, _ = sqe.deform(V, F, p.handles, p.targets, energy="asap", beta=0.4, solver="cholmod")
    assert np.abs(U - expected).max() < 1e-9 * np.abs(expected).max()
    assert p.analyses == 1  # beta 0.2 -> 0.4 kept the analysis
    assert p.factorizations == 2  # construction, the new beta; the edits refactorised nothing


def test_tets_solve_like_a_fresh_problem():
    V, T = sqe.tet_box(3, 3, 3)
    bottom = np.flatnonzero(V[:, 2] < 1e-9)
    top = np.flatnonzero(V[:, 2] > 1 - 1e-9)
    handles = np.concatenate([bottom, top[:2]])
    targets = V[handles].copy()
    targets[len(bottom):, 0] += 0.3
    p = sqe.Problem(V, T, handles, targets, beta=0.1, iterations=4)
    assert p.mesh_kind == "tet" and p.energy == "arap"
    U, _ = p.solve()
    q = sqe.Problem(V, T, handles, targets, beta=0.1, iterations=4)
    p.set_beta(0.3)
    q2 = sqe.Problem(V, T, handles, targets, beta=0.3, iterations=4)
    U3, _ = p.solve()
    expected, _ = q2.solve()
    assert np.abs(U3 - expected).max() < 1e-9
    assert np.abs(U - q.solve()[0]).max() == 0.0  # the same bits for the same problem


def test_progress_sees_steps_and_stops():
    V, F, handles, targets = planar()
    p = sqe.Problem(V, F, handles, targets, energy="arap", beta=0.3, iterations=30)
    heard = []

    def progress(info):
        heard.append(info)
        return info["step"] < 4

    U, report = p.solve(progress=progress)
    assert report["stopped"] is True
    assert report["iterations"] == 4
    assert [h["step"] for h in heard] == [0, 0, 1, 2, 3, 4]
    assert heard[1]["stage"] == "arap global step" and heard[1]["steps"] == 30
    expected, _ = sqe.deform(V, F, handles, targets, energy="arap", beta=0.3, iterations=4)
    assert np.abs(U - expected).max() < 1e-12 * np.abs(expected).max()


def test_an_exception_in_progress_reaches_the_caller():
    V, F, handles, targets = planar()
    p = sqe.Problem(V, F, handles, targets, energy="arap", iterations=30)

    def progress(info):
        if info["step"] == 2:
            raise KeyboardInterrupt
        return True

    with pytest.raises(KeyboardInterrupt):
        p.solve(progress=progress)
    U, report = p.solve()  # the problem is still usable
    assert report["iterations"] == 30


def test_bad_edits_are_refused():
    V, F, handles, targets = planar()
    p = sqe.Problem(V, F, handles, targets)
    with pytest.raises(sqe.InvalidArgument, match="is hard already"):
        p.add_handles([0], V[[0], :2])
    with pytest.raises(sqe.InvalidArgument, match="not hard"):
        p.remove_handles([5])
    with pytest.raises(sqe.InvalidArgument):
        p.set_targets(np.zeros((2, 2)))
    with pytest.raises(sqe.InvalidArgument):
        p.set_beta(1.0)
    assert list(p.handles) == [0, 10, 98]
