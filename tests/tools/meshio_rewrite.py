#!/usr/bin/env python3
"""Rewrites a mesh file with meshio (an independent writer), for test_mesh_io_roundtrip.cpp:
  meshio_rewrite.py IN OUT ascii|binary
binary: legacy VTK BINARY, VTU base64 inline (uncompressed), binary STL."""
import sys

import meshio

mesh = meshio.read(sys.argv[1])
binary = sys.argv[3] == "binary"
if sys.argv[2].endswith(".vtu"):
    meshio.write(sys.argv[2], mesh, binary=binary, compression=None)
else:
    meshio.write(sys.argv[2], mesh, binary=binary)
