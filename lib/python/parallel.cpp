// polydem._parallel: one System spread over the ranks of an mpi4py
// communicator (polydem::parallel::DomainSystem), for Python programs run
// under mpirun. Built when polydem::parallel and mpi4py (Debian
// python3-mpi4py) are both found; polydem/parallel.py wraps it.
#include "polydem/core/error.hpp"
#include "polydem/observe/structure.hpp"
#include "polydem/parallel/agree.hpp"
#include "polydem/parallel/domain.hpp"
#include "polydem/scene/scene.hpp"

#include <mpi4py/mpi4py.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

namespace py = pybind11;
using namespace polydem;

namespace {

MPI_Comm communicator(py::handle comm) {
  if (!PyObject_TypeCheck(comm.ptr(), &PyMPIComm_Type))
    throw py::type_error("DomainSystem: comm must be an mpi4py communicator (for example mpi4py.MPI.COMM_WORLD), not " +
                         std::string(py::str(py::type::of(comm).attr("__name__"))));
  MPI_Comm* c = PyMPIComm_Get(comm.ptr());
  if (!c || *c == MPI_COMM_NULL) throw py::value_error("DomainSystem: the communicator is null");
  return *c;
}

// The scene's System for this rank: rank 0 places the gas, the others
// build parts with no particles (their shares come from rank 0). A refusal
// on any rank is raised on every rank, with the first refusing rank's
// message (rank 0 alone finds a gas that cannot be placed).
System start(const Scene& scene, MPI_Comm comm) {
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  std::optional<System> s;
  std::string error;
  try {
    s.emplace(rank == 0 ? build_system(scene) : build_system_part(scene));
  } catch (const InvalidArgument& e) {
    error = e.what();
  }
  const std::string first = parallel::first_refusal(comm, !s, error);
  if (first.empty()) return std::move(*s);
  throw InvalidArgument(first);
}

// A DomainSystem with its scene (to build the System a gather fills) and a
// flag that refuses a second call while run() has the GIL released.
class Spread {
 public:
  Spread(const Scene& scene, py::handle comm, const parallel::DomainParams& params)
      : scene_(scene), domain_(start(scene, communicator(comm)), communicator(comm), params) {}

  void run(std::uint64_t steps) {
    guard();
    busy_ = true;
    struct Done {
      bool& b;
      ~Done() { b = false; }
    } done{busy_};
    py::gil_scoped_release release;
    domain_.run(steps);
  }
  parallel::DomainSystem& d() {
    guard();
    return domain_;
  }
  py::object gather() {
    guard();
    System view = build_system_part(scene_);  // filled on rank 0
    domain_.gather(view);
    if (domain_.rank() != 0) return py::none();
    return py::cast(std::move(view));
  }
  void save(const std::string& path) {
    guard();
    System view = build_system_part(scene_);  // filled on rank 0
    if (domain_.rank() == 0) {
      std::ofstream out(path, std::ios::binary);
      // Every rank must still take part in the gather: say so after it.
      domain_.save_state(view, out);
      if (!out) throw InvalidArgument("save: writing '" + path + "' failed");
    } else {
      std::ofstream none;
      domain_.save_state(view, none);
    }
  }

 private:
  void guard() const {
    if (busy_)
      throw std::runtime_error("DomainSystem: another thread is running it (run() releases the GIL); wait for its "
                               "run() to return");
  }
  Scene scene_;
  parallel::DomainSystem domain_;
  bool busy_ = false;
};

}  // namespace

PYBIND11_MODULE(_parallel, m) {
  m.doc() = "polydem._parallel: one System over MPI ranks (see polydem.parallel).";
  if (import_mpi4py() < 0) throw py::error_already_set();
  py::module_::import("polydem._polydem");  // Scene and System
  py::class_<Spread>(m, "DomainSystem",
                     "One System spread over the ranks of an mpi4py communicator by domain decomposition "
                     "(docs/PARALLEL.md): rank 0 places the scene's gas and hands each rank its share (the others "
                     "never hold the whole gas), then each keeps its region's particles and ghosts of its neighbours'. The state is the same, bit for bit, on any number of "
                     "ranks and threads. Every method is collective (all ranks call it, in the same order) unless it "
                     "says otherwise.")
      .def(py::init([](const Scene& scene, py::handle comm, int rebalance_every, double imbalance_limit,
                       double work_imbalance_limit, double wait_slice_us) {
             parallel::DomainParams p;
             p.rebalance_every = rebalance_every;
             p.imbalance_limit = imbalance_limit;
             p.work_imbalance_limit = work_imbalance_limit;
             p.wait_slice_us = wait_slice_us;
             return std::make_unique<Spread>(scene, comm, p);
           }),
           py::arg("scene"), py::arg("comm"), py::arg("rebalance_every") = 0, py::arg("imbalance_limit") = 1.25,
           py::arg("work_imbalance_limit") = 1.1, py::arg("wait_slice_us") = 100.0,
           "Builds the scene's System (every rank must pass the same scene: rank 0 places the gas, the others "
           "get their shares from it; a scene refused on any rank raises the same ValueError on every rank) and "
           "spreads it over `comm`. rebalance_every: new cuts every this many list builds (0: by imbalance only); "
           "imbalance_limit: new cuts once a rank owns this many times the mean (0: never); "
           "work_imbalance_limit: new cuts once a rank's measured work is this many times the mean (0: never); "
           "wait_slice_us: the scheduler slice [us] the calling thread asks Linux for while the DomainSystem "
           "lives (0: the system's; 100 to 100000), so that a rank woken by a message runs at once on a shared "
           "machine.")
      .def("run", &Spread::run, py::arg("steps"), "Steps, with the GIL released (collective).")
      .def("state_hash", [](Spread& s) { return s.d().state_hash(); },
           "The whole system's state hash: System.state_hash() of one process's run of the same scene.")
      .def_property_readonly("time", [](Spread& s) { return s.d().local().time(); }, "[s] (not collective)")
      .def_property_readonly("steps", [](Spread& s) { return s.d().local().steps(); }, "(not collective)")
      .def("translational_energy", [](Spread& s) { return s.d().local().translational_energy(); },
           "[J] of the whole system (exact: one process's bits)")
      .def("rotational_energy", [](Spread& s) { return s.d().local().rotational_energy(); },
           "[J] of the whole system (exact: one process's bits)")
      .def_property_readonly("collisions", [](Spread& s) { return s.d().collisions(); },
                             "pairs that began touching, over all ranks (collective)")
      .def(
          "contact_summary",
          [](Spread& s) {
            const ContactSummary c = s.d().contact_summary();
            py::dict d;
            d["particles"] = c.particles;
            d["clusters_of_2_or_more"] = c.multi;
            d["largest_cluster"] = c.largest;
            d["in_clusters"] = c.in_clusters;
            d["with_contacts"] = c.with_contacts;
            d["nematic_order"] = c.nematic_order;
            return d;
          },
          "The clusters' counts and S of the whole system, without a gather (the numbers polydem.observe() gives "
          "on one process, S to the bit).")
      .def("gather", &Spread::gather,
           "The whole system as a System on rank 0 (slot for slot one process's), None on the other ranks.")
      .def("save", &Spread::save, py::arg("path"),
           "Rank 0 writes the whole system's checkpoint (System.save's format: System.load on one process, or a "
           "scene's DomainSystem on any number of ranks after its own load, continues it); the others write "
           "nothing.")
      .def("imbalance", [](Spread& s) { return s.d().imbalance(); }, "The largest rank's particles over the mean.")
      .def(
          "stats",
          [](Spread& s) {
            const parallel::DomainStats st = s.d().stats();
            py::dict d;
            d["owned"] = st.owned;
            d["ghosts"] = st.ghosts;
            d["rebuilds"] = st.rebuilds;
            d["cuts"] = st.cuts;
            d["work_cuts"] = st.work_cuts;
            d["work_imbalance"] = st.work_imbalance;
            d["bytes_sent"] = st.bytes_sent;
            d["messages_sent"] = st.messages_sent;
            return d;
          },
          "This rank's counts (not collective): owned particles, ghosts, list builds, cuts, bytes and messages sent.")
      .def_property_readonly("rank", [](Spread& s) { return s.d().rank(); }, "this rank (not collective)")
      .def_property_readonly("ranks", [](Spread& s) { return s.d().ranks(); }, "the number of ranks (not collective)");
}
