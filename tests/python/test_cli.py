"""The command line end to end (`python -m ibl` in a subprocess), good input and bad."""

import json

import numpy as np
import pytest

import ibl


def assert_user_error(result, *fragments):
    """Exit status 2, one `ibl: error:` line naming what went wrong, no traceback."""
    assert result.returncode == 2, result.stderr
    assert "ibl: error:" in result.stderr
    assert "Traceback" not in result.stderr
    for fragment in fragments:
        assert fragment in result.stderr


def test_info_prints_size_and_layout(run_cli, blender_probe):
    result = run_cli("info", blender_probe("sunset"))
    assert result.returncode == 0, result.stderr
    assert "1024 x 512" in result.stdout
    assert "latlong" in result.stdout
    assert "brightest region" in result.stdout


def test_info_json(run_cli, blender_probe):
    result = run_cli("info", blender_probe("sunset"), "--json")
    assert result.returncode == 0, result.stderr
    facts = json.loads(result.stdout)
    assert (facts["width"], facts["height"], facts["layout"]) == (1024, 512, "latlong")
    assert facts["valid_pixels"] == 1024 * 512
    region = facts["brightest_region"]
    assert 0 < region["energy_share"] <= 1 and len(region["direction"]) == 3
    assert facts["dynamic_range_stops"]["full"] >= facts["dynamic_range_stops"]["robust"]


def test_lights_writes_json_and_preview(run_cli, blender_probe, tmp_path):
    json_path, preview_path = tmp_path / "lights.json", tmp_path / "lights.png"
    result = run_cli("lights", blender_probe("sunset"), "--method", "median-cut", "--count", "64",
                     "--json", json_path, "--preview", preview_path)
    assert result.returncode == 0, result.stderr
    assert "64 lights (median-cut)" in result.stdout
    assert "irradiance error over 256 normals" in result.stdout
    assert "extracting 64 lights (median-cut)" in result.stderr
    lights = ibl.LightSet.load(json_path)
    assert len(lights) == 64 and lights.method == "median-cut"
    with pytest.warns(ibl.IblWarning, match="sRGB"):  # a PNG is a display image
        preview = ibl.read_image(preview_path).image
    assert preview.width > 0 and preview.height > 0


def test_lights_report_compares_every_method(run_cli, blender_probe):
    result = run_cli("lights", blender_probe("sunset"), "--count", "16", "--report", "--threads", "1")
    assert result.returncode == 0, result.stderr
    for method in ("brightest", "median-cut", "lloyd"):
        assert f"\n{method} " in result.stdout


def test_resample(run_cli, blender_probe, tmp_path):
    out = tmp_path / "angular.exr"
    result = run_cli("resample", blender_probe("sunset"), out, "--to", "angular", "--width", "128")
    assert result.returncode == 0, result.stderr
    probe = ibl.Probe.load(out)
    assert (probe.layout, probe.width, probe.height) == (ibl.ProbeLayout.Angular, 128, 128)


def test_demo(run_cli, tmp_path):
    # The README's main job at its default size (1280x720); test_render.py checks the pictures.
    result = run_cli("demo", "--out", tmp_path / "demo")
    assert result.returncode == 0, result.stderr
    lights = ibl.LightSet.load(tmp_path / "demo" / "lights.json")
    assert lights.method == "median-cut" and len(lights) == 256
    for name in ("render.png", "render.exr", "lights.png"):
        assert (tmp_path / "demo" / name).stat().st_size > 0
        assert str(tmp_path / "demo" / name) in result.stdout
    assert ibl.read_image(tmp_path / "demo" / "render.exr").image.width == 1280


def test_truncated_hdr_is_an_error_naming_the_file(run_cli, data_file, tmp_path):
    truncated = tmp_path / "truncated.hdr"
    truncated.write_bytes(data_file("probes/small_latlong_256x128/grace.hdr").read_bytes()[:1000])
    assert_user_error(run_cli("info", truncated), "truncated.hdr")


def test_missing_file_is_an_error_naming_it(run_cli, tmp_path):
    assert_user_error(run_cli("lights", tmp_path / "no-such-probe.exr"), "no-such-probe.exr")


def test_median_cut_count_must_be_a_power_of_two(run_cli, blender_probe):
    assert_user_error(run_cli("lights", blender_probe("sunset"), "--method", "median-cut", "--count", "49"),
                      "power of two")


def test_nan_pixels_are_an_error_naming_nan(run_cli, tmp_path):
    a = np.ones((32, 64, 3), dtype=np.float32)
    a[5, 7, 1] = np.nan
    path = tmp_path / "nan.exr"
    ibl.write_image(a, path)
    assert_user_error(run_cli("info", path), "nan.exr", "NaN")


def test_bad_usage_exits_2(run_cli):
    result = run_cli("lights")
    assert result.returncode == 2 and "usage:" in result.stderr


def test_warnings_print_as_one_line(run_cli, tmp_path):
    path = tmp_path / "ldr.png"
    ibl.write_image(np.full((32, 64, 3), 0.5), path, ibl.ImageEncoding.Srgb)
    result = run_cli("info", path)
    assert result.returncode == 0, result.stderr
    assert "ibl: warning:" in result.stderr and "Traceback" not in result.stderr


def test_flip_vertical_reads_a_bottom_up_probe(run_cli, data_file, tmp_path):
    # pbrt-v2's grace_latlong.exr stores its bottom row first; flipped, its strongest light is the
    # one Debevec's vertical cross of the same cathedral has.
    def strongest(*args):
        out = tmp_path / "lights.json"
        result = run_cli("lights", *args, "--method", "brightest", "--count", "1", "--json", out)
        assert result.returncode == 0, result.stderr
        return np.array(json.loads(out.read_text())["lights"][0]["direction"])

    cross = strongest(data_file("probes/grace_cross.hdr"))
    flipped = strongest(data_file("probes/grace_latlong.exr"), "--flip-vertical")
    unflipped = strongest(data_file("probes/grace_latlong.exr"))
    degrees = lambda a, b: np.degrees(np.arccos(np.clip(np.dot(a, b), -1, 1)))
    assert degrees(cross, flipped) < 1.5
    assert degrees(cross, unflipped) > 20
