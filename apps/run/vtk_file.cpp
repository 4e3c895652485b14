#include "vtk_file.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <sstream>

namespace polydem::run {

namespace {

static_assert(std::endian::native == std::endian::little, "the .vtp files say LittleEndian");

/// Arrays laid out one after another in the appended block, each after its
/// byte count (UInt64); the XML names them by their offset into the block.
class Appended {
 public:
  template <class T>
  std::size_t add(const std::vector<T>& values) {
    const std::size_t offset = bytes_.size();
    const std::uint64_t n = values.size() * sizeof(T);
    put(&n, sizeof n);
    put(values.data(), n);
    return offset;
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void put(const void* data, std::size_t n) { bytes_.append(static_cast<const char*>(data), n); }
  std::string bytes_;
};

void array(std::ostringstream& o, const char* type, const char* name, int components, std::size_t offset) {
  o << "        <DataArray type=\"" << type << "\" Name=\"" << name << "\" NumberOfComponents=\"" << components
    << "\" format=\"appended\" offset=\"" << offset << "\"/>\n";
}

}  // namespace

std::string vtp_text(const System& s, const Clusters* clusters, double time) {
  const Particles& p = s.particles();
  const std::size_t n = p.size();
  std::vector<double> points, point_velocity, speed(n), omega(n), velocity;
  std::vector<std::int64_t> connectivity, offsets;
  std::vector<std::int64_t> id(n);
  std::vector<std::int32_t> shape(n);
  std::vector<std::uint32_t> label;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::size_t k = s.index_of(i);  // cells in id order
    const Shape& sh = s.shape(p.shape[k]);
    const Vec2 c(p.x[k], p.y[k]), v(p.vx[k], p.vy[k]);
    auto point = [&](Vec2 r) {
      connectivity.push_back(static_cast<std::int64_t>(points.size() / 3));
      points.insert(points.end(), {c.x() + r.x(), c.y() + r.y(), 0.0});
      point_velocity.insert(point_velocity.end(), {v.x() - p.omega[k] * r.y(), v.y() + p.omega[k] * r.x(), 0.0});
    };
    if (sh.kind() == ShapeKind::disc) {
      for (int q = 0; q < 32; ++q) {
        const double a = 2.0 * M_PI * q / 32.0;
        point(sh.disc().radius() * Vec2(std::cos(a), std::sin(a)));
      }
    } else {
      const Rot rot = Rot::from_angle(p.angle[k]);
      for (int q = 0; q < sh.polygon().size(); ++q) point(rot.apply(sh.polygon().vertex(q)));
    }
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
    id[i] = p.id[k];
    shape[i] = static_cast<std::int32_t>(p.shape[k]);
    speed[i] = std::hypot(v.x(), v.y());
    omega[i] = p.omega[k];
    velocity.insert(velocity.end(), {v.x(), v.y(), 0.0});
    if (clusters) label.push_back(clusters->label[k]);
  }
  Appended data;
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\"?>\n"
    << "<!-- polydem particles at t = " << time << " s -->\n"
    << "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "  <PolyData>\n"
    << "    <FieldData>\n"
    << "      <DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">" << time
    << "</DataArray>\n"
    << "    </FieldData>\n"
    << "    <Piece NumberOfPoints=\"" << points.size() / 3 << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
    << "NumberOfPolys=\"" << n << "\">\n"
    << "      <Points>\n";
  array(o, "Float64", "Points", 3, data.add(points));
  o << "      </Points>\n      <Polys>\n";
  array(o, "Int64", "connectivity", 1, data.add(connectivity));
  array(o, "Int64", "offsets", 1, data.add(offsets));
  o << "      </Polys>\n      <PointData Vectors=\"velocity\">\n";
  array(o, "Float64", "velocity", 3, data.add(point_velocity));
  o << "      </PointData>\n      <CellData Scalars=\"speed\" Vectors=\"velocity\">\n";
  array(o, "Int64", "id", 1, data.add(id));
  array(o, "Int32", "shape", 1, data.add(shape));
  array(o, "Float64", "speed", 1, data.add(speed));
  array(o, "Float64", "angular_velocity", 1, data.add(omega));
  array(o, "Float64", "velocity", 3, data.add(velocity));
  if (clusters) array(o, "UInt32", "cluster", 1, data.add(label));
  o << "      </CellData>\n    </Piece>\n  </PolyData>\n  <AppendedData encoding=\"raw\">\n   _" << data.bytes()
    << "\n  </AppendedData>\n</VTKFile>\n";
  return o.str();
}

std::string pvd_text(const std::vector<std::pair<double, std::string>>& datasets) {
  std::ostringstream o;
  o.precision(17);
  o << "<?xml version=\"1.0\"?>\n"
    << "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n  <Collection>\n";
  // The names are polydem's own (particles_tNNNN.NNN.vtp): nothing to escape.
  for (const auto& [t, file] : datasets)
    o << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
  o << "  </Collection>\n</VTKFile>\n";
  return o.str();
}

}  // namespace polydem::run
