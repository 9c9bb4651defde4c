#include "core/scene/scene.hpp"

#include <sys/resource.h>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "core/config/errors.hpp"
#include "core/config/scene_overrides.hpp"
#include "core/config/yaml_schema.hpp"
#include "core/io/point_file.hpp"
#include "core/registry/plugin_loader.hpp"
#include "core/sweep/run_metrics.hpp"

namespace sph {

namespace {

constexpr int kSchemaVersion = 1;

std::string vec_text(int dim, double last) {
  std::string s = "[";
  for (int d = 0; d < dim; ++d) s += (d ? ", " : "") + fmt::format("{}", d == dim - 1 ? last : 0.0);
  return s + "]";
}

// The keys of a shape (geometry.fluid and geometry.solids entries): which apply depends
// on `shape`, checked in read_shape.
std::vector<Field> shape_fields(int dim, bool solid) {
  std::vector<Field> f;
  if (solid)
    f.push_back(Field::string("name",
                              "the solid's name: series.csv gets its force F_NAME_x, F_NAME_z (3D also _y), N "
                              "(2D: per m of width); letters, digits, _"));
  f.push_back(Field::string("shape",
                            solid ? "box (min, max), plane (from, to: a ramp, the solid on the right going from "
                                    "`from` to `to`), cylinder (centre, radius; 3D: axis, span) or file (a particle "
                                    "file: .csv with columns x, z (3D x, y, z), .vtk or .vtu)"
                                  : "box (min, max), cylinder (centre, radius; 3D: axis, span) or file (a particle "
                                    "file: .csv, .vtk or .vtu; one particle per point, of the lattice's volume)",
                            solid ? std::vector<std::string>{"box", "plane", "cylinder", "file"}
                                  : std::vector<std::string>{"box", "cylinder", "file"})
                  .req());
  f.push_back(Field::vector("min", "box: lower corner (a solid: of its outer particle rows)", "m"));
  f.push_back(Field::vector("max", "box: upper corner", "m"));
  if (solid) {
    f.push_back(Field::vector("from", "plane: one end of the ramp's surface row (3D: y bounds its width)", "m"));
    f.push_back(Field::vector("to", "plane: the other end", "m"));
  }
  f.push_back(Field::vector("centre", "cylinder: centre (3D: a point on the axis)", "m"));
  f.push_back(Field::real("radius", "cylinder: radius (a solid: of its outer particle ring)", "m").positive());
  if (dim == 3) {
    f.push_back(Field::string("axis", "cylinder: axis direction", {"x", "y", "z"}).def("z"));
    f.push_back(Field::list("span", "cylinder: [start, end] along the axis (a solid: its end caps' outer rows)",
                            Field::real("at", "coordinate along the axis", "m")));
  }
  f.push_back(Field::string("file", "file: path of the particle file, relative to the scene's folder"));
  if (!solid) {
    f.push_back(Field::vector("velocity", "initial velocity", "m/s").def(vec_text(dim, 0.0)));
    return f;
  }
  f.push_back(Field::integer("layers", "particle rows from the surface inwards").def("2").range(1, 8));
  f.push_back(Field::map(
      "motion", "a prescribed rigid motion (default: fixed)",
      {Field::string("type",
                     "translate (velocity between start and stop: a gate lifted at a speed), piston (displacement "
                     "along direction: amplitude sin(2 pi (t - start) / period), or a series), flap (rotation about "
                     "hinge in the x-z plane, positive turning the top towards +x: amplitude sin(...) or a series)",
                     {"none", "translate", "piston", "flap"})
           .def("none"),
       Field::vector("velocity", "translate: velocity", "m/s"),
       Field::real("start", "the motion begins", "s").def("0").range(0.0, std::nullopt),
       Field::real("stop", "translate: the motion ends (default: never)", "s").positive(),
       Field::real("amplitude", "piston: m; flap: rad"),
       Field::real("period", "piston, flap: period of the sinusoid", "s").positive(),
       Field::vector("direction", "piston: direction of the stroke (normalised)", "")
           .def(dim == 2 ? "[1, 0]" : "[1, 0, 0]"),
       Field::vector("hinge", "flap: the hinge (a point on the rotation axis)", "m"),
       Field::string("series",
                     "piston, flap: a CSV file (relative to the scene's folder) with columns t (s) and x (piston, "
                     "m) or angle (flap, rad) from t = 0, instead of the sinusoid; linear between rows")}));
  f.push_back(Field::map("floating",
                         "a floating rigid body instead of a prescribed motion: moved by the fluid's force and "
                         "gravity, its shape filled with particles that give its mass, centre and inertia",
                         {Field::real("density", "the body's density", "kg/m^3").req().positive()}));
  return f;
}

// The scene schema. Built per dimension because vector defaults (gravity) have D entries.
std::vector<Field> scene_schema(int dim) {
  return {
      Field::integer("schema_version", "scene format version").req().range(kSchemaVersion, kSchemaVersion),
      Field::string("name", "scene name (default: the file name)"),
      Field::string("description", "free text"),
      Field::list("plugins",
                  "plugin libraries to load before the physics is checked (docs/writing-plugins.md); relative "
                  "paths from this file's folder",
                  Field::string("library", "path of a shared library (.so)")),
      Field::integer("dimension", "2 (x, z) or 3 (x, y, z); gravity along the last axis").req().range(2, 3),
      Field::real("dx", "particle lattice spacing", "m").req().positive(),
      Field::real("h_over_dx", "smoothing length over dx (SPHysics Case1: 0.92 sqrt(2) = 1.3011)")
          .def("1.3")
          .range(0.5, 4.0),
      Field::string("lattice", "particle arrangement: cubic, or body-centred (bcc, two particles per cell)",
                    {"cubic", "bcc"})
          .def("cubic"),
      Field::map(
          "fluid", "fluid properties",
          {Field::real("rho0", "reference density", "kg/m^3").def("1000").positive(),
           Field::real("c0", "reference speed of sound (give this or c0_coefficient)", "m/s").positive(),
           Field::real("c0_coefficient", "c0 = coefficient sqrt(g H) with H = reference_depth").positive(),
           Field::real("reference_depth", "H for c0_coefficient (default: tallest fluid block above the floor)", "m")
               .positive()})
          .def("{}"),
      Field::vector("gravity", "gravitational acceleration", "m/s^2").def(vec_text(dim, -9.81)),
      Field::map("domain", "particles leaving this box are removed and reported (default: the tank with room above)",
                 {Field::vector("min", "lower corner", "m").req(), Field::vector("max", "upper corner", "m").req(),
                  Field::list("periodic",
                              "axes along which the domain is periodic, with period max - min (a multiple of dx); "
                              "a tank has no side walls along them",
                              Field::string("axis", "axis name",
                                            dim == 2 ? std::vector<std::string>{"x", "z"}
                                                     : std::vector<std::string>{"x", "y", "z"}))
                      .def("[]")}),
      Field::map(
          "geometry", "what is in the scene",
          {Field::map("tank", "open-top tank of dynamic boundary particles; min/max are its inner wall rows",
                      {Field::vector("min", "inner wall rows: floor and left (and front) walls", "m").req(),
                       Field::vector("max", "inner wall rows: right (and back) walls; top of the walls", "m").req(),
                       Field::integer("layers", "wall rows (SPHysics DBC: 2)").def("2").range(1, 8)}),
           Field::list("fluid_blocks", "boxes filled with fluid particles",
                       Field::map("block", "a box of fluid",
                                  {Field::vector("min", "lower corner", "m").req(),
                                   Field::vector("max", "upper corner", "m").req(),
                                   Field::vector("velocity", "initial velocity", "m/s").def(vec_text(dim, 0.0))})),
           Field::list("fluid", "more fluid, by shape (after fluid_blocks); solids carve it",
                       Field::map("region", "a shape filled with fluid", shape_fields(dim, false))),
           Field::list("solids",
                       "walls and obstacles besides the tank (wall particles of the chosen boundary model), each a "
                       "body that may move; fluid within a solid's surface is carved away",
                       Field::map("solid", "a solid body", shape_fields(dim, true)))})
          .req(),
      Field::map(
          "physics", "the WCSPH model: one plugin per slot (sph plugins lists them)",
          {Field::plugin("kernel", "kernel", "smoothing kernel", "wendland"),
           Field::plugin("eos", "eos", "equation of state", "tait"),
           Field::plugin("density", "density", "density evolution", "continuity"),
           Field::plugin("energy", "energy", "thermal energy equation (4.7)", "none"),
           Field::plugin("viscosity", "viscosity", "viscous term", "artificial"),
           Field::plugin("density_filter", "density_filter", "periodic density filter", "none"),
           Field::plugin("density_diffusion", "density_diffusion", "diffusive term in the continuity equation", "none"),
           Field::plugin("kernel_correction", "kernel_correction", "kernel (gradient) correction", "none"),
           Field::plugin("tensile_correction", "tensile_correction", "tensile-instability correction", "none"),
           Field::plugin("shifting", "shifting", "particle shifting after each step", "none"),
           Field::plugin("boundary", "boundary", "wall model", "dbc"),
           Field::plugin("wall_friction", "wall_friction", "shear stress of the walls (wall function)", "none"),
           Field::plugin("xsph", "xsph", "XSPH correction", "none"),
           Field::plugin("riemann_solver", "riemann_solver", "Riemann-solver SPH (pressure and density rate)", "none")})
          .def("{}"),
      Field::plugin("integrator", "integrator", "time integration", "predictor_corrector"),
      Field::plugin("time_step", "time_step", "time-step control", "variable"),
      Field::real("end_time", "simulated time to reach", "s").req().positive(),
      Field::integer("max_steps", "stop after this many steps (0: no limit)").def("0").range(0, 1e15),
      Field::integer("max_lost_per_step",
                     "the run fails if more fluid particles than this leave the domain in one step (SPHysics: 100)")
          .def("100")
          .range(1, 1e15),
      Field::map("health", "run-time checks, every step: a run that breaks one stops with its cause (exit 3)",
                 {Field::real("max_density_deviation",
                              "largest |rho/rho0 - 1| of a fluid particle (DualSPHysics' RhopOut: 700-1300 kg/m^3)")
                      .def("0.3")
                      .positive(),
                  Field::integer("max_through_walls",
                                 "fluid particles that may pass through the tank's walls (past the inner wall row "
                                 "by half a row) or into a solid (a quarter row past its outer rows) over the run; "
                                 "each is removed and listed in particles_out.csv. "
                                 "-1: no check, they stay (as SPHysics)")
                      .def("10")
                      .range(-1, 1e15),
                  Field::real("min_dt_fraction", "the time step may not fall below this fraction of the first one")
                      .def("1e-3")
                      .range(0.0, 1.0)
                      .positive()})
          .def("{}"),
      Field::map("output", "what is written and when",
                 {Field::string("directory", "results folder (default results/NAME; sph run -o overrides)"),
                  Field::real("interval", "time between VTK frames", "s").def("0.05").positive(),
                  Field::real("series_interval", "time between rows of series.csv", "s").def("0.005").positive(),
                  Field::boolean("frames", "write VTK frames").def("true"),
                  Field::list("frame_times",
                              "also a frame at each of these times (the first state at or after it), besides "
                              "those every interval",
                              Field::real("t", "time", "s").range(0.0, std::nullopt)),
                  Field::list("fields", "per-particle fields in each frame (position always)",
                              Field::string("field", "field name",
                                            {"velocity", "pressure", "density", "kind", "mass", "id", "acceleration",
                                             "energy", "normal", "solid"}))
                      .def("[velocity, pressure, density, kind]"),
                  // Last: the scene check fills in its default after validation, at the end.
                  Field::real("checkpoint_interval",
                              "simulated time between checkpoints, which `sph run --resume` continues from "
                              "(0: none; default: end_time / 10)",
                              "s")
                      .range(0.0, std::nullopt)})
          .def("{}"),
      Field::map(
          "measurements", "what series.csv measures besides the energies, the front and the mean pressures",
          {Field::real("front_band",
                       "the front is the largest x of fluid less than this above the floor's wall surface", "m")
               .def("0.1")
               .positive(),
           Field::real("front_gap",
                       "robust front: the front of the fluid joined to the back wall along the floor, through gaps "
                       "narrower than this (default: the kernel support); droplets beyond a wider gap are ignored",
                       "m")
               .positive(),
           Field::real("column_band",
                       "residual column height: the highest fluid within this distance of the back wall's surface "
                       "(default: the kernel support)",
                       "m")
               .positive(),
           Field::list("probes",
                       "pressure probes: SPH interpolation over fluid with Shepard normalisation (NaN with "
                       "no fluid within the support); series.csv column p_NAME, Pa",
                       Field::map("probe", "a pressure probe",
                                  {Field::string("name", "column name: letters, digits, _").req(),
                                   Field::vector("position", "where it samples", "m").req()})),
           Field::list("gauges",
                       "water-level gauges: the depth of fluid above a foot point, the fluid volume per unit "
                       "area on the vertical line through it (kernel-smoothed over the support across it); "
                       "series.csv column h_NAME, m",
                       Field::map("gauge", "a water-level gauge",
                                  {Field::string("name", "column name: letters, digits, _").req(),
                                   Field::vector("position",
                                                 "its foot: the level is measured from here up (on the floor: "
                                                 "the floor's wall surface)",
                                                 "m")
                                       .req()})),
           Field::list("forces",
                       "total force of the fluid on the wall particles inside a box (pressure and viscous pair "
                       "terms); series.csv columns F_NAME_x, F_NAME_z (3D also _y), N (2D: N per m of width)",
                       Field::map("force", "a wall region",
                                  {Field::string("name", "column name: letters, digits, _").req(),
                                   Field::vector("min", "lower corner of the box", "m").req(),
                                   Field::vector("max", "upper corner of the box", "m").req()})),
           Field::list("surface_times",
                       "times at which the free-surface particles (divergence of position below D - 0.5) are "
                       "written to surface/surface_T.csv",
                       Field::real("t", "time", "s").range(0.0, std::nullopt))})
          .def("{}"),
  };
}

std::array<double, 3> vec3(const YAML::Node& n) {
  std::array<double, 3> a{0, 0, 0};
  for (std::size_t i = 0; i < n.size() && i < 3; ++i) a[i] = n[i].as<double>();
  return a;
}

Box box_of(const YAML::Node& n) {
  return Box{vec3(n["min"]), vec3(n["max"])};
}

SceneIssue issue_at(const std::string& file, const YAML::Node& n, std::string path, std::string msg) {
  SceneIssue i{file, 0, 0, std::move(path), std::move(msg)};
  if (n.IsDefined() && n.Mark().line >= 0) {
    i.line = n.Mark().line + 1;
    i.column = n.Mark().column + 1;
  }
  return i;
}

// The measurements block; names must make distinct CSV columns, force boxes be boxes.
void read_measurements(const YAML::Node& res, const YAML::Node& raw, const std::string& label, int dim,
                       MeasurementSpec& m, std::vector<SceneIssue>& issues) {
  m.front_band = res["front_band"].as<double>();
  if (res["front_gap"]) m.front_gap = res["front_gap"].as<double>();
  if (res["column_band"]) m.column_band = res["column_band"].as<double>();
  std::set<std::string> names;
  auto check_name = [&](const std::string& name, const std::string& path, const YAML::Node& at) {
    const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!ok)
      issues.push_back(
          issue_at(label, at, path, fmt::format("'{}' is not a column name: use letters, digits and _", name)));
    else if (!names.insert(name).second)
      issues.push_back(issue_at(label, at, path, fmt::format("the name '{}' is used twice", name)));
  };
  // Absent lists (no default) read as empty.
  auto size_of = [&](const char* key) { return res[key] ? res[key].size() : std::size_t{0}; };
  for (std::size_t i = 0; i < size_of("probes"); ++i) {
    const YAML::Node p = res["probes"][i];
    m.probes.push_back({p["name"].as<std::string>(), vec3(p["position"])});
    check_name(m.probes.back().name, fmt::format("measurements.probes[{}].name", i), raw["probes"][i]);
  }
  for (std::size_t i = 0; i < size_of("gauges"); ++i) {
    const YAML::Node g = res["gauges"][i];
    m.gauges.push_back({g["name"].as<std::string>(), vec3(g["position"])});
    check_name(m.gauges.back().name, fmt::format("measurements.gauges[{}].name", i), raw["gauges"][i]);
  }
  for (std::size_t i = 0; i < size_of("forces"); ++i) {
    const YAML::Node f = res["forces"][i];
    m.forces.push_back({f["name"].as<std::string>(), box_of(f)});
    const std::string path = fmt::format("measurements.forces[{}]", i);
    check_name(m.forces.back().name, path + ".name", raw["forces"][i]);
    for (int d = 0; d < dim; ++d)
      if (!(m.forces.back().box.max[d] > m.forces.back().box.min[d]))
        issues.push_back(issue_at(label, raw["forces"][i], path, fmt::format("max[{}] must exceed min[{}]", d, d)));
  }
  for (std::size_t i = 0; i < size_of("surface_times"); ++i)
    m.surface_times.push_back(res["surface_times"][i].as<double>());
  std::sort(m.surface_times.begin(), m.surface_times.end());
  // Each is written to surface/surface_T.csv, T to 4 decimals (core/sim/simulation.cpp).
  for (std::size_t i = 1; i < m.surface_times.size(); ++i)
    if (fmt::format("{:.4f}", m.surface_times[i]) == fmt::format("{:.4f}", m.surface_times[i - 1]))
      issues.push_back(issue_at(label, raw["surface_times"], "measurements.surface_times",
                                fmt::format("{} and {} s would write the same file surface/surface_{:.4f}.csv: give "
                                            "times at least 0.0001 s apart",
                                            m.surface_times[i - 1], m.surface_times[i], m.surface_times[i])));
}

// Plugins that need others (PluginEntry::needs): refused here so that `sph check` says
// so before anything runs. Also: the 'energy' output field needs the energy equation.
void check_combinations(const YAML::Node& res, const YAML::Node& raw, const std::string& label,
                        const Registry& registry, const std::set<std::string>& overridden,
                        std::vector<SceneIssue>& issues) {
  // The node at a dotted key, read through const nodes (which never add keys); reset(),
  // not operator=, which would assign into the tree.
  auto node_at = [](const YAML::Node& root, const std::string& key) {
    YAML::Node n = root;
    std::size_t from = 0;
    while (from <= key.size()) {
      const std::size_t dot = std::min(key.find('.', from), key.size());
      const YAML::Node& current = n;
      if (!current.IsMap()) return YAML::Node();
      const YAML::Node next = current[key.substr(from, dot - from)];
      if (!next) return YAML::Node();
      n.reset(next);
      from = dot + 1;
    }
    return n;
  };
  // A plugin's name at a slot key, or the value at a scalar key (e.g. geometry.tank.layers).
  auto chosen = [&](const std::string& key) {
    const YAML::Node n = node_at(res, key);
    if (n.IsScalar()) return n.as<std::string>();
    return n.IsMap() && n["type"] ? n["type"].as<std::string>() : std::string();
  };
  for (const auto& slot : registry.slots()) {
    const std::string key = slot_key(slot);
    const std::string name = chosen(key);
    const PluginEntry* entry = name.empty() ? nullptr : registry.find(slot, name);
    if (!entry) continue;
    for (const std::string& need : entry->needs) {
      const std::string other = need.substr(0, need.find('=')), value = need.substr(need.find('=') + 1);
      if (chosen(other) == value) continue;
      // A need on a part the scene does not have (geometry.tank.layers without a tank) is moot.
      if (const auto dot = other.rfind('.'); dot != std::string::npos && !node_at(res, other.substr(0, dot)).IsMap())
        continue;
      // Located at the plugin's line, or at the other key's where the plugin came from
      // a default or --set; "--set KEY" where both did.
      auto from_file = [&](const std::string& k) {
        const YAML::Node n = node_at(raw, k);  // a null node where the key is absent
        return n.IsDefined() && !n.IsNull() && !overridden.count(k);
      };
      const std::string where = from_file(key) ? key : (from_file(other) ? other : key);
      const auto reason = entry->needs_why.find(need);
      const std::string why = reason == entry->needs_why.end() ? "" : ", because " + reason->second;
      SceneIssue issue = issue_at(label, node_at(raw, where), where,
                                  fmt::format("{} '{}' needs {}: {} (it is '{}'){}: set it, or choose another {}", slot,
                                              name, other, value, chosen(other), why, slot));
      if (!from_file(where)) {
        issue.file = "--set " + where;
        issue.line = issue.column = 0;
      }
      issues.push_back(issue);
    }
  }
  // The smoothing length the kernel is sound at.
  if (const PluginEntry* k = registry.find("kernel", chosen("physics.kernel"));
      k && k->h_over_dx[1] > 0 && res["h_over_dx"]) {
    const double q = res["h_over_dx"].as<double>();
    if (q < k->h_over_dx[0] || q > k->h_over_dx[1]) {
      const bool here = raw["h_over_dx"].IsDefined() && !overridden.count("h_over_dx");
      SceneIssue issue =
          issue_at(label, here ? raw["h_over_dx"] : node_at(raw, "physics.kernel"), "h_over_dx",
                   fmt::format("h_over_dx = {} is outside [{}, {}], where the kernel '{}' is sound ({}): "
                               "set h_over_dx within it, or choose another physics.kernel",
                               q, k->h_over_dx[0], k->h_over_dx[1], k->name, k->h_over_dx_why));
      if (overridden.count("h_over_dx")) {
        issue.file = "--set h_over_dx";
        issue.line = issue.column = 0;
      }
      issues.push_back(issue);
    }
  }
  // A wall model or wall friction that reads the wall surface cannot take a solid that has none.
  for (const char* slot : {"boundary", "wall_friction"})
    if (const PluginEntry* b = registry.find(slot, chosen(std::string("physics.") + slot));
        b && b->reads_wall_surface) {
      const YAML::Node solids = node_at(res, "geometry.solids");
      for (std::size_t k = 0; solids.IsSequence() && k < solids.size(); ++k)
        if (solids[k]["shape"] && solids[k]["shape"].as<std::string>() == "file")
          issues.push_back(
              issue_at(label, node_at(raw, "geometry.solids")[k], fmt::format("geometry.solids[{}].shape", k),
                       fmt::format("physics.{} '{}' reads the wall surface (normals, distances), which "
                                   "particles from a file do not give: use a box, plane or cylinder, or "
                                   "another physics.{} ({})",
                                   slot, b->name, slot, std::string(slot) == "boundary" ? "dbc" : "none")));
    }
  if (chosen("physics.energy") != "thermal")
    for (const auto& f : res["output"]["fields"])
      if (f.as<std::string>() == "energy")
        issues.push_back(issue_at(label, raw["output"] ? raw["output"] : raw, "output.fields",
                                  "the field 'energy' (specific internal energy) needs physics.energy: thermal"));
}

// `base` plus the plugins of each library named in the scene's `plugins:` key, loaded in
// order; the libraries' absolute paths go to `paths`. Relative paths are from the scene
// file's folder, or the working directory for `--set plugins=...`. Without the key: `base`
// itself (not owned). Malformed entries are left to the validator.
std::shared_ptr<const Registry> registry_with_plugins(const YAML::Node& raw, const std::string& label,
                                                      const std::set<std::string>& overridden, const Registry& base,
                                                      std::vector<std::string>& paths) {
  namespace fs = std::filesystem;
  const YAML::Node list = raw.IsMap() ? raw["plugins"] : YAML::Node();
  if (!list.IsDefined() || !list.IsSequence() || list.size() == 0)
    return std::shared_ptr<const Registry>(std::shared_ptr<const Registry>(), &base);
  bool from_set = false;
  for (const auto& k : overridden) from_set = from_set || k == "plugins" || k.rfind("plugins[", 0) == 0;
  const fs::path dir = from_set ? fs::current_path() : fs::path(label).parent_path();
  auto reg = std::make_shared<Registry>(base);
  std::vector<SceneIssue> issues;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    if (!item.IsScalar()) continue;
    const fs::path path = dir / item.as<std::string>();  // an absolute path stays as it is
    try {
      load_plugin_library(path, *reg);
      paths.push_back(fs::absolute(path).lexically_normal().string());
    } catch (const PluginLoadError& e) {
      SceneIssue issue = issue_at(label, item, fmt::format("plugins[{}]", i), e.what());
      if (from_set) {
        issue.file = "--set plugins";
        issue.line = issue.column = 0;
      }
      issues.push_back(issue);
    }
  }
  // The physics would only repeat the failure as unknown plugin names.
  if (!issues.empty()) throw SceneError(std::move(issues));
  return reg;
}

// The key path and node of fluid block i: geometry.fluid_blocks[k], or geometry.fluid[k]
// for the shapes after them.
std::pair<std::string, YAML::Node> block_at(const Scene& s, const YAML::Node& raw, std::size_t i) {
  const YAML::Node geo = raw["geometry"];
  std::size_t k = 0;
  for (std::size_t j = 0; j < i; ++j) k += s.fluid_blocks[j].from_shape == s.fluid_blocks[i].from_shape ? 1 : 0;
  const char* key = s.fluid_blocks[i].from_shape ? "fluid" : "fluid_blocks";
  const YAML::Node list = geo.IsMap() ? geo[key] : YAML::Node();
  return {fmt::format("geometry.{}[{}]", key, k), list.IsSequence() && k < list.size() ? list[k] : geo};
}

// The smallest box holding b and every fluid block's box (b where there is none).
Box enclosing_fluid(Box b, const std::vector<FluidBlock>& blocks, int dim) {
  for (const auto& fb : blocks)
    for (int d = 0; d < dim; ++d) {
      b.min[d] = std::min(b.min[d], fb.box.min[d]);
      b.max[d] = std::max(b.max[d], fb.box.max[d]);
    }
  return b;
}

// The fluid's bounding box; with no fluid (the scene is refused then) an empty box, so
// that the checks after it still run.
Box fluid_bounds(const std::vector<FluidBlock>& blocks, int dim) {
  return blocks.empty() ? Box{} : enclosing_fluid(blocks.front().box, blocks, dim);
}

// Fluid blocks against dx, the tank and the domain; the tank's walls carve away the
// fluid they overlap (FluidBlock::carved; the run removes the same points).
template <int D>
void check_geometry_in(Scene& s, const YAML::Node& raw, const std::string& label, std::vector<SceneIssue>& issues) {
  const char* axis_name[3] = {"x", D == 2 ? "z" : "y", "z"};
  const int up = D - 1;
  const double row = row_spacing(s.dx, s.lattice);
  auto fmt_box = [](const Box& b) {
    return fmt::format("[{}] to [{}]", fmt::join(b.min.begin(), b.min.begin() + D, ", "),
                       fmt::join(b.max.begin(), b.max.begin() + D, ", "));
  };
  // Before any lattice is made: the particle count and memory the scene asks for, from
  // the boxes alone (a dx typed 1000 times too small is refused, not run out of memory).
  {
    const double per_cell = s.lattice == "bcc" ? 2.0 : 1.0;
    double particles = 0;
    for (const auto& fb : s.fluid_blocks) {
      double n = per_cell;
      for (int d = 0; d < D; ++d) n *= std::floor(std::max(0.0, fb.box.max[d] - fb.box.min[d]) / s.dx + 1e-9) + 1;
      particles += n;
    }
    if (s.has_tank) {
      double outer = per_cell, inner = per_cell;
      for (int d = 0; d < D; ++d) {
        const double cells = std::max(0.0, s.tank.max[d] - s.tank.min[d]) / s.dx;
        outer *= cells + 2.0 * s.tank_layers + 1;
        inner *= cells;
      }
      particles += outer - inner;
    }
    for (const Solid& so : s.solids)
      particles += solid_point_estimate<D>(so.shape, so.particle_layers(), s.dx, s.lattice);
    // Bytes per particle: the particle arrays and the integrator's step copies, and the
    // neighbour lists (4 bytes per neighbour within 2h plus a 10% skin).
    const double q = s.h / s.dx * 2.2;
    const double neighbours = D == 2 ? M_PI * q * q : 4.0 / 3.0 * M_PI * q * q * q;
    const double per_particle = (D == 2 ? 124.0 : 156.0) + 16.0 * D + 4.0 * neighbours;
    const double bytes = particles * per_particle;
    s.estimated_particles = particles;
    s.estimated_bytes = bytes;
    double limit = static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGE_SIZE));
    std::string limit_name = "this machine's memory";
    if (struct rlimit as{};
        getrlimit(RLIMIT_AS, &as) == 0 && as.rlim_cur != RLIM_INFINITY && static_cast<double>(as.rlim_cur) < limit) {
      limit = static_cast<double>(as.rlim_cur);
      limit_name = "this process's address-space limit (ulimit -v)";
    }
    if (const char* cap = std::getenv("SPH_MEMORY_LIMIT_MB")) {
      limit = std::atof(cap) * 1024.0 * 1024.0;
      limit_name = "SPH_MEMORY_LIMIT_MB";
    }
    const YAML::Node at_dx = raw["dx"].IsDefined() ? raw["dx"] : raw;
    if (!std::isfinite(s.h) || !std::isfinite(bytes)) {
      issues.push_back(issue_at(label, at_dx, "dx",
                                fmt::format("dx = {} m makes h = h_over_dx dx = {} m, beyond what a number holds: "
                                            "lower dx (it is a particle spacing, in m)",
                                            s.dx, s.h)));
      return;
    }
    if (!(particles < 4.0e9)) {
      issues.push_back(issue_at(label, at_dx, "dx",
                                fmt::format("dx = {} m makes about {:.3g} particles, more than the 4e9 particle ids "
                                            "hold: raise dx",
                                            s.dx, particles)));
      return;
    }
    if (!(bytes < limit)) {
      issues.push_back(issue_at(
          label, at_dx, "dx",
          fmt::format("dx = {} m makes about {:.3g} particles, which need about {:.3g} GiB, more than {} ({:.3g} "
                      "GiB): raise dx (the memory goes as dx^-{})",
                      s.dx, particles, bytes / (1024.0 * 1024.0 * 1024.0), limit_name,
                      limit / (1024.0 * 1024.0 * 1024.0), D)));
      return;
    }
  }
  // Side walls a whole number of rows apart keep the lattice's columns; others get their
  // columns spaced to fit (tank_column_spacing), which the check says with the nearest
  // extents that would not need it.
  if (s.has_tank)
    for (int d = 0; d < up; ++d) {
      if (s.periodic[static_cast<std::size_t>(d)]) continue;
      const double step = tank_column_spacing(s.tank, d, s.dx, s.lattice);
      if (step == s.dx) continue;
      const double extent = s.tank.max[d] - s.tank.min[d];
      const double below = std::max(1.0, std::floor(extent / row)) * row, above = std::ceil(extent / row) * row;
      const YAML::Node at = raw["geometry"]["tank"]["max"];
      spdlog::info(
          "{}:{}: geometry.tank: along {} the inner wall rows {} and {} m are {:.6g} rows of {} m apart, not a whole "
          "number: the walls' columns are spaced {:.8g} m ({:.6g} dx) so that both side walls keep {} rows on their "
          "faces; for columns dx apart make max {:.10g} or {:.10g} m",
          label, at.IsDefined() && at.Mark().line >= 0 ? at.Mark().line + 1 : 0, axis_name[d], s.tank.min[d],
          s.tank.max[d], extent / row, row, step, step / s.dx, s.tank_layers, s.tank.min[d] + below,
          s.tank.min[d] + above);
    }
  for (std::size_t i = 0; i < s.fluid_blocks.size(); ++i) {
    FluidBlock& fb = s.fluid_blocks[i];
    const Box& b = fb.box;
    const auto [path, at] = block_at(s, raw, i);
    bool degenerate = false;
    for (int d = 0; d < D; ++d) degenerate = degenerate || b.max[d] < b.min[d];
    if (degenerate) continue;  // check_box said so
    // Thinner than dx (and not flat): its one row would stand for dx of fluid, more mass
    // than the block holds.
    bool thin = false;
    for (int d = 0; d < D && !thin && fb.shape.kind != ShapeKind::file; ++d)
      if (b.max[d] > b.min[d] && b.max[d] - b.min[d] < s.dx * (1 - 1e-9)) {
        thin = true;
        issues.push_back(issue_at(
            label, at, path,
            fmt::format("the block is {} m thick along {}, less than dx = {} m: dx is too large to put one particle's "
                        "cell in it; lower dx, widen the block, or give min = max along {} for a single row",
                        b.max[d] - b.min[d], axis_name[d], s.dx, axis_name[d])));
      }
    if (thin) continue;
    if (s.has_tank) {
      bool outside = b.max[up] < s.tank.min[up];
      for (int d = 0; d < up; ++d)
        outside = outside ||
                  (!s.periodic[static_cast<std::size_t>(d)] && (b.max[d] < s.tank.min[d] || b.min[d] > s.tank.max[d]));
      if (outside) {
        issues.push_back(issue_at(label, at, path,
                                  fmt::format("the fluid block {} lies wholly outside the tank {} (open at the top): "
                                              "move it inside the tank",
                                              fmt_box(b), fmt_box(s.tank))));
        continue;
      }
    }
    if (!s.has_tank && s.solids.empty()) continue;
    const VecArray<D> pts = fluid_points<D>(fb.shape, s.dx, s.lattice);
    const std::vector<char> mask = carved_mask<D>(s, pts);
    const auto carved = static_cast<std::size_t>(std::count(mask.begin(), mask.end(), 1));
    fb.carved = carved;
    if (carved == pts.size())
      issues.push_back(issue_at(
          label, at, path,
          fmt::format("the fluid {} lies wholly beyond the tank's wall surface (half a row inside the inner wall "
                      "rows {}){}: move it into the tank",
                      fmt_box(b), s.has_tank ? fmt_box(s.tank) : std::string("(no tank)"),
                      s.solids.empty() ? "" : " or within the surfaces of geometry.solids")));
    else if (carved > 0)
      spdlog::info("{}:{}: {}: {} of its {} particles lie beyond the tank's wall surface{} and are carved away", label,
                   at.IsDefined() && at.Mark().line >= 0 ? at.Mark().line + 1 : 0, path, carved, pts.size(),
                   s.solids.empty() ? "" : " or within a solid's surface");
  }
  // Two blocks whose lattices share points would stack particles on each other (a block
  // given twice, or blocks that overlap or share a face).
  for (std::size_t i = 0; i < s.fluid_blocks.size(); ++i)
    for (std::size_t j = i + 1; j < s.fluid_blocks.size(); ++j) {
      const FluidBlock &a = s.fluid_blocks[i], &b = s.fluid_blocks[j];
      if (a.shape.kind != ShapeKind::box || b.shape.kind != ShapeKind::box) continue;
      const double tol = 1e-9 * s.dx;
      bool meet = true;
      for (int d = 0; d < D; ++d)
        meet = meet && std::max(a.box.min[d], b.box.min[d]) <= std::min(a.box.max[d], b.box.max[d]) + tol;
      if (!meet) continue;
      std::size_t shared = 0;
      for (const Vec<D>& x : lattice_points<D>(a.box, s.dx, s.lattice)) {
        bool in = true;
        for (int d = 0; d < D; ++d)
          in = in && x[d] >= b.box.min[d] - 0.5 * s.dx && x[d] <= b.box.max[d] + 0.5 * s.dx - tol;
        shared += in ? 1 : 0;
      }
      if (shared == 0) continue;
      const auto [path, at] = block_at(s, raw, j);
      issues.push_back(issue_at(label, at, path,
                                fmt::format("the block {} overlaps geometry.fluid_blocks[{}] {}: {} of their particles "
                                            "would stand within half a dx of each other; make them meet half a dx "
                                            "apart (each block's particles are the centres of its dx cells)",
                                            fmt_box(b.box), i, fmt_box(a.box), shared)));
    }
  for (std::size_t i = 0; i < s.solids.size(); ++i) {
    const Solid& so = s.solids[i];
    const std::string path = fmt::format("geometry.solids[{}]", i);
    const YAML::Node at = raw["geometry"]["solids"][i];
    if (so.shape.kind == ShapeKind::cylinder && so.shape.radius < row)
      issues.push_back(
          issue_at(label, at, path + ".radius",
                   fmt::format("radius {} m is less than a row ({} m): lower dx or enlarge it", so.shape.radius, row)));
    if (so.shape.kind == ShapeKind::file && !so.shape.points.empty()) {
      bool outside = false;
      for (const auto& q : so.shape.points)
        for (int d = 0; d < D; ++d)
          outside = outside || !(q[static_cast<std::size_t>(d)] >= s.domain.min[d] &&
                                 q[static_cast<std::size_t>(d)] <= s.domain.max[d]);
      if (outside)
        spdlog::warn("{}: {}: some of the file's points lie outside the domain {}", label, path, fmt_box(s.domain));
    }
  }
  // A domain given by hand must hold the tank's walls and the fluid, or particles would
  // be removed before they moved.
  if (!raw["domain"].IsDefined()) return;
  Box need = fluid_bounds(s.fluid_blocks, D);
  if (s.has_tank) {
    const double depth = (s.tank_layers - 1) * row;
    for (int d = 0; d < D; ++d) {
      need.min[d] = std::min(need.min[d], s.tank.min[d] - depth);
      need.max[d] = std::max(need.max[d], d == up ? s.tank.max[d] : s.tank.max[d] + depth);
    }
  }
  std::vector<std::string> short_axes;
  for (int d = 0; d < D; ++d) {
    if (s.periodic[static_cast<std::size_t>(d)]) continue;
    const double tol = 1e-9 * s.dx;
    if (s.domain.min[d] > need.min[d] + tol || s.domain.max[d] < need.max[d] - tol) short_axes.push_back(axis_name[d]);
  }
  if (!short_axes.empty())
    issues.push_back(issue_at(
        label, raw["domain"], "domain",
        fmt::format("the domain {} does not hold {} {} (along {}): particles outside it would be removed at once; "
                    "make the domain at least that large, or leave the key out for the default",
                    fmt_box(s.domain), s.has_tank ? "the tank's walls and the fluid," : "the fluid,", fmt_box(need),
                    fmt::join(short_axes, ", "))));
}

// Probes, gauges and force boxes that can never read anything (outside the domain, deep
// in a wall or a solid, a box with no wall particle): warned at the check, by name, since
// they would write NaN or 0 for the whole run. "Deep": beyond 2h, the support of every
// kernel but the Gaussian's, past the wall surface.
template <int D>
void warn_measurements_in(const Scene& s, const std::string& label) {
  const double row = row_spacing(s.dx, s.lattice), reach = 2.0 * s.h, tol = 1e-9 * s.dx;
  const int up = D - 1;
  auto vec = [](const std::array<double, 3>& a) {
    Vec<D> v;
    for (int d = 0; d < D; ++d) v[d] = a[static_cast<std::size_t>(d)];
    return v;
  };
  auto text = [](const Vec<D>& x) { return fmt::format("({:.6g})", fmt::join(x.data(), x.data() + D, ", ")); };
  // How far x lies beyond the tank's wall surface (0 inside); `columns`: the side walls only.
  auto beyond_tank = [&](const Vec<D>& x, bool columns) {
    double depth = 0;
    if (!s.has_tank) return depth;
    for (int d = 0; d < D; ++d) {
      if (s.periodic[static_cast<std::size_t>(d)] || (columns && d == up)) continue;
      depth = std::max(depth, s.tank.min[d] + 0.5 * row - x[d]);
      if (d < up) depth = std::max(depth, x[d] - (s.tank.max[d] - 0.5 * row));
    }
    return depth;
  };
  // Where x cannot read anything, in words; "" where it can.
  auto unreadable = [&](const Vec<D>& x, bool columns) -> std::string {
    for (int d = 0; d < D; ++d)
      if ((!columns || d < up) && (x[d] < s.domain.min[d] - tol || x[d] > s.domain.max[d] + tol))
        return fmt::format("lies outside the domain [{:.6g}] to [{:.6g}]",
                           fmt::join(s.domain.min.begin(), s.domain.min.begin() + D, ", "),
                           fmt::join(s.domain.max.begin(), s.domain.max.begin() + D, ", "));
    if (const double depth = beyond_tank(x, columns); depth > reach)
      return fmt::format("lies {:.4g} m beyond the tank's wall surface, more than 2h = {:.4g} m: no fluid reaches it",
                         depth, reach);
    for (std::size_t k = 0; k < s.solids.size() && !columns; ++k) {
      const Shape& sh = s.solids[k].shape;
      if (sh.kind == ShapeKind::file || s.solids[k].moves() || !in_solid<D>(sh, row, x)) continue;
      if (const double depth = to_surface<D>(sh, row, x).norm(); depth > reach)
        return fmt::format("lies {:.4g} m inside geometry.solids[{}], more than 2h = {:.4g} m: no fluid reaches it",
                           depth, k, reach);
    }
    return "";
  };
  const MeasurementSpec& m = s.measurements;
  for (const Probe& p : m.probes)
    if (const std::string why = unreadable(vec(p.position), false); !why.empty())
      spdlog::warn("{}: measurements.probes '{}' at {} {}: p_{} would be NaN for the whole run", label, p.name,
                   text(vec(p.position)), why, p.name);
  for (const Gauge& g : m.gauges)
    if (const std::string why = unreadable(vec(g.position), true); !why.empty())
      spdlog::warn("{}: measurements.gauges '{}' at {} {}: h_{} would be 0 for the whole run", label, g.name,
                   text(vec(g.position)), why, g.name);
  bool any_box = false;
  for (const ForceRegion& f : m.forces) any_box = any_box || f.solid < 0;
  if (!any_box) return;
  VecArray<D> walls =
      s.has_tank ? tank_wall_points<D>(s.tank, s.tank_layers, s.dx, s.lattice, s.periodic, s.domain) : VecArray<D>();
  const SolidParticles<D> solid = solid_particles<D>(s);
  walls.insert(walls.end(), solid.r.begin(), solid.r.end());
  for (const ForceRegion& f : m.forces) {
    if (f.solid >= 0) continue;
    const bool holds = std::any_of(walls.begin(), walls.end(), [&](const Vec<D>& x) {
      for (int d = 0; d < D; ++d)
        if (x[d] < f.box.min[d] - tol || x[d] > f.box.max[d] + tol) return false;
      return true;
    });
    if (!holds)
      spdlog::warn(
          "{}: measurements.forces '{}' (box [{:.6g}] to [{:.6g}]) holds no wall particle: F_{}_* would be 0 for the "
          "whole run; put the box around the wall rows it should measure",
          label, f.name, fmt::join(f.box.min.begin(), f.box.min.begin() + D, ", "),
          fmt::join(f.box.max.begin(), f.box.max.begin() + D, ", "), f.name);
  }
}

void check_geometry(Scene& s, const YAML::Node& raw, const std::string& label, std::vector<SceneIssue>& issues) {
  if (s.dimension == 2)
    check_geometry_in<2>(s, raw, label, issues);
  else
    check_geometry_in<3>(s, raw, label, issues);
}

// One entry of geometry.fluid or geometry.solids: the keys its shape takes, and nothing
// else; a particle file or a motion series read (relative to the scene's folder).
// Appends issues and returns false where the entry is unusable.
bool read_shape(YAML::Node res, const YAML::Node& raw, const std::string& label, int dim, bool solid,
                const std::string& path, Solid& out, std::vector<SceneIssue>& issues) {
  namespace fs = std::filesystem;
  const std::size_t before = issues.size();
  const std::string kind = res["shape"].as<std::string>();
  Shape& sh = out.shape;
  sh.kind = kind == "plane"
                ? ShapeKind::plane
                : (kind == "cylinder" ? ShapeKind::cylinder : (kind == "file" ? ShapeKind::file : ShapeKind::box));
  static const std::set<std::string> common{"name", "shape", "layers", "motion", "velocity", "floating"};
  const std::map<std::string, std::vector<std::string>> takes{
      {"box", {"min", "max"}},
      {"plane", {"from", "to"}},
      {"cylinder", dim == 3 ? std::vector<std::string>{"centre", "radius", "axis", "span"}
                            : std::vector<std::string>{"centre", "radius"}},
      {"file", {"file"}}};
  const auto& keys = takes.at(kind);
  auto at = [&](const char* key) { return raw[key].IsDefined() ? raw[key] : raw; };
  for (const auto& kv : raw) {
    const std::string key = kv.first.as<std::string>();
    if (common.count(key) || std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
    if (key == "axis" && dim == 3) continue;  // defaulted for every shape; read by cylinders only
    issues.push_back(issue_at(label, kv.first, path + "." + key,
                              fmt::format("a {} takes {} (not {})", kind, fmt::join(keys, ", "), key)));
  }
  for (const auto& key : keys)
    if (!res[key] && key != "axis")
      issues.push_back(issue_at(label, raw, path + "." + key, fmt::format("a {} needs {}", kind, key)));
  if (issues.size() > before) return false;
  const fs::path dir = fs::path(label).parent_path();
  switch (sh.kind) {
    case ShapeKind::box:
      sh.box = box_of(res);
      for (int d = 0; d < dim; ++d)
        if (!(sh.box.max[d] > sh.box.min[d]))
          issues.push_back(
              issue_at(label, raw, path,
                       fmt::format("max[{}] = {} must exceed min[{}] = {}", d, sh.box.max[d], d, sh.box.min[d])));
      break;
    case ShapeKind::plane: {
      sh.from = vec3(res["from"]);
      sh.to = vec3(res["to"]);
      const std::size_t up = static_cast<std::size_t>(dim - 1);
      if (std::hypot(sh.to[0] - sh.from[0], sh.to[up] - sh.from[up]) <= 0)
        issues.push_back(issue_at(label, at("to"), path + ".to", "from and to are the same point in the x-z plane"));
      if (dim == 3 && !(sh.to[1] != sh.from[1]))
        issues.push_back(issue_at(label, at("to"), path + ".to",
                                  "in 3D the y coordinates of from and to bound the ramp's width: make them differ"));
      break;
    }
    case ShapeKind::cylinder:
      sh.centre = vec3(res["centre"]);
      sh.radius = res["radius"].as<double>();
      if (dim == 3) {
        const std::string a = res["axis"].as<std::string>();
        sh.axis = a == "x" ? 0 : (a == "y" ? 1 : 2);
        const YAML::Node span = res["span"];
        if (span.size() != 2 || !(span[1].as<double>() > span[0].as<double>()))
          issues.push_back(issue_at(label, at("span"), path + ".span", "span is [start, end] with end > start, m"));
        else
          sh.span = {span[0].as<double>(), span[1].as<double>()};
      }
      break;
    case ShapeKind::file:
      // Absolute in the resolved scene, which runs again from the results folder (--resume).
      sh.file = fs::absolute(dir / res["file"].as<std::string>()).lexically_normal().string();
      res["file"] = sh.file;
      try {
        sh.points = read_point_file(sh.file, dim).points;
      } catch (const std::exception& e) {
        issues.push_back(issue_at(label, at("file"), path + ".file", e.what()));
      }
      break;
  }
  if (!solid) return issues.size() == before;
  out.layers = res["layers"].as<int>();
  if (res["name"]) out.name = res["name"].as<std::string>();
  if (res["floating"]) {
    out.floating.on = true;
    out.floating.density = res["floating"]["density"].as<double>();
    if (raw["motion"].IsDefined())
      issues.push_back(issue_at(label, raw["motion"], path + ".motion",
                                "a floating body moves by the fluid's forces: give motion or floating, not both"));
    if (sh.kind == ShapeKind::plane)
      issues.push_back(issue_at(label, raw["floating"], path + ".floating",
                                "a plane has no inside to fill: a floating body is a box, a cylinder or a file"));
  }
  const YAML::Node mo = res["motion"];
  if (!mo) return issues.size() == before;
  const YAML::Node mraw = raw["motion"];
  auto mat = [&](const char* key) { return mraw[key].IsDefined() ? mraw[key] : mraw; };
  Motion& m = out.motion;
  const std::string type = mo["type"].as<std::string>();
  m.kind = type == "translate"
               ? Motion::Kind::translate
               : (type == "piston" ? Motion::Kind::piston : (type == "flap" ? Motion::Kind::flap : Motion::Kind::none));
  const std::map<std::string, std::vector<std::string>> mtakes{
      {"none", {}},
      {"translate", {"velocity", "start", "stop"}},
      {"piston", {"amplitude", "period", "direction", "start", "series"}},
      {"flap", {"amplitude", "period", "hinge", "start", "series"}}};
  const auto& mkeys = mtakes.at(type);
  for (const auto& kv : mraw) {
    const std::string key = kv.first.as<std::string>();
    if (key == "type" || std::find(mkeys.begin(), mkeys.end(), key) != mkeys.end()) continue;
    if (key == "start" || key == "direction") continue;  // defaulted keys
    issues.push_back(issue_at(label, kv.first, path + ".motion." + key,
                              fmt::format("motion '{}' takes {} (not {})", type, fmt::join(mkeys, ", "), key)));
  }
  m.start = mo["start"].as<double>();
  if (m.kind == Motion::Kind::translate) {
    if (!mo["velocity"])
      issues.push_back(issue_at(label, mraw, path + ".motion.velocity", "motion 'translate' needs velocity, m/s"));
    else
      m.velocity = vec3(mo["velocity"]);
    if (mo["stop"]) m.stop = mo["stop"].as<double>();
    if (!(m.stop > m.start))
      issues.push_back(issue_at(label, mat("stop"), path + ".motion.stop", "stop must come after start"));
  }
  if (m.kind == Motion::Kind::piston || m.kind == Motion::Kind::flap) {
    const bool sinusoid = mo["amplitude"] || mo["period"];
    if (mo["series"] && sinusoid)
      issues.push_back(
          issue_at(label, mat("series"), path + ".motion", "give either series or amplitude and period, not both"));
    else if (mo["series"]) {
      const std::string column = m.kind == Motion::Kind::piston ? "x" : "angle";
      try {
        const std::string file = fs::absolute(dir / mo["series"].as<std::string>()).lexically_normal().string();
        YAML::Node resolved_motion = mo;
        resolved_motion["series"] = file;                       // absolute, as a particle file's
        const sweep::CsvTable t = sweep::read_csv(file, true);  // every cell a number
        m.series_t = t.column("t");
        m.series_value = t.column(column);
        bool ok = m.series_t.size() >= 2;
        for (std::size_t i = 0; i < m.series_t.size() && ok; ++i)
          ok = std::isfinite(m.series_t[i]) && std::isfinite(m.series_value[i]) &&
               (i == 0 || m.series_t[i] > m.series_t[i - 1]);
        if (!ok)
          throw std::runtime_error(fmt::format("{}: needs at least two rows of finite numbers, t increasing", t.file));
      } catch (const std::exception& e) {
        issues.push_back(issue_at(label, mat("series"), path + ".motion.series", e.what()));
      }
    } else if (!mo["amplitude"] || !mo["period"]) {
      issues.push_back(issue_at(label, mraw, path + ".motion",
                                fmt::format("motion '{}' needs amplitude ({}) and period (s), or a series", type,
                                            m.kind == Motion::Kind::piston ? "m" : "rad")));
    } else {
      m.amplitude = mo["amplitude"].as<double>();
      m.period = mo["period"].as<double>();
    }
    if (m.kind == Motion::Kind::piston) {
      m.direction = vec3(mo["direction"]);
      const double len = std::sqrt(m.direction[0] * m.direction[0] + m.direction[1] * m.direction[1] +
                                   m.direction[2] * m.direction[2]);
      if (!(len > 0))
        issues.push_back(issue_at(label, mat("direction"), path + ".motion.direction", "direction is zero"));
      else
        for (double& c : m.direction) c /= len;
    } else if (!mo["hinge"]) {
      issues.push_back(issue_at(label, mraw, path + ".motion.hinge", "motion 'flap' needs hinge, m"));
    } else {
      m.hinge = vec3(mo["hinge"]);
    }
  }
  return issues.size() == before;
}

Scene build_scene(const YAML::Node& raw_in, const std::string& label, const std::vector<std::string>& overrides,
                  const Registry& registry) {
  YAML::Node raw = raw_in;  // not Clone(): a clone loses the line marks
  if (!raw.IsMap())
    throw SceneError({SceneIssue{label, 1, 1, "", "a scene is a YAML mapping (key: value lines); see configs/"}});
  ValidationContext ctx;
  ctx.file = label;
  ctx.overridden = apply_overrides(raw, overrides);
  // Loaded before validation: each slot's choices and parameters come from the registry.
  std::vector<std::string> plugin_paths;
  const std::shared_ptr<const Registry> reg = registry_with_plugins(raw, label, ctx.overridden, registry, plugin_paths);
  ctx.registry = reg.get();
  // The dimension decides vector lengths: read it first.
  int dim = 2;
  try {
    if (raw["dimension"].IsDefined()) dim = raw["dimension"].as<int>();
  } catch (const YAML::Exception&) {
  }
  if (dim != 2 && dim != 3) dim = 2;  // the validator reports the bad value
  ctx.dimension = dim;
  const YAML::Node res = validate_tree(raw, scene_schema(dim), ctx);

  Scene s;
  s.file = label;
  s.dimension = dim;
  s.resolved = res;
  s.plugin_registry = reg;
  if (!plugin_paths.empty()) {  // absolute: the resolved scene runs again from the results folder
    YAML::Node abs(YAML::NodeType::Sequence);
    for (const auto& p : plugin_paths) abs.push_back(p);
    s.resolved["plugins"] = abs;
  }
  std::vector<SceneIssue> issues;
  if (res["name"]) {
    s.name = res["name"].as<std::string>();
  } else {  // the file's name, as a safe folder name (other characters become _)
    s.name = std::filesystem::path(label).stem().string();
    for (char& c : s.name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.')) c = '_';
    if (s.name.empty() || s.name.front() == '.' || s.name.front() == '-') s.name = "scene_" + s.name;
    if (s.name.size() > 200) s.name.resize(200);
  }
  s.resolved["name"] = s.name;
  // The default output folder is results/NAME: one path component, nothing that climbs
  // out of results/ or that a shell, a CSV or a JSON reader would misread.
  if (const bool safe =
          !s.name.empty() && s.name.size() <= 200 && s.name != "." && s.name != ".." && s.name.front() != '-' &&
          std::all_of(
              s.name.begin(), s.name.end(),
              [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'; });
      !safe)
    issues.push_back(issue_at(ctx.overridden.count("name") ? "--set name" : label,
                              raw["name"].IsDefined() ? raw["name"] : raw, "name",
                              fmt::format("'{}' cannot name the results folder (results/NAME): use 1 to 200 letters, "
                                          "digits, '_', '-' and '.' (not '.' or '..', not starting with '-')",
                                          s.name)));
  s.dx = res["dx"].as<double>();
  s.h = res["h_over_dx"].as<double>() * s.dx;
  s.lattice = res["lattice"].as<std::string>();
  s.gravity = vec3(res["gravity"]);
  const YAML::Node geo = res["geometry"];
  if (geo["tank"]) {
    s.has_tank = true;
    s.tank = box_of(geo["tank"]);
    s.tank_layers = geo["tank"]["layers"].as<int>();
  }
  for (std::size_t i = 0; geo["fluid_blocks"] && i < geo["fluid_blocks"].size(); ++i) {
    const YAML::Node b = geo["fluid_blocks"][i];
    FluidBlock fb;
    fb.box = fb.shape.box = box_of(b);
    fb.velocity = vec3(b["velocity"]);
    s.fluid_blocks.push_back(fb);
  }
  const std::size_t n_blocks = s.fluid_blocks.size();
  for (std::size_t i = 0; geo["fluid"] && i < geo["fluid"].size(); ++i) {
    Solid region;
    if (!read_shape(geo["fluid"][i], raw["geometry"]["fluid"][i], label, dim, false,
                    fmt::format("geometry.fluid[{}]", i), region, issues))
      continue;
    FluidBlock fb;
    fb.shape = region.shape;
    fb.box = dim == 2 ? shape_bounds<2>(fb.shape, 1, 0.0) : shape_bounds<3>(fb.shape, 1, 0.0);
    fb.velocity = vec3(geo["fluid"][i]["velocity"]);
    fb.from_shape = true;
    s.fluid_blocks.push_back(fb);
  }
  for (std::size_t i = 0; geo["solids"] && i < geo["solids"].size(); ++i) {
    Solid solid;
    if (read_shape(geo["solids"][i], raw["geometry"]["solids"][i], label, dim, true,
                   fmt::format("geometry.solids[{}]", i), solid, issues))
      s.solids.push_back(solid);
    else
      s.solids.push_back(Solid{});  // a placeholder keeps indices; the scene is refused anyway
  }
  const int up = dim - 1;
  // A fluid block may be flat (min = max along an axis: a single row of particles there).
  auto check_box = [&](const Box& b, const std::string& path, const YAML::Node& at, bool flat_ok = false) {
    for (int d = 0; d < dim; ++d)
      if (!(b.max[d] > b.min[d]) && !(flat_ok && b.max[d] == b.min[d]))
        issues.push_back(issue_at(label, at, path,
                                  fmt::format("max[{}] = {} must {} min[{}] = {}", d, b.max[d],
                                              flat_ok ? "be at least" : "exceed", d, b.min[d])));
  };
  if (s.has_tank) check_box(s.tank, "geometry.tank", raw["geometry"]["tank"]);
  if (s.fluid_blocks.empty() && issues.empty())
    issues.push_back(issue_at(label, raw["geometry"], "geometry.fluid_blocks",
                              "the scene has no fluid: give geometry.fluid_blocks or geometry.fluid"));
  for (std::size_t i = 0; i < n_blocks; ++i)
    check_box(s.fluid_blocks[i].box, fmt::format("geometry.fluid_blocks[{}]", i), raw["geometry"]["fluid_blocks"][i],
              true);

  // Fluid: rho0 and c0 (given, or coefficient sqrt(g H)).
  const YAML::Node fl = res["fluid"];
  s.rho0 = fl["rho0"].as<double>();
  const double g = std::abs(s.gravity[up]);
  if (fl["c0"] && fl["c0_coefficient"]) {
    issues.push_back(issue_at(label, raw["fluid"], "fluid", "give either c0 or c0_coefficient, not both"));
  } else if (fl["c0"]) {
    s.c0 = fl["c0"].as<double>();
  } else {
    const double coef = fl["c0_coefficient"] ? fl["c0_coefficient"].as<double>() : 10.0;
    double depth = 0;
    if (fl["reference_depth"])
      depth = fl["reference_depth"].as<double>();
    else
      for (const auto& b : s.fluid_blocks)
        depth = std::max(depth, b.box.max[up] - (s.has_tank ? s.tank.min[up] : b.box.min[up]));
    s.c0 = coef * std::sqrt(g * depth);
    if (!(s.c0 > 0))
      issues.push_back(issue_at(label, raw["fluid"], "fluid.c0",
                                "c0 = coefficient sqrt(g H) is not positive (no gravity?): give fluid.c0 in m/s"));
    // The resolved scene gives c0 itself, so that it runs again as it is.
    s.resolved["fluid"].remove("c0_coefficient");
    s.resolved["fluid"].remove("reference_depth");
    s.resolved["fluid"]["c0"] = fmt::format("{}", s.c0);
    spdlog::info("c0 = {} sqrt(g {} m) = {:.6g} m/s", coef, depth, s.c0);
  }

  // Domain: default is the tank (or the fluid) with room above for splashes.
  if (res["domain"]) {
    s.domain = box_of(res["domain"]);
    check_box(s.domain, "domain", raw["domain"]);
    // Periodic axes: the period must hold a whole number of lattice cells, or the
    // lattice would not join up across the faces.
    for (const auto& a : res["domain"]["periodic"]) {
      const std::string name = a.as<std::string>();
      const int d = name == "x" ? 0 : (name == "y" ? 1 : dim - 1);
      s.periodic[static_cast<std::size_t>(d)] = true;
      const double cells = (s.domain.max[d] - s.domain.min[d]) / s.dx;
      if (std::abs(cells - std::round(cells)) > 1e-6 * std::max(1.0, cells))
        issues.push_back(issue_at(label, raw["domain"]["periodic"], "domain.periodic",
                                  fmt::format("the period along {} (max - min = {} m) is not a multiple of dx = {} m",
                                              name, s.domain.max[d] - s.domain.min[d], s.dx)));
    }
  } else {
    Box b = s.has_tank ? enclosing_fluid(s.tank, s.fluid_blocks, dim) : fluid_bounds(s.fluid_blocks, dim);
    const double margin = (s.tank_layers + 1) * s.dx;
    for (int d = 0; d < dim; ++d) {
      b.min[d] -= margin;
      b.max[d] += margin;
    }
    b.max[up] += 0.5 * (b.max[up] - b.min[up]);
    s.domain = b;
    YAML::Node dn;
    for (int d = 0; d < dim; ++d) {  // shortest text that reads back to the same double
      dn["min"].push_back(fmt::format("{}", b.min[d]));
      dn["max"].push_back(fmt::format("{}", b.max[d]));
    }
    dn["min"].SetStyle(YAML::EmitterStyle::Flow);
    dn["max"].SetStyle(YAML::EmitterStyle::Flow);
    dn["periodic"] = YAML::Node(YAML::NodeType::Sequence);  // no periodic axis
    s.resolved["domain"] = dn;
  }
  for (std::size_t i = 0; i < s.fluid_blocks.size(); ++i) {
    const Box& b = s.fluid_blocks[i].box;
    bool inside = true;
    for (int d = 0; d < dim; ++d) inside = inside && b.max[d] > s.domain.min[d] && b.min[d] < s.domain.max[d];
    if (!inside) {
      const auto [path, at] = block_at(s, raw, i);
      issues.push_back(issue_at(label, at, path, "the fluid block lies wholly outside the domain"));
    }
  }

  check_geometry(s, raw, label, issues);

  s.end_time = res["end_time"].as<double>();
  s.max_steps = res["max_steps"].as<long>();
  s.max_lost_per_step = res["max_lost_per_step"].as<long>();
  s.health.max_density_deviation = res["health"]["max_density_deviation"].as<double>();
  s.health.max_through_walls = res["health"]["max_through_walls"].as<long>();
  s.health.min_dt_fraction = res["health"]["min_dt_fraction"].as<double>();
  const YAML::Node out = res["output"];
  s.output_interval = out["interval"].as<double>();
  s.series_interval = out["series_interval"].as<double>();
  if (out["checkpoint_interval"]) {
    s.checkpoint_interval = out["checkpoint_interval"].as<double>();
  } else {
    s.checkpoint_interval = s.end_time / 10;
    s.resolved["output"]["checkpoint_interval"] = fmt::format("{}", s.checkpoint_interval);
  }
  s.write_frames = out["frames"].as<bool>();
  if (out["frame_times"])
    for (const auto& t : out["frame_times"]) s.frame_times.push_back(t.as<double>());
  std::sort(s.frame_times.begin(), s.frame_times.end());
  // Every row, frame and checkpoint is written: a count no run could use is a typo (an
  // interval of 1e-20 s would never leave step 0's output).
  auto too_many = [&](double interval, const char* key, double limit, const char* what) {
    const double count = s.end_time / interval;
    if (!(count <= limit))
      issues.push_back(issue_at(
          ctx.overridden.count(fmt::format("output.{}", key)) ? fmt::format("--set output.{}", key) : label,
          raw["output"][key].IsDefined() ? raw["output"][key] : raw, fmt::format("output.{}", key),
          fmt::format("end_time {} s / {} s makes {:.3g} {}, more than {:.0e}: give an interval of at least {:.3g} s",
                      s.end_time, interval, count, what, limit, s.end_time / limit)));
  };
  too_many(s.series_interval, "series_interval", 1e6, "rows of series.csv");
  if (s.write_frames) too_many(s.output_interval, "interval", 1e5, "frames");
  if (s.checkpoint_interval > 0) too_many(s.checkpoint_interval, "checkpoint_interval", 1e5, "checkpoints");
  for (std::size_t k = 0; k < out["fields"].size(); ++k) {
    const std::string f = out["fields"][k].as<std::string>();
    if (std::find(s.output_fields.begin(), s.output_fields.end(), f) != s.output_fields.end())
      issues.push_back(issue_at(label, raw["output"]["fields"][k], fmt::format("output.fields[{}]", k),
                                fmt::format("'{}' is listed twice: a frame would get two arrays of that name", f)));
    else
      s.output_fields.push_back(f);
  }
  s.output_directory = out["directory"] ? out["directory"].as<std::string>() : "results/" + s.name;
  if (s.output_directory.empty() || s.output_directory.find('\0') != std::string::npos)
    issues.push_back(issue_at(label, raw["output"]["directory"], "output.directory",
                              "is empty: give a folder, or leave the key out for results/NAME"));
  read_measurements(res["measurements"], raw["measurements"], label, dim, s.measurements, issues);
  if (issues.empty()) {
    if (dim == 2)
      warn_measurements_in<2>(s, label);
    else
      warn_measurements_in<3>(s, label);
  }
  // A named solid's force is measured as a region's is: series.csv columns F_NAME_*.
  for (std::size_t k = 0; k < s.solids.size(); ++k) {
    const std::string& name = s.solids[k].name;
    if (name.empty()) continue;
    const YAML::Node at = raw["geometry"]["solids"][k]["name"];
    const std::string path = fmt::format("geometry.solids[{}].name", k);
    const bool column = std::all_of(name.begin(), name.end(),
                                    [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
    const bool taken = std::any_of(s.measurements.forces.begin(), s.measurements.forces.end(),
                                   [&](const ForceRegion& f) { return f.name == name; });
    if (!column)
      issues.push_back(
          issue_at(label, at, path, fmt::format("'{}' is not a column name: use letters, digits and _", name)));
    else if (taken)
      issues.push_back(issue_at(label, at, path,
                                fmt::format("the name '{}' is used twice (solids and measurements.forces share the "
                                            "F_NAME_* columns)",
                                            name)));
    else
      s.measurements.forces.push_back(ForceRegion{name, Box{}, static_cast<int>(k)});
  }
  // series.csv's columns as the run writes them (core/sim/simulation.cpp): names that are
  // distinct may still make one column twice (a probe a_x and a floating body p_a: p_a_x).
  if (issues.empty()) {
    std::map<std::string, std::string> columns;  // column -> what makes it
    for (const char* c : {"t", "dt", "step", "kinetic_energy", "potential_energy", "thermal_energy", "total_energy",
                          "max_speed", "front", "front_joined", "column_height", "mean_pressure_fluid",
                          "mean_pressure_all", "max_density_deviation", "mach", "particles_out", "dt_criterion"})
      columns[c] = "a built-in column";
    auto add = [&](const std::string& column, const std::string& from, const std::string& path) {
      const auto [it, fresh] = columns.emplace(column, from);
      if (!fresh)
        issues.push_back(SceneIssue{label, 0, 0, path,
                                    fmt::format("series.csv would get the column '{}' twice: from {} and from {}; "
                                                "rename one",
                                                column, it->second, from)});
    };
    const MeasurementSpec& ms = s.measurements;
    for (std::size_t k = 0; k < ms.probes.size(); ++k)
      add("p_" + ms.probes[k].name, fmt::format("probe '{}'", ms.probes[k].name),
          fmt::format("measurements.probes[{}].name", k));
    for (std::size_t k = 0; k < ms.gauges.size(); ++k)
      add("h_" + ms.gauges[k].name, fmt::format("gauge '{}'", ms.gauges[k].name),
          fmt::format("measurements.gauges[{}].name", k));
    for (const ForceRegion& f : ms.forces)
      for (const char* axis : {"x", dim == 3 ? "y" : "", "z"})
        if (*axis) add(fmt::format("F_{}_{}", f.name, axis), fmt::format("force '{}'", f.name), "measurements.forces");
    for (std::size_t k = 0; k < s.solids.size(); ++k) {
      if (!s.solids[k].floating.on) continue;
      const std::string n = s.solids[k].name.empty() ? fmt::format("solid{}", k) : s.solids[k].name;
      for (const char* part : {"x", dim == 3 ? "y" : "angle", "z"})
        add(fmt::format("{}_{}", n, part), fmt::format("floating body '{}'", n),
            fmt::format("geometry.solids[{}].name", k));
    }
  }
  check_combinations(res, raw, label, *reg, ctx.overridden, issues);
  // An issue under a key that --set gave is located at that override, not in the file.
  for (SceneIssue& i : issues) {
    if (i.file != label) continue;
    for (const std::string& k : ctx.overridden)
      if (i.path == k || i.path.rfind(k + ".", 0) == 0 || i.path.rfind(k + "[", 0) == 0) {
        i.file = "--set " + k;
        i.line = i.column = 0;
        break;
      }
  }
  if (!issues.empty()) throw SceneError(std::move(issues));
  // Keys in schema order, whichever were filled in after validation.
  YAML::Node ordered(YAML::NodeType::Map);
  for (const auto& f : scene_schema(dim))
    if (s.resolved[f.key]) ordered[f.key] = s.resolved[f.key];
  s.resolved = ordered;
  return s;
}

}  // namespace

BuildContext Scene::build_context() const {
  BuildContext c;
  c.dimension = dimension;
  c.dx = dx;
  c.bcc = lattice == "bcc";
  c.dp = lattice == "bcc" ? (dimension == 2 ? dx / std::sqrt(2.0) : dx * std::sqrt(3.0) / 2.0) : dx;
  c.h = h;
  c.rho0 = rho0;
  c.c0 = c0;
  c.gravity = gravity;
  const int up = dimension - 1;
  double top = 0, bottom = 0;
  for (std::size_t i = 0; i < fluid_blocks.size(); ++i) {
    top = i ? std::max(top, fluid_blocks[i].box.max[up]) : fluid_blocks[i].box.max[up];
    bottom = i ? std::min(bottom, fluid_blocks[i].box.min[up]) : fluid_blocks[i].box.min[up];
  }
  c.still_water_level = top;
  c.floor = has_tank ? floor_z() : bottom;
  return c;
}

std::string Scene::resolved_text() const {
  YAML::Emitter e;
  e << resolved;
  return std::string(e.c_str()) + "\n";
}

namespace {

std::string read_scene_file(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec))
    throw SceneError({SceneIssue{file.string(), 0, 0, "", "is a directory, not a scene file"}});
  // A scene is a page of text; megabytes of it are a wrong file or a generated list no
  // run could use (and would take the parser minutes and gigabytes).
  constexpr std::uintmax_t kMaxBytes = 1 << 20;
  if (const std::uintmax_t size = std::filesystem::file_size(file, ec); !ec && size > kMaxBytes)
    throw SceneError({SceneIssue{file.string(), 0, 0, "",
                                 fmt::format("is {} bytes, more than a scene's limit of {} (1 MiB): is it the right "
                                             "file? Long lists (points, times) belong in files a key names",
                                             size, kMaxBytes)}});
  std::ifstream in(file);
  if (!in)
    throw SceneError(
        {SceneIssue{file.string(), 0, 0, "", "cannot open the scene file (does it exist? is it readable?)"}});
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

YAML::Node parse_scene(const std::string& yaml, const std::string& label) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::ParserException& e) {
    throw SceneError({SceneIssue{label, e.mark.line + 1, e.mark.column + 1, "", "malformed YAML: " + e.msg}});
  }
  std::vector<SceneIssue> twice = duplicate_keys(root, label);
  if (!twice.empty()) throw SceneError(std::move(twice));
  return root;
}

}  // namespace

Scene load_scene(const std::filesystem::path& file, const std::vector<std::string>& overrides,
                 const Registry& registry) {
  return load_scene_text(read_scene_file(file), file.string(), overrides, registry);
}

Scene load_scene_text(const std::string& yaml, const std::string& label, const std::vector<std::string>& overrides,
                      const Registry& registry) {
  return build_scene(parse_scene(yaml, label), label, overrides, registry);
}

std::shared_ptr<const Registry> load_scene_registry(const std::filesystem::path& file, const Registry& registry) {
  std::vector<std::string> paths;
  return registry_with_plugins(parse_scene(read_scene_file(file), file.string()), file.string(), {}, registry, paths);
}

// ---- particle generation ------------------------------------------------------------

namespace {

// Lattice points anchor + (k + offset) dx within box (extended by lo_ext, hi_ext) that
// `keep` accepts. One spacing for every axis: the fluid's lattices and a tank whose walls
// fit it (the arithmetic, and so the bits, of every such scene as before stretching).
template <int D>
void for_lattice(const Box& box, double dx, const std::array<double, 3>& anchor, double offset,
                 const std::array<double, 3>& lo_ext, const std::array<double, 3>& hi_ext, VecArray<D>& out,
                 const auto& keep) {
  const double tol = 1e-9 * dx;
  std::array<long, 3> k0{0, 0, 0}, k1{0, 0, 0};
  for (int d = 0; d < D; ++d) {
    k0[d] = static_cast<long>(std::ceil((box.min[d] - lo_ext[d] - anchor[d] - offset * dx - tol) / dx));
    k1[d] = static_cast<long>(std::floor((box.max[d] + hi_ext[d] - anchor[d] - offset * dx + tol) / dx));
  }
  std::array<long, 3> k{k0[0], D > 1 ? k0[1] : 0, D > 2 ? k0[2] : 0};
  const long kz1 = D > 2 ? k1[2] : 0, ky1 = D > 1 ? k1[1] : 0;
  for (k[2] = D > 2 ? k0[2] : 0; k[2] <= kz1; ++k[2])
    for (k[1] = D > 1 ? k0[1] : 0; k[1] <= ky1; ++k[1])
      for (k[0] = k0[0]; k[0] <= k1[0]; ++k[0]) {
        Vec<D> p;
        for (int d = 0; d < D; ++d) p[d] = anchor[d] + (static_cast<double>(k[d]) + offset) * dx;
        if (keep(p)) out.push_back(p);
      }
}

// The same with a spacing per axis (a tank whose side walls' columns are stretched to fit).
// Kept apart from the one-spacing loop on purpose: one template for both (a spacing per
// axis read through a lambda) lets GCC contract the multiply-add differently, moving wall
// positions by 1 ulp and the bits of every scene (measured on SPHERIC test 2 and the box).
template <int D>
void for_lattice(const Box& box, const std::array<double, 3>& step, const std::array<double, 3>& anchor, double offset,
                 const std::array<double, 3>& lo_ext, const std::array<double, 3>& hi_ext, VecArray<D>& out,
                 const auto& keep) {
  std::array<long, 3> k0{0, 0, 0}, k1{0, 0, 0};
  for (int d = 0; d < D; ++d) {
    const double tol = 1e-9 * step[d];
    k0[d] = static_cast<long>(std::ceil((box.min[d] - lo_ext[d] - anchor[d] - offset * step[d] - tol) / step[d]));
    k1[d] = static_cast<long>(std::floor((box.max[d] + hi_ext[d] - anchor[d] - offset * step[d] + tol) / step[d]));
  }
  std::array<long, 3> k{k0[0], D > 1 ? k0[1] : 0, D > 2 ? k0[2] : 0};
  const long kz1 = D > 2 ? k1[2] : 0, ky1 = D > 1 ? k1[1] : 0;
  for (k[2] = D > 2 ? k0[2] : 0; k[2] <= kz1; ++k[2])
    for (k[1] = D > 1 ? k0[1] : 0; k[1] <= ky1; ++k[1])
      for (k[0] = k0[0]; k[0] <= k1[0]; ++k[0]) {
        Vec<D> p;
        for (int d = 0; d < D; ++d) p[d] = anchor[d] + (static_cast<double>(k[d]) + offset) * step[d];
        if (keep(p)) out.push_back(p);
      }
}

}  // namespace

template <int D>
VecArray<D> lattice_points(const Box& box, double dx, const std::string& lattice) {
  VecArray<D> out;
  const std::array<double, 3> zero{0, 0, 0};
  auto all = [](const Vec<D>&) { return true; };
  for_lattice<D>(box, dx, box.min, 0.0, zero, zero, out, all);
  if (lattice == "bcc") for_lattice<D>(box, dx, box.min, 0.5, zero, zero, out, all);
  return out;
}

template <int D>
VecArray<D> tank_wall_points(const Box& tank_in, int layers, double dx, const std::string& lattice,
                             const std::array<bool, 3>& periodic, const Box& period) {
  const bool bcc = lattice == "bcc";
  const double row = row_spacing(dx, lattice);
  const double depth = (layers - 1) * row;
  const double tol = 1e-9 * dx;
  Box tank = tank_in;
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0}, step{dx, dx, dx};
  for (int d = 0; d < D; ++d) {
    if (periodic[d]) {  // one period, the point at period.max being the image of period.min
      tank.min[d] = period.min[d];
      tank.max[d] = period.max[d] - 0.25 * dx;
      continue;
    }
    // Side axes: columns spaced so that both side walls' rows stand on their faces.
    if (d < D - 1) step[d] = tank_column_spacing(tank, d, dx, lattice);
    const double side_depth = step[d] == dx ? depth : depth * (step[d] / dx);
    lo[d] = side_depth;
    hi[d] = d == D - 1 ? 0.0 : side_depth;  // open top
  }
  // A point is wall if it is not strictly inside the tank (floor and sides only).
  auto wall = [&](const Vec<D>& p) {
    for (int d = 0; d < D; ++d) {
      if (periodic[d]) continue;
      if (p[d] < tank.min[d] + tol) return true;
      if (d < D - 1 && p[d] > tank.max[d] - tol) return true;
    }
    return false;
  };
  VecArray<D> out;
  if (step == std::array<double, 3>{dx, dx, dx}) {
    for_lattice<D>(tank, dx, tank.min, 0.0, lo, hi, out, wall);
    if (bcc) for_lattice<D>(tank, dx, tank.min, 0.5, lo, hi, out, wall);
  } else {
    for_lattice<D>(tank, step, tank.min, 0.0, lo, hi, out, wall);
    if (bcc) for_lattice<D>(tank, step, tank.min, 0.5, lo, hi, out, wall);
  }
  return out;
}

double tank_column_spacing(const Box& tank, int d, double dx, const std::string& lattice) {
  const double row = row_spacing(dx, lattice);
  const double extent = tank.max[d] - tank.min[d];
  const double rows = std::max(1.0, std::round(extent / row));
  if (std::abs(extent - rows * row) <= 1e-9 * dx) return dx;
  return dx * (extent / (rows * row));
}

template <int D>
VecArray<D> tank_wall_surface(const VecArray<D>& walls, const Box& tank, double offset,
                              const std::array<bool, 3>& periodic) {
  VecArray<D> out(walls.size());
  for (std::size_t i = 0; i < walls.size(); ++i) {
    Vec<D> q = walls[i];  // nearest point of the region the surface encloses
    for (int d = 0; d < D; ++d) {
      if (periodic[static_cast<std::size_t>(d)]) continue;
      q[d] = std::max(q[d], tank.min[d] + offset);
      if (d < D - 1) q[d] = std::min(q[d], tank.max[d] - offset);
    }
    out[i] = q - walls[i];
    if (!(out[i].norm() > 1e-9 * offset))
      throw std::invalid_argument(fmt::format("wall particle {} at ({}) lies inside the tank's wall surface", i,
                                              fmt::join(walls[i].data(), walls[i].data() + D, ", ")));
  }
  return out;
}

template <int D>
std::vector<char> carved_mask(const Scene& s, const VecArray<D>& pts) {
  const double row = row_spacing(s.dx, s.lattice);
  std::vector<PointIndex> near(s.solids.size());
  for (std::size_t k = 0; k < s.solids.size(); ++k)
    if (s.solids[k].shape.kind == ShapeKind::file) near[k] = build_point_index(s.solids[k].shape.points, row);
  std::vector<char> mask(pts.size(), 0);
  const auto n = static_cast<long>(pts.size());
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const Vec<D>& x = pts[static_cast<std::size_t>(i)];
    bool out = s.has_tank && beyond_tank_surface<D>(s.tank, row, s.periodic, x);
    for (std::size_t k = 0; k < s.solids.size() && !out; ++k) out = in_solid<D>(s.solids[k].shape, row, x, &near[k]);
    mask[static_cast<std::size_t>(i)] = out ? 1 : 0;
  }
  return mask;
}

template <int D>
SolidParticles<D> solid_particles(const Scene& s) {
  SolidParticles<D> out;
  const double row = row_spacing(s.dx, s.lattice);
  for (std::size_t k = 0; k < s.solids.size(); ++k) {
    const Solid& so = s.solids[k];
    for (const Vec<D>& x : solid_points<D>(so.shape, so.particle_layers(), s.dx, s.lattice)) {
      // Where the tank's walls or an earlier solid already are, a particle would double them.
      bool taken = s.has_tank && in_tank_solid<D>(s.tank, s.tank_layers, row, s.periodic, x);
      for (std::size_t j = 0; j < k && !taken; ++j) {
        const PointIndex none;
        taken = s.solids[j].shape.kind != ShapeKind::file && in_solid<D>(s.solids[j].shape, row, x, &none);
      }
      if (taken) continue;
      out.r.push_back(x);
      out.solid.push_back(static_cast<std::uint32_t>(k));
      out.surface.push_back(has_surface(so.shape) ? to_surface<D>(so.shape, row, x) : Vec<D>::Zero());
    }
  }
  return out;
}

template <int D>
std::vector<std::string> tank_row_problems(const Box& tank, int layers, double dx, const std::string& lattice,
                                           const std::array<bool, 3>& periodic, const VecArray<D>& walls) {
  const char* axis_name[3] = {"x", D == 2 ? "z" : "y", "z"};
  const double row = row_spacing(dx, lattice), tol = 1e-9 * dx;
  std::vector<std::string> out;
  for (int d = 0; d < D; ++d) {
    if (periodic[static_cast<std::size_t>(d)]) continue;
    const double step = d < D - 1 ? tank_column_spacing(tank, d, dx, lattice) : dx;
    const double row_d = row * (step / dx);
    // The faces: min (the floor along the last axis) and, for side axes, max; each with
    // `layers` rows outwards from the face, row_d apart, and no wall particle between.
    for (int side = 0; side < (d < D - 1 ? 2 : 1); ++side) {
      const double face = side == 0 ? tank.min[d] : tank.max[d], out_dir = side == 0 ? -1.0 : 1.0;
      std::vector<int> count(static_cast<std::size_t>(layers), 0);
      long stray = 0;
      for (const Vec<D>& x : walls) {
        const double depth = (x[d] - face) * out_dir;  // >= 0 behind the face
        if (depth < -tol) continue;
        const double k = depth / row_d;
        const long n = std::lround(k);
        if (std::abs(k - static_cast<double>(n)) * row_d <= tol && n < layers)
          ++count[static_cast<std::size_t>(n)];
        else
          ++stray;
      }
      for (int n = 0; n < layers; ++n)
        if (count[static_cast<std::size_t>(n)] == 0)
          out.push_back(fmt::format("the wall at {} = {} m has no row {} ({} m)", axis_name[d], face, n + 1,
                                    face + out_dir * n * row_d));
      if (stray > 0)
        out.push_back(fmt::format("{} wall particles behind the wall at {} = {} m stand off its rows", stray,
                                  axis_name[d], face));
    }
  }
  return out;
}

template std::vector<std::string> tank_row_problems<2>(const Box&, int, double, const std::string&,
                                                       const std::array<bool, 3>&, const VecArray<2>&);
template std::vector<std::string> tank_row_problems<3>(const Box&, int, double, const std::string&,
                                                       const std::array<bool, 3>&, const VecArray<3>&);
std::vector<std::string> tank_row_problems(const Scene& s) {
  if (!s.has_tank) return {};
  if (s.dimension == 2)
    return tank_row_problems<2>(s.tank, s.tank_layers, s.dx, s.lattice, s.periodic,
                                tank_wall_points<2>(s.tank, s.tank_layers, s.dx, s.lattice, s.periodic, s.domain));
  return tank_row_problems<3>(s.tank, s.tank_layers, s.dx, s.lattice, s.periodic,
                              tank_wall_points<3>(s.tank, s.tank_layers, s.dx, s.lattice, s.periodic, s.domain));
}

template std::vector<char> carved_mask<2>(const Scene&, const VecArray<2>&);
template std::vector<char> carved_mask<3>(const Scene&, const VecArray<3>&);
template SolidParticles<2> solid_particles<2>(const Scene&);
template SolidParticles<3> solid_particles<3>(const Scene&);
template VecArray<2> tank_wall_surface<2>(const VecArray<2>&, const Box&, double, const std::array<bool, 3>&);
template VecArray<3> tank_wall_surface<3>(const VecArray<3>&, const Box&, double, const std::array<bool, 3>&);
template VecArray<2> lattice_points<2>(const Box&, double, const std::string&);
template VecArray<3> lattice_points<3>(const Box&, double, const std::string&);
template VecArray<2> tank_wall_points<2>(const Box&, int, double, const std::string&, const std::array<bool, 3>&,
                                         const Box&);
template VecArray<3> tank_wall_points<3>(const Box&, int, double, const std::string&, const std::array<bool, 3>&,
                                         const Box&);

}  // namespace sph
