"""A loop over shapes, as a notebook user would write it: the paper's gas with
rectangles of aspect ratio d = 1..5 and Voronoi cells, each cooled for a while;
the energy left, the clusters and the nematic order at contact.

    PYTHONPATH=build/python python3 apps/python/shapes_loop.py
"""
import os

import polydem

quick = os.environ.get("POLYDEM_EXAMPLE_QUICK") == "1"
n, end = (100, 1.0) if quick else (400, 20.0)                # particles, [s]

shapes = [{"shape": "rectangle", "aspect": float(d)} for d in range(1, 6)]
shapes.append({"shape": "voronoi", "aspect": 2.0, "irregularity": 0.5})
print(f"{'species':28s} {'E/E0':>8s} {'contacts':>8s} {'largest':>8s} {'S':>7s}")
for species in shapes:
    scene = polydem.scene_from_dict({
        "particles": [species],
        "gas": {"n": n, "area_fraction": 0.07, "seed": 3},
        "contact": {"preset": "paper", "gamma_n": 1000.0},
    })
    system = polydem.build_system(scene)
    e0 = system.translational_energy()
    system.run_to(end)
    o = polydem.observe(system)
    label = ", ".join(f"{k} {v}" for k, v in species.items())
    print(f"{label:28s} {system.translational_energy() / e0:8.4f} {o['contacts']:8d} "
          f"{o['largest_cluster']:8d} {o['nematic_order']:+7.3f}")
