"""The program's options that Python takes too, checked against the program on the same input:
beta="auto" (the smallest flip-free beta), beta_normalization, tet meshes in deform(), slim's
tutte start; and their errors."""
import json
import os
import subprocess

import numpy as np
import pytest

import sqe

CLI = os.environ.get("SQE_CLI", "")
needs_cli = pytest.mark.skipif(not CLI or not os.path.exists(CLI), reason="the sqe program was not built (SQE_CLI)")

TURN = "fixed box 0 0 0 1\nmoved box 4 0 4 1 rotate 150 about 4 0.5"


def run(*args):
    subprocess.run([CLI, *map(str, args)], check=True, capture_output=True)


def write_handles(path, vertices, positions):
    with open(path, "w") as f:
        for v, p in zip(vertices, positions):
            f.write(f"{v} " + " ".join(repr(float(x)) for x in p) + "\n")


def bar(tmp_path):
    V, F = sqe.planar_grid(16, 4, 4.0, 1.0)
    sqe.write_mesh(str(tmp_path / "rest.obj"), V, F)
    V, F = sqe.read_mesh(str(tmp_path / "rest.obj"))
    (tmp_path / "handles.txt").write_text(TURN + "\n")
    return V, F


@needs_cli
def test_beta_auto_equals_program(tmp_path):
    V, F = bar(tmp_path)
    handles, targets = sqe.read_handles(str(tmp_path / "handles.txt"), V, F)
    run("deform", tmp_path / "rest.obj", "--handles", tmp_path / "handles.txt", "--energy", "arap", "--beta", "auto",
        "--out", tmp_path / "out.obj", "--report", tmp_path / "report.json")
    program, _ = sqe.read_mesh(str(tmp_path / "out.obj"))
    report = json.loads((tmp_path / "report.json").read_text())

    U, ours = sqe.deform(V, F, handles, targets, energy="arap", beta="auto")
    assert np.array_equal(U, program[:, :2])
    assert ours["flips"] == 0 and sqe.deform(V, F, handles, targets, energy="arap")[1]["flips"] > 0
    assert ours["beta"] == report["beta"] > 0
    search, expected = ours["beta_search"], report["beta_search"]
    for key in ("outcome", "beta", "distortion_metric", "analyses", "factorizations", "beta_max", "tolerance"):
        assert search[key] == expected[key], key
    drop = lambda trials: [{k: v for k, v in t.items() if k != "seconds"} for t in trials]
    assert drop(search["trials"]) == drop(expected["trials"])
    assert search["trials"][0]["beta"] == 0.0 and search["trials"][0]["flips"] > 0


@needs_cli
@pytest.mark.parametrize("normalization", ["scale", "gradient"])
def test_beta_normalization_equals_program(tmp_path, normalization):
    V, F = bar(tmp_path)
    handles, targets = sqe.read_handles(str(tmp_path / "handles.txt"), V, F)
    run("deform", tmp_path / "rest.obj", "--handles", tmp_path / "handles.txt", "--beta", 0.3,
        "--beta-normalization", normalization, "--out", tmp_path / "out.obj", "--report", tmp_path / "report.json")
    program, _ = sqe.read_mesh(str(tmp_path / "out.obj"))
    report = json.loads((tmp_path / "report.json").read_text())
    U, ours = sqe.deform(V, F, handles, targets, beta=0.3, beta_normalization=normalization)
    assert np.array_equal(U, program[:, :2])
    assert ours["beta_normalization"] == report["beta_normalization"] == normalization
    assert ours["E_R"] == report["E_R"]
    paper, _ = sqe.deform(V, F, handles, targets, beta=0.3)
    assert np.abs(paper - U).max() > 1e-6  # the normalisation changes the result


@needs_cli
@pytest.mark.parametrize("energy", ["arap", "asap"])
def test_tet_deform_equals_program(tmp_path, energy):
    V, T = sqe.tet_box(4, 2, 2, 2.0, 1.0, 1.0)
    sqe.write_mesh(str(tmp_path / "rest.mesh"), V, T)
    V, T = sqe.read_mesh(str(tmp_path / "rest.mesh"))
    (tmp_path / "handles.txt").write_text("fixed box 0 0 0 0 1 1\nmoved box 2 0 0 2 1 1 rotate 45 axis 1 0 0 about 2 0.5 0.5\n")
    handles, targets = sqe.read_handles(str(tmp_path / "handles.txt"), V, T)
    run("deform", tmp_path / "rest.mesh", "--handles", tmp_path / "handles.txt", "--energy", energy, "--beta", 0.2,
        "--iterations", 6, "--out", tmp_path / "out.mesh", "--report", tmp_path / "report.json")
    program, _ = sqe.read_mesh(str(tmp_path / "out.mesh"))
    report = json.loads((tmp_path / "report.json").read_text())

    U, ours = sqe.deform(V, T, handles, targets, energy=energy, beta=0.2, iterations=6)
    assert U.shape == V.shape and U.flags["C_CONTIGUOUS"]
    assert np.array_equal(U, program)
    for key in ("E_P", "E_R", "E", "inverted", "tetrahedra", "energy_history", "distortion", "volume_ratio",
                "max_handle_residual", "init"):
        assert ours[key] == report[key], key
    same, _ = sqe.Problem(V, T, handles, targets, energy=energy, beta=0.2, iterations=6).solve()
    assert np.array_equal(same, U)


@needs_cli
def test_slim_tutte_start_equals_program(tmp_path):
    V, F = sqe.curved_patch(6, 0.6)
    sqe.write_mesh(str(tmp_path / "patch.obj"), V, F)
    V, F = sqe.read_mesh(str(tmp_path / "patch.obj"))
    run("parametrize", tmp_path / "patch.obj", "--method", "slim", "--tutte", "cotan", "--iterations", 5,
        "--out", tmp_path / "uv.obj", "--report", tmp_path / "report.json")
    program_uv = sqe.read_mesh(str(tmp_path / "uv.obj")).uv
    uv, ours = sqe.parametrize(V, F, method="slim", tutte="cotan", iterations=5)
    assert np.array_equal(uv, program_uv)
    assert ours["tutte"] == "cotan" and ours["flips"] == 0
    uniform, _ = sqe.parametrize(V, F, method="slim", iterations=5)
    assert np.abs(uniform - uv).max() > 1e-6


def test_parametrize_beta_auto_is_flip_free():
    V, F = sqe.curved_patch(6, 0.6)
    uv, report = sqe.parametrize(V, F, method="arap", beta="auto")
    assert report["flips"] == 0 and report["beta"] == report["beta_search"]["beta"]
    assert report["beta_search"]["outcome"] == "flip-free"


def test_bad_beta_options_are_refused():
    V, F = sqe.planar_grid(4, 2, 2.0, 1.0)
    handles, targets = [0, 4], V[[0, 4]] + [[0, 0], [0, 1]]
    with pytest.raises(sqe.InvalidArgument, match='beta must be a number in \\[0, 1\\) or "auto", got "big"'):
        sqe.deform(V, F, handles, targets, beta="big")
    with pytest.raises(sqe.InvalidArgument, match="apply only with beta=\"auto\""):
        sqe.deform(V, F, handles, targets, beta_max=0.5)
    with pytest.raises(sqe.InvalidArgument, match="beta_max"):
        sqe.deform(V, F, handles, targets, beta="auto", beta_max=1.5)
    with pytest.raises(sqe.InvalidArgument, match="unknown beta normalization 'area'|unknown .*'area'"):
        sqe.deform(V, F, handles, targets, beta_normalization="area")
    with pytest.raises(sqe.InvalidArgument, match="scale_invariant=True means"):
        sqe.deform(V, F, handles, targets, scale_invariant=True, beta_normalization="gradient")
    W, T = sqe.tet_box(2, 1, 1, 1.0, 1.0, 1.0)
    with pytest.raises(sqe.InvalidArgument, match="not tet meshes"):
        sqe.deform(W, T, [0, 1], W[[0, 1]], beta="auto")
    with pytest.raises(sqe.InvalidArgument, match="does not apply to method=\"slim\""):
        sqe.parametrize(*sqe.curved_patch(4, 0.5), method="slim", beta="auto")
