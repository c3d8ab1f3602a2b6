"""sqe.render / render_panels / write_gltf: the program's figures and glTF from arrays. Checked
independently of the drawing code: the PNG header's size against the program's figure of the
same panels, the SVG's fills against viridis at the ends of the scale, the glTF's JSON chunk
against the mesh (one vertex per triangle corner, the bounding box)."""
import json
import os
import re
import struct
import subprocess

import numpy as np
import pytest

import sqe

pytestmark = pytest.mark.skipif(not hasattr(sqe, "render"), reason="built without sqe::render (Cairo)")
CLI = os.environ.get("SQE_CLI", "")


def png_size(path):
    data = open(path, "rb").read(24)
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    return struct.unpack(">II", data[16:24])


def glb_json(path):
    data = open(path, "rb").read()
    magic, version, length = struct.unpack("<4sII", data[:12])
    assert magic == b"glTF" and version == 2 and length == len(data)
    chunk, kind = struct.unpack("<I4s", data[12:20])
    assert kind == b"JSON"
    return json.loads(data[20:20 + chunk])


@pytest.mark.skipif(not CLI or not os.path.exists(CLI), reason="the sqe program was not built (SQE_CLI)")
def test_png_has_the_programs_size(tmp_path):
    V, F = sqe.planar_grid(6, 3, 3.0, 1.5)
    sqe.write_mesh(str(tmp_path / "rest.obj"), V, F)
    subprocess.run([CLI, "render", str(tmp_path / "cli.png"), str(tmp_path / "rest.obj"), str(tmp_path / "rest.obj"),
                    "--rest", str(tmp_path / "rest.obj")], check=True, capture_output=True)
    panel = dict(V=V, F=F, values=np.linspace(0, 1, len(F)))
    sqe.render_panels(tmp_path / "ours.png", [panel, dict(panel, title="second")])
    assert png_size(tmp_path / "ours.png") == png_size(tmp_path / "cli.png")
    sqe.render(tmp_path / "wide.png", V, F, width=300, height=200)
    w, h = png_size(tmp_path / "wide.png")
    assert h == 200 and w > 300  # the panel and the colour bar


def test_svg_colours_are_viridis_of_the_values(tmp_path):
    V, F = sqe.planar_grid(4, 2, 2.0, 1.0)
    values = np.arange(len(F), dtype=float)
    sqe.render(tmp_path / "f.svg", V, F, values=values, low=0.0, high=float(len(F) - 1), title="ramp")
    fills = set(re.findall(r"fill:rgb\(([^)]*)\)", (tmp_path / "f.svg").read_text()))
    percent = lambda c: ",".join(f"{100 * x:g}%" for x in c)

    def has(colour):
        return any(np.allclose([float(x.rstrip("%")) for x in f.split(",")], [100 * c for c in colour], atol=1e-3)
                   for f in fills)

    assert has((0.267004, 0.004874, 0.329415)), percent((0.267004, 0.004874, 0.329415))  # viridis(0)
    assert has((0.993248, 0.906157, 0.143936))  # viridis(1)
    sqe.render(tmp_path / "grey.svg", V, F)
    assert not any("99.3248%" in f for f in re.findall(r"fill:rgb\(([^)]*)\)", (tmp_path / "grey.svg").read_text()))


def test_gltf_of_triangles_and_tets(tmp_path):
    V, F = sqe.curved_patch(4, 0.5)
    sqe.write_gltf(tmp_path / "s.glb", V, F, values=np.arange(len(F), dtype=float))
    doc = glb_json(tmp_path / "s.glb")
    position = doc["accessors"][doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"]]
    assert position["count"] == len(V)  # indexed: each vertex once
    indices = doc["accessors"][doc["meshes"][0]["primitives"][0]["indices"]]
    assert indices["count"] == 3 * len(F)
    assert np.allclose(position["min"], V.min(axis=0), atol=1e-6) and np.allclose(position["max"], V.max(axis=0), atol=1e-6)
    W, T = sqe.tet_box(2, 1, 1)
    sqe.write_gltf(tmp_path / "t.glb", W, T, values=np.ones(len(T)))
    doc = glb_json(tmp_path / "t.glb")
    boundary_triangles = 4 * (2 * 1 + 1 * 1 + 2 * 1)  # two per boundary square of the 2 x 1 x 1 box
    primitive = doc["meshes"][0]["primitives"][0]
    assert doc["accessors"][primitive["attributes"]["POSITION"]]["count"] == len(W)  # every vertex is on the boundary
    assert doc["accessors"][primitive["indices"]]["count"] == 3 * boundary_triangles


def test_bad_figures_are_refused(tmp_path):
    V, F = sqe.planar_grid(2, 2)
    with pytest.raises(sqe.InvalidArgument, match="png|svg"):
        sqe.render(tmp_path / "f.jpg", V, F)
    with pytest.raises(sqe.InvalidArgument, match=r"values must be a real array of shape \(T,\) with T = 8"):
        sqe.render(tmp_path / "f.png", V, F, values=np.ones(3))
    with pytest.raises(sqe.InvalidArgument, match="unknown key 'colour'"):
        sqe.render_panels(tmp_path / "f.png", [dict(V=V, F=F, colour=1)])
    with pytest.raises(sqe.InvalidArgument, match="view must be"):
        sqe.render(tmp_path / "f.png", V, F, view="top")
    with pytest.raises(sqe.InvalidArgument, match="glb"):
        sqe.write_gltf(tmp_path / "f.gltf", V, F)
    assert not any(tmp_path.iterdir())  # nothing half-written
