// CoolingRun's end: summary.txt (what ran, how fast, the fitted
// exponents), the series' files and the gnuplot pictures.
#include "cooling_run.hpp"
#include "run_detail.hpp"

#include <gsl/gsl_fit.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace polydem::run {

namespace detail {

// Least squares of log y on log t over [t0, t1] (GSL), with the slope's
// standard error from the residuals.
PowerLaw fit_power_law(const Table& t, std::size_t column, double t0, double t1) {
  std::vector<double> x, y;
  for (const auto& r : t.rows)
    if (r[0] >= t0 && r[0] <= t1 && r[0] > 0.0 && r[column] > 0.0) {
      x.push_back(std::log(r[0]));
      y.push_back(std::log(r[column]));
    }
  PowerLaw p;
  p.points = static_cast<int>(x.size());
  if (x.size() < 3) return p;
  double c0, c1, cov00, cov01, cov11, sumsq;
  gsl_fit_linear(x.data(), 1, y.data(), 1, x.size(), &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
  p.exponent = c1;
  p.error = std::sqrt(cov11);
  p.prefactor = std::exp(c0);
  return p;
}

std::string fmt(double v, int prec) {
  std::ostringstream o;
  o.precision(prec);
  o << v;
  return o.str();
}

}  // namespace detail

using namespace detail;

std::string CoolingRun::summary() const {
  const System& whole = gas_->last();
  std::ostringstream o;
  const double n = static_cast<double>(whole.total_particles());  // over ranks, the view may not be gathered yet
  const double wall = wall_seconds();
  const double end = energy_.rows.empty() ? 0.0 : energy_.rows.back()[0];
  const PowerLaw fe = fit_power_law(energy_, 1, 0.1 * end, end), fr = fit_power_law(energy_, 2, 0.1 * end, end);
  o << "polydem-run: " << files::printable(scene_.name) << "\n"
    << "  " << whole.total_particles() << " particles, box " << fmt(whole.params().box.size.x()) << " x "
    << fmt(whole.params().box.size.y()) << " m ("
    << (whole.params().box.kind == BoundaryKind::walls ? "walls" : "periodic") << "), "
    << (scene_.start.empty() ? "area fraction " + fmt(scene_.area_fraction, 6) + ", seed " + std::to_string(scene_.seed)
                             : "started from the state in " + std::string(kStartFile))
    << "\n"
    << "  dt = " << fmt(whole.params().dt) << " s, " << gas_->steps() << " steps, t = " << fmt(end)
    << " s after a warm-up of " << fmt(t_offset_) << " s\n"
    << "  wall time " << fmt(wall) << " s (" << fmt(n * static_cast<double>(gas_->steps()) / std::max(wall, 1e-9), 3)
    << " particle-steps/s, " << fmt(end / std::max(wall, 1e-9), 3) << " simulated s per wall s, "
    << (scene_.stepping == Stepping::activity ? "activity-aware stepping, " : "brute force, ")
    << scene_.threads << " thread(s)"
    << (gas_->ranks() > 1 ? " on each of " + std::to_string(gas_->ranks()) + " MPI ranks" : std::string())
    << (resumed_ ? ", resumed " + std::to_string(resumed_) + " time(s)" : "") << ")\n";
  {
    // Which polydem started and resumed it (provenance.txt).
    std::ifstream in(folder_.path() / kProvenanceFile);
    for (std::string line; std::getline(in, line);) o << "  " << line << "\n";
  }
  if (scene_.stepping == Stepping::activity) {
    const ActivityStats& a = whole.activity_stats();
    o << "  activity-aware: " << fmt(100.0 * a.awake_steps / std::max(1.0, n * static_cast<double>(gas_->steps())), 3)
      << "% of the particle-steps integrated, " << a.skipped_steps << " idle steps passed over, " << a.wakes
      << " wake-ups, " << a.late_wakes << " late\n";
  }
  if (!energy_.rows.empty()) {
    const auto& last = energy_.rows.back();
    o << "  at the end: E/E0 = " << fmt(last[1]) << ", R/R0 = " << fmt(last[2]) << ", R/E = " << fmt(last[5]) << ", "
      << fmt(last[7]) << " collisions per particle\n";
    o << "  fitted over the last decade [" << fmt(0.1 * end) << ", " << fmt(end) << "] s: E ~ t^(" << fmt(fe.exponent)
      << " +- " << fmt(fe.error, 2) << "), R ~ t^(" << fmt(fr.exponent) << " +- " << fmt(fr.error, 2) << ")  ("
      << fe.points << " samples; paper: E -5/3 weak, about -1.2 strong damping; R -2)\n";
    // How the exponent drifts: a crossover (to t^-1, say) shows as local
    // exponents that change from one half-decade to the next.
    std::ostringstream local;
    int windows = 0;
    for (int k = 0; k < 4; ++k) {
      const double hi = end * std::pow(10.0, -0.5 * k), lo = hi / std::sqrt(10.0);
      const PowerLaw w = fit_power_law(energy_, 1, lo, hi);
      if (w.points < 3) break;
      local << (windows++ ? ", " : "") << "[" << fmt(lo, 3) << ", " << fmt(hi, 3) << "] s " << fmt(w.exponent, 3) << " +- "
            << fmt(w.error, 1);
    }
    if (windows > 0) o << "  E's exponent by half-decade, latest first: " << local.str() << "\n";
  }
  if (!decade_t_.empty()) {
    o << "  first sample with E/E0 <= ";
    for (std::size_t k = 0; k < decade_t_.size(); ++k)
      o << (k ? ", " : "") << "1e-" << k + 1 << " at t = " << fmt(decade_t_[k]) << " s (" << fmt(decade_wall_[k], 3)
        << " s of wall time)";
    o << "\n";
  }
  if (!clusters_.rows.empty()) {
    const auto& c = clusters_.rows.back();
    o << "  clusters at the end: " << c[1] << " of 2 or more, largest " << c[2] << ", " << fmt(100.0 * c[4], 3)
      << "% of the particles in clusters\n";
  }
  if (!nematic_.rows.empty()) o << "  S (nematic order at contact) at the end: " << fmt(nematic_.rows.back()[1]) << "\n";
  if (scene_.trajectory_frames > 0 && trajectory_)
    o << "  trajectory.gsd: " << trajectory_->frames() << " frame(s) of " << scene_.trajectory_frames + 1
      << " asked for, " << fmt(static_cast<double>(trajectory_->mark().file_size) * 1e-6, 3)
      << " MB (HOOMD-blue's GSD: OVITO, gsd.hoomd, freud)\n";
  if (!movie_note_.empty()) o << "  " << kMovieName << ".mp4 not made: " << movie_note_ << "\n";
  if (done_ && next_snapshot_ < scene_.snapshot_times.size())
    o << "  stopped at E/E0 < " << scene_.end_energy_ratio << " before " << scene_.snapshot_times.size() - next_snapshot_
      << " snapshot time(s)\n";
  if (!missing_.empty()) {
    o << "  INCOMPLETE: " << missing_.size() << " output(s) could not be written:\n";
    for (const std::string& m : missing_) o << "    " << m << "\n";
  }
  return o.str();
}

void CoolingRun::finish() {
  folder_.write("energy.csv", energy_.to_csv());
  if (scene_.observes(Observable::clusters)) folder_.write("clusters.csv", clusters_.to_csv());
  if (scene_.observes(Observable::nematic)) folder_.write("nematic.csv", nematic_.to_csv());
  missing_.clear();
  auto plot = [&](const std::string& file, const std::string& script) {
    const std::string why = folder_.plot(file, script);
    if (!why.empty()) missing_.push_back(file + ".png: " + why);
  };
  const double end = energy_.rows.empty() ? 1.0 : energy_.rows.back()[0];
  const PowerLaw fe = fit_power_law(energy_, 1, 0.1 * end, end), fr = fit_power_law(energy_, 2, 0.1 * end, end);
  const std::string name = files::gnuplot_string(scene_.name);
  const std::string title = "set title " + name + " noenhanced\n";
  const std::string csv = "set datafile separator ','\n";
  {
    std::ostringstream g;
    g << csv << title << "set logscale xy\nset format y '10^{%L}'\nset xlabel 't [s]'\nset ylabel 'energy / initial'\n"
      << "set key bottom left\nset samples 200\nt0 = " << 0.1 * end << "\nT = " << end << "\n";
    auto line = [&](const char* name, const PowerLaw& f) {
      if (std::isfinite(f.exponent)) g << name << "(x) = x >= t0 ? " << f.prefactor << " * x**(" << f.exponent << ") : 1/0\n";
      else g << name << "(x) = 1/0\n";
    };
    line("fe", fe);
    line("fr", fr);
    g
      << "plot 'energy.csv' every ::2 using 1:2 with linespoints pt 7 ps 0.5 title 'E/E_0 (translation)', "
      << "'' every ::2 using 1:3 with linespoints pt 5 ps 0.5 title 'R/R_0 (rotation)', "
      << "fe(x) lw 2 lc rgb 'black' title 'fit t^{" << fmt(fe.exponent, 3) << "}', "
      << "fr(x) lw 2 dt 2 lc rgb 'black' title 'fit t^{" << fmt(fr.exponent, 3) << "}'\n";
    plot("energy", g.str());
  }
  std::vector<std::string> tags;
  for (std::size_t k = 0; k < next_snapshot_; ++k) tags.push_back(time_tag(scene_.snapshot_times[k]));
  if (scene_.observes(Observable::speeds) && !tags.empty()) {
    std::ostringstream g;
    g << csv << title << "set xlabel 'c = v / <v>'\nset ylabel 'P(c)'\nset key top right\nset multiplot\n"
      << "plot ";
    for (const std::string& t : tags) g << "'speeds_" << t << ".csv' every ::1 using 1:2 with linespoints pt 7 ps 0.5 title '" << t << "', ";
    g << "(pi/2)*x*exp(-pi*x*x/4) lw 2 lc rgb 'black' title '2D Maxwellian'\n"
      << "set origin 0.45,0.35\nset size 0.5,0.45\nset logscale y\nset xrange [1.5:4]\nunset title\nunset key\nset xlabel ''\nset ylabel ''\nplot ";
    for (const std::string& t : tags) g << "'speeds_" << t << ".csv' every ::1 using 1:($2 > 0 ? $2 : 1/0) with points pt 7 ps 0.5, ";
    g << "(pi/2)*x*exp(-pi*x*x/4) lw 2 lc rgb 'black'\nunset multiplot\n";
    plot("speeds", g.str());
  }
  if (scene_.observes(Observable::structure) && !tags.empty()) {
    std::ostringstream g;
    g << csv << "set multiplot layout 2,1 title " << name << " noenhanced\nset xlabel 'r [m]'\nset ylabel 'G(r)'\nplot ";
    for (const std::string& t : tags) g << "'structure_" << t << ".csv' every ::1 using 1:2 with lines title '" << t << "', ";
    g << "\nset ylabel 'Q(r)'\nset yrange [-1.05:1.05]\nplot ";
    for (const std::string& t : tags) g << "'structure_" << t << ".csv' every ::1 using 1:($4 > 0 ? $3 : 1/0) with linespoints pt 7 ps 0.3 title '" << t << "', ";
    g << "\nunset multiplot\n";
    plot("structure", g.str());
  }
  if (scene_.observes(Observable::nematic)) {
    std::ostringstream g;
    g << csv << title << "set logscale x\nset xlabel 't [s]'\nset ylabel 'S(t)'\nset yrange [-0.1:1.05]\n"
      << "plot 'nematic.csv' every ::2 using 1:2 with linespoints pt 7 ps 0.5 title 'S (nematic order at contact)', "
      << "'' every ::2 using 1:3 with lines title 'fraction of particles in contact'\n";
    plot("nematic", g.str());
  }
  if (scene_.observes(Observable::clusters)) {
    std::ostringstream g;
    g << csv << title << "set logscale x\nset xlabel 't [s]'\nset ylabel 'particles'\nset y2label 'fraction in clusters'\nset y2tics\nset ytics nomirror\n"
      << "plot 'clusters.csv' every ::2 using 1:3 with linespoints pt 7 ps 0.5 title 'largest cluster', "
      << "'' every ::2 using 1:2 with linespoints pt 5 ps 0.5 title 'clusters of 2 or more', "
      << "'' every ::2 using 1:5 axes x1y2 with lines title 'fraction in clusters'\n";
    plot("clusters", g.str());
  }
  movie_note_.clear();
  if (scene_.observes(Observable::snapshots) && tags.size() >= 2) {
    std::vector<std::string> pngs;
    for (const std::string& t : tags) pngs.push_back("snapshot_" + t + ".png");
    const std::string why = folder_.movie(kMovieName, pngs, 0.5);
    if (why.rfind("ffmpeg is not installed", 0) == 0) movie_note_ = why;
    else if (!why.empty()) missing_.push_back(std::string(kMovieName) + ".mp4: " + why);
  }
  // The summary marks a finished run; it names what could not be written.
  folder_.write("summary.txt", summary());
  folder_.set_state(missing_.empty() ? "finished" : "incomplete");
  for (const char* name : {kCheckpoint, kCheckpointPrev, kCheckpointNext, "stopped.txt"}) folder_.remove(name);
  folder_.drop_replaced();
}

}  // namespace polydem::run
