"""polydem.parallel.DomainSystem under mpirun: the quick scene spread over the
ranks ends in one process's state (hash, energies, the gathered arrays, the
clusters and S, all to the bit), its checkpoint continues on one process as
the uninterrupted run does, and bad arguments raise (a gas only rank 0 finds
unplaceable on every rank alike). Every rank checks; the
exit code is non-zero when any rank failed.

    mpirun -np 3 python3 tests/python/parallel_check.py QUICK_SCENE WORK_DIR
"""
import os
import sys

import numpy as np
from mpi4py import MPI

import polydem
import polydem.parallel

comm = MPI.COMM_WORLD
scene_path, work = sys.argv[1], sys.argv[2]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


scene = polydem.load_scene(scene_path)
steps = 1500
one = polydem.build_system(scene)
one.run(steps)
gas = polydem.parallel.DomainSystem(scene, comm, rebalance_every=2)
check(gas.ranks == comm.Get_size() and gas.rank == comm.Get_rank(), "rank and ranks are not the communicator's")
gas.run(steps)
check(gas.steps == steps and gas.time == one.time, f"clock {gas.steps} steps, {gas.time} s")
check(gas.state_hash() == one.state_hash(), "state hash differs from one process's")
check(gas.translational_energy() == one.translational_energy() and gas.rotational_energy() == one.rotational_energy(),
      "energies differ from one process's in the last bits")
check(gas.collisions == one.collisions and one.collisions > 0, "collisions differ (or none)")
summary, observed = gas.contact_summary(), polydem.observe(one)
check(summary["clusters_of_2_or_more"] == observed["clusters_of_2_or_more"] and
      summary["largest_cluster"] == observed["largest_cluster"] and summary["nematic_order"] == observed["nematic_order"],
      f"contact summary {summary} against observe() {observed['clusters_of_2_or_more']}, "
      f"{observed['largest_cluster']}, {observed['nematic_order']}")
stats = gas.stats()
owned = comm.allreduce(stats["owned"])
check(owned == one.size, f"the ranks own {owned} particles, the system has {one.size}")
whole = gas.gather()
if comm.Get_rank() == 0:
    a, b = whole.state(), one.state()
    check(all(np.array_equal(a[k], b[k]) for k in ("x", "y", "angle", "vx", "vy", "omega")), "gathered arrays differ")
else:
    check(whole is None, "gather() returned a System on a rank other than 0")
# A checkpoint written over the ranks continues on one process.
path = os.path.join(work, f"parallel_check_{comm.Get_size()}.bin")
gas.save(path)
comm.Barrier()
resumed = polydem.build_system(scene)
resumed.load(path)
resumed.run(500)
one.run(500)
check(resumed.state_hash() == one.state_hash(), "the checkpoint of the ranks did not continue as one process")
# Bad arguments.
for bad, error in ((lambda: polydem.parallel.DomainSystem(scene, "world"), TypeError),
                   (lambda: polydem.parallel.DomainSystem(scene, comm, work_imbalance_limit=0.5), ValueError),
                   (lambda: polydem.parallel.DomainSystem(scene, comm, work_imbalance_limit=float("nan")), ValueError),
                   (lambda: polydem.parallel.DomainSystem(scene, comm, wait_slice_us=50.0), ValueError),
                   (lambda: polydem.parallel.DomainSystem(scene, comm, wait_slice_us=float("inf")), ValueError)):
    try:
        bad()
        failures.append(f"{bad} did not raise")
    except error as e:
        if error is ValueError and "DomainParams" not in str(e):
            failures.append(f"the refusal does not name DomainParams: {e}")
# A gas that cannot be placed: only rank 0 places it (the others build
# parts), and every rank raises rank 0's refusal.
jammed = polydem.load_scene(scene_path)
jammed.area_fraction = 0.5
try:
    polydem.parallel.DomainSystem(jammed, comm)
    failures.append("a gas that cannot be placed was spread")
except ValueError as e:
    said = comm.allgather(str(e))
    check("random placement failed" in str(e) and len(set(said)) == 1, f"the refusal differs over the ranks: {said}")
everyone = comm.allgather(failures)
if comm.Get_rank() == 0:
    for rank, f in enumerate(everyone):
        for line in f:
            print(f"rank {rank}: FAIL: {line}")
    if not any(everyone):
        print(f"polydem.parallel on {comm.Get_size()} ranks: one process's state, energies, clusters and S to the bit; "
              "the checkpoint continues on one process")
sys.exit(1 if any(everyone) else 0)
