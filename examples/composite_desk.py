"""Put a virtual box into a real HDR photograph: the desk and stained-glass window of Desk.exr
(openexr-images, BSD-3; /work/shared/data/SOURCES.md section 5; docs/compositing.md).

    python3 examples/composite_desk.py [OUT_DIR] [--photo Desk.exr]

The photograph is found as the tests find their data: $IBL_DATA_DIR/photos/Desk.exr, else
../shared/data/photos/Desk.exr beside the checkout. No light probe was taken with it, so:

- **World frame** (metres, +Y up): the desk top is the floor, y = 0. The origin is the far-left
  corner of the open guest book's cover; x runs along the desk's long edge (to the right in the
  photo), z across the desk towards the camera. The book lies turned 27 degrees to the desk
  (BOOK_TURN; measured by back-projecting the desk's front and back edges through a first solve
  in the book's own frame: both came out parallel, 27 degrees to the book's edges, 0.60 m apart).
- **Assumed sizes**: the open book (cover) is 0.45 m wide (fore-edge to fore-edge) by 0.18 m
  along the spine; 0.18 is the aspect the photo itself asks for (a 0.45 x 0.30 book leaves the
  solve at 5.6 px RMS and a telephoto lens; 0.18 gives under 1 px and a 33 degree lens). Only the
  scale (the 0.45) is a guess: a bigger book moves the whole scene away from the camera.
  The right page block is 5 mm thick, its top page set in 3 mm from the cover's edge.
- **Camera**: six point pairs measured on the photo (the tone-mapped image viewed zoomed): the
  cover's three visible corners, the spine's near end and the right page's two outer corners
  (nearly coplanar: the solver tries lenses of 15 to 100 degrees from around the points, so no
  start camera is needed).
- **Window**: the near "lamp", a vertical quad 0.5 m behind the book's far corner, parallel to the
  desk edge, covering the glass the camera sees above the railing (its left and right edges, the
  top right corner, the railing's top). Its material `glass` is the light part, so its E1 comes
  from the photograph's window pixels (the paper's method); it is cut into a 6 x 6 grid so that
  those pixels are sampled over the whole window, not at four corners.
- **Distant light**: the room behind the camera is unknown; a uniform sky (AMBIENT) at weight 1
  stands for it. With the floor albedo left out, that fixed level sets the scale and "auto" finds
  the window's weight and the desk's albedo (docs/compositing.md, Weights). The level is a choice:
  0.05 and 0.2 drive the albedo to its 0.95 ceiling; 0.5 gives a near weight of 0.32 and a desk
  albedo of about 0.40, 0.46, 0.42 (the photo's colour balance).
- **Object**: a 9 cm box (terracotta red) with a 5 cm box on top, on the desk right of the book.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import pathlib
import sys
import time

import numpy as np

import ibl

WIDTH, HEIGHT = 644, 874  # Desk.exr
BOOK_W, BOOK_H = 0.45, 0.18  # open cover: width (fore-edge to fore-edge), length along the spine
BOOK_TURN = 27.0  # degrees between the book's width and the desk's long edge
PAGES, INSET = 0.005, 0.003  # right page block: thickness, top page set in from the cover
AMBIENT = 0.5  # radiance of the uniform sky standing for the room behind the camera
WINDOW_Z, WINDOW_X, WINDOW_Y = -0.50, (0.12, 0.80), (0.06, 0.64)  # the glass, desk frame
BOX_AT = (0.57, -0.19)  # the object's centre on the desk (x, z)

# Pixel (x, y; row 0 at the top, pixel centres at .5) -> point in the book's frame (x across the
# open book, z along the spine towards the camera, origin at the cover's far-left corner).
BOOK_POINTS = [
    ((121.5, 615.0), (0.0, 0.0, 0.0)),                              # cover, far-left corner
    ((239.5, 651.5), (0.0, 0.0, BOOK_H)),                           # cover, near-left corner
    ((490.5, 552.0), (BOOK_W, 0.0, BOOK_H)),                        # cover, near-right corner
    ((378.0, 597.0), (BOOK_W / 2, 0.0, BOOK_H)),                    # spine, near end
    ((487.0, 550.0), (BOOK_W - INSET, PAGES, BOOK_H - INSET)),      # right page, near corner
    ((378.5, 523.0), (BOOK_W - INSET, PAGES, INSET)),               # right page, far corner
]


def data_dir() -> pathlib.Path:
    """$IBL_DATA_DIR, or ../shared/data beside the checkout (as tests/python/conftest.py)."""
    if os.environ.get("IBL_DATA_DIR"):
        return pathlib.Path(os.environ["IBL_DATA_DIR"])
    return pathlib.Path(__file__).resolve().parents[1] / ".." / "shared" / "data"


def to_desk(p) -> list[float]:
    """A point of the book's frame in the world (desk) frame: turned BOOK_TURN about +Y."""
    a = math.radians(BOOK_TURN)
    x, y, z = p
    return [round(x * math.cos(a) + z * math.sin(a), 6), y, round(-x * math.sin(a) + z * math.cos(a), 6)]


def write_obj(path: pathlib.Path, parts: dict[str, tuple[list, tuple]]) -> None:
    """An OBJ with one object and material per part: name -> (quads, diffuse RGB); each quad's
    corners counter-clockwise seen from its front."""
    mtl = path.with_suffix(".mtl")
    lines, materials, base = [f"mtllib {mtl.name}"], [], 1
    for name, (quads, rgb) in parts.items():
        materials += [f"newmtl {name}", "Kd {} {} {}".format(*rgb)]
        lines += [f"o {name}", f"usemtl {name}"]
        for q in quads:
            lines += ["v {:.6f} {:.6f} {:.6f}".format(*p) for p in q]
            lines.append(f"f {base} {base + 1} {base + 2} {base + 3}")
            base += 4
    path.write_text("\n".join(lines) + "\n")
    mtl.write_text("\n".join(materials) + "\n")


def box_quads(sx: float, sy: float, sz: float, y0: float = 0.0) -> list:
    """A box centred on the y axis standing on y = y0, faces outwards."""
    x, z, y1 = sx / 2, sz / 2, y0 + sy
    c = lambda *p: np.array(p, float)  # noqa: E731
    return [[c(-x, y0, z), c(x, y0, z), c(x, y1, z), c(-x, y1, z)],       # +z
            [c(x, y0, -z), c(-x, y0, -z), c(-x, y1, -z), c(x, y1, -z)],   # -z
            [c(x, y0, z), c(x, y0, -z), c(x, y1, -z), c(x, y1, z)],       # +x
            [c(-x, y0, -z), c(-x, y0, z), c(-x, y1, z), c(-x, y1, -z)],   # -x
            [c(-x, y1, z), c(x, y1, z), c(x, y1, -z), c(-x, y1, -z)],     # top
            [c(-x, y0, -z), c(x, y0, -z), c(x, y0, z), c(-x, y0, z)]]     # bottom


def window_quads(n: int = 6) -> list:
    """The glass as an n x n grid of quads in the plane z = WINDOW_Z, facing +z (the desk)."""
    (x0, x1), (y0, y1) = WINDOW_X, WINDOW_Y
    xs, ys = np.linspace(x0, x1, n + 1), np.linspace(y0, y1, n + 1)
    return [[np.array([xs[i], ys[j], WINDOW_Z]), np.array([xs[i + 1], ys[j], WINDOW_Z]),
             np.array([xs[i + 1], ys[j + 1], WINDOW_Z]), np.array([xs[i], ys[j + 1], WINDOW_Z])]
            for i in range(n) for j in range(n)]


def make_job(photo: pathlib.Path) -> dict:
    return {
        "local_image": str(photo),
        "camera": {"image_size": [WIDTH, HEIGHT],
                   "points": [{"pixel": list(px), "world": to_desk(w)} for px, w in BOOK_POINTS]},
        "distant": {"image": "room.exr", "layout": "latlong"},
        "objects": [{"model": "boxes.obj", "translation": [BOX_AT[0], 0.0, BOX_AT[1]],
                     "rotation_y_degrees": 20, "scale": 1}],
        "lamps": [{"model": "window.obj", "light_materials": ["glass"]}],
        # The desk top between its back edge (z = -0.35) and front edge (z = 0.25), inside the photo.
        "floor": {"height": 0.0, "center": [0.25, -0.06], "size": [0.9, 0.54]},
        "weights": {"near": "auto", "distant": 1.0},
        "radiosity": {"patch_size": 0.03, "threshold": 1e-4, "hemisphere_subdivision": 3},
        "supersampling": 3,
        "specular": {"probe_lights": 0, "lamp_samples": 16},
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("out", nargs="?", default="composite-desk", help="output folder")
    parser.add_argument("--photo", help="the photograph (default: DATA/photos/Desk.exr)")
    args = parser.parse_args()
    photo = pathlib.Path(args.photo) if args.photo else data_dir() / "photos" / "Desk.exr"
    if not photo.is_file():
        print(f"composite_desk: the photograph {photo} is missing; set IBL_DATA_DIR to the folder "
              "holding photos/Desk.exr (see /work/shared/data/SOURCES.md, section 5) or pass --photo",
              file=sys.stderr)
        return 2
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    photo = photo.resolve()

    write_obj(out / "boxes.obj", {"box": (box_quads(0.09, 0.09, 0.09), (0.6, 0.25, 0.15)),
                                  "cube": (box_quads(0.05, 0.05, 0.05, 0.09), (0.8, 0.8, 0.75))})
    write_obj(out / "window.obj", {"glass": (window_quads(), (0.0, 0.0, 0.0))})
    ibl.write_image(ibl.Image.from_array(np.full((16, 32, 3), AMBIENT, np.float32)), out / "room.exr")
    (out / "job.json").write_text(json.dumps(make_job(photo), indent=2))

    fit = ibl.solve_camera([(px, to_desk(w)) for px, w in BOOK_POINTS], (WIDTH, HEIGHT),
                           ibl.Camera((-0.38, 0.55, 1.53), (0.3, 0.0, -0.1), (0, 1, 0), 30))
    print(f"camera: RMS {fit.rms_px:.2f} px, worst {fit.worst_px:.2f} px, vertical fov "
          f"{fit.camera.vertical_fov_degrees:.1f} degrees, at ({', '.join(f'{v:+.3f}' for v in fit.camera.position)})")

    start = time.perf_counter()
    facts = ibl.composite_job(out / "job.json", png=out / "composite.png", exr=out / "composite.exr")
    seconds = time.perf_counter() - start
    print(f"near (window) weight found: {facts['near_weight']:.3f}; distant {facts['distant_weight']:.3f}")
    print("desk albedo found: " + ", ".join(f"{a:.3f}" for a in facts["floor_albedo"]))
    print(f"composite in {seconds:.1f} s; wrote {out / 'composite.png'} and {out / 'composite.exr'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
