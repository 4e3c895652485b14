"""A quantity computed per frame of a run's trajectory: the granular
temperature of the particles alone and of those in clusters, and the share
of particles in clusters, against time; with the energy series beside it.

    PYTHONPATH=build/python python3 apps/python/frame_quantity.py RUN_FOLDER [OUTPUT_FOLDER]

Writes frame_quantity.csv (t [s], share in clusters, T_alone and T_clustered
[m^2/s^2], the mean of (vx^2 + vy^2) / 2 over each group) and
frame_quantity.png into OUTPUT_FOLDER (default: the run folder), and prints
how far the whole gas's T from the frames is from energy.csv at the same
times (the same kinetic energy, two ways).
"""
import os
import sys

import numpy as np

import polydem

run = polydem.open_run(sys.argv[1])
out = sys.argv[2] if len(sys.argv) > 2 else sys.argv[1]
rows, worst, compared = [], 0.0, 0
e = run.energy
mass = run.system(0).state()["mass"]  # [kg], in id order
for f in run.frames:
    sizes = np.bincount(f.cluster)
    clustered = sizes[f.cluster] >= 2
    t_particle = 0.5 * (f.vx ** 2 + f.vy ** 2)  # [m^2/s^2] per unit mass
    alone = t_particle[~clustered].mean() if (~clustered).any() else np.nan
    together = t_particle[clustered].mean() if clustered.any() else np.nan
    rows.append((f.time, clustered.mean(), alone, together))
    # energy.csv's E_per_particle_J over the mean mass, at the sample nearest.
    k = int(np.argmin(np.abs(e["time_s"] - f.time)))
    if abs(e["time_s"][k] - f.time) < 1e-9 * max(1.0, f.time):
        compared += 1
        worst = max(worst, abs((0.5 * mass * (f.vx ** 2 + f.vy ** 2)).mean() / e["E_per_particle_J"][k] - 1.0))
rows = np.array(rows)
csv = os.path.join(out, "frame_quantity.csv")
np.savetxt(csv, rows, delimiter=",", header="time_s,share_in_clusters,T_alone_m2_s2,T_clustered_m2_s2", comments="")

import matplotlib  # noqa: E402
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(7, 4.5))
t = rows[:, 0]
keep = t > 0
ax.loglog(t[keep], rows[keep, 2], "o-", ms=3, label="T of particles alone")
ax.loglog(t[keep], rows[keep, 3], "s-", ms=3, label="T of particles in clusters")
ax.set_xlabel("t [s]")
ax.set_ylabel("T = <v^2>/2 [m^2/s^2]")
ax2 = ax.twinx()
ax2.semilogx(t[keep], rows[keep, 1], "k--", label="share in clusters")
ax2.set_ylabel("share of particles in clusters")
ax.legend(loc="lower left")
ax2.legend(loc="upper right")
ax.set_title(run.scene.name, fontsize=9)
png = os.path.join(out, "frame_quantity.png")
fig.tight_layout()
fig.savefig(png)
print(f"frame_quantity.py: {len(rows)} frames into {csv} and {png}; the kinetic energy from the frames against "
      f"energy.csv at {compared} common times: largest relative difference {worst:.2g}")
