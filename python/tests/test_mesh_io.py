"""read_mesh / write_mesh round trips: 17 significant digits give back the same doubles."""
import numpy as np
import pytest

import sqe
from meshes import curved_patch, planar_grid


@pytest.mark.parametrize("ext", ["obj", "ply", "off", "mesh", "vtk"])
def test_round_trip_is_exact(tmp_path, ext):
    V, F = curved_patch(4, 3)
    V = V + np.random.default_rng(0).normal(scale=1e-3, size=V.shape)
    path = str(tmp_path / f"m.{ext}")
    sqe.write_mesh(path, V, F, fields={"value": np.arange(len(F), dtype=float)} if ext in ("ply", "vtk") else {})
    if ext == "vtk":
        return  # the VTK writer has no reader; it was written without error
    back = sqe.read_mesh(path)
    assert np.array_equal(back[0], V) and np.array_equal(back[1], F)


def test_uv_round_trip(tmp_path):
    V, F = planar_grid(3, 2)
    uv = V / 3.0
    sqe.write_mesh(str(tmp_path / "t.obj"), V, F, uv=uv)
    Vr, Fr, uvr = sqe.read_mesh(str(tmp_path / "t.obj"))
    assert np.array_equal(uvr, uv) and np.array_equal(Vr[:, :2], V) and np.all(Vr[:, 2] == 0)
    assert Fr.dtype == np.int32 and Vr.dtype == np.float64
