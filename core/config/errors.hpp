#pragma once
// Error types that `sph` turns into a message and an exit code.
#include <stdexcept>
#include <string>
#include <vector>

namespace sph {

// Exit codes, distinct so scripts and sweeps can tell input errors from run failures.
enum ExitCode : int {
  kExitOk = 0,
  kExitUsage = 1,           // command-line misuse (CLI11)
  kExitSceneError = 2,      // the scene file is wrong: nothing was run
  kExitRuntimeFailure = 3,  // the simulation failed while running; work so far is kept
  kExitIoError = 4,         // output could not be written
  kExitInterrupted = 5,     // stopped by SIGINT or SIGTERM after writing a checkpoint: `sph run --resume DIR`
  kExitCheckFailed = 6,     // `sph sweep --check`: a run's outcome or error missed its expectation
};

// One problem in a scene, located in its file.
struct SceneIssue {
  std::string file;  // scene file, or "--set" for a command-line override
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;    // 1-based; 0 when unknown
  std::string path;  // key path, e.g. physics.viscosity.alpha
  std::string message;

  std::string format() const;
};

// A scene that cannot be run. Carries every problem found, not just the first.
class SceneError : public std::runtime_error {
 public:
  explicit SceneError(std::vector<SceneIssue> issues);
  const std::vector<SceneIssue>& issues() const { return issues_; }

 private:
  std::vector<SceneIssue> issues_;
};

// The simulation cannot go on (NaN, lost particles, ...). Output written so far is kept.
// `cause` is one word a sweep can tabulate: nan, density_bound, through_walls,
// out_of_domain, dt_collapse, or other (docs/reliability.md).
class RuntimeFailure : public std::runtime_error {
 public:
  explicit RuntimeFailure(const std::string& message) : RuntimeFailure("other", message) {}
  RuntimeFailure(std::string cause, const std::string& message)
      : std::runtime_error(message), cause_(std::move(cause)) {}
  const std::string& cause() const { return cause_; }

 private:
  std::string cause_;
};

// Output that cannot be written (disk full, folder removed, permissions): exit 4.
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace sph
