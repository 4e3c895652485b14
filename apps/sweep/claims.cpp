#include "claims.hpp"

#include "ensemble.hpp"
#include "polydem/analysis/decay_fit.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>

namespace polydem::sweep {

namespace {

// The rules, in one place (claims_markdown prints them).
constexpr double kWeakMax = 10.0, kStrongMin = 100.0;  // gamma_N [1/s]
constexpr double kDecidedBelow = 0.02;   // an exponent is judged once the energy fell below this
constexpr double kExponentSlack = 0.1;   // reading precision of the paper's fitted lines
constexpr double kAboutSlack = 0.15;     // "about -1.2"
constexpr double kMaxwellTv = 0.1;       // total variation distance called "near-Maxwellian"
constexpr double kPeakWindow = 0.25;     // [m] a G(r) peak "at" a packing distance
constexpr double kNematicNearZero = 0.05;
constexpr double kMinPairs = 100.0;
constexpr double kMinContactFraction = 0.01;  // particles with contacts for an S(t) comparison
constexpr double kTimescaleSame = 1.25, kTimescaleDifferent = 2.0;  // "significantly" different cooling times      // connected pairs per member for a G(r) comparison

std::string fmt(const char* f, double a) {
  char b[64];
  std::snprintf(b, sizeof b, f, a);
  return b;
}
std::string pm(double v, double e) { return fmt("%.3f", v) + " ± " + fmt("%.3f", e); }

bool weak(const SceneResult& s) { return s.gamma_n <= kWeakMax; }
bool strong(const SceneResult& s) { return s.gamma_n >= kStrongMin; }
bool rectangle(const SceneResult& s) { return s.species.shape == SpeciesShape::rectangle; }
bool voronoi(const SceneResult& s) { return s.species.shape == SpeciesShape::voronoi; }
double aspect(const SceneResult& s) { return s.species.aspect; }

std::size_t column(const run::Table& t, const std::string& name) {
  for (std::size_t c = 0; c < t.columns.size(); ++c)
    if (t.columns[c] == name) return c;
  return t.columns.size();
}

// Mean and standard error over members (se from the fits' own error for one member).
struct Estimate {
  double mean = NAN, se = NAN, end = NAN;  // end: mean of the members' last values
  double tau = NAN;                        // mean fitted tau [s]
  std::size_t members = 0;
  bool ok() const { return std::isfinite(mean) && std::isfinite(se); }
};

// Each member's E (col 1) or R (col 2) fitted to y0 / (1 + t/tau)^beta over t >= t_from.
Estimate decay_exponent(const SceneResult& s, std::size_t col, double t_from) {
  std::vector<double> betas, errs, ends, taus;
  for (const run::Table& t : s.energy) {
    Series series;
    for (const auto& row : t.rows)
      if (row[0] > 0.0 && row[col] > 0.0) {
        series.t.push_back(row[0]);
        series.y.push_back(row[col]);
      }
    if (series.t.empty()) continue;
    ends.push_back(series.y.back());
    double tau = series.t.back();
    for (std::size_t k = 0; k < series.t.size(); ++k)
      if (series.y[k] < 0.5) {
        tau = series.t[k];
        break;
      }
    const DecayFit f = fit_decay(series, tau, 1.5, t_from);
    if (f.ok) {
      betas.push_back(f.beta);
      errs.push_back(f.beta_err);
      taus.push_back(f.tau);
    }
  }
  Estimate e;
  e.members = betas.size();
  if (!ends.empty()) {
    double sum = 0.0;
    for (double v : ends) sum += v;
    e.end = sum / static_cast<double>(ends.size());
  }
  if (betas.empty()) return e;
  double m = 0.0;
  for (double b : betas) m += b;
  m /= static_cast<double>(betas.size());
  e.mean = m;
  e.tau = 0.0;
  for (double t : taus) e.tau += t / static_cast<double>(taus.size());
  if (betas.size() == 1) {
    e.se = errs.front();
  } else {
    double ss = 0.0;
    for (double b : betas) ss += (b - m) * (b - m);
    e.se = std::sqrt(ss / static_cast<double>(betas.size() - 1) / static_cast<double>(betas.size()));
  }
  return e;
}

// The local power law of the ensemble mean over the last decade of time.
PowerLaw late_slope(const SceneResult& s, const char* mean_column) {
  const run::Table& t = s.ensemble_energy;
  const std::size_t c = column(t, mean_column);
  if (c == t.columns.size() || t.rows.empty()) return {};
  Series series;
  for (const auto& row : t.rows) {
    series.t.push_back(row[0]);
    series.y.push_back(row[c]);
  }
  const double end = t.rows.back()[0];
  return fit_power_law(series, 0.1 * end, end);
}

// The scene's ensemble files NAME_t*.csv, latest time last.
std::vector<fs::path> snapshots(const SceneResult& s, const std::string& prefix) {
  std::vector<fs::path> out;
  if (!fs::exists(s.dir)) return out;
  for (const auto& e : fs::directory_iterator(s.dir)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && e.path().extension() == ".csv") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}
std::string time_of(const fs::path& p) {  // "ensemble_speeds_t0100.000.csv" -> "100 s"
  const std::string n = p.stem().string();
  const auto at = n.rfind("_t");
  return at == std::string::npos ? n : fmt("%g s", std::atof(n.c_str() + at + 2));
}

std::string exponent_text(const Estimate& e, const PowerLaw& late, const char* what) {
  return "β = " + pm(e.mean, e.se) + " (" + std::to_string(e.members) + " members); local slope over the last decade " +
         fmt("%.3f", -late.exponent) + "; " + what + " at the end " + fmt("%.3g", e.end);
}

Claim judge_exponent(const std::string& claim, const SceneResult& s, const Estimate& e, const PowerLaw& late,
                     double expected, double slack, const char* what) {
  Claim c{claim, s.stem, "", "", ""};
  if (!e.ok()) {
    c.measured = "no fit";
    c.verdict = "open";
    c.why = "no member's fit converged";
    return c;
  }
  c.measured = exponent_text(e, late, what);
  const double tol = 2.0 * e.se + slack;
  const std::string rule = "|β - " + fmt("%.3g", expected) + "| <= 2 se + " + fmt("%.2g", slack) + " = " + fmt("%.3f", tol);
  if (!(e.end <= kDecidedBelow)) {
    c.verdict = "open";
    c.why = std::string(what) + " fell only to " + fmt("%.3g", e.end) + " (a verdict needs <= " +
            fmt("%g", kDecidedBelow) + ": the decay is still pre-asymptotic); rule " + rule;
    return c;
  }
  c.verdict = std::abs(e.mean - expected) <= tol ? "reproduced" : "not reproduced";
  c.why = rule + "; fit of E0/(1 + t/τ)^β per member";
  return c;
}

// P(c) at the latest snapshot against the 2D Maxwellian.
Claim maxwell_claim(const SceneResult& s) {
  Claim c{"P(c) near the 2D Maxwellian at late times", s.stem, "", "open", "no speed distributions observed"};
  const auto files = snapshots(s, "ensemble_speeds_t");
  if (files.empty()) return c;
  const run::Table t = read_csv(files.back());
  const std::size_t p = column(t, "P_mean"), m = column(t, "maxwell_2d_mean");
  if (p == t.columns.size() || m == t.columns.size() || t.rows.size() < 2) return c;
  const double dc = t.rows[1][0] - t.rows[0][0];
  const std::size_t members_col = column(t, "members");
  const double members = members_col < t.columns.size() ? t.rows.front()[members_col] : 1.0;
  const double samples = std::max(1.0, members * static_cast<double>(s.n));
  // The distance a histogram of `samples` speeds drawn from the Maxwellian
  // itself shows on average (mean absolute deviation of each bin).
  double tv = 0.0, tail_p = 0.0, tail_m = 0.0, floor = 0.0;
  for (const auto& row : t.rows) {
    tv += 0.5 * std::abs(row[p] - row[m]) * dc;
    const double q = std::clamp(row[m] * dc, 0.0, 1.0);
    floor += 0.5 * std::sqrt(2.0 * q * (1.0 - q) / (M_PI * samples));
    if (row[0] > 2.0) {
      tail_p += row[p] * dc;
      tail_m += row[m] * dc;
    }
  }
  const double tol = std::max(kMaxwellTv, 2.0 * floor);
  c.measured = "at t = " + time_of(files.back()) + ": total variation distance " + fmt("%.3f", tv) +
               " (sampling noise alone: " + fmt("%.3f", floor) + "); weight above c = 2: " + fmt("%.4f", tail_p) +
               " (Maxwellian " + fmt("%.4f", tail_m) + ")";
  c.verdict = tv <= tol ? "reproduced" : "not reproduced";
  c.why = "distance <= max(" + fmt("%g", kMaxwellTv) + ", 2 x the sampling noise) = " + fmt("%.3f", tol) +
          " (half the L1 distance of the ensemble-mean histogram from the 2D Maxwellian)";
  return c;
}

// The structure snapshot with the most connected pairs (clusters are largest then).
struct Profile {
  std::vector<double> r, g, q, n;  // n: connected pairs per member in the bin
  std::string when;
  double pairs = 0.0;
};
Profile richest_structure(const SceneResult& s) {
  Profile best;
  for (const fs::path& f : snapshots(s, "ensemble_structure_t")) {
    const run::Table t = read_csv(f);
    const std::size_t g = column(t, "G_mean"), q = column(t, "Q_mean"), n = column(t, "ordered_pairs_mean");
    if (g == t.columns.size() || q == t.columns.size() || n == t.columns.size()) continue;
    double pairs = 0.0;
    for (const auto& row : t.rows) pairs += row[n];
    if (pairs <= best.pairs) continue;
    best = {};
    best.pairs = pairs;
    best.when = time_of(f);
    for (const auto& row : t.rows) {
      best.r.push_back(row[0]);
      best.g.push_back(row[g]);
      best.q.push_back(row[q]);
      best.n.push_back(row[n]);
    }
  }
  return best;
}
// Local maxima of G above a tenth of its largest value, highest first: their radii.
std::vector<double> peaks(const Profile& p) {
  std::vector<std::pair<double, double>> found;  // height, r
  double top = 0.0;
  for (double v : p.g) top = std::max(top, v);
  for (std::size_t k = 1; k + 1 < p.g.size(); ++k)
    if (p.g[k] > p.g[k - 1] && p.g[k] >= p.g[k + 1] && p.g[k] > 0.1 * top) found.emplace_back(p.g[k], p.r[k]);
  std::sort(found.rbegin(), found.rend());
  std::vector<double> r;
  for (std::size_t k = 0; k < found.size() && k < 4; ++k) r.push_back(found[k].second);
  return r;
}
// Over the bins within `window` of r that hold connected pairs: the
// pair-weighted mean of v (NaN if there are none), and its smallest value.
// Bins without pairs report Q = 0 by convention and are no measurement: r = 1
// itself falls on a bin edge, and the bin below it is often empty (a pair
// stacked face to face is offset along its length, so its centres lie
// farther apart than 1).
double mean_near(const Profile& p, const std::vector<double>& v, double r, double window) {
  double sum = 0.0, weight = 0.0;
  for (std::size_t k = 0; k < p.r.size(); ++k)
    if (std::abs(p.r[k] - r) <= window && p.n[k] > 0.0 && std::isfinite(v[k])) {
      sum += p.n[k] * v[k];
      weight += p.n[k];
    }
  return weight > 0.0 ? sum / weight : NAN;
}
double min_near(const Profile& p, const std::vector<double>& v, double r, double window) {
  double m = INFINITY;
  for (std::size_t k = 0; k < p.r.size(); ++k)
    if (std::abs(p.r[k] - r) <= window && p.n[k] > 0.0 && std::isfinite(v[k])) m = std::min(m, v[k]);
  return m;
}

Claim g_claim(const SceneResult& s, const Profile& p) {
  const double d = aspect(s), side = 1.0, cross = 0.5 * (1.0 + d);
  Claim c{"G(r): peaks at the packing distances (parallel along long faces r = 1, perpendicular r = (1 + d)/2)",
          s.stem, "", "open", "no connected pairs in any snapshot"};
  if (p.pairs <= 0.0) return c;
  const std::vector<double> r = peaks(p);
  std::string list;
  for (double x : r) list += (list.empty() ? "" : ", ") + fmt("%.2f", x);
  auto has = [&](double at) {
    for (double x : r)
      if (std::abs(x - at) <= kPeakWindow) return true;
    return false;
  };
  c.measured = "at t = " + p.when + " (" + fmt("%.0f", p.pairs) + " ordered pairs per member): peaks at r = " + list + " m";
  const bool ok = has(side) && has(cross);
  c.verdict = p.pairs < kMinPairs ? "open" : ok ? "reproduced" : "not reproduced";
  c.why = "a peak within " + fmt("%.2f", kPeakWindow) + " m of r = 1 and of r = " + fmt("%.2f", cross) + " m among the four highest";
  return c;
}

Claim q_claim(const SceneResult& s, const Profile& p) {
  const double d = aspect(s), cross = 0.5 * (1.0 + d);
  Claim c{"Q(r): aligned at contact (Q > 0 at r = 1), perpendicular packing (Q < 0) near r = (1 + d)/2", s.stem, "",
          "open", "no connected pairs in any snapshot"};
  if (p.pairs <= 0.0) return c;
  const double q1 = mean_near(p, p.q, 1.0, kPeakWindow), qx = min_near(p, p.q, cross, kPeakWindow);
  c.measured = "at t = " + p.when + ": Q within " + fmt("%.2f", kPeakWindow) + " m of r = 1 (pair-weighted) " +
               fmt("%.2f", q1) + ", smallest Q within " + fmt("%.2f", kPeakWindow) + " m of r = " + fmt("%.2f", cross) +
               ": " + fmt("%.2f", qx);
  c.verdict = p.pairs < kMinPairs ? "open" : q1 > 0.0 && qx < 0.0 ? "reproduced" : "not reproduced";
  c.why = "Q > 0 near r = 1 and min Q < 0 near (1 + d)/2, over bins holding connected pairs";
  return c;
}

struct Nematic {
  double s = NAN, se = NAN, s_per_n = NAN;  // end of the run; s_per_n: the paper's 1/N reading
  double with_contacts = 0.0;               // fraction of the particles with contacts
  bool ok = false;
};
Nematic nematic_end(const SceneResult& s) {
  Nematic n;
  const fs::path f = s.dir / "ensemble_nematic.csv";
  if (!fs::exists(f)) return n;
  const run::Table t = read_csv(f);
  const std::size_t m = column(t, "S_mean"), e = column(t, "S_se"), fr = column(t, "fraction_with_contacts_mean");
  if (m == t.columns.size() || e == t.columns.size() || fr == t.columns.size() || t.rows.empty()) return n;
  // The mean over the last quarter of the samples (S of a few contacts is noisy).
  const std::size_t from = t.rows.size() - std::max<std::size_t>(1, t.rows.size() / 4);
  double sum = 0.0, se2 = 0.0, per_n = 0.0;
  for (std::size_t k = from; k < t.rows.size(); ++k) {
    sum += t.rows[k][m];
    se2 += t.rows[k][e] * t.rows[k][e];
    per_n += t.rows[k][m] * t.rows[k][fr];
    n.with_contacts += t.rows[k][fr];
  }
  const double k = static_cast<double>(t.rows.size() - from);
  n.s = sum / k;
  n.se = std::sqrt(se2) / k;
  n.s_per_n = per_n / k;
  n.with_contacts /= k;
  n.ok = true;
  return n;
}

}  // namespace

std::vector<Claim> evaluate_claims(const std::vector<SceneResult>& scenes) {
  std::vector<Claim> out;
  std::map<std::string, Estimate> be, br;  // per scene
  std::map<std::string, Profile> structure;  // per scene: the snapshot with most connected pairs
  for (const SceneResult& s : scenes) {
    be[s.stem] = decay_exponent(s, 1, 0.1);  // "after a short transient, t > 0.1 s"
    br[s.stem] = decay_exponent(s, 2, 1.0);  // "for t > 1 s"
    structure[s.stem] = richest_structure(s);
  }
  for (const SceneResult& s : scenes) {
    if (weak(s))
      out.push_back(judge_exponent("weak damping: E(t)/E0 = 1/(1 + t/t0)^(5/3)", s, be[s.stem], late_slope(s, "E_over_E0_mean"),
                                   5.0 / 3.0, kExponentSlack, "E/E0"));
    if (strong(s))
      out.push_back(judge_exponent("strong damping: E(t) ~ t^-1.2", s, be[s.stem], late_slope(s, "E_over_E0_mean"), 1.2,
                                   kAboutSlack, "E/E0"));
  }
  for (const SceneResult& s : scenes)
    out.push_back(judge_exponent("R(t) ~ t^-2 for every shape and damping", s, br[s.stem], late_slope(s, "R_over_R0_mean"),
                                 2.0, kAboutSlack, "R/R0"));
  for (const SceneResult& s : scenes) out.push_back(maxwell_claim(s));
  for (const SceneResult& s : scenes)
    if (strong(s) && rectangle(s) && aspect(s) >= 2.0) {
      out.push_back(g_claim(s, structure[s.stem]));
      out.push_back(q_claim(s, structure[s.stem]));
    }
  // G's peak height falls with d for weak damping.
  {
    std::vector<std::pair<double, double>> heights;  // d, max G
    std::string list;
    double fewest = INFINITY;
    for (const SceneResult& s : scenes)
      if (weak(s) && rectangle(s) && aspect(s) >= 2.0) {
        const Profile& p = structure[s.stem];
        double top = 0.0;
        for (double v : p.g) top = std::max(top, v);
        heights.emplace_back(aspect(s), top);
        fewest = std::min(fewest, p.pairs);
        list += (list.empty() ? "" : ", ") + ("d = " + fmt("%g", aspect(s)) + ": " + fmt("%.3g", top) + " (" +
                                              fmt("%.0f", p.pairs) + " pairs)");
      }
    if (heights.size() >= 2) {
      std::sort(heights.begin(), heights.end());
      bool falls = true;
      for (std::size_t k = 1; k < heights.size(); ++k) falls = falls && heights[k].second <= heights[k - 1].second;
      const bool enough = fewest >= kMinPairs;
      out.push_back({"weak damping: the G(r) peak's height decreases as d grows", "weak rectangles",
                     "largest G (ordered connected pairs per member): " + list,
                     !enough ? "open" : falls ? "reproduced" : "not reproduced",
                     "largest G(r) of the snapshot with most connected pairs, in order of d; judged with >= " +
                         fmt("%.0f", kMinPairs) + " pairs per member in every scene (weak gases form few clusters)"});
    }
  }
  // S(t): grows with d for strong damping, near 0 for weak.
  for (const bool is_strong : {true, false}) {
    std::vector<std::pair<double, Nematic>> ns;
    std::string list;
    for (const SceneResult& s : scenes)
      if ((is_strong ? strong(s) : weak(s)) && rectangle(s) && aspect(s) >= 2.0) {
        const Nematic n = nematic_end(s);
        if (!n.ok) continue;
        ns.emplace_back(aspect(s), n);
        list += (list.empty() ? "" : "; ") + ("d = " + fmt("%g", aspect(s)) + ": " + pm(n.s, n.se) + " (1/N reading " +
                                              fmt("%.3f", n.s_per_n) + ", " + fmt("%.2g", 100.0 * n.with_contacts) +
                                              "% with contacts)");
      }
    if (ns.size() < 2) continue;
    double fewest = INFINITY;
    for (const auto& [d, n] : ns) fewest = std::min(fewest, n.with_contacts);
    if (fewest < kMinContactFraction) {
      out.push_back({is_strong ? "strong damping: S(t) grows with d" : "weak damping: S(t) stays near 0",
                     is_strong ? "strong rectangles" : "weak rectangles", "S over the last quarter of the run: " + list, "open",
                     "judged once at least " + fmt("%g", 100.0 * kMinContactFraction) +
                         "% of the particles have contacts above 1e-6 m² in every scene (S of a few contacts is noise)"});
      continue;
    }
    std::sort(ns.begin(), ns.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    if (is_strong) {
      bool grows = true;
      for (std::size_t k = 1; k < ns.size(); ++k)
        grows = grows && ns[k].second.s + 2.0 * std::hypot(ns[k].second.se, ns[k - 1].second.se) >= ns[k - 1].second.s;
      const bool overall = ns.back().second.s - ns.front().second.s > 2.0 * std::hypot(ns.back().second.se, ns.front().second.se);
      out.push_back({"strong damping: S(t) grows with d", "strong rectangles", "S over the last quarter of the run: " + list,
                     grows && overall ? "reproduced" : "not reproduced",
                     "no step down by more than 2 se from one d to the next, and S(d max) - S(d min) > 2 se"});
    } else {
      bool small_ours = true, small_paper = true;
      for (const auto& [d, n] : ns) {
        small_ours = small_ours && n.s <= kNematicNearZero + 2.0 * n.se;
        small_paper = small_paper && n.s_per_n <= kNematicNearZero;
      }
      std::string verdict = small_ours && small_paper ? "reproduced"
                            : small_paper            ? "depends on reading"
                                                     : "not reproduced";
      out.push_back({"weak damping: S(t) stays near 0", "weak rectangles", "S over the last quarter of the run: " + list, verdict,
                     "S <= " + fmt("%g", kNematicNearZero) +
                         " (+ 2 se). polydem's S averages over particles with contacts; the paper's eq. 9 divides by N, "
                         "which the 1/N reading (S x fraction with contacts) follows"});
    }
  }
  // "Neither the dissipation nor the shape significantly modify ... the
  // characteristic timescales": the fitted tau of E across the scenes.
  {
    double lo = INFINITY, hi = 0.0;
    std::string list, lo_at, hi_at;
    bool mixed_damping = false, any_weak = false, any_strong = false;
    for (const SceneResult& s : scenes) {
      const Estimate& e = be[s.stem];
      if (!e.ok() || !(e.tau > 0.0)) continue;
      any_weak = any_weak || weak(s);
      any_strong = any_strong || strong(s);
      list += (list.empty() ? "" : ", ") + s.stem + " " + fmt("%.3g s", e.tau);
      if (e.tau < lo) lo = e.tau, lo_at = s.stem;
      if (e.tau > hi) hi = e.tau, hi_at = s.stem;
    }
    mixed_damping = any_weak && any_strong;
    if (hi > 0.0 && lo < hi) {
      const double ratio = hi / lo;
      out.push_back({std::string(mixed_damping ? "neither the dissipation nor the shape modifies"
                                               : "the shape does not modify") +
                         " the cooling time scale significantly",
                     "all scenes", "fitted τ of E: " + list + "; largest / smallest " + fmt("%.2f", ratio),
                     ratio <= kTimescaleSame ? "reproduced" : ratio >= kTimescaleDifferent ? "not reproduced" : "depends on reading",
                     "largest / smallest τ: <= " + fmt("%g", kTimescaleSame) + " reproduced, >= " + fmt("%g", kTimescaleDifferent) +
                         " not; between, it depends on what \"significantly\" means"});
    }
  }
  // Irregular polygons behave like rectangles (d = 2, the Voronoi cells' mean shape).
  for (const SceneResult& v : scenes) {
    if (!voronoi(v)) continue;
    const SceneResult* r = nullptr;
    for (const SceneResult& s : scenes)
      if (rectangle(s) && std::abs(aspect(s) - aspect(v)) < 1e-9 && s.gamma_n == v.gamma_n) r = &s;
    if (!r) continue;
    const Estimate &ve = be[v.stem], &re = be[r->stem], &vr = br[v.stem], &rr = br[r->stem];
    if (!ve.ok() || !re.ok() || !vr.ok() || !rr.ok()) continue;
    const double de = ve.mean - re.mean, dr = vr.mean - rr.mean;
    const double te = 2.0 * std::hypot(ve.se, re.se) + kExponentSlack, tr = 2.0 * std::hypot(vr.se, rr.se) + kExponentSlack;
    const bool same = std::abs(de) <= te && std::abs(dr) <= tr;
    out.push_back({"irregular (Voronoi) polygons behave like rectangles", v.stem + " vs " + r->stem,
                   "β_E " + pm(ve.mean, ve.se) + " vs " + pm(re.mean, re.se) + "; β_R " + pm(vr.mean, vr.se) + " vs " +
                       pm(rr.mean, rr.se),
                   same ? "reproduced" : "not reproduced",
                   "both exponents differ by <= 2 se (combined) + " + fmt("%.2g", kExponentSlack)});
  }
  return out;
}

std::string claims_markdown(const std::string& title, const std::vector<Claim>& claims) {
  std::ostringstream o;
  o << "# The paper's claims against " << title << "\n\n"
    << "| claim (Kanzaki et al. 2010) | scene | polydem | verdict | rule and remarks |\n|---|---|---|---|---|\n";
  for (const Claim& c : claims)
    o << "| " << c.claim << " | " << c.scene << " | " << c.measured << " | **" << c.verdict << "** | " << c.why << " |\n";
  o << "\nRules: weak damping is γ_N <= " << kWeakMax << " 1/s, strong >= " << kStrongMin
    << " 1/s. Exponents: each member's E/E0 (t >= 0.1 s) or R/R0 (t >= 1 s) fitted to y0/(1 + t/τ)^β by GSL, the "
       "mean and standard error over members; judged only once the ensemble fell below "
    << kDecidedBelow << " (otherwise open), within 2 se + " << kExponentSlack << " of the paper's value (" << kAboutSlack
    << " where it says \"about\" or for R). P(c): total variation distance from the 2D Maxwellian <= " << kMaxwellTv
    << " (or twice the distance sampling noise alone gives, if larger). G(r), Q(r): the snapshot with the most connected pairs (overlap area > 1e-6 m²), peaks within " << kPeakWindow
    << " m of the packing distances, judged with at least " << kMinPairs << " connected pairs per member.\n";
  return o.str();
}

std::string claims_csv(const std::vector<Claim>& claims) {
  auto q = [](const std::string& s) {
    std::string r = "\"";
    for (char ch : s) r += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    return r + "\"";
  };
  std::ostringstream o;
  o << "claim,scene,measured,verdict,why\n";
  for (const Claim& c : claims)
    o << q(c.claim) << ',' << q(c.scene) << ',' << q(c.measured) << ',' << q(c.verdict) << ',' << q(c.why) << '\n';
  return o.str();
}

}  // namespace polydem::sweep
