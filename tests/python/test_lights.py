"""Light extraction, light sets and rigs from Python, on probes with known answers."""

import math

import numpy as np
import pytest

import ibl


def one_bright_pixel(x=300, y=90, width=512, height=256, radiance=(5000.0, 4000.0, 3000.0)):
    a = np.full((height, width, 3), 1e-3, dtype=np.float32)
    a[y, x] = radiance
    return ibl.Probe.from_array(a, name="one bright pixel")


def test_single_bright_pixel_gives_one_light_in_its_direction():
    probe = one_bright_pixel()
    lights = ibl.extract_lights(probe, method="brightest", count=1)
    assert len(lights) == 1 and lights.method == "brightest"
    light = lights.lights[0]
    assert light.direction == pytest.approx(probe.pixel_direction(300, 90), abs=1e-9)
    solid_angle = probe.solid_angles[90, 300]
    assert light.irradiance == pytest.approx(tuple(probe.radiance[90, 300] * solid_angle), rel=1e-5)


@pytest.mark.parametrize("method", ["median-cut", ibl.LightMethod.Lloyd])
def test_single_bright_pixel_dominates_every_method(method):
    probe = one_bright_pixel()
    lights = ibl.extract_lights(probe, method=method, count=16)
    strongest = max(lights.lights, key=lambda light: ibl.luminance(light.irradiance))
    cosine = np.dot(strongest.direction, probe.pixel_direction(300, 90))
    assert math.degrees(math.acos(min(1.0, cosine))) < 1.0


def test_uniform_probe_gives_pi_l_for_every_normal():
    radiance = 0.75
    probe = ibl.Probe.from_array(np.full((64, 128, 3), radiance, dtype=np.float32))
    lights = ibl.extract_lights(probe, method="median-cut", count=64)
    for n in ibl.sphere_normals(32):
        assert ibl.probe_irradiance(probe, n) == pytest.approx((math.pi * radiance,) * 3, rel=1e-3)
        # 64 lights plus a band-2 residual: close, not exact.
        assert lights.irradiance(n) == pytest.approx((math.pi * radiance,) * 3, rel=0.03)
    error = ibl.irradiance_error(probe, lights, ibl.sphere_normals(256))
    assert error.normals == 256 and error.mean_relative < 0.01 and error.max_relative < 0.03


def test_median_cut_conserves_energy():
    y, x = np.mgrid[0:128, 0:256].astype(np.float32)
    probe = ibl.Probe.from_array(np.stack([x + 1.0, y + 1.0, x * y + 1.0], axis=-1))
    lights = ibl.extract_lights(probe, ibl.ExtractionOptions())  # the default: median cut, 256 lights
    assert len(lights) == 256 and lights.method == "median-cut"
    assert lights.light_power() == pytest.approx(probe.total_power(), rel=1e-4)


def test_options_are_checked():
    probe = one_bright_pixel()
    with pytest.raises(ibl.Error, match="power of two"):
        ibl.extract_lights(probe, method="median-cut", count=49)
    with pytest.raises(ibl.Error, match="median-cut"):
        ibl.extract_lights(probe, method="median")
    options = ibl.ExtractionOptions()
    options.method = "lloyd"
    assert options.method == ibl.LightMethod.Lloyd
    assert ibl.default_light_count(ibl.LightMethod.Brightest) == 49


@pytest.mark.filterwarnings("ignore:.*negative pixel values:ibl.IblWarning")  # the file has a few
def test_light_set_json_round_trip(tmp_path, blender_probe):
    probe = ibl.Probe.load(blender_probe("sunset"))
    lights = ibl.extract_lights(probe, method="median-cut", count=16)
    assert lights.probe_file.endswith("sunset.exr")
    assert lights.probe_sha256 == ibl.sha256_file(probe.path)
    path = tmp_path / "lights.json"
    lights.save(path)
    back = ibl.LightSet.load(path)
    assert (back.method, back.parameters, back.probe_sha256) == (lights.method, lights.parameters, lights.probe_sha256)
    assert (back.probe_layout, back.probe_width, back.probe_height) == (ibl.ProbeLayout.LatLong, 1024, 512)
    for a, b in zip(back.lights, lights.lights, strict=True):
        assert a.direction == pytest.approx(b.direction, abs=1e-12)
        assert a.irradiance == pytest.approx(b.irradiance, rel=1e-12)
        assert a.solid_angle == pytest.approx(b.solid_angle, rel=1e-12)
    assert back.residual.coefficients == pytest.approx(lights.residual.coefficients)
    assert ibl.LightSet.from_json(lights.to_json()).to_json() == lights.to_json()
    with pytest.raises(ibl.Error, match="broken.json"):
        (tmp_path / "broken.json").write_text("{\"lights\": [")
        ibl.LightSet.load(tmp_path / "broken.json")


def test_light_rig_places_lights_around_bounds():
    lights = ibl.LightSet()
    lights.lights = [ibl.Light(direction=(0.0, 1.0, 0.0), irradiance=(1.0, 1.0, 1.0), solid_angle=0.1)]
    bounds = ibl.Bounds((-1.0, 0.0, -1.0), (1.0, 2.0, 1.0))
    rig = ibl.place_lights(lights, bounds, "sphere", radius_factor=3.0)
    assert rig.placement == ibl.LightPlacement.Sphere and len(rig) == 1
    light = rig.lights[0]
    assert not light.directional
    distance = math.dist(light.position, bounds.center())
    assert distance == pytest.approx(rig.radius)
    assert light.intensity == pytest.approx((distance**2,) * 3)
    directional = ibl.place_lights(lights, bounds, ibl.RigOptions())
    assert directional.lights[0].directional
    with pytest.raises(ibl.Error):
        ibl.place_lights(lights, bounds, "sphere", radius_factor=0.5)


def test_preview_is_an_srgb_image():
    probe = one_bright_pixel()
    lights = ibl.extract_lights(probe, method="median-cut", count=8)
    preview = ibl.draw_light_preview(probe, lights, width=256)
    pixels = np.asarray(preview)
    assert preview.width == 256 and pixels.shape[2] >= 3
    assert 0.0 <= pixels.min() and pixels.max() <= 1.0
