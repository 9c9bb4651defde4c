// Golden tests: per plugin, the derivatives of a small fixed particle configuration
// against a stored reference, one driver for every plugin of the registry, in 2D and 3D.
//
// The configuration (Setup<D>::scene() below): in 2D a 12 x 8 block of fluid, in 3D a
// 6 x 4 x 5 block (x, y, z), on a cubic lattice, dx = 0.02 m, one dx above a two-row strip
// of dynamic boundary walls, gravity on; after construction every fluid position is moved
// by up to 0.1 dx along every axis, the fluid gets a velocity field (a shear and a
// rotation plus noise; in 3D all three components depend on the position), fluid and wall
// densities change by up to +-0.5%. The noise comes from splitmix64 of the particle id
// (written here, so the same on every standard library), so the state does not depend on
// the particles' order.
//
// Cases, generated over the registry (a new plugin joins at once): for every slot and
// every plugin in it, one case "slot.name", the other slots at the base scene's choices
// (plugin parameters at their defaults, required ones from kRequired); plus kVariants,
// parameters whose default leaves a term off. A case compares, particle by particle (by
// id), with tests/golden/<case>.txt (2D) or tests/golden/3d/<case>.txt (3D; the case is
// named "3d/<case>"; a plugin the registry marks as not available in 3D has no 3D case):
//   - slots of the right-hand side: fluid dv/dt, dr/dt, drho/dt (de/dt, dm/dt where they
//     are evolved) and wall drho/dt after Simulation::evaluate_derivatives();
//   - density filters (they act after a step, not in the right-hand side): fluid and
//     wall densities after Simulation::apply_density_filter();
//   - particle shifting (after a step too): each fluid particle's displacement after
//     Simulation::apply_shifting() (with the first step's dt);
//   - kSkipped slots (with the reason) have no case.
// In 3D every case also runs on the mirror image of its state under x <-> y (with the
// block and tank made square): the derivatives must be the mirror images of the
// unmirrored ones, to the tolerance below (a y axis treated differently from x fails).
// Tolerance: |value - reference| <= 1e-9 max |reference| over the field (all components,
// all particles of the set): a reordering of floating-point sums passes, a change of the
// physics fails.
//
// The reference files are regenerated only on purpose, never by the plain test:
//   SPH_GOLDEN_REGENERATE=1 ./build/tests/test_golden                       every case
//   SPH_GOLDEN_REGENERATE=2d ./build/tests/test_golden                      every 2D case
//   SPH_GOLDEN_REGENERATE=3d ./build/tests/test_golden                      every 3D case
//   SPH_GOLDEN_REGENERATE=viscosity.artificial,3d/eos.tait ./build/tests/test_golden
// writes tests/golden/[3d/]<case>.txt in the source tree (then review the diff and commit).
// Without it a missing reference file fails, with that command in the message.
// See tests/golden/README.md.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "core/config/errors.hpp"
#include "core/io/run_summary.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"

using namespace sph;

namespace {

const std::filesystem::path kGoldenDir = std::filesystem::path(SPH_SOURCE_DIR) / "tests" / "golden";
constexpr double kRelTol = 1e-9;

// The base scenes, per dimension (Setup<D>): the scene, the fluid's particle count, the
// velocity field, what the reference files' header calls the lattice, the case names'
// prefix (the folder of the files under tests/golden/) and the column names per axis.
template <int D>
struct Setup;

// The base scene of dimension `dim`: a cubic lattice, dx = 0.02 m, h = 1.3 dx, c0 = 15
// m/s, the tank (floor strip) and one fluid block as given, every slot named explicitly.
std::string base_scene(int dim, const std::string& gravity, const std::string& tank, const std::string& block) {
  return fmt::format(R"(schema_version: 1
name: golden
dimension: {}
dx: 0.02
h_over_dx: 1.3
lattice: cubic
fluid: {{rho0: 1000, c0: 15}}
gravity: {}
geometry:
  tank: {}
  fluid_blocks:
    - {}
physics:
  kernel: wendland
  eos: tait
  density: continuity
  viscosity: artificial
  density_filter: none
  density_diffusion: none
  tensile_correction: none
  boundary: dbc
  xsph: none
  shifting: none
integrator: predictor_corrector
time_step: variable
end_time: 1.0
output: {{frames: false}}
)",
                     dim, gravity, tank, block);
}

template <>
struct Setup<2> {
  // 12 x 8 fluid particles (x 0.06..0.28 m, z 0.02..0.16 m) above the floor rows at z = 0
  // and -0.02 m; the tank's side walls (x <= 0, x >= 0.34 m, two rows high) lie beyond the
  // kernel support of the fluid.
  static std::string scene() {
    return base_scene(2, "[0, -9.81]", "{min: [0.0, 0.0], max: [0.34, 0.02], layers: 2}",
                      "{min: [0.06, 0.02], max: [0.28, 0.16]}");
  }
  static constexpr std::size_t fluid = 96;
  static constexpr const char* lattice = "12 x 8";
  static constexpr const char* prefix = "";
  static constexpr std::array<const char*, 2> axes = {"x", "z"};
  // Overrides making the block 4 x larger (the thread-count test).
  static std::vector<std::string> larger() {
    return {"geometry.tank.max=[0.74, 0.02]", "geometry.fluid_blocks[0].max=[0.68, 0.32]"};
  }
  // v = (0.5 (z - 0.09), -0.4 (x - 0.17)) / 0.1 + 0.05 noise (m/s).
  static Vec<2> velocity(const Vec<2>& r, const Vec<2>& noise) {
    return {5.0 * (r[1] - 0.09) + 0.05 * noise[0], -4.0 * (r[0] - 0.17) + 0.05 * noise[1]};
  }
};

template <>
struct Setup<3> {
  // 6 x 4 x 5 fluid particles (x 0.06..0.16 m, y 0.06..0.12 m, z 0.02..0.10 m) above the
  // floor rows at z = 0 and -0.02 m; the tank's side walls (x <= 0, x >= 0.22 m, y <= 0,
  // y >= 0.18 m, two rows high) lie 0.058 m or more from the perturbed fluid, beyond the
  // kernel support 2h = 0.052 m.
  static std::string scene() {
    return base_scene(3, "[0, 0, -9.81]", "{min: [0.0, 0.0, 0.0], max: [0.22, 0.18, 0.02], layers: 2}",
                      "{min: [0.06, 0.06, 0.02], max: [0.16, 0.12, 0.10]}");
  }
  static constexpr std::size_t fluid = 120;
  static constexpr const char* lattice = "6 x 4 x 5";
  static constexpr const char* prefix = "3d/";
  static constexpr std::array<const char*, 3> axes = {"x", "y", "z"};
  // 12 x 10 x 8 fluid particles, 8 x as many.
  static std::vector<std::string> larger() {
    return {"geometry.tank.max=[0.34, 0.30, 0.02]", "geometry.fluid_blocks[0].max=[0.28, 0.24, 0.16]"};
  }
  // A shear and a rotation in every plane about the block's centre (0.11, 0.09, 0.06) m,
  // plus 0.05 noise (m/s): every component depends on the other two coordinates.
  static Vec<3> velocity(const Vec<3>& r, const Vec<3>& noise) {
    const Vec<3> d = r - Vec<3>(0.11, 0.09, 0.06);
    return {5.0 * d[2] - 2.0 * d[1] + 0.05 * noise[0], 3.0 * d[0] + 2.0 * d[2] + 0.05 * noise[1],
            -4.0 * d[0] + 1.5 * d[1] + 0.05 * noise[2]};
  }
};

// Slots with no golden case, and why.
const std::map<std::string, std::string> kSkipped = {
    {"integrator", "advances the state with the right-hand side; adds no term to it"},
    {"time_step", "chooses dt from the derivatives; adds no term to them"},
};
// Slots that act on the state after a step, not in the right-hand side: a filter's case
// compares the densities after one application, a shifting case the displacements.
const std::set<std::string> kFilterSlots = {"density_filter"};
const std::set<std::string> kShiftSlots = {"shifting"};

// Plugin parameters without a default, per "slot.name" (YAML).
const std::map<std::string, std::string> kRequired = {};

// Extra cases "slot.name.variant": parameters whose default leaves a term off.
const std::vector<std::pair<std::string, std::string>> kVariants = {
    {"viscosity.artificial.beta", "{type: artificial, alpha: 0.3, beta: 1.0}"},
    {"boundary.dbc.no_clamp", "{type: dbc, clamp_density_to_rho0: false}"},
    {"density_filter.shepard.walls", "{type: shepard, include_walls: true}"},
    {"density_filter.mls.walls", "{type: mls, include_walls: true}"},
    {"shifting.fickian.no_tensile", "{type: fickian, tensile_term: false}"},
    {"shifting.fickian.walls_full", "{type: fickian, walls: full}"},
};

// What a case compares: derivatives of the right-hand side, densities after a filter,
// displacements after a shift.
enum class Kind { rhs, filter, shift };

Kind kind_of(const std::string& slot) {
  return kFilterSlots.count(slot) ? Kind::filter : kShiftSlots.count(slot) ? Kind::shift : Kind::rhs;
}

struct Case {
  std::string name;  // file stem: [3d/]slot.name[.variant]
  std::string slot;
  std::vector<std::string> overrides;
  Kind kind = Kind::rhs;
};

template <int D>
std::vector<Case> golden_cases() {
  const Registry& reg = builtin_registry();
  const std::string prefix = Setup<D>::prefix;
  std::vector<Case> cases;
  for (const auto& slot : reg.slots()) {
    if (kSkipped.count(slot)) continue;
    for (const auto& name : reg.names(slot)) {
      const std::string key = slot + "." + name;
      if (!reg.get(slot, name).supports(D)) {
        MESSAGE(key << ": not available in " << D << "D, no golden case");
        continue;
      }
      const auto req = kRequired.find(key);
      // The plugin, then what it needs of other slots.
      cases.push_back({prefix + key, slot,
                       reg.overrides_choosing(slot, name, req != kRequired.end() ? req->second : ""), kind_of(slot)});
    }
  }
  for (const auto& [name, value] : kVariants) {
    const std::string slot = name.substr(0, name.find('.'));
    if (!reg.get(slot, name.substr(slot.size() + 1, name.find('.', slot.size() + 1) - slot.size() - 1)).supports(D))
      continue;  // its plugin has no case in this dimension either (reported above)
    cases.push_back({prefix + name, slot, {slot_key(slot) + "=" + value}, kind_of(slot)});
  }
  return cases;
}

// ---- the deterministic perturbation ------------------------------------------------

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

// A number in [-1, 1) from particle `id` and stream `k`: exact in binary (53 bits).
double noise(std::uint32_t id, std::uint64_t k) {
  const std::uint64_t bits = splitmix64((std::uint64_t{id} << 8) + k) >> 11;
  return 2.0 * static_cast<double>(bits) * 0x1p-53 - 1.0;
}

// Positions +-0.1 dx along every axis (noise streams 0..D-1), velocity Setup<D>::velocity
// at the moved position (streams D..2D-1), density x (1 +- 0.005) (stream 2D); walls keep
// their place and rest, densities perturbed.
template <int D>
void perturb(State<D>& s) {
  ParticleSet<D>& f = s.fluid;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const std::uint32_t id = f.id[i];
    Vec<D> nv;
    for (int d = 0; d < D; ++d) {
      f.r[i][d] += 0.1 * s.dx * noise(id, d);
      nv[d] = noise(id, D + d);
    }
    f.v[i] = Setup<D>::velocity(f.r[i], nv);
    f.rho[i] *= 1.0 + 0.005 * noise(id, 2 * D);
  }
  for (std::size_t i = 0; i < s.walls.size(); ++i) s.walls.rho[i] *= 1.0 + 0.005 * noise(s.walls.id[i], 2 * D);
}

// ---- what a case compares -------------------------------------------------------------

// One particle set's values: a row per particle (sorted by id), columns grouped in
// fields; a field's tolerance is kRelTol times its largest |reference| entry.
struct Quantity {
  std::string name;
  std::size_t first, count;  // columns
};

struct Table {
  std::string set;  // "fluid" or "wall"
  std::vector<std::string> columns;
  std::vector<Quantity> fields;
  std::map<std::uint32_t, std::vector<double>> rows;  // id -> columns
};

// With the thermal energy on, the fluid table also holds de/dt; with summation density,
// the density itself (what the right-hand side was computed with); with evolving masses
// (the conservative Riemann scheme), dm/dt.
// Vector columns "name_x", ("name_y",) "name_z".
template <int D>
std::vector<std::string> vector_columns(const std::string& name) {
  std::vector<std::string> c;
  for (const char* axis : Setup<D>::axes) c.push_back(name + "_" + axis);
  return c;
}

template <int D>
std::vector<Table> layout(Kind kind, bool thermal, bool summation, bool masses) {
  if (kind == Kind::filter) return {{"fluid", {"rho"}, {{"rho", 0, 1}}, {}}, {"wall", {"rho"}, {{"rho", 0, 1}}, {}}};
  if (kind == Kind::shift) return {{"fluid", vector_columns<D>("shift"), {{"shift", 0, D}}, {}}};
  std::vector<std::string> fluid = vector_columns<D>("dvdt");
  for (const auto& c : vector_columns<D>("drdt")) fluid.push_back(c);
  fluid.push_back("drhodt");
  std::vector<Table> t = {{"fluid", fluid, {{"dvdt", 0, D}, {"drdt", D, D}, {"drhodt", 2 * D, 1}}, {}},
                          {"wall", {"drhodt"}, {{"drhodt", 0, 1}}, {}}};
  for (const auto& [on, name] : {std::pair{thermal, "dedt"}, std::pair{summation, "rho"}, std::pair{masses, "dmdt"}})
    if (on) {
      t[0].fields.push_back({name, t[0].columns.size(), 1});
      t[0].columns.push_back(name);
    }
  return t;
}

// `before`: the fluid positions by id before a shift (Kind::shift only).
template <int D>
std::vector<Table> tables_of(const State<D>& s, Kind kind, bool summation,
                             const std::map<std::uint32_t, Vec<D>>& before = {}) {
  const bool masses = s.dmdt_field != State<D>::kNoField;
  std::vector<Table> t = layout<D>(kind, s.thermal(), summation, masses);
  const ParticleSet<D>& f = s.fluid;
  const ParticleSet<D>& w = s.walls;
  const bool filter = kind == Kind::filter;
  if (kind == Kind::shift) {
    for (std::size_t i = 0; i < f.size(); ++i) {
      const Vec<D> d = f.r[i] - before.at(f.id[i]);
      t[0].rows[f.id[i]] = std::vector<double>(d.data(), d.data() + D);
    }
    return t;
  }
  for (std::size_t i = 0; i < f.size(); ++i) {
    if (filter) {
      t[0].rows[f.id[i]] = {f.rho[i]};
      continue;
    }
    std::vector<double> row(f.dvdt[i].data(), f.dvdt[i].data() + D);
    row.insert(row.end(), f.transport(i).data(), f.transport(i).data() + D);
    row.push_back(f.drhodt[i]);
    if (s.thermal()) row.push_back(f.extra[s.dedt_field][i]);
    if (summation) row.push_back(f.rho[i]);
    if (masses) row.push_back(f.extra[s.dmdt_field][i]);
    t[0].rows[f.id[i]] = row;
  }
  for (std::size_t i = 0; i < w.size(); ++i) t[1].rows[w.id[i]] = {filter ? w.rho[i] : w.drhodt[i]};
  return t;
}

// What the case compares, computed from the simulation's current state.
template <int D>
std::vector<Table> evaluate(Simulation<D>& sim, Kind kind) {
  std::map<std::uint32_t, Vec<D>> before;
  for (std::size_t i = 0; i < sim.state().fluid.size(); ++i) before[sim.state().fluid.id[i]] = sim.state().fluid.r[i];
  if (kind == Kind::filter)
    sim.apply_density_filter();
  else if (kind == Kind::shift)
    sim.apply_shifting();
  else
    sim.evaluate_derivatives();
  return tables_of(sim.state(), kind, sim.model().density->summation(), before);
}

template <int D>
Scene scene_of(const Case& c) {
  return load_scene_text(Setup<D>::scene(), fmt::format("test_golden.cpp:Setup<{}>::scene", D), c.overrides);
}

// Builds the case's simulation, perturbs it and computes what the case compares.
template <int D>
std::vector<Table> compute(const Case& c) {
  Simulation<D> sim(scene_of<D>(c));
  perturb(sim.state());
  return evaluate(sim, c.kind);
}

// ---- reference files ----------------------------------------------------------------

std::filesystem::path file_of(const std::string& name) {
  return kGoldenDir / (name + ".txt");
}

// "3d/" of a 3D case's name, "" for a 2D one.
bool is_3d(const std::string& name) {
  return name.rfind(Setup<3>::prefix, 0) == 0;
}

std::string regenerate_hint(const std::string& name) {
  return fmt::format(
      "to (re)make it on purpose: SPH_GOLDEN_REGENERATE={} ./build/tests/test_golden, review the "
      "diff of tests/golden/ and commit it (tests/golden/README.md)",
      name);
}

// Whether the environment asks for `name` to be rewritten: SPH_GOLDEN_REGENERATE=1 (or
// all) for every case, 2d or 3d for every case of that dimension, else a comma-separated
// list of case names (a 3D case's with its "3d/").
bool regenerate(const std::string& name) {
  const char* env = std::getenv("SPH_GOLDEN_REGENERATE");
  if (!env || !*env) return false;
  const std::string v = env;
  if (v == "1" || v == "all") return true;
  if (v == "2d" || v == "3d") return is_3d(name) == (v == "3d");
  std::stringstream ss(v);
  for (std::string item; std::getline(ss, item, ',');)
    if (item == name) return true;
  return false;
}

template <int D>
void write_reference(const Case& c, const std::vector<Table>& tables) {
  std::filesystem::create_directories(file_of(c.name).parent_path());
  std::ofstream out(file_of(c.name));
  REQUIRE_MESSAGE(out.good(), "cannot write " << file_of(c.name));
  out << "# Golden reference of tests/test_golden.cpp, case " << c.name << " ("
      << (c.kind == Kind::filter  ? "densities after one application of the filter"
          : c.kind == Kind::shift ? "fluid displacements after one application of the shifting"
                                  : "derivatives of the right-hand side")
      << ")\n# of the perturbed " << Setup<D>::lattice << " lattice above a wall strip (Setup<" << D
      << ">::scene() and perturb() in the test), with";
  for (const auto& o : c.overrides) out << " " << o;
  out << ",\n# the other slots at the base scene's choices. Made on purpose with SPH_GOLDEN_REGENERATE=" << c.name
      << " at commit " << io::git_commit()
      << "\n# (tests/golden/README.md); never edit by hand. Values %.17g, SI units, sorted by id.\n"
      << "# Tolerance: |value - reference| <= " << kRelTol
      << " x max |reference| over the field (all its components, all particles of the set).\n";
  for (const auto& t : tables) {
    out << "# " << t.set << " id";
    for (const auto& col : t.columns) out << " " << col;
    out << "\n";
  }
  for (const auto& t : tables)
    for (const auto& [id, row] : t.rows) {
      out << t.set << " " << id;
      for (double v : row) out << fmt::format(" {:.17g}", v);
      out << "\n";
    }
  REQUIRE_MESSAGE(out.good(), "error writing " << file_of(c.name));
}

// Reads a reference file into tables of the layout of `like` (the computed tables);
// an empty string or the issue.
std::string read_reference(const Case& c, const std::vector<Table>& like, std::vector<Table>& tables) {
  tables = like;
  for (auto& t : tables) t.rows.clear();
  std::ifstream in(file_of(c.name));
  if (!in) return "no reference file " + file_of(c.name).string();
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string set;
    std::uint32_t id = 0;
    ls >> set >> id;
    auto t = std::find_if(tables.begin(), tables.end(), [&](const Table& x) { return x.set == set; });
    if (!ls || t == tables.end()) return fmt::format("{}:{}: cannot read \"{}\"", file_of(c.name).string(), n, line);
    std::vector<double> row;
    for (std::string word; ls >> word;) row.push_back(std::strtod(word.c_str(), nullptr));
    if (row.size() != t->columns.size())
      return fmt::format("{}:{}: {} values, {} expected", file_of(c.name).string(), n, row.size(), t->columns.size());
    t->rows[id] = row;
  }
  return "";
}

// Compares computed against reference tables; returns the failures (empty: passes).
std::vector<std::string> compare(const std::vector<Table>& got, const std::vector<Table>& ref) {
  std::vector<std::string> issues;
  for (std::size_t k = 0; k < ref.size(); ++k) {
    const Table& g = got[k];
    const Table& r = ref[k];
    if (g.rows.size() != r.rows.size()) {
      issues.push_back(fmt::format("{}: {} particles, the reference has {}", r.set, g.rows.size(), r.rows.size()));
      continue;
    }
    for (const Quantity& fd : r.fields) {
      double scale = 0;
      for (const auto& [id, row] : r.rows)
        for (std::size_t c = fd.first; c < fd.first + fd.count; ++c) scale = std::max(scale, std::abs(row[c]));
      const double tol = kRelTol * scale;
      std::size_t bad = 0;
      double worst = 0;
      std::string worst_text;
      for (const auto& [id, row] : r.rows) {
        const auto it = g.rows.find(id);
        if (it == g.rows.end()) {
          issues.push_back(fmt::format("{} {}: in the reference, not in the state", r.set, id));
          continue;
        }
        for (std::size_t c = fd.first; c < fd.first + fd.count; ++c) {
          const double diff = std::abs(it->second[c] - row[c]);
          if (diff <= tol) continue;  // NaN fails too
          ++bad;
          if (!(diff <= worst)) {
            worst = diff;
            worst_text =
                fmt::format("{} {} {}: {:.17g}, reference {:.17g}", r.set, id, r.columns[c], it->second[c], row[c]);
          }
        }
      }
      if (bad)
        issues.push_back(fmt::format("{} {}: {} values off by more than {:.3g} ({:g} x max |ref| {:.6g}); worst: {}",
                                     r.set, fd.name, bad, tol, kRelTol, scale, worst_text));
    }
  }
  return issues;
}

bool same_bits(const std::vector<Table>& a, const std::vector<Table>& b) {
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].rows != b[k].rows) return false;
  return true;
}

// ---- mirror symmetry (3D) -------------------------------------------------------------

// The mirror x <-> y of 3D.
Vec<3> mirrored(Vec<3> x) {
  std::swap(x[0], x[1]);
  return x;
}

// Per id, the id of the particle of `set` at the mirrored position (the lattice must map
// onto itself); fails for a particle without one.
std::map<std::uint32_t, std::uint32_t> mirror_partners(const ParticleSet<3>& set) {
  std::map<std::uint32_t, std::uint32_t> out;
  for (std::size_t i = 0; i < set.size(); ++i)
    for (std::size_t j = 0; j < set.size(); ++j)
      if ((set.r[j] - mirrored(set.r[i])).norm() < 1e-9) out[set.id[i]] = set.id[j];
  return out;
}

// The case computed on the perturbed state (a) and on its mirror image (b, every particle
// at its partner's mirrored place, with its mirrored velocity and its density), with the
// base scene's block and tank made square (6 x 6 x 5 fluid particles, symmetric about
// x = y). Returns the issues: b's values must be a's, vector components x and y swapped.
std::vector<std::string> mirror_issues(const Case& c) {
  Case square = c;
  square.overrides.insert(square.overrides.begin(),
                          {"geometry.tank.max=[0.22, 0.22, 0.02]", "geometry.fluid_blocks[0].max=[0.16, 0.16, 0.10]"});
  const Scene scene = scene_of<3>(square);
  Simulation<3> a(scene), b(scene);
  const auto fluid_partner = mirror_partners(a.state().fluid), wall_partner = mirror_partners(a.state().walls);
  std::vector<std::string> issues;
  if (fluid_partner.size() != a.state().fluid.size() || wall_partner.size() != a.state().walls.size())
    return {
        fmt::format("the lattice is not symmetric under x <-> y: {} of {} fluid, {} of {} wall particles "
                    "have a mirror partner",
                    fluid_partner.size(), a.state().fluid.size(), wall_partner.size(), a.state().walls.size())};
  perturb(a.state());
  for (const auto& [set_a, set_b, partner] : {std::tuple{&a.state().fluid, &b.state().fluid, &fluid_partner},
                                              std::tuple{&a.state().walls, &b.state().walls, &wall_partner}}) {
    std::map<std::uint32_t, std::size_t> index_b;
    for (std::size_t j = 0; j < set_b->size(); ++j) index_b[set_b->id[j]] = j;
    for (std::size_t i = 0; i < set_a->size(); ++i) {
      const std::size_t j = index_b.at(partner->at(set_a->id[i]));
      set_b->r[j] = mirrored(set_a->r[i]);
      set_b->v[j] = mirrored(set_a->v[i]);
      set_b->rho[j] = set_a->rho[i];
    }
  }
  const std::vector<Table> ta = evaluate(a, c.kind), tb = evaluate(b, c.kind);
  // tb with every row moved to its partner's id and x, y swapped in the vector fields: the
  // reference that ta must match.
  std::vector<Table> expected = tb;
  for (std::size_t k = 0; k < tb.size(); ++k) {
    const auto& partner = tb[k].set == "fluid" ? fluid_partner : wall_partner;
    expected[k].rows.clear();
    for (const auto& [id, row] : tb[k].rows) {
      std::vector<double> r = row;
      for (const Quantity& q : tb[k].fields)
        if (q.count == 3) std::swap(r[q.first], r[q.first + 1]);
      expected[k].rows[partner.at(id)] = r;  // the mirror is its own inverse
    }
  }
  return compare(ta, expected);
}

// Every case of dimension D against its reference file.
template <int D>
void check_every_case() {
  const std::vector<Case> cases = golden_cases<D>();
  for (const auto& [slot, why] : kSkipped) MESSAGE("slot " << slot << " has no golden case: " << why);
  std::set<std::string> names;
  std::size_t written = 0, passed = 0;
  for (const Case& c : cases) {
    INFO("golden case ", c.name, " (", file_of(c.name).string(), ")");
    names.insert(c.name);
    std::vector<Table> got;
    try {
      got = compute<D>(c);
    } catch (const SceneError& e) {
      FAIL_CHECK("the scene does not build: " << e.what()
                                              << "\n(a plugin with required parameters needs them in kRequired)");
      continue;
    } catch (const std::exception& e) {
      FAIL_CHECK("evaluation failed: " << e.what());
      continue;
    }
    if (regenerate(c.name)) {
      write_reference<D>(c, got);
      MESSAGE("wrote " << file_of(c.name).string());
      ++written;
      continue;
    }
    std::vector<Table> ref;
    const std::string issue = read_reference(c, got, ref);
    if (!issue.empty()) {
      FAIL_CHECK(issue << "\n" << regenerate_hint(c.name));
      continue;
    }
    const std::vector<std::string> issues = compare(got, ref);
    for (const auto& i : issues) FAIL_CHECK(i);
    if (!issues.empty())
      MESSAGE(c.name << " differs from its reference; if the change of physics is intended, "
                     << regenerate_hint(c.name));
    else
      ++passed;
  }
  MESSAGE(cases.size() << " " << D << "D golden cases: " << passed << " match, " << written << " written");
  CHECK(cases.size() > kVariants.size());
  // Files without a case (a renamed or removed plugin): reported, not failed.
  const std::filesystem::path dir = file_of(std::string(Setup<D>::prefix) + "x").parent_path();
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.path().extension() == ".txt" && !names.count(Setup<D>::prefix + e.path().stem().string()))
        MESSAGE("stale reference file without a case: " << e.path().string());
}

// The scene builds the particles the reference files' header describes, and the floor
// strip feels the fluid: at least `footprint` wall particles have a non-zero density rate
// (2D: 20, more than the 12 right under the block; 3D: the 6 x 4 of its top row right
// under the block, one dx below the lowest fluid row, well inside the support 2h = 2.6 dx).
template <int D>
void check_scene(std::size_t footprint) {
  const Scene scene = load_scene_text(Setup<D>::scene(), "test_golden.cpp:Setup::scene");
  Simulation<D> sim(scene);
  CHECK(sim.state().fluid.size() == Setup<D>::fluid);
  CHECK(sim.state().walls.size() > 0);
  const std::vector<Table> a = compute<D>({"base", "", {}, Kind::rhs});
  std::size_t walls_touched = 0;
  for (const auto& [id, row] : a[1].rows) walls_touched += row[0] != 0.0 ? 1 : 0;
  CHECK(walls_touched >= footprint);
}

// The state after a right-hand side, a filter and a shift is the same to the bit on one
// thread and on two, for the golden block and a larger one.
template <int D>
void check_threads() {
  const int before = omp_get_max_threads();
  // The golden block, and a larger one (more than one dynamic chunk of the fluid pass).
  for (const auto& extra : {std::vector<std::string>{}, Setup<D>::larger()})
    for (const Kind kind : {Kind::rhs, Kind::filter, Kind::shift}) {
      std::vector<std::string> sets = extra;
      if (kind == Kind::filter) sets.push_back("physics.density_filter={type: mls}");
      if (kind == Kind::shift) sets.push_back("physics.shifting={type: fickian}");
      sets.push_back("physics.density_diffusion={type: fourtakas}");
      sets.push_back("physics.xsph={type: monaghan}");
      const Case c{"threads", "", sets, kind};
      CAPTURE(extra.size());
      CAPTURE(static_cast<int>(kind));
      omp_set_num_threads(1);
      const std::vector<Table> one = compute<D>(c);
      omp_set_num_threads(2);
      const std::vector<Table> two = compute<D>(c);
      CHECK(one[0].rows.size() >= Setup<D>::fluid);
      CHECK(same_bits(one, two));
    }
  omp_set_num_threads(before);
}

}  // namespace

TEST_CASE("golden: every plugin's derivatives match its reference file") {
  check_every_case<2>();
}

TEST_CASE("golden 3D: every plugin's derivatives match its reference file") {
  check_every_case<3>();
}

// Every 3D case on the perturbed state and on its mirror image under x <-> y: the physics
// is the same in every horizontal direction, so the derivatives must be the mirror images
// (a y axis treated differently from x, or a component left out, fails this). Tolerance:
// the golden one (the two states' particles are summed in different orders).
TEST_CASE("golden 3D: every plugin's derivatives are symmetric under the mirror x <-> y") {
  std::size_t passed = 0;
  const std::vector<Case> cases = golden_cases<3>();
  for (const Case& c : cases) {
    INFO("golden case ", c.name, ", mirrored");
    std::vector<std::string> issues;
    try {
      issues = mirror_issues(c);
    } catch (const std::exception& e) {
      issues = {std::string("evaluation failed: ") + e.what()};
    }
    for (const auto& i : issues) FAIL_CHECK(i);
    passed += issues.empty() ? 1 : 0;
  }
  MESSAGE(passed << " of " << cases.size() << " 3D cases symmetric under x <-> y");
}

TEST_CASE("golden: the scene is the one the reference files describe") {
  check_scene<2>(20);
}

TEST_CASE("golden 3D: the scene is the one the reference files describe") {
  check_scene<3>(24);
}

TEST_CASE("golden: the state does not depend on the thread count") {
  check_threads<2>();
}

TEST_CASE("golden 3D: the state does not depend on the thread count") {
  check_threads<3>();
}
