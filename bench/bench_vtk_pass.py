"""Frame time of an interactive orbit at 1280x720 in a VTK window: vtkIBLPass with 64 lights and 16
shadowed (issue 12's setting) and with its defaults, against the same scene with VTK's own
image-based lighting (PBR, no shadows from the probe) and with VTK's vtkShadowMapPass and one
light, measured in the same run; also the pass's quick frames while an interactor moves the
camera (InteractiveResolution, half the width and height). Under Xvfb (Debian's VTK draws through X11):

    PYTHONPATH=build/python xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" /usr/bin/python3 bench/bench_vtk_pass.py \
        [MODEL.wrl|.stl|.ply|.obj] [--probe PROBE] [--frames 10]

The model defaults to the teapot of $IBL_DATA_DIR (../shared/data) on a ground plane; the probe to
Blender's courtyard.exr. The first frame (scene conversion, lights, shadow maps) is reported apart.
"""

import argparse
import os
import pathlib
import sys
import time

import numpy as np
import vtk
from vtk.util.numpy_support import numpy_to_vtk

import ibl
from ibl_vtk import vtkIBLPass

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "examples"))
from vtk_viewer import add_ground, add_model  # noqa: E402  (the example's scene building)


def probe_texture(path: str) -> vtk.vtkTexture:
    """The probe as VTK's IBL takes it: an equirectangular float texture (libibl reads the file)."""
    probe = ibl.Probe.load(path).resampled("latlong", 1024, 512)
    radiance = np.asarray(probe.radiance)
    h, w, _ = radiance.shape
    image = vtk.vtkImageData()
    image.SetDimensions(w, h, 1)
    image.GetPointData().SetScalars(numpy_to_vtk(np.ascontiguousarray(radiance[::-1].reshape(-1, 3)), deep=True))
    texture = vtk.vtkTexture()
    texture.SetInputData(image)
    texture.MipmapOn()
    texture.InterpolateOn()
    return texture


def orbit(window, renderer, frames):
    """Seconds of the first frame and the mean of the next `frames`, each after a 10-degree turn."""
    camera = renderer.GetActiveCamera()
    start = time.perf_counter()
    window.Render()
    first = time.perf_counter() - start
    start = time.perf_counter()
    for _ in range(frames):
        camera.Azimuth(10)
        renderer.ResetCameraClippingRange()
        window.Render()
    return first, (time.perf_counter() - start) / frames


def scene(model, up, size):
    window = vtk.vtkRenderWindow()
    window.SetSize(*size)
    window.SetOffScreenRendering(1)
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.32, 0.34, 0.43)
    window.AddRenderer(renderer)
    add_model(renderer, model, up)
    add_ground(renderer)
    renderer.ResetCamera()
    renderer.GetActiveCamera().Elevation(20)
    renderer.ResetCameraClippingRange()
    return window, renderer


def main() -> None:
    data = pathlib.Path(os.environ.get("IBL_DATA_DIR", HERE.parent.parent / "shared" / "data"))
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", nargs="?", type=pathlib.Path,
                        default=data / "models/cge_demo_models/vrml_2/teapot.wrl")
    parser.add_argument("--probe", default="/usr/share/blender/datafiles/studiolights/world/courtyard.exr")
    parser.add_argument("--up", choices=["y", "z"], default="y")
    parser.add_argument("--frames", type=int, default=10)
    parser.add_argument("--size", default="1280x720")
    args = parser.parse_args()
    size = tuple(int(v) for v in args.size.split("x"))

    rows, gl = [], []

    def ibl_pass(lights, shadowed, interactive=False):
        window, renderer = scene(args.model, args.up, size)
        if interactive:
            window.SetDesiredUpdateRate(15.0)  # as an interactor sets it while the camera moves
        p = vtkIBLPass()
        p.SetProbeFileName(args.probe)
        if lights:
            p.SetNumberOfLights(lights)
            p.SetNumberOfShadowedLights(shadowed)
        renderer.SetPass(p)
        first, later = orbit(window, renderer, args.frames)
        gl.append(p.GetGLDescription())
        return first, later, f"{p.GetSceneConversions()} conversion(s), {p.GetShadowMapUpdates()} shadow-map draw(s)"

    def vtk_ibl():
        window, renderer = scene(args.model, args.up, size)
        actors = renderer.GetActors()
        actors.InitTraversal()
        for _ in range(actors.GetNumberOfItems()):
            prop = actors.GetNextActor().GetProperty()
            prop.SetInterpolationToPBR()
            prop.SetRoughness(0.6)
        renderer.UseImageBasedLightingOn()
        renderer.SetEnvironmentTexture(probe_texture(args.probe))
        first, later = orbit(window, renderer, args.frames)
        return first, later, "no shadows from the probe"

    def shadow_map_pass():
        window, renderer = scene(args.model, args.up, size)
        light = vtk.vtkLight()
        light.SetLightTypeToSceneLight()
        light.SetPositional(True)
        light.SetConeAngle(60)
        x0, x1, y0, y1, z0, z1 = renderer.ComputeVisiblePropBounds()
        light.SetFocalPoint((x0 + x1) / 2, y0, (z0 + z1) / 2)
        light.SetPosition(x1 * 2, y1 * 3, z1 * 2)
        renderer.AddLight(light)
        shadows = vtk.vtkShadowMapPass()
        passes = vtk.vtkRenderPassCollection()
        passes.AddItem(shadows.GetShadowMapBakerPass())
        passes.AddItem(shadows)
        sequence = vtk.vtkSequencePass()
        sequence.SetPasses(passes)
        camera_pass = vtk.vtkCameraPass()
        camera_pass.SetDelegatePass(sequence)
        renderer.SetPass(camera_pass)
        first, later = orbit(window, renderer, args.frames)
        return first, later, "one light"

    for name, run in [("vtkIBLPass, 64 lights, 16 shadowed", lambda: ibl_pass(64, 16)),
                      ("vtkIBLPass, defaults (all shadowed)", lambda: ibl_pass(0, -1)),
                      ("vtkIBLPass, defaults, interacting", lambda: ibl_pass(0, -1, True)),
                      ("VTK's own IBL (PBR)", vtk_ibl),
                      ("vtkShadowMapPass + 1 light", shadow_map_pass)]:
        first, later, note = run()
        rows.append((name, first, later, note))
    baseline = rows[3][2]
    print(f"{args.model.name}, {args.size}, {args.frames} orbit frames; {gl[0]}")
    print(f"{'':40s} {'first s':>8s} {'frame ms':>9s} {'x VTK IBL':>9s}")
    for name, first, later, note in rows:
        print(f"{name:40s} {first:8.2f} {later * 1000:9.0f} {later / baseline:9.2f}  {note}")


if __name__ == "__main__":
    main()
