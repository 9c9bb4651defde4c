#pragma once
// Interfaces of the slots whose plugins act on whole particle sets. Each call is one
// virtual dispatch per loop over the particles, never per particle or per pair. The
// per-pair slots (kernel, viscosity) are closed variants visited once per pair loop:
// plugins/kernels/kernel.hpp and plugins/viscosity/viscosity.hpp.
#include <string>
#include <vector>

#include "core/sim/state.hpp"
#include "plugins/kernels/kernel.hpp"

namespace sph {

// Pressure and sound speed from density.
class EquationOfState {
 public:
  virtual ~EquationOfState() = default;
  // p[i], c[i] from rho[i] for every i.
  virtual void apply(const std::vector<double>& rho, std::vector<double>& p, std::vector<double>& c) const = 0;
  // Equations of state of rho and the specific internal energy e (J/kg): uses_energy().
  virtual bool uses_energy() const { return false; }
  virtual double initial_energy() const { return 0.0; }  // J/kg
  virtual void apply(const std::vector<double>& rho, const std::vector<double>&, std::vector<double>& p,
                     std::vector<double>& c) const {
    apply(rho, p, c);
  }
  virtual double pressure(double rho) const = 0;
  // Inverse of pressure(): the density that gives pressure p (hydrostatic start).
  virtual double density(double p) const = 0;
};

// How the fluid density follows the flow (plugins/density): `update` runs after every
// update of the positions (Stepper::derive), before the equation of state.
template <int D>
class DensityModel {
 public:
  virtual ~DensityModel() = default;
  virtual bool summation() const = 0;  // true: the density is a kernel sum, drho/dt is unused
  virtual void update(State<D>& s, const Kernel<D>& kernel) = 0;
};

// A correction of the fluid density applied every `every()` steps after the step.
template <int D>
class DensityFilter {
 public:
  virtual ~DensityFilter() = default;
  virtual long every() const = 0;  // 0: never
  virtual void apply(State<D>& s, const Kernel<D>& kernel) = 0;
  virtual std::string report() const { return ""; }  // summary line for the run log
};

// Particle shifting after each step (plugins/shifting): moves fluid particles
// [0, owned) to a more uniform distribution; positions only, no field is corrected.
// `dt` is the step just taken. The neighbour lists of that step are still valid.
template <int D>
class ParticleShifting {
 public:
  virtual ~ParticleShifting() = default;
  virtual bool active() const = 0;  // false: apply() does nothing (no pass, no array)
  virtual void apply(State<D>& s, const Kernel<D>& kernel, double dt) = 0;
  virtual std::string report() const { return ""; }  // summary line for the run log
};

// Wall treatment (plugins/boundary). Walls act on the fluid either as particles in the
// pair loops with their own density and pressure (DBC, mDBC), or only by a force of their
// own (repulsive walls), in which case the pair lists hold no walls at all (so no
// correction or filter sums over them) and `add_wall_forces` runs after the fluid pass.
template <int D>
class BoundaryModel {
 public:
  virtual ~BoundaryModel() = default;
  // Whether wall densities evolve by continuity in the step now being taken (s.step is the
  // count of completed steps); when false the wall density rate is zero for the whole step.
  virtual bool walls_evolve_density(const State<D>& s) const = 0;
  // Whether they do in any step: neighbour lists, kept over several steps, then always
  // include the wall -> fluid lists that a later step of the same lists may need.
  virtual bool walls_may_evolve_density() const { return false; }
  // After every integrator update, before the equation of state: wall density constraints.
  virtual void after_update(State<D>& s, const Kernel<D>& kernel) const = 0;
  virtual bool walls_in_pairs() const { return true; }
  // Whether the model reads the wall geometry (State::wall_surface: normals, distances).
  virtual bool uses_wall_geometry() const { return false; }
  // Repulsive walls: adds the wall force per unit mass to the fluid's dvdt over
  // s.fluid_repulsive and raises s.max_accel accordingly.
  virtual void add_wall_forces(State<D>&) const {}
};

// Wall friction (plugins/friction): a shear stress of the walls on the fluid, added to the
// fluid's dvdt after the fluid pass (and the repulsive walls' forces), raising s.max_accel.
template <int D>
class WallFriction {
 public:
  virtual ~WallFriction() = default;
  virtual bool active() const = 0;  // false: add_forces() does nothing (no pass, no array)
  // Whether it reads the wall geometry (State::wall_surface: normals, distances).
  virtual bool uses_wall_geometry() const { return false; }
  virtual void add_forces(State<D>& s, const Kernel<D>& kernel) const = 0;
};

// What an integrator may ask of the simulation.
template <int D>
class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual void rhs(State<D>& s) = 0;     // fills dvdt, drdt, drhodt for fluid and walls
  virtual void derive(State<D>& s) = 0;  // pressure and sound speed from density, wall constraints
};

template <int D>
class Integrator {
 public:
  virtual ~Integrator() = default;
  // Advances s by dt (s.t and s.step are advanced by the caller: s.step counts the steps
  // completed before this one). Derivatives in s at entry are not used: the integrator
  // evaluates what it needs. What it keeps between steps lives in the particle sets
  // (extra fields) or follows from s.step, never in the object: a run resumed from a
  // checkpoint has a fresh one.
  virtual void step(State<D>& s, double dt, Stepper<D>& stepper) = 0;
  virtual int rhs_per_step() const = 0;
  // What the health checks add to a blow-up's diagnosis (density bound, NaN) where the
  // integrator itself may be the cause: "; ..." or empty. diffusive_terms: the scene's
  // diffusive terms by their keys ("physics.density_diffusion, physics.viscosity"), or empty.
  virtual std::string failure_hint(const std::string& diffusive_terms) const {
    (void)diffusive_terms;
    return {};
  }
};

struct TimeStepChoice {
  double dt = 0;
  std::string criterion;  // which bound set dt
};

// Reads the diagnostics of the last right-hand side (State::max_accel, max_mu).
template <int D>
class TimeStepControl {
 public:
  virtual ~TimeStepControl() = default;
  virtual TimeStepChoice next(const State<D>& s) const = 0;
};

// The thermal energy equation (4.7) on or off (plugins: energy none / thermal).
struct EnergySettings {
  bool thermal = false;
};

// Kernel correction (plugins: kernel_correction none / kc / kgc): the gradient of the
// kernel in the fluid's momentum and continuity equations becomes A_a grad_a W_ab.
struct KernelCorrection {
  enum class Mode { none, kc, kgc } mode = Mode::none;
  bool walls = true;        // walls complete the support in the sums
  double min_rcond = 1e-3;  // kgc: L_a = I below this LDLT pivot ratio (counted)
};

// Riemann-solver SPH (plugins: riemann_solver none / conservative / non_conservative;
// core/physics/riemann_pass.hpp): the pair's pressure and density rate from a Riemann
// problem along the pair line, in place of the pressure, continuity and viscous terms.
struct RiemannSettings {
  enum class Scheme { none, conservative, non_conservative } scheme = Scheme::none;
  bool limiter = true;  // MUSCL reconstruction with the beta-minmod limiter; false: first order
  double beta = 1.0;    // 1 minmod ... 2 superbee
};

// XSPH transport-velocity correction (SEED-SUMMARY 5.19); eps = 0 means off.
struct XsphSettings {
  double eps = 0;
};

}  // namespace sph
