"""The camera solved from 2D-3D point pairs through the bindings, and `python -m ibl calibrate`:
--solve-only's report, its error exits, and the window run under xvfb-run with a scripted save."""

import json
import math
import pathlib

import numpy as np
import pytest

import ibl

SIZE = (320, 240)


def known_camera() -> ibl.Camera:
    return ibl.Camera(position=(1.3, 1.7, 4.2), target=(-0.2, 0.4, 0.1), up=(0.08, 1.0, 0.0), vertical_fov_degrees=52.0)


def random_points(n: int, seed: int) -> list[tuple[float, float, float]]:
    rng = np.random.default_rng(seed)
    return [(float(x), float(y), float(z)) for x, y, z in rng.uniform([-1, 0, -1], [1, 1.2, 1], (n, 3))]


def test_solve_camera_recovers_a_known_camera():
    truth = known_camera()
    pairs = [(ibl.project_to_pixel(truth, SIZE, p), p) for p in random_points(10, 1)]
    fit = ibl.solve_camera(pairs, SIZE)
    assert fit.rms_px < 1e-6 and fit.worst_px < 1e-6
    assert np.allclose(fit.camera.position, truth.position, atol=1e-6)
    forward = np.subtract(fit.camera.target, fit.camera.position)
    expected = np.subtract(truth.target, truth.position)
    assert np.dot(forward, expected) / np.linalg.norm(forward) / np.linalg.norm(expected) > 1 - 1e-12
    assert fit.camera.vertical_fov_degrees == pytest.approx(52.0, abs=1e-6)
    assert len(fit.errors_px) == 10 and len(fit.pairs) == 10


def test_half_a_pixel_of_noise_gives_about_that_rms():
    truth = known_camera()
    rng = np.random.default_rng(4)
    pairs = []
    for p in random_points(40, 2):
        x, y = ibl.project_to_pixel(truth, SIZE, p)
        pairs.append(((x + rng.normal(0, 0.5), y + rng.normal(0, 0.5)), p))
    fit = ibl.solve_camera(pairs, SIZE)
    # Per axis 0.5 px: a 2D RMS of 0.71 px, a little of it absorbed by the 7 fitted parameters.
    assert 0.5 < fit.rms_px < 0.85
    assert ibl.evaluate_camera(truth, pairs, SIZE).rms_px >= fit.rms_px


def test_bad_pairs_raise_naming_the_point():
    truth = known_camera()
    pairs = [(ibl.project_to_pixel(truth, SIZE, p), p) for p in random_points(6, 3)]
    pairs[2] = ((float("nan"), 1.0), pairs[2][1])
    with pytest.raises(ibl.Error, match=r"^points\[2\]\.pixel: not a finite number$"):
        ibl.solve_camera(pairs, SIZE)
    with pytest.raises(ibl.Error, match="at least 6"):
        ibl.solve_camera(pairs[:5], SIZE)


def write_job(folder: pathlib.Path, points: int) -> pathlib.Path:
    """A job whose camera is given only by `points` floor points the example's camera sees."""
    ibl.write_image(ibl.Image.from_array(np.full((SIZE[1], SIZE[0], 3), 0.2, np.float32)), folder / "local.exr")
    truth = ibl.Camera(position=(0, 2.5, 3.5), target=(0, 0.3, 0), vertical_fov_degrees=45)
    corners = [(x, 0.0, z) for x in (-1.0, -0.5, 0.5, 1.0) for z in (-1.0, 0.0, 1.0)][:points]
    pairs = [{"pixel": list(ibl.project_to_pixel(truth, SIZE, w)), "world": list(w)} for w in corners]
    job = {"local_image": "local.exr", "camera": {"points": pairs, "image_size": list(SIZE)},
           "floor": {"size": [2, 2], "albedo": [0.5, 0.5, 0.5]}}
    (folder / "job.json").write_text(json.dumps(job, indent=2))
    return folder / "job.json"


def test_solve_only_prints_the_camera_and_its_error(tmp_path, run_cli):
    result = run_cli("calibrate", write_job(tmp_path, 8), "--solve-only")
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    assert lines[0].startswith("camera against 8 points: RMS 0.00 px, worst 0.00 px (points[")
    assert lines[1].startswith("position (+0.0000, +2.5000, +3.5000), target ")
    assert lines[1].endswith("vertical fov 45.000 degrees")
    camera, fit = ibl.load_job_camera(tmp_path / "job.json")
    assert fit is not None and fit.rms_px < 1e-6
    assert camera.vertical_fov_degrees == pytest.approx(45.0, abs=1e-6)


def test_composite_reports_the_camera_it_solved(tmp_path, run_cli):
    result = run_cli("composite", write_job(tmp_path, 8), "--quiet")
    assert result.returncode == 0, result.stderr
    assert "camera against 8 points: RMS 0.00 px" in result.stdout
    facts = ibl.composite_job(tmp_path / "job.json")
    assert facts["camera_fit"].rms_px < 1e-6


def test_solve_only_errors_exit_2_naming_the_field(tmp_path, run_cli):
    result = run_cli("calibrate", write_job(tmp_path, 5), "--solve-only")
    assert result.returncode == 2
    assert result.stderr.strip() == ("ibl: error: job.json: camera.points: 5 point pairs given; solving a camera "
                                     "needs at least 6")
    job = json.loads((tmp_path / "job.json").read_text())
    job["camera"] = {"position": [0, 2.5, 3.5], "target": [0, 0.3, 0], "vertical_fov_degrees": 45}
    (tmp_path / "job.json").write_text(json.dumps(job))
    result = run_cli("calibrate", tmp_path / "job.json", "--solve-only")
    assert result.returncode == 2
    assert result.stderr.startswith("ibl: error: job.json: camera.points: missing")
    assert "Traceback" not in result.stderr


def test_the_window_saves_a_nudged_camera(tmp_path, run_cli_on_display):
    path = write_job(tmp_path, 8)
    result = run_cli_on_display("calibrate", path, "--frames", "3", "--keys", "d\\n", "--screenshot",
                                tmp_path / "shot.png", timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith("calibrating: A/D orbit")
    assert f"saved the camera into {path}" in result.stdout
    saved = json.loads(path.read_text())["camera"]
    assert saved["solve"] is False
    # d orbits 1 degree about +Y, counter-clockwise seen from above: +Z turns towards +X.
    (px, _, pz), (tx, _, tz) = saved["position"], saved["target"]
    assert math.degrees(math.atan2(px - tx, pz - tz)) == pytest.approx(1.0, abs=1e-6)
    with pytest.warns(ibl.IblWarning, match="8-bit image read as sRGB"):
        assert ibl.read_image(tmp_path / "shot.png").image.width == SIZE[0]
