// polydem-restitution: restitution tables for chosen damping values.
//
// For every damping gamma_N, impact speed and impact configuration it runs
// one collision of two bodies (or, for "random", a sample of them) and
// reports: normal and tangential restitution, the kinetic energy ratio
// E_T/E_T0 (translation + rotation, as the paper's fig. 1b; in the lab frame,
// where the two bodies meet at +-v/2, and in the centre-of-mass frame, which
// differs for bodies of unequal mass), the collision
// time, steps per collision, the largest overlap depth relative to the
// smaller body's size, and the outcome (rebound, captured, missed). Random
// configurations give mean, standard deviation and the 2.5-97.5% interval.
// With --curve it also writes E_T(t)/E_T0 through one face-on collision per
// gamma (fig. 1b) as CSV and, when gnuplot is installed, as PNG.
//
// Units: SI. Defaults: the `paper` preset (area law, k_n = 400 N/m^2,
// k_t = 0.1 k_n x 1 m, gamma_T = gamma_N / 3, mu = 0.25, calibrated areal
// density), two 1 x 5 rectangles, 1 m/s, Gear PC5 at dt = 1e-6 s.
// Numbers are printed to 10 decimals and written to CSV and Markdown with 17
// significant digits (every bit). Exit codes: 0 done, 1 a file could not be
// written, 2 bad input, 3 the table was written but the --curve plot not.
#include "polydem/core/build_info.hpp"
#include "polydem/core/error.hpp"
#include "polydem/core/text.hpp"
#include "polydem/geometry/shapes.hpp"
#include "polydem/geometry/voronoi.hpp"
#include "polydem/simulation/impact.hpp"
#include "polydem/simulation/presets.hpp"

#include <CLI/CLI.hpp>

#include "../common/cli_checks.hpp"
#include "../common/files.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using namespace polydem;

namespace {

// "rect:D" (1 x D rectangle), "disc:R", "ngon:N:R", "voronoi:A[:seed]",
// with the scene file's ranges.
Shape parse_shape(const std::string& option, const std::string& text) {
  const std::string forms = "rect:D (D 1 to 100), disc:R (R 1e-3 to 1000 m), ngon:N:R (N 3 to 32), voronoi:A[:seed] (A 0 to < 1)";
  std::vector<std::string> f;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ':');) f.push_back(item);
  auto num = [&](std::size_t k, double lo, double hi, const char* what) {
    if (k >= f.size()) throw InvalidArgument(option + ": shape '" + printable(text) + "': missing a number; expected " + forms);
    bool ok = false;
    const double v = cli::parse_finite(f[k], ok);
    if (!ok)
      throw InvalidArgument(option + ": shape '" + printable(text) + "': '" + printable(f[k]) +
                            "' is not a finite number (expected " + forms + ")");
    if (!(v >= lo && v <= hi))
      throw InvalidArgument(option + ": shape '" + printable(text) + "': " + what + " = " + format_number(v) +
                            " is out of range; allowed: " + format_number(lo) + " to " + format_number(hi));
    return v;
  };
  auto whole = [&](std::size_t k, double lo, double hi, const char* what) {
    const double v = num(k, lo, hi, what);
    if (v != std::floor(v))
      throw InvalidArgument(option + ": shape '" + printable(text) + "': " + what + " = " + format_number(v) +
                            " must be a whole number");
    return v;
  };
  if (f.empty()) throw InvalidArgument(option + ": empty shape; expected " + forms);
  if (f[0] == "rect" && f.size() == 2) return paper_rectangle(num(1, 1.0, 100.0, "D"));
  if (f[0] == "disc" && f.size() == 2) return Disc(num(1, 1e-3, 1e3, "R"));
  if (f[0] == "ngon" && f.size() == 3)
    return regular_polygon(static_cast<int>(whole(1, 3, 32, "N")), num(2, 1e-3, 1e3, "R"));
  if (f[0] == "voronoi" && (f.size() == 2 || f.size() == 3)) {
    VoronoiParams vp;
    vp.irregularity = num(1, 0.0, 0.999, "A");
    vp.seed = f.size() == 3 ? static_cast<std::uint64_t>(whole(2, 0.0, 9007199254740992.0, "seed")) : 1;
    return voronoi_polygons(vp)[0];
  }
  throw InvalidArgument(option + ": shape '" + printable(text) + "' is not one of " + forms);
}

// One collision; a dt the library refuses as unstable is the user's --dt.
ImpactResult impact(const ImpactSetup& s) {
  try {
    return simulate_impact(s);
  } catch (const InvalidArgument& e) {
    if (std::string(e.what()).find("stability limit") != std::string::npos) throw InvalidArgument(std::string("--dt: ") + e.what());
    throw;
  }
}

// A collision the guards stopped: reported beside the row.
void check_stopped(const ImpactResult& r, const std::string& what) {
  if (r.outcome != ImpactOutcome::stopped) return;
  std::fprintf(stderr, "polydem-restitution: %s stopped: %s\n", what.c_str(), r.diagnostic.c_str());
}

IntegratorKind parse_integrator(const std::string& s) {
  if (const auto kind = integrator_named(s)) return *kind;
  throw InvalidArgument("--integrator: '" + printable(s) + "' is not one of gear, verlet, euler");
}

struct Config {
  std::string name;
  double angle_a, angle_b, offset_x;  // b above a, moving down along -y
  bool align_vertices = false;        // shift b so that its lowest vertex is over a's highest
};


// The named configurations: b falls onto a along -y.
Config named(const std::string& name) {
  if (name == "face-long") return {name, 0.0, 0.0, 0.0};             // long faces meet
  if (name == "face-short") return {name, M_PI / 2, M_PI / 2, 0.0};  // short faces meet
  if (name == "vertex-face") return {name, 0.0, M_PI / 4, 0.0};      // b's corner into a's long face
  if (name == "vertex-vertex") return {name, M_PI / 4, M_PI / 4, 0.0, true};
  throw InvalidArgument("--config: configuration '" + printable(name) +
                        "' is not one of face-long, face-short, vertex-face, vertex-vertex, random");
}

double g_time_limit = 0.5;  // set from --time-limit

ImpactSetup make_setup(const Shape& a, const Shape& b, double density, const ContactModel& model,
                       IntegratorKind integ, double dt, double speed, const Config& c) {
  ImpactSetup s;
  s.params.contact = model;
  s.params.integrator = integ;
  s.params.dt = dt;
  s.params.guards.interval = 0;
  s.shape_a = a;
  s.shape_b = b;
  s.density = density;
  const double gap = 1e-3 * speed * 1e-1 + 1e-6;  // about 100 steps of free flight at most
  s.pose_a = Pose(0, 0, c.angle_a);
  // b's lowest point just above a's highest (and over it, for vertex on vertex).
  const Vec2 top_a = support_point(a, Rot::from_angle(c.angle_a), Vec2(0, 1));
  const Vec2 bottom_b = support_point(b, Rot::from_angle(c.angle_b), Vec2(0, -1));
  const double x = c.align_vertices ? top_a.x() - bottom_b.x() : c.offset_x;
  s.pose_b = Pose(x, top_a.y() - bottom_b.y() + gap, c.angle_b);
  s.velocity_a = Vec2(0, 0.5 * speed);
  s.velocity_b = Vec2(0, -0.5 * speed);
  s.time_limit = g_time_limit;
  return s;
}

struct Row {
  double gamma, speed;
  std::string config, outcome;
  double e_n, e_t, energy, duration, steps, depth_rel;
  double e_sd = NAN, e_lo = NAN, e_hi = NAN, en_sd = NAN, en_lo = NAN, en_hi = NAN;
  double energy_cm = NAN;  // the energy ratio in the centre-of-mass frame
};

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(pos);
  return k + 1 < v.size() ? v[k] + (pos - k) * (v[k + 1] - v[k]) : v.back();
}

std::string approx(double v) { return format_significant(v, 3); }

// Numbers in tables: enough digits to read a 1e-9 agreement (text), and
// every bit (CSV, Markdown).
// Every digit; an undefined value (e_t of an impact without tangential
// velocity, the spread of a configuration drawn once) is an empty field.
std::string exact(double v) { return std::isfinite(v) ? format_significant(v, 17) : std::string(); }
// A Markdown cell: every digit, "-" where undefined.
std::string md_cell(double v) { return std::isfinite(v) ? exact(v) : std::string("-"); }
// A column of the text table: 10 decimals, "-" where undefined.
std::string decimals(double v) {
  if (!std::isfinite(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.10f", v);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"polydem-restitution: restitution tables for two-body collisions (SI units)"};
  app.set_version_flag("--version", polydem::build_line());
  std::string shape_a = "rect:5", shape_b = "rect:5", integrator = "gear", csv, md, curve;
  std::vector<double> gammas{1, 10, 100, 1000}, speeds{1.0};
  std::vector<std::string> configs{"face-long", "face-short", "vertex-face", "vertex-vertex"};
  double density = paper::areal_density(), k_n = paper::k_n, kt_ratio = paper::kt_over_kn,
         gamma_ratio = paper::gamma_ratio, mu = paper::mu, dt = paper::dt;
  int samples = 50;
  std::uint64_t seed = 1;
  app.add_option("--shape-a", shape_a, "rect:D | disc:R | ngon:N:R | voronoi:A[:seed]")->capture_default_str();
  app.add_option("--shape-b", shape_b, "as --shape-a")->capture_default_str();
  app.add_option("--density", density, "areal density [kg/m^2] (default: the paper preset)")->check(cli::positive);
  app.add_option("--kn", k_n, "normal stiffness per overlap area [N/m^2]")->check(cli::positive)->capture_default_str();
  app.add_option("--kt-ratio", kt_ratio, "k_t / k_n, times 1 m")->check(cli::non_negative)->capture_default_str();
  app.add_option("--gamma-ratio", gamma_ratio, "gamma_N / gamma_T")->check(cli::positive)->capture_default_str();
  app.add_option("--mu", mu, "Coulomb friction coefficient")->check(cli::non_negative)->capture_default_str();
  app.add_option("--gamma", gammas, "normal damping rates gamma_N [1/s]")->delimiter(',')->check(cli::non_negative);
  app.add_option("--speed", speeds, "relative impact speeds [m/s]")->delimiter(',')->check(cli::positive);
  app.add_option("--config", configs, "face-long, face-short, vertex-face, vertex-vertex, random")->delimiter(',');
  app.add_option("--samples", samples, "collisions per random configuration")->check(CLI::Range(2, 100000));
  app.add_option("--seed", seed, "random seed for the random configuration");
  app.add_option("--integrator", integrator, "gear, verlet or euler")->capture_default_str();
  app.add_option("--dt", dt, "time step [s] (refused above the stability limit)")->check(cli::positive)->capture_default_str();
  app.add_option("--time-limit", g_time_limit, "a contact still open after this long is reported captured [s]")
      ->check(cli::positive)->capture_default_str();
  app.add_option("--csv", csv, "also write the table as CSV to this file");
  app.add_option("--md", md, "also write the table as Markdown to this file");
  std::string thresholds;
  app.add_option("--thresholds", thresholds,
                 "find, per speed and named configuration, the damping gamma_N above which the pair is captured (no "
                 "rebound) by bisection, and write that table to FILE.csv (also printed)");
  app.add_option("--curve", curve, "write E_T(t)/E_T0 through a face-on collision per gamma to FILE.csv (+ FILE.png)");
  if (const std::string bad = cli::empty_list_item(argc, argv, {"--gamma", "--speed", "--config"}); !bad.empty()) {
    std::fprintf(stderr, "polydem-restitution: %s\n", bad.c_str());
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help and --version: 0; a bad command line is bad input: 2
  }

  try {
    // Ranges with physical sense (the scene file's, where it has them).
    auto within = [](const std::string& option, double v, double lo, double hi, const std::string& unit) {
      if (!(v >= lo && v <= hi))
        throw InvalidArgument(option + " " + format_number(v) + " is out of range; allowed: " + format_number(lo) + " to " +
                              format_number(hi) + unit);
    };
    within("--density", density, 1e-6, 1e9, " kg/m^2");
    within("--kn", k_n, 1e-6, 1e12, " N/m^2");
    within("--kt-ratio", kt_ratio, 0.0, 1e3, "");
    within("--gamma-ratio", gamma_ratio, 1e-3, 1e3, "");
    within("--mu", mu, 0.0, 100.0, "");
    within("--time-limit", g_time_limit, 1e-9, 1e3, " s");
    for (double g : gammas) within("--gamma", g, 0.0, 1e9, " 1/s");
    for (double v : speeds) within("--speed", v, 1e-6, 1e3, " m/s");
    // Every collision is integrated step by step up to --time-limit.
    if (g_time_limit / dt > 1e8)
      throw InvalidArgument("--dt " + format_number(dt) + " s with --time-limit " + format_number(g_time_limit) + " s is " +
                            approx(g_time_limit / dt) + " steps per collision; allowed: at most 1e8: raise --dt "
                            "or lower --time-limit");
    for (const auto& [option, path] : {std::pair<const char*, std::string>{"--csv", csv}, {"--md", md},
                                       {"--thresholds", thresholds}, {"--curve", curve}})
      if (!path.empty() && (std::filesystem::is_directory(path) || path.back() == '/'))
        throw InvalidArgument(std::string(option) + " '" + printable(path) + "' is a folder; give a file name");
    {
      // Two outputs in one file: the second would replace the first.
      std::vector<std::pair<std::string, std::filesystem::path>> outputs;
      auto add = [&](const std::string& option, const std::string& path) {
        if (path.empty()) return;
        std::error_code ec;
        const std::filesystem::path p = std::filesystem::weakly_canonical(std::filesystem::absolute(path), ec);
        for (const auto& [other, q] : outputs)
          if (!ec && p == q)
            throw InvalidArgument(other + " and " + option + " name the same file '" + printable(p.string()) +
                                  "'; give each output its own file");
        outputs.emplace_back(option, p);
      };
      add("--csv", csv);
      add("--md", md);
      if (!thresholds.empty()) add("--thresholds (its .csv)", thresholds + ".csv");
      if (!curve.empty()) {
        add("--curve (its .csv)", curve + ".csv");
        add("--curve (its .png)", curve + ".png");
        add("--curve (its .gp)", curve + ".gp");
      }
    }
    const Shape a = parse_shape("--shape-a", shape_a), b = parse_shape("--shape-b", shape_b);
    const IntegratorKind integ = parse_integrator(integrator);
    const double size = std::min(a.bounding_radius(), b.bounding_radius());
    std::vector<Row> rows;
    for (double g : gammas) {
      ContactModel model = paper::contact_model(g);
      std::get<AreaLaw::Params>(model.normal).k_n = k_n;
      model.cundall_strack()->k_t = kt_ratio * k_n * 1.0;
      model.cundall_strack()->gamma_t = g / gamma_ratio;
      model.cundall_strack()->mu = mu;
      for (double v : speeds)
        for (const std::string& cname : configs) {
          if (cname != "random") {
            const ImpactResult r = impact(make_setup(a, b, density, model, integ, dt, v, named(cname)));
            check_stopped(r, cname);
            rows.push_back({g, v, cname, to_string(r.outcome), r.e_n, r.e_t, r.energy_ratio, r.duration,
                            static_cast<double>(r.steps_in_contact), r.max_depth / size});
            rows.back().energy_cm = r.energy_ratio_cm;
            continue;
          }
          std::mt19937_64 rng(seed);
          auto u = [&] { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
          std::vector<double> en, er, ecm, et, du, st, de;  // e_t only where defined
          int captured = 0, stopped = 0;
          for (int k = 0; k < samples; ++k) {
            const double ra = a.bounding_radius(), rb = b.bounding_radius();
            Config c{"random", 2 * M_PI * u(), 2 * M_PI * u(), (2 * u() - 1) * 0.9 * (ra + rb)};
            const ImpactResult r = impact(make_setup(a, b, density, model, integ, dt, v, c));
            check_stopped(r, "random sample " + std::to_string(k));
            stopped += r.outcome == ImpactOutcome::stopped;  // a guard's stop says nothing of restitution
            if (r.outcome == ImpactOutcome::missed || r.outcome == ImpactOutcome::stopped) continue;
            captured += r.outcome == ImpactOutcome::captured;
            en.push_back(r.e_n);
            er.push_back(r.energy_ratio);
            ecm.push_back(r.energy_ratio_cm);
            if (std::isfinite(r.e_t)) et.push_back(r.e_t);
            du.push_back(r.duration);
            st.push_back(static_cast<double>(r.steps_in_contact));
            de.push_back(r.max_depth / size);
          }
          if (en.size() < 2) throw InvalidArgument("random configuration: fewer than 2 of the samples made contact");
          auto mean = [](const std::vector<double>& x) { double s = 0; for (double y : x) s += y; return s / x.size(); };
          auto sd = [&](const std::vector<double>& x) {
            const double m = mean(x);
            double s = 0;
            for (double y : x) s += (y - m) * (y - m);
            return std::sqrt(s / (x.size() - 1));
          };
          Row row{g, v, "random",
                  std::to_string(en.size()) + " hits, " + std::to_string(captured) + " captured" +
                      (stopped ? ", " + std::to_string(stopped) + " stopped by the guards (left out)" : ""),
                  mean(en), et.empty() ? NAN : mean(et), mean(er), mean(du), mean(st), *std::max_element(de.begin(), de.end())};
          row.energy_cm = mean(ecm);
          row.e_sd = sd(er);
          row.e_lo = quantile(er, 0.025);
          row.e_hi = quantile(er, 0.975);
          row.en_sd = sd(en);
          row.en_lo = quantile(en, 0.025);
          row.en_hi = quantile(en, 0.975);
          rows.push_back(row);
        }
    }
    // Aligned text, CSV, Markdown.
    std::ostringstream text, csvs, mds;
    char line[512];
    std::snprintf(line, sizeof line, "%10s %7s %-14s %12s %12s %12s %12s %11s %8s %10s  %s\n", "gamma_N", "v [m/s]",
                  "configuration", "e_n", "e_t", "E_T/E_T0", "(cm frame)", "t_c [s]", "steps", "depth/r", "outcome");
    text << line;
    csvs << "gamma_n_per_s,speed_m_per_s,configuration,e_n,e_t,energy_ratio,collision_time_s,steps,depth_over_radius,"
            "outcome,energy_ratio_sd,energy_ratio_p2.5,energy_ratio_p97.5,e_n_sd,e_n_p2.5,e_n_p97.5,energy_ratio_cm\n";
    mds << "| gamma_N [1/s] | v [m/s] | configuration | e_n | e_t | E_T/E_T0 | E_T/E_T0 (cm frame) | t_c [s] | steps | depth/r | outcome |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Row& r : rows) {
      std::snprintf(line, sizeof line, "%10g %7g %-14s %12s %12s %12s %12s %11.5e %8.0f %10.3e  %s\n", r.gamma, r.speed,
                    r.config.c_str(), decimals(r.e_n).c_str(), decimals(r.e_t).c_str(), decimals(r.energy).c_str(),
                    decimals(r.energy_cm).c_str(), r.duration, r.steps, r.depth_rel, r.outcome.c_str());
      text << line;
      if (std::isfinite(r.e_sd)) {
        std::snprintf(line, sizeof line, "%10s %7s %-14s   e_n sd %.4f, 95%% [%.4f, %.4f]; E_T/E_T0 sd %.4f, 95%% [%.4f, %.4f]\n",
                      "", "", "", r.en_sd, r.en_lo, r.en_hi, r.e_sd, r.e_lo, r.e_hi);
        text << line;
      }
      csvs << exact(r.gamma) << ',' << exact(r.speed) << ',' << r.config << ',' << exact(r.e_n) << ',' << exact(r.e_t) << ','
           << exact(r.energy) << ',' << exact(r.duration) << ',' << exact(r.steps) << ',' << exact(r.depth_rel) << ",\""
           << r.outcome << "\"," << exact(r.e_sd) << ',' << exact(r.e_lo) << ',' << exact(r.e_hi) << ',' << exact(r.en_sd)
           << ',' << exact(r.en_lo) << ',' << exact(r.en_hi) << ',' << exact(r.energy_cm) << '\n';
      mds << "| " << md_cell(r.gamma) << " | " << md_cell(r.speed) << " | " << r.config << " | " << md_cell(r.e_n) << " | "
          << md_cell(r.e_t) << " | " << md_cell(r.energy) << " | " << md_cell(r.energy_cm) << " | " << md_cell(r.duration)
          << " | " << md_cell(r.steps) << " | " << md_cell(r.depth_rel) << " | " << r.outcome << " |\n";
    }
    std::fputs(text.str().c_str(), stdout);
    if (!csv.empty()) files::write_atomically(csv, csvs.str());
    if (!md.empty()) files::write_atomically(md, mds.str());

    if (!thresholds.empty()) {
      // The capture threshold: bisection in log gamma between a rebound and a
      // capture, to 0.1% (about 12 impacts per bracket). A contact whose
      // restoring force vanishes faster than the damping (vertex contacts,
      // F ~ depth^2) creeps without end above it.
      std::ostringstream tx, tc;
      tc << "speed_m_per_s,configuration,gamma_threshold_per_s,bracket_low,bracket_high\n";
      std::snprintf(line, sizeof line, "\n%7s %-14s %16s  %s\n", "v [m/s]", "configuration", "gamma* [1/s]", "capture above gamma*");
      tx << line;
      auto captured_at = [&](double g, double v, const std::string& cname) {
        ContactModel model = paper::contact_model(g);
        std::get<AreaLaw::Params>(model.normal).k_n = k_n;
        model.cundall_strack()->k_t = kt_ratio * k_n * 1.0;
        model.cundall_strack()->gamma_t = g / gamma_ratio;
        model.cundall_strack()->mu = mu;
        const ImpactResult r = impact(make_setup(a, b, density, model, integ, dt, v, named(cname)));
        check_stopped(r, cname + " threshold search");
        return r.outcome == ImpactOutcome::captured;
      };
      for (double v : speeds)
        for (const std::string& cname : configs) {
          if (cname == "random") continue;
          // The upper end: the largest damping this dt can integrate (the
          // guards stop strongly overdamped contacts well below the formal
          // stability limit of about 0.5 / gamma).
          const double top = std::min(1e7, 0.01 / dt);
          double lo = 1e-2, hi = top;
          std::string note;
          if (captured_at(lo, v, cname)) {
            note = "captured even at gamma = 0.01 1/s";
            hi = lo;
          } else if (!captured_at(hi, v, cname)) {
            note = "rebounds up to gamma = " + format_number(top) + " 1/s (the largest this dt allows)";
            lo = hi;
          } else {
            while (hi / lo > 1.001) {
              const double mid = std::sqrt(lo * hi);
              (captured_at(mid, v, cname) ? hi : lo) = mid;
            }
          }
          const double gstar = std::sqrt(lo * hi);
          std::snprintf(line, sizeof line, "%7g %-14s %16.5g  %s\n", v, cname.c_str(), gstar,
                        note.empty() ? "yes" : note.c_str());
          tx << line;
          tc << exact(v) << ',' << cname << ',' << exact(note.empty() ? gstar : NAN) << ',' << exact(lo) << ',' << exact(hi) << '\n';
        }
      std::fputs(tx.str().c_str(), stdout);
      files::write_atomically(thresholds + ".csv", tc.str());
    }

    if (!curve.empty()) {
      std::ostringstream c;
      c << "gamma_n_per_s,time_since_contact_s,energy_ratio\n";
      for (double g : gammas) {
        ContactModel model = paper::contact_model(g);
        std::get<AreaLaw::Params>(model.normal).k_n = k_n;
        ImpactSetup s = make_setup(a, b, density, model, integ, dt, speeds.front(), named("face-long"));
        s.record_energy = true;
        const ImpactResult r = impact(s);
        for (std::size_t k = 0; k < r.trace_time.size(); ++k) c << g << ',' << r.trace_time[k] << ',' << r.trace_energy[k] << '\n';
        c << "\n\n";  // gnuplot data blocks
      }
      files::write_atomically(curve + ".csv", c.str());
      // The plot: gnuplot started in the curve's folder with the file names
      // relative to it (no shell; every name quoted for gnuplot).
      const std::filesystem::path where(curve);
      const std::filesystem::path dir = where.has_parent_path() ? where.parent_path() : std::filesystem::path(".");
      const std::string stem = where.filename().string();
      std::ostringstream gp;
      gp << "set datafile separator ','\nset xlabel 't - t_0 [s]'\nset ylabel 'E_T / E_{T0}'\nset title "
         << files::gnuplot_string("Energy through one face-on collision at " + format_number(speeds.front()) +
                                  " m/s (paper fig. 1b)")
         << "\nset key bottom left\nplot ";
      for (std::size_t k = 0; k < gammas.size(); ++k)
        gp << (k ? ", " : "") << files::gnuplot_string(stem + ".csv") << " index " << k
           << " every ::1 using 2:3 with lines lw 2 title 'gamma_N = " << format_number(gammas[k]) << " 1/s'";
      gp << "\n";
      const std::string why = files::plot(dir, stem, gp.str());
      if (!why.empty()) {
        std::fprintf(stderr, "polydem-restitution: %s.png not written: %s (%s.csv is)\n", printable(curve).c_str(),
                     why.c_str(), printable(curve).c_str());
        return 3;
      }
    }
  } catch (const InvalidArgument& e) {
    std::fprintf(stderr, "polydem-restitution: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "polydem-restitution: %s\n", e.what());
    return 1;
  }
  return 0;
}
