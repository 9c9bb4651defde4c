#pragma once
// A scene: the YAML file validated against the scene schema and the plugin registry,
// with every default filled in (`resolved`), and the numbers the core needs.
// The schema is in scene.cpp (scene_schema), documented in docs/scenes.md.
#include <algorithm>
#include <array>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/particles/particle_set.hpp"
#include "core/registry/registry.hpp"
#include "core/scene/shapes.hpp"

namespace sph {

struct FluidBlock {
  Box box;                                  // the block, or the bounding box of `shape`
  Shape shape;                              // box (the block itself), cylinder or file (geometry.fluid)
  std::array<double, 3> velocity{0, 0, 0};  // initial velocity, m/s
  bool from_shape = false;                  // geometry.fluid (else geometry.fluid_blocks)
  std::size_t carved = 0;                   // lattice points removed where the tank's walls or a solid overlap it
};

// What series.csv measures beyond the defaults, and when free surfaces are written
// (docs/scenes.md, measurements).
struct Probe {
  std::string name;
  std::array<double, 3> position{0, 0, 0};  // m
};
// A water-level gauge: a vertical line up from its foot (on the floor, or any surface the
// water stands on); it reads the depth of fluid above the foot (docs/scenes.md).
struct Gauge {
  std::string name;
  std::array<double, 3> position{0, 0, 0};  // the foot, m
};
struct ForceRegion {
  std::string name;
  Box box;         // the wall particles inside it, m
  int solid = -1;  // or, where >= 0, those of geometry.solids[solid] (a named solid)
};
struct MeasurementSpec {
  double front_band = 0.1;            // m above the floor's wall surface
  std::optional<double> front_gap;    // m; default: the kernel support
  std::optional<double> column_band;  // m from the back wall's surface; default: the kernel support
  std::vector<Probe> probes;
  std::vector<Gauge> gauges;
  std::vector<ForceRegion> forces;
  std::vector<double> surface_times;  // s, ascending
};

struct Scene {
  std::string file;  // as given
  std::string name;
  int dimension = 2;
  YAML::Node resolved;  // the whole scene, defaults filled in

  double dx = 0;            // lattice spacing, m
  double h = 0;             // smoothing length, m
  std::string lattice;      // "cubic" or "bcc"
  double rho0 = 0, c0 = 0;  // kg/m^3, m/s (c0 resolved from the coefficient if given so)
  std::array<double, 3> gravity{0, 0, 0};
  Box domain;  // particles leaving it are removed
  // The scene check's estimate, from the boxes, of the particle count and the memory the
  // run needs (bytes), said again if an allocation fails.
  double estimated_particles = 0, estimated_bytes = 0;
  // Axes along which the domain is periodic (period domain.max - domain.min): particles
  // leaving through one face come back through the other; a tank has no side walls there.
  std::array<bool, 3> periodic{false, false, false};
  bool has_tank = false;
  Box tank;  // inner wall rows: the wall surface of DBC walls
  int tank_layers = 2;
  std::vector<FluidBlock> fluid_blocks;  // geometry.fluid_blocks, then geometry.fluid
  std::vector<Solid> solids;             // geometry.solids: walls, obstacles, gates, paddles
  bool has_moving_solids() const {
    return std::any_of(solids.begin(), solids.end(), [](const Solid& s) { return s.moves(); });
  }
  double end_time = 0;                   // s
  long max_steps = 0;                    // 0: no limit
  long max_lost_per_step = 100;          // more fluid particles than this leaving in one step: the run fails
  struct HealthLimits {                  // run-time checks (docs/reliability.md)
    double max_density_deviation = 0.3;  // max |rho/rho0 - 1| of a fluid particle
    long max_through_walls = 10;         // fluid particles through the tank's walls over the run; -1: no check
    double min_dt_fraction = 1e-3;       // dt below this fraction of the first dt: collapsed
  } health;

  double output_interval = 0;      // s, between VTK frames
  double series_interval = 0;      // s, between rows of series.csv
  double checkpoint_interval = 0;  // s of simulated time between checkpoints; 0: none
  bool write_frames = true;
  std::vector<double> frame_times;  // s, ascending: extra frames at the first state at or after each
  std::vector<std::string> output_fields;
  std::string output_directory;
  MeasurementSpec measurements;
  // The registry the scene was checked against: the one given to load_scene, plus the
  // plugins of the libraries in its `plugins:` key (without such a key, the given one, not
  // owned: it must outlive the scene). Null: the built-in one.
  std::shared_ptr<const Registry> plugin_registry;

  const Registry& registry() const { return plugin_registry ? *plugin_registry : builtin_registry(); }
  double floor_z() const { return tank.min[dimension - 1]; }  // floor wall surface, m
  BuildContext build_context() const;
  std::string resolved_text() const;  // YAML of `resolved`
};

// Reads, overrides (--set) and validates a scene. Throws SceneError (every issue, with
// file:line:column) on bad input, never returns a half-valid scene.
Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides = {},
                 const Registry& registry = builtin_registry());

// Same, from YAML text (tests); `label` stands for the file name in messages, and its
// folder is the one `plugins:` paths are relative to.
Scene load_scene_text(const std::string& yaml, const std::string& label, const std::vector<std::string>& overrides = {},
                      const Registry& registry = builtin_registry());

// `registry` plus the plugins of the libraries `file` names in its `plugins:` key, the
// rest of the scene unchecked (`sph plugins --scene`). Throws SceneError.
std::shared_ptr<const Registry> load_scene_registry(const std::filesystem::path& file,
                                                    const Registry& registry = builtin_registry());

// Lattice points in `box` (both ends included to within 1e-9 dx), anchored at box.min:
// cubic: min + k dx; bcc: also min + (k + 1/2) dx (two particles per dx^D cell).
template <int D>
VecArray<D> lattice_points(const Box& box, double dx, const std::string& lattice);

// Spacing of the wall rows (and of a lattice's rows along an axis): dx on a cubic
// lattice, dx/2 on a bcc one.
inline double row_spacing(double dx, const std::string& lattice) {
  return lattice == "bcc" ? 0.5 * dx : dx;
}

// Whether x lies in the solid of a tank's walls (floor and sides, `layers` rows `row`
// apart, up to the top of the walls): beyond the wall surface, half a row inside the
// inner rows, and within the walls' outer faces. Fluid placed there is carved away. A
// point on the wall surface is not in the solid. No walls along `periodic` axes.
// `inset_rows` moves the solid's inner face: 0.5 (default) is the wall surface; -0.5
// lies half a row behind the inner wall row (a particle there has passed through it), and
// the solid then reaches as far beyond the outer row, so a single row still has a region.
template <int D>
bool in_tank_solid(const Box& tank, int layers, double row, const std::array<bool, 3>& periodic, const Vec<D>& x,
                   double inset_rows = 0.5) {
  const double tol = 1e-9 * row, inset = inset_rows * row;
  const double outer = (layers - 1) * row + 0.5 * row + std::max(0.0, -inset);
  bool inside_surface = true;
  for (int d = 0; d < D; ++d) {
    if (periodic[static_cast<std::size_t>(d)]) continue;
    const bool up = d == D - 1;
    if (x[d] < tank.min[d] - outer - tol || x[d] > (up ? tank.max[d] : tank.max[d] + outer) + tol) return false;
    inside_surface = inside_surface && x[d] >= tank.min[d] + inset - tol && (up || x[d] <= tank.max[d] - inset + tol);
  }
  return !inside_surface;
}

// The spacing of a tank's wall columns along side axis d: dx where tank.max - tank.min
// is a whole number of rows (to 1e-9 dx), else the spacing nearest dx that makes it one,
// so that both side walls keep every row on their given faces whatever dx is.
double tank_column_spacing(const Box& tank, int d, double dx, const std::string& lattice);

// Whether x lies beyond a tank's wall surface (half a row inside the inner wall rows):
// below the floor's or outside a side wall's, however far; fluid there is carved away.
// A point on the surface is inside. The top is open; no walls along `periodic` axes.
template <int D>
bool beyond_tank_surface(const Box& tank, double row, const std::array<bool, 3>& periodic, const Vec<D>& x) {
  const double tol = 1e-9 * row, inset = 0.5 * row;
  for (int d = 0; d < D; ++d) {
    if (periodic[static_cast<std::size_t>(d)]) continue;
    if (!(x[d] >= tank.min[d] + inset - tol)) return true;
    if (d < D - 1 && !(x[d] <= tank.max[d] - inset + tol)) return true;
  }
  return false;
}

// Wall particles of an open-top tank whose inner wall rows lie on `tank` (floor and
// sides), `layers` rows deep (rows dx/2 apart on a bcc lattice, dx on a cubic one; along
// a side axis whose extent is not a whole number of rows, rows and columns are spaced
// tank_column_spacing instead of dx, so that the far wall's rows stand on tank.max too).
// Along `periodic` axes the walls span [period.min, period.max) on a lattice anchored at
// period.min, with no side walls: a channel.
template <int D>
VecArray<D> tank_wall_points(const Box& tank, int layers, double dx, const std::string& lattice,
                             const std::array<bool, 3>& periodic = {false, false, false}, const Box& period = {});

// What is wrong with a tank's wall particles (from tank_wall_points): each face (the
// floor, each side wall) must have `layers` rows, `row` apart outwards from it, to
// 1e-9 dx, and no particle behind it off those rows. Empty when they are right; `sph
// check` and tests/test_walls.cpp run it.
template <int D>
std::vector<std::string> tank_row_problems(const Box& tank, int layers, double dx, const std::string& lattice,
                                           const std::array<bool, 3>& periodic, const VecArray<D>& walls);

// The same for a scene's tank (none without one).
std::vector<std::string> tank_row_problems(const Scene& s);

// For each wall particle of a tank, the vector to the nearest point of the wall surface
// placed `offset` inside the inner wall rows (floor and side walls; none along `periodic`
// axes; the top is open). Its direction is the wall normal into the fluid (at a corner,
// towards the corner of the surface); its length the particle's distance to the surface.
// Throws std::invalid_argument naming the particle if one lies on or inside the surface.
template <int D>
VecArray<D> tank_wall_surface(const VecArray<D>& walls, const Box& tank, double offset,
                              const std::array<bool, 3>& periodic = {false, false, false});

// 1 for each point beyond the tank's wall surface (in its walls or past them) or within a
// solid's surface: the fluid carved away there (the scene check counts it, the run
// removes it).
template <int D>
std::vector<char> carved_mask(const Scene& s, const VecArray<D>& pts);

// The particles of geometry.solids, in order, each with its solid's index and the vector
// to the solid's surface (zero for file shapes). A particle within the tank's walls or
// an earlier solid is left out: it would double a wall particle there.
template <int D>
struct SolidParticles {
  VecArray<D> r, surface;
  std::vector<std::uint32_t> solid;
};
template <int D>
SolidParticles<D> solid_particles(const Scene& s);

}  // namespace sph
