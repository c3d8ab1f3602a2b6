#!/usr/bin/env python3
"""Rewrites a mesh file as an ASCII Gmsh .msh with meshio (an independent writer), for
test_mesh_io_meshio.cpp:  meshio_to_gmsh.py IN OUT VERSION [binary]   (VERSION: 2.2 or 4.1)."""
import sys

import meshio

mesh = meshio.read(sys.argv[1])
meshio.gmsh.write(sys.argv[2], mesh, fmt_version=sys.argv[3], binary=len(sys.argv) > 4 and sys.argv[4] == "binary")
