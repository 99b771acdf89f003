"""`view`: a model lit by probes in a window."""

from __future__ import annotations

import argparse

import ibl

from .common import (CAMERA_FORM, DISPLAY_EXTENSIONS, LAYOUT_NAMES, METHOD_NAMES, Clock, check_not_inputs, check_output,
                     load_job_alone, parse_size, positive_int, stage, whole_number)


def cmd_view(args: argparse.Namespace) -> int:
    """The GLFW viewer on a model (default: the demo cloister) lit by one or more probes (default:
    the built-in sky); keys and options in docs/viewer.md."""
    if args.screenshot:
        check_output(args.screenshot, DISPLAY_EXTENSIONS, "--screenshot")
        check_not_inputs({"model": args.model, "job": args.job, **{"probe " + p: p for p in args.probe or []}},
                         {"--screenshot": args.screenshot})
    if args.job:
        return view_job(args)
    width, height = parse_size(args.size)
    job = ibl.RenderJob()  # the render command's model, probe and camera rules
    job.model = args.model
    job.model_options.up_axis = args.up_axis
    job.model_options.scale = args.scale
    job.camera = args.camera or ""
    clock = Clock("building the demo cloister" if args.model is None else f"loading model {args.model}")
    scene = ibl.job_scene(job)
    clock.done(f"{len(scene.meshes)} meshes, {scene.triangle_count()} triangles")
    camera = ibl.job_camera(job, scene)
    if args.layout is not None:
        job.probe_options.layout = ibl.parse_layout(args.layout)
    job.probe_options.rotation_degrees = args.rotation
    probes = []
    for path in args.probe or []:
        job.probe = path
        clock = Clock(f"loading probe {path}")
        probes.append(ibl.job_probe(job))
        clock.done(f"{probes[-1].width} x {probes[-1].height} {ibl.layout_name(probes[-1].layout)}")
    if not probes:
        job.probe = None
        probes.append(ibl.job_probe(job))
    stage("viewing: drag or arrow keys to orbit, shift- or middle-drag to pan, wheel to zoom; P probe, M method, +/- lights, "
          "S shadows, B background, [ ] exposure, R reset, Esc quit")
    summary = ibl.run_viewer(scene, probes, width=width, height=height, method=args.method, lights=args.lights,
                             placement=args.placement, shadows=args.shadows != 0,
                             shadowed_lights=args.shadows if args.shadows != 0 else -1,
                             background=args.background, indirect=args.indirect, msaa_samples=args.msaa,
                             moving_frame_rate=args.moving_rate, exposure=args.exposure,
                             gamma=args.gamma, camera=camera, frames=args.frames, screenshot=args.screenshot,
                             keys=args.keys)
    print(f"{summary.frames} frames; {summary.title}")
    if args.screenshot:
        print(f"wrote {args.screenshot}")
    return 0


# What a --job file leaves to the command line: how long the window stays and what it shows.
VIEW_JOB_OVERRIDES = ("gamma", "moving_rate", "frames", "screenshot", "keys")


def view_job(args: argparse.Namespace) -> int:
    """The viewer on a render job file: its model (or the demo), probe (or sky), lights, shadows,
    size, MSAA, background, camera and exposure (a front end's hand-over: FreeCAD's Live view)."""
    job = load_job_alone(args, VIEW_JOB_OVERRIDES, "view")
    clock = Clock("building the demo cloister" if job.model is None else f"loading model {job.model}")
    scene = ibl.job_scene(job)
    clock.done(f"{len(scene.meshes)} meshes, {scene.triangle_count()} triangles")
    camera = ibl.job_camera(job, scene)
    clock = Clock("making the sky" if job.probe is None else f"loading probe {job.probe}")
    probe = ibl.job_probe(job)
    clock.done(f"{probe.width} x {probe.height} {ibl.layout_name(probe.layout)}")
    shadowed = job.render.shadowed_lights
    summary = ibl.run_viewer(scene, [probe], width=job.render.width, height=job.render.height,
                             method=job.lights.method, lights=job.lights.count, placement=job.rig.placement,
                             shadows=shadowed != 0, shadowed_lights=shadowed if shadowed != 0 else -1,
                             background=job.background if job.background is not None else job.probe is None,
                             indirect=job.indirect, indirect_light=job.indirect_light,
                             msaa_samples=job.render.msaa_samples, moving_frame_rate=args.moving_rate,
                             exposure=job.tone.exposure, gamma=args.gamma,
                             camera=camera, frames=args.frames, screenshot=args.screenshot, keys=args.keys)
    print(f"{summary.frames} frames; {summary.title}")
    if args.screenshot:
        print(f"wrote {args.screenshot}")
    return 0


def register(commands) -> None:
    view = commands.add_parser(
        "view", help="look at a model in a window",
        description="Opens a window on a model (default: the built-in demo cloister) lit by lights found in a "
                    "probe (default: the built-in sky). Left drag or the arrow keys orbit, shift- or middle-drag "
                    "pans, the wheel zooms; P next probe, M next light method, + and - double or halve the lights, S shadows, "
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
    view.add_argument("--shadows", type=whole_number, default=-1, metavar="N",
                      help="shadow maps for the strongest N light groups while shadows are on (default -1: all; "
                           "0 starts with shadows off)")
    view.add_argument("--msaa", type=positive_int, default=4, metavar="N", help="MSAA samples (default 4)")
    view.add_argument("--size", default="1280x720", metavar="WxH", help="window size (default 1280x720)")
    view.add_argument("--moving-rate", type=float, default=10.0, metavar="FPS",
                      help="while the view moves, draw frames at half or a quarter of the size (no MSAA) when full "
                           "ones cannot keep this rate, then once in full when it rests (default 10; 0: always full)")
    view.add_argument("--camera", metavar="NAME|VIEW",
                      help=f"one of the model's cameras by name, or {CAMERA_FORM} (default: the model's first, "
                           "else a three-quarter view); R returns to it")
    view.add_argument("--background", action=argparse.BooleanOptionalAction, default=True,
                      help="draw the probe behind the model (default on)")
    view.add_argument("--indirect", action=argparse.BooleanOptionalAction, default=True,
                      help="bake the light the model's surfaces reflect onto each other for each light set shown "
                           "(default on; seconds on the demo before the first frame and after P, M, + or -)")
    view.add_argument("--exposure", type=float, default=0.0, metavar="STOPS",
                      help="exposure compensation after auto exposure (default 0)")
    view.add_argument("--gamma", type=float, default=1.8, metavar="G", help="display gamma (default 1.8)")
    view.add_argument("--frames", type=positive_int, default=0, metavar="N", help="close after N frames")
    view.add_argument("--screenshot", metavar="FILE", help="write the last frame as shown (.png, .jpg, .tif)")
    view.add_argument("--keys", default="", metavar="KEYS",
                      help="keys typed one after each frame, e.g. 'm+s', the arrows as '←→↑↓' (scripted runs without a person)")
    view.add_argument("--job", metavar="JOB",
                      help="a render job file (.json, docs/render-job.md) for the model, probe or sky, lights, "
                           "size and camera instead of the options above; --gamma, --moving-rate, --frames, "
                           "--screenshot and --keys may still be given")
    view.set_defaults(run=cmd_view, parser=view)
