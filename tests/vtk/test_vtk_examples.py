"""The VTK examples as a user runs them, one frame into a PNG: examples/vtk_viewer.py on real
models (VRML, STL) with a real probe, and the C++ example CMake builds. Pictures are written
under pytest's tmp_path; a person can look at them there."""

import os
import pathlib
import subprocess
import sys

import numpy as np

import ibl

EXAMPLES = pathlib.Path(__file__).resolve().parents[2] / "examples"


def picture(path) -> np.ndarray:
    return np.asarray(ibl.read_image(path).image)


def check_lit(path):
    """A frame with a lit model and a ground in it: not flat, not black, not white."""
    image = picture(path)
    assert image.shape[2] >= 3
    assert 0.1 < image.mean() < 0.9
    assert image.std() > 0.05


def run(args):
    result = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    return result.stdout


def test_the_python_viewer_lights_a_vrml_model_with_a_probe(data_file, blender_probe, tmp_path):
    out = tmp_path / "teapot.png"
    stdout = run([sys.executable, str(EXAMPLES / "vtk_viewer.py"), str(data_file("models/cge_demo_models/vrml_2/teapot.wrl")),
                  "--probe", str(blender_probe("courtyard")), "--size", "480x270", "--offscreen", str(out)])
    assert "2 actors lit" in stdout  # the teapot and the ground
    check_lit(out)


def test_the_python_viewer_lights_an_stl_model_with_the_built_in_sky(require_file, tmp_path):
    out = tmp_path / "wuson.png"
    model = require_file(pathlib.Path("/usr/share/assimp/models/STL/Wuson.stl"))
    run([sys.executable, str(EXAMPLES / "vtk_viewer.py"), str(model), "--size", "480x270", "--offscreen", str(out)])
    check_lit(out)


def test_the_python_viewer_refuses_a_missing_model(tmp_path):
    result = subprocess.run([sys.executable, str(EXAMPLES / "vtk_viewer.py"), str(tmp_path / "none.stl")],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode != 0 and "none.stl: no such file" in result.stderr


def test_the_cpp_example_lights_its_sphere(blender_probe, tmp_path):
    out = tmp_path / "cpp.png"
    stdout = run([os.environ["IBL_VTK_EXAMPLE"], str(blender_probe("sunset")), "--offscreen", str(out)])
    assert "2 actors lit" in stdout
    check_lit(out)
