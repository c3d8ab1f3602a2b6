"""sqe.read_handles / sqe.select: the handle-file reader and region grammar of the program
(docs/handles.md), checked against `sqe select`'s output, against the selection computed here
from the coordinates, and through deform() against `sqe deform --handles FILE`."""
import json
import os
import subprocess

import numpy as np
import pytest

import sqe

CLI = os.environ.get("SQE_CLI", "")
needs_cli = pytest.mark.skipif(not CLI or not os.path.exists(CLI), reason="the sqe program was not built (SQE_CLI)")


def run(*args):
    subprocess.run([CLI, *map(str, args)], check=True, capture_output=True)


def read_explicit(path):
    rows = [line.split() for line in open(path) if line.strip() and not line.startswith("#")]
    return np.array([int(r[0]) for r in rows]), np.array([[float(x) for x in r[1:]] for r in rows])


def grid(tmp_path):
    V, F = sqe.planar_grid(8, 4, 4.0, 2.0)
    sqe.write_mesh(str(tmp_path / "rest.obj"), V, F)
    return sqe.read_mesh(str(tmp_path / "rest.obj"))


def test_a_box_selects_the_vertices_inside_it(tmp_path):
    V, F = grid(tmp_path)  # (N, 3) with z = 0: planar
    vertices, positions = sqe.select(V, F, "fixed box 0 0 0.5 2")
    assert vertices.dtype == np.int64 and positions.flags["C_CONTIGUOUS"]
    assert np.array_equal(vertices, np.flatnonzero(V[:, 0] <= 0.5))
    assert np.array_equal(positions, V[vertices, :2])
    # A quarter turn about (4, 1) is exact: (x, y) -> (4 - (y - 1), 1 + (x - 4)).
    vertices, positions = sqe.select(V, F, "moved box 4 0 4 2 rotate 90 about 4 1")
    x, y = V[vertices, 0], V[vertices, 1]
    assert np.array_equal(positions, np.column_stack([4 - (y - 1), 1 + (x - 4)]))


@needs_cli
@pytest.mark.parametrize("spec", ["fixed boundary", "moved sphere 2 1 0.8 translate 0.5 -0.25",
                                  "roi box 1 0 3 2"])
def test_select_equals_the_program(tmp_path, spec):
    V, F = grid(tmp_path)
    run("select", tmp_path / "rest.obj", *spec.split(), "--out", tmp_path / "out.txt")
    expected_vertices, expected_positions = read_explicit(tmp_path / "out.txt")
    vertices, positions = sqe.select(V, F, spec)
    assert np.array_equal(vertices, expected_vertices)
    assert np.abs(positions - expected_positions).max() < 1e-12 * 4


@needs_cli
def test_a_handle_file_reads_as_the_program_reads_it(tmp_path):
    V, F = grid(tmp_path)
    (tmp_path / "handles.txt").write_text(
        "# the left end stays, the right end turns by 30 degrees about (4, 1)\n"
        "fixed box 0 0 0 2\nmoved box 4 0 4 2 rotate 30 about 4 1\n22 2.25 1.5\n")
    vertices, positions = sqe.read_handles(str(tmp_path / "handles.txt"), V, F)
    assert vertices[-1] == 22 and np.array_equal(positions[-1], [2.25, 1.5])
    run("deform", tmp_path / "rest.obj", "--handles", tmp_path / "handles.txt", "--energy", "arap", "--beta", 0.2,
        "--out", tmp_path / "out.obj", "--report", tmp_path / "report.json")
    program, _ = sqe.read_mesh(str(tmp_path / "out.obj"))
    report = json.loads((tmp_path / "report.json").read_text())
    U, ours = sqe.deform(V, F, vertices, positions, energy="arap", beta=0.2)
    assert np.array_equal(U, program[:, :2])
    assert ours["E"] == report["E"]


def test_tets_and_surface_pins(tmp_path):
    V, T = sqe.tet_box(2, 2, 2, 1.0, 1.0, 1.0)
    vertices, positions = sqe.select(V, T, "fixed boundary")
    interior = np.flatnonzero(np.all((V > 0) & (V < 1), axis=1))
    assert np.array_equal(np.sort(np.concatenate([vertices, interior])), np.arange(len(V)))
    assert positions.shape == (len(vertices), 3)
    S, F = sqe.curved_patch(4, 0.5)
    (tmp_path / "pins.txt").write_text("0 0 0\n4 1 0\n")
    pins, uv = sqe.read_handles(str(tmp_path / "pins.txt"), S, F, dimension=2)
    assert np.array_equal(pins, [0, 4]) and np.array_equal(uv, [[0, 0], [1, 0]])


def test_bad_specs_name_the_problem(tmp_path):
    V, F = grid(tmp_path)
    with pytest.raises(sqe.ParseError, match=r"SPEC 'fixed box 9 9 10 10':1: region 'box 9 9 10 10' selects no vertex"):
        sqe.select(V, F, "fixed box 9 9 10 10")
    with pytest.raises(sqe.ParseError, match="box needs 4 numbers"):
        sqe.select(V, F, "fixed box 0 0 0 1 1 1")
    with pytest.raises(sqe.ParseError, match="conflicting constraints: vertex 0"):
        sqe.select(V, F, "fixed boundary\n0 1 1")
    (tmp_path / "h.txt").write_text("3 1 1\n99 0 0\n")
    with pytest.raises(sqe.ParseError, match="h.txt:2"):
        sqe.read_handles(str(tmp_path / "h.txt"), V, F)
    with pytest.raises(sqe.InvalidArgument, match="dimension must be 2 or 3"):
        sqe.select(V, F, "fixed boundary", dimension=4)
