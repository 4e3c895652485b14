// What the parts of CoolingRun share (cooling_run.cpp: the run loop;
// checkpoint.cpp: the checkpoint format, resume and status; sampling.cpp:
// the time series and the snapshots; summary.cpp: summary.txt and the
// plots at the end). Not for use outside apps/run.
#pragma once

#include "output_files.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace polydem::run::detail {

// "PDMRUN03" (little-endian): 02 added the decade times, 03 the header
// (contents' length and checksum, scene hash, run id). Earlier formats are
// recognised and refused by name.
inline constexpr std::uint64_t kRunMagic = 0x33304e5552'4d44'50ull;
inline constexpr std::uint64_t kRunMagicV2 = 0x32304e5552'4d44'50ull;
inline constexpr std::uint64_t kRunMagicV1 = 0x31304e5552'4d44'50ull;
inline constexpr const char* kCheckpoint = "checkpoint.bin";
inline constexpr const char* kCheckpointPrev = "checkpoint.prev.bin";
inline constexpr const char* kCheckpointNext = "checkpoint.next";

/// A power law fitted to a series: y = prefactor t^exponent.
struct PowerLaw {
  double exponent = NAN, error = NAN, prefactor = NAN;  // y = prefactor t^exponent
  int points = 0;
};

// Least squares of log y on log t over [t0, t1] (GSL), with the slope's
// standard error from the residuals.
PowerLaw fit_power_law(const Table& t, std::size_t column, double t0, double t1);

/// A number as the summary and the pictures print it (`prec` digits).
std::string fmt(double v, int prec = 4);

}  // namespace polydem::run::detail
