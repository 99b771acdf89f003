"""Find the lights in an HDR probe, compare the three methods, save the best as JSON.

    PYTHONPATH=build/python /usr/bin/python3 examples/probe_lights.py PROBE [lights.json]
"""

import sys

import ibl


def main(probe_path: str, json_path: str = "lights.json") -> None:
    probe = ibl.Probe.load(probe_path)
    stats = ibl.compute_statistics(probe)
    print(f"{probe_path}: {probe.width} x {probe.height} {probe.layout.name}, "
          f"{stats.dynamic_range_stops:.1f} stops, brightest region {100 * stats.brightest_share:.1f}% of the light")
    normals = ibl.sphere_normals(256)
    best = None
    for method in ("brightest", "median-cut", "lloyd"):
        lights = ibl.extract_lights(probe, method=method, count=64 if method != "brightest" else 49)
        error = ibl.irradiance_error(probe, lights, normals)
        print(f"  {method:10s} {len(lights.lights):3d} lights, irradiance error mean {100 * error.mean_relative:.2f}%")
        if best is None or error.mean_relative < best[0]:
            best = (error.mean_relative, lights)
    best[1].save(json_path)
    print(f"wrote {json_path} ({best[1].method})")


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    main(*sys.argv[1:])
