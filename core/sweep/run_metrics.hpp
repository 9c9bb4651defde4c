#pragma once
// What a sweep measures in each run, from its series.csv: errors against experimental
// data, the pressure noise of a probe and the largest density deviation (docs/sweeps.md).
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "core/sweep/sweep_file.hpp"

namespace sph::sweep {

// A CSV file: `#` lines skipped, the first other line the header, numbers column by
// column (empty or unreadable cells NaN).
struct CsvTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> data;  // data[column][row]
  // The column named `name`; throws std::runtime_error naming the file and the columns it has.
  const std::vector<double>& column(const std::string& name) const;
  std::string file;
};
// strict: every cell must be a decimal number (a motion series; series.csv may hold nan).
CsvTable read_csv(const std::filesystem::path& file, bool strict = false);

struct RunMetrics {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double front_error = kNaN;     // %, rms of (x_sph - x_exp) / x_exp over the data's times
  int front_points = 0;          // data points it is taken over (those the run reached)
  double pressure_error = kNaN;  // %, rms of (p_sph - p_exp) over the data's times / the data's peak
  int pressure_points = 0;
  double pressure_noise = kNaN;         // Pa, rms of the probe's p around its centred mean over noise_window
  double max_density_deviation = kNaN;  // max |rho/rho0 - 1| over the series' rows
};

// The metrics of one run's series.csv (errors only over data times the run reached).
RunMetrics measure_run(const Metrics& m, const std::filesystem::path& series_csv);

}  // namespace sph::sweep
