"""sqe.deform / sqe.parametrize give the `sqe` program's doubles bit for bit on the same input.

The program writes coordinates with 17 significant digits, so reading its OBJ back gives its
doubles exactly; its JSON report prints doubles in round-trip form too."""
import json
import os
import subprocess

import numpy as np
import pytest

import sqe
from meshes import curved_patch, planar_grid

CLI = os.environ.get("SQE_CLI", "")
pytestmark = pytest.mark.skipif(not CLI or not os.path.exists(CLI), reason="the sqe program was not built (SQE_CLI)")


def write_handles(path, vertices, positions):
    with open(path, "w") as f:
        for v, p in zip(vertices, positions):
            f.write(f"{v} " + " ".join(repr(float(x)) for x in p) + "\n")


def run(*args):
    subprocess.run([CLI, *map(str, args)], check=True, capture_output=True)


def planar_case(tmp_path):
    V, F = planar_grid(8, 5, 4.0, 2.5)
    sqe.write_mesh(str(tmp_path / "rest.obj"), V, F)
    V, F = sqe.read_mesh(str(tmp_path / "rest.obj"))  # the doubles the program reads
    left = np.flatnonzero(V[:, 0] == 0.0)
    right = np.flatnonzero(V[:, 0] == 4.0)
    handles = np.concatenate([left, right])
    targets = np.vstack([V[left, :2], V[right, :2] @ np.array([[0.8, 0.6], [-0.6, 0.8]]) + [0.5, 1.0]])
    write_handles(tmp_path / "handles.txt", handles, targets)
    return V, F, handles, targets


@pytest.mark.parametrize("energy,beta", [("asap", 0.0), ("larap", 0.3), ("arap", 0.2), ("poisson", 0.1)])
def test_planar_deform_equals_program(tmp_path, energy, beta):
    V, F, handles, targets = planar_case(tmp_path)
    run("deform", tmp_path / "rest.obj", "--handles", tmp_path / "handles.txt", "--energy", energy,
        "--beta", beta, "--out", tmp_path / "out.obj", "--report", tmp_path / "report.json")
    program, _ = sqe.read_mesh(str(tmp_path / "out.obj"))
    report = json.loads((tmp_path / "report.json").read_text())

    U, ours = sqe.deform(V, F, handles, targets, energy=energy, beta=beta)
    assert U.shape == (V.shape[0], 2)
    assert np.array_equal(U, program[:, :2]), np.abs(U - program[:, :2]).max()
    assert np.all(program[:, 2] == 0.0)
    assert np.abs(U - V[:, :2]).max() > 0.3  # the right end turned and moved: a real deformation
    for key in ("E_P", "E_R", "E", "flips", "iterations", "converged", "solver", "factorizations"):
        assert ours[key] == report[key], key
    assert ours["energy_history"] == report["energy_history"]
    assert ours["distortion"]["conformal"]["max"] == report["distortion"]["conformal"]["max"]


@pytest.mark.parametrize("local_step", ["independent", "coupled"])
def test_local_step_equals_program(tmp_path, local_step):
    V, F, handles, targets = planar_case(tmp_path)
    run("deform", tmp_path / "rest.obj", "--handles", tmp_path / "handles.txt", "--energy", "arap", "--beta", 0.4,
        "--iterations", 12, "--local-step", local_step, "--out", tmp_path / "out.obj", "--report", tmp_path / "report.json")
    program, _ = sqe.read_mesh(str(tmp_path / "out.obj"))
    report = json.loads((tmp_path / "report.json").read_text())
    U, ours = sqe.deform(V, F, handles, targets, energy="arap", beta=0.4, iterations=12, local_step=local_step)
    assert np.array_equal(U, program[:, :2])
    for key in ("local_step", "best_step", "last_step", "increases", "fitted_objective", "energy_history"):
        assert ours[key] == report[key], key
    assert ours["local_step"] == local_step
    if local_step == "coupled":
        history = ours["energy_history"]
        assert all(b <= a * (1 + 1e-12) for a, b in zip(history, history[1:]))
    with pytest.raises(sqe.InvalidArgument, match="unknown local step 'smooth'"):
        sqe.deform(V, F, handles, targets, energy="arap", local_step="smooth")


def test_surface_arap_equals_program(tmp_path):
    V, F = curved_patch(6, 6)
    sqe.write_mesh(str(tmp_path / "patch.obj"), V, F)
    V, F = sqe.read_mesh(str(tmp_path / "patch.obj"))
    handles = np.flatnonzero((V[:, 0] == -1.0) | (V[:, 0] == 1.0))
    targets = V[handles] + np.where(V[handles, :1] > 0, [0.0, 0.0, 0.5], [0.0, 0.0, 0.0])
    write_handles(tmp_path / "handles.txt", handles, targets)
    run("deform", tmp_path / "patch.obj", "--handles", tmp_path / "handles.txt", "--energy", "arap", "--beta", 0.2,
        "--iterations", 5, "--out", tmp_path / "out.obj", "--report", tmp_path / "report.json")
    program, _ = sqe.read_mesh(str(tmp_path / "out.obj"))
    report = json.loads((tmp_path / "report.json").read_text())

    U, ours = sqe.deform(V, F, handles, targets, energy="arap", beta=0.2, iterations=5)
    assert ours["surface"] and ours["iterations"] == 5
    assert np.array_equal(U, program)
    assert ours["E_P"] == report["E_P"] and ours["E_R"] == report["E_R"]
    # The handles moved: the result is not the rest pose.
    assert np.abs(U - V).max() > 0.3


def test_closed_surface_arap_equals_program(tmp_path):
    V, F = sqe.uv_sphere(8, 12)
    sqe.write_mesh(str(tmp_path / "sphere.obj"), V, F)
    V, F = sqe.read_mesh(str(tmp_path / "sphere.obj"))
    top, bottom, side = np.argmax(V[:, 2]), np.argmin(V[:, 2]), np.argmax(V[:, 0])
    handles = np.array([bottom, side, top])
    targets = np.array([V[bottom], V[side], V[top] + [0.3, 0.0, 0.4]])
    write_handles(tmp_path / "handles.txt", handles, targets)
    run("deform", tmp_path / "sphere.obj", "--handles", tmp_path / "handles.txt", "--energy", "arap", "--beta", 0.1,
        "--out", tmp_path / "out.obj")
    program, _ = sqe.read_mesh(str(tmp_path / "out.obj"))
    U, report = sqe.deform(V, F, handles, targets, energy="arap", beta=0.1)
    assert np.array_equal(U, program)
    np.testing.assert_allclose(U[handles], targets, atol=1e-12)


@pytest.mark.parametrize("method", ["lscm", "arap"])
def test_parametrize_equals_program(tmp_path, method):
    V, F = curved_patch(5, 7)
    sqe.write_mesh(str(tmp_path / "patch.obj"), V, F)
    V, F = sqe.read_mesh(str(tmp_path / "patch.obj"))
    run("parametrize", tmp_path / "patch.obj", "--method", method, "--beta", 0.1, "--out", tmp_path / "uv.obj",
        "--report", tmp_path / "report.json")
    program_uv = sqe.read_mesh(str(tmp_path / "uv.obj")).uv
    report = json.loads((tmp_path / "report.json").read_text())

    uv, ours = sqe.parametrize(V, F, method=method, beta=0.1)
    assert np.array_equal(uv, program_uv)
    assert ours["pins"].dtype == np.int64 and list(ours["pins"]) == report["pins"]
    assert ours["flips"] == report["flips"] == 0
