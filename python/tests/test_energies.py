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


@pytest.mark.parametrize("name,beta", [("asap", 0.3), ("larap", 0.0), ("poisson", 0.2)])
def test_builtin_linear_energies_through_minimizer_equal_deform(name, beta):
    V, F = sqe.planar_grid(8, 3, 4.0, 1.5)
    handles = np.concatenate([np.flatnonzero(V[:, 0] == 0), np.flatnonzero(V[:, 0] == 4)])
    targets = V[handles] + np.where(V[handles, :1] > 0, [[0.5, 1.0]], [[0.0, 0.0]])
    energy = sqe.builtin_energy(name, V, F)
    minimizer = sqe.Minimizer(energy, sqe.SmoothingNorm(V, F, beta=beta), handles)
    U, energies = minimizer.solve(targets)
    expected, report = sqe.deform(V, F, handles, targets, energy=name, beta=beta)
    assert np.abs(U - expected).max() < 1e-12 * np.abs(expected).max()
    assert abs(energies["E"] - report["E"]) <= 1e-12 * max(1.0, abs(report["E"]))


def test_builtin_arap_targets_at_the_rest_pose_keep_it():
    V, T = sqe.tet_box(3, 2, 2)
    energy = sqe.builtin_energy("arap", V, T)  # targets: the identity rotations of the rest pose
    assert energy.coordinates == 3
    handles = np.array([0, 5, 17])
    U, energies = sqe.Minimizer(energy, sqe.SmoothingNorm(V, T, beta=0.2), handles).solve(V[handles])
    assert np.abs(U - V).max() < 1e-12 and energies["E"] < 1e-20


def test_per_vertex_energies_are_not_array_energies():
    V, F = sqe.planar_grid(3, 2)
    with pytest.raises(sqe.InvalidArgument, match="'laplacian' is per vertex"):
        sqe.builtin_energy("laplacian", V, F)
    with pytest.raises(sqe.InvalidArgument, match="unknown energy 'bogus'"):
        sqe.builtin_energy("bogus", V, F)
