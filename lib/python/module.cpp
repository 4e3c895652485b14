// The Python module polydem._polydem (wrapped by polydem/__init__.py): the
// library's public API with NumPy arrays. SI units throughout, as in C++.
//
// Arrays handed to Python are copies (one pass over the particles, in id
// order): a System reorders its slots and grows its arrays, so a view into
// them could dangle. Long runs release the GIL and return to Python between
// chunks of steps to look for Ctrl-C (a KeyboardInterrupt stops the run
// between two steps; the System stays valid and can go on).
#include "polydem/analysis/decay_fit.hpp"
#include "polydem/core/build_info.hpp"
#include "polydem/core/error.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/geometry/voronoi.hpp"
#include "polydem/observe/clusters.hpp"
#include "polydem/observe/contacts.hpp"
#include "polydem/observe/fields.hpp"
#include "polydem/observe/speeds.hpp"
#include "polydem/observe/structure.hpp"
#include "polydem/scene/scene.hpp"
#include "polydem/scene/scene_file.hpp"
#include "polydem/scene/state_file.hpp"
#include "polydem/simulation/impact.hpp"
#include "polydem/simulation/presets.hpp"
#include "polydem/simulation/state_hash.hpp"
#include "polydem/simulation/system.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "reals.hpp"
#include "running.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace polydem;
using namespace polydem::python;

namespace {

using Array = py::array_t<double>;

// A 1D array of n doubles filled by f(k).
template <class F>
Array column(std::size_t n, F&& f) {
  Array a(static_cast<py::ssize_t>(n));
  double* out = a.mutable_data();
  for (std::size_t k = 0; k < n; ++k) out[k] = f(k);
  return a;
}

Array vec2(const Vec2& v) {
  Array a(2);
  a.mutable_data()[0] = v.x();
  a.mutable_data()[1] = v.y();
  return a;
}

// (k, 2) array of points.
Array points(const std::vector<Vec2>& v) {
  Array a({static_cast<py::ssize_t>(v.size()), py::ssize_t{2}});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t k = 0; k < v.size(); ++k) {
    m(static_cast<py::ssize_t>(k), 0) = v[k].x();
    m(static_cast<py::ssize_t>(k), 1) = v[k].y();
  }
  return a;
}

std::vector<Vec2> to_points(const py::array_t<double, py::array::c_style | py::array::forcecast>& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 2)
    throw InvalidArgument(std::string(what) + ": expected an array of shape (k, 2) of [x, y] pairs [m]");
  std::vector<Vec2> v;
  auto r = a.unchecked<2>();
  for (py::ssize_t k = 0; k < a.shape(0); ++k) v.emplace_back(r(k, 0), r(k, 1));
  return v;
}

Pose to_pose(const py::sequence& s) {
  if (py::len(s) != 3) throw InvalidArgument("pose: expected (x [m], y [m], angle [rad])");
  const double x = s[0].cast<double>(), y = s[1].cast<double>(), a = s[2].cast<double>();
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(a))
    throw InvalidArgument("pose: (" + format_number(x) + ", " + format_number(y) + ", " + format_number(a) +
                          ") is not finite; expected finite (x [m], y [m], angle [rad])");
  return Pose(x, y, a);
}

// A series for the fits, its two arrays checked to be of one length.
Series series(const std::vector<double>& t, const std::vector<double>& y, const char* where) {
  if (t.size() != y.size()) throw InvalidArgument(std::string(where) + ": t and y differ in length");
  return Series{t, y};
}

py::dict geometry_dict(const ContactGeometry& g) {
  py::dict d;
  d["touching"] = g.touching;
  d["area"] = g.area;
  d["depth"] = g.depth;
  d["normal"] = vec2(g.normal);
  d["tangent"] = vec2(g.tangent);
  d["arm_i"] = vec2(g.arm_i);
  d["arm_j"] = vec2(g.arm_j);
  d["chord_length"] = g.chord_length;
  d["crossings"] = g.crossings;
  d["normal_source"] = std::string(to_string(g.normal_source));
  d["gap"] = g.gap;
  return d;
}

// The particles as arrays: in id order (a gather through the slots), or in
// slot order (one contiguous copy of each array, with the ids).
py::dict particle_state(const System& s, const std::string& order) {
  not_running(s);
  if (order != "id" && order != "slot")
    throw InvalidArgument("state: order '" + order + "' is not one of id, slot");
  const Particles& p = s.particles();
  const std::size_t n = p.size();
  py::dict d;
  auto copy = [&](const std::vector<double>& v) {
    Array a(static_cast<py::ssize_t>(n));
    if (n) std::memcpy(a.mutable_data(), v.data(), n * sizeof(double));
    return a;
  };
  auto copy_u32 = [&](const std::vector<std::uint32_t>& v) {
    py::array_t<std::uint32_t> a(static_cast<py::ssize_t>(n));
    if (n) std::memcpy(a.mutable_data(), v.data(), n * sizeof(std::uint32_t));
    return a;
  };
  // The float64 arrays, listed once for both orders.
  const std::pair<const char*, const std::vector<double>*> reals[] = {
      {"x", &p.x},   {"y", &p.y},         {"angle", &p.angle}, {"vx", &p.vx},
      {"vy", &p.vy}, {"omega", &p.omega}, {"mass", &p.mass},   {"inertia", &p.inertia}};
  if (order == "slot") {
    for (const auto& [name, v] : reals) d[name] = copy(*v);
    d["shape"] = copy_u32(p.shape);
    d["id"] = copy_u32(p.id);
    return d;
  }
  std::vector<std::uint32_t> slot(n);
  for (std::size_t k = 0; k < n; ++k) slot[p.id[k]] = static_cast<std::uint32_t>(k);
  for (const auto& [name, v] : reals) d[name] = column(n, [&](std::size_t k) { return (*v)[slot[k]]; });
  py::array_t<std::uint32_t> shape(static_cast<py::ssize_t>(n));
  for (std::size_t k = 0; k < n; ++k) shape.mutable_data()[k] = p.shape[slot[k]];
  d["shape"] = shape;
  return d;
}

}  // namespace

PYBIND11_MODULE(_polydem, m) {
  m.doc() = "polydem: DEM of 2D granular gases of soft convex polygons (SI units)";

  // Errors: InvalidArgument (a std::invalid_argument) becomes ValueError with
  // the library's message (pybind11's own translation); a guard's stop,
  // polydem.SimulationError (a RuntimeError).
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);

  // --- shapes
  py::class_<Disc>(m, "Disc", "A disc of given radius [m], centred on its body's origin.")
      .def(py::init<double>(), py::arg("radius"))
      .def_property_readonly("radius", &Disc::radius, "[m]")
      .def_property_readonly("area", &Disc::area, "[m^2]")
      .def_property_readonly("second_moment", &Disc::second_moment, "polar second moment of area [m^4]")
      .def_property_readonly("bounding_radius", &Disc::bounding_radius, "[m]");
  py::class_<ConvexPolygon>(m, "ConvexPolygon",
                            "A convex polygon, its vertices counter-clockwise [m]; stored centred on its centroid.")
      .def(py::init([](const py::array_t<double, py::array::c_style | py::array::forcecast>& v) {
             return ConvexPolygon(to_points(v, "ConvexPolygon"));
           }),
           py::arg("vertices"), "vertices: array of shape (k, 2), 3 <= k <= 32, counter-clockwise, strictly convex")
      .def_property_readonly("vertices",
                             [](const ConvexPolygon& p) {
                               return points(std::vector<Vec2>(p.vertices().begin(), p.vertices().end()));
                             },
                             "(k, 2) float64 copy, body frame [m]")
      .def_property_readonly("area", &ConvexPolygon::area, "[m^2]")
      .def_property_readonly("second_moment", &ConvexPolygon::second_moment, "polar, about the centroid [m^4]")
      .def_property_readonly("bounding_radius", &ConvexPolygon::bounding_radius, "[m]")
      .def_property_readonly("principal_axis_angle", &ConvexPolygon::principal_axis_angle, "long axis [rad]");
  py::class_<Shape>(m, "Shape", "A particle's shape: a Disc or a ConvexPolygon.")
      .def(py::init<Disc>())
      .def(py::init<ConvexPolygon>())
      .def_property_readonly("kind", [](const Shape& s) { return s.kind() == ShapeKind::disc ? "disc" : "polygon"; })
      .def_property_readonly("area", &Shape::area, "[m^2]")
      .def_property_readonly("second_moment", &Shape::second_moment, "[m^4]")
      .def_property_readonly("bounding_radius", &Shape::bounding_radius, "[m]");
  py::implicitly_convertible<Disc, Shape>();
  py::implicitly_convertible<ConvexPolygon, Shape>();
  m.def("rectangle", &rectangle, py::arg("length"), py::arg("width"), "A length x width rectangle [m], long side along x.");
  m.def("paper_rectangle", &paper_rectangle, py::arg("aspect"), "The paper's 1 m x aspect m rectangle.");
  m.def("regular_polygon", &regular_polygon, py::arg("n"), py::arg("circumradius"), "A regular n-gon [m].");
  m.def(
      "voronoi_polygons",
      [](double aspect, double irregularity, int columns, int rows, std::uint64_t seed) {
        VoronoiParams p;
        p.aspect_ratio = aspect;
        p.irregularity = irregularity;
        p.columns = columns;
        p.rows = rows;
        p.seed = seed;
        return voronoi_polygons(p);
      },
      py::arg("aspect") = 1.0, py::arg("irregularity") = 0.25, py::arg("columns") = 8, py::arg("rows") = 8,
      py::arg("seed") = 1, "Cells of a perturbed lattice's Voronoi tessellation (paper section 2), each centred.");
  m.def(
      "collide",
      [](const Shape& a, const py::sequence& pa, const Shape& b, const py::sequence& pb) {
        return geometry_dict(collide(a, to_pose(pa), b, to_pose(pb)));
      },
      py::arg("a"), py::arg("pose_a"), py::arg("b"), py::arg("pose_b"),
      "The overlap of shape a at pose (x, y, angle) with b: a dict with touching, area [m^2], depth [m], "
      "normal (from a to b), tangent, arm_i, arm_j [m], chord_length [m], crossings, normal_source, gap [m].");

  // --- scenes
  py::class_<Scene>(m, "Scene",
                    "A free-cooling scene (data/scenes/README.md lists every key). Build one with load_scene(), "
                    "parse_scene() or scene_from_dict(); to_toml() gives the text a scene file holds.")
      .def(py::init<>())
      .def_readwrite("name", &Scene::name)
      .def_readwrite("start", &Scene::start, "a state file to start from ('' for a random gas)")
      .def_readwrite("n", &Scene::n, "particles")
      .def_readwrite("area_fraction", &Scene::area_fraction)
      .def_readwrite("box_aspect", &Scene::box_aspect)
      .def_readwrite("periodic", &Scene::periodic)
      .def_readwrite("seed", &Scene::seed)
      .def_readwrite("velocity_sigma", &Scene::velocity_sigma, "[m/s] per component")
      .def_readwrite("energy_per_particle", &Scene::energy_per_particle, "[J] or None")
      .def_readwrite("spin_sigma", &Scene::spin_sigma, "[rad/s] or None (equipartition)")
      .def_readwrite("paper_preset", &Scene::paper_preset)
      .def_readwrite("gamma_n", &Scene::gamma_n, "the preset's normal damping rate [1/s]")
      .def_readwrite("friction", &Scene::friction)
      .def_readwrite("dt", &Scene::dt, "[s] or None (advised)")
      .def_readwrite("rotation", &Scene::rotation)
      .def_readwrite("threads", &Scene::threads)
      .def_readwrite("end_time", &Scene::end_time, "[s]")
      .def_readwrite("samples", &Scene::samples)
      .def("to_toml", [](const Scene& s) { return to_toml(s); }, "The scene as scene-file text (reads back the same).")
      .def("validate", [](const Scene& s) { validate(s); }, "Raises ValueError naming the key that is out of range.")
      .def("damping_rate", &Scene::damping_rate, "[1/s]");
  m.def("default_scene", &default_scene, "The main job's built-in scene.");
  m.def("load_scene", &load_scene, py::arg("path"), "Reads a scene file (strict: ValueError with FILE:LINE: key: ...).");
  m.def("parse_scene", &parse_scene, py::arg("text"), py::arg("origin") = "scene",
        "Parses scene-file text; `origin` names it in messages.");
  m.def(
      "build_system",
      [](const Scene& s) {
        py::gil_scoped_release release;
        return build_system(s);
      },
      py::arg("scene"), "The scene's System with its initial gas (nothing stepped yet).");

  // --- systems
  py::class_<System>(m, "System",
                     "A granular system (docs/ENGINE.md): build it with build_system(scene), or from "
                     "System.empty(...) and add_shape / add_particle(s).")
      .def_static(
          "empty",
          [](double lx, double ly, bool periodic, double gamma_n, bool friction, double dt, const std::string& integrator,
             bool rotation, const std::string& stepping, long long threads) {
            if (threads < 1 || threads > 1024)
              throw InvalidArgument("System.empty: threads = " + std::to_string(threads) + " is out of range; allowed: 1 to 1024");
            SystemParams p;
            p.box = periodic ? Box::periodic(lx, ly) : Box::walls(lx, ly);
            p.contact = paper::contact_model(gamma_n);
            if (!friction) p.contact.tangential = Frictionless::Params{};
            p.contact.validate("System.empty: ");
            p.dt = dt;
            const std::optional<IntegratorKind> kind = integrator_named(integrator);
            if (!kind) throw InvalidArgument("System.empty: integrator '" + integrator + "' is not one of gear, verlet, euler");
            p.integrator = *kind;
            p.rotation = rotation;
            if (stepping == to_string(Stepping::brute_force)) p.stepping = Stepping::brute_force;
            else if (stepping == to_string(Stepping::activity)) p.stepping = Stepping::activity;
            else throw InvalidArgument("System.empty: stepping '" + stepping + "' is not one of brute_force, activity");
            p.threads.count = static_cast<int>(threads);
            return System(p);
          },
          py::arg("lx"), py::arg("ly"), py::arg("periodic").noconvert() = true, py::arg("gamma_n") = 1e3,
          py::arg("friction").noconvert() = true, py::arg("dt") = 2e-5, py::arg("integrator") = "gear",
          py::arg("rotation").noconvert() = true,
          py::arg("stepping") = "brute_force", py::arg("threads") = 1,
          "An empty lx x ly box [m], periodic or walled, with the paper's laws at gamma_n [1/s] (friction: the "
          "Cundall-Strack spring), step dt [s], integrator gear, verlet or euler, stepping brute_force or "
          "activity. Other laws: a scene (preset = \"none\").")
      .def(
          "add_particles",
          [](System& s, std::uint32_t shape, const Reals& x,
             const Reals& y, const Reals& angle,
             const Reals& vx, const Reals& vy,
             const Reals& omega) {
            not_running(s);
            const py::ssize_t n = x.size();
            for (const auto* a : {&x, &y, &angle, &vx, &vy, &omega})
              if (a->ndim() != 1 || a->size() != n)
                throw InvalidArgument("add_particles: x, y, angle, vx, vy and omega must be 1D arrays of one length");
            for (py::ssize_t k = 0; k < n; ++k)
              s.add_particle(shape, Pose(x.at(k), y.at(k), angle.at(k)), Vec2(vx.at(k), vy.at(k)), omega.at(k));
          },
          py::arg("shape"), py::arg("x"), py::arg("y"), py::arg("angle"), py::arg("vx"), py::arg("vy"), py::arg("omega"),
          "Adds particles of one shape from arrays [m, rad, m/s, rad/s]; their ids follow in order.")
      .def("add_shape", checked(&System::add_shape), py::arg("shape"), py::arg("areal_density"),
           "Registers a shape with its areal density [kg/m^2]; returns its index.")
      .def(
          "add_particle",
          [](System& s, std::uint32_t shape, double x, double y, double angle, double vx, double vy, double omega) {
            not_running(s);
            return s.add_particle(shape, Pose(x, y, angle), Vec2(vx, vy), omega);
          },
          py::arg("shape"), py::arg("x"), py::arg("y"), py::arg("angle") = 0.0, py::arg("vx") = 0.0,
          py::arg("vy") = 0.0, py::arg("omega") = 0.0,
          "Adds a particle [m, rad, m/s, rad/s]; returns its id.")
      .def("step", checked(&System::step), "One step.")
      .def("run", &run_steps, py::arg("steps"),
           "Runs `steps` steps with the GIL released; Ctrl-C stops it between two steps (KeyboardInterrupt).")
      .def(
          "run_to",
          [](System& s, double t) {
            not_running(s);
            const double left = (t - s.time()) / s.params().dt;
            if (!std::isfinite(left) || left > 1e12)
              throw InvalidArgument("run_to: t = " + format_number(t) + " s is not a time this run can reach");
            // Within a step behind: nothing to do (times computed with round-off).
            if (left < -1.0)
              throw InvalidArgument("run_to: t = " + format_number(t) + " s is before the System's time " +
                                    format_number(s.time()) + " s; a System only runs forward");
            if (left > 0) run_steps(s, static_cast<std::uint64_t>(std::ceil(left - 1e-9)));
          },
          py::arg("t"), "Runs until time() >= t [s] (whole steps).")
      .def_property_readonly("time", checked(&System::time), "[s]")
      .def_property_readonly("steps", checked(&System::steps))
      .def_property_readonly("dt", [](const System& s) { not_running(s); return s.params().dt; }, "[s]")
      .def_property_readonly("collisions", checked(&System::collisions), "pairs that began touching since the start")
      .def_property_readonly("size", [](const System& s) { not_running(s); return s.particles().size(); }, "particles")
      .def_property_readonly("box", [](const System& s) { not_running(s); return vec2(s.params().box.size); }, "box sides [m]")
      .def("translational_energy", checked(&System::translational_energy), "[J]")
      .def("rotational_energy", checked(&System::rotational_energy), "[J]")
      .def("momentum", [](const System& s) { not_running(s); return vec2(s.momentum()); }, "[kg m/s]")
      .def("state", &particle_state, py::arg("order") = "id",
           "The particles: a dict of float64 arrays of shape (N,) x, y [m], angle [rad], vx, vy [m/s], omega "
           "[rad/s], mass [kg], inertia [kg m^2], and uint32 shape (the shape's index). Always copies (the "
           "System moves its slots between steps, so a view could dangle). order='id' (default): particle k "
           "is the one add_particle labelled k, a gather through the slots; order='slot': as stored, one "
           "contiguous copy of each array, plus uint32 id (the order changes when the System reorders itself).")
      .def(
          "set_velocities",
          [](System& s, const Reals& vx,
             const Reals& vy, const Reals& w) {
            not_running(s);
            const std::size_t n = s.particles().size();
            if (vx.ndim() != 1 || vy.ndim() != 1 || w.ndim() != 1 || static_cast<std::size_t>(vx.size()) != n ||
                static_cast<std::size_t>(vy.size()) != n || static_cast<std::size_t>(w.size()) != n)
              throw InvalidArgument("set_velocities: vx, vy and omega must be arrays of shape (" + std::to_string(n) + ",)");
            // All checked before any is set: a refused call changes nothing.
            for (std::uint32_t id = 0; id < n; ++id)
              if (!std::isfinite(vx.at(id)) || !std::isfinite(vy.at(id)) || !std::isfinite(w.at(id)))
                throw InvalidArgument("set_velocities: particle " + std::to_string(id) + " has a non-finite velocity");
            for (std::uint32_t id = 0; id < n; ++id) s.set_velocity(s.index_of(id), Vec2(vx.at(id), vy.at(id)), w.at(id));
          },
          py::arg("vx"), py::arg("vy"), py::arg("omega"), "Sets every particle's velocity [m/s, rad/s], in id order.")
      .def(
          "set_poses",
          [](System& s, const Reals& x, const Reals& y,
             const Reals& angle) {
            not_running(s);
            const std::size_t n = s.particles().size();
            if (x.ndim() != 1 || y.ndim() != 1 || angle.ndim() != 1 || static_cast<std::size_t>(x.size()) != n ||
                static_cast<std::size_t>(y.size()) != n || static_cast<std::size_t>(angle.size()) != n)
              throw InvalidArgument("set_poses: x, y and angle must be arrays of shape (" + std::to_string(n) + ",)");
            // All checked before any moves: a refused call changes nothing.
            for (std::uint32_t id = 0; id < n; ++id) s.check_pose(Pose(x.at(id), y.at(id), angle.at(id)));
            for (std::uint32_t id = 0; id < n; ++id) s.set_pose(s.index_of(id), Pose(x.at(id), y.at(id), angle.at(id)));
          },
          py::arg("x"), py::arg("y"), py::arg("angle"),
          "Moves every particle [m, rad], in id order (periodic boxes wrap the positions; walls refuse one "
          "outside). Integrator history is forgotten; the next step rebuilds the neighbours as needed.")
      .def("state_hash", [](const System& s) { not_running(s); return state_hash(s); }, "A hash of the whole state (for bit-identity).")
      .def(
          "save",
          [](const System& s, const std::string& path) {
            not_running(s);
            std::ofstream out(path, std::ios::binary);
            if (!out) throw InvalidArgument("save: cannot write '" + path + "'");
            s.save_state(out);
            if (!out) throw InvalidArgument("save: writing '" + path + "' failed");
          },
          py::arg("path"), "A checkpoint of the whole state (same build only).")
      .def(
          "load",
          [](System& s, const std::string& path) {
            not_running(s);
            std::ifstream in(path, std::ios::binary);
            if (!in) throw InvalidArgument("load: cannot read '" + path + "'");
            s.load_state(in);
          },
          py::arg("path"), "Restores a checkpoint into a System built with the same settings and shapes.");

  // --- state files
  m.def(
      "write_state_file",
      [](const System& s, const Scene& scene, const std::string& path) {
        not_running(s);
        std::ofstream out(path, std::ios::binary);
        if (!out) throw InvalidArgument("write_state_file: cannot write '" + path + "'");
        out << state_csv(gas_state(s, scene));
        if (!out) throw InvalidArgument("write_state_file: writing '" + path + "' failed");
      },
      py::arg("system"), py::arg("scene"), py::arg("path"),
      "Writes the state file of a System built from `scene` (Scene.start reads it back).");

  // --- observables
  m.def(
      "observe",
      [](const System& s, py::object r_max, int r_bins) {
        not_running(s);
        py::dict d;
        const auto contacts = find_contacts(s);
        const Clusters c = find_clusters(s.particles().size(), contacts);
        d["contacts"] = contacts.size();
        d["clusters_of_2_or_more"] = c.multi();
        d["largest_cluster"] = c.largest;
        {
          // Each particle's cluster, in id order (clusters numbered from 0).
          const Particles& p = s.particles();
          py::array_t<std::uint32_t> label(static_cast<py::ssize_t>(p.size()));
          for (std::size_t k = 0; k < p.size(); ++k) label.mutable_data()[p.id[k]] = c.label[k];
          d["cluster_label"] = label;
        }
        d["nematic_order"] = nematic_order_at_contact(s, contacts);
        const SpeedDistribution v = speed_distribution(s.particles());
        d["speed_c"] = column(v.density.size(), [&](std::size_t k) { return v.centre(k); });
        d["speed_p"] = column(v.density.size(), [&](std::size_t k) { return v.density[k]; });
        if (!r_max.is_none()) {
          RadialBins bins;
          bins.r_max = r_max.cast<double>();
          bins.bins = r_bins;
          const RadialProfile prof = radial_structure(s, c, bins);
          d["r"] = column(prof.g.size(), [&](std::size_t k) { return bins.centre(static_cast<int>(k)); });
          d["G"] = column(prof.g.size(), [&](std::size_t k) { return prof.g[k]; });
          d["Q"] = column(prof.q.size(), [&](std::size_t k) { return prof.q[k]; });
        }
        return d;
      },
      py::arg("system"), py::arg("r_max") = py::none(), py::arg("r_bins") = 100,
      "What the paper measures now: contacts (overlap above 1e-6 m^2), clusters (counts, and cluster_label: each "
      "particle's cluster in id order), S (nematic order at "
      "contact), P(c) (speed_c, speed_p), and with r_max [m] G(r), Q(r) (r, G, Q; Q NaN where no pair fell).");
  m.def(
      "coarse_grain",
      [](const System& s, int nx, int ny) {
        not_running(s);
        const CoarseField f = coarse_grain(s, nx, ny);
        py::dict d;
        const auto n = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
        auto grid = [&](auto&& g) {
          Array a({static_cast<py::ssize_t>(ny), static_cast<py::ssize_t>(nx)});
          for (std::size_t k = 0; k < n; ++k) a.mutable_data()[k] = g(k);
          return a;
        };
        d["area_fraction"] = grid([&](std::size_t k) { return f.area_fraction[k]; });
        d["vx"] = grid([&](std::size_t k) { return f.velocity[k].x(); });
        d["vy"] = grid([&](std::size_t k) { return f.velocity[k].y(); });
        d["count"] = grid([&](std::size_t k) { return static_cast<double>(f.count[k]); });
        return d;
      },
      py::arg("system"), py::arg("nx"), py::arg("ny"),
      "Area fraction, velocity [m/s] and count per cell: (ny, nx) arrays, row 0 at the box's bottom.");

  // --- two-body impacts
  m.def(
      "simulate_impact",
      [](const Shape& a, const Shape& b, const py::sequence& pose_b, double vx, double vy, double gamma_n, double dt,
         double time_limit, bool record, const py::sequence& velocity_a) {
        if (py::len(velocity_a) != 2) throw InvalidArgument("simulate_impact: velocity_a must be (vx, vy) [m/s]");
        ImpactSetup setup;
        setup.params.contact = paper::contact_model(gamma_n);
        setup.params.dt = dt;
        setup.shape_a = a;
        setup.shape_b = b;
        setup.density = paper::areal_density();
        setup.pose_b = to_pose(pose_b);
        setup.velocity_b = Vec2(vx, vy);
        setup.velocity_a = Vec2(velocity_a[0].cast<double>(), velocity_a[1].cast<double>());
        setup.time_limit = time_limit;
        setup.record_energy = record;
        ImpactResult r;
        {
          py::gil_scoped_release release;
          r = simulate_impact(setup);
        }
        py::dict d;
        d["outcome"] = std::string(to_string(r.outcome));
        d["e_n"] = r.e_n;
        d["e_t"] = r.e_t;
        d["energy_ratio"] = r.energy_ratio;
        d["energy_ratio_cm"] = r.energy_ratio_cm;
        d["duration"] = r.duration;
        d["max_depth"] = r.max_depth;
        d["diagnostic"] = r.diagnostic;
        if (record) {
          d["trace_t"] = column(r.trace_time.size(), [&](std::size_t k) { return r.trace_time[k]; });
          d["trace_energy"] = column(r.trace_energy.size(), [&](std::size_t k) { return r.trace_energy[k]; });
        }
        return d;
      },
      py::arg("a"), py::arg("b"), py::arg("pose_b"), py::arg("vx") = 0.0, py::arg("vy") = -1.0,
      py::arg("gamma_n") = 1e3, py::arg("dt") = 1e-6, py::arg("time_limit") = 0.5, py::arg("record").noconvert() = false,
      py::arg("velocity_a") = py::make_tuple(0.0, 0.0),
      "One collision with the paper's laws: a at the origin moving at velocity_a (default at rest), b at pose_b "
      "moving at (vx, vy) [m/s]. "
      "A dict: outcome, e_n, e_t (NaN without tangential motion), energy_ratio (lab), energy_ratio_cm, "
      "duration [s], max_depth [m], diagnostic; with record=True also trace_t (time since contact [s]) and "
      "trace_energy (E_T/E_T0 at each step in contact: the paper's fig. 1b).");

  // --- fits
  m.def(
      "fit_decay",
      [](const std::vector<double>& t, const std::vector<double>& y, double tau_guess, double beta_guess, double t_from) {
        // The library refuses data that is not finite; too few usable points
        // it reports as ok = False, which Python raises.
        const DecayFit f = fit_decay(series(t, y, "fit_decay"), tau_guess, beta_guess, t_from);
        std::size_t usable = 0;
        for (std::size_t k = 0; k < t.size(); ++k) usable += t[k] >= t_from && y[k] > 0.0;
        if (usable < 6)
          throw InvalidArgument("fit_decay: " + std::to_string(usable) + " of the " + std::to_string(t.size()) +
                                " points have t >= t_from and y > 0; the fit needs at least 6");
        py::dict d;
        d["e0"] = f.e0;
        d["tau"] = f.tau;
        d["beta"] = f.beta;
        d["tau_err"] = f.tau_err;
        d["beta_err"] = f.beta_err;
        d["ok"] = f.ok;
        return d;
      },
      py::arg("t"), py::arg("y"), py::arg("tau_guess") = 1.0, py::arg("beta_guess") = 2.0, py::arg("t_from") = 0.0,
      "Fits E0 / (1 + t / tau)^beta (GSL, nonlinear least squares on log E): e0, tau [s], beta, their errors, ok "
      "(False: the search did not converge; the errors are then NaN). ValueError for data that is not finite, "
      "t and y of different lengths, or fewer than 6 points with t >= t_from and y > 0.");
  m.def(
      "fit_power_law",
      [](const std::vector<double>& t, const std::vector<double>& y, double t_from, double t_to) {
        const PowerLaw p = fit_power_law(series(t, y, "fit_power_law"), t_from, t_to);
        if (p.points < 3)
          throw InvalidArgument("fit_power_law: " + std::to_string(p.points) + " of the " + std::to_string(t.size()) +
                                " points have t in [t_from, t_to], t > 0 and y > 0; the fit needs at least 3");
        return py::make_tuple(p.exponent, p.error, p.points);
      },
      py::arg("t"), py::arg("y"), py::arg("t_from"), py::arg("t_to"),
      "The slope of log y on log t over [t_from, t_to]: (exponent, standard error, points). ValueError for data "
      "that is not finite or fewer than 3 points with t in [t_from, t_to], t > 0 and y > 0.");

  m.attr("paper_areal_density") = paper::areal_density();
  m.attr("__version__") = build_info().version;
  m.def(
      "build_info",
      [] {
        const BuildInfo& b = build_info();
        py::dict d;
        d["version"] = b.version;
        d["commit"] = b.commit;
        d["build_type"] = b.build_type;
        d["compiler"] = b.compiler;
        d["line"] = build_line();
        return d;
      },
      "Which polydem this is: version, commit (git describe at build time), build_type, compiler, and all of it "
      "as one line (what the programs print for --version).");
}
