"""Put a virtual box into an HDR photograph lit by a distant probe and a near lamp (the second
paper; docs/compositing.md).

    python3 examples/composite_scene.py [OUT_DIR] [--probe PROBE.exr]

The project has no photograph with a matching mirror-ball probe, so the example makes its own: the
empty floor as the radiosity solve sees it under one of Blender's CC0 probes and a lamp, at near
weight 20. It then composes a box into that "photograph" with the near weight left "auto" and the
floor albedo left out, and prints what it found (weight 20, albedo 0.5, up to the solve's error).
The same job runs from the shell as

    python3 -m ibl composite OUT_DIR/job.json --out OUT_DIR/composite.png --exr OUT_DIR/composite.exr
"""
from __future__ import annotations

import argparse
import json
import math
import pathlib

import numpy as np

import ibl

BLENDER_PROBE = "/usr/share/blender/datafiles/studiolights/world/courtyard.exr"
WIDTH, HEIGHT = 320, 240
MADE_WEIGHT = 20.0  # The near weight the "photograph" is made with, which "auto" should find.


def quad(corner, u, v):
    """The four corners of a parallelogram, counter-clockwise seen from its front (u × v)."""
    c, u, v = np.array(corner, float), np.array(u, float), np.array(v, float)
    return [c, c + u, c + u + v, c + v]


def write_obj(path: pathlib.Path, parts: dict[str, tuple[list, tuple]]) -> None:
    """An OBJ with one object and material per part: name -> (quads, diffuse RGB)."""
    mtl = path.with_suffix(".mtl")
    lines, materials, base = [f"mtllib {mtl.name}"], [], 1
    for name, (quads, rgb) in parts.items():
        materials += [f"newmtl {name}", "Kd {} {} {}".format(*rgb)]
        lines += [f"o {name}", f"usemtl {name}"]
        for q in quads:
            lines += ["v {} {} {}".format(*p) for p in q]
            lines.append(f"f {base} {base + 1} {base + 2} {base + 3}")
            base += 4
    path.write_text("\n".join(lines) + "\n")
    mtl.write_text("\n".join(materials) + "\n")


def box_quads(half: float) -> list:
    """A cube of half-size `half` standing on y = 0, faces outwards."""
    h, s = half, 2 * half
    return [quad((-h, 0, h), (s, 0, 0), (0, s, 0)), quad((h, 0, -h), (-s, 0, 0), (0, s, 0)),
            quad((h, 0, h), (0, 0, -s), (0, s, 0)), quad((-h, 0, -h), (0, 0, s), (0, s, 0)),
            quad((-h, s, h), (s, 0, 0), (0, 0, -s)), quad((-h, 0, -h), (s, 0, 0), (0, 0, s))]


def job(local: str, probe: str, weight, objects: list, floor_albedo=None) -> dict:
    floor = {"height": 0.0, "size": [3.0, 3.0]}
    if floor_albedo is not None:
        floor["albedo"] = [floor_albedo] * 3
    return {
        "local_image": local,
        "camera": {"position": [0, 2.5, 3.5], "target": [0, 0.3, 0], "vertical_fov_degrees": 45,
                   "image_size": [WIDTH, HEIGHT]},
        "distant": {"image": probe, "rotation_degrees": 0},
        "objects": objects,
        "lamps": [{"model": "lamp.obj", "translation": [-1.2, 0, 0], "light_materials": ["bulb"]}],
        "floor": floor,
        "weights": {"near": weight, "distant": 1.0},
        "radiosity": {"patch_size": 0.15, "threshold": 1e-4, "hemisphere_subdivision": 3},
        "supersampling": 3,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="composite-example", help="output folder")
    parser.add_argument("--probe", default=BLENDER_PROBE, help="distant probe (default: Blender's courtyard)")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    probe = str(pathlib.Path(args.probe).resolve())

    write_obj(out / "box.obj", {"box": (box_quads(0.2), (0.7, 0.5, 0.3))})
    # The bulb faces down, the shade above it faces up; only the bulb is a light part.
    write_obj(out / "lamp.obj", {"bulb": ([quad((-0.1, 1.5, -0.1), (0.2, 0, 0), (0, 0, 0.2))], (0.0, 0.0, 0.0)),
                                 "shade": ([quad((-0.15, 1.55, -0.15), (0, 0, 0.3), (0.3, 0, 0))], (0.6, 0.6, 0.6))})

    # 1. The "photograph": a white frame (the lamp glows 1.0 in it) whose floor pixels are the
    #    empty floor's radiance B / π at near weight 2, floor albedo 0.5.
    ibl.write_image(ibl.Image.from_array(np.ones((HEIGHT, WIDTH, 3), np.float32)), out / "white.exr")
    (out / "photo-job.json").write_text(json.dumps(job("white.exr", probe, MADE_WEIGHT, [], 0.5), indent=2))
    empty = ibl.composite_job(out / "photo-job.json")
    floor = np.asarray(empty["layers"]["e2_without"])
    photo = np.where(floor > 0, floor / math.pi, 1.0).astype(np.float32)
    ibl.write_image(ibl.Image.from_array(photo), out / "photo.exr")

    # 2. The composite: a box on the floor; the weight and the albedo are left to be found.
    box = [{"model": "box.obj", "translation": [0, 0, 0], "rotation_y_degrees": 20, "scale": 1}]
    (out / "job.json").write_text(json.dumps(job("photo.exr", probe, "auto", box), indent=2))
    facts = ibl.composite_job(out / "job.json", png=out / "composite.png", exr=out / "composite.exr")
    print(f"near weight found: {facts['near_weight']:.3f} (made with {MADE_WEIGHT:g})")
    print("floor albedo found: " + ", ".join(f"{a:.3f}" for a in facts["floor_albedo"]) + " (made with 0.5)")
    print(f"wrote {out / 'composite.png'} and {out / 'composite.exr'}")


if __name__ == "__main__":
    main()
