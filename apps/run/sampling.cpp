// CoolingRun's samples (the energy, cluster and nematic series) and
// snapshots (state files, P(c), G(r) and Q(r), fields, pictures, VTK).
#include "cooling_run.hpp"
#include "run_detail.hpp"

#include "picture.hpp"
#include "polydem/observe/speeds.hpp"
#include "polydem/observe/structure.hpp"
#include "polydem/scene/state_file.hpp"
#include "vtk_file.hpp"

#include <algorithm>
#include <cmath>

namespace polydem::run {

using namespace detail;

void CoolingRun::sample() {
  const double t = time();
  // Log-spaced times closer than a step fall on one step: one row for it.
  if (!energy_.rows.empty() && energy_.rows.back()[0] == t) return;
  const Gas::Totals totals = gas_->totals();
  const double n = static_cast<double>(gas_->last().total_particles());
  const double e = totals.translational, r = totals.rotational;
  if (next_sample_ == 0) {
    e0_ = e;
    r0_ = r;
  }
  energy_.rows.push_back({t, e0_ > 0 ? e / e0_ : 0.0, r0_ > 0 ? r / r0_ : 0.0, e / n, r / n, e > 0 ? r / e : 0.0,
                          static_cast<double>(totals.contacts), 2.0 * static_cast<double>(gas_->collisions()) / n});
  for (double below = std::pow(10.0, -static_cast<double>(decade_t_.size() + 1));
       decade_t_.size() < 3 && e0_ > 0 && e / e0_ <= below; below /= 10.0) {
    decade_t_.push_back(t);
    decade_wall_.push_back(wall_seconds());
  }
  const bool want_clusters = scene_.observes(Observable::clusters), want_s = scene_.observes(Observable::nematic);
  if (want_clusters || want_s) {
    const ContactSummary c = gas_->contacts(want_clusters, want_s);  // over ranks: no gather
    const auto multi = static_cast<double>(c.multi), in = static_cast<double>(c.in_clusters);
    if (want_clusters) clusters_.rows.push_back({t, multi, static_cast<double>(c.largest), multi > 0 ? in / multi : 0.0, in / n});
    if (want_s) nematic_.rows.push_back({t, c.nematic_order, static_cast<double>(c.with_contacts) / n});
  }
}

void CoolingRun::snapshot(double t) {
  const System& whole = gas_->whole();
  const std::string tag = time_tag(t);
  {
    // The state, to start another run from (Scene::start).
    GasState g = gas_state(whole, scene_);
    g.time = t;
    folder_.write("state_" + tag + ".csv", state_csv(g));
  }
  if (scene_.observes(Observable::speeds)) {
    const SpeedDistribution d = speed_distribution(whole.particles(), 40, 4.0);
    Table tb;
    tb.columns = {"c", "P", "maxwell_2d"};
    for (std::size_t k = 0; k < d.density.size(); ++k) tb.rows.push_back({d.centre(k), d.density[k], maxwell_2d(d.centre(k))});
    folder_.write("speeds_" + tag + ".csv", tb.to_csv());
  }
  const bool want_structure = scene_.observes(Observable::structure), want_pictures = scene_.observes(Observable::snapshots);
  std::vector<Contact> contacts;
  Clusters clusters;
  if (want_structure || want_pictures) {
    contacts = find_contacts(whole);
    clusters = find_clusters(whole.particles().size(), contacts);
  }
  if (want_structure) {
    RadialBins bins;
    bins.r_max = scene_.r_max;
    bins.bins = scene_.r_bins;
    const RadialProfile prof = radial_structure(whole, clusters, bins);
    Table tb;
    tb.columns = {"r_m", "G", "Q", "ordered_pairs"};
    for (int k = 0; k < bins.bins; ++k) {
      const auto i = static_cast<std::size_t>(k);
      tb.rows.push_back({bins.centre(k), prof.g[i], prof.pairs[i] ? prof.q[i] : 0.0, static_cast<double>(prof.pairs[i])});
    }
    folder_.write("structure_" + tag + ".csv", tb.to_csv());
  }
  const bool want_fields = scene_.observes(Observable::fields);
  if (want_fields || want_pictures) {
    const double aspect = whole.params().box.size.y() / whole.params().box.size.x();
    const int nx = scene_.field_cells, ny = std::max(1, static_cast<int>(std::lround(nx * aspect)));
    const CoarseField f = coarse_grain(whole, nx, ny);
    if (want_fields) {
      Table tb;
      tb.columns = {"ix", "iy", "x_m", "y_m", "area_fraction", "vx_m_s", "vy_m_s", "particles"};
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = 0; ix < nx; ++ix) {
          const std::size_t c = f.index(ix, iy);
          const Vec2 x = f.centre(ix, iy);
          tb.rows.push_back({double(ix), double(iy), x.x(), x.y(), f.area_fraction[c], f.velocity[c].x(), f.velocity[c].y(),
                             double(f.count[c])});
        }
      folder_.write("fields_" + tag + ".csv", tb.to_csv());
    }
    if (want_pictures) {
      PictureStyle style;
      style.title = files::printable(scene_.name) + "   t = " + fmt(t) + " s   E/E0 = " +
                    fmt(e0_ > 0 ? whole.translational_energy() / e0_ : 1.0, 3) + "   (lighter: faster; arrows: velocity field)";
      for (const char* ext : {".png", ".svg"}) folder_.record("snapshot_" + tag + ext);
      draw_snapshot(whole, f, folder_.path() / ("snapshot_" + tag), style);
      folder_.write("particles_" + tag + ".vtp", vtp_text(whole, &clusters, t));
      // The collection of every snapshot so far (a killed run's opens too).
      std::vector<std::pair<double, std::string>> series;
      for (std::size_t k = 0; k <= next_snapshot_ && k < scene_.snapshot_times.size(); ++k) {
        const double tk = scene_.snapshot_times[k];
        const std::string file = "particles_" + time_tag(tk) + ".vtp";
        if (fs::exists(folder_.path() / file)) series.emplace_back(tk, file);
      }
      folder_.write(kCollectionFile, pvd_text(series));
    }
  }
}

}  // namespace polydem::run
