#include "core/sweep/run_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

namespace sph::sweep {

const std::vector<double>& CsvTable::column(const std::string& name) const {
  for (std::size_t k = 0; k < columns.size(); ++k)
    if (columns[k] == name) return data[k];
  throw std::runtime_error(fmt::format("{} has no column '{}'; columns: {}", file, name, fmt::join(columns, ", ")));
}

CsvTable read_csv(const std::filesystem::path& file, bool strict) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw std::runtime_error(fmt::format("{} is a directory, not a CSV file", file.string()));
  std::ifstream in(file);
  if (!in) throw std::runtime_error(fmt::format("cannot read {}", file.string()));
  CsvTable t;
  t.file = file.string();
  std::string line;
  auto split = [](const std::string& s) {  // cells without the spaces around them
    std::vector<std::string> out;
    std::stringstream ss(s);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      const std::size_t a = cell.find_first_not_of(" \t"), b = cell.find_last_not_of(" \t");
      out.push_back(a == std::string::npos ? std::string() : cell.substr(a, b - a + 1));
    }
    if (!s.empty() && s.back() == ',') out.emplace_back();
    return out;
  };
  long line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    if (t.columns.empty()) {
      t.columns = split(line);
      t.data.resize(t.columns.size());
      continue;
    }
    const auto cells = split(line);
    for (std::size_t k = 0; k < t.columns.size(); ++k) {
      double v = RunMetrics::kNaN;
      if (k < cells.size() && !cells[k].empty()) {
        char* end = nullptr;
        v = std::strtod(cells[k].c_str(), &end);
        // strict: the whole cell a decimal number (strtod also reads "0.1abc" as 0.1 and "0x1" as 1)
        if (strict && (end == cells[k].c_str() || *end != '\0' || cells[k].find_first_of("xXpP") != std::string::npos))
          throw std::runtime_error(fmt::format("{}:{}: '{}' in column '{}' is not a number", file.string(), line_no,
                                               cells[k], t.columns[k]));
        if (end == cells[k].c_str()) v = RunMetrics::kNaN;
      }
      t.data[k].push_back(v);
    }
  }
  if (t.columns.empty()) throw std::runtime_error(fmt::format("{} has no header line", file.string()));
  return t;
}

namespace {

// Linear interpolation of y(x) at `at`, x ascending; NaN outside [x.front(), x.back()].
double interp(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty() || at < x.front() || at > x.back()) return RunMetrics::kNaN;
  const auto it = std::lower_bound(x.begin(), x.end(), at);
  const std::size_t i = static_cast<std::size_t>(it - x.begin());
  if (i == 0) return y[0];
  const double w = (at - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + w * (y[i] - y[i - 1]);
}

// Mean over the samples in (t_i - window, t_i]: a sensor's averaging.
std::vector<double> trailing_mean(const std::vector<double>& t, const std::vector<double>& p, double window) {
  std::vector<double> out(p.size());
  double sum = 0;
  std::size_t lo = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    sum += p[i];
    while (t[lo] <= t[i] - window) sum -= p[lo++];
    out[i] = sum / static_cast<double>(i - lo + 1);
  }
  return out;
}

// A data set's times (s) and values.
struct Data {
  std::vector<double> t, value;
};
Data read_data(const DataColumns& d) {
  const CsvTable table = read_csv(d.file);
  Data out{table.column(d.t_column), table.column(d.value_column)};
  for (double& t : out.t) t /= d.time_scale;
  return out;
}

}  // namespace

RunMetrics measure_run(const Metrics& m, const std::filesystem::path& series_csv) {
  RunMetrics r;
  const CsvTable s = read_csv(series_csv);
  const auto& t = s.column("t");
  auto in_range = [&](double time) { return time >= m.t_min && time <= m.t_max; };
  {
    const auto& dev = s.column("max_density_deviation");
    double mx = 0;
    for (std::size_t i = 0; i < dev.size(); ++i)
      if (in_range(t[i]) && std::isfinite(dev[i])) mx = std::max(mx, dev[i]);
    r.max_density_deviation = dev.empty() ? RunMetrics::kNaN : mx;
  }
  if (m.front) {
    const FrontMetric& f = *m.front;
    const Data d = read_data(f.data);
    const auto& xs = s.column(f.series_column);
    double sum = 0;
    for (std::size_t i = 0; i < d.t.size(); ++i) {
      const double time = d.t[i], x_exp = d.value[i] * f.length;
      const double x_sph = interp(t, xs, time) - f.origin;
      if (!in_range(time) || !std::isfinite(x_sph) || !(x_exp > 0)) continue;
      sum += std::pow((x_sph - x_exp) / x_exp, 2);
      ++r.front_points;
    }
    if (r.front_points > 0) r.front_error = 100 * std::sqrt(sum / r.front_points);
  }
  if (!m.probe.empty()) {
    std::vector<double> p = s.column("p_" + m.probe);
    if (m.pressure) {
      const PressureMetric& pm = *m.pressure;
      const Data d = read_data(pm.data);
      std::vector<double> dry0 = p;  // a probe with no fluid in its support reads NaN: a dry wall, p = 0
      for (double& v : dry0)
        if (!std::isfinite(v)) v = 0;
      const std::vector<double> filtered = trailing_mean(t, dry0, pm.filter);
      double sum = 0, peak = 0;
      for (std::size_t i = 0; i < d.t.size(); ++i) {
        const double time = d.t[i], p_exp = d.value[i] * pm.scale;
        const double p_sph = interp(t, filtered, time);
        if (!in_range(time) || !std::isfinite(p_sph) || !std::isfinite(p_exp)) continue;
        sum += (p_sph - p_exp) * (p_sph - p_exp);
        peak = std::max(peak, std::abs(p_exp));
        ++r.pressure_points;
      }
      if (r.pressure_points > 0 && peak > 0) r.pressure_error = 100 * std::sqrt(sum / r.pressure_points) / peak;
    }
    // Noise: the wet samples' rms distance from their centred mean over noise_window.
    double sum = 0;
    int n = 0;
    std::size_t lo = 0, hi = 0;
    double wsum = 0;
    int wn = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      while (hi < p.size() && t[hi] <= t[i] + 0.5 * m.noise_window) {
        if (std::isfinite(p[hi])) wsum += p[hi], ++wn;
        ++hi;
      }
      while (t[lo] < t[i] - 0.5 * m.noise_window) {
        if (std::isfinite(p[lo])) wsum -= p[lo], --wn;
        ++lo;
      }
      if (!std::isfinite(p[i]) || wn < 3 || !in_range(t[i])) continue;
      const double dev = p[i] - wsum / wn;
      sum += dev * dev;
      ++n;
    }
    if (n > 0) r.pressure_noise = std::sqrt(sum / n);
  }
  return r;
}

}  // namespace sph::sweep
