"""The render job for a FreeCAD document: its scene, a camera, the preferences, and the files it
writes; no GUI, so the tests and macros run it headless."""

import datetime
import os

import ibl

from . import light_setup
from .preferences import Preferences
from .scene import SceneBuilder, view_provider_look


def make_job(prefs, camera, size, image_base):
    """A RenderJob from the preferences for `camera` at `size` (width, height), writing
    `image_base`.png (tone mapped) and `image_base`.exr (linear HDR)."""
    job = ibl.RenderJob()
    if prefs.probe:
        job.probe = prefs.probe
    job.lights.method = ibl.parse_method(prefs.method)
    job.lights.count = prefs.lights
    job.render.width, job.render.height = size
    job.render.shadowed_lights = prefs.shadowed_lights
    job.view = camera
    job.tone.op = ibl.parse_tone_operator(prefs.tone)
    job.image = image_base + ".png"
    job.hdr = image_base + ".exr"
    return job


def output_base(prefs, doc):
    """Where a picture of `doc` is saved: the output folder, the document's name and the time."""
    os.makedirs(prefs.output, exist_ok=True)
    stamp = datetime.datetime.now().strftime("%Y%m%d-%H%M%S")
    return os.path.join(prefs.output, f"{doc.Name}-{stamp}")


def prepare(doc, camera, size, builder=None, prefs=None, look=view_provider_look, progress=None):
    """The job and the scene that render `doc`'s visible objects from `camera` at `size`, lit as
    the document's light setup says (else as the preferences say): the document's part, done
    where FreeCAD's objects may be read (its main thread).
    `progress(done, total, name)` is called before each object is tessellated."""
    prefs = prefs or Preferences()
    builder = builder or SceneBuilder()
    scene = builder.build(doc, prefs.tolerance_mm, look, progress=progress)
    job = make_job(prefs, camera, size, output_base(prefs, doc))
    setup = light_setup.find(doc)
    if setup is not None:
        light_setup.apply(setup, job)
    return job, scene


def render_document(doc, camera, size, builder=None, prefs=None, look=view_provider_look):
    """Renders `doc` as Render view does, all on this thread, and returns the
    ibl.RenderJobResult, the scene it rendered and the picture's file (PNG; the linear EXR beside
    it)."""
    job, scene = prepare(doc, camera, size, builder, prefs, look)
    return ibl.run_render_job(job, scene=scene), scene, str(job.image)
