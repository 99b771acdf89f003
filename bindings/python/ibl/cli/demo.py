"""`demo`: the built-in default job, the demo cloister under the built-in sky."""

from __future__ import annotations

import argparse
import os

import ibl

from .lights import ERROR_NORMALS, print_lights, write_outputs
from .render import render_job

# The demo's sky: render's defaults for --sky-date, --sky-time, --latitude, --longitude (Split, on
# the Adriatic, on a June afternoon: the sun in the west-south-west, 37 degrees up).
DEMO_SKY = "2026-06-21 15:00 UTC, 43.5 N 16.4 E"


def cmd_demo(args: argparse.Namespace) -> int:
    """The built-in default job: the demo cloister under the built-in sky, rendered like
    `render --out DIR/render.png --exr DIR/render.exr`, plus the sky's lights as JSON and a preview."""
    os.makedirs(args.out, exist_ok=True)
    png, exr = os.path.join(args.out, "render.png"), os.path.join(args.out, "render.exr")
    print(f"ibl demo: the built-in cloister under a Preetham sky ({DEMO_SKY}), 256 median-cut lights "
          f"in 32 groups, all shadowed, {args.size}")
    from . import build_parser  # here, not at the top: the package imports this module while it loads
    render_args = build_parser().parse_args(["render", "--out", png, "--exr", exr, "--size", args.size])
    made = render_job(render_args)
    probe, lights = made.probe, made.lights
    print()
    print_lights(probe, lights, ibl.sphere_normals(ERROR_NORMALS))
    print()
    write_outputs(probe, lights, os.path.join(args.out, "lights.json"), os.path.join(args.out, "lights.png"))
    return 0


def register(commands) -> None:
    demo = commands.add_parser("demo", help="render the built-in demo (the default job)",
                               description="Renders the built-in cloister under the built-in Preetham sky "
                                           f"({DEMO_SKY}) with 256 median-cut lights in 32 groups, all shadowed, and writes "
                                           "DIR/render.png (tone mapped), DIR/render.exr (linear HDR), "
                                           "DIR/lights.json and DIR/lights.png (the sky with its lights marked). "
                                           "The same as `render --out DIR/render.png --exr DIR/render.exr`.")
    demo.add_argument("--out", default="ibl-demo", metavar="DIR", help="output folder (default: ./ibl-demo)")
    demo.add_argument("--size", default="1280x720", metavar="WxH", help="image size (default 1280x720)")
    demo.set_defaults(run=cmd_demo)
