"""ibl.Probe and ibl.ProbeMapping from Python: views, round trips, layouts, real probes."""

import gc
import math

import numpy as np
import pytest

import ibl


def gradient_probe(width=64, height=32):
    y, x = np.mgrid[0:height, 0:width].astype(np.float32)
    return np.stack([x + 1.0, y + 1.0, np.full_like(x, 0.5)], axis=-1)


def test_from_array_round_trip():
    a = gradient_probe()
    probe = ibl.Probe.from_array(a, name="gradient")
    assert probe.layout == ibl.ProbeLayout.LatLong  # from the 2:1 aspect ratio
    assert (probe.width, probe.height) == (64, 32)
    assert probe.path is None and probe.name == "gradient"
    np.testing.assert_array_equal(probe.radiance, a)
    assert not np.shares_memory(probe.radiance, a)


def test_radiance_and_solid_angles_are_views_that_keep_the_probe_alive():
    probe = ibl.Probe.from_array(gradient_probe())
    radiance = probe.radiance
    solid_angles = probe.solid_angles
    assert np.shares_memory(radiance, probe.radiance)
    assert np.shares_memory(solid_angles, probe.solid_angles)
    assert radiance.shape == (32, 64, 3) and solid_angles.shape == (32, 64)
    with pytest.raises(ValueError):
        radiance[0, 0, 0] = 1.0  # the probe checked its pixels once; its views are read-only
    expected = radiance.copy()
    del probe
    gc.collect()
    np.testing.assert_array_equal(radiance, expected)
    assert math.isclose(solid_angles.sum(), 4 * math.pi, rel_tol=1e-6)


def test_probe_from_image_and_layout_names():
    image = ibl.Image.from_array(gradient_probe(32, 32))
    probe = ibl.Probe(image, "angular", rotation=90.0)
    assert probe.layout == ibl.ProbeLayout.Angular and probe.rotation_degrees == 90.0
    assert ibl.layout_name(ibl.ProbeLayout.MirrorBall) == "mirror-ball"
    assert ibl.parse_layout("vertical-cross") == ibl.ProbeLayout.VerticalCross
    with pytest.raises(ibl.Error, match="latlong"):
        ibl.Probe.from_array(gradient_probe(), layout="equirect")
    with pytest.raises(ibl.Error):
        ibl.Probe.from_array(gradient_probe(64, 32), layout=ibl.ProbeLayout.Angular)  # not 1:1


def test_pixel_directions_round_trip():
    probe = ibl.Probe.from_array(gradient_probe(), rotation=30.0)
    for x, y in [(0, 0), (10, 5), (40, 20), (63, 31)]:
        d = probe.pixel_direction(x, y)
        assert len(d) == 3 and math.isclose(math.hypot(*d), 1.0)
        px, py = probe.pixel_position(d)
        assert px == pytest.approx(x + 0.5, abs=1e-6) and py == pytest.approx(y + 0.5, abs=1e-6)
        assert probe.pixel_position(np.array(d)) == pytest.approx((px, py))
    assert probe.to_world() @ probe.from_world() == pytest.approx(np.eye(3))


def test_mapping_takes_tuples_and_arrays():
    mapping = ibl.ProbeMapping(ibl.ProbeLayout.Angular, 64, 64)
    centre = mapping.direction((32.0, 32.0))
    assert abs(centre[2]) == pytest.approx(1.0)  # the centre looks along the Z axis
    assert mapping.direction((0.5, 0.5)) is None  # outside the disc
    positions = np.array([[32.0, 32.0], [0.5, 0.5], [20.0, 40.0]])
    directions = mapping.direction(positions)
    assert directions.shape == (3, 3)
    assert np.isnan(directions[1]).all()
    assert tuple(directions[2]) == pytest.approx(mapping.direction(positions[2]))
    np.testing.assert_allclose(mapping.position(directions[[0, 2]]), positions[[0, 2]], atol=1e-9)
    solid_angles = mapping.solid_angles()
    assert solid_angles.shape == (64, 64) and solid_angles[0, 0] == 0.0
    assert math.isclose(solid_angles.sum(), 4 * math.pi, rel_tol=1e-3)


def test_resampled_keeps_the_environment():
    probe = ibl.Probe.from_array(gradient_probe())
    cross = probe.resampled("vertical-cross", 48, 64)
    assert cross.layout == ibl.ProbeLayout.VerticalCross and (cross.width, cross.height) == (48, 64)
    power, cross_power = probe.total_power(), cross.total_power()
    assert cross_power == pytest.approx(power, rel=0.02)


@pytest.mark.filterwarnings("ignore:.*negative pixel values:ibl.IblWarning")  # the file has a few
def test_real_probe_loads_with_statistics(blender_probe):
    probe = ibl.Probe.load(blender_probe("sunset"))
    assert (probe.width, probe.height, probe.layout) == (1024, 512, ibl.ProbeLayout.LatLong)
    assert probe.path.name == "sunset.exr"
    stats = ibl.compute_statistics(probe)
    assert stats.valid_pixels == 1024 * 512
    assert stats.max_luminance > stats.mean_luminance > 0
    assert stats.dynamic_range_stops >= stats.robust_dynamic_range_stops > 0
    assert 0 < stats.brightest_share <= 1
    assert math.isclose(math.hypot(*stats.brightest_direction), 1.0, rel_tol=1e-9)
    assert stats.total_power == pytest.approx(probe.total_power())


@pytest.mark.filterwarnings("ignore:.*negative pixel values:ibl.IblWarning")
def test_intensity_scales_a_probe_file(blender_probe):
    path = blender_probe("sunset")
    plain, doubled = ibl.Probe.load(path), ibl.Probe.load(path, intensity=2.0)
    np.testing.assert_allclose(doubled.radiance, 2.0 * plain.radiance, rtol=1e-6)
    assert doubled.total_power() == pytest.approx(tuple(2 * c for c in plain.total_power()), rel=1e-6)
    for bad in (0.0, -1.0, math.nan):
        with pytest.raises(ibl.Error, match="sunset.exr: probe intensity must be a positive number"):
            ibl.Probe.load(path, intensity=bad)
