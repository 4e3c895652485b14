"""Reads a run's trajectory.gsd with Debian's gsd package (gsd.hoomd, the
reader OVITO's and HOOMD-blue's users have) and checks it against the run:
the frames at the times the scene asked for (linear frames here), N, the box,
the shapes' vertices equal to the species' (rectangles 1 x aspect, long side
along x), and at every snapshot time the positions, angles and velocities
equal the state file's: to the bit in the double-precision log chunks, and to
float32 rounding in the schema's own (relative 6e-8 of the box or of 1).

usage: check_trajectory.py RUN_FOLDER FRAMES END_TIME ASPECT
"""
import glob
import os
import sys

import numpy as np
from run_folder import Failures, state  # tests/apps/run_folder.py
import gsd.hoomd

folder, frames, end_time, aspect = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
failures = Failures()
check = failures.check


traj = gsd.hoomd.open(os.path.join(folder, "trajectory.gsd"), "rb")
check(len(traj) == frames + 1, f"{len(traj)} frames, expected {frames + 1}")
times = np.array([f.log["time_s"][0] for f in traj])
expected = end_time * np.arange(frames + 1) / frames
# Each frame at the first step at or after its time (dt apart at most).
dt_bound = 1e-3
check(len(times) == len(expected) and np.all(np.abs(times - expected) <= dt_bound),
      f"frame times {times} are not {expected}")
check(np.all(np.diff([int(f.configuration.step) for f in traj]) > 0), "configuration/step does not increase")
first = traj[0]
n = first.particles.N
meta0, table0 = state(glob.glob(os.path.join(folder, "state_t0000.000.csv"))[0])
check(n == len(table0), f"N = {n}, the state file has {len(table0)} particles")
lx, ly = (float(v) for v in meta0["box_size_m"].split(","))
lower = np.array([float(v) for v in meta0["box_lower_m"].split(",")])
box = first.configuration.box
check(np.allclose(box[:2], [lx, ly], rtol=6e-8) and box[2] == 0.0 and first.configuration.dimensions == 2,
      f"box {box}, dimensions {first.configuration.dimensions}; expected {lx} x {ly}, 2D")
# Shapes: each type's polygon is the 1 x aspect rectangle about its centroid.
import json
rect = {(round(sx * aspect / 2, 6), round(sy * 0.5, 6)) for sx in (-1, 1) for sy in (-1, 1)}
for t, shape in zip(first.particles.types, first.particles.type_shapes):
    check(shape["type"] == "Polygon" and shape.get("rounding_radius", 0) == 0, f"type {t}: shape {shape}")
    got = {(round(x, 6), round(y, 6)) for x, y in shape["vertices"]}
    check(got == rect, f"type {t}: vertices {shape['vertices']}, expected {sorted(rect)}")
# At every snapshot time: the frame at that time against the state file.
compared = 0
for path in sorted(glob.glob(os.path.join(folder, "state_t*.csv"))):
    meta, table = state(path)
    t = float(meta["time_s"])
    k = int(np.argmin(np.abs(times - t)))
    if abs(times[k] - t) > 0.0:
        failures.append(f"{os.path.basename(path)}: no frame at t = {t} (nearest {times[k]})")
        continue
    f = traj[k]
    ids = np.array([int(r["id"]) for r in table])
    col = {c: np.array([float(r[c]) for r in table])[np.argsort(ids)] for c in
           ("x_m", "y_m", "angle_rad", "vx_m_per_s", "vy_m_per_s", "spin_rad_per_s")}
    exact_xy = f.log["particles/position_m"]
    exact_v = f.log["particles/velocity_m_per_s"]
    check(np.array_equal(exact_xy[:, 0], col["x_m"]) and np.array_equal(exact_xy[:, 1], col["y_m"]),
          f"t = {t}: log/particles/position_m differs from {os.path.basename(path)}")
    check(np.array_equal(f.log["particles/angle_rad"], col["angle_rad"]), f"t = {t}: angles differ")
    check(np.array_equal(exact_v[:, 0], col["vx_m_per_s"]) and np.array_equal(exact_v[:, 1], col["vy_m_per_s"]),
          f"t = {t}: velocities differ")
    check(np.array_equal(f.log["particles/omega_rad_per_s"], col["spin_rad_per_s"]), f"t = {t}: spins differ")
    # The schema's float32: relative to the box centre, wrapped into [-L/2, L/2).
    c = lower + 0.5 * np.array([lx, ly])
    d = np.stack([col["x_m"] - c[0], col["y_m"] - c[1]], axis=1)
    d -= np.array([lx, ly]) * np.floor(d / np.array([lx, ly]) + 0.5)
    pos = f.particles.position.astype(np.float64)
    check(np.all(np.abs(pos[:, :2] - d) <= 6e-8 * max(lx, ly)) and np.all(pos[:, 2] == 0.0),
          f"t = {t}: particles/position is not the state to float32 rounding (largest error "
          f"{np.max(np.abs(pos[:, :2] - d)):.3g} m)")
    q = f.particles.orientation.astype(np.float64)
    a = col["angle_rad"]
    check(np.all(np.abs(q[:, 0] - np.cos(a / 2)) <= 6e-8) and np.all(np.abs(q[:, 3] - np.sin(a / 2)) <= 6e-8)
          and np.all(q[:, 1:3] == 0.0), f"t = {t}: orientations are not rotations by the angles about z")
    v = f.particles.velocity.astype(np.float64)
    check(np.all(np.abs(v[:, 0] - col["vx_m_per_s"]) <= 6e-8 * np.maximum(1.0, np.abs(col["vx_m_per_s"]))),
          f"t = {t}: particles/velocity is not the state to float32 rounding")
    labels = f.log["particles/cluster"]
    check(labels.min() == 0 and len(np.unique(labels)) == labels.max() + 1, f"t = {t}: cluster labels are not 0..count-1")
    # A particle touches others exactly when its cluster has more than one.
    sizes = np.bincount(labels)
    check(np.array_equal(f.log["particles/contacts"] > 0, sizes[labels] > 1), f"t = {t}: contacts and clusters disagree")
    compared += 1
check(compared >= 2, f"only {compared} snapshot times compared")
if failures:
    print("FAIL: trajectory.gsd:\n  " + "\n  ".join(failures[:20]))
    sys.exit(1)
print(f"trajectory.gsd: {len(traj)} frames, N = {n}, {compared} snapshot times equal the state files")
