// The log-log plot of cooling curves and their fits (gnuplot), for the
// cooling validations; the fit itself is polydem::fit_decay
// (polydem/analysis/decay_fit.hpp).
#pragma once

#include "polydem/analysis/decay_fit.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace polydem::validation {

using polydem::DecayFit;
using polydem::fit_decay;
using polydem::Series;

struct Curve {
  std::string title;
  const Series* data;
  const DecayFit* fit;  // may be null
};

/// Writes stem.csv, stem.gp and (when gnuplot runs) stem.png: the curves on
/// log-log axes (t > 0) with their fits. Returns the PNG's file name, or ""
/// when gnuplot failed.
inline std::string plot_decay(const std::string& stem, const std::string& title, const std::vector<Curve>& curves) {
  std::ofstream csv(stem + ".csv");
  csv << "curve,t_s,value,fit\n";
  for (std::size_t c = 0; c < curves.size(); ++c)
    for (std::size_t k = 0; k < curves[c].data->t.size(); ++k) {
      const double t = curves[c].data->t[k];
      csv << c << ',' << t << ',' << curves[c].data->y[k] << ',' << (curves[c].fit ? curves[c].fit->at(t) : NAN) << '\n';
    }
  csv.close();
  std::ofstream gp(stem + ".gp");
  gp << "set terminal pngcairo size 800,560\nset output '" << stem << ".png'\nset datafile separator ','\n"
     << "set logscale xy\nset xlabel 't [s]'\nset ylabel 'energy'\nset key bottom left\nset title \"" << title
     << "\" noenhanced\nplot ";
  for (std::size_t c = 0; c < curves.size(); ++c) {
    gp << (c ? ", " : "") << "'" << stem << ".csv' every ::1 using 2:($1 == " << c << " && $2 > 0 ? $3 : 1/0) with points pt 7 ps 0.4 title '"
       << curves[c].title << "'";
    if (curves[c].fit)
      gp << ", '' every ::1 using 2:($1 == " << c << " && $2 > 0 ? $4 : 1/0) with lines lw 2 title sprintf('fit: beta = %.3f', "
         << curves[c].fit->beta << ")";
  }
  gp << "\n";
  gp.close();
  const std::string cmd = "gnuplot '" + stem + ".gp' 2>/dev/null";
  if (std::system(cmd.c_str()) != 0) return "";
  const auto slash = stem.find_last_of('/');
  return (slash == std::string::npos ? stem : stem.substr(slash + 1)) + ".png";
}

}  // namespace polydem::validation
