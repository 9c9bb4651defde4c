#pragma once
// Where a run's wall time goes, by phase of the time loop, for `sph bench` and the run
// summary: read with omp_get_wtime() a few times per step (never per particle).
#include <omp.h>

#include <string>

#include <fmt/format.h>

namespace sph {

struct PhaseTimes {
  double neighbours = 0;    // s: cell sort and neighbour lists (only on the steps that rebuild them)
  double rhs = 0;           // s: right-hand sides: pre-passes, the fluid and wall pair passes, wall forces
  double derive = 0;        // s: after each update: wall constraints, density model, equation of state
  double integration = 0;   // s: the integrator's own updates (its step less rhs and derive)
  double filter = 0;        // s: density filter passes
  double shifting = 0;      // s: particle shifting
  double step_control = 0;  // s: time-step choice, particles out of the domain, health check
  double output = 0;        // s: frames and series (run_scene only)
  long list_builds = 0;     // how many times the lists were rebuilt
};

// "neighbours 1.20 s (5.1%), rhs ..." over the phases, shares of `wall` seconds.
inline std::string describe(const PhaseTimes& t, double wall) {
  const double w = wall > 0 ? wall : 1.0;
  auto part = [&](const char* name, double sec) {
    return fmt::format("{} {:.2f} s ({:.1f}%)", name, sec, 100 * sec / w);
  };
  return fmt::format("{}, {}, {}, {}, {}, {}, {}, {}; {} list builds", part("neighbours", t.neighbours),
                     part("rhs", t.rhs), part("derive", t.derive), part("integration", t.integration),
                     part("filter", t.filter), part("shifting", t.shifting), part("step_control", t.step_control),
                     part("output", t.output), t.list_builds);
}

// Adds the time from construction to destruction to `into`, less what the phase `nested`
// (if given) gained meanwhile: a phase timed on its own inside this one (the neighbour
// search that a series sample may trigger) is not counted twice.
class PhaseTimer {
 public:
  explicit PhaseTimer(double& into, const double* nested = nullptr)
      : into_(into), nested_(nested), nested_start_(nested ? *nested : 0.0), start_(omp_get_wtime()) {}
  ~PhaseTimer() { into_ += omp_get_wtime() - start_ - (nested_ ? *nested_ - nested_start_ : 0.0); }
  PhaseTimer(const PhaseTimer&) = delete;
  PhaseTimer& operator=(const PhaseTimer&) = delete;

 private:
  double& into_;
  const double* nested_;
  double nested_start_;
  double start_;
};

}  // namespace sph
