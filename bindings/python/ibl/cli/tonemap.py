"""`tonemap`: tone map an HDR image to a display image."""

from __future__ import annotations

import argparse
import os
import time

import ibl

from .common import DISPLAY_EXTENSIONS, TONE_OPERATORS, check_not_inputs, key_value, stage, whole_number


def cmd_tonemap(args: argparse.Namespace) -> int:
    if args.threads is not None:
        ibl.set_thread_count(args.threads)
    if os.path.splitext(args.output)[1].lower() not in DISPLAY_EXTENSIONS:
        raise ibl.Error(f"{args.output}: the output must be a display image ({', '.join(DISPLAY_EXTENSIONS)})")
    check_not_inputs({"input": args.input}, {"OUT": args.output})
    stage(f"loading {args.input}...")
    hdr = ibl.read_image(args.input).image
    params = {name: getattr(args, name) for name in
              ("exposure", "white", "gamma", "phi", "epsilon", "scales", "bias", "saturation")
              if getattr(args, name) is not None}
    if args.key == "auto":
        params["auto_key"] = True
    elif args.key is not None:
        params["key"] = args.key
    params["auto_exposure"] = args.auto_exposure
    stage(f"tone mapping ({args.op})...")
    start = time.perf_counter()
    display = ibl.tonemap(hdr, args.op, **params)
    seconds = time.perf_counter() - start
    # The values are display-encoded already: stored 8-bit as they are, tagged sRGB.
    ibl.write_image(display, args.output, ibl.ImageEncoding.Encoded)
    print(f"wrote {args.output} ({args.op}, {hdr.width} x {hdr.height}, {1000 * seconds:.0f} ms)")
    return 0


def register(commands) -> None:
    tonemap = commands.add_parser(
        "tonemap", help="tone map an HDR image for a screen",
        description="Tone maps a linear HDR image (.exr, .hdr, .pfm, ...) and writes a display image (format "
                    "from OUT's extension). Each option is read by the operators named beside it; "
                    "docs/tone-mapping.md gives the formulas.")
    tonemap.add_argument("input", metavar="IN", help="HDR image")
    tonemap.add_argument("output", metavar="OUT", help="display image: .png, .jpg, .tif")
    tonemap.add_argument("--op", choices=TONE_OPERATORS, default="reinhard", help="operator (default reinhard)")
    tonemap.add_argument("--key", type=key_value, metavar="A|auto",
                         help="reinhard, reinhard-local: key value (default 0.18) or 'auto' (Reinhard's estimate); "
                              "also the target of --auto-exposure")
    tonemap.add_argument("--white", type=float, metavar="L",
                         help="reinhard: key-scaled luminance that maps to white (default: the image's largest)")
    tonemap.add_argument("--exposure", type=float, metavar="STOPS",
                         help="gamma, exposure, aces, neutral, drago: exposure in stops (default 0)")
    tonemap.add_argument("--auto-exposure", action="store_true",
                         help="gamma, exposure, aces, neutral: first scale the log-average luminance to the key")
    tonemap.add_argument("--gamma", type=float, metavar="G", help="gamma: display gamma (default 1.8)")
    tonemap.add_argument("--phi", type=float, help="reinhard-local: sharpening (default 8)")
    tonemap.add_argument("--epsilon", type=float, help="reinhard-local: activity threshold (default 0.05)")
    tonemap.add_argument("--scales", type=whole_number, metavar="N", help="reinhard-local: number of scales (default 8)")
    tonemap.add_argument("--bias", type=float, help="drago: bias (default 0.85)")
    tonemap.add_argument("--saturation", type=float, metavar="S",
                         help="reinhard, reinhard-local, drago: colour saturation (default 1)")
    tonemap.add_argument("--threads", type=whole_number, metavar="N", help="worker threads (default: all cores)")
    tonemap.set_defaults(run=cmd_tonemap)
