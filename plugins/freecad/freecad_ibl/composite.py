"""Composite into photograph: the selected objects (or every visible one) put into an HDR photograph
by libibl's compositor (docs/compositing.md, the second paper): lit by the document's light setup
as distant light, with their shadows and reflected light on the photographed floor.

What the compositor needs and FreeCAD has, this module derives: the objects (saved as OBJ), the
camera (the 3D view's: align the view with the photograph first, at the photograph's size), the
floor (level with the objects' lowest point, four times their footprint) and the distant light
(the light setup's probe or sky, rotation and intensity baked into a lat-long EXR). What it
cannot derive the task panel asks for: the photograph. The floor's albedo is left to the
compositor to estimate from the photograph. The job is a file (docs/compositing.md) beside the
pictures, so `python3 -m ibl composite JOB` gives the same picture again."""

import json
import os

import ibl

from . import light_setup
from .preferences import Preferences
from .scene import SceneBuilder

#: Radiosity patches along the floor's side: fine enough for a contact shadow, few enough to
#: solve in seconds whatever the objects' size.
FLOOR_PATCHES = 48


def distant_probe(doc, folder, prefs):
    """The light setup's probe or sky (else the preferences'), turned and scaled as the setup
    says, as the lat-long EXR the compositor reads; its path."""
    job = ibl.RenderJob()
    if prefs.probe:
        job.probe = prefs.probe
    setup = light_setup.find(doc)
    if setup is not None:
        light_setup.apply(setup, job)
    probe = ibl.job_probe(job)
    if probe.layout != ibl.parse_layout("latlong") or probe.width > 2048:
        probe = probe.resampled("latlong", 2048, 1024)
    path = os.path.join(folder, f"{doc.Name}-distant.exr")
    ibl.write_image(ibl.Image.from_array(probe.radiance), path, ibl.ImageEncoding.Linear)
    return path


def make_job(doc, photograph, camera, objects=None, builder=None, prefs=None, folder=None):
    """Writes the composite job for `doc`'s `objects` (default: every visible one) seen by `camera`
    (an ibl.Camera) in `photograph`; returns the job file's path. Raises ibl.Error naming the
    photograph when it cannot be read, or the document when nothing visible has faces."""
    prefs = prefs or Preferences()
    builder = builder or SceneBuilder()
    folder = folder or os.path.join(prefs.output, "composite")
    os.makedirs(folder, exist_ok=True)
    photo = ibl.read_image(photograph).image
    scene = builder.build(doc, prefs.tolerance_mm, objects=objects)
    model = os.path.join(folder, f"{doc.Name}-objects.obj")
    ibl.save_scene(scene, model)

    low, high = scene.bounds().min, scene.bounds().max
    footprint = max(high[0] - low[0], high[2] - low[2], 0.05)
    size = 4.0 * footprint
    job = {
        "local_image": os.path.abspath(photograph),
        "camera": {"position": list(camera.position), "target": list(camera.target), "up": list(camera.up),
                   "vertical_fov_degrees": camera.vertical_fov_degrees, "image_size": [photo.width, photo.height]},
        "distant": {"image": distant_probe(doc, folder, prefs)},
        "objects": [{"model": model}],
        "floor": {"height": low[1], "center": [(low[0] + high[0]) / 2, (low[2] + high[2]) / 2], "size": [size, size]},
        "weights": {"near": 1, "distant": 1},
        "radiosity": {"patch_size": size / FLOOR_PATCHES},
    }
    path = os.path.join(folder, f"{doc.Name}-composite.json")
    temporary = path + ".tmp"
    with open(temporary, "w") as f:
        json.dump(job, f, indent=2)
    os.replace(temporary, path)
    return path


def outputs(job_path):
    """The composite's PNG and linear EXR beside its job."""
    base = os.path.splitext(job_path)[0]
    return base + ".png", base + ".exr"
