#include "vtk_file.hpp"

#include "output_files.hpp"

#include <cmath>
#include <sstream>

namespace polydem::run {

void write_vtk(const System& s, const Clusters* clusters, double time, const std::filesystem::path& path) {
  const Particles& p = s.particles();
  std::vector<std::vector<Vec2>> outlines(p.size());
  std::size_t points = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Shape& shape = s.shape(p.shape[k]);
    const Vec2 c(p.x[k], p.y[k]);
    if (shape.kind() == ShapeKind::disc) {
      for (int v = 0; v < 32; ++v) {
        const double a = 2.0 * M_PI * v / 32.0;
        outlines[k].push_back(c + shape.disc().radius() * Vec2(std::cos(a), std::sin(a)));
      }
    } else {
      const Rot rot = Rot::from_angle(p.angle[k]);
      for (int v = 0; v < shape.polygon().size(); ++v) outlines[k].push_back(c + rot.apply(shape.polygon().vertex(v)));
    }
    points += outlines[k].size();
  }
  std::ostringstream o;
  o.precision(12);
  o << "# vtk DataFile Version 3.0\npolydem particles at t = " << time << " s\nASCII\nDATASET POLYDATA\nPOINTS " << points
    << " double\n";
  for (const auto& ol : outlines)
    for (const Vec2& v : ol) o << v.x() << ' ' << v.y() << " 0\n";
  o << "POLYGONS " << p.size() << ' ' << points + p.size() << '\n';
  std::size_t base = 0;
  for (const auto& ol : outlines) {
    o << ol.size();
    for (std::size_t v = 0; v < ol.size(); ++v) o << ' ' << base + v;
    o << '\n';
    base += ol.size();
  }
  o << "CELL_DATA " << p.size() << "\nSCALARS id int 1\nLOOKUP_TABLE default\n";
  for (std::size_t k = 0; k < p.size(); ++k) o << p.id[k] << '\n';
  o << "SCALARS shape int 1\nLOOKUP_TABLE default\n";
  for (std::size_t k = 0; k < p.size(); ++k) o << p.shape[k] << '\n';
  o << "SCALARS speed double 1\nLOOKUP_TABLE default\n";
  for (std::size_t k = 0; k < p.size(); ++k) o << std::hypot(p.vx[k], p.vy[k]) << '\n';
  o << "SCALARS angular_velocity double 1\nLOOKUP_TABLE default\n";
  for (std::size_t k = 0; k < p.size(); ++k) o << p.omega[k] << '\n';
  if (clusters) {
    o << "SCALARS cluster int 1\nLOOKUP_TABLE default\n";
    for (std::size_t k = 0; k < p.size(); ++k) o << clusters->label[k] << '\n';
  }
  o << "VECTORS velocity double\n";
  for (std::size_t k = 0; k < p.size(); ++k) o << p.vx[k] << ' ' << p.vy[k] << " 0\n";
  write_atomically(path, o.str());
}

}  // namespace polydem::run
