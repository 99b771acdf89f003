"""Time from FreeCAD's Render view command to the picture, on an Arch building of about 50 000
triangles made here (walls with windows, slabs, round columns), split into tessellation, scene
upload, render and tone map: 1280x720 with 64 lights and 16 shadowed (issue 11's setting), then
the workbench's defaults, then the same again with every object's tessellation cached (a second
render of an unchanged model). Runs in FreeCAD's own interpreter:

    PYTHONPATH=build/python freecadcmd bench/bench_freecad.py

The built-in sky lights it (no file needed); the camera is a three-quarter view of the building.
"""

import math
import os
import sys
import tempfile
import time
import traceback

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "plugins", "freecad"))


def building(doc, floors=5, bays=8):
    """Walls round a 24 m x 12 m plan on every floor, windows in the long walls, a slab under each
    floor and a roof slab, and a row of round columns along each long side."""
    import Arch
    import Draft
    import FreeCAD as App

    length, depth, storey = 24000, 12000, 3200
    for f in range(floors + 1):
        slab = Arch.makeStructure(length=length + 600, width=depth + 600, height=250)
        slab.Placement.Base = App.Vector(length / 2, depth / 2, f * storey - 250)
    for f in range(floors):
        z = f * storey
        plan = Draft.makeWire([App.Vector(0, 0, z), App.Vector(length, 0, z), App.Vector(length, depth, z),
                               App.Vector(0, depth, z)], closed=True)
        plan.Visibility = False  # as Arch hides a wall's baseline in the GUI
        wall = Arch.makeWall(plan, width=300, height=storey - 250)
        windows = []
        for side, y in ((0, 0), (1, depth)):
            for b in range(bays):
                x = (b + 0.5) * length / bays - 700
                w = Arch.makeWindowPreset("Open 1-pane", width=1400, height=1500, h1=100, h2=100, h3=100, w1=200,
                                          w2=100, o1=0, o2=100,
                                          placement=App.Placement(App.Vector(x, y, z + 900),
                                                                  App.Rotation(App.Vector(1, 0, 0), 90)))
                windows.append(w)
        for w in windows:
            w.Hosts = [wall]
        for side, y in ((0, -1500), (1, depth + 1500)):
            for b in range(bays + 1):
                column = doc.addObject("Part::Cylinder", f"Column{f}_{side}_{b}")
                column.Radius, column.Height = 250, storey - 250
                column.Placement.Base = App.Vector(b * length / bays, y, z)
    doc.recompute()


def main():
    import FreeCAD as App

    import ibl
    from freecad_ibl import camera, render, scene
    from freecad_ibl.preferences import Preferences

    doc = App.newDocument("Bench")
    t = time.perf_counter()
    building(doc)
    print(f"building made in {time.perf_counter() - t:.1f} s")
    view = camera.camera_from_view((-14000, -26000, 19000), look_at((-14000, -26000, 19000), (12000, 6000, 3000)),
                                   math.dist((-14000, -26000, 19000), (12000, 6000, 3000)),
                                   height_angle=math.radians(45))
    print(f"\n{'1280x720':34s} {'triangles':>9s} {'tessellate':>10s} {'upload':>7s} {'render':>7s} {'tone map':>8s}"
          f" {'to picture':>10s}")
    with tempfile.TemporaryDirectory() as folder:
        builder = scene.SceneBuilder()
        for label, lights, shadowed, fresh in (("64 lights, 16 shadowed", 64, 16, True),
                                               ("defaults (256, all shadowed)", 0, -1, True),
                                               ("defaults, tessellation cached", 0, -1, False)):
            if fresh:
                builder = scene.SceneBuilder()
            prefs = Preferences()
            prefs.output, prefs.lights, prefs.shadowed_lights, prefs.probe = folder, lights, shadowed, ""
            start = time.perf_counter()
            job, the_scene = render.prepare(doc, view, (1280, 720), builder, prefs)
            tessellation = time.perf_counter() - start
            seconds = {}
            result = ibl.run_render_job(job, lambda s: seconds.__setitem__(s.stage.split(" ")[0], s.seconds) if s.done else None,
                               scene=the_scene)
            total = time.perf_counter() - start
            print(f"{label:34s} {the_scene.triangle_count():9d} {tessellation:9.2f}s {seconds['uploading']:6.2f}s "
                  f"{seconds['rendering']:6.2f}s {seconds['tone']:7.2f}s {total:9.2f}s")
    print(f"GL: {result.gl}")


def look_at(eye, target):
    """The App.Rotation of a Coin camera at `eye` looking at `target` with FreeCAD's Z up."""
    import FreeCAD as App

    forward = App.Vector(*target) - App.Vector(*eye)
    forward.normalize()
    right = forward.cross(App.Vector(0, 0, 1))
    right.normalize()
    up = right.cross(forward)
    # Columns: the camera's +X (right), +Y (up) and +Z (backwards) in the world.
    m = App.Matrix(right.x, up.x, -forward.x, 0, right.y, up.y, -forward.y, 0, right.z, up.z, -forward.z, 0)
    return App.Rotation(m)


try:
    main()
    status = 0
except BaseException:
    traceback.print_exc()
    status = 1
sys.stdout.flush()
os._exit(status)
