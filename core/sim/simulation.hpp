#pragma once
// A run: builds the particles and the plugins from a Scene, then the time loop
//   dt = time_step(state); sort neighbours; integrator.step(state, dt, rhs);
//   t += dt; particle shifting; filters; remove particles that left the domain; observers.
#include <array>
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/io/run_summary.hpp"
#include "core/physics/slots.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/phase_times.hpp"
#include "core/sim/state.hpp"
#include "plugins/diffusion/density_diffusion.hpp"
#include "plugins/tensile/tensile_correction.hpp"
#include "plugins/viscosity/viscosity.hpp"

namespace sph {

namespace io {
class ByteWriter;
class ByteReader;
}  // namespace io

// The plugins of one run, built once from the scene.
template <int D>
struct Model {
  Kernel<D> kernel;
  Viscosity viscosity;
  DensityDiffusion diffusion;
  TensileCorrection tensile;
  KernelCorrection correction;
  XsphSettings xsph;
  RiemannSettings riemann;
  std::shared_ptr<EquationOfState> eos;
  std::shared_ptr<DensityModel<D>> density;
  EnergySettings energy;
  std::shared_ptr<BoundaryModel<D>> boundary;
  std::shared_ptr<DensityFilter<D>> filter;
  std::shared_ptr<ParticleShifting<D>> shifting;
  std::shared_ptr<WallFriction<D>> friction;
  std::shared_ptr<Integrator<D>> integrator;
  std::shared_ptr<TimeStepControl<D>> time_step;
};

// Global measurements of the current state (series.csv columns).
struct Measurements {
  double kinetic = 0;                // J (2D: J per m of width)
  double potential = 0;              // J, relative to z = 0
  double thermal = 0;                // J: sum m e over fluid (0 without energy: thermal)
  double max_speed = 0;              // m/s
  double front = 0;                  // m: largest x of fluid less than front_band above the floor's wall surface
  double front_joined = 0;           // m: the front of the fluid joined to the back wall (measurements.front_gap)
  double column_height = 0;          // m: highest fluid within column_band of the back wall, above the floor surface
  double mean_p_fluid = 0;           // Pa, over fluid particles
  double mean_p_all = 0;             // Pa, over fluid and wall particles (the thesis' definition)
  double max_density_deviation = 0;  // max |rho/rho0 - 1| over fluid
};

template <int D>
class Simulation final : private Stepper<D> {
 public:
  explicit Simulation(const Scene& scene);

  // One step of the time loop (no output). Throws RuntimeFailure if the state breaks.
  void advance();
  // Steps until t >= t_end (or the scene's max_steps), no output.
  void run_until(double t_end);

  // For tests and tools (tests/test_golden.cpp): the derivatives of the current state,
  // as a step evaluates them: neighbour lists (and periodic halo) rebuilt unless they still
  // hold for the current positions, derive() (wall constraints, equation of state), one rhs(), halo dropped.
  // Fills p, c, p_rho2, dvdt, drdt, drhodt of fluid and walls; t, step and dt unchanged.
  // The sets come back sorted by cell: match particles by id.
  void evaluate_derivatives();
  // For tests and tools: the density filter applied once to the current state, whatever
  // its period, as the end of a step applies it (neighbour lists rebuilt, derive(),
  // filter, derive(), halo dropped). Sorted by cell, as above.
  void apply_density_filter();
  // For tests and tools: the particle shifting applied once to the current state with the
  // current dt, as the end of a step applies it (neighbour lists rebuilt, derive(), shift,
  // derive(), halo dropped). Sorted by cell, as above.
  void apply_shifting();

  // Checkpoints (docs/reliability.md). A checkpoint is taken only where the neighbour
  // lists were just rebuilt: a restored run rebuilds them first, and from the same
  // (already cell-sorted) particles gets the same lists, so it goes on to the same bits.
  // at_list_rebuild rebuilds them where the next step would (or always, with force: a
  // rebuild the uninterrupted run makes too, the checkpoint times being simulated times)
  // and says whether they are fresh now.
  bool at_list_rebuild(bool force);
  // Everything the coming steps read: both particle sets (every field, extra ones by
  // name), the removed particles, the clock, dt and its criterion.
  void save_state(io::ByteWriter& out) const;
  // The state save_state wrote, into a Simulation built from the same scene; throws
  // std::runtime_error if it does not fit it.
  void restore_state(io::ByteReader& in);

  Measurements measure() const;
  // The smallest distance between two particles (fluid-fluid or fluid-wall) in the current
  // neighbour lists, m; infinity with no pair. The run prints it before step 0.
  double min_spacing() const;
  // The scene's pressure probes (Pa, NaN where no fluid is within the support), water-level
  // gauges (m) and wall forces (N; 2D: N per m of width), in the order the scene lists
  // them. Rebuilds the neighbour lists when they no longer hold (as the next step would),
  // so sampling does not change the run; nothing is done for a scene with none.
  struct Samples {
    std::vector<double> probe_p;
    std::vector<double> gauge_h;  // water levels, m (core/measure/water_level.hpp)
    std::vector<std::array<double, 3>> force;
  };
  Samples sample();
  // Positions of the free-surface fluid particles (core/measure/free_surface.hpp).
  VecArray<D> free_surface();
  // SPH interpolation of pressure at x over fluid neighbours with Shepard normalisation;
  // NaN if no fluid particle is within the support.
  double pressure_at(const Vec<D>& x) const;

  State<D>& state() { return s_; }
  const State<D>& state() const { return s_; }
  const Model<D>& model() const { return model_; }
  const Scene& scene() const { return scene_; }
  const std::string& last_dt_criterion() const { return dt_criterion_; }
  // Wall time by phase since construction (the output phase is run_scene's to add).
  PhaseTimes& times() { return times_; }
  const PhaseTimes& times() const { return times_; }
  double last_dt() const { return dt_; }

 private:
  void rhs(State<D>& s) override;
  void derive(State<D>& s) override;
  void sort_neighbours();  // also builds the periodic halo
  bool lists_still_hold(double step_skin) const;
  void drop_halo();  // end of step: halo copies dropped, positions wrapped into the period
  void remove_lost_particles();
  void check_health() const;                 // NaN or Inf, density bound (scene health)
  void check_time_step() const;              // dt collapse
  void move_solids(double t, bool in_step);  // moving solids' particles to their place at t
  void move_floating(double dt);             // floating bodies over the coming step

  Scene scene_;
  Model<D> model_;
  State<D> s_;
  double support_ = 0;
  std::vector<char> moving_;            // per scene solid: whether it moves
  std::vector<int> floating_of_solid_;  // per scene solid: its index in State::floating, or -1
  double dt_ = 0, first_dt_ = 0;        // s
  // Neighbour lists kept over several steps (sort_neighbours): the positions of both sets
  // when they were built; empty while the lists are rebuilt every step (periodic axes,
  // shifting) or after particles were removed.
  VecArray<D> fluid_r_built_, wall_r_built_;
  // lists_still_hold's scratch: the bounding box of the displacements since the build per block of 2^D
  // cells (D values per block, single precision rounded outwards).
  mutable std::vector<float> block_lo_, block_hi_;
  PhaseTimes times_;
  std::string dt_criterion_;
};

struct RunOptions {
  std::filesystem::path output_dir;  // empty: the scene's output.directory
  bool progress = true;              // progress line on the terminal
  // Go on from the newest valid checkpoint in output_dir (sph run --resume DIR), whose
  // scene.resolved.yaml is `scene`; the results so far are kept and continued.
  bool resume = false;
};

// Runs a scene with all output (frames, series, summary, log). Returns the exit code.
int run_scene(const Scene& scene, const RunOptions& options);

}  // namespace sph
