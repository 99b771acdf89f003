"""`lights`: extract lights from a probe, print them, write them as JSON and a preview."""

from __future__ import annotations

import argparse
import time

import ibl

from .common import (METHOD_NAMES, add_probe_arguments, azimuth_elevation, format_rgb, format_vector, load_probe,
                     check_not_inputs, stage, whole_number)

ERROR_NORMALS = 256
SHOWN_LIGHTS = 10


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
    check_not_inputs({"probe": args.probe}, {"--json": args.json, "--preview": args.preview})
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


def add_extraction_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--count", type=whole_number, default=0, metavar="N",
                        help="number of lights (default: 49 brightest, 256 median-cut, 64 lloyd; a power of "
                             "two for median-cut)")
    parser.add_argument("--separation", type=float, default=0.0, metavar="DEG",
                        help="brightest: minimum angle between two lights")
    parser.add_argument("--iterations", type=whole_number, default=20, metavar="N", help="lloyd: relaxation iterations")
    parser.add_argument("--working-width", type=whole_number, default=0, metavar="W",
                        help="median-cut, lloyd: width of the lat-long image they work on (default: the probe's)")


def register(commands) -> None:
    lights = commands.add_parser("lights", help="extract lights from a probe",
                                 description="Extracts lights, prints them strongest first with the irradiance "
                                             f"error over {ERROR_NORMALS} normals, and writes them as JSON and "
                                             "a preview image.")
    add_probe_arguments(lights)
    lights.add_argument("--method", choices=METHOD_NAMES, default="median-cut", help="how lights are chosen")
    add_extraction_arguments(lights)
    lights.add_argument("--threads", type=whole_number, metavar="N", help="worker threads (default: all cores)")
    lights.add_argument("--json", metavar="FILE", help="write the light set as JSON")
    lights.add_argument("--preview", metavar="FILE", help="write a preview image (PNG)")
    lights.add_argument("--report", action="store_true", help="compare all methods on the probe in a table")
    lights.set_defaults(run=cmd_lights)
