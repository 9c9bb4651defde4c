// The one list of built-in plugins. Registration is explicit (no self-registering
// statics), so the linker cannot drop any; tests/test_registry.cpp checks the list.
#include <cmath>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "core/registry/registry.hpp"
#include "plugins/boundary/dynamic_boundary.hpp"
#include "plugins/boundary/modified_dynamic_boundary.hpp"
#include "plugins/boundary/repulsive_monaghan.hpp"
#include "plugins/boundary/repulsive_monaghan_kos.hpp"
#include "plugins/density/density_model.hpp"
#include "plugins/diffusion/density_diffusion.hpp"
#include "plugins/eos/ideal_gas.hpp"
#include "plugins/eos/morris.hpp"
#include "plugins/eos/tait.hpp"
#include "plugins/filters/mls.hpp"
#include "plugins/filters/no_filter.hpp"
#include "plugins/filters/shepard.hpp"
#include "plugins/friction/wall_friction.hpp"
#include "plugins/integrators/beeman.hpp"
#include "plugins/integrators/predictor_corrector.hpp"
#include "plugins/integrators/symplectic.hpp"
#include "plugins/integrators/verlet.hpp"
#include "plugins/kernels/kernel.hpp"
#include "plugins/shifting/shifting.hpp"
#include "plugins/tensile/tensile_correction.hpp"
#include "plugins/timestep/variable_time_step.hpp"
#include "plugins/viscosity/viscosity.hpp"

namespace sph {

namespace {

// Calls f(std::integral_constant<int, D>) for the run-time dimension.
template <class F>
std::any for_dimension(int dim, F&& f) {
  switch (dim) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
  }
  throw std::logic_error("dimension must be 1, 2 or 3");
}

// For plugins that act on a State (2D and 3D runs).
template <class F>
std::any for_run_dimension(int dim, F&& f) {
  switch (dim) {
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
  }
  throw std::logic_error("runs are 2D or 3D");
}

template <template <int> class K>
PluginEntry kernel_entry(std::string name, std::string summary, std::string reference, std::array<double, 2> h_over_dx,
                         std::string h_over_dx_why) {
  return {.slot = "kernel",
          .name = std::move(name),
          .summary = std::move(summary),
          .reference = std::move(reference),
          .params = {},
          .dimensions = {1, 2, 3},
          .make =
              [](const Params&, const BuildContext& c) {
                return for_dimension(c.dimension, [&](auto d) { return std::any(Kernel<d()>{K<d()>(c.h)}); });
              },
          .h_over_dx = h_over_dx,
          .h_over_dx_why = std::move(h_over_dx_why)};
}

void register_kernels(Registry& r) {
  // Below h = dx the support 2h holds only the 8 nearest lattice neighbours (2D): the
  // kernel sums no longer approximate integrals. The upper ends: the cubic spline's
  // pairing instability (particles clump in pairs) sets in near h = 1.5 dx; the others
  // have none, and beyond 2.5 dx they only cost more (Dehnen & Aly 2012).
  const std::string few = "below 1 the support 2h holds too few neighbours for the kernel sums";
  const std::string cost = few + "; above 2.5 the neighbour count (cost) grows with no gain in accuracy";
  r.add(kernel_entry<WendlandQuintic>("wendland", "Wendland C2 (SPHysics' quintic), support 2h",
                                      "Wendland (1995); SEED-SUMMARY kernel table (3.23-3.24)", {1.0, 2.5}, cost));
  r.add(kernel_entry<CubicSplineKernel>(
      "cubic_spline", "cubic B-spline, support 2h",
      "Monaghan & Lattanzio (1985); SEED-SUMMARY kernel table (3.21-3.22)", {1.0, 1.5},
      few + "; above 1.5 the cubic spline's pairing instability clumps particles in pairs (Price 2012)"));
  r.add(kernel_entry<QuadraticKernel>("quadratic", "quadratic, support 2h (a cusp at r = 0)",
                                      "Johnson et al. (1996); SEED-SUMMARY kernel table (3.19-3.20)", {1.0, 2.5},
                                      cost));
  r.add(kernel_entry<GaussianKernel>("gaussian", "Gaussian truncated at q = 2 and renormalised for the truncation",
                                     "Gingold & Monaghan (1977); SEED-SUMMARY kernel table (3.17-3.18)", {1.0, 2.5},
                                     cost));
}

void register_eos(Registry& r) {
  r.add({.slot = "eos",
         .name = "tait",
         .summary = "Tait: P = B((rho/rho0)^gamma - 1), B = c0^2 rho0 / gamma",
         .reference = "Monaghan (1994); SEED-SUMMARY (4.2)",
         .params = {Field::real("gamma", "polytropic exponent").def("7").range(1.0, 20.0)},
         .dimensions = {1, 2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           return std::any(std::shared_ptr<EquationOfState>(std::make_shared<TaitEos>(c.rho0, c.c0, p.real("gamma"))));
         }});
}

void register_eos_morris(Registry& r) {
  r.add({.slot = "eos",
         .name = "morris",
         .summary = "Morris: P = c0^2 (rho - rho0), constant sound speed c0",
         .reference = "Morris et al. (1997)",
         .params = {},
         .dimensions = {1, 2, 3},
         .make = [](const Params&, const BuildContext& c) {
           return std::any(std::shared_ptr<EquationOfState>(std::make_shared<MorrisEos>(c.rho0, c.c0)));
         }});
}

void register_eos_ideal_gas(Registry& r) {
  r.add({.slot = "eos",
         .name = "ideal_gas",
         .summary = "ideal gas: P = (gamma - 1) rho e - P_ref, c = sqrt(gamma (gamma - 1) e); needs energy: thermal",
         .reference = "SPHysics (ideal gas option); Monaghan (1992)",
         .params = {Field::real("gamma", "ratio of specific heats").def("1.4").range(1.0001, 10.0),
                    Field::real("e0",
                                "initial specific internal energy; 0: c0^2 / (gamma (gamma - 1)), the sound speed c0",
                                "J/kg")
                        .def("0")
                        .range(0.0, 1e15),
                    Field::boolean("gauge", "subtract the rest state's pressure (gamma - 1) rho0 e0: P = 0 at rest")
                        .def("false")},
         .dimensions = {1, 2, 3},
         .make =
             [](const Params& p, const BuildContext& c) {
               const double gamma = p.real("gamma");
               const double e0 = p.real("e0") > 0 ? p.real("e0") : c.c0 * c.c0 / (gamma * (gamma - 1.0));
               return std::any(std::shared_ptr<EquationOfState>(
                   std::make_shared<IdealGasEos>(c.rho0, gamma, e0, p.boolean("gauge"))));
             },
         .needs = {"physics.energy=thermal"}});
}

void register_energy(Registry& r) {
  r.add({.slot = "energy",
         .name = "none",
         .summary = "no thermal energy: no array, no pass",
         .reference = "",
         .params = {},
         .dimensions = {1, 2, 3},
         .make = [](const Params&, const BuildContext&) { return std::any(EnergySettings{false}); }});
  r.add({.slot = "energy",
         .name = "thermal",
         .summary =
             "thermal energy equation de/dt = 1/2 sum_b m_b (P_a/rho_a^2 + P_b/rho_b^2 + Pi_ab) v_ab . grad_a W_ab",
         .reference = "Monaghan (1992); SEED-SUMMARY (4.7)",
         .params = {},
         .dimensions = {1, 2, 3},
         .make = [](const Params&, const BuildContext&) { return std::any(EnergySettings{true}); }});
}

void register_density(Registry& r) {
  r.add({.slot = "density",
         .name = "continuity",
         .summary = "density evolved by the continuity equation over fluid and wall neighbours",
         .reference = "SEED-SUMMARY (4.4)",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext& c) {
           return for_run_dimension(c.dimension, [&](auto d) {
             return std::any(std::shared_ptr<DensityModel<d()>>(std::make_shared<ContinuityDensity<d()>>()));
           });
         }});
  r.add({.slot = "density",
         .name = "summation",
         .summary = "density as the kernel sum of the neighbours' masses (fluid and walls), normalised by the initial "
                    "lattice's kernel sum",
         .reference = "SEED-SUMMARY (4.5); Monaghan (1992)",
         .params = {Field::string("free_surface",
                                  "where the sum falls below rho0 (a free surface lacks neighbours): clamp sets rho0 "
                                  "(no tension), none keeps the raw sum",
                                  {"clamp", "none"})
                        .def("clamp")},
         .dimensions = {2, 3},
         .make =
             [](const Params& p, const BuildContext& c) {
               const bool clamp = p.string("free_surface") == "clamp";
               return for_run_dimension(c.dimension, [&](auto d) {
                 return std::any(
                     std::shared_ptr<DensityModel<d()>>(std::make_shared<SummationDensity<d()>>(c.dx, c.bcc, clamp)));
               });
             },
         // Filters and diffusion act on the continuity equation's density, which this replaces.
         .needs = {"physics.density_filter=none", "physics.density_diffusion=none"}});
}

void register_viscosity(Registry& r) {
  r.add({.slot = "viscosity",
         .name = "none",
         .summary = "inviscid: no viscous term",
         .reference = "",
         .params = {},
         .dimensions = {1, 2, 3},
         .make = [](const Params&, const BuildContext&) { return std::any(Viscosity{NoViscosity{}}); }});
  r.add({.slot = "viscosity",
         .name = "artificial",
         .summary = "Monaghan artificial viscosity, Pi_ab = (-alpha c mu + beta mu^2) / rho for approaching pairs",
         .reference = "Monaghan (1992); SEED-SUMMARY (5.3)",
         .params = {Field::real("alpha", "linear coefficient (SPHysics: 0.01-0.5)").def("0.3").range(0.0, 10.0),
                    Field::real("beta", "quadratic coefficient (SPHysics has none: 0)").def("0").range(0.0, 10.0)},
         .dimensions = {1, 2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           ArtificialViscosity v;
           v.alpha = p.real("alpha");
           v.beta = p.real("beta");
           v.h = c.h;
           v.eta2 = 0.01 * c.h * c.h;
           return std::any(Viscosity{v});
         }});
  const Field nu = Field::real("nu", "kinematic viscosity (water at 20 C: 1e-6)", "m^2/s").def("1e-6").range(0.0, {});
  r.add({.slot = "viscosity",
         .name = "laminar",
         .summary = "laminar viscous term sum_b m_b 4 nu r_ab . grad W / ((rho_a + rho_b)(r^2 + eta^2)) v_ab",
         .reference = "Lo & Shao (2002); DualSPHysics wiki 3.2.2, eq. 10",
         .params = {nu},
         .dimensions = {1, 2, 3},
         .make = [](const Params& p, const BuildContext&) {
           LaminarViscosity v;
           v.nu = p.real("nu");
           return std::any(Viscosity{v});
         }});
  r.add({.slot = "viscosity",
         .name = "laminar_sps",
         .summary = "laminar plus sub-particle-scale (Smagorinsky) turbulence stress, filter width dp",
         .reference = "Dalrymple & Rogers (2006); DualSPHysics wiki 3.2.2, eqs. 11-12",
         .params = {nu, Field::real("cs", "Smagorinsky constant C_s (dimensionless)").def("0.12").range(0.0, 1.0),
                    Field::real("ci", "Yoshizawa constant C_I of the SPS kinetic energy (dimensionless)")
                        .def("0.0066")
                        .range(0.0, 1.0)},
         .dimensions = {1, 2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           return std::any(Viscosity{LaminarSpsViscosity::make(p.real("nu"), p.real("cs"), p.real("ci"), c.dp)});
         }});
}

void register_filters(Registry& r) {
  r.add({.slot = "density_filter",
         .name = "none",
         .summary = "no density filter",
         .reference = "",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext& c) {
           return for_run_dimension(c.dimension, [](auto d) {
             return std::any(std::shared_ptr<DensityFilter<d()>>(std::make_shared<NoFilter<d()>>()));
           });
         }});
  r.add(
      {.slot = "density_filter",
       .name = "shepard",
       .summary = "zeroth-order Shepard density reinitialisation every N steps",
       .reference = "SEED-SUMMARY (5.4-5.5); Colagrossi & Landrini (2003)",
       .params = {Field::integer("every", "apply every N steps (the thesis: 20-50, 30 used)").def("30").range(1, 1e9),
                  Field::boolean("include_walls", "sum over wall neighbours too (SPHysics: fluid only)").def("false")},
       .dimensions = {2, 3},
       .make = [](const Params& p, const BuildContext& c) {
         return for_run_dimension(c.dimension, [&](auto d) {
           return std::any(std::shared_ptr<DensityFilter<d()>>(
               std::make_shared<ShepardFilter<d()>>(p.integer("every"), p.boolean("include_walls"))));
         });
       }});
  r.add(
      {.slot = "density_filter",
       .name = "mls",
       .summary = "first-order moving-least-squares density reinitialisation every N steps (Shepard where singular)",
       .reference = "Dilts (1999), Colagrossi & Landrini (2003); SEED-SUMMARY (5.6-5.11)",
       .params = {Field::integer("every", "apply every N steps (the thesis: 20-50, 30 used)").def("30").range(1, 1e9),
                  Field::real(
                      "min_rcond",
                      "smallest/largest LDLT pivot of the MLS matrix below which a particle falls back to Shepard")
                      .def("1e-4")
                      .range(0.0, 1.0),
                  Field::boolean("include_walls", "sum over wall neighbours too (SPHysics: fluid only)").def("false")},
       .dimensions = {2, 3},
       .make = [](const Params& p, const BuildContext& c) {
         return for_run_dimension(c.dimension, [&](auto d) {
           return std::any(std::shared_ptr<DensityFilter<d()>>(
               std::make_shared<MlsFilter<d()>>(p.integer("every"), p.real("min_rcond"), p.boolean("include_walls"))));
         });
       }});
}

void register_diffusion(Registry& r) {
  const Field delta = Field::real("delta", "diffusion coefficient (DualSPHysics: 0.1)").def("0.1").range(0.0, 1.0);
  r.add({.slot = "density_diffusion",
         .name = "none",
         .summary = "no diffusive term",
         .reference = "",
         .params = {},
         .dimensions = {1, 2, 3},
         .make = [](const Params&, const BuildContext&) { return std::any(DensityDiffusion{NoDiffusion{}}); }});
  r.add({.slot = "density_diffusion",
         .name = "molteni",
         .summary =
             "delta h c0 sum 2 (rho_a - rho_b) r_ab . grad W / (r^2 + eta^2) V_b (diffuses hydrostatic density too)",
         .reference = "Molteni & Colagrossi (2009), eq. 9",
         .params = {delta},
         .dimensions = {1, 2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           return std::any(DensityDiffusion{MolteniDiffusion{2.0 * p.real("delta") * c.h * c.c0}});
         }});
  r.add({.slot = "density_diffusion",
         .name = "fourtakas",
         .summary = "as molteni on the dynamic density: the hydrostatic density difference is subtracted",
         .reference = "Fourtakas et al. (2019), eq. 12; DualSPHysics' DDT type 2",
         .params = {delta},
         .dimensions = {1, 2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           const double g = -c.gravity[static_cast<std::size_t>(c.dimension - 1)];
           return std::any(
               DensityDiffusion{FourtakasDiffusion{2.0 * p.real("delta") * c.h * c.c0, c.rho0 * g / (c.c0 * c.c0)}});
         }});
  r.add({.slot = "density_diffusion",
         .name = "antuono",
         .summary =
             "delta-SPH: as molteni minus the renormalised density gradients (<grad rho>_a^L + <grad rho>_b^L) . "
             "grad W V_b; linear density fields are not diffused",
         .reference = "Antuono et al. (2010), eqs. 5-6; Antuono et al. (2012)",
         .params = {delta, Field::real("min_rcond", "L_a = I where the matrix's LDLT pivot ratio falls below this")
                               .def("1e-3")
                               .range(0.0, 1.0)},
         .dimensions = {2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           AntuonoDiffusion a;
           a.coef = 2.0 * p.real("delta") * c.h * c.c0;
           a.min_rcond = p.real("min_rcond");
           return std::any(DensityDiffusion{a});
         }});
}

void register_kernel_corrections(Registry& r) {
  const Field walls =
      Field::boolean("include_walls", "wall particles join the sums (they complete the support)").def("true");
  auto make = [](KernelCorrection::Mode mode) {
    return [mode](const Params& p, const BuildContext&) {
      KernelCorrection k;
      k.mode = mode;
      if (mode != KernelCorrection::Mode::none) k.walls = p.boolean("include_walls");
      if (mode == KernelCorrection::Mode::kgc) k.min_rcond = p.real("min_rcond");
      return std::any(k);
    };
  };
  r.add({.slot = "kernel_correction",
         .name = "none",
         .summary = "the plain kernel gradient",
         .reference = "",
         .params = {},
         .dimensions = {2, 3},
         .make = make(KernelCorrection::Mode::none)});
  r.add({.slot = "kernel_correction",
         .name = "kc",
         .summary = "kernel correction: grad W_ab / sum_b V_b W_ab (Shepard-normalised kernel)",
         .reference = "Bonet & Lok (1999), eq. 53; SEED-SUMMARY (5.12)",
         .params = {walls},
         .dimensions = {2, 3},
         .make = make(KernelCorrection::Mode::kc)});
  r.add({.slot = "kernel_correction",
         .name = "kgc",
         .summary = "kernel gradient correction: L_a grad W_ab, L_a = (sum_b V_b grad W_ab (x) (r_b - r_a))^-1",
         .reference = "Bonet & Lok (1999); SEED-SUMMARY (5.12-5.18)",
         .params = {walls, Field::real("min_rcond",
                                       "L_a = I where the matrix's LDLT pivot ratio falls below this "
                                       "(too few neighbours; counted)")
                               .def("1e-3")
                               .range(0.0, 1.0)},
         .dimensions = {2, 3},
         .make = make(KernelCorrection::Mode::kgc)});
}

void register_tensile(Registry& r) {
  r.add({.slot = "tensile_correction",
         .name = "none",
         .summary = "no tensile correction",
         .reference = "",
         .params = {},
         .dimensions = {1, 2, 3},
         .make = [](const Params&, const BuildContext&) { return std::any(TensileCorrection{NoTensile{}}); }});
  r.add({.slot = "tensile_correction",
         .name = "monaghan",
         .summary = "short-range repulsion R_ab (W/W(dp))^n against particle clumping under tension",
         .reference = "Monaghan (2000); SEED-SUMMARY (5.20-5.22)",
         .params = {Field::real("eps_neg", "R_a = eps_neg |P_a| / rho_a^2 where P_a < 0").def("0.2").range(0.0, 10.0),
                    Field::real("eps_pos", "R_a = eps_pos P_a / rho_a^2 where P_a >= 0").def("0.01").range(0.0, 10.0),
                    Field::integer("n", "exponent of W(r) / W(dp)").def("4").range(1, 16)},
         .dimensions = {1, 2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           MonaghanTensile t;
           t.dp = c.dp;
           t.eps_neg = p.real("eps_neg");
           t.eps_pos = p.real("eps_pos");
           t.n = p.integer("n");
           return std::any(TensileCorrection{t});
         }});
}

void register_boundaries(Registry& r) {
  r.add({.slot = "boundary",
         .name = "dbc",
         .summary = "dynamic boundary particles: walls obey continuity and the equation of state, fixed or moving with "
                    "their solid",
         .reference = "Dalrymple & Knio (2001); Crespo et al. (2007)",
         .params = {Field::boolean("clamp_density_to_rho0", "keep wall density >= rho0 so walls never attract fluid")
                        .def("true"),
                    Field::integer("density_every", "integrate wall density every N steps (SPHysics Case1: 15)")
                        .def("1")
                        .range(1, 1e6)},
         .dimensions = {2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           return for_run_dimension(c.dimension, [&](auto d) {
             return std::any(std::shared_ptr<BoundaryModel<d()>>(std::make_shared<DynamicBoundary<d()>>(
                 p.boolean("clamp_density_to_rho0"), p.integer("density_every"))));
           });
         }});
  r.add({.slot = "boundary",
         .name = "mdbc",
         .summary = "modified DBC: wall density extrapolated from a ghost node mirrored across the wall surface",
         .reference = "English et al. (2022), Comp. Part. Mech. 9:1; DualSPHysics' mDBC",
         .params =
             {Field::boolean("clamp_density_to_rho0", "keep wall density >= rho0 (English et al.: no)").def("false"),
              Field::real("min_determinant",
                          "below this |det| of the ghost node's first-order matrix: Shepard, no gradient")
                  .def("1e-3")
                  .range(0.0, {}),
              Field::boolean("no_slip",
                             "wall velocity 2 v_wall - v(ghost), v_wall a moving solid's (zero on fixed walls): "
                             "English et al.'s no-slip; false: v_wall, DualSPHysics' default")
                  .def("false")},
         .dimensions = {2, 3},
         .make =
             [](const Params& p, const BuildContext& c) {
               return for_run_dimension(c.dimension, [&](auto d) {
                 return std::any(std::shared_ptr<BoundaryModel<d()>>(std::make_shared<ModifiedDynamicBoundary<d()>>(
                     p.boolean("clamp_density_to_rho0"), p.real("min_determinant"), p.boolean("no_slip"))));
               });
             },
         .min_wall_depth_h = 1.0,
         .min_wall_depth_why =
             "its wall particles carry the fluid's own density, so at a thin, fast front only viscosity holds a "
             "particle off shallower walls (the coarse box leaks through two bcc rows, docs/sweeps.md)",
         .reads_wall_surface = true});
  r.add({.slot = "boundary",
         .name = "repulsive_monaghan",
         .summary = "one row of wall particles with a Lennard-Jones repulsion D[(r0/r)^12 - (r0/r)^4] r/r^2; free slip",
         .reference = "Monaghan (1994), J. Comput. Phys. 110:399, eq. (4.1)",
         .params = {Field::real("strength", "D / c0^2 (Monaghan: D = 5 g H, which is 0.05 c0^2 at c0 = 10 sqrt(g H))")
                        .def("0.05")
                        .positive(),
                    Field::real("cutoff", "r0 / dp, dp the nearest initial particle spacing").def("1.0").positive()},
         .dimensions = {2, 3},
         .make =
             [](const Params& p, const BuildContext& c) {
               return for_run_dimension(c.dimension, [&](auto d) {
                 return std::any(std::shared_ptr<BoundaryModel<d()>>(std::make_shared<RepulsiveMonaghan<d()>>(
                     p.real("strength") * c.c0 * c.c0, p.real("cutoff") * c.dp)));
               });
             },
         .needs = {"geometry.tank.layers=1"},
         .needs_why = {{"geometry.tank.layers=1", "repulsive walls are one row of boundary particles on the wall"}}});
  r.add({.slot = "boundary",
         .name = "repulsive_monaghan_kos",
         .summary = "one row of wall particles pushing along the wall normal, uniform along the wall, scaled with "
                    "depth and approach speed; free slip",
         .reference = "Monaghan & Kos (1999); Rogers & Dalrymple (2008); SPHysics guide (2.12-2.18)",
         .params = {},
         .dimensions = {2, 3},
         .make =
             [](const Params&, const BuildContext& c) {
               return for_run_dimension(c.dimension, [&](auto d) {
                 typename RepulsiveMonaghanKos<d()>::Settings set;
                 set.h = c.h;
                 set.c0 = c.c0;
                 set.spacing = c.dx;  // the wall row's lattice spacing
                 set.swl = c.still_water_level;
                 set.depth = c.still_water_level - c.floor;
                 return std::any(std::shared_ptr<BoundaryModel<d()>>(std::make_shared<RepulsiveMonaghanKos<d()>>(set)));
               });
             },
         .needs = {"geometry.tank.layers=1"},
         .needs_why = {{"geometry.tank.layers=1", "repulsive walls are one row of boundary particles on the wall"}},
         .reads_wall_surface = true});
}

void register_xsph(Registry& r) {
  r.add({.slot = "xsph",
         .name = "none",
         .summary = "particles move with their own velocity",
         .reference = "",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext&) { return std::any(XsphSettings{0.0}); }});
  r.add({.slot = "xsph",
         .name = "monaghan",
         .summary = "XSPH: particles move with velocity blended with their neighbours'",
         .reference = "Monaghan (1989); SEED-SUMMARY (5.19)",
         .params = {Field::real("eps", "blending factor").def("0.5").range(0.0, 1.0)},
         .dimensions = {2, 3},
         .make = [](const Params& p, const BuildContext&) { return std::any(XsphSettings{p.real("eps")}); }});
}

void register_riemann(Registry& r) {
  r.add({.slot = "riemann_solver",
         .name = "none",
         .summary = "the standard pressure and continuity terms (no Riemann solver)",
         .reference = "",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext&) { return std::any(RiemannSettings{}); }});
  // What a Riemann scheme rules out, and why (the scene check quotes the reason).
  const std::vector<std::pair<std::string, std::string>> rules = {
      {"physics.viscosity=none", "the Riemann solver supplies the dissipation itself (through p*)"},
      {"physics.density_filter=none",
       "a filter would overwrite the density the Riemann fluxes evolve and undo their mass balance"},
      {"physics.density_diffusion=none", "the Riemann density rate is already diffusive (through u*)"},
      {"physics.density=continuity", "the Riemann density rate replaces the continuity equation"},
      {"physics.kernel_correction=none",
       "a corrected gradient is not antisymmetric in a and b, so the pair fluxes would no longer cancel"},
      {"physics.tensile_correction=none", "its term is scaled for the standard pressure term, which p* replaces"},
      {"physics.energy=none", "the thermal energy equation is written for the standard pressure and viscous terms"}};
  std::vector<std::string> needs;
  std::map<std::string, std::string> why;
  for (const auto& [need, reason] : rules) {
    needs.push_back(need);
    why[need] = reason;
  }
  const std::vector<Field> params = {
      Field::boolean("limiter",
                     "MUSCL reconstruction of density and velocity with the beta-minmod limiter; false: "
                     "first order (more dissipative)")
          .def("true"),
      Field::real("beta", "limiter parameter (dimensionless): 1 minmod, 2 superbee (SPHysics reads it, no default)")
          .def("1")
          .range(1.0, 2.0)};
  auto add = [&](std::string name, std::string summary, std::string reference, RiemannSettings::Scheme scheme) {
    r.add({.slot = "riemann_solver",
           .name = std::move(name),
           .summary = std::move(summary),
           .reference = std::move(reference),
           .params = params,
           .dimensions = {2, 3},
           .make =
               [scheme](const Params& p, const BuildContext&) {
                 RiemannSettings rs;
                 rs.scheme = scheme;
                 rs.limiter = p.boolean("limiter");
                 rs.beta = p.real("beta");
                 return std::any(rs);
               },
           .needs = needs,
           .needs_why = why});
  };
  add("conservative",
      "Vila's conservative ALE scheme: fluxes of mass and momentum from a linearised Riemann solver at interfaces "
      "moving with the pair's mean velocity; particle masses evolve",
      "Vila (1999); SPHysics' Riemann option (Rogers et al., SPHysics guide v2.2)",
      RiemannSettings::Scheme::conservative);
  add("non_conservative",
      "Parshikov's contact scheme: pressure p* and contact velocity u* of a linearised Riemann solver in the "
      "momentum and continuity equations; masses fixed",
      "Parshikov (2000); Parshikov & Medin (2002); SPHysics' Riemann option",
      RiemannSettings::Scheme::non_conservative);
}

void register_shifting(Registry& r) {
  r.add({.slot = "shifting",
         .name = "none",
         .summary = "particles stay where the integrator puts them",
         .reference = "",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext& c) {
           return for_run_dimension(c.dimension, [](auto d) {
             return std::any(std::shared_ptr<ParticleShifting<d()>>(std::make_shared<NoShifting<d()>>()));
           });
         }});
  r.add({.slot = "shifting",
         .name = "fickian",
         .summary = "Fickian particle shifting after each step, delta r = -A h |v| dt grad C; none on the free surface "
                    "(div r below the threshold), tangential only within 2h of it",
         .reference = "Lind et al. (2012) eqs. 9-13; Skillen et al. (2013); DualSPHysics wiki 3.6 (Mokos 2017)",
         .params = {Field::real("coefficient", "A in D = A h |v| dt (DualSPHysics: 2; Skillen et al.: 1-6)")
                        .def("2")
                        .range(0.0, 10.0),
                    Field::real("free_surface_threshold",
                                "div r below which a particle is on the free surface and not shifted; 0: 1.5 in 2D, "
                                "2.75 in 3D (DualSPHysics' ShiftTFS)")
                        .def("0")
                        .range(0.0, 3.0),
                    Field::boolean("tensile_term", "weight each pair of grad C by 1 + 0.2 (W/W(dp))^4 (Lind et al.)")
                        .def("true"),
                    Field::real("max_shift",
                                "largest shift per step as a fraction of dp, the initial particle spacing "
                                "(DualSPHysics: 0.1); also at most a sixth of the neighbour skin")
                        .def("0.1")
                        .range(0.0, 1.0)
                        .positive(),
                    Field::string("walls",
                                  "ignore: no shift within 2h of a wall particle (DualSPHysics mode 1; dynamic "
                                  "boundaries keep a gap the full mode closes); full: walls join grad C and particles "
                                  "near them are shifted too (mode 3)",
                                  {"ignore", "full"})
                        .def("ignore")},
         .dimensions = {2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           return for_run_dimension(c.dimension, [&](auto d) {
             return std::any(std::shared_ptr<ParticleShifting<d()>>(std::make_shared<FickianShifting<d()>>(
                 p.real("coefficient"), p.real("free_surface_threshold"), p.boolean("tensile_term"),
                 p.real("max_shift"), c.dp, p.string("walls") == "ignore")));
           });
         }});
}

void register_wall_friction(Registry& r) {
  r.add({.slot = "wall_friction",
         .name = "none",
         .summary = "the walls act on the fluid only through the wall model's pair terms",
         .reference = "",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext& c) {
           return for_run_dimension(c.dimension, [](auto d) {
             return std::any(std::shared_ptr<WallFriction<d()>>(std::make_shared<NoWallFriction<d()>>()));
           });
         }});
  r.add({.slot = "wall_friction",
         .name = "log_law",
         .summary = "turbulent wall shear stress rho u*^2 from the smooth-wall log law (viscous sublayer below y+_c), "
                    "sampled per element of the wall surface and spread over the fluid by kernel weights",
         .reference = "Launder & Spalding (1974), wall functions; plugins/friction/wall_friction.hpp",
         .params =
             {Field::real("nu", "the fluid's kinematic viscosity (water at 20 C: 1e-6)", "m^2/s")
                  .def("1e-6")
                  .range(0.0, {})
                  .positive(),
              Field::real("kappa", "von Karman constant").def("0.41").range(0.0, 1.0).positive(),
              Field::real("b", "the log law's additive constant, smooth walls (5.0-5.5)").def("5.2").range(0.0, 20.0)},
         .dimensions = {2, 3},
         .make =
             [](const Params& p, const BuildContext& c) {
               const double row = c.bcc ? 0.5 * c.dx : c.dx;
               const double cell = std::pow(c.dx, c.dimension) / (c.bcc ? 2.0 : 1.0);
               return for_run_dimension(c.dimension, [&](auto d) {
                 return std::any(std::shared_ptr<WallFriction<d()>>(
                     std::make_shared<LogLawWallFriction<d()>>(p.real("nu"), p.real("kappa"), p.real("b"), cell, row)));
               });
             },
         .reads_wall_surface = true});
}

void register_integrators(Registry& r) {
  r.add({.slot = "integrator",
         .name = "predictor_corrector",
         .summary = "Monaghan's predictor-corrector, two right-hand sides per step",
         .reference = "Monaghan (1989); SEED-SUMMARY (5.23-5.38)",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext& c) {
           return for_run_dimension(c.dimension, [](auto d) {
             return std::any(std::shared_ptr<Integrator<d()>>(std::make_shared<PredictorCorrector<d()>>()));
           });
         }});
  r.add({.slot = "integrator",
         .name = "verlet",
         .summary = "Verlet: v^{n+1} = v^{n-1} + 2 dt F^n, an Euler step every euler_every steps; one right-hand side "
                    "per step",
         .reference = "Verlet (1967); Monaghan (1989); SPHysics' Verlet option",
         .params = {Field::integer("euler_every", "steps between Euler steps (SPHysics: 40)").def("40").range(1, 1e6)},
         .dimensions = {2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           const long every = p.integer("euler_every");
           return for_run_dimension(c.dimension, [&](auto d) {
             return std::any(std::shared_ptr<Integrator<d()>>(std::make_shared<Verlet<d()>>(every)));
           });
         }});
  r.add({.slot = "integrator",
         .name = "beeman",
         .summary = "Beeman predictor-corrector: rates of this and the previous step, two right-hand sides per step",
         .reference = "Beeman (1976); SPHysics' Beeman option (SPHysics guide, 2.7)",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext& c) {
           return for_run_dimension(c.dimension, [](auto d) {
             return std::any(std::shared_ptr<Integrator<d()>>(std::make_shared<Beeman<d()>>()));
           });
         }});
  r.add({.slot = "integrator",
         .name = "symplectic",
         .summary = "symplectic position Verlet (half step, forces, full step; density by the exact ratio), two "
                    "right-hand sides per step",
         .reference = "Leimkuhler et al. (1996); DualSPHysics wiki 3.5.2; SPHysics' symplectic option",
         .params = {},
         .dimensions = {2, 3},
         .make = [](const Params&, const BuildContext& c) {
           return for_run_dimension(c.dimension, [](auto d) {
             return std::any(std::shared_ptr<Integrator<d()>>(std::make_shared<Symplectic<d()>>()));
           });
         }});
}

void register_time_steps(Registry& r) {
  r.add({.slot = "time_step",
         .name = "variable",
         .summary = "dt = min(CFL min(sqrt(h/|f|), h/(c0 + max mu)), 0.125 h^2/max nu) from the last forces",
         .reference = "Monaghan & Kos (1999); SEED-SUMMARY; viscous bound: Morris et al. (1997)",
         .params = {Field::real("cfl", "Courant number").def("0.2").range(0.0, 1.0).positive(),
                    Field::real("dt_max", "upper bound on dt, 0 for none", "s").def("0").range(0.0, {})},
         .dimensions = {2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           return for_run_dimension(c.dimension, [&](auto d) {
             return std::any(std::shared_ptr<TimeStepControl<d()>>(
                 std::make_shared<VariableTimeStep<d()>>(p.real("cfl"), p.real("dt_max"))));
           });
         }});
  r.add({.slot = "time_step",
         .name = "fixed",
         .summary = "a constant time step",
         .reference = "",
         .params = {Field::real("dt", "time step", "s").req().positive()},
         .dimensions = {2, 3},
         .make = [](const Params& p, const BuildContext& c) {
           return for_run_dimension(c.dimension, [&](auto d) {
             return std::any(std::shared_ptr<TimeStepControl<d()>>(std::make_shared<FixedTimeStep<d()>>(p.real("dt"))));
           });
         }});
}

Registry make_builtin_registry() {
  Registry r;
  r.add_slot("kernel", "smoothing kernel W(r, h), support 2h");
  r.add_slot("eos", "equation of state: pressure from density");
  r.add_slot("density", "how density evolves");
  r.add_slot("energy", "thermal energy equation");
  r.add_slot("viscosity", "viscous term of the momentum equation");
  r.add_slot("density_filter", "periodic density reinitialisation");
  r.add_slot("density_diffusion", "diffusive term in the continuity equation");
  r.add_slot("kernel_correction", "correction of the kernel gradient (KC, KGC)");
  r.add_slot("tensile_correction", "correction against the tensile instability");
  r.add_slot("boundary", "wall treatment");
  r.add_slot("xsph", "transport-velocity correction");
  r.add_slot("riemann_solver", "Riemann-solver SPH: the pair's pressure and density rate");
  r.add_slot("shifting", "particle shifting after each step");
  r.add_slot("wall_friction", "shear stress of the walls on the fluid");
  r.add_slot("integrator", "time integration scheme");
  r.add_slot("time_step", "time-step control");
  register_kernels(r);
  register_eos(r);
  register_eos_morris(r);
  register_eos_ideal_gas(r);
  register_energy(r);
  register_density(r);
  register_viscosity(r);
  register_filters(r);
  register_diffusion(r);
  register_kernel_corrections(r);
  register_tensile(r);
  register_boundaries(r);
  register_xsph(r);
  register_riemann(r);
  register_shifting(r);
  register_wall_friction(r);
  register_integrators(r);
  register_time_steps(r);
  return r;
}

}  // namespace

const Registry& builtin_registry() {
  static const Registry registry = make_builtin_registry();
  return registry;
}

}  // namespace sph
