"""`composite`: virtual objects in an HDR photograph, from a job file."""

from __future__ import annotations

import argparse
import sys
import time
import warnings

import ibl

from .common import DISPLAY_EXTENSIONS, check_output, format_rgb, print_camera_fit, stage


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
    if facts["fit_residual"] > 0:
        print(f"\"auto\" fit: {100 * facts['fit_residual']:.1f}% of the floor's light unexplained")
    if "camera_fit" in facts:
        print_camera_fit(facts["camera_fit"])
    if "distant_position" in facts:
        print(f"distant image taken at: {format_rgb(facts['distant_position'])}")
    for i, rgb in enumerate(facts["lamp_rgb"]):
        print(f"lamps[{i}] radiance: {format_rgb(rgb)}")
    for name in ("with", "without"):
        r = facts[name]
        state = "converged" if r["converged"] else "NOT converged"
        print(f"radiosity {name} objects: {r['patches']} patches, {r['steps']} steps, unshot "
              f"{r['unshot_share']:.2e} ({state}), {r['seconds']:.2f} s")
    print(f"done in {time.perf_counter() - started:.2f} s: " + ", ".join(p for p in (args.out, args.exr) if p))
    return 0


def register(commands) -> None:
    composite = commands.add_parser("composite", help="put virtual objects into an HDR photograph (job file)",
                                    description=cmd_composite.__doc__)
    composite.add_argument("job", metavar="JOB", help="job file (.json), see docs/compositing.md")
    composite.add_argument("--out", metavar="FILE", help="tone-mapped composite (.png, .jpg, .tif)")
    composite.add_argument("--exr", metavar="FILE",
                           help="layered EXR: composite, mask, e2_with, e2_without, object")
    composite.add_argument("--quiet", action="store_true",
                           help="no progress on stderr (one updating line on a terminal, a line a stage otherwise)")
    composite.set_defaults(run=cmd_composite)
