#!/usr/bin/env python3
"""Writes fuzzing seeds: small valid meshes in every format the readers know, each prefixed with
the format selector byte of fuzz_mesh_readers.cpp (0 obj, 1 off, 2 ply, 3 mesh, 4 node+ele, 5 msh, 6 + 7 m handle files on mesh m,
252 vtk, 253 vtu, 254 stl)."""
import os
import struct
import sys

out = sys.argv[1] if len(sys.argv) > 1 else "corpus"
os.makedirs(out, exist_ok=True)

# A 2 x 2 grid of squares, each split in two triangles; a unit cube split in 5 tetrahedra.
grid = [(i * 0.5, j * 0.5, 0.1 * i * j) for j in range(3) for i in range(3)]
tris = []
for j in range(2):
    for i in range(2):
        a, b, c, d = 3 * j + i, 3 * j + i + 1, 3 * (j + 1) + i + 1, 3 * (j + 1) + i
        tris += [(a, b, c), (a, c, d)]
cube = [(x, y, z) for z in (0, 1) for y in (0, 1) for x in (0, 1)]
tets = [(0, 1, 3, 5), (0, 3, 2, 6), (0, 5, 4, 6), (3, 5, 6, 7), (0, 3, 5, 6)]


def seed(name, selector, data):
    with open(os.path.join(out, name), "wb") as f:
        f.write(bytes([selector]) + data)


p = lambda v: " ".join(repr(x) for x in v)
obj = "".join(f"v {p(v)}\n" for v in grid) + "".join(f"vt {v[0]} {v[1]}\n" for v in grid)
obj += "".join("f " + " ".join(f"{i + 1}/{i + 1}" for i in t) + "\n" for t in tris)
seed("grid.obj", 0, obj.encode())
seed("grid_negative.obj", 0, ("".join(f"v {p(v)}\n" for v in grid) + "vn 0 0 1\nf -9//1 -8//1 -5//1\n").encode())
off = f"OFF\n{len(grid)} {len(tris)} 0\n" + "".join(p(v) + "\n" for v in grid)
off += "".join("3 " + " ".join(map(str, t)) + "\n" for t in tris)
seed("grid.off", 1, off.encode())
header = lambda fmt, uv: (f"ply\nformat {fmt} 1.0\nelement vertex {len(grid)}\nproperty float x\nproperty float y\n"
                          f"property float z\n" + ("property float u\nproperty float v\n" if uv else "") +
                          f"element face {len(tris)}\nproperty list uchar int vertex_indices\n"
                          "property float energy\nend_header\n")
ply = header("ascii", True) + "".join(f"{p(v)} {v[0]} {v[1]}\n" for v in grid)
ply += "".join("3 " + " ".join(map(str, t)) + " 0.5\n" for t in tris)
seed("grid_ascii.ply", 2, ply.encode())
for fmt, e in (("binary_little_endian", "<"), ("binary_big_endian", ">")):
    data = header(fmt, False).encode()
    data += b"".join(struct.pack(e + "3f", *v) for v in grid)
    data += b"".join(struct.pack(e + "B3if", 3, *t, 0.5) for t in tris)
    seed(f"grid_{fmt}.ply", 2, data)
medit = f"MeshVersionFormatted 2\nDimension 3\nVertices\n{len(cube)}\n" + "".join(p(v) + " 0\n" for v in cube)
medit += "Edges\n1\n1 2 0\nTetrahedra\n5\n" + "".join(" ".join(str(i + 1) for i in t) + " 0\n" for t in tets)
medit += "Triangles\n1\n1 2 3 0\nEnd\n"
seed("cube.mesh", 3, medit.encode())
medit2 = f"MeshVersionFormatted 1\nDimension 2\nVertices\n{len(grid)}\n" + "".join(f"{v[0]} {v[1]} 1\n" for v in grid)
medit2 += f"Triangles\n{len(tris)}\n" + "".join(" ".join(str(i + 1) for i in t) + " 0\n" for t in tris) + "End\n"
seed("grid2d.mesh", 3, medit2.encode())
node = f"{len(cube)} 3 0 0\n" + "".join(f"{i + 1} {p(v)}\n" for i, v in enumerate(cube))
ele = f"{len(tets)} 4 0\n" + "".join(f"{k + 1} " + " ".join(str(i + 1) for i in t) + "\n" for k, t in enumerate(tets))
seed("cube.node", 4, node.encode() + b"\0" + ele.encode())
msh22 = "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 1 \"volume\"\n$EndPhysicalNames\n"
msh22 += f"$Nodes\n{len(cube)}\n" + "".join(f"{i + 1} {p(v)}\n" for i, v in enumerate(cube)) + "$EndNodes\n"
msh22 += f"$Elements\n{len(tets) + 2}\n1 15 2 0 1 1\n2 2 2 0 1 1 2 3\n"
msh22 += "".join(f"{k + 3} 4 2 1 1 " + " ".join(str(i + 1) for i in t) + "\n" for k, t in enumerate(tets)) + "$EndElements\n"
seed("cube22.msh", 5, msh22.encode())
# 4.1: entities, node tags 10 i + 7 in two blocks (the second parametric on a curve), a line block.
tag = lambda i: 10 * i + 7
msh41 = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n1 1 0 1\n1 0 0 0 0\n1 0 0 0 1 1 1 0 2 1 -1\n"
msh41 += "1 0 0 0 1 1 1 1 1 0\n$EndEntities\n"
msh41 += f"$Nodes\n2 {len(cube)} {tag(0)} {tag(len(cube) - 1)}\n3 1 0 6\n" + "".join(f"{tag(i)}\n" for i in range(6))
msh41 += "".join(p(v) + "\n" for v in cube[:6]) + "1 1 1 2\n" + "".join(f"{tag(i)}\n" for i in (6, 7))
msh41 += "".join(p(v) + " 0.5\n" for v in cube[6:]) + "$EndNodes\n"
msh41 += f"$Elements\n2 {len(tets) + 1} 1 {len(tets) + 1}\n1 1 1 1\n1 {tag(0)} {tag(1)}\n3 1 4 {len(tets)}\n"
msh41 += "".join(f"{k + 2} " + " ".join(str(tag(i)) for i in t) + "\n" for k, t in enumerate(tets)) + "$EndElements\n"
seed("cube41.msh", 5, msh41.encode())
tri = f"$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n{len(grid)}\n" + "".join(f"{i + 1} {p(v)}\n" for i, v in enumerate(grid))
tri += f"$EndNodes\n$Elements\n{len(tris)}\n" + "".join(f"{k + 1} 2 0 " + " ".join(str(i + 1) for i in t) + "\n" for k, t in enumerate(tris))
seed("grid22.msh", 5, (tri + "$EndElements\n").encode())

# Legacy VTK (ASCII with uv, fields and a 5.1 layout; BINARY big-endian), VTU (ascii, base64), STL (ASCII, binary).
cells = "".join("3 " + " ".join(map(str, t)) + "\n" for t in tris)
vtk = (f"# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS {len(grid)} double\n" + "".join(p(v) + "\n" for v in grid)
       + f"CELLS {len(tris)} {4 * len(tris)}\n" + cells + f"CELL_TYPES {len(tris)}\n" + "5\n" * len(tris)
       + f"POINT_DATA {len(grid)}\nTEXTURE_COORDINATES uv 2 double\n" + "".join(f"{v[0]} {v[1]}\n" for v in grid)
       + f"VECTORS displacement double\n" + "".join(p(v) + "\n" for v in grid)
       + f"CELL_DATA {len(tris)}\nSCALARS energy double 1\nLOOKUP_TABLE default\n" + "0.5\n" * len(tris))
seed("grid.vtk", 252, vtk.encode())
tet51 = (f"# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS {len(cube)} float\n" + "".join(p(v) + "\n" for v in cube)
         + f"METADATA\nINFORMATION 0\n\nCELLS {len(tets) + 1} {4 * len(tets)}\nOFFSETS vtktypeint64\n" + " ".join(str(4 * k) for k in range(len(tets) + 1))
         + "\nCONNECTIVITY vtktypeint64\n" + " ".join(str(i) for t in tets for i in t) + f"\nCELL_TYPES {len(tets)}\n" + "10\n" * len(tets))
seed("cube51.vtk", 252, tet51.encode())
binvtk = (f"# vtk DataFile Version 3.0\nt\nBINARY\nDATASET POLYDATA\nPOINTS {len(grid)} float\n").encode()
binvtk += b"".join(struct.pack(">3f", *v) for v in grid) + f"\nPOLYGONS {len(tris)} {4 * len(tris)}\n".encode()
binvtk += b"".join(struct.pack(">4i", 3, *t) for t in tris) + f"\nCELL_DATA {len(tris)}\nSCALARS e float 1\nLOOKUP_TABLE default\n".encode()
binvtk += b"".join(struct.pack(">f", 0.5) for _ in tris) + b"\n"
seed("grid_binary.vtk", 252, binvtk)
import base64
def b64(fmt, values):
    data = struct.pack("<" + fmt * len(values), *values)
    return base64.b64encode(struct.pack("<I", len(data)) + data).decode()
flat = [x for v in grid for x in v]
vtu = ('<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">\n<UnstructuredGrid>\n'
       f'<Piece NumberOfPoints="{len(grid)}" NumberOfCells="{len(tris)}">\n<Points>\n'
       f'<DataArray type="Float64" NumberOfComponents="3" format="binary">{b64("d", flat)}</DataArray>\n</Points>\n<Cells>\n'
       '<DataArray type="Int64" Name="connectivity" format="ascii">' + " ".join(str(i) for t in tris for i in t) + '</DataArray>\n'
       f'<DataArray type="Int32" Name="offsets" format="binary">{b64("i", [3 * (k + 1) for k in range(len(tris))])}</DataArray>\n'
       '<DataArray type="UInt8" Name="types" format="ascii">' + " ".join("5" for _ in tris) + '</DataArray>\n</Cells>\n'
       '<PointData TCoords="uv"><DataArray type="Float32" Name="uv" NumberOfComponents="2" format="ascii">'
       + " ".join(f"{v[0]} {v[1]}" for v in grid) + '</DataArray></PointData>\n'
       '<CellData><DataArray type="Float64" Name="energy" format="ascii">' + " ".join("0.5" for _ in tris) + '</DataArray></CellData>\n'
       '</Piece>\n</UnstructuredGrid>\n</VTKFile>\n')
seed("grid.vtu", 253, vtu.encode())
stl = "solid s\n" + "".join("facet normal 0 0 1\nouter loop\n" + "".join(f"vertex {p(grid[i])}\n" for i in t) + "endloop\nendfacet\n" for t in tris) + "endsolid s\n"
seed("grid.stl", 254, stl.encode())
binstl = b"binary stl".ljust(80, b" ") + struct.pack("<I", len(tris))
binstl += b"".join(struct.pack("<12fH", 0, 0, 1, *grid[t[0]], *grid[t[1]], *grid[t[2]], 0) for t in tris)
seed("grid_binary.stl", 254, binstl)

# Handle files (selector 6 + 7 m: m = 0 planar grid 4 x 3 cells, 1 disk surface, 2 tet box, 3 disk
# surface with 2D pins), every kind of line.
seed("handles_planar.txt", 6, b"# regions\nfixed box 0 0 0 1\nmoved box 1 0 1 1 rotate 90 about 0.5 0.5\n"
     b"7 0.5 0.25\nroi sphere 0.5 0.5 0.4\n")
seed("handles_planar_boundary.txt", 6, b"fixed boundary loop 0\n")
seed("handles_surface.txt", 13, b"fixed boundary\nmoved sphere 0 0 0.1 0.3 translate 0 0 0.5\n")
seed("handles_tets.txt", 20, b"fixed boundary\n" b"moved box 0 0 0 1 1 0 rotate 30 axis 1 0 0 about 0 0 0\n")
seed("handles_tets_roi.txt", 20, b"roi box 0 0 0 0.5 1 1\nmoved box 0.5 0.5 0 0.5 0.5 1 translate 1 0 0\n")
seed("handles_pins.txt", 27, b"0 0 0\n4 1 0\n")
