"""The Python module's overhead, measured beside C++ in the same minutes.

    PYTHONPATH=build/python python3 apps/bench/bench_python.py [ROUNDS] [STEPS]

1. run(n) from Python against the same run from C++ (tests/python/reference.cpp,
   built as build/tests/python_reference): the paper's d = 5 gas at strong damping
   (data/scenes/paper_d5_strong.toml, N = 3000), STEPS steps, the two alternating
   ROUNDS times; medians and their ratio, and whether the state hashes agree.
2. Reading the state of 10^6 particles into NumPy (System.state(), nine arrays, in
   id and in slot order) against one NumPy copy of the same arrays (ndarray.copy(),
   fresh allocations as state()'s are), medians of ROUNDS.
"""
import os
import pathlib
import statistics
import subprocess
import sys
import time

import numpy as np

import polydem

root = pathlib.Path(__file__).resolve().parents[2]
build = pathlib.Path(os.environ.get("POLYDEM_BUILD", root / "build"))
rounds = int(sys.argv[1]) if len(sys.argv) > 1 else 5
steps = int(sys.argv[2]) if len(sys.argv) > 2 else 20000
scene_path = root / "data" / "scenes" / "paper_d5_strong.toml"
reference = build / "tests" / "python_reference"

py_times, cpp_times, hashes = [], [], set()
for r in range(rounds):
    out = subprocess.run([str(reference), str(scene_path), str(steps)], check=True, capture_output=True, text=True)
    h, wall = out.stdout.split()
    cpp_times.append(float(wall))
    hashes.add(int(h, 16))
    system = polydem.build_system(polydem.load_scene(str(scene_path)))
    t0 = time.perf_counter()
    system.run(steps)
    py_times.append(time.perf_counter() - t0)
    hashes.add(system.state_hash())
cpp, py = statistics.median(cpp_times), statistics.median(py_times)
print(f"run({steps}) of {scene_path.name}: C++ {cpp:.3f} s, Python {py:.3f} s (medians of {rounds}); "
      f"Python / C++ = {py / cpp:.4f}; state hashes {'agree' if len(hashes) == 1 else 'DIFFER'}")

scene = polydem.scene_from_dict({"particles": [{"shape": "disc", "radius": 0.5}],
                                 "gas": {"n": 1000000, "area_fraction": 0.05, "seed": 1},
                                 "integration": {"stepping": "brute_force"}})
big = polydem.build_system(scene)
big.run(100)  # reordered slots: ids no longer follow them
times = {"id": [], "slot": [], "copy": []}
held = big.state("slot")
for r in range(rounds):
    for order in ("id", "slot"):
        t0 = time.perf_counter()
        st = big.state(order)
        times[order].append(time.perf_counter() - t0)
        del st
    # The baseline: one NumPy copy of the same arrays (fresh allocations too).
    t0 = time.perf_counter()
    copies = [a.copy() for a in held.values()]
    times["copy"].append(time.perf_counter() - t0)
    del copies
c = statistics.median(times["copy"])
for order in ("id", "slot"):
    s = statistics.median(times[order])
    print(f"state('{order}') of {big.size} particles: {s * 1e3:.1f} ms; one NumPy copy of the same arrays: "
          f"{c * 1e3:.1f} ms; ratio {s / c:.2f}")
