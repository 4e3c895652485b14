"""polydem: discrete-element simulation of 2D granular gases of soft convex polygons.

SI units throughout (m, s, kg, rad). The C++ library's API with NumPy arrays:
shapes and their overlap, scenes (scene files, dicts, TOML), Systems built from a
scene or by hand, stepping with the GIL released (Ctrl-C stops a run between two
steps), the particles' state as arrays, the paper's observables, two-body impacts,
checkpoints, state files and the decay fits. Library errors raise ValueError (bad
input, with the library's message) or polydem.SimulationError (a guard stopped the
run). See docs/PYTHON.md in the repository.
"""

import math as _math

import numpy as _np

from ._polydem import (  # noqa: F401  (the public API)
    ConvexPolygon,
    Disc,
    Scene,
    Shape,
    SimulationError,
    System,
    __version__,
    build_info,
    build_system,
    coarse_grain,
    collide,
    default_scene,
    fit_decay,
    fit_power_law,
    load_scene,
    observe,
    paper_areal_density,
    paper_rectangle,
    parse_scene,
    rectangle,
    regular_polygon,
    simulate_impact,
    voronoi_polygons,
    write_state_file,
)
from .run import Frame, Run, open_run  # noqa: F401  (a run folder: polydem/run.py)

__all__ = [
    "ConvexPolygon", "Disc", "Scene", "Shape", "SimulationError", "System", "__version__", "build_info", "build_system",
    "coarse_grain",
    "collide", "Frame", "Run", "open_run", "default_scene", "fit_decay", "fit_power_law", "load_scene", "observe", "paper_areal_density",
    "paper_rectangle", "parse_scene", "rectangle", "regular_polygon", "restitution_table", "scene_from_dict",
    "simulate_impact", "voronoi_polygons", "write_state_file",
]


def _toml_value(v, where):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not _math.isfinite(v):
            raise ValueError(f"{where}: {v!r} is not a finite number")
        return repr(v)
    if isinstance(v, str):
        out = '"'
        for ch in v:
            if ch in '"\\':
                out += "\\" + ch
            elif ord(ch) < 0x20 or ord(ch) == 0x7F:
                out += f"\\u{ord(ch):04X}"
            else:
                out += ch
        return out + '"'
    if isinstance(v, (list, tuple, _np.ndarray)):
        return "[" + ", ".join(_toml_value(x.item() if isinstance(x, _np.generic) else x, where) for x in v) + "]"
    if isinstance(v, _np.generic):
        return _toml_value(v.item(), where)
    raise ValueError(f"{where}: a value of type {type(v).__name__} has no place in a scene; allowed: "
                     "bool, int, float, str, lists of them")


def scene_from_dict(d, origin="dict"):
    """A Scene from a dict shaped like a scene file.

    Top-level keys are the file's (name, particles: a list of dicts, and the tables gas,
    contact, integration, run, observe as dicts). The dict is written as TOML and read by
    the library's strict parser, so an unknown key or a value out of range raises
    ValueError with the same message a scene file gets ("dict:LINE: key: ...").
    """
    if not isinstance(d, dict):
        raise ValueError(f"{origin}: a scene must be a dict, not {type(d).__name__}")
    lines = []
    tables = {}
    for key, value in d.items():
        if not isinstance(key, str):
            raise ValueError(f"{origin}: key {key!r} is not a string")
        if key == "particles":
            if not isinstance(value, (list, tuple)) or not all(isinstance(p, dict) for p in value):
                raise ValueError(f"{origin}: particles must be a list of dicts (one per species)")
            tables[key] = value
        elif isinstance(value, dict):
            tables[key] = value
        else:
            lines.append(f"{key} = {_toml_value(value, key)}")
    for key, value in tables.items():
        if key == "particles":
            for species in value:
                lines.append("[[particles]]")
                lines += [f"{k} = {_toml_value(v, 'particles.' + str(k))}" for k, v in species.items()]
        else:
            lines.append(f"[{key}]")
            for k, v in value.items():
                if isinstance(v, dict):
                    raise ValueError(f"{origin}: {key}.{k}: tables nest one level only in a scene")
                lines.append(f"{k} = {_toml_value(v, key + '.' + str(k))}")
    return parse_scene("\n".join(lines) + "\n", origin)


def restitution_table(shape_a, shape_b, pose_b, gammas, speed=1.0, dt=1e-6, time_limit=0.5):
    """Restitution of one configuration over damping rates, as a NumPy record array.

    For each gamma_N [1/s] in `gammas`, b (at pose_b, moving at `speed` [m/s] along -y) hits
    a at rest at the origin with the paper's laws. Fields: gamma_n, e_n, e_t (NaN without
    tangential motion), energy_ratio (lab frame), energy_ratio_cm, duration [s],
    max_depth [m], outcome (a string).
    """
    rows = []
    for g in gammas:
        r = simulate_impact(shape_a, shape_b, pose_b, 0.0, -float(speed), float(g), dt, time_limit)
        rows.append((float(g), r["e_n"], r["e_t"], r["energy_ratio"], r["energy_ratio_cm"], r["duration"],
                     r["max_depth"], r["outcome"]))
    dtype = [("gamma_n", "f8"), ("e_n", "f8"), ("e_t", "f8"), ("energy_ratio", "f8"), ("energy_ratio_cm", "f8"),
             ("duration", "f8"), ("max_depth", "f8"), ("outcome", "U16")]
    return _np.array(rows, dtype=dtype)
