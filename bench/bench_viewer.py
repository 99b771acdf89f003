"""Frame time of the viewer (ibl.run_viewer) orbiting the demo cloister with the arrow keys at
640x360 under its defaults (256 median-cut lights, all shadowed, 4x MSAA, moving frames kept at
10 a second), against the same orbit with every frame drawn in full (moving_frame_rate 0), in the
same run; and the frame that draws the view in full once it rests. Under Xvfb:

    PYTHONPATH=build/python xvfb-run -a -s "-screen 0 1920x1080x24 -noreset" /usr/bin/python3 bench/bench_viewer.py \\
        [--size 640x360] [--turns 12] [--runs 3]

A frame's time is render, tone mapping and display, as the window's title reads it; each figure
is the median over the runs of the last frame of a session whose script turns the view 5 degrees
a frame (the turns before it let the renderer's shadow reuse and the moving size settle).
"""

import argparse
import statistics

import ibl


def last_frame(scene, probe, width, height, frames, keys, moving_frame_rate):
    summary = ibl.run_viewer(scene, [probe], width=width, height=height, frames=frames, keys=keys,
                             moving_frame_rate=moving_frame_rate)
    return summary.last_frame_ms, summary.title


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--size", default="640x360", metavar="WxH")
    parser.add_argument("--turns", type=int, default=12, help="5-degree turns before the timed frame")
    parser.add_argument("--runs", type=int, default=3)
    args = parser.parse_args()
    width, height = (int(v) for v in args.size.split("x"))
    scene, probe = ibl.make_demo_scene(), ibl.make_sky_probe()
    keys = "→" * args.turns
    print(f"demo cloister, {scene.triangle_count()} triangles, {width}x{height}, median of {args.runs} runs")
    rows = [("orbit, every frame in full (moving_frame_rate 0)", args.turns + 1, 0.0),
            ("orbit, defaults (moving frames at 10/s)", args.turns + 1, 10.0),
            ("the view at rest after the orbit, defaults", args.turns + 2, 10.0)]
    baseline = None
    print(f"{'':50} {'ms':>8} {'frames/s':>9} {'x full':>7}  last title")
    for label, frames, rate in rows:
        runs = [last_frame(scene, probe, width, height, frames, keys, rate) for _ in range(args.runs)]
        ms = statistics.median(t for t, _ in runs)
        baseline = baseline or ms
        print(f"{label:50} {ms:8.1f} {1000.0 / ms:9.1f} {ms / baseline:7.2f}  {runs[-1][1].split(' — ')[-1]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
