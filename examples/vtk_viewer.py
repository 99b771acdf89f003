"""A VTK viewer lit by a light probe through libibl's render pass, with VTK's trackball camera.

    PYTHONPATH=build/python /usr/bin/python3 examples/vtk_viewer.py MODEL [--probe PROBE] [--up z]
        [--lights 64] [--no-ground] [--size 1280x720] [--offscreen OUT.png]

MODEL: any file VTK reads (STL, PLY, OBJ, VRML 2.0); PROBE: any probe libibl reads (none: its
built-in sky). A ground plane under the model catches its shadows. Drag to orbit, shift-drag to
pan, wheel to zoom, 'q' to quit. --offscreen renders one frame into a PNG instead of a window.
"""

import argparse
import pathlib
import sys

import vtk

from ibl_vtk import vtkIBLPass

READERS = {".stl": vtk.vtkSTLReader, ".ply": vtk.vtkPLYReader, ".obj": vtk.vtkOBJReader}


def add_model(renderer: vtk.vtkRenderer, path: pathlib.Path, up: str) -> None:
    """The model's actors, turned so that its up axis is VTK's (and libibl's) +Y."""
    if not path.exists():
        sys.exit(f"{path}: no such file")
    suffix = path.suffix.lower()
    if suffix in (".wrl", ".vrml"):
        importer = vtk.vtkVRMLImporter()
        importer.SetFileName(str(path))
        importer.SetRenderWindow(renderer.GetRenderWindow())
        importer.Update()
        actors = importer.GetRenderer().GetActors()
        actors.InitTraversal()
        found = [actors.GetNextActor() for _ in range(actors.GetNumberOfItems())]
        if importer.GetRenderer() is not renderer:
            for actor in found:
                renderer.AddActor(actor)
    elif suffix in READERS:
        reader = READERS[suffix]()
        reader.SetFileName(str(path))
        mapper = vtk.vtkPolyDataMapper()
        mapper.SetInputConnection(reader.GetOutputPort())
        actor = vtk.vtkActor()
        actor.SetMapper(mapper)
        actor.GetProperty().SetColor(0.8, 0.8, 0.78)
        renderer.AddActor(actor)
        found = [actor]
    else:
        sys.exit(f"{path}: VTK reads .stl, .ply, .obj and .wrl here, not {suffix}")
    if up == "z":
        for actor in found:
            actor.RotateX(-90)


def add_ground(renderer: vtk.vtkRenderer) -> None:
    """A matte square under the model, three times its footprint."""
    x0, x1, y0, _, z0, z1 = renderer.ComputeVisiblePropBounds()
    if x0 > x1:
        sys.exit("the model has nothing to show")
    cx, cz = (x0 + x1) / 2, (z0 + z1) / 2
    half = 1.5 * max(x1 - x0, z1 - z0)
    plane = vtk.vtkPlaneSource()
    plane.SetOrigin(cx - half, y0, cz - half)
    plane.SetPoint1(cx - half, y0, cz + half)
    plane.SetPoint2(cx + half, y0, cz - half)
    mapper = vtk.vtkPolyDataMapper()
    mapper.SetInputConnection(plane.GetOutputPort())
    ground = vtk.vtkActor()
    ground.SetMapper(mapper)
    ground.GetProperty().SetColor(0.6, 0.6, 0.6)
    ground.GetProperty().SetSpecular(0.0)
    renderer.AddActor(ground)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", type=pathlib.Path)
    parser.add_argument("--probe", help="light probe file (default: libibl's built-in sky)")
    parser.add_argument("--up", choices=["y", "z"], default="y", help="the model's up axis")
    parser.add_argument("--lights", type=int, default=0, help="lights in the probe (0: the method's default)")
    parser.add_argument("--no-ground", action="store_true", help="no ground plane under the model")
    parser.add_argument("--size", default="1280x720", help="window size WxH")
    parser.add_argument("--offscreen", metavar="OUT.png", help="render one frame into a PNG and exit")
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.lower().split("x"))

    window = vtk.vtkRenderWindow()
    window.SetSize(width, height)
    window.SetWindowName(f"libibl: {args.model.name}")
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.32, 0.34, 0.43)
    window.AddRenderer(renderer)
    add_model(renderer, args.model, args.up)
    if not args.no_ground:
        add_ground(renderer)

    ibl_pass = vtkIBLPass()
    if args.probe:
        ibl_pass.SetProbeFileName(args.probe)
    ibl_pass.SetNumberOfLights(args.lights)
    renderer.SetPass(ibl_pass)

    caption = vtk.vtkTextActor()
    caption.SetInput(f"{args.model.name}, lit by {pathlib.Path(args.probe).name if args.probe else 'the built-in sky'}")
    caption.GetTextProperty().SetFontSize(16)
    caption.SetPosition(8, 8)
    renderer.AddActor2D(caption)

    renderer.ResetCamera()
    camera = renderer.GetActiveCamera()
    camera.Azimuth(30)
    camera.Elevation(20)
    renderer.ResetCameraClippingRange()

    if args.offscreen:
        window.SetOffScreenRendering(1)
        window.Render()
        grab = vtk.vtkWindowToImageFilter()
        grab.SetInput(window)
        writer = vtk.vtkPNGWriter()
        writer.SetFileName(args.offscreen)
        writer.SetInputConnection(grab.GetOutputPort())
        writer.Write()
        print(f"wrote {args.offscreen}: {ibl_pass.GetNumberOfLitActors()} actors lit, {ibl_pass.GetGLDescription()}")
        return
    interactor = vtk.vtkRenderWindowInteractor()
    interactor.SetRenderWindow(window)
    interactor.SetInteractorStyle(vtk.vtkInteractorStyleTrackballCamera())
    window.Render()
    interactor.Start()


if __name__ == "__main__":
    main()
