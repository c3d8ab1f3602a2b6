"""sqe.flow: the program's `sqe flow` on arrays (the same doubles), keyframes as arrays or a path
file, an exact case (a translation is a Killing field: AKAP moves the mesh rigidly), progress,
stopping, Ctrl-C and the errors."""
import json
import os
import signal
import subprocess
import threading

import numpy as np
import pytest

import sqe

CLI = os.environ.get("SQE_CLI", "")
needs_cli = pytest.mark.skipif(not CLI or not os.path.exists(CLI), reason="the sqe program was not built (SQE_CLI)")


def bar(tmp_path):
    """A 4 x 1 planar bar read back from OBJ (the program's doubles); the left end stays, the right
    end goes up and in at s = 1/2, then further up at s = 1."""
    V, F = sqe.planar_grid(12, 3, 4.0, 1.0)
    sqe.write_mesh(str(tmp_path / "rest.obj"), V, F)
    V, F = sqe.read_mesh(str(tmp_path / "rest.obj"))
    left = np.flatnonzero(V[:, 0] == 0.0)
    right = np.flatnonzero(V[:, 0] == 4.0)
    handles = np.concatenate([left, right])
    half = np.vstack([V[left, :2], V[right, :2] + [-0.5, 1.0]])
    end = np.vstack([V[left, :2], V[right, :2] + [-1.0, 2.5]])
    return V, F, handles, np.stack([half, end]), np.array([0.5, 1.0])


def write_paths(path, handles, times, targets):
    with open(path, "w") as f:
        for k, t in enumerate(times):
            for h, v in enumerate(handles):
                f.write(f"{t!r} {v} " + " ".join(repr(float(x)) for x in targets[k, h]) + "\n")


def run(*args):
    subprocess.run([CLI, *map(str, args)], check=True, capture_output=True)


@needs_cli
@pytest.mark.parametrize("integrator,beta", [("rk4", 0.0), ("euler", 0.3)])
def test_planar_flow_equals_program(tmp_path, integrator, beta):
    V, F, handles, targets, times = bar(tmp_path)
    write_paths(tmp_path / "paths.txt", handles, times, targets)
    run("flow", tmp_path / "rest.obj", "--paths", tmp_path / "paths.txt", "--out-dir", tmp_path / "out",
        "--steps", 6, "--integrator", integrator, "--beta", beta)
    program, _ = sqe.read_mesh(str(tmp_path / "out" / "final.obj"))
    report = json.loads((tmp_path / "out" / "report.json").read_text())

    U, ours = sqe.flow(V, F, handles, targets, times=times, steps=6, integrator=integrator, beta=beta)
    assert U.shape == (V.shape[0], 2) and U.flags["C_CONTIGUOUS"]
    assert np.array_equal(U, program[:, :2]), np.abs(U - program[:, :2]).max()
    assert np.abs(U - V[:, :2]).max() > 1.0  # a real deformation
    for key in ("flips", "analyses", "factorizations", "max_handle_error", "isometric", "handles", "steps"):
        assert ours[key] == report[key], key
    assert [s["E"] for s in ours["per_step"]] == [s["E"] for s in report["per_step"]]
    assert [s["isometric"] for s in ours["per_step"]] == [s["isometric"] for s in report["per_step"]]
    assert ours["stopped"] is False

    # The same keyframes from the path file: the same doubles.
    W, _ = sqe.flow(V, F, paths=str(tmp_path / "paths.txt"), steps=6, integrator=integrator, beta=beta)
    assert np.array_equal(W, U)


@needs_cli
def test_tet_flow_equals_program(tmp_path):
    V, T = sqe.tet_box(3, 2, 2, 1.5, 1.0, 1.0)
    sqe.write_mesh(str(tmp_path / "rest.mesh"), V, T)
    V, T = sqe.read_mesh(str(tmp_path / "rest.mesh"))
    handles, targets = sqe.select(V, T, "fixed box 0 0 0 0 1 1\nmoved box 1.5 0 0 1.5 1 1 rotate 60 axis 1 0 0 about 1.5 0.5 0.5")
    assert len(handles) == 2 * 3 * 3
    write_paths(tmp_path / "paths.txt", handles, [1.0], targets[None])
    run("flow", tmp_path / "rest.mesh", "--paths", tmp_path / "paths.txt", "--out-dir", tmp_path / "out", "--steps", 4,
        "--beta", 0.2)
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    U, ours = sqe.flow(V, T, handles, targets, steps=4, beta=0.2)
    assert U.shape == V.shape and ours["element_type"] == "tetrahedra"
    for key in ("flips", "factorizations", "max_handle_error", "isometric"):
        assert ours[key] == report[key], key
    assert [s["E"] for s in ours["per_step"]] == [s["E"] for s in report["per_step"]]
    assert np.abs(U[handles] - targets).max() == 0.0  # handles end exactly on their paths


def test_a_translation_moves_the_mesh_rigidly(tmp_path):
    V, F = sqe.planar_grid(6, 4, 3.0, 2.0)
    handles = np.array([0, 6, 30, 34])
    shift = np.array([0.75, -1.25])
    U, report = sqe.flow(V, F, handles, V[handles] + shift, steps=3, beta=0.4)
    assert np.abs(U - (V + shift)).max() < 1e-12
    assert report["flips"] == 0 and abs(report["isometric"]["max"] - 1.0) < 1e-12


def test_frames_are_the_programs_steps():
    V, F = sqe.planar_grid(6, 2, 3.0, 1.0)
    handles = np.array([0, 7, 14, 6, 13, 20])
    targets = V[handles] + np.array([[0, 0]] * 3 + [[0, 1.0]] * 3)
    U, report = sqe.flow(V, F, handles, targets, steps=10, frames=3)
    assert [f["step"] for f in report["frames"]] == [4, 7, 10]
    assert [f["time"] for f in report["frames"]] == [0.4, 0.7, 1.0]
    assert np.array_equal(report["frames"][-1]["positions"], U)
    assert np.array_equal(report["frames"][-1]["isometric"], report["element_isometric"])
    assert sqe.flow(V, F, handles, targets, steps=10)[1]["frames"] == []


def test_progress_stops_the_flow():
    V, F = sqe.planar_grid(6, 2, 3.0, 1.0)
    handles = np.array([0, 7, 14, 6, 13, 20])
    targets = V[handles] + np.array([[0, 0]] * 3 + [[-0.5, 1.5]] * 3)
    heard = []

    def progress(info):
        heard.append((info["stage"], info["step"], info["steps"]))
        return info["step"] < 3

    U, report = sqe.flow(V, F, handles, targets, steps=8, progress=progress)
    assert heard == [("flow", k, 8) for k in range(4)]
    assert report["stopped"] is True and len(report["per_step"]) == 3
    # The state after 3 of 8 steps: the handles are where their paths are at s = 3/8.
    rest = V[handles]
    assert np.abs(U[handles] - (rest + 3 / 8 * (targets - rest))).max() < 1e-12

    def fails(info):
        if info["step"] == 2:
            raise RuntimeError("from progress")

    with pytest.raises(RuntimeError, match="from progress"):
        sqe.flow(V, F, handles, targets, steps=8, progress=fails)


def test_ctrl_c_stops_between_steps():
    V, F = sqe.planar_grid(8, 4, 4.0, 2.0)
    handles = np.array([0, 9, 18, 27, 36, 8, 17, 26, 35, 44])
    targets = V[handles] + np.array([[0, 0]] * 5 + [[-1.0, 2.0]] * 5)
    started = threading.Event()
    heard = []

    def progress(info):
        heard.append(info["step"])
        started.set()

    def interrupt():
        started.wait(10)
        os.kill(os.getpid(), signal.SIGINT)

    thread = threading.Thread(target=interrupt)
    thread.start()
    with pytest.raises(KeyboardInterrupt):
        sqe.flow(V, F, handles, targets, steps=2000, progress=progress)
    thread.join()
    assert len(heard) < 2000


def test_bad_flows_are_refused(tmp_path):
    V, F = sqe.planar_grid(4, 2, 2.0, 1.0)
    handles = np.array([0, 4])
    targets = V[handles]
    with pytest.raises(sqe.MeshError, match="not a surface in 3D"):
        S = np.column_stack([V, V[:, 0] ** 2])
        sqe.flow(S, F, handles, np.column_stack([targets, [0, 4]]))
    with pytest.raises(sqe.InvalidArgument, match="not both"):
        sqe.flow(V, F, handles, targets, paths=str(tmp_path / "p.txt"))
    with pytest.raises(sqe.InvalidArgument, match="increase strictly"):
        sqe.flow(V, F, handles, np.stack([targets, targets]), times=[0.5, 0.5])
    with pytest.raises(sqe.InvalidArgument, match=r"shape \(K, H, 2\) with K = len\(times\) = 2, H = 2, got \(2, 2\)"):
        sqe.flow(V, F, handles, targets, times=[0.5, 1.0])
    with pytest.raises(sqe.InvalidArgument, match="twice"):
        sqe.flow(V, F, [0, 0], np.vstack([targets[0], targets[0]]))
    with pytest.raises(sqe.InvalidArgument, match="unknown integrator 'rk2'"):
        sqe.flow(V, F, handles, targets, integrator="rk2")
    with pytest.raises(sqe.InvalidArgument, match="beta_normalization"):
        sqe.flow(V, F, handles, targets, beta_normalization="gradient", scale_invariant=True)
    (tmp_path / "bad.txt").write_text("0.5 99 0 0\n")
    with pytest.raises(sqe.ParseError, match="bad.txt:1"):
        sqe.flow(V, F, paths=str(tmp_path / "bad.txt"))
