"""Plays a run's trajectory with matplotlib: the particles drawn as the
polygons and discs they are, coloured by their cluster (grey: alone), one
picture per frame.

    PYTHONPATH=build/python python3 apps/python/play_trajectory.py RUN_FOLDER [OUTPUT_FOLDER] [--frames K]

RUN_FOLDER is a polydem-run folder with a trajectory (the default scene writes
one: `./build/apps/polydem-run --out results`). Writes trajectory.gif (every
frame, or K of them evenly spread) and trajectory_last.png (the last frame)
into OUTPUT_FOLDER (default: the run folder). With a display and no output
folder given, shows the animation instead of writing the GIF.
"""
import argparse
import os

import matplotlib
import numpy as np

import polydem

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("run")
parser.add_argument("out", nargs="?")
parser.add_argument("--frames", type=int, default=0, help="frames in the animation (0: all)")
args = parser.parse_args()
if os.environ.get("POLYDEM_EXAMPLE_QUICK") == "1":
    args.frames = args.frames or 6
show = args.out is None and os.environ.get("DISPLAY") and matplotlib.get_backend().lower() != "agg"
out = args.out or args.run

import matplotlib.pyplot as plt  # noqa: E402  (after the backend is known)
from matplotlib.animation import FuncAnimation, PillowWriter  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402

run = polydem.open_run(args.run)
frames = run.frames
outlines = frames.outlines
lower, size = frames.box
picked = range(len(frames)) if args.frames <= 0 else np.unique(np.linspace(0, len(frames) - 1, args.frames).astype(int))
e = run.energy
palette = plt.get_cmap("tab20")


def colours(frame):
    """Grey for a particle alone, else a colour per cluster (by its label)."""
    sizes = np.bincount(frame.cluster)
    c = np.array([palette(int(label) % 20) for label in frame.cluster])
    c[sizes[frame.cluster] < 2] = (0.75, 0.75, 0.75, 1.0)
    return c


fig, ax = plt.subplots(figsize=(6.4, 6.4 * size[1] / size[0] + 0.4), dpi=100)
ax.set_xlim(lower[0], lower[0] + size[0])
ax.set_ylim(lower[1], lower[1] + size[1])
ax.set_aspect("equal")
ax.set_xlabel("x [m]")
ax.set_ylabel("y [m]")
polys = PolyCollection([], edgecolors="black", linewidths=0.3)
ax.add_collection(polys)
title = ax.set_title("")


def draw(k):
    f = frames[int(k)]
    polys.set_verts(polydem.run.outline_polygons(f, outlines))
    polys.set_facecolors(colours(f))
    ratio = np.interp(f.time, e["time_s"], e["E_over_E0"])
    in_clusters = np.mean(np.bincount(f.cluster)[f.cluster] >= 2)
    title.set_text(f"t = {f.time:.3g} s   E/E0 = {ratio:.3g}   {100 * in_clusters:.0f}% in clusters")
    return polys, title


animation = FuncAnimation(fig, draw, frames=list(picked), blit=False)
if show:
    plt.show()
else:
    gif = os.path.join(out, "trajectory.gif")
    animation.save(gif, writer=PillowWriter(fps=8))
    draw(len(frames) - 1)
    last = os.path.join(out, "trajectory_last.png")
    fig.savefig(last)
    print(f"play_trajectory.py: {len(picked)} of {len(frames)} frames in {gif}; the last frame in {last}")
