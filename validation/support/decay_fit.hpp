// Fits of a cooling curve with GSL's nonlinear least squares
// (gsl_multifit_nlinear, trust region, finite-difference Jacobian):
// E(t) = E0 / (1 + t / tau)^beta on log E, parameters log E0, log tau and
// beta, with standard errors from the covariance scaled by the residual
// variance. Also the gnuplot log-log plot of a series and its fit.
#pragma once

#include <gsl/gsl_blas.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_vector.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

namespace polydem::validation {

struct Series {
  std::vector<double> t, y;  // time [s], energy (any unit; > 0)
};

struct DecayFit {
  double e0 = NAN, tau = NAN, beta = NAN, tau_err = NAN, beta_err = NAN;
  bool ok = false;
  double at(double t) const { return e0 / std::pow(1.0 + t / tau, beta); }
};

namespace detail {
struct FitData {
  const Series* s;
  double t_from;
};
inline int decay_residual(const gsl_vector* x, void* p, gsl_vector* f) {
  const auto* d = static_cast<const FitData*>(p);
  const double le0 = gsl_vector_get(x, 0), tau = std::exp(gsl_vector_get(x, 1)), beta = gsl_vector_get(x, 2);
  std::size_t m = 0;
  for (std::size_t k = 0; k < d->s->t.size(); ++k)
    if (d->s->t[k] >= d->t_from) gsl_vector_set(f, m++, std::log(d->s->y[k]) - (le0 - beta * std::log1p(d->s->t[k] / tau)));
  return GSL_SUCCESS;
}
}  // namespace detail

/// Fits the points with t >= t_from.
inline DecayFit fit_decay(const Series& s, double tau_guess, double beta_guess, double t_from = 0.0) {
  detail::FitData data{&s, t_from};
  std::size_t n = 0;
  double y0 = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= t_from) {
      if (n == 0) y0 = s.y[k] * std::pow(1.0 + s.t[k] / tau_guess, beta_guess);
      ++n;
    }
  DecayFit r;
  const std::size_t p = 3;
  if (n <= p + 2) return r;
  gsl_multifit_nlinear_fdf fdf;
  fdf.f = detail::decay_residual;
  fdf.df = nullptr;
  fdf.fvv = nullptr;
  fdf.n = n;
  fdf.p = p;
  fdf.params = &data;
  gsl_multifit_nlinear_parameters params = gsl_multifit_nlinear_default_parameters();
  gsl_multifit_nlinear_workspace* w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &params, n, p);
  double x0[3] = {std::log(y0), std::log(tau_guess), beta_guess};
  gsl_vector_view xv = gsl_vector_view_array(x0, p);
  gsl_multifit_nlinear_init(&xv.vector, &fdf, w);
  int info = 0;
  const int status = gsl_multifit_nlinear_driver(500, 1e-12, 1e-12, 1e-12, nullptr, nullptr, &info, w);
  gsl_matrix* J = gsl_multifit_nlinear_jac(w);
  gsl_matrix* cov = gsl_matrix_alloc(p, p);
  gsl_multifit_nlinear_covar(J, 0.0, cov);
  const gsl_vector* f = gsl_multifit_nlinear_residual(w);
  double chisq = 0.0;
  gsl_blas_ddot(f, f, &chisq);
  const double s2 = chisq / static_cast<double>(n - p);
  const gsl_vector* x = gsl_multifit_nlinear_position(w);
  r.e0 = std::exp(gsl_vector_get(x, 0));
  r.tau = std::exp(gsl_vector_get(x, 1));
  r.beta = gsl_vector_get(x, 2);
  r.tau_err = r.tau * std::sqrt(s2 * gsl_matrix_get(cov, 1, 1));
  r.beta_err = std::sqrt(s2 * gsl_matrix_get(cov, 2, 2));
  r.ok = status == GSL_SUCCESS && std::isfinite(r.beta) && std::isfinite(r.beta_err);
  gsl_matrix_free(cov);
  gsl_multifit_nlinear_free(w);
  return r;
}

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
