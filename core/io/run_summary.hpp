#pragma once
// The machine-readable summary of a run (summary.json), with provenance.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace sph::io {

struct RunSummary {
  std::string scene_file, scene_name, scene_hash;  // hash: FNV-1a 64 of the resolved scene
  std::string status = "running";                  // completed | failed | interrupted | running
  std::string message;                             // what failed and how to cure it, if anything did
  std::string failure_cause;                       // one word (RuntimeFailure::cause), "" unless failed
  int exit_code = 0;
  int dimension = 2;
  double end_time = 0, t = 0;  // s
  long steps = 0;
  std::size_t fluid_particles = 0, wall_particles = 0, particles_out = 0;
  double wall_seconds = 0;
  double particle_steps_per_second = 0;
  int threads = 1;
  std::size_t bytes_per_particle = 0;
  std::vector<std::pair<std::string, std::string>> notes;  // extra key: value lines (filter counts, ...)

  std::string to_json() const;
};

// Build provenance compiled into the binary.
std::string git_commit();
std::string compiler();
std::string compile_flags();

std::string fnv1a_hex(const std::string& text);

}  // namespace sph::io
