#pragma once
// `sph sweep SWEEP.yaml`: the runs of a sweep file as separate `sph run` processes, N at a
// time, each in its own folder; one table of outcomes, costs and errors; the charts.
#include <string>
#include <vector>

namespace sph {

struct SweepOptions {
  std::string file;
  std::string output_dir;  // default results/sweeps/NAME
  int jobs = 1;            // runs at once
  int threads = 0;         // OpenMP threads per run; 0: the cores over jobs
  bool check = false;      // exit 6 if a run's outcome or error misses its expectation
  bool write_expected = false;
  bool charts = true;
  bool quiet = false;
  bool list = false;  // print the runs and stop
};

int run_sweep(const SweepOptions& options);

}  // namespace sph
