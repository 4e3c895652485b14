"""A polydem-run output folder from Python: polydem.open_run(path).

    run = polydem.open_run("results")
    run.energy["time_s"], run.energy["E_over_E0"]   # the series as NumPy arrays
    run.manifest["state"]                           # 'finished', 'stopped', ...
    len(run.frames)                                 # the trajectory's frames
    f = run.frames[-1]; f.time, f.x, f.angle, f.cluster
    system = run.system(f)                          # a System to go on from

SI units throughout (m, s, rad, m/s, rad/s). The trajectory (trajectory.gsd) is
read with Debian's python3-gsd (gsd.hoomd), the reader OVITO's and HOOMD-blue's
users have; the rest needs only NumPy.
"""

import csv as _csv
import math as _math
import os as _os

import numpy as _np

from ._polydem import build_system as _build_system
from ._polydem import load_scene as _load_scene

__all__ = ["Frame", "Run", "open_run", "outline_polygons"]

_MANIFEST = "polydem-manifest.txt"


def _table(path):
    """A CSV of numbers as a dict of float64 arrays by column."""
    with open(path, newline="") as f:
        rows = list(_csv.reader(f))
    if not rows:
        raise ValueError(f"open_run: {path} is empty")
    head, body = rows[0], rows[1:]
    data = _np.array([[float(v) for v in r] for r in body], dtype=_np.float64).reshape(len(body), len(head))
    return {name: data[:, k].copy() for k, name in enumerate(head)}


def outline_polygons(frame, outlines):
    """The particles of `frame` as a list of (M, 2) vertex arrays [m], in id
    order: each type's outline (Run.frames.outlines) turned by the particle's
    angle and moved to its position."""
    c, s = _np.cos(frame.angle), _np.sin(frame.angle)
    out = []
    for k in range(frame.n):
        o = outlines[frame.typeid[k]]
        out.append(_np.column_stack([frame.x[k] + c[k] * o[:, 0] - s[k] * o[:, 1],
                                     frame.y[k] + s[k] * o[:, 0] + c[k] * o[:, 1]]))
    return out


class Frame:
    """One frame of a run's trajectory, particles in id order.

    time [s], step, and arrays of shape (N,): x, y [m], angle [rad], vx, vy
    [m/s], omega [rad/s], typeid (the shape's index, as System.state()['shape']),
    cluster (clusters numbered 0, 1, ... by their lowest id), contacts (pairs
    each particle is in). `exact` is True when the run wrote the frame in double
    precision (trajectory.double_precision): x, y, angle, vx, vy are then the
    run's values to the bit; otherwise they come from the GSD schema's float32
    (positions to about 6e-8 of the box, angles to about 6e-8 rad).
    """

    def __init__(self, index, snap):
        log = snap.log
        self.index = index
        self.time = float(log["time_s"][0])
        self.step = int(snap.configuration.step)
        self.typeid = _np.asarray(snap.particles.typeid, dtype=_np.uint32)
        self.omega = _np.asarray(log["particles/omega_rad_per_s"], dtype=_np.float64)
        self.cluster = _np.asarray(log["particles/cluster"], dtype=_np.uint32)
        self.contacts = _np.asarray(log["particles/contacts"], dtype=_np.uint32)
        self.exact = "particles/position_m" in log
        if self.exact:
            xy = _np.asarray(log["particles/position_m"], dtype=_np.float64)
            v = _np.asarray(log["particles/velocity_m_per_s"], dtype=_np.float64)
            self.angle = _np.asarray(log["particles/angle_rad"], dtype=_np.float64)
        else:
            lower = _np.asarray(log["configuration/box_lower_m"], dtype=_np.float64).reshape(2)
            centre = lower + 0.5 * _np.asarray(log["configuration/box_size_m"], dtype=_np.float64).reshape(2)
            xy = _np.asarray(snap.particles.position, dtype=_np.float64)[:, :2] + centre
            v = _np.asarray(snap.particles.velocity, dtype=_np.float64)[:, :2]
            q = _np.asarray(snap.particles.orientation, dtype=_np.float64)
            self.angle = _np.mod(2.0 * _np.arctan2(q[:, 3], q[:, 0]), 2.0 * _math.pi)
        self.x, self.y = xy[:, 0].copy(), xy[:, 1].copy()
        self.vx, self.vy = v[:, 0].copy(), v[:, 1].copy()

    @property
    def n(self):
        return len(self.x)

    def __repr__(self):
        return f"<polydem Frame {self.index}: t = {self.time} s, step {self.step}, {self.n} particles>"


class _Frames:
    """The trajectory's frames: len(), [k] (negative k from the end), iteration."""

    def __init__(self, path):
        try:
            import gsd.hoomd
        except ImportError as e:
            raise ImportError("open_run: reading trajectory.gsd needs the gsd package (Debian: python3-gsd; "
                              "pip: gsd)") from e
        self._file = gsd.hoomd.open(path, "rb")

    def __len__(self):
        return len(self._file)

    def __getitem__(self, k):
        if not isinstance(k, (int, _np.integer)) or isinstance(k, bool):
            raise TypeError(f"frames[{k!r}]: a frame index is an int")
        count = len(self._file)
        if not -count <= k < count:
            raise IndexError(f"frames[{k}]: the trajectory has {count} frame(s)")
        k = int(k) % count
        return Frame(k, self._file[k])

    def __iter__(self):
        for k in range(len(self._file)):
            yield self[k]

    @property
    def outlines(self):
        """Each type's outline about its centre at angle 0, as an (M, 2) array
        [m] (a polygon's vertices, counter-clockwise; a disc as a 32-gon), by
        typeid: what a picture of the frames draws."""
        out = []
        for shape in self._file[0].particles.type_shapes:
            if shape["type"] == "Polygon":
                out.append(_np.asarray(shape["vertices"], dtype=_np.float64))
            else:
                a = 2.0 * _math.pi * _np.arange(32) / 32
                out.append(0.5 * shape["diameter"] * _np.column_stack([_np.cos(a), _np.sin(a)]))
        return out

    @property
    def box(self):
        """The box: (lower corner [m], sides [m]) as two arrays of 2."""
        snap = self._file[0]
        return (_np.asarray(snap.log["configuration/box_lower_m"], dtype=_np.float64).reshape(2),
                _np.asarray(snap.log["configuration/box_size_m"], dtype=_np.float64).reshape(2))

    @property
    def times(self):
        """Every frame's time [s] (reads each frame's log/time_s)."""
        return _np.array([float(s.log["time_s"][0]) for s in self._file])


class Run:
    """A polydem-run output folder (docs/OUTPUT_FOLDERS.md); open_run(path) makes one."""

    def __init__(self, path):
        path = _os.fspath(path)
        manifest = _os.path.join(path, _MANIFEST)
        if not _os.path.isfile(manifest):
            raise ValueError(f"open_run: '{path}' is not a polydem run folder (no {_MANIFEST})")
        self.path = path
        self.manifest = {"files": [], "provenance": []}
        with open(manifest) as f:
            for line in f:
                line = line.rstrip("\n")
                if line.startswith("#") or " = " not in line:
                    continue
                key, value = line.split(" = ", 1)
                if key == "file":
                    self.manifest["files"].append(value)
                elif key == "provenance":
                    self.manifest["provenance"].append(value)
                else:
                    self.manifest[key] = value
        if self.manifest.get("kind") != "run":
            raise ValueError(f"open_run: '{path}' holds a polydem {self.manifest.get('kind', '?')} folder, not a run")
        self._frames = None
        self._scene = None

    def _file(self, name):
        full = _os.path.join(self.path, name)
        if name not in self.manifest["files"] or not _os.path.isfile(full):
            raise ValueError(f"open_run: {self.path} has no {name} (state = {self.manifest.get('state')}; the scene "
                             "may not ask for it, or the run has not written it yet)")
        return full

    @property
    def state(self):
        """'running', 'stopped', 'finished' or 'incomplete' (the manifest's word)."""
        return self.manifest.get("state")

    @property
    def scene(self):
        """The scene the run ran (its scene.toml), as a polydem.Scene."""
        if self._scene is None:
            self._scene = _load_scene(self._file("scene.toml"))
        return self._scene

    def series(self, name):
        """A series as a dict of float64 arrays: 'energy', 'clusters' or 'nematic'."""
        if name not in ("energy", "clusters", "nematic"):
            raise ValueError(f"series: '{name}' is not one of energy, clusters, nematic")
        return _table(self._file(name + ".csv"))

    energy = property(lambda self: self.series("energy"), doc="energy.csv: time_s, E_over_E0, R_over_R0, ...")
    clusters = property(lambda self: self.series("clusters"), doc="clusters.csv")
    nematic = property(lambda self: self.series("nematic"), doc="nematic.csv")

    @property
    def snapshot_times(self):
        """The times [s] of the state files the run wrote (state_tTTTT.TTT.csv), in order."""
        names = sorted(f for f in self.manifest["files"] if f.startswith("state_t") and f.endswith(".csv"))
        return [float(n[len("state_t"):-len(".csv")]) for n in names]

    @property
    def frames(self):
        """The trajectory's frames (trajectory.gsd): len(), [k], iteration; .times."""
        if self._frames is None:
            self._frames = _Frames(self._file("trajectory.gsd"))
        return self._frames

    def system(self, frame, threads=None):
        """A System of the run's scene with the particles of `frame` (a Frame or
        a frame index): positions, angles and velocities set from it, in id
        order. Its clock starts at 0 (frame.time is the run's time), and its
        contacts start afresh: the tangential springs of pairs touching in the
        frame restart from zero, so stepping on is a new run from that state,
        not the run's continuation (for that: polydem-run --resume from a
        checkpoint). Exact frames give the run's state to the bit; float32
        frames to their rounding."""
        if not isinstance(frame, Frame):
            frame = self.frames[frame]
        scene = _load_scene(self._file("scene.toml"))  # a copy to adjust
        if scene.start:
            scene.start = self._file("start_state.csv")
        if threads is not None:
            scene.threads = threads
        system = _build_system(scene)
        if system.size != frame.n:
            raise ValueError(f"system: frame {frame.index} has {frame.n} particles, the run's scene builds {system.size}")
        shapes = system.state()["shape"]
        if not _np.array_equal(shapes, frame.typeid):
            bad = int(_np.flatnonzero(shapes != frame.typeid)[0])
            raise ValueError(f"system: particle {bad} has shape {frame.typeid[bad]} in frame {frame.index} but "
                             f"{shapes[bad]} in the run's scene")
        system.set_poses(frame.x, frame.y, frame.angle)
        system.set_velocities(frame.vx, frame.vy, frame.omega)
        return system

    def __repr__(self):
        return f"<polydem Run '{self.path}': {self.state}>"


def open_run(path):
    """Opens a polydem-run output folder: the manifest, the scene, the series
    (energy, clusters, nematic) as NumPy arrays, the snapshot times, and the
    trajectory's frames; Run.system(frame) starts a System from a frame.
    ValueError when the folder is not a run's."""
    return Run(path)
