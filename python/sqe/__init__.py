"""Smoothed quadratic energies on meshes: deformation, parametrisation, smoothing norms and
quadratic problems on numpy arrays (scipy.sparse for sparse matrices).

Everything is defined by the compiled module ``sqe._sqe`` and re-exported here; its types are
described by ``_sqe.pyi`` (PEP 561: this package ships ``py.typed``).
"""
from . import _sqe
from ._sqe import *  # noqa: F401,F403  (the public names of the extension)
from ._sqe import __version__

__all__ = [name for name in dir(_sqe) if not name.startswith("_")]
