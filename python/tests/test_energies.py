"""The energy registry from Python: sqe.energies() lists what deform takes, every registered
energy of the mesh's kind is accepted with its options, and the default follows the mesh kind."""
import re

import numpy as np
import pytest

import sqe
from meshes import curved_patch, planar_grid


def names(kind):
    return [e["name"] for e in sqe.energies() if e["mesh"] == kind]


def test_energies_lists_the_builtins_by_kind():
    assert names("planar") == ["asap", "larap", "arap", "poisson", "laplacian"]
    assert names("surface") == ["arap", "arap-spokes", "laplacian"]
    assert names("tet") == ["arap", "asap"]
    arap = next(e for e in sqe.energies() if e["name"] == "arap" and e["mesh"] == "planar")
    assert arap["solve"] == "local-global" and arap["discretisation"] == "per-element" and arap["options"] == []
    assert next(e for e in sqe.energies() if e["name"] == "laplacian")["discretisation"] == "per-vertex"


def test_the_default_energy_follows_the_mesh_kind():
    V, F = planar_grid(6, 4)
    handles = [0, 6, 34]
    targets = V[handles] + [[0, 0], [0.5, 0], [0.5, 0.8]]
    _, planar = sqe.deform(V, F, handles, targets)
    assert planar["energy"] == "asap"
    S, G = curved_patch()
    _, surface = sqe.deform(S, G, [0, 48], S[[0, 48]] + [[0, 0, 0], [0, 0, 0.3]], iterations=2)
    assert surface["energy"] == "arap" and surface["iterations"] == 2


def test_every_surface_energy_is_accepted_not_only_arap():
    S, G = curved_patch()
    targets = S[[0, 48]] + [[0, 0, 0], [0, 0, 0.3]]
    spokes, report = sqe.deform(S, G, [0, 48], targets, energy="arap-spokes", iterations=3)
    assert report["energy"] == "arap-spokes" and report["iterations"] == 3
    plain, _ = sqe.deform(S, G, [0, 48], targets, energy="arap", iterations=3)
    assert np.abs(spokes - plain).max() > 1e-6  # another energy, another result
    _, laplacian = sqe.deform(S, G, [0, 48], targets, energy="laplacian")
    assert "init" not in laplacian  # one linear solve


def test_energies_of_another_kind_and_bad_options_are_refused():
    S, G = curved_patch()
    with pytest.raises(sqe.InvalidArgument, match=re.escape(
            "energy 'poisson' is for planar meshes, not surface meshes; surface meshes take: arap, arap-spokes, laplacian")):
        sqe.deform(S, G, [0], S[[0]], energy="poisson")
    V, F = planar_grid(2, 2)
    with pytest.raises(sqe.InvalidArgument, match=re.escape("energy 'asap' has no option 'scale' (it has none)")):
        sqe.deform(V, F, [0, 8], V[[0, 8]], energy="asap:scale=2")
