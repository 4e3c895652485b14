// Scene files: TOML (parsed by toml11) into a Scene, strictly. An unknown
// key, a wrong type or a value out of range is an error naming the file, the
// line, the key and what is allowed; nothing is guessed. The format is
// documented in data/scenes/README.md; every key is optional and defaults
// to the Scene's default.
//
// This is the library target polydem::scene (it adds the toml11 dependency
// to polydem::polydem, which stays free of it).
#pragma once

#include "polydem/scene/scene.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace polydem {

/// Parses a scene file. Throws InvalidArgument ("FILE:LINE: message").
Scene load_scene(const std::string& path);

/// Parses scene text; `origin` names it in messages.
Scene parse_scene(const std::string& text, const std::string& origin);

/// The scene as TOML text that parse_scene reads back to the same Scene.
std::string to_toml(const Scene& scene);

/// A sweep (an ensemble study): every scene file once per seed, with
/// optional overrides applied to every scene. Format: data/sweeps/README.md.
struct Sweep {
  std::string name = "sweep";        ///< title of the sweep's figures and summary
  std::vector<std::string> scenes;   ///< scene files, relative paths resolved against the sweep file's folder
  std::vector<std::uint64_t> seeds;  ///< gas seeds; each scene runs once per seed
  std::optional<std::size_t> n;              ///< [override] particles
  std::optional<double> end_time;            ///< [override] [s]
  std::optional<double> end_energy_ratio;    ///< [override] stop once E/E0 falls below
  std::optional<double> velocity_sigma;      ///< [override] gas velocity_sigma [m/s] (another reading of the units)
  std::optional<double> gamma_n;             ///< [override] contact gamma_n [1/s] (stronger or weaker damping)
  std::optional<int> samples;                ///< [override] samples of the time series
  std::optional<Stepping> stepping;          ///< [override]
  std::optional<IntegratorKind> integrator;  ///< [override] the time-stepping scheme
  std::optional<std::optional<double>> dt;   ///< [override] [s]; an empty inner value: "auto"
  std::optional<std::vector<Observable>> observe;  ///< [override] quantities
  std::optional<std::vector<double>> times;         ///< [override] snapshot times [s]
};

/// Parses a sweep file strictly (as scene files: "FILE:LINE: message").
Sweep load_sweep(const std::string& path);

/// Member scene: the sweep's scene k (loaded), with seed and overrides; validated.
Scene sweep_member(const Sweep& sweep, std::size_t scene, std::uint64_t seed);

}  // namespace polydem
