"""Free cooling of the paper's gas from Python: E(t) and R(t) on log-log axes
with the exponents fitted over the last decade.

    PYTHONPATH=build/python python3 apps/python/free_cooling.py [OUTPUT_FOLDER]

Writes free_cooling.png and prints the fitted exponents. POLYDEM_EXAMPLE_QUICK=1
runs a small version (the tests use it).
"""
import os
import sys

import numpy as np

import polydem

out = sys.argv[1] if len(sys.argv) > 1 else "."
quick = os.environ.get("POLYDEM_EXAMPLE_QUICK") == "1"

scene = polydem.scene_from_dict({
    "name": "free cooling from Python",
    "particles": [{"shape": "rectangle", "aspect": 5.0}],    # 1 x 5 m rectangles
    "gas": {"n": 150 if quick else 500, "area_fraction": 0.07, "seed": 1},
    "contact": {"preset": "paper", "gamma_n": 1000.0},      # strong damping [1/s]
})
system = polydem.build_system(scene)
e0, r0 = system.translational_energy(), system.rotational_energy()

end = 3.0 if quick else 60.0                                 # [s]
times = np.logspace(-2, np.log10(end), 25)
E, R = [], []
for t in times:
    system.run_to(t)                                         # GIL released; Ctrl-C stops it
    E.append(system.translational_energy() / e0)
    R.append(system.rotational_energy() / r0)
E, R = np.array(E), np.array(R)

fe = polydem.fit_power_law(times, E, end / 10, end)
fr = polydem.fit_power_law(times, R, end / 10, end)
print(f"{system.size} particles to t = {system.time:.2f} s: E/E0 = {E[-1]:.3g}, R/R0 = {R[-1]:.3g}")
print(f"last decade: E ~ t^({fe[0]:.3f} +- {fe[1]:.3f}), R ~ t^({fr[0]:.3f} +- {fr[1]:.3f})")

import matplotlib  # noqa: E402
matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(6, 4.5))
ax.loglog(times, E, "o-", ms=3, label=f"E/E0 (last decade t^{fe[0]:.2f})")
ax.loglog(times, R, "s-", ms=3, label=f"R/R0 (last decade t^{fr[0]:.2f})")
ax.set_xlabel("t [s]")
ax.set_ylabel("energy / initial")
ax.set_title(scene.name)
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "free_cooling.png"), dpi=100)
print("wrote", os.path.join(out, "free_cooling.png"))
