"""`calibrate`: align a compositing job's camera with its photograph."""

from __future__ import annotations

import argparse
import os

import ibl

from .common import (DISPLAY_EXTENSIONS, check_not_inputs, check_output, format_vector, parse_size, positive_int,
                     print_camera_fit)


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
        check_not_inputs({"job": args.job}, {"--screenshot": args.screenshot})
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


def register(commands) -> None:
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
