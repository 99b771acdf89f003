"""What several commands share: progress on stderr, number and vector formats, the probe and size
arguments, output checks and the camera choice."""

from __future__ import annotations

import argparse
import math
import os
import sys
import time
from typing import Sequence

import ibl

LAYOUT_NAMES = [ibl.layout_name(layout) for layout in ibl.all_layouts()]
METHOD_NAMES = [ibl.method_name(method) for method in ibl.LightMethod.__members__.values()]
TONE_OPERATORS = [ibl.tone_operator_name(op) for op in ibl.all_tone_operators()]
DISPLAY_EXTENSIONS = (".png", ".jpg", ".jpeg", ".tif", ".tiff")
CAMERA_FORM = '"px,py,pz:tx,ty,tz[:fov[:ux,uy,uz]]"'


def stage(message: str) -> None:
    """Reports progress on stderr (stdout carries the results)."""
    print(message, file=sys.stderr, flush=True)


def azimuth_elevation(direction: Sequence[float]) -> tuple[float, float]:
    """Azimuth (from -Z towards +X, about +Y) and elevation of a unit world direction, in degrees."""
    x, y, z = direction
    return math.degrees(math.atan2(x, -z)), math.degrees(math.asin(max(-1.0, min(1.0, y))))


def format_vector(v: Sequence[float], digits: int = 3) -> str:
    return "(" + ", ".join(f"{c:+.{digits}f}" for c in v) + ")"


def format_rgb(v: Sequence[float]) -> str:
    return "(" + ", ".join(f"{c:.4g}" for c in v) + ")"


def load_probe(args: argparse.Namespace) -> ibl.Probe:
    stage(f"loading {args.probe}...")
    return ibl.Probe.load(args.probe, layout=args.layout, rotation=args.rotation,
                          flip_vertical=args.flip_vertical)


# The library's counts and sizes are C ints.
INT_MAX = 2**31 - 1


def whole_number(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a whole number, got {text}") from None
    if not -INT_MAX - 1 <= value <= INT_MAX:
        raise argparse.ArgumentTypeError(f"must be from {-INT_MAX - 1} to {INT_MAX}, got {text}")
    return value


def positive_int(text: str) -> int:
    value = whole_number(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be a positive whole number, got {text}")
    return value


def add_probe_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("probe", metavar="PROBE", help="probe file (.hdr, .exr, .pfm, .tif, .png, ...)")
    parser.add_argument("--layout", choices=LAYOUT_NAMES,
                        help="the probe's layout (default: from the EXR envmap attribute or the aspect ratio)")
    parser.add_argument("--rotation", type=float, default=0.0, metavar="DEG",
                        help="turn the probe about +Y, counter-clockwise seen from above (degrees)")
    parser.add_argument("--flip-vertical", action="store_true",
                        help="the file stores its bottom row first (e.g. pbrt-v2's grace_latlong.exr)")


def key_value(text: str) -> float | str:
    """--key: a number, or "auto" for Reinhard's estimate."""
    if text == "auto":
        return text
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number or 'auto', got {text}") from None


def parse_size(text: str) -> tuple[int, int]:
    """--size WxH: two whole numbers from 1 to ibl.max_render_size (the renderer refuses what the GL
    driver cannot hold)."""
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts) if len(parts) == 2 else (None, None)
    except ValueError:
        width = height = None
    if width is None:
        raise ibl.Error(f"--size {text}: expected WIDTHxHEIGHT, e.g. 1280x720")
    if not (1 <= width <= ibl.max_render_size and 1 <= height <= ibl.max_render_size):
        raise ibl.Error(f"--size {text}: width and height must be 1 to {ibl.max_render_size} pixels")
    return width, height


def check_not_inputs(inputs: dict[str, str | None], outputs: dict[str, str | None]) -> None:
    """Fails before any work when an output (by its option, e.g. "--exr") is one of the command's
    inputs or another of its outputs (ibl.same_file: links and other spellings count): an input is
    never overwritten, and no output silently replaces another."""
    named_outputs = [(what, path) for what, path in outputs.items() if path]
    for i, (what, path) in enumerate(named_outputs):
        for input_what, input_path in inputs.items():
            if input_path and ibl.same_file(path, input_path):
                raise ibl.Error(f"{path}: {what} is the {input_what}: an output may not overwrite an input")
        for other_what, other_path in named_outputs[:i]:
            if ibl.same_file(path, other_path):
                raise ibl.Error(f"{path}: {what} and {other_what} are one file: give them different names")


def check_output(path: str, extensions: tuple[str, ...], what: str) -> None:
    """Fails before any work when an output cannot be written: wrong kind of file, no such folder."""
    if os.path.splitext(path)[1].lower() not in extensions:
        raise ibl.Error(f"{path}: {what} must be {', '.join(extensions)}")
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ibl.Error(f"{path}: the folder {folder} does not exist")


class Clock:
    """Progress of one stage on stderr: "loading model x.obj..." then its result and seconds."""

    def __init__(self, message: str) -> None:
        stage(f"{message}...")
        self.start = time.perf_counter()

    def done(self, detail: str = "") -> float:
        seconds = time.perf_counter() - self.start
        stage(f"  {detail + ', ' if detail else ''}{seconds:.2f} s")
        return seconds


def load_job_alone(args: argparse.Namespace, overrides: tuple[str, ...], command: str) -> ibl.RenderJob:
    """args.job's render job, refusing every option given beside it but `overrides` (the job sets
    the rest; a flag that silently would not apply is a mistake). `args.parser` is the command's
    parser, whose defaults tell which options were given."""
    leave = set(overrides) | {"job", "run", "command", "parser"}
    given = [name for name, value in vars(args).items()
             if name not in leave and value != args.parser.get_default(name)]
    if given:
        flags = ", ".join("--" + name.replace("_", "-") if name != "model" else "MODEL" for name in given)
        allowed = ", ".join("--" + name.replace("_", "-") for name in overrides)
        raise ibl.Error(f"--job {args.job}: the job file sets the {command}; {flags} cannot be given beside it "
                        f"(only {allowed} can)")
    return ibl.load_render_job(args.job)


def print_camera_fit(fit: ibl.CameraFit) -> None:
    print(f"camera against {len(fit.pairs)} points: RMS {fit.rms_px:.2f} px, worst {fit.worst_px:.2f} px "
          f"(points[{fit.worst}])")
