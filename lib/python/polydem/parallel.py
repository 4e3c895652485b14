"""One System over MPI ranks from Python: polydem.parallel.DomainSystem.

    # mpirun -np 4 python3 script.py
    from mpi4py import MPI
    import polydem, polydem.parallel
    scene = polydem.load_scene("data/scenes/quick.toml")   # the same on every rank
    gas = polydem.parallel.DomainSystem(scene, MPI.COMM_WORLD)
    gas.run(10000)                          # collective; the GIL released
    gas.state_hash()                        # one process's System.state_hash(), bit for bit
    gas.contact_summary()                   # clusters and S, no gather
    whole = gas.gather()                    # a System on rank 0, None elsewhere

Needs polydem built with polydem::parallel (Open MPI and Zoltan) and mpi4py
(Debian python3-mpi4py). docs/PARALLEL.md says what is exact and what it costs.
"""

try:
    from ._parallel import DomainSystem  # noqa: F401
except ImportError as e:  # pragma: no cover - depends on the build
    raise ImportError("polydem.parallel needs polydem built with polydem::parallel (Open MPI and Zoltan: Debian "
                      "libopenmpi-dev, libtrilinos-zoltan-dev) and mpi4py (Debian python3-mpi4py); this build "
                      f"lacks it ({e})") from e

__all__ = ["DomainSystem"]
