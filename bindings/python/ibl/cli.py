"""The libibl command line: ``python3 -m ibl COMMAND ...``.

Commands:
  info      figures of a light probe (size, layout, luminance, dynamic range, the brightest region)
  lights    extract lights from a probe, write them as JSON and draw a preview
  demo      the built-in default job: analyse a probe the set-up installs and draw its lights
  resample  convert a probe to another layout and size
  tonemap   tone map an HDR image to a display image (PNG, JPEG, TIFF)

Directions are world vectors (right-handed, +Y up). Azimuth is measured about +Y from -Z (the
centre of a lat-long probe) towards +X, elevation from the horizon towards +Y, both in degrees.
Errors print ``ibl: error: MESSAGE`` and exit with status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
import warnings
from typing import Sequence

import numpy as np

import ibl

# Blender's sunrise probe (Debian's blender-data, which scripts/setup.sh installs): of the eight
# it has the clearest sun (`python3 -m ibl info`: 53% of the energy from 0.001% of the sphere).
DEMO_PROBE = "/usr/share/blender/datafiles/studiolights/world/sunrise.exr"

LAYOUT_NAMES = [ibl.layout_name(layout) for layout in ibl.all_layouts()]
METHOD_NAMES = [ibl.method_name(method) for method in ibl.LightMethod.__members__.values()]
ERROR_NORMALS = 256
SHOWN_LIGHTS = 10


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


# --- info ------------------------------------------------------------------------------------------


def probe_facts(probe: ibl.Probe, stats: ibl.ProbeStatistics) -> dict:
    """The figures `info` prints, as a JSON-ready dict."""
    azimuth, elevation = azimuth_elevation(stats.brightest_direction)
    return {
        "file": str(probe.path) if probe.path else probe.name,
        "width": stats.width,
        "height": stats.height,
        "layout": ibl.layout_name(stats.layout),
        "rotation_degrees": probe.rotation_degrees,
        "valid_pixels": stats.valid_pixels,
        "luminance": {
            "min": stats.min_luminance,
            "min_positive": stats.min_positive_luminance,
            "max": stats.max_luminance,
            "mean": stats.mean_luminance,
        },
        "dynamic_range_stops": {
            "full": stats.dynamic_range_stops,
            "robust": stats.robust_dynamic_range_stops,
        },
        "total_power": {"rgb": list(stats.total_power), "luminous": stats.total_luminous_power},
        "brightest_region": {
            "direction": list(stats.brightest_direction),
            "azimuth_degrees": azimuth,
            "elevation_degrees": elevation,
            "energy_share": stats.brightest_share,
            "solid_angle_sr": stats.brightest_solid_angle,
            "sphere_share": stats.brightest_solid_angle / (4.0 * math.pi),
        },
    }


def print_facts(facts: dict) -> None:
    lum = facts["luminance"]
    dr = facts["dynamic_range_stops"]
    power = facts["total_power"]
    region = facts["brightest_region"]
    rows = [
        ("probe", facts["file"]),
        ("size", f"{facts['width']} x {facts['height']}"),
        ("layout", f"{facts['layout']}, rotation {facts['rotation_degrees']:g} deg"),
        ("valid pixels", f"{facts['valid_pixels']}"),
        ("luminance", f"min {lum['min']:.4g}, max {lum['max']:.4g}, mean {lum['mean']:.4g}"
                      f" (smallest positive {lum['min_positive']:.4g})"),
        ("dynamic range", f"{dr['full']:.1f} stops (robust, P0.1 to P99.9: {dr['robust']:.1f} stops)"),
        ("total power", f"RGB {format_rgb(power['rgb'])}, luminous {power['luminous']:.4g} (sum of L dw)"),
        ("brightest region", f"direction {format_vector(region['direction'])},"
                             f" azimuth {region['azimuth_degrees']:.1f} deg,"
                             f" elevation {region['elevation_degrees']:.1f} deg"),
        ("", f"{100 * region['energy_share']:.1f}% of the energy from {region['solid_angle_sr']:.3g} sr"
             f" ({100 * region['sphere_share']:.3g}% of the sphere)"),
    ]
    for label, value in rows:
        print(f"{label:<17} {value}")


def cmd_info(args: argparse.Namespace) -> int:
    probe = load_probe(args)
    facts = probe_facts(probe, ibl.compute_statistics(probe))
    if args.json:
        print(json.dumps(facts, indent=2))
    else:
        print_facts(facts)
    return 0


# --- lights ----------------------------------------------------------------------------------------


def extraction_options(args: argparse.Namespace) -> dict:
    """The command line's options as keyword arguments of ibl.extract_lights (method aside)."""
    return {"count": args.count, "separation_degrees": args.separation, "iterations": args.iterations,
            "working_width": args.working_width}


def extract(probe: ibl.Probe, method: str, options: dict) -> tuple[ibl.LightSet, float]:
    """Extracts lights; returns the set and the seconds it took."""
    count = options.get("count") or ibl.default_light_count(ibl.parse_method(method))
    stage(f"extracting {count} lights ({method})...")
    start = time.perf_counter()
    lights = ibl.extract_lights(probe, method=method, **{**options, "count": count})
    return lights, time.perf_counter() - start


def print_lights(probe: ibl.Probe, lights: ibl.LightSet, normals) -> None:
    """One line per light, strongest first (the strongest few when there are many), the residual and
    the irradiance error over `normals`."""
    probe_y = ibl.luminance(probe.total_power())
    ranked = sorted(lights.lights, key=lambda light: ibl.luminance(light.irradiance), reverse=True)
    carried = sum(ibl.luminance(light.irradiance) for light in ranked)
    print(f"{len(ranked)} lights ({lights.method}) carrying {100 * carried / probe_y:.1f}% of the probe's"
          f" luminous power")
    print(f"{'#':>4} {'azim':>7} {'elev':>6}  {'direction':<24}  {'irradiance (RGB)':<30} {'share':>6}"
          f"  solid angle")
    shown = ranked[:SHOWN_LIGHTS]
    for i, light in enumerate(shown, 1):
        azimuth, elevation = azimuth_elevation(light.direction)
        share = ibl.luminance(light.irradiance) / probe_y
        print(f"{i:>4} {azimuth:>7.1f} {elevation:>6.1f}  {format_vector(light.direction):<24}"
              f"  {format_rgb(light.irradiance):<30} {100 * share:>5.1f}%  {light.solid_angle:.3g} sr")
    if len(ranked) > len(shown):
        rest = sum(ibl.luminance(light.irradiance) for light in ranked[len(shown):])
        print(f"     ... and {len(ranked) - len(shown)} weaker lights ({100 * rest / probe_y:.1f}% of the power)")
    print(f"residual ambient  irradiance facing up {format_rgb(lights.residual.irradiance((0.0, 1.0, 0.0)))}")
    print(f"irradiance error over {len(normals)} normals: {format_error(ibl.irradiance_error(probe, lights, normals))}")


def format_error(error: ibl.IrradianceError) -> str:
    return (f"mean {100 * error.mean_relative:.2f}%, rms {100 * error.rms_relative:.2f}%,"
            f" max {100 * error.max_relative:.2f}%")


def print_report(probe: ibl.Probe, options: dict, done: ibl.LightSet, seconds: float, normals) -> None:
    """Compares every method on the probe: time, energy carried by the lights, irradiance error."""
    probe_y = ibl.luminance(probe.total_power())
    rows = []
    for method in METHOD_NAMES:
        try:
            lights, elapsed = (done, seconds) if method == done.method else extract(probe, method, options)
        except ibl.Error as error:
            rows.append(f"{method:<11} error: {error}")
            continue
        share = ibl.luminance(lights.light_power()) / probe_y
        error = ibl.irradiance_error(probe, lights, normals)
        rows.append(f"{method:<11} {len(lights):>6} {1000 * elapsed:>9.1f} {100 * share:>9.1f}%"
                    f"  {100 * error.mean_relative:>6.2f}% {100 * error.rms_relative:>6.2f}%"
                    f" {100 * error.max_relative:>6.2f}%")
    print()
    print(f"irradiance error over {len(normals)} normals, lights + residual against the probe:")
    print(f"{'method':<11} {'lights':>6} {'time (ms)':>9} {'in lights':>10}  {'mean':>7} {'rms':>7} {'max':>7}")
    for row in rows:
        print(row)


def write_outputs(probe: ibl.Probe, lights: ibl.LightSet, json_path: str | None,
                  preview_path: str | None) -> None:
    if json_path:
        lights.save(json_path)
        print(f"wrote {json_path} ({len(lights)} lights, {lights.method})")
    if preview_path:
        stage("drawing the preview...")
        ibl.write_light_preview(probe, lights, preview_path)
        print(f"wrote {preview_path} (the probe with each light marked and its region outlined)")


def cmd_lights(args: argparse.Namespace) -> int:
    if args.threads is not None:
        ibl.set_thread_count(args.threads)
    probe = load_probe(args)
    options = extraction_options(args)
    lights, seconds = extract(probe, args.method, options)
    normals = ibl.sphere_normals(ERROR_NORMALS)
    print_lights(probe, lights, normals)
    write_outputs(probe, lights, args.json, args.preview)
    if args.report:
        print_report(probe, options, lights, seconds, normals)
    return 0


# --- demo ------------------------------------------------------------------------------------------


def cmd_demo(args: argparse.Namespace) -> int:
    if not os.path.exists(DEMO_PROBE):
        raise ibl.Error(f"{DEMO_PROBE}: not found; the demo probe comes with Debian's blender-data "
                        f"(scripts/setup.sh installs it)")
    os.makedirs(args.out, exist_ok=True)
    print("ibl demo: analysing Blender's sunrise probe and extracting 64 lights by median cut")
    stage(f"loading {DEMO_PROBE}...")
    probe = ibl.Probe.load(DEMO_PROBE)
    print_facts(probe_facts(probe, ibl.compute_statistics(probe)))
    print()
    lights, _ = extract(probe, "median-cut", {"count": 64})
    normals = ibl.sphere_normals(ERROR_NORMALS)
    print_lights(probe, lights, normals)
    print()
    write_outputs(probe, lights, os.path.join(args.out, "lights.json"), os.path.join(args.out, "lights.png"))
    return 0


# --- resample --------------------------------------------------------------------------------------


def cmd_resample(args: argparse.Namespace) -> int:
    probe = load_probe(args)
    aspect_w, aspect_h = ibl.layout_aspect(ibl.parse_layout(args.to))
    height = args.height or args.width * aspect_h // aspect_w
    stage(f"resampling to {args.to} {args.width}x{height}...")
    resampled = probe.resampled(args.to, args.width, height, args.oversample)
    ibl.write_image(resampled.radiance, args.output)
    print(f"wrote {args.output} ({args.to}, {args.width} x {height})")
    return 0


# --- tonemap ---------------------------------------------------------------------------------------

TONE_OPERATORS = [ibl.tone_operator_name(op) for op in ibl.all_tone_operators()]
DISPLAY_EXTENSIONS = (".png", ".jpg", ".jpeg", ".tif", ".tiff")


def key_value(text: str) -> float | str:
    """--key: a number, or "auto" for Reinhard's estimate."""
    if text == "auto":
        return text
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number or 'auto', got {text}") from None


def cmd_tonemap(args: argparse.Namespace) -> int:
    if args.threads is not None:
        ibl.set_thread_count(args.threads)
    if os.path.splitext(args.output)[1].lower() not in DISPLAY_EXTENSIONS:
        raise ibl.Error(f"{args.output}: the output must be a display image ({', '.join(DISPLAY_EXTENSIONS)})")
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


# --- parser and entry point ------------------------------------------------------------------------


def positive_int(text: str) -> int:
    value = int(text)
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


def add_extraction_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--count", type=int, default=0, metavar="N",
                        help="number of lights (default: 49 brightest, 64 median-cut and lloyd; a power of two "
                             "for median-cut)")
    parser.add_argument("--separation", type=float, default=0.0, metavar="DEG",
                        help="brightest: minimum angle between two lights")
    parser.add_argument("--iterations", type=int, default=20, metavar="N", help="lloyd: relaxation iterations")
    parser.add_argument("--working-width", type=int, default=0, metavar="W",
                        help="median-cut, lloyd: width of the lat-long image they work on (default: the probe's)")


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python3 -m ibl", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"libibl {ibl.__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    info = commands.add_parser("info", help="figures of a light probe",
                               description="Prints a probe's size, layout, valid pixels, luminance range, "
                                           "dynamic range, total power and its brightest region.")
    add_probe_arguments(info)
    info.add_argument("--json", action="store_true", help="print the figures as JSON")
    info.set_defaults(run=cmd_info)

    lights = commands.add_parser("lights", help="extract lights from a probe",
                                 description="Extracts lights, prints them strongest first with the irradiance "
                                             f"error over {ERROR_NORMALS} normals, and writes them as JSON and "
                                             "a preview image.")
    add_probe_arguments(lights)
    lights.add_argument("--method", choices=METHOD_NAMES, default="median-cut", help="how lights are chosen")
    add_extraction_arguments(lights)
    lights.add_argument("--threads", type=int, metavar="N", help="worker threads (default: all cores)")
    lights.add_argument("--json", metavar="FILE", help="write the light set as JSON")
    lights.add_argument("--preview", metavar="FILE", help="write a preview image (PNG)")
    lights.add_argument("--report", action="store_true", help="compare all methods on the probe in a table")
    lights.set_defaults(run=cmd_lights)

    demo = commands.add_parser("demo", help="analyse a built-in probe and draw its lights",
                               description=f"Analyses {DEMO_PROBE}, extracts 64 lights by median cut and "
                                           "writes DIR/lights.json and DIR/lights.png.")
    demo.add_argument("--out", default="ibl-demo", metavar="DIR", help="output folder (default: ./ibl-demo)")
    demo.set_defaults(run=cmd_demo)

    resample = commands.add_parser("resample", help="convert a probe to another layout",
                                   description="Resamples a probe into another layout and size and writes it "
                                               "(format from OUT's extension: .exr, .hdr, .pfm, ...).")
    add_probe_arguments(resample)
    resample.add_argument("output", metavar="OUT", help="output file")
    resample.add_argument("--to", required=True, choices=LAYOUT_NAMES, help="target layout")
    resample.add_argument("--width", type=positive_int, required=True, metavar="W", help="target width")
    resample.add_argument("--height", type=positive_int, metavar="H",
                          help="target height (default: from the layout's aspect ratio)")
    resample.add_argument("--oversample", type=int, default=2, metavar="N",
                          help="N x N lookups per target pixel (default 2)")
    resample.set_defaults(run=cmd_resample)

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
    tonemap.add_argument("--scales", type=int, metavar="N", help="reinhard-local: number of scales (default 8)")
    tonemap.add_argument("--bias", type=float, help="drago: bias (default 0.85)")
    tonemap.add_argument("--saturation", type=float, metavar="S",
                         help="reinhard, reinhard-local, drago: colour saturation (default 1)")
    tonemap.add_argument("--threads", type=int, metavar="N", help="worker threads (default: all cores)")
    tonemap.set_defaults(run=cmd_tonemap)
    return parser


def show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    print(f"ibl: warning: {message}", file=sys.stderr)


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    with warnings.catch_warnings():
        warnings.showwarning = show_warning
        try:
            return args.run(args)
        except (ibl.Error, OSError) as error:
            print(f"ibl: error: {error}", file=sys.stderr)
            return 2
        except KeyboardInterrupt:
            return 130
