"""`resample`: convert a probe to another layout and size."""

from __future__ import annotations

import argparse

import ibl

from .common import LAYOUT_NAMES, add_probe_arguments, check_not_inputs, load_probe, positive_int, stage, whole_number


def cmd_resample(args: argparse.Namespace) -> int:
    check_not_inputs({"probe": args.probe}, {"OUT": args.output})
    probe = load_probe(args)
    aspect_w, aspect_h = ibl.layout_aspect(ibl.parse_layout(args.to))
    height = args.height or args.width * aspect_h // aspect_w
    stage(f"resampling to {args.to} {args.width}x{height}...")
    resampled = probe.resampled(args.to, args.width, height, args.oversample)
    ibl.write_image(resampled.radiance, args.output)
    print(f"wrote {args.output} ({args.to}, {args.width} x {height})")
    return 0


def register(commands) -> None:
    resample = commands.add_parser("resample", help="convert a probe to another layout",
                                   description="Resamples a probe into another layout and size and writes it "
                                               "(format from OUT's extension: .exr, .hdr, .pfm, ...).")
    add_probe_arguments(resample)
    resample.add_argument("output", metavar="OUT", help="output file")
    resample.add_argument("--to", required=True, choices=LAYOUT_NAMES, help="target layout")
    resample.add_argument("--width", type=positive_int, required=True, metavar="W", help="target width")
    resample.add_argument("--height", type=positive_int, metavar="H",
                          help="target height (default: from the layout's aspect ratio)")
    resample.add_argument("--oversample", type=whole_number, default=2, metavar="N",
                          help="N x N lookups per target pixel (default 2)")
    resample.set_defaults(run=cmd_resample)
