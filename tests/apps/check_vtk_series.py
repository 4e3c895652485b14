"""Reads a run's ParaView series with VTK's own readers (Debian's python3-vtk9,
the library ParaView is built on) and checks it against the run: the .pvd
collection lists one dataset per snapshot time, in order, with the scene's
times; each .vtp opens without a reader error, has one polygon cell per
particle, and its data equal the state file at that time: the cells' ids,
velocities and angular velocities to the bit (the file is binary Float64),
each cell's corners centred on the particle's position (1e-12 of the box),
the point velocities equal to v + omega x r at the corners, and a cluster
label per cell.

usage: check_vtk_series.py RUN_FOLDER SNAPSHOTS
"""
import os
import sys
import xml.etree.ElementTree as ET

import numpy as np
from run_folder import Failures, state  # tests/apps/run_folder.py
import vtk
from vtk.util.numpy_support import vtk_to_numpy

folder, snapshots = sys.argv[1], int(sys.argv[2])
failures = Failures()
check = failures.check


root = ET.parse(os.path.join(folder, "particles.pvd")).getroot()
check(root.tag == "VTKFile" and root.get("type") == "Collection", f"particles.pvd: root {root.tag} {root.attrib}")
sets = root.findall("./Collection/DataSet")
check(len(sets) == snapshots, f"particles.pvd lists {len(sets)} datasets, expected {snapshots}")
times = [float(d.get("timestep")) for d in sets]
check(times == sorted(times) and len(set(times)) == len(times), f"timesteps {times} not increasing")


class Errors:
    def __init__(self):
        self.seen = []

    def __call__(self, obj, event):
        self.seen.append(event)


for d, t in zip(sets, times):
    name = d.get("file")
    tag = name[len("particles_"):-len(".vtp")]
    meta, table = state(os.path.join(folder, f"state_{tag}.csv"))
    check(abs(float(meta["time_s"]) - t) < 1e-3, f"{name}: pvd time {t}, state file {meta['time_s']}")
    reader = vtk.vtkXMLPolyDataReader()
    errors = Errors()
    reader.AddObserver("ErrorEvent", errors)
    reader.AddObserver("WarningEvent", errors)
    reader.SetFileName(os.path.join(folder, name))
    reader.Update()
    poly = reader.GetOutput()
    check(not errors.seen, f"{name}: the reader reported {errors.seen}")
    n = len(table)
    check(poly.GetNumberOfPolys() == n and poly.GetNumberOfCells() == n, f"{name}: {poly.GetNumberOfCells()} cells, {n} particles")
    if failures:
        break
    cells = poly.GetCellData()
    col = {c: np.array([float(r[c]) for r in table]) for c in ("x_m", "y_m", "vx_m_per_s", "vy_m_per_s", "spin_rad_per_s")}
    ids = vtk_to_numpy(cells.GetArray("id"))
    check(np.array_equal(ids, np.array([int(r["id"]) for r in table])), f"{name}: cell ids are not the state file's")
    order = np.argsort(ids)
    v = vtk_to_numpy(cells.GetArray("velocity"))
    w = vtk_to_numpy(cells.GetArray("angular_velocity"))
    check(np.array_equal(v[:, 0], col["vx_m_per_s"]) and np.array_equal(v[:, 1], col["vy_m_per_s"]) and np.all(v[:, 2] == 0),
          f"{name}: cell velocities differ from the state file")
    check(np.array_equal(w, col["spin_rad_per_s"]), f"{name}: angular velocities differ from the state file")
    speed = vtk_to_numpy(cells.GetArray("speed"))
    check(np.allclose(speed, np.hypot(v[:, 0], v[:, 1]), rtol=1e-15, atol=0), f"{name}: speed is not |velocity|")
    labels = cells.GetArray("cluster")
    check(labels is not None and labels.GetNumberOfTuples() == n, f"{name}: no cluster label per cell")
    pts = vtk_to_numpy(poly.GetPoints().GetData())
    pv = vtk_to_numpy(poly.GetPointData().GetArray("velocity"))
    offsets = vtk_to_numpy(poly.GetPolys().GetOffsetsArray())
    conn = vtk_to_numpy(poly.GetPolys().GetConnectivityArray())
    lx, ly = (float(s) for s in meta["box_size_m"].split(","))
    worst_c = worst_v = 0.0
    for k in range(n):
        corner = conn[offsets[k]:offsets[k + 1]]
        centre = pts[corner, :2].mean(axis=0)
        worst_c = max(worst_c, abs(centre[0] - col["x_m"][k]) / lx, abs(centre[1] - col["y_m"][k]) / ly)
        r = pts[corner, :2] - [col["x_m"][k], col["y_m"][k]]
        want = np.column_stack([v[k, 0] - w[k] * r[:, 1], v[k, 1] + w[k] * r[:, 0]])
        scale = max(1.0, abs(v[k, 0]) + abs(v[k, 1]) + abs(w[k]) * np.abs(r).max())
        worst_v = max(worst_v, np.abs(pv[corner, :2] - want).max() / scale)
    check(worst_c <= 1e-12, f"{name}: a cell's corners are centred {worst_c:.3g} of the box off the particle")
    check(worst_v <= 1e-12, f"{name}: point velocities are {worst_v:.3g} off v + omega x r")

if failures:
    for f in failures[:20]:
        print("FAIL:", f)
    sys.exit(1)
print(f"check_vtk_series.py: particles.pvd with {len(sets)} datasets read by vtkXMLPolyDataReader (VTK "
      f"{vtk.vtkVersion.GetVTKVersion()}); ids, velocities and spins equal the state files to the bit")
