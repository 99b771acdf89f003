"""examples/composite_desk.py on the real photograph Desk.exr (docs/compositing.md): the camera fit,
the composite left alone far from the object, the mask over the object, its shadow on the desk, and a
clear message without the data."""

import math
import os
import pathlib
import re
import subprocess
import sys

import numpy as np

import ibl

EXAMPLE = pathlib.Path(__file__).resolve().parents[2] / "examples" / "composite_desk.py"
sys.path.insert(0, str(EXAMPLE.parent))
import composite_desk  # noqa: E402  (its constants: the box's place)


def run_example(*args, env_extra=None):
    env = {**os.environ, "PYTHONPATH": str(pathlib.Path(ibl.__file__).resolve().parents[1]), **(env_extra or {})}
    return subprocess.run([sys.executable, str(EXAMPLE), *map(str, args)], capture_output=True, text=True,
                          env=env, timeout=600)


def test_the_desk_example_puts_a_box_on_the_real_desk(tmp_path, data_file):
    photo_path = data_file("photos/Desk.exr")
    made = run_example(tmp_path, "--photo", photo_path)
    assert made.returncode == 0, made.stderr
    rms = float(re.search(r"camera: RMS ([0-9.]+) px", made.stdout).group(1))
    assert rms < 2.0
    assert (tmp_path / "composite.png").stat().st_size > 0 and (tmp_path / "composite.exr").stat().st_size > 0

    result = ibl.composite_job(tmp_path / "job.json")
    assert result["camera_fit"].rms_px < 2.0
    assert 0 < result["near_weight"] and all(0 < a < 0.95 for a in result["floor_albedo"])
    layers = {name: np.asarray(image) for name, image in result["layers"].items()}
    photo = ibl.read_image(photo_path).image.array[..., :3]
    composite, mask = layers["composite"], layers["mask"][..., 0]

    # The box's corners project inside the mask's bounding box, and its centre is fully covered.
    camera, size = result["camera_fit"].camera, (composite.shape[1], composite.shape[0])
    bx, bz = composite_desk.BOX_AT
    centre = ibl.project_to_pixel(camera, size, (bx, 0.045, bz))
    assert mask[int(centre[1]), int(centre[0])] == 1.0
    ys, xs = np.nonzero(mask > 0)
    for dy in (0.0, 0.09, 0.14):
        for a in range(0, 360, 45):
            px = ibl.project_to_pixel(camera, size, (bx + 0.03 * math.cos(math.radians(a)), dy,
                                                     bz + 0.03 * math.sin(math.radians(a))))
            assert xs.min() <= px[0] <= xs.max() + 1 and ys.min() <= px[1] <= ys.max() + 1

    # Far from the object (150 px beyond the mask's box) the composite is the photograph: exactly
    # where no desk is seen (window, railing), within 1% on the desk (the box takes a little of the
    # light everywhere on it: the solves differ by that, not by noise).
    far = np.ones(mask.shape, bool)
    far[max(ys.min() - 150, 0):ys.max() + 150, max(xs.min() - 150, 0):xs.max() + 150] = False
    desk = layers["e2_without"][..., 1] > 0
    np.testing.assert_array_equal(composite[far & ~desk], photo[far & ~desk])
    np.testing.assert_allclose(composite[far & desk], photo[far & desk], rtol=0.01, atol=1e-6)

    # The shadow: 8 cm in front of the box's centre (the side away from the window, towards the
    # camera; the box reaches 6 cm that way) the desk loses much of the window's light.
    shade = ibl.project_to_pixel(camera, size, (bx, 0.0, bz + 0.08))
    x, y = int(shade[0]), int(shade[1])
    assert mask[y, x] == 0
    lum = lambda p: float(np.dot(p, [0.2126, 0.7152, 0.0722]))  # noqa: E731
    assert lum(composite[y, x]) / lum(photo[y, x]) < 0.9


def test_the_desk_example_says_when_the_photograph_is_missing(tmp_path):
    made = run_example(tmp_path / "out", env_extra={"IBL_DATA_DIR": str(tmp_path / "nowhere")})
    assert made.returncode == 2
    assert "Desk.exr is missing" in made.stderr and "IBL_DATA_DIR" in made.stderr
    assert "Traceback" not in made.stderr
