"""The libibl command line: ``python3 -m ibl COMMAND ...``.

Commands:
  info      figures of a light probe (size, layout, luminance, dynamic range, the brightest region)
  lights    extract lights from a probe, write them as JSON and draw a preview
  demo      the built-in default job: render the demo cloister under the built-in sky
  render    render a model (default: the demo cloister) lit by a probe's lights (default: the built-in sky)
  resample  convert a probe to another layout and size
  tonemap   tone map an HDR image to a display image (PNG, JPEG, TIFF)
  view      look at a model lit by probes in a window (orbit, pan, zoom; keys switch probe and lights)
  composite put virtual objects into an HDR photograph lit by a probe and near lamps (a job file)
  calibrate align a job's camera with its photograph in a window, or solve it from 2D-3D point pairs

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

# The demo's sky: render's defaults for --sky-date, --sky-time, --latitude, --longitude (Split, on
# the Adriatic, on a June afternoon: the sun in the west-south-west, 37 degrees up).
DEMO_SKY = "2026-06-21 15:00 UTC, 43.5 N 16.4 E"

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
    """The built-in default job: the demo cloister under the built-in sky, rendered like
    `render --out DIR/render.png --exr DIR/render.exr`, plus the sky's lights as JSON and a preview."""
    os.makedirs(args.out, exist_ok=True)
    png, exr = os.path.join(args.out, "render.png"), os.path.join(args.out, "render.exr")
    print(f"ibl demo: the built-in cloister under a Preetham sky ({DEMO_SKY}), 64 median-cut lights, "
          f"16 of them shadowed, {args.size}")
    render_args = build_parser().parse_args(["render", "--out", png, "--exr", exr, "--size", args.size])
    made = render_job(render_args)
    probe, lights = made["probe"], made["lights"]
    print()
    print_lights(probe, lights, ibl.sphere_normals(ERROR_NORMALS))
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


# --- render ----------------------------------------------------------------------------------------

# The operator the renderer's pictures are tone mapped with unless --tonemap says otherwise, and
# how it is exposed: see RENDER_TONEMAP_HELP.
DEFAULT_RENDER_TONEMAP = "aces"
FLOAT_EXTENSIONS = (".exr", ".hdr", ".pfm")
CAMERA_FORM = '"px,py,pz:tx,ty,tz[:fov]"'
MAX_RENDER_SIZE = 16384


def parse_size(text: str) -> tuple[int, int]:
    """--size WxH: two whole numbers from 1 to MAX_RENDER_SIZE (the renderer refuses what the GL
    driver cannot hold)."""
    parts = text.lower().split("x")
    try:
        width, height = (int(p) for p in parts) if len(parts) == 2 else (None, None)
    except ValueError:
        width = height = None
    if width is None:
        raise ibl.Error(f"--size {text}: expected WIDTHxHEIGHT, e.g. 1280x720")
    if not (1 <= width <= MAX_RENDER_SIZE and 1 <= height <= MAX_RENDER_SIZE):
        raise ibl.Error(f"--size {text}: width and height must be 1 to {MAX_RENDER_SIZE} pixels")
    return width, height


def parse_vector(text: str) -> tuple[float, float, float] | None:
    values = text.split(",")
    if len(values) != 3:
        return None
    try:
        vector = tuple(float(v) for v in values)
    except ValueError:
        return None
    return vector if all(math.isfinite(v) for v in vector) else None


def choose_camera(spec: str | None, scene: ibl.Scene, what: str) -> ibl.Camera:
    """--camera NAME (one of the model's cameras) or "px,py,pz:tx,ty,tz[:fov]"; without it the
    model's first camera, else a three-quarter view framing the bounds."""
    names = [camera.name for camera in scene.cameras]
    if spec is None:
        return scene.cameras[0] if len(scene.cameras) else ibl.Camera.framing(scene.bounds())
    if spec in names:
        return scene.cameras[names.index(spec)]
    parts = spec.split(":")
    position = parse_vector(parts[0])
    target = parse_vector(parts[1]) if len(parts) in (2, 3) else None
    fov = 45.0
    if len(parts) == 3:
        try:
            fov = float(parts[2])
        except ValueError:
            fov = math.nan
    if position is None or target is None or not 0.0 < fov < 180.0:
        cameras = f"{what} has cameras: {', '.join(names)}" if names else f"{what} has no cameras"
        raise ibl.Error(f"--camera {spec}: expected a camera name or {CAMERA_FORM} (position, target, "
                        f"vertical field of view in degrees, 0 to 180; default 45); {cameras}")
    if position == target:
        raise ibl.Error(f"--camera {spec}: the position and the target coincide")
    return ibl.Camera(position=position, target=target, vertical_fov_degrees=fov, name="command line")


def sky_options(args: argparse.Namespace) -> ibl.SkyOptions:
    """The built-in sky's place and time: --sky-date YYYY-MM-DD, --sky-time HH:MM[:SS] in UTC, or
    with an offset (15:00+02:00)."""
    import datetime as dt
    try:
        date = dt.date.fromisoformat(args.sky_date)
    except ValueError:
        raise ibl.Error(f"--sky-date {args.sky_date}: expected YYYY-MM-DD, e.g. 2026-06-21") from None
    try:
        clock = dt.time.fromisoformat(args.sky_time)
    except ValueError:
        raise ibl.Error(f"--sky-time {args.sky_time}: expected HH:MM in UTC, or with an offset (15:00+02:00)") from None
    when = dt.datetime.combine(date, clock.replace(tzinfo=clock.tzinfo or dt.timezone.utc))
    utc = when.astimezone(dt.timezone.utc)
    if not -90.0 <= args.latitude <= 90.0:
        raise ibl.Error(f"--latitude {args.latitude:g}: must be -90 to 90 degrees")
    if not -180.0 <= args.longitude <= 360.0:
        raise ibl.Error(f"--longitude {args.longitude:g}: must be -180 to 180 degrees (east positive)")
    if not 1.7 <= args.turbidity <= 10.0:
        raise ibl.Error(f"--turbidity {args.turbidity:g}: the sky model holds for 2 (very clear) to 10 (hazy)")
    return ibl.SkyOptions(latitude_degrees=args.latitude, longitude_degrees=args.longitude, year=utc.year,
                          month=utc.month, day=utc.day,
                          hour_utc=utc.hour + utc.minute / 60 + (utc.second + utc.microsecond / 1e6) / 3600,
                          turbidity=args.turbidity)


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


def tonemap_parameters(args: argparse.Namespace) -> dict:
    """ibl.tonemap's keyword arguments from render's tone mapping options. The renderer's units
    are absolute (the built-in sky's kcd/m^2 put a sunlit wall near 30), so the operators that
    take an exposure get auto exposure (log average to the key) unless --no-auto-exposure."""
    params: dict = {}
    if args.exposure is not None:
        params["exposure"] = args.exposure
    if args.white is not None:
        params["white"] = args.white
    if args.gamma is not None:
        params["gamma"] = args.gamma
    if args.key == "auto":
        params["auto_key"] = True
    elif args.key is not None:
        params["key"] = args.key
    params["auto_exposure"] = args.auto_exposure
    return params


def render_job(args: argparse.Namespace) -> dict:
    """The whole render: model, probe, lights, GL context, upload, render, tone map, write.
    Returns what it made (probe, lights, files) for the demo to add to."""
    width, height = parse_size(args.size)
    check_output(args.out, DISPLAY_EXTENSIONS, "--out (the display image)")
    if args.exr:
        check_output(args.exr, FLOAT_EXTENSIONS, "--exr (the linear HDR image)")
    if args.threads is not None:
        ibl.set_thread_count(args.threads)
    if args.method == "median-cut" and args.lights & (args.lights - 1):
        below = 1 << (args.lights.bit_length() - 1)
        raise ibl.Error(f"--lights {args.lights}: median-cut makes 2^k lights; try {below} or {2 * below}")
    tone = tonemap_parameters(args)
    if args.background is None:
        args.background = args.probe is None  # the built-in sky is the scene's own
    sky = sky_options(args) if args.probe is None else None
    started = time.perf_counter()

    if args.model is None:
        clock = Clock("building the demo cloister")
        scene = ibl.make_demo_scene()
        what = "the demo scene"
    else:
        if not os.path.exists(args.model):
            raise ibl.Error(f"{args.model}: no such file")
        clock = Clock(f"loading model {args.model}")
        scene = ibl.load_scene(args.model, up_axis=args.up_axis, scale=args.scale)
        what = args.model
    bounds = scene.bounds()
    clock.done(f"{len(scene.meshes)} meshes, {scene.triangle_count()} triangles, {len(scene.materials)} materials, "
               f"{len(scene.textures)} textures, {len(scene.cameras)} cameras; bounds "
               f"{format_vector(bounds.min, 2)} to {format_vector(bounds.max, 2)} m")
    camera = choose_camera(args.camera, scene, what)

    if sky is None:
        clock = Clock(f"loading probe {args.probe}")
        probe = ibl.Probe.load(args.probe, layout=args.layout, rotation=args.rotation,
                               flip_vertical=args.flip_vertical)
    else:
        clock = Clock(f"making the sky for {sky.year:04d}-{sky.month:02d}-{sky.day:02d} {sky.hour_utc:05.2f} h UTC at "
                      f"{sky.latitude_degrees:g} N, {sky.longitude_degrees:g} E, turbidity {sky.turbidity:g}")
        probe = ibl.make_sky_probe(sky)
        probe.rotation_degrees = args.rotation
    azimuth, elevation = azimuth_elevation(ibl.compute_statistics(probe).brightest_direction)
    clock.done(f"{probe.width} x {probe.height} {ibl.layout_name(probe.layout)}, brightest at azimuth "
               f"{azimuth:.0f} deg, elevation {elevation:.0f} deg")

    count = args.lights or ibl.default_light_count(ibl.parse_method(args.method))
    clock = Clock(f"extracting {count} lights ({args.method})")
    lights = ibl.extract_lights(probe, method=args.method, count=count, separation_degrees=args.separation)
    rig = ibl.place_lights(lights, bounds, args.placement)
    shadowed = len(rig) if args.shadows < 0 else min(args.shadows, len(rig))
    clock.done(f"{len(lights)} lights placed {args.placement}, {shadowed} of them shadowed")

    clock = Clock("creating the OpenGL context")
    with ibl.HeadlessGLContext.create() as gl:
        clock.done(gl.description)
        options = ibl.RenderOptions(width=width, height=height, shadowed_lights=args.shadows,
                                    shadow_map_size=args.shadow_map, msaa_samples=args.msaa,
                                    background=args.background)
        renderer = ibl.Renderer(options)
        clock = Clock("uploading the scene")
        renderer.set_scene(scene)
        renderer.set_lights(rig)
        if args.background:
            renderer.set_probe(probe)
        clock.done(f"{scene.vertex_count()} vertices, {len(scene.textures)} textures")
        clock = Clock(f"rendering {width} x {height} ({len(rig)} lights, {shadowed} shadow maps of "
                      f"{args.shadow_map}^2, {args.msaa}x MSAA{', background' if args.background else ''})")
        hdr = renderer.render(camera)
        render_seconds = clock.done()
        # The renderer's own GLSL pass, in the context the frame was drawn in.
        clock = Clock(f"tone mapping ({args.tonemap}, on the GPU)")
        display = ibl.tonemap(hdr, args.tonemap, gpu=gl, **tone)
        stats = ibl.luminance_statistics(hdr)
        clock.done(f"log-average luminance {stats.log_average:.3g}, 99th percentile {stats.high:.3g}")

    clock = Clock("writing")
    ibl.write_image(display, args.out, ibl.ImageEncoding.Encoded)
    if args.exr:
        ibl.write_image(hdr, args.exr, ibl.ImageEncoding.Linear)
    clock.done()
    print(f"wrote {args.out} ({width} x {height}, {what}, camera '{camera.name}', {len(rig)} {args.method} lights, "
          f"tone mapped {args.tonemap}; rendered in {render_seconds:.2f} s, "
          f"{time.perf_counter() - started:.1f} s in all)")
    if args.exr:
        print(f"wrote {args.exr} (linear HDR RGB)")
    return {"probe": probe, "lights": lights, "scene": scene, "hdr": hdr}


def cmd_render(args: argparse.Namespace) -> int:
    render_job(args)
    return 0


def add_render_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("model", metavar="MODEL", nargs="?",
                        help="model file: .3ds, .obj, .gltf/.glb, .ply, .stl, .wrl (default: the built-in "
                             "demo cloister)")
    parser.add_argument("--up-axis", choices=["x", "y", "z"],
                        help="the model's up axis (default: the format's, +Z for 3DS, +Y for OBJ and glTF)")
    parser.add_argument("--scale", type=float, default=0.0,
                        help="multiply the model's lengths (0.01 for centimetres; default: as they are)")
    probe = parser.add_argument_group("probe and lights")
    probe.add_argument("--probe", metavar="PROBE",
                       help="light probe (.hdr, .exr, ...; default: the built-in Preetham sky of --sky-*)")
    probe.add_argument("--layout", choices=LAYOUT_NAMES, help="the probe's layout (default: detected)")
    probe.add_argument("--rotation", type=float, default=0.0, metavar="DEG",
                       help="turn the probe about +Y, counter-clockwise seen from above (degrees)")
    probe.add_argument("--flip-vertical", action="store_true", help="the probe file stores its bottom row first")
    probe.add_argument("--method", choices=METHOD_NAMES, default="median-cut",
                       help="how lights are found (default median-cut)")
    probe.add_argument("--lights", type=positive_int, default=64, metavar="N",
                       help="number of lights (default 64; a power of two for median-cut)")
    probe.add_argument("--separation", type=float, default=0.0, metavar="DEG",
                       help="brightest: minimum angle between two lights")
    probe.add_argument("--placement", choices=[ibl.placement_name(p) for p in ibl.LightPlacement.__members__.values()],
                       default="directional", help="where the lights go around the model (default directional)")
    sky = parser.add_argument_group("built-in sky (without --probe)")
    sky.add_argument("--sky-date", default="2026-06-21", metavar="YYYY-MM-DD", help="date (default 2026-06-21)")
    sky.add_argument("--sky-time", default="15:00", metavar="HH:MM",
                     help="time of day in UTC, or with an offset such as 17:00+02:00 (default 15:00 UTC)")
    sky.add_argument("--latitude", type=float, default=43.5, metavar="DEG", help="north positive (default 43.5)")
    sky.add_argument("--longitude", type=float, default=16.4, metavar="DEG", help="east positive (default 16.4)")
    sky.add_argument("--turbidity", type=float, default=3.0, metavar="T",
                     help="2 (very clear) to 10 (hazy), default 3")
    render = parser.add_argument_group("rendering")
    render.add_argument("--shadows", type=int, default=16, metavar="N",
                        help="shadow maps for the strongest N lights (default 16; -1 all, 0 none)")
    render.add_argument("--shadow-map", type=positive_int, default=2048, metavar="S",
                        help="shadow map size in texels (default 2048)")
    render.add_argument("--msaa", type=positive_int, default=4, metavar="N",
                        help="MSAA samples (default 4; 1 turns antialiasing off)")
    render.add_argument("--size", default="1280x720", metavar="WxH", help="image size (default 1280x720)")
    render.add_argument("--camera", metavar="NAME|VIEW",
                        help=f"one of the model's cameras by name, or {CAMERA_FORM} (default: the model's first "
                             "camera, else a three-quarter view of its bounds)")
    render.add_argument("--background", action=argparse.BooleanOptionalAction, default=None,
                        help="draw the probe behind the model (default: on for the built-in sky, off for a probe)")
    render.add_argument("--threads", type=int, metavar="N", help="worker threads of the CPU stages (default: all)")
    tone = parser.add_argument_group("tone mapping")
    tone.add_argument("--tonemap", choices=TONE_OPERATORS, default=DEFAULT_RENDER_TONEMAP, metavar="OP",
                      help=f"operator for the display image: {', '.join(TONE_OPERATORS)} (default "
                           f"{DEFAULT_RENDER_TONEMAP}; 'gamma' is the first paper's gamma 1.8 and clamp)")
    tone.add_argument("--exposure", type=float, metavar="STOPS",
                      help="exposure compensation in stops (gamma, exposure, aces, neutral, drago)")
    tone.add_argument("--auto-exposure", action=argparse.BooleanOptionalAction, default=True,
                      help="gamma, exposure, aces, neutral: scale the log-average luminance to the key first "
                           "(default on: the renderer's units are absolute)")
    tone.add_argument("--key", type=key_value, metavar="A|auto",
                      help="key value the log average maps to (default 0.18) or 'auto' (reinhard, reinhard-local)")
    tone.add_argument("--white", type=float, metavar="L", help="reinhard: key-scaled luminance that maps to white")
    tone.add_argument("--gamma", type=float, metavar="G", help="gamma: display gamma (default 1.8)")
    out = parser.add_argument_group("output")
    out.add_argument("--out", required=True, metavar="FILE",
                     help="display image: .png, .jpg, .tif")
    out.add_argument("--exr", metavar="FILE", help="also write the linear HDR image (.exr, .hdr, .pfm)")


# --- view ------------------------------------------------------------------------------------------


def cmd_view(args: argparse.Namespace) -> int:
    """The GLFW viewer on a model (default: the demo cloister) lit by one or more probes (default:
    the built-in sky); keys and options in docs/viewer.md."""
    width, height = parse_size(args.size)
    if args.screenshot:
        check_output(args.screenshot, DISPLAY_EXTENSIONS, "--screenshot")
    if args.model is None:
        clock = Clock("building the demo cloister")
        scene, what = ibl.make_demo_scene(), "the demo scene"
    else:
        if not os.path.exists(args.model):
            raise ibl.Error(f"{args.model}: no such file")
        clock = Clock(f"loading model {args.model}")
        scene, what = ibl.load_scene(args.model, up_axis=args.up_axis, scale=args.scale), args.model
    clock.done(f"{len(scene.meshes)} meshes, {scene.triangle_count()} triangles")
    camera = choose_camera(args.camera, scene, what)
    probes = []
    for path in args.probe or []:
        clock = Clock(f"loading probe {path}")
        probes.append(ibl.Probe.load(path, layout=args.layout, rotation=args.rotation))
        clock.done(f"{probes[-1].width} x {probes[-1].height} {ibl.layout_name(probes[-1].layout)}")
    if not probes:
        probes.append(ibl.make_sky_probe())
    stage("viewing: drag to orbit, shift- or middle-drag to pan, wheel to zoom; P probe, M method, +/- lights, "
          "S shadows, B background, [ ] exposure, R reset, Esc quit")
    summary = ibl.run_viewer(scene, probes, width=width, height=height, method=args.method, lights=args.lights,
                             placement=args.placement, shadows=args.shadows != 0,
                             shadowed_lights=args.shadows if args.shadows != 0 else 16,
                             background=args.background, msaa_samples=args.msaa, exposure=args.exposure,
                             gamma=args.gamma, camera=camera, frames=args.frames, screenshot=args.screenshot,
                             keys=args.keys)
    print(f"{summary.frames} frames; {summary.title}")
    if args.screenshot:
        print(f"wrote {args.screenshot}")
    return 0


# --- composite -------------------------------------------------------------------------------------


class ProgressLine:
    """A long run's progress on stderr: on a terminal one line rewritten in place, elsewhere (a log,
    a pipe) a plain line as each stage starts, so the log stays short."""

    def __init__(self, stream=None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.tty = self.stream.isatty()
        self.stage = None
        self.open_line = False

    def __call__(self, stage: str, fraction: float) -> None:
        if self.tty:
            # \r returns to the line's start, ESC [K clears what a longer line left.
            self.stream.write(f"\r{fraction:6.1%} {stage}\x1b[K")
            self.stream.flush()
            self.open_line = True
        elif stage != self.stage:
            print(f"{fraction:4.0%} {stage}", file=self.stream, flush=True)
        self.stage = stage

    def end_line(self) -> None:
        """Ends the rewritten line, so what comes next (a warning, the results) starts its own."""
        if self.open_line:
            self.stream.write("\n")
            self.stream.flush()
            self.open_line = False


def cmd_composite(args: argparse.Namespace) -> int:
    """Puts virtual objects into a real HDR photograph lit by a distant probe and near lamps (the
    second paper; the job file's fields are in docs/compositing.md)."""
    if args.out:
        check_output(args.out, DISPLAY_EXTENSIONS, "--out")
    if args.exr:
        check_output(args.exr, (".exr",), "--exr")
    progress = None if args.quiet else ProgressLine()
    if progress:
        stage(f"compositing {args.job}")
    started = time.perf_counter()
    show = warnings.showwarning

    def show_on_own_line(*warning, **where) -> None:
        if progress:
            progress.end_line()
        show(*warning, **where)

    warnings.showwarning = show_on_own_line
    try:
        facts = ibl.composite_job(args.job, png=args.out, exr=args.exr, progress=progress)
    finally:
        warnings.showwarning = show
        if progress:
            progress.end_line()
    albedo = format_rgb(facts["floor_albedo"]) + (" (estimated)" if facts["floor_albedo_estimated"] else "")
    print(f"weights: near {facts['near_weight']:.4g}, distant {facts['distant_weight']:.4g}")
    print(f"floor albedo: {albedo}")
    if "camera_fit" in facts:
        print_camera_fit(facts["camera_fit"])
    for i, rgb in enumerate(facts["lamp_rgb"]):
        print(f"lamps[{i}] colour in the photograph: {format_rgb(rgb)}")
    for name in ("with", "without"):
        r = facts[name]
        state = "converged" if r["converged"] else "NOT converged"
        print(f"radiosity {name} objects: {r['patches']} patches, {r['steps']} steps, unshot "
              f"{r['unshot_share']:.2e} ({state}), {r['seconds']:.2f} s")
    print(f"done in {time.perf_counter() - started:.2f} s: " + ", ".join(p for p in (args.out, args.exr) if p))
    return 0


# --- calibrate -------------------------------------------------------------------------------------


def print_camera_fit(fit: ibl.CameraFit) -> None:
    print(f"camera against {len(fit.pairs)} points: RMS {fit.rms_px:.2f} px, worst {fit.worst_px:.2f} px "
          f"(points[{fit.worst}])")


def print_camera(camera: ibl.Camera) -> None:
    print(f"position {format_vector(camera.position, 4)}, target {format_vector(camera.target, 4)}, "
          f"up {format_vector(camera.up, 4)}, vertical fov {camera.vertical_fov_degrees:.3f} degrees")


def cmd_calibrate(args: argparse.Namespace) -> int:
    """Aligns a compositing job's camera with its photograph (docs/compositing.md, "Calibration"): a
    window shows the floor, lamps (light parts orange), objects and point pairs over the local image
    from the job's camera; keys nudge the camera and Enter saves it into the job. With --solve-only,
    prints the camera solved from the job's camera.points without a window."""
    if args.solve_only:
        camera, fit = ibl.load_job_camera(args.job)
        if fit is None:
            raise ibl.Error(f"{os.path.basename(args.job)}: camera.points: missing (--solve-only solves the camera "
                            "from 2D-3D point pairs)")
        print_camera_fit(fit)
        print_camera(camera)
        return 0
    width, height = parse_size(args.size) if args.size else (0, 0)
    if args.screenshot:
        check_output(args.screenshot, DISPLAY_EXTENSIONS, "--screenshot")
    print(ibl.calibration_viewer_help(), flush=True)
    summary = ibl.run_calibration_viewer(args.job, width=width, height=height, frames=args.frames,
                                         screenshot=args.screenshot, keys=args.keys.replace("\\n", "\n"))
    print(f"{summary.frames} frames; {summary.title}")
    print_camera(summary.camera)
    if summary.saved:
        print(f"saved the camera into {args.job}")
    if args.screenshot:
        print(f"wrote {args.screenshot}")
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

    demo = commands.add_parser("demo", help="render the built-in demo (the default job)",
                               description="Renders the built-in cloister under the built-in Preetham sky "
                                           f"({DEMO_SKY}) with 64 median-cut lights, 16 shadowed, and writes "
                                           "DIR/render.png (tone mapped), DIR/render.exr (linear HDR), "
                                           "DIR/lights.json and DIR/lights.png (the sky with its lights marked). "
                                           "The same as `render --out DIR/render.png --exr DIR/render.exr`.")
    demo.add_argument("--out", default="ibl-demo", metavar="DIR", help="output folder (default: ./ibl-demo)")
    demo.add_argument("--size", default="1280x720", metavar="WxH", help="image size (default 1280x720)")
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

    render = commands.add_parser(
        "render", help="render a model lit by a probe's lights",
        description="Renders a model (default: the built-in demo cloister) lit by lights found in a probe "
                    "(default: the built-in Preetham sky), with GLSL Blinn-Phong shading and shadow maps, on a "
                    "headless OpenGL context; writes a tone-mapped display image and, with --exr, the linear HDR "
                    "image. Progress and timings go to stderr.")
    add_render_arguments(render)
    render.set_defaults(run=cmd_render)

    view = commands.add_parser(
        "view", help="look at a model in a window",
        description="Opens a window on a model (default: the built-in demo cloister) lit by lights found in a "
                    "probe (default: the built-in sky). Left drag orbits, shift- or middle-drag pans, the wheel "
                    "zooms; P next probe, M next light method, + and - double or halve the lights, S shadows, "
                    "B background, [ and ] exposure, R reset the camera, Esc or Q quit. The title shows the "
                    "frame time. Needs a display (DISPLAY, or run under xvfb-run).")
    view.add_argument("model", metavar="MODEL", nargs="?",
                      help="model file: .3ds, .obj, .gltf/.glb, .ply, .stl, .wrl (default: the demo cloister)")
    view.add_argument("--up-axis", choices=["x", "y", "z"], help="the model's up axis (default: the format's)")
    view.add_argument("--scale", type=float, default=0.0, help="multiply the model's lengths (default: as they are)")
    view.add_argument("--probe", action="append", metavar="PROBE",
                      help="light probe; repeat it to switch between probes with P (default: the built-in sky)")
    view.add_argument("--layout", choices=LAYOUT_NAMES, help="the probes' layout (default: detected)")
    view.add_argument("--rotation", type=float, default=0.0, metavar="DEG", help="turn the probes about +Y (degrees)")
    view.add_argument("--method", choices=METHOD_NAMES, default="median-cut", help="light method at the start")
    view.add_argument("--lights", type=positive_int, default=0, metavar="N",
                      help="lights at the start (default: the method's; median-cut takes the power of two below)")
    view.add_argument("--placement", choices=[ibl.placement_name(p) for p in ibl.LightPlacement.__members__.values()],
                      default="directional", help="where the lights go around the model (default directional)")
    view.add_argument("--shadows", type=int, default=16, metavar="N",
                      help="shadow maps for the strongest N lights while shadows are on (default 16; -1 all; "
                           "0 starts with shadows off)")
    view.add_argument("--msaa", type=positive_int, default=4, metavar="N", help="MSAA samples (default 4)")
    view.add_argument("--size", default="1280x720", metavar="WxH", help="window size (default 1280x720)")
    view.add_argument("--camera", metavar="NAME|VIEW",
                      help=f"one of the model's cameras by name, or {CAMERA_FORM} (default: the model's first, "
                           "else a three-quarter view); R returns to it")
    view.add_argument("--background", action=argparse.BooleanOptionalAction, default=True,
                      help="draw the probe behind the model (default on)")
    view.add_argument("--exposure", type=float, default=0.0, metavar="STOPS",
                      help="exposure compensation after auto exposure (default 0)")
    view.add_argument("--gamma", type=float, default=1.8, metavar="G", help="display gamma (default 1.8)")
    view.add_argument("--frames", type=positive_int, default=0, metavar="N", help="close after N frames")
    view.add_argument("--screenshot", metavar="FILE", help="write the last frame as shown (.png, .jpg, .tif)")
    view.add_argument("--keys", default="", metavar="KEYS",
                      help="keys typed one after each frame, e.g. 'm+s' (scripted runs without a person)")
    view.set_defaults(run=cmd_view)

    composite = commands.add_parser("composite", help="put virtual objects into an HDR photograph (job file)",
                                    description=cmd_composite.__doc__)
    composite.add_argument("job", metavar="JOB", help="job file (.json), see docs/compositing.md")
    composite.add_argument("--out", metavar="FILE", help="tone-mapped composite (.png, .jpg, .tif)")
    composite.add_argument("--exr", metavar="FILE",
                           help="layered EXR: composite, mask, e2_with, e2_without, object")
    composite.add_argument("--quiet", action="store_true",
                           help="no progress on stderr (one updating line on a terminal, a line a stage otherwise)")
    composite.set_defaults(run=cmd_composite)

    calibrate = commands.add_parser("calibrate", help="align a job's camera with its photograph (window or points)",
                                    description=cmd_calibrate.__doc__)
    calibrate.add_argument("job", metavar="JOB", help="job file (.json), see docs/compositing.md")
    calibrate.add_argument("--solve-only", action="store_true",
                           help="print the camera solved from camera.points and its reprojection error; no window")
    calibrate.add_argument("--size", metavar="WxH", help="window size (default: the local image's, fitted to 1600x900)")
    calibrate.add_argument("--frames", type=positive_int, default=0, metavar="N", help="close after N frames")
    calibrate.add_argument("--screenshot", metavar="FILE", help="write the last frame as shown (.png, .jpg, .tif)")
    calibrate.add_argument("--keys", default="", metavar="KEYS",
                           help="keys typed one after each frame, e.g. 'dd\\n' (\\n is Enter: save); for scripted runs")
    calibrate.set_defaults(run=cmd_calibrate)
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
