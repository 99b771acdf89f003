"""`render`: a model lit by a probe's lights, drawn on a headless OpenGL context."""

from __future__ import annotations

import argparse
import os
import time

import ibl

from .common import (CAMERA_FORM, DISPLAY_EXTENSIONS, LAYOUT_NAMES, METHOD_NAMES, TONE_OPERATORS, Clock,
                     azimuth_elevation, check_output, choose_camera, format_vector, key_value, parse_size,
                     positive_int)

# The operator the renderer's pictures are tone mapped with unless --tonemap says otherwise, and
# how it is exposed: see RENDER_TONEMAP_HELP.
DEFAULT_RENDER_TONEMAP = "aces"
FLOAT_EXTENSIONS = (".exr", ".hdr", ".pfm")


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


def register(commands) -> None:
    render = commands.add_parser(
        "render", help="render a model lit by a probe's lights",
        description="Renders a model (default: the built-in demo cloister) lit by lights found in a probe "
                    "(default: the built-in Preetham sky), with GLSL Blinn-Phong shading and shadow maps, on a "
                    "headless OpenGL context; writes a tone-mapped display image and, with --exr, the linear HDR "
                    "image. Progress and timings go to stderr.")
    add_render_arguments(render)
    render.set_defaults(run=cmd_render)
