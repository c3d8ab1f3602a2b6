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
    read = sqe.read_mesh(str(tmp_path / "t.obj"))
    Vr, Fr = read  # one type whatever the file holds: V, F unpack, uv is an attribute
    uvr = read.uv
    assert np.array_equal(uvr, uv) and np.array_equal(Vr[:, :2], V) and np.all(Vr[:, 2] == 0)
    assert Fr.dtype == np.int64 and Vr.dtype == np.float64
    assert all(a.flags["C_CONTIGUOUS"] for a in (Vr, Fr, uvr))
    assert read.element_type == "triangles" and sqe.read_mesh(str(tmp_path / "t.obj")).uv is not None


def test_one_result_type_for_every_file(tmp_path):
    V, T = sqe.tet_box(2, 1, 1)
    sqe.write_mesh(tmp_path / "box.mesh", V, T)  # os.PathLike paths too
    read = sqe.read_mesh(tmp_path / "box.mesh")
    assert type(read) is sqe.MeshData and read.element_type == "tetrahedra" and read.uv is None
    assert np.array_equal(read.V, V) and np.array_equal(read.F, T) and read.F.dtype == np.int64
    assert len(read) == 2 and np.array_equal(read[1], T)
    with pytest.raises(IndexError, match="uv is read_mesh"):
        read[2]
    Vp, Fp = sqe.planar_grid(2, 2)
    sqe.write_mesh(tmp_path / "p.obj", Vp, Fp)
    plain = sqe.read_mesh(tmp_path / "p.obj")
    assert type(plain) is sqe.MeshData and plain.uv is None and "triangles" in repr(plain)


def test_int32_input_and_int64_output_agree():
    V, F = sqe.planar_grid(4, 2)
    assert F.dtype == np.int64 and V.flags["C_CONTIGUOUS"] and F.flags["C_CONTIGUOUS"]
    handles, targets = [0, 4], V[[0, 4]] + [[0, 0], [0, 1]]
    a, _ = sqe.deform(V, F, handles, targets)
    b, _ = sqe.deform(np.asfortranarray(V), F.astype(np.int32), np.array(handles, dtype=np.int32), targets)
    assert np.array_equal(a, b) and a.flags["C_CONTIGUOUS"]
