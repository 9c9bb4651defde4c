#pragma once
// A sweep file (docs/sweeps.md): a base scene plus axes of overrides, expanded into the
// list of runs `sph sweep` makes, with what to measure in each and what to expect.
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/registry/registry.hpp"

namespace sph::sweep {

// What a run must end as: one of `outcomes`, each completed, failed (with a cause, empty:
// any cause) or invalid (the scene checks refuse the combination). Written
// "failed:through_walls|completed": either. Alternatives are for runs near a threshold
// (a leak of 11 particles against a bound of 10), whose side a CPU's rounding may change.
struct Expect {
  struct Outcome {
    std::string outcome, cause;
  };
  std::vector<Outcome> outcomes{{"completed", ""}};
  long long max_particles_out = -1;  // at most this many particles out (lost); -1: any
  bool accepts(const std::string& outcome, const std::string& cause) const {
    for (const auto& o : outcomes)
      if (o.outcome == outcome && (o.cause.empty() || o.cause == cause)) return true;
    return false;
  }
  std::string text() const {
    std::string t;
    for (const auto& o : outcomes) t += (t.empty() ? "" : "|") + o.outcome + (o.cause.empty() ? "" : ":" + o.cause);
    return t;
  }
};

// One run of the sweep.
struct Combination {
  std::string name;   // folder under runs/, unique in the sweep
  std::string group;  // the group it came from
  std::filesystem::path base;
  // What this combination chooses, as (key, value) for the table's columns: the axes'
  // keys and the slot of an each_plugin entry.
  std::vector<std::pair<std::string, std::string>> choices;
  std::vector<std::string> sets;  // every --set override, in order (sweep, group, choices)
  std::optional<Expect> expect;
};

// Experimental data: a CSV file's time and value columns, its time t_data = t * time_scale.
struct DataColumns {
  std::filesystem::path file;
  std::string t_column, value_column;
  double time_scale = 1;  // 1/s
};

// Front position against a data set: x_data = value * length (m from `origin`).
struct FrontMetric {
  DataColumns data{{}, "T", "Z"};
  double length = 1, origin = 0;
  std::string series_column = "front_joined";
};

// Probe pressure against a data set: p_data = value * scale (Pa); the simulated signal
// averaged over the past `filter` s, as a sensor does.
struct PressureMetric {
  DataColumns data{{}, "tstar", "median"};
  double scale = 1;
  double filter = 1e-3;  // s
};

struct Metrics {
  std::optional<FrontMetric> front;
  std::optional<PressureMetric> pressure;
  std::string probe;           // the probe whose pressure is compared and whose noise is measured
  double noise_window = 0.01;  // s, width of the centred mean the noise is measured around
  double t_min = 0;            // s: data before this time is left out (all metrics)
  double t_max = std::numeric_limits<double>::infinity();  // s: and after this
};

// A stability map: runs of `group` (empty: all) on a grid of two choice keys, one panel per
// value of a third.
struct StabilityMap {
  std::string x, y, panels, group;
};

// The pictures.
struct Charts {
  std::vector<StabilityMap> maps;
  std::string error = "front";  // the error on the accuracy chart: front or pressure
};

// Tolerance of the committed errors: a run passes if error <= expected (1 + relative) + absolute.
struct Tolerance {
  double relative = 0.1;
  double absolute = 0.5;  // percentage points
};

struct SweepFile {
  std::filesystem::path file;
  std::string name;
  std::vector<Combination> runs;
  Metrics metrics;
  Charts charts;
  std::filesystem::path expected_errors;  // committed errors (CSV), empty: none
  Tolerance tolerance;
};

// Reads and expands a sweep file. Paths in it are relative to its folder. Throws
// SceneError naming the file, line, key and what is allowed.
SweepFile load_sweep(const std::filesystem::path& file, const Registry& registry = builtin_registry());

// Same, from YAML text; `file` names it in messages and is what relative paths start from
// (the fuzzer, tests).
SweepFile load_sweep_text(const std::string& text, const std::filesystem::path& file,
                          const Registry& registry = builtin_registry());

}  // namespace sph::sweep
