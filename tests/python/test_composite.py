"""`python -m ibl composite` end to end: the example job, its outputs, and a bad job naming its field."""

import json
import pathlib
import subprocess
import sys

import numpy as np

import ibl

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "composite_scene.py"


def test_the_example_finds_the_weight_it_was_made_with(tmp_path, blender_probe, run_cli):
    probe = blender_probe("courtyard")
    env_root = str(pathlib.Path(ibl.__file__).resolve().parents[1])
    made = subprocess.run([sys.executable, str(EXAMPLE), str(tmp_path), "--probe", str(probe)],
                          capture_output=True, text=True, env={"PYTHONPATH": env_root}, timeout=600)
    assert made.returncode == 0, made.stderr
    assert "near weight found: 20.000" in made.stdout

    result = run_cli("composite", tmp_path / "job.json", "--out", tmp_path / "cli.png", "--exr", tmp_path / "cli.exr")
    assert result.returncode == 0, result.stderr
    assert "weights: near 20" in result.stdout
    png = ibl.read_image(tmp_path / "cli.png").image
    assert (png.width, png.height) == (320, 240)
    assert (tmp_path / "cli.exr").stat().st_size > 0


def test_a_bad_job_names_its_field(tmp_path, run_cli):
    ibl.write_image(ibl.Image.from_array(np.full((48, 64, 3), 0.2, np.float32)), tmp_path / "local.exr")
    job = {"local_image": "local.exr",
           "camera": {"position": [0, 2.5, 3.5], "target": [0, 0.3, 0], "vertical_fov_degrees": 45,
                      "image_size": [640, 480]},
           "floor": {"albedo": [0.5, 0.5, 0.5]}}
    (tmp_path / "job.json").write_text(json.dumps(job))
    result = run_cli("composite", tmp_path / "job.json", "--out", tmp_path / "out.png")
    assert result.returncode == 2
    assert "job.json: camera.image_size" in result.stderr
    assert "Traceback" not in result.stderr
