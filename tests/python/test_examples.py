"""The scripts under examples/ run as a user would run them, on real data."""

import json
import os
import pathlib
import subprocess
import sys

import ibl

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples"


def run_example(name, *args, cwd):
    package_root = str(pathlib.Path(ibl.__file__).resolve().parents[1])
    env = {**os.environ, "PYTHONPATH": package_root}
    return subprocess.run([sys.executable, str(EXAMPLES / name), *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, env=env, timeout=600)


def test_probe_lights_compares_methods_and_saves_the_best(blender_probe, tmp_path):
    result = run_example("probe_lights.py", blender_probe("sunset"), tmp_path / "lights.json", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    for method in ("brightest", "median-cut", "lloyd"):
        assert method in result.stdout
    saved = json.loads((tmp_path / "lights.json").read_text())
    assert saved["format"] == "libibl.lightset" and len(saved["lights"]) > 0


def test_light_a_model_renders_a_picture(data_file, blender_probe, tmp_path):
    out = tmp_path / "cornell.png"
    result = run_example("light_a_model.py", data_file("models/cornellbox_obj/CornellBox-Original.obj"),
                         blender_probe("sunrise"), out, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    image = ibl.read_image(out).image
    assert (image.width, image.height) == (640, 360)
    pixels = image.array
    assert pixels.max() > 0.2  # lit, not black
