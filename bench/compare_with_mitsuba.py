"""libibl's renderer against Mitsuba 3's path tracer on a scene of our own, grey Lambertian: a small
court (a ground, two walls meeting at a corner, a box and a sphere, under a real probe) or, with
--scene cloister, the demo cloister seen from under its west arcade (an enclosed space lit
through arches, under the built-in sky; materials made grey, textures dropped). Prints relMSE
and HDR-FLIP of libibl's lights (defaults and other light counts and groups, the baked indirect
light off) against Mitsuba's direct lighting, and of libibl's defaults with and without the baked
indirect light against Mitsuba's full global illumination (with the mean luminance ratio), with
the frame and bake times; writes the images into --out.

It runs in two interpreters: libibl's module is built for Debian's /usr/bin/python3, Mitsuba and
flip-evaluator live wherever pip put them (a virtual environment). Run it with the latter:

    python3 -m venv /tmp/mts && /tmp/mts/bin/pip install mitsuba flip-evaluator numpy
    DRJIT_LIBLLVM_PATH=/usr/lib/x86_64-linux-gnu/libLLVM.so.19.1 \\
        /tmp/mts/bin/python bench/compare_with_mitsuba.py --build build

(Debian's libllvm19; LLVM 15 aborts in Dr.Jit.) Nothing here passes or fails.
"""

import argparse
import json
import math
import os
import pathlib
import subprocess
import sys
import textwrap

import numpy as np

# Each scene: its camera, image size and vertical field of view, and whether Mitsuba takes the
# model's faces flat (the court is boxes and a tessellated sphere with normals from a crease angle).
SCENES = {
    "court": {"probe": "/usr/share/blender/datafiles/studiolights/world/sunrise.exr", "width": 320, "height": 240,
              "fov": 50.0, "camera": {"position": [7.0, 4.0, 9.0], "target": [0.0, 0.8, 0.0], "up": [0.0, 1.0, 0.0]},
              "face_normals": True},
    "cloister": {"width": 320, "height": 180, "fov": 60.0,
                 "camera": {"position": [-12.0, 1.6, 12.0], "target": [-17.0, 2.5, -6.0], "up": [0.0, 1.0, 0.0]},
                 "face_normals": False},
}

# The demo cloister made grey and untextured, saved as OBJ, and its built-in sky as EXR, so that
# both renderers read the same files.
WRITE_CLOISTER = textwrap.dedent("""
    import sys, ibl
    scene = ibl.make_demo_scene()
    for m in scene.materials:
        m.diffuse, m.specular = (0.5, 0.5, 0.5), (0.0, 0.0, 0.0)
        m.diffuse_texture = m.bump_texture = m.normal_texture = m.specular_texture = -1
    scene.textures = []
    ibl.save_scene(scene, sys.argv[1])
    ibl.write_image(ibl.make_sky_probe(ibl.SkyOptions()).radiance, sys.argv[2])
""")


def box(lo, hi):
    """Quads of an axis-aligned box, outward, as (vertices, faces)."""
    (x0, y0, z0), (x1, y1, z1) = lo, hi
    v = [(x0, y0, z0), (x1, y0, z0), (x1, y1, z0), (x0, y1, z0), (x0, y0, z1), (x1, y0, z1), (x1, y1, z1), (x0, y1, z1)]
    f = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 4, 7, 3), (1, 2, 6, 5), (3, 7, 6, 2), (0, 1, 5, 4)]
    return v, f


def sphere(centre, radius, segments=64, rings=32):
    v, f = [], []
    for i in range(rings + 1):
        t = math.pi * i / rings
        for j in range(segments + 1):
            p = 2 * math.pi * j / segments
            v.append((centre[0] + radius * math.sin(t) * math.cos(p), centre[1] + radius * math.cos(t),
                      centre[2] - radius * math.sin(t) * math.sin(p)))
    for i in range(rings):
        for j in range(segments):
            a = i * (segments + 1) + j
            b = a + segments + 1
            f.append((a, b, b + 1, a + 1))
    return v, f


def write_court(path):
    """The court as one OBJ both renderers read: faces wound counter-clockwise from outside."""
    parts = [([(-8, 0, -8), (-8, 0, 8), (8, 0, 8), (8, 0, -8)], [(0, 1, 2, 3)]),  # ground, up
             box((-4, 0, -4), (4, 3, -3.6)),       # back wall
             box((-4, 0, -3.6), (-3.6, 3, 4)),     # left wall
             box((0.5, 0, -1.5), (2.0, 1.2, 0.0)),  # a block
             sphere((-1.2, 0.8, 0.8), 0.8)]
    lines, base = [], 1
    for vertices, faces in parts:
        lines += [f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in vertices]
        for face in faces:
            lines.append("f " + " ".join(str(base + k) for k in face))
        base += len(vertices)
    pathlib.Path(path).write_text("\n".join(lines) + "\n")


LIBIBL = textwrap.dedent("""
    import json, sys, time, ibl
    spec = json.loads(sys.argv[1])
    ctx = ibl.HeadlessGLContext.create()
    scene = ibl.load_scene(spec["model"], up_axis="y", crease_angle=30.0)
    for m in scene.materials:
        m.diffuse, m.specular = (0.5, 0.5, 0.5), (0.0, 0.0, 0.0)
    probe = ibl.Probe.load(spec["probe"])
    camera = ibl.Camera(position=spec["camera"]["position"], target=spec["camera"]["target"])
    camera.vertical_fov_degrees = spec["fov"]
    for run in spec["runs"]:
        lights = ibl.extract_lights(probe, method=run["method"], count=run["count"])
        rig = ibl.place_lights(lights, scene.bounds())
        renderer = ibl.Renderer(ibl.RenderOptions(width=spec["width"], height=spec["height"],
                                                  light_groups=run["groups"], shadowed_lights=run["shadowed"]))
        bake = 0.0
        if run.get("indirect"):
            start = time.time()
            shown, _ = ibl.bake_indirect_light(scene, rig)
            bake = time.time() - start
        else:
            shown = scene
        renderer.set_scene(shown)
        renderer.set_lights(rig)
        start = time.time()
        image = renderer.render(camera)
        first = time.time() - start
        start = time.time()
        image = renderer.render(camera)
        ibl.write_image(image, run["out"])
        print(json.dumps({"name": run["name"], "first": first, "next": time.time() - start, "bake": bake,
                          "groups": renderer.report.light_groups}), flush=True)
""")


def libibl_environment(build):
    return dict(os.environ, PYTHONPATH=str(pathlib.Path(build).resolve() / "python"))


def render_libibl(build, model, scene, runs):
    spec = {"model": str(model), "probe": scene["probe"], "camera": scene["camera"], "fov": scene["fov"],
            "width": scene["width"], "height": scene["height"], "runs": runs}
    out = subprocess.run(["/usr/bin/python3", "-c", LIBIBL, json.dumps(spec)], env=libibl_environment(build), check=True,
                         capture_output=True, text=True).stdout
    return {r["name"]: r for r in map(json.loads, out.split("\n")[:-1])}


def render_mitsuba(model, scene, spp, out, integrator):
    import mitsuba as mi
    mi.set_variant("llvm_ad_rgb")
    T = mi.ScalarTransform4f
    scene = mi.load_dict({
        "type": "scene",
        "integrator": integrator,
        "sensor": {"type": "perspective", "fov": scene["fov"], "fov_axis": "y",
                   "to_world": T().look_at(origin=scene["camera"]["position"], target=scene["camera"]["target"], up=scene["camera"]["up"]),
                   "film": {"type": "hdrfilm", "width": scene["width"], "height": scene["height"], "rfilter": {"type": "box"}},
                   "sampler": {"type": "independent", "sample_count": 32}},
        # Mitsuba's lat-long puts -Z at u = 0, libibl (Debevec's convention) at u = 0.5.
        "sky": {"type": "envmap", "filename": scene["probe"], "to_world": T().rotate([0, 1, 0], 180)},
        "model": {"type": "obj", "filename": str(model), "face_normals": scene["face_normals"],
                  "bsdf": {"type": "twosided", "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": 0.5}}}},
    })
    # In passes of 32 samples: one launch of all of them at once exhausts this machine's memory.
    passes = max(1, spp // 32)
    image = sum(np.asarray(mi.render(scene, spp=32, seed=k), dtype=np.float64) for k in range(passes)) / passes
    mi.Bitmap(image.astype(np.float32)).write(str(out))
    return image[..., :3].astype(np.float32)


def read_exr(path):
    import mitsuba as mi
    return np.asarray(mi.Bitmap(str(path)))[..., :3].astype(np.float32)


def rel_mse(test, reference):
    return float(np.mean((test - reference) ** 2 / (reference ** 2 + 1e-2)))


def hdr_flip(test, reference):
    import flip_evaluator as flip
    error_map, mean, _ = flip.evaluate(reference, test, "HDR")
    return float(mean)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--build", default="build", help="libibl's build folder (its python/ holds the module)")
    parser.add_argument("--out", default="/tmp/ibl-vs-mitsuba", help="where the images go")
    parser.add_argument("--spp", type=int, default=1024, help="the reference's samples a pixel")
    parser.add_argument("--scene", choices=sorted(SCENES), default="court", help="what to render (default court)")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    scene = dict(SCENES[args.scene])
    model = out / f"{args.scene}.obj"
    if args.scene == "court":
        write_court(model)
    else:
        scene["probe"] = str(out / "sky.exr")
        subprocess.run(["/usr/bin/python3", "-c", WRITE_CLOISTER, str(model), scene["probe"]],
                       env=libibl_environment(args.build), check=True)

    runs = [{"name": "defaults (256 median cut, 32 groups)", "method": "median-cut", "count": 0, "groups": 32, "shadowed": -1},
            {"name": "1024 median cut, 32 groups", "method": "median-cut", "count": 1024, "groups": 32, "shadowed": -1},
            {"name": "64 median cut, each alone, all shadowed", "method": "median-cut", "count": 64, "groups": 0, "shadowed": -1},
            {"name": "64 median cut, each alone, 16 shadowed (old default)", "method": "median-cut", "count": 64, "groups": 0,
             "shadowed": 16},
            {"name": "49 brightest, each alone (first paper)", "method": "brightest", "count": 49, "groups": 0, "shadowed": -1}]
    for k, run in enumerate(runs):
        run["out"] = str(out / f"libibl_{k}.exr")
    global_runs = [{"name": "defaults, indirect light baked", "method": "median-cut", "count": 0, "groups": 32,
                    "shadowed": -1, "indirect": True, "out": str(out / "libibl_indirect.exr")}]
    timings = render_libibl(args.build, model, scene, runs + global_runs)
    direct = render_mitsuba(model, scene, args.spp, out / "mitsuba.exr", {"type": "direct", "hide_emitters": True})
    print(f"{args.scene}, {scene['width']}x{scene['height']}, {scene['probe'].split('/')[-1]}; "
          f"reference: Mitsuba 3 direct lighting, {args.spp} spp\n")
    print(f"{'libibl, indirect light off':56s} {'relMSE':>9s} {'HDR-FLIP':>9s} {'first s':>8s} {'next s':>8s}")
    for run in runs:
        test = read_exr(run["out"])
        t = timings[run["name"]]
        print(f"{run['name']:56s} {rel_mse(test, direct):9.5f} {hdr_flip(test, direct):9.4f} "
              f"{t['first']:8.2f} {t['next']:8.2f}")

    full = render_mitsuba(model, scene, args.spp, out / "mitsuba_path.exr", {"type": "path", "max_depth": 16, "hide_emitters": True})
    print(f"\nreference: Mitsuba 3 path tracing (global illumination, 16 bounces), {args.spp} spp\n")
    print(f"{'libibl defaults':56s} {'relMSE':>9s} {'HDR-FLIP':>9s} {'mean/ref':>9s} {'bake s':>8s}")
    luminance = lambda x: float(np.mean(x @ np.array([0.2126, 0.7152, 0.0722])))
    for name, out_file in (("indirect light baked (the default)", global_runs[0]["out"]),
                           ("indirect light off", runs[0]["out"])):
        test = read_exr(out_file)
        bake = timings[global_runs[0]["name"]]["bake"] if out_file == global_runs[0]["out"] else 0.0
        print(f"{name:56s} {rel_mse(test, full):9.5f} {hdr_flip(test, full):9.4f} "
              f"{luminance(test) / luminance(full):9.4f} {bake:8.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
