"""The paper's fig. 1b from Python: E_T(t)/E_T0 through a face-on collision of two
1 x 5 m rectangles at 1 m/s, one curve per damping rate, and the restitution table.

    PYTHONPATH=build/python python3 apps/python/restitution_curve.py [OUTPUT_FOLDER]

Writes restitution_curve.png and prints the table (a NumPy record array).
"""
import os
import sys

import polydem

out = sys.argv[1] if len(sys.argv) > 1 else "."
rect = polydem.paper_rectangle(5.0)
gammas = [1.0, 10.0, 100.0, 1000.0]                          # [1/s]
pose_b = (0.0, 1.01, 0.0)                                    # 1 cm above a, long faces parallel

table = polydem.restitution_table(rect, rect, pose_b, gammas)
print("gamma_N [1/s]   e_n        E_T/E_T0 (cm frame)   t_c [s]")
for row in table:
    print(f"{row['gamma_n']:10.0f}   {row['e_n']:.6f}   {row['energy_ratio_cm']:.6f}          {row['duration']:.3e}")

import matplotlib  # noqa: E402
matplotlib.use(os.environ.get("MPLBACKEND", "Agg"))
import matplotlib.pyplot as plt  # noqa: E402

fig, ax = plt.subplots(figsize=(6, 4.5))
for g in gammas:
    # In the centre-of-mass frame, as the paper plots it: each body at 0.5 m/s.
    r = polydem.simulate_impact(rect, rect, pose_b, vy=-0.5, velocity_a=(0.0, 0.5), gamma_n=g, record=True)
    ax.plot(r["trace_t"] * 1e3, r["trace_energy"], label=f"gamma_N = {g:g} 1/s")
ax.set_xlabel("t - t_contact [ms]")
ax.set_ylabel("E_T(t) / E_T0 (centre-of-mass frame)")
ax.set_title("face-on collision at 1 m/s (paper fig. 1b)")
ax.legend()
fig.tight_layout()
fig.savefig(os.path.join(out, "restitution_curve.png"), dpi=100)
print("wrote", os.path.join(out, "restitution_curve.png"))
