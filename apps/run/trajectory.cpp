#include "trajectory.hpp"

#include "polydem/observe/clusters.hpp"
#include "polydem/observe/contacts.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

namespace polydem::run {

namespace {

// Shortest text that reads back as the same float32 (the viewers' precision).
std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", static_cast<double>(static_cast<float>(v)));
  return b;
}

// NT strings as an NT x M int8 chunk, 0-padded (M: the longest + 1).
void put_strings(GsdWriter& w, const std::string& name, const std::vector<std::string>& s) {
  std::size_t m = 1;
  for (const std::string& t : s) m = std::max(m, t.size() + 1);
  std::vector<char> bytes(s.size() * m, '\0');
  for (std::size_t k = 0; k < s.size(); ++k) std::copy(s[k].begin(), s[k].end(), bytes.begin() + static_cast<std::ptrdiff_t>(k * m));
  w.write_chunk(name, GsdType::int8, s.size(), static_cast<std::uint32_t>(m), bytes.data());
}

}  // namespace

std::vector<std::string> Trajectory::names(bool exact) {
  std::vector<std::string> n = {"configuration/step", "configuration/dimensions", "configuration/box", "particles/N",
                                "particles/types", "particles/typeid", "particles/type_shapes", "particles/mass",
                                "particles/moment_inertia", "particles/position", "particles/orientation",
                                "particles/velocity", "log/time_s", "log/particles/omega_rad_per_s",
                                "log/particles/cluster", "log/particles/contacts", "log/configuration/box_lower_m",
                                "log/configuration/box_size_m"};
  if (exact)
    for (const char* e : {"log/particles/position_m", "log/particles/angle_rad", "log/particles/velocity_m_per_s"})
      n.push_back(e);
  return n;
}

double Trajectory::frame_bytes(std::size_t n, bool exact) {
  // position 12, orientation 16, velocity 12, omega 8, cluster 4, contacts 4
  // (+ 16 + 8 + 16 in double precision), 8 index entries of 32 bytes and
  // the box's corner and sides.
  return static_cast<double>(n) * (56.0 + (exact ? 40.0 : 0.0)) + 512.0;
}

void Trajectory::write(const System& whole, double t, std::uint64_t step) {
  const Particles& p = whole.particles();
  const std::size_t n = p.size();
  const Box& box = whole.params().box;
  const bool first = writer_.frames() == 0;
  writer_.write_chunk("configuration/step", GsdType::uint64, 1, 1, &step);
  // Particles in id order: slot(id) is where id is stored.
  auto slot = [&whole](std::size_t id) { return whole.index_of(static_cast<std::uint32_t>(id)); };
  if (first) {
    const std::uint8_t dims = 2;
    writer_.write_chunk("configuration/dimensions", GsdType::uint8, 1, 1, &dims);
    const float b[6] = {static_cast<float>(box.size.x()), static_cast<float>(box.size.y()), 0.0f, 0.0f, 0.0f, 0.0f};
    writer_.write_chunk("configuration/box", GsdType::float32, 6, 1, b);
    const auto count = static_cast<std::uint32_t>(n);
    writer_.write_chunk("particles/N", GsdType::uint32, 1, 1, &count);
    std::vector<std::string> types, shapes;
    for (std::uint32_t k = 0; k < whole.shape_count(); ++k) {
      const Shape& s = whole.shape(k);
      if (s.kind() == ShapeKind::disc) {
        types.push_back("disc" + std::to_string(k));
        shapes.push_back("{\"type\": \"Sphere\", \"diameter\": " + number(2.0 * s.disc().radius()) + "}");
      } else {
        types.push_back("polygon" + std::to_string(k));
        std::string v;
        for (int q = 0; q < s.polygon().size(); ++q)
          v += std::string(q ? ", " : "") + "[" + number(s.polygon().vertex(q).x()) + ", " + number(s.polygon().vertex(q).y()) + "]";
        shapes.push_back("{\"type\": \"Polygon\", \"rounding_radius\": 0, \"vertices\": [" + v + "]}");
      }
    }
    put_strings(writer_, "particles/types", types);
    put_strings(writer_, "particles/type_shapes", shapes);
    std::vector<std::uint32_t> typeid_(n);
    std::vector<float> mass(n), inertia(3 * n, 0.0f);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = slot(i);
      typeid_[i] = p.shape[k];
      mass[i] = static_cast<float>(p.mass[k]);
      inertia[3 * i + 2] = static_cast<float>(p.inertia[k]);
    }
    writer_.write_chunk("particles/typeid", GsdType::uint32, n, 1, typeid_.data());
    writer_.write_chunk("particles/mass", GsdType::float32, n, 1, mass.data());
    writer_.write_chunk("particles/moment_inertia", GsdType::float32, n, 3, inertia.data());
  }
  const Vec2 centre = box.lower + 0.5 * box.size;
  const bool periodic = box.kind == BoundaryKind::periodic;
  std::vector<float> pos(3 * n), quat(4 * n), vel(3 * n);
  std::vector<double> omega(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = slot(i);
    double dx = p.x[k] - centre.x(), dy = p.y[k] - centre.y();
    if (periodic) {
      dx -= box.size.x() * std::floor(dx / box.size.x() + 0.5);
      dy -= box.size.y() * std::floor(dy / box.size.y() + 0.5);
    }
    pos[3 * i] = static_cast<float>(dx);
    pos[3 * i + 1] = static_cast<float>(dy);
    pos[3 * i + 2] = 0.0f;
    quat[4 * i] = static_cast<float>(std::cos(0.5 * p.angle[k]));
    quat[4 * i + 1] = quat[4 * i + 2] = 0.0f;
    quat[4 * i + 3] = static_cast<float>(std::sin(0.5 * p.angle[k]));
    vel[3 * i] = static_cast<float>(p.vx[k]);
    vel[3 * i + 1] = static_cast<float>(p.vy[k]);
    vel[3 * i + 2] = 0.0f;
    omega[i] = p.omega[k];
  }
  writer_.write_chunk("particles/position", GsdType::float32, n, 3, pos.data());
  writer_.write_chunk("particles/orientation", GsdType::float32, n, 4, quat.data());
  writer_.write_chunk("particles/velocity", GsdType::float32, n, 3, vel.data());
  writer_.write_chunk("log/time_s", GsdType::float64, 1, 1, &t);
  // The box in double precision: particles/position + lower + size / 2 is
  // the position in polydem's (and the state files') frame.
  const double lower[2] = {box.lower.x(), box.lower.y()}, size[2] = {box.size.x(), box.size.y()};
  writer_.write_chunk("log/configuration/box_lower_m", GsdType::float64, 1, 2, lower);
  writer_.write_chunk("log/configuration/box_size_m", GsdType::float64, 1, 2, size);
  writer_.write_chunk("log/particles/omega_rad_per_s", GsdType::float64, n, 1, omega.data());
  // Clusters numbered by their lowest id, and contact counts, by id.
  const std::vector<Contact> contacts = find_contacts(whole);
  const Clusters c = find_clusters(n, contacts);
  std::vector<std::uint32_t> label(n), touching(n, 0), renumber(c.size.size(), std::numeric_limits<std::uint32_t>::max());
  std::uint32_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t& r = renumber[c.label[slot(i)]];
    if (r == std::numeric_limits<std::uint32_t>::max()) r = next++;
    label[i] = r;
  }
  for (const Contact& q : contacts) {
    ++touching[p.id[q.i]];
    ++touching[p.id[q.j]];
  }
  writer_.write_chunk("log/particles/cluster", GsdType::uint32, n, 1, label.data());
  writer_.write_chunk("log/particles/contacts", GsdType::uint32, n, 1, touching.data());
  if (exact_) {
    std::vector<double> xy(2 * n), angle(n), v(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = slot(i);
      xy[2 * i] = p.x[k];
      xy[2 * i + 1] = p.y[k];
      angle[i] = p.angle[k];
      v[2 * i] = p.vx[k];
      v[2 * i + 1] = p.vy[k];
    }
    writer_.write_chunk("log/particles/position_m", GsdType::float64, n, 2, xy.data());
    writer_.write_chunk("log/particles/angle_rad", GsdType::float64, n, 1, angle.data());
    writer_.write_chunk("log/particles/velocity_m_per_s", GsdType::float64, n, 2, v.data());
  }
  writer_.end_frame();
}

}  // namespace polydem::run
