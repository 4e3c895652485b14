// Work-precision studies of the restitution validations: error of e against
// wall time per collision for each integrator over a sweep of steps per
// collision, the observed order of convergence, and the diagram (CSV +
// gnuplot PNG). Shared by the face-on and the vertex validations.
#pragma once

#include "support/report.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace polydem::validation {

/// One integrator's sweep: steps per collision and the relative errors.
/// The order is the least-squares slope of log error against log steps
/// over the points above `round_off` (errors below it measure nothing).
class OrderFit {
 public:
  explicit OrderFit(double round_off = 1e-10) : round_off_(round_off) {}
  void add(double steps, double error) {
    if (error > round_off_) {
      lx_.push_back(std::log(steps));
      ly_.push_back(std::log(error));
    }
  }
  std::size_t points() const { return lx_.size(); }
  double order() const {
    if (lx_.size() < 2) return NAN;
    const double k = static_cast<double>(lx_.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t q = 0; q < lx_.size(); ++q) {
      sx += lx_[q];
      sy += ly_[q];
      sxx += lx_[q] * lx_[q];
      sxy += lx_[q] * ly_[q];
    }
    return -(k * sxy - sx * sy) / (k * sxx - sx * sx);
  }
  /// Judged once three points lie above round-off.
  bool judged() const { return lx_.size() >= 3; }
  /// The order for a table cell, saying when round-off leaves too few points.
  std::string shown(bool last) const {
    std::string s = lx_.size() >= 2 ? fmt("%.2f", order()) : "-";
    if (last && !judged()) s += " (" + std::to_string(lx_.size()) + " points above " + fmt("%g", round_off_) + ")";
    return s;
  }

 private:
  double round_off_;
  std::vector<double> lx_, ly_;
};

/// The cheapest run (least wall time) whose error is within a target.
class Cheapest {
 public:
  explicit Cheapest(double target) : target(target) {}
  void offer(double error, double wall_seconds, const std::string& name) {
    if (error <= target && wall_seconds < wall) {
      wall = wall_seconds;
      who = name;
    }
  }
  std::string said() const { return who.empty() ? "none of these steps" : who + fmt(" (%.3f ms)", 1e3 * wall); }

 private:
  double target;
  double wall = INFINITY;
  std::string who;
};

/// The diagram's data: rows (panel, integrator, steps, error, wall [ms]),
/// written as STEM.csv, drawn as STEM.png with one panel per value of the
/// first column and one curve per integrator.
class WorkPrecisionPlot {
 public:
  explicit WorkPrecisionPlot(std::string stem) : stem_(std::move(stem)) {
    if (!stem_.empty()) {
      csv_.open(stem_ + ".csv");
      csv_ << "panel,integrator,steps_per_collision,e_rel_error,wall_ms\n";
    }
  }
  bool enabled() const { return csv_.is_open(); }
  void add(const std::string& panel, const std::string& integrator, double steps, double error, double wall_ms) {
    if (csv_.is_open()) csv_ << panel << ',' << integrator << ',' << steps << ',' << error << ',' << wall_ms << '\n';
  }
  /// Draws STEM.png (gnuplot); true when it was drawn.
  bool draw(const std::string& title, const std::vector<std::string>& panels, const std::vector<std::string>& panel_titles,
            const std::vector<std::string>& integrators) {
    if (!csv_.is_open()) return false;
    csv_.close();
    std::ofstream gp(stem_ + ".gp");
    gp << "set terminal pngcairo size " << 500 * panels.size() << ",460\nset output '" << stem_
       << ".png'\nset datafile separator ','\n"
       << "set multiplot layout 1," << panels.size() << " title '" << title << "' noenhanced\n"
       << "set logscale xy\nset format y '10^{%L}'\nset xlabel 'wall time per collision [ms]'\n"
       << "set ylabel 'relative error of e'\nset key bottom left\n";
    for (std::size_t p = 0; p < panels.size(); ++p) {
      gp << "set title '" << panel_titles[p] << "' noenhanced\nplot ";
      for (std::size_t k = 0; k < integrators.size(); ++k)
        gp << (k ? ", " : "") << "'" << stem_ << ".csv' every ::1 using (strcol(1) eq '" << panels[p]
           << "' && strcol(2) eq '" << integrators[k] << "' ? $5 : 1/0):4 with linespoints pt 7 title '"
           << integrators[k] << "' noenhanced";
      gp << "\n";
    }
    gp << "unset multiplot\n";
    gp.close();
    return std::system(("gnuplot '" + stem_ + ".gp' 2>/dev/null").c_str()) == 0;
  }
  std::string png_name() const { return (stem_ + ".png").substr(stem_.find_last_of('/') + 1); }

 private:
  std::string stem_;
  std::ofstream csv_;
};

}  // namespace polydem::validation
