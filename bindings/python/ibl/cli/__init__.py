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
import sys
import warnings
from typing import Sequence

import ibl

from . import calibrate, composite, demo, info, lights, render, resample, tonemap, view

# In the order `--help` lists them.
COMMANDS = (info, lights, demo, resample, tonemap, render, view, composite, calibrate)


class Parser(argparse.ArgumentParser):
    """Reports a bad command line as every other error: ``ibl: error: ...`` (with the command's
    name and usage), status 2; its subcommands' parsers are of this class too."""

    def error(self, message: str):
        self.print_usage(sys.stderr)
        command = self.prog.removeprefix("python3 -m ibl").strip()
        print(f"ibl: error: {command + ': ' if command else ''}{message}", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(prog="python3 -m ibl", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--version", action="version", version=f"libibl {ibl.__version__}")
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.register(commands)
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
