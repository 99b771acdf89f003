"""`render`: a model lit by a probe's lights, drawn on a headless OpenGL context."""

from __future__ import annotations

import argparse
import math

import ibl

from .common import (CAMERA_FORM, LAYOUT_NAMES, METHOD_NAMES, TONE_OPERATORS, key_value, load_job_alone, parse_size,
                     positive_int, stage, whole_number)

# The operator the renderer's pictures are tone mapped with unless --tonemap says otherwise (how
# it is exposed: tone_options).
DEFAULT_RENDER_TONEMAP = "aces"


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
    try:
        utc = when.astimezone(dt.timezone.utc)
    except OverflowError:
        raise ibl.Error(f"--sky-date {args.sky_date} --sky-time {args.sky_time}: in UTC that is past the calendar's "
                        "years 1 to 9999") from None
    if not -90.0 <= args.latitude <= 90.0:
        raise ibl.Error(f"--latitude {args.latitude:g}: must be -90 to 90 degrees")
    if not -180.0 <= args.longitude <= 180.0:
        raise ibl.Error(f"--longitude {args.longitude:g}: must be -180 to 180 degrees (east positive)")
    if not 1.7 <= args.turbidity <= 10.0:
        raise ibl.Error(f"--turbidity {args.turbidity:g}: the sky model holds for 2 (very clear) to 10 (hazy)")
    return ibl.SkyOptions(latitude_degrees=args.latitude, longitude_degrees=args.longitude, year=utc.year,
                          month=utc.month, day=utc.day,
                          hour_utc=utc.hour + utc.minute / 60 + (utc.second + utc.microsecond / 1e6) / 3600,
                          turbidity=args.turbidity)


def tone_options(args: argparse.Namespace) -> ibl.ToneMapOptions:
    """The display image's tone mapping from render's options. The renderer's units are absolute
    (the built-in sky's kcd/m^2 put a sunlit wall near 30), so the operators that take an exposure
    get auto exposure (log average to the key) unless --no-auto-exposure."""
    tone = ibl.ToneMapOptions()
    tone.op = ibl.parse_tone_operator(args.tonemap)
    tone.auto_exposure = args.auto_exposure
    for name in ("exposure", "white", "gamma"):
        if getattr(args, name) is not None:
            setattr(tone, name, getattr(args, name))
    if args.key == "auto":
        tone.auto_key = True
    elif args.key is not None:
        tone.key = args.key
    return tone


def spacing_metres(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a length in metres, got {text}") from None
    if not (value >= 0.0 and math.isfinite(value)):
        raise argparse.ArgumentTypeError(f"must be 0 (automatic) or a positive length in metres, got {text}")
    return value


def gather_rays(text: str) -> int:
    value = whole_number(text)
    if not 16 <= value <= 4096:
        raise argparse.ArgumentTypeError(f"must be 16 to 4096 rays, got {text}")
    return value


def job_from_arguments(args: argparse.Namespace) -> ibl.RenderJob:
    """The render job the command line's options describe (the C++ job checks the rest)."""
    job = ibl.RenderJob()
    width, height = parse_size(args.size)
    job.render.width, job.render.height = width, height
    job.render.light_groups = args.light_groups
    job.render.shadowed_lights = args.shadows
    job.render.shadow_map_size = args.shadow_map
    job.render.msaa_samples = args.msaa
    job.background = args.background
    job.render.reflections = args.reflections
    job.indirect = args.indirect
    job.indirect_light.spacing = args.indirect_spacing
    job.indirect_light.rays = args.indirect_rays
    if args.model is not None:
        job.model = args.model
    job.model_options.up_axis = args.up_axis
    job.model_options.scale = args.scale
    if args.probe is None:
        job.sky = sky_options(args)
    else:
        job.probe = args.probe
    if args.layout is not None:
        job.probe_options.layout = ibl.parse_layout(args.layout)
    job.probe_options.rotation_degrees = args.rotation
    job.probe_options.flip_vertical = args.flip_vertical
    job.probe_options.intensity = args.intensity
    job.lights.method = ibl.parse_method(args.method)
    job.lights.count = args.lights
    job.lights.separation_degrees = args.separation
    job.rig.placement = ibl.parse_placement(args.placement)
    job.rig.ambient = args.ambient
    job.camera = args.camera or ""
    job.tone = tone_options(args)
    job.image = args.out
    job.hdr = args.exr
    return job


# What a --job file leaves to the command line (where the images go, threads).
JOB_OVERRIDES = ("out", "exr", "threads")


def job_from_file(args: argparse.Namespace) -> ibl.RenderJob:
    job = load_job_alone(args, JOB_OVERRIDES, "render")
    if args.out:
        job.image = args.out
    if args.exr:
        job.hdr = args.exr
    if job.image is None and job.hdr is None:
        raise ibl.Error(f"--job {args.job}: the job names no output: give --out (or \"image\" in the job)")
    return job


def print_step(step: ibl.RenderStep) -> None:
    """Progress on stderr as each stage starts ("loading model x.obj...") and ends (what it made, seconds)."""
    if step.done:
        stage(f"  {step.detail + ', ' if step.detail else ''}{step.seconds:.2f} s")
    else:
        stage(f"{step.stage}...")


def render_job(args: argparse.Namespace) -> ibl.RenderJobResult:
    """The whole render through libibl's C++ render job: model, probe, lights, GL context, upload,
    render, tone map, write."""
    if args.job:
        job = job_from_file(args)
    else:
        if not args.out and not args.exr:
            raise ibl.Error("render: give --out FILE (the display image), --exr FILE (the linear HDR image) or both, "
                            "or --job JOB")
        job = job_from_arguments(args)
    if args.threads is not None:
        ibl.set_thread_count(args.threads)
    result = ibl.run_render_job(job, progress=print_step)
    facts = (f"{job.render.width} x {job.render.height}, {result.model}, camera '{result.camera.name}', "
             f"{len(result.rig)} {ibl.method_name(job.lights.method)} lights")
    timing = f"rendered in {result.render_seconds:.2f} s, {result.total_seconds:.1f} s in all"
    if job.image is not None:
        print(f"wrote {job.image} ({facts}, tone mapped {ibl.tone_operator_name(job.tone.op)}; {timing})")
        if job.hdr is not None:
            print(f"wrote {job.hdr} (linear HDR RGB)")
    elif job.hdr is not None:
        print(f"wrote {job.hdr} (linear HDR RGB, {facts}; {timing})")
    return result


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
    probe.add_argument("--intensity", type=float, default=1.0, metavar="K",
                       help="scale the probe's radiance by K (default 1)")
    probe.add_argument("--method", choices=METHOD_NAMES, default="median-cut",
                       help="how lights are found (default median-cut)")
    probe.add_argument("--lights", type=whole_number, default=0, metavar="N",
                       help="number of lights (default: the method's, 256 for median-cut, 64 for lloyd, the first paper's "
                            "49 for brightest; a power of two for median-cut)")
    probe.add_argument("--separation", type=float, default=0.0, metavar="DEG",
                       help="brightest: minimum angle between two lights")
    probe.add_argument("--placement", choices=[ibl.placement_name(p) for p in ibl.LightPlacement.__members__.values()],
                       default="directional", help="where the lights go around the model (default directional)")
    probe.add_argument("--ambient", action=argparse.BooleanOptionalAction, default=True,
                       help="add the residual ambient, the probe's light the lights leave (default on; --no-ambient: "
                            "the lights alone)")
    sky = parser.add_argument_group("built-in sky (without --probe)")
    sky.add_argument("--sky-date", default="2026-06-21", metavar="YYYY-MM-DD", help="date (default 2026-06-21)")
    sky.add_argument("--sky-time", default="15:00", metavar="HH:MM",
                     help="time of day in UTC, or with an offset such as 17:00+02:00 (default 15:00 UTC)")
    sky.add_argument("--latitude", type=float, default=43.5, metavar="DEG", help="north positive (default 43.5)")
    sky.add_argument("--longitude", type=float, default=16.4, metavar="DEG", help="east positive (default 16.4)")
    sky.add_argument("--turbidity", type=float, default=3.0, metavar="T",
                     help="2 (very clear) to 10 (hazy), default 3")
    render = parser.add_argument_group("rendering")
    render.add_argument("--light-groups", type=whole_number, default=32, metavar="K",
                        help="shade and shadow the lights in at most K groups, strong lights alone and the rest "
                             "clustered by direction with soft shadows (default 32; 0: every light on its own, "
                             "as the first paper)")
    render.add_argument("--shadows", type=whole_number, default=-1, metavar="N",
                        help="shadow maps for the strongest N light groups (default -1: all; 0 none)")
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
    render.add_argument("--reflections", action=argparse.BooleanOptionalAction, default=False,
                        help="glossy reflections of the probe on specular materials, in place of the lights' "
                             "highlights (default off)")
    render.add_argument("--indirect", action=argparse.BooleanOptionalAction, default=True,
                        help="bake the light the model's surfaces reflect onto each other and add it (default on: "
                             "without it shadowed and enclosed places are too dark; off: direct light only, as "
                             "the first paper)")
    render.add_argument("--indirect-spacing", type=spacing_metres, default=0.0, metavar="M",
                        help="the finest detail of the indirect light: the model is refined to edges of at most M "
                             "metres (default 0: its bounding-box diagonal / 64)")
    render.add_argument("--indirect-rays", type=gather_rays, default=128, metavar="N",
                        help="gather rays a vertex, 16 to 4096 (default 128)")
    render.add_argument("--threads", type=whole_number, metavar="N", help="worker threads of the CPU stages (default: all)")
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
    out.add_argument("--out", metavar="FILE", help="display image: .png, .jpg, .tif")
    out.add_argument("--exr", metavar="FILE", help="the linear HDR image: .exr, .hdr, .pfm (give --out, --exr or both)")


def register(commands) -> None:
    render = commands.add_parser(
        "render", help="render a model lit by a probe's lights",
        description="Renders a model (default: the built-in demo cloister) lit by lights found in a probe "
                    "(default: the built-in Preetham sky), with GLSL Blinn-Phong shading and shadow maps, on a "
                    "headless OpenGL context; writes a tone-mapped display image and, with --exr, the linear HDR "
                    "image. Progress and timings go to stderr.")
    add_render_arguments(render)
    render.add_argument("--job", metavar="JOB",
                        help="a render job file (.json, docs/render-job.md) instead of the options above; "
                             "--out and --exr may still say where the images go")
    # The parser itself, so --job can tell which options were given: those not at its defaults.
    render.set_defaults(run=cmd_render, parser=render)
