"""The radiosity solvers through the bindings (docs/radiosity.md): a closed furnace conserves energy
and a uniform probe gives the open floor irradiance pi L with either method, excluding a group removes its shadow, a
contact shadow is refined, bad input raises ibl.Error naming the parameter."""

import math

import numpy as np
import pytest

import ibl


def quad(name, group, corner, u, v, albedo, emission=0.0):
    """A parallelogram as two triangles, front side u x v."""
    s = ibl.RadiositySurface()
    s.name, s.group, s.albedo, s.emission = name, group, (albedo,) * 3, (emission,) * 3
    c, u, v = (np.array(x, float) for x in (corner, u, v))
    s.positions = np.array([c, c + u, c + u + v, c + v])
    s.indices = np.array([[0, 1, 2], [0, 2, 3]])
    return s


def box(name, group, lo, hi, inward, albedo):
    """The six faces of an axis-aligned box, facing in (a room) or out (an object)."""
    lo, hi = np.array(lo, float), np.array(hi, float)
    x, y, z = (np.eye(3)[k] * (hi - lo)[k] for k in range(3))
    faces = [(lo, x, z), (lo + y, z, x), (lo, y, x), (lo + z, x, y), (lo, z, y), (lo + x, y, z)]
    return [quad(f"{name}{k}", group, o, v, u, albedo) if inward else quad(f"{name}{k}", group, o, u, v, albedo)
            for k, (o, u, v) in enumerate(faces)]


METHODS = [ibl.RadiosityMethod.ProgressiveRefinement, ibl.RadiosityMethod.Hierarchical]


@pytest.mark.parametrize("method", METHODS)
def test_a_closed_furnace_reaches_the_geometric_series(method):
    # A 2 m room of albedo 0.5 facing in, its ceiling (face 1) glowing: every watt emitted is
    # reflected again and again, so the room's total power is the ceiling's over (1 - albedo).
    rho, exitance = 0.5, 10.0
    room = box("room", ibl.SurfaceGroup.Floor, (-1, 0, -1), (1, 2, 1), True, rho)
    room[1].emission = (exitance,) * 3
    model = ibl.RadiosityModel(room, 0.25)
    solution = model.solve(threshold=1e-6, method=method)
    assert solution.report.converged
    assert (solution.report.links > 0) == (method == ibl.RadiosityMethod.Hierarchical)
    assert solution.radiosity.shape == (model.patch_count, 3)
    total = float((solution.radiosity[:, 1] * model.patch_areas).sum())
    assert total == pytest.approx(exitance * 4.0 / (1 - rho), rel=0.01)


@pytest.mark.parametrize("method", METHODS)
def test_a_uniform_probe_gives_pi_l_on_the_open_floor(method):
    radiance = 0.7
    probe = ibl.Probe(ibl.Image.from_array(np.full((32, 64, 3), radiance, np.float32)), ibl.ProbeLayout.LatLong)
    floor = quad("floor", ibl.SurfaceGroup.Floor, (-1, 0, -1), (0, 0, 2), (2, 0, 0), 0.5)
    model = ibl.RadiosityModel([floor, ibl.distant_hemisphere(probe)], 0.5)
    e = model.solve(method=method).irradiance_at((0.2, 0.0, 0.1), (0, 1, 0))
    assert e is not None
    assert e[1] == pytest.approx(math.pi * radiance, rel=0.01)


def test_excluding_the_objects_removes_their_shadow_and_progress_rises_to_one():
    floor = quad("floor", ibl.SurfaceGroup.Floor, (-1.5, 0, -1.5), (0, 0, 3), (3, 0, 0), 0.5)
    lamp = quad("lamp", ibl.SurfaceGroup.LampLight, (-1.3, 1.5, -0.1), (0.2, 0, 0), (0, 0, 0.2), 0.0, 100.0)
    cube = box("box", ibl.SurfaceGroup.Object, (-0.25, 0, -0.25), (0.25, 0.5, 0.25), False, 0.5)
    model = ibl.RadiosityModel([floor, lamp] + cube, 0.1)
    fractions = []
    with_box = model.solve(progress=fractions.append)
    without = model.solve(exclude=[ibl.SurfaceGroup.Object])
    assert fractions and fractions == sorted(fractions) and fractions[-1] == 1.0
    behind = (0.5, 0.0, 0.0)  # the lamp over the box's far top edge shadows here
    assert with_box.radiosity_at(behind, (0, 1, 0))[1] < 0.25 * without.radiosity_at(behind, (0, 1, 0))[1]
    assert model.occluded((-1, 0.25, 0), (1, 0.25, 0))
    assert not model.occluded((-1, 0.25, 0), (1, 0.25, 0), [ibl.SurfaceGroup.Object])


def test_the_floor_at_a_box_s_foot_is_refined_to_the_path_tracer_s_and_refine_levels_0_turns_that_off():
    # A box on the floor under a uniform sky: at its foot the floor's patches share corners with
    # those under the box, in the dark, so unrefined the floor there reads far too dark; refined,
    # it takes what it sees. Mitsuba 3 (65 536 samples, the same box, floor and sky) gives the
    # irradiance 1.067 at 1 cm from the box's side and 1.103 at 3 cm; measured 1.044 and 1.071
    # refined, 0.634 and 0.830 unrefined.
    probe = ibl.Probe(ibl.Image.from_array(np.full((32, 64, 3), 0.5, np.float32)), ibl.ProbeLayout.LatLong)
    floor = quad("floor", ibl.SurfaceGroup.Floor, (-1.5, 0, -1.5), (0, 0, 3), (3, 0, 0), 0.5)
    cube = box("box", ibl.SurfaceGroup.Object, (-0.25, 0, -0.25), (0.25, 0.5, 0.25), False, 0.5)
    model = ibl.RadiosityModel([floor, ibl.distant_hemisphere(probe)] + cube, 0.1)
    refined, plain = model.solve(threshold=1e-4), model.solve(threshold=1e-4, refine_levels=0)
    assert refined.report.refined_patches > 0 and refined.report.elements > refined.report.refined_patches
    assert plain.report.refined_patches == plain.report.elements == 0
    up = (0, 1, 0)
    for x, path_traced in ((0.26, 1.067), (0.28, 1.103)):
        assert refined.irradiance_at((x, 0, 0), up)[1] == pytest.approx(path_traced, rel=0.05)
    assert plain.irradiance_at((0.26, 0, 0), up)[1] < 0.7 * 1.067
    far = (1.2, 0.0, -1.2)  # nothing changes there: no refinement, the same value
    assert refined.irradiance_at(far, up)[1] == pytest.approx(plain.irradiance_at(far, up)[1], rel=1e-9)


def test_bad_input_names_the_parameter():
    floor = quad("floor", ibl.SurfaceGroup.Floor, (-1, 0, -1), (0, 0, 2), (2, 0, 0), 0.5)
    with pytest.raises(ibl.Error, match="patch_size"):
        ibl.RadiosityModel([floor], 0.0)
    floor.albedo = (1.2, 0.5, 0.5)
    with pytest.raises(ibl.Error, match="'floor': albedo"):
        ibl.RadiosityModel([floor], 0.5)
    floor.albedo = (0.5, 0.5, 0.5)
    with pytest.raises(ibl.Error, match="threshold"):
        ibl.RadiosityModel([floor], 0.5).solve(threshold=2.0)
    with pytest.raises(ibl.Error, match="tolerance"):
        ibl.RadiosityModel([floor], 0.5).solve(method=ibl.RadiosityMethod.Hierarchical, tolerance=0.0)
    with pytest.raises(ibl.Error, match="refine_levels must lie in 0..6, got 7"):
        ibl.RadiosityModel([floor], 0.5).solve(refine_levels=7)
    with pytest.raises(ibl.Error, match="indices"):
        floor.indices = np.array([[0, 1]])
