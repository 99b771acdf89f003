"""`info`: the figures of a light probe."""

from __future__ import annotations

import argparse
import json
import math

import ibl

from .common import add_probe_arguments, azimuth_elevation, format_rgb, format_vector, load_probe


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


def register(commands) -> None:
    info = commands.add_parser("info", help="figures of a light probe",
                               description="Prints a probe's size, layout, valid pixels, luminance range, "
                                           "dynamic range, total power and its brightest region.")
    add_probe_arguments(info)
    info.add_argument("--json", action="store_true", help="print the figures as JSON")
    info.set_defaults(run=cmd_info)
