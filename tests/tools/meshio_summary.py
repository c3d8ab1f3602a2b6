#!/usr/bin/env python3
"""Prints what meshio (an independent reader) sees in a mesh file, for test_mesh_io_meshio.cpp.

One line per item, values with full precision:
  points N DIM            then one line per point: x y z
  cells TYPE N            for each cell block, then one line per cell: indices
  point_data NAME COMPS   then one line per point
  cell_data NAME          then one line per cell (first block)
"""
import sys

import meshio

mesh = meshio.read(sys.argv[1])
fmt = lambda values: " ".join(repr(float(x)) for x in values)
print("points", len(mesh.points), mesh.points.shape[1])
for p in mesh.points:
    print(fmt(p))
for block in mesh.cells:
    print("cells", block.type, len(block.data))
    for c in block.data:
        print(" ".join(str(int(i)) for i in c))
for name, values in sorted(mesh.point_data.items()):
    comps = 1 if values.ndim == 1 else values.shape[1]
    print("point_data", name, comps)
    for v in values.reshape(len(values), -1):
        print(fmt(v))
for name, blocks in sorted(mesh.cell_data.items()):
    print("cell_data", name)
    for v in blocks[0].reshape(-1):
        print(fmt([v]))
