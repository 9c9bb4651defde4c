// The plugin registry (core/registry, plugins/builtin_plugins.cpp) and scene validation
// (core/config, core/scene): every registration present and buildable, and every kind of
// scene error reported with file, line, key path and a useful message.
#include <algorithm>
#include <any>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include <yaml-cpp/yaml.h>
#include "plugins/diffusion/density_diffusion.hpp"
#include "plugins/tensile/tensile_correction.hpp"

#include "core/config/errors.hpp"
#include "core/config/text_match.hpp"
#include "core/config/yaml_schema.hpp"
#include "core/physics/slots.hpp"
#include "core/registry/registry.hpp"
#include "core/scene/scene.hpp"
#include "core/sim/simulation.hpp"
#include "plugins/kernels/kernel.hpp"
#include "plugins/viscosity/viscosity.hpp"

using namespace sph;

namespace {

// ---- the registry -------------------------------------------------------------------

// The built-in plugins, slot by slot (plugins/builtin_plugins.cpp), sorted.
const std::map<std::string, std::vector<std::string>> kExpectedPlugins = {
    {"boundary", {"dbc", "mdbc", "repulsive_monaghan", "repulsive_monaghan_kos"}},
    {"density", {"continuity", "summation"}},
    {"density_diffusion", {"antuono", "fourtakas", "molteni", "none"}},
    {"kernel_correction", {"kc", "kgc", "none"}},
    {"riemann_solver", {"conservative", "non_conservative", "none"}},
    {"density_filter", {"mls", "none", "shepard"}},
    {"eos", {"ideal_gas", "morris", "tait"}},
    {"energy", {"none", "thermal"}},
    {"integrator", {"beeman", "predictor_corrector", "symplectic", "verlet"}},
    {"kernel", {"cubic_spline", "gaussian", "quadratic", "wendland"}},
    {"shifting", {"fickian", "none"}},
    {"tensile_correction", {"monaghan", "none"}},
    {"time_step", {"fixed", "variable"}},
    {"viscosity", {"artificial", "laminar", "laminar_sps", "none"}},
    {"wall_friction", {"log_law", "none"}},
    {"xsph", {"monaghan", "none"}},
};

// Parameters that have no default, with a plausible value, per "slot.name".
const std::map<std::string, std::string> kRequiredParams = {
    {"time_step.fixed", "{dt: 1.0e-4}"},
};

BuildContext plausible_context(int dim) {
  BuildContext c;
  c.dimension = dim;
  c.h = 0.039;
  c.dx = 0.03;
  c.dp = 0.03;
  c.rho0 = 1000;
  c.c0 = 44.3;
  c.gravity = {0, 0, -9.81};
  return c;
}

// Checks that `made` is what the slot's header says, for dimension D, and that the
// parameters and the build context reached the object.
template <int D>
void check_product(const std::string& slot, const std::string& name, const std::any& made, const BuildContext& c) {
  CAPTURE(slot);
  CAPTURE(name);
  CAPTURE(D);
  if (slot == "kernel") {
    const auto* k = std::any_cast<Kernel<D>>(&made);
    REQUIRE(k != nullptr);
    CHECK(kernel_support<D>(*k) == doctest::Approx(2.0 * c.h));
    return;
  }
  if (slot == "eos") {
    const auto* e = std::any_cast<std::shared_ptr<EquationOfState>>(&made);
    REQUIRE(e != nullptr);
    REQUIRE(*e != nullptr);
    if (name == "ideal_gas") {  // default absolute (gauge: false), e0 = c0^2 / (gamma (gamma - 1)), gamma = 1.4
      CHECK((*e)->uses_energy());
      const double e0 = c.c0 * c.c0 / (1.4 * 0.4);
      CHECK((*e)->initial_energy() == doctest::Approx(e0));
      CHECK((*e)->pressure(c.rho0) == doctest::Approx(0.4 * c.rho0 * e0));
      CHECK((*e)->pressure((*e)->density(5000.0)) - (*e)->pressure(c.rho0) == doctest::Approx(5000.0));
      std::vector<double> rho{c.rho0}, en{e0}, p(1), cs(1);
      (*e)->apply(rho, en, p, cs);
      CHECK(cs[0] == doctest::Approx(c.c0));  // the sound speed at the start is c0
      return;
    }
    CHECK_FALSE((*e)->uses_energy());
    CHECK((*e)->pressure(c.rho0) == doctest::Approx(0.0));
    if (name == "tait") {  // the default gamma = 7: B = c0^2 rho0 / 7
      const double b = c.c0 * c.c0 * c.rho0 / 7.0;
      CHECK((*e)->pressure(1.01 * c.rho0) == doctest::Approx(b * (std::pow(1.01, 7.0) - 1.0)));
    } else {  // morris: c0^2 (rho - rho0)
      CHECK((*e)->pressure(1.01 * c.rho0) == doctest::Approx(c.c0 * c.c0 * 0.01 * c.rho0));
    }
    CHECK((*e)->density((*e)->pressure(1.02 * c.rho0)) == doctest::Approx(1.02 * c.rho0));
    return;
  }
  if (slot == "viscosity") {
    const auto* v = std::any_cast<Viscosity>(&made);
    REQUIRE(v != nullptr);
    if (name == "artificial") {
      REQUIRE(std::holds_alternative<ArtificialViscosity>(*v));
      const auto& a = std::get<ArtificialViscosity>(*v);
      CHECK(a.alpha == doctest::Approx(0.3));
      CHECK(a.beta == 0.0);
      CHECK(a.h == doctest::Approx(c.h));
      CHECK(a.eta2 == doctest::Approx(0.01 * c.h * c.h));
    } else if (name == "laminar") {
      REQUIRE(std::holds_alternative<LaminarViscosity>(*v));
      CHECK(std::get<LaminarViscosity>(*v).nu == 1e-6);
    } else if (name == "laminar_sps") {
      REQUIRE(std::holds_alternative<LaminarSpsViscosity>(*v));
      const auto& l = std::get<LaminarSpsViscosity>(*v);
      CHECK(l.nu == 1e-6);
      CHECK(l.cs == 0.12);
      CHECK(l.ci == 0.0066);
      CHECK(l.dp == c.dp);  // the filter width
      // Relative checks (Approx's default scale 1 would make them absolute).
      CHECK(l.smag == doctest::Approx(0.12 * 0.12 * c.dp * c.dp).scale(0.0));
      CHECK(l.blin == doctest::Approx(2.0 / 3.0 * 0.0066 * c.dp * c.dp).scale(0.0));
    } else {
      CHECK(std::holds_alternative<NoViscosity>(*v));
    }
    return;
  }
  if (slot == "density_diffusion") {
    const auto* d = std::any_cast<DensityDiffusion>(&made);
    REQUIRE(d != nullptr);
    if (name == "molteni") CHECK(std::get<MolteniDiffusion>(*d).coef == doctest::Approx(0.2 * c.h * c.c0));
    if (name == "fourtakas") CHECK(std::get<FourtakasDiffusion>(*d).coef == doctest::Approx(0.2 * c.h * c.c0));
    if (name == "antuono") CHECK(std::get<AntuonoDiffusion>(*d).coef == doctest::Approx(0.2 * c.h * c.c0));
    if (name == "none") CHECK(std::holds_alternative<NoDiffusion>(*d));
    return;
  }
  if (slot == "kernel_correction") {
    const auto* k = std::any_cast<KernelCorrection>(&made);
    REQUIRE(k != nullptr);
    using M = KernelCorrection::Mode;
    CHECK(k->mode == (name == "kc" ? M::kc : name == "kgc" ? M::kgc : M::none));
    return;
  }
  if (slot == "riemann_solver") {
    const auto* rs = std::any_cast<RiemannSettings>(&made);
    REQUIRE(rs != nullptr);
    using S = RiemannSettings::Scheme;
    CHECK(rs->scheme == (name == "conservative"       ? S::conservative
                         : name == "non_conservative" ? S::non_conservative
                                                      : S::none));
    if (name != "none") {
      CHECK(rs->limiter);
      CHECK(rs->beta == 1.0);
    }
    return;
  }
  if (slot == "tensile_correction") {
    const auto* t = std::any_cast<TensileCorrection>(&made);
    REQUIRE(t != nullptr);
    if (name == "monaghan") {
      CHECK(std::get<MonaghanTensile>(*t).dp == doctest::Approx(c.dp));
      CHECK(std::get<MonaghanTensile>(*t).n == 4);
    }
    return;
  }
  if (slot == "energy") {
    const auto* e = std::any_cast<EnergySettings>(&made);
    REQUIRE(e != nullptr);
    CHECK(e->thermal == (name == "thermal"));
    return;
  }
  if (slot == "density") {
    if constexpr (D >= 2) {
      const auto* m = std::any_cast<std::shared_ptr<DensityModel<D>>>(&made);
      REQUIRE(m != nullptr);
      CHECK((*m)->summation() == (name == "summation"));
    }
    return;
  }
  if (slot == "xsph") {
    const auto* x = std::any_cast<XsphSettings>(&made);
    REQUIRE(x != nullptr);
    CHECK(x->eps == doctest::Approx(name == "monaghan" ? 0.5 : 0.0));
    return;
  }
  if constexpr (D >= 2) {
    State<D> s;
    s.h = c.h;
    s.c0 = c.c0;
    s.rho0 = c.rho0;
    if (slot == "density_filter") {
      const auto* f = std::any_cast<std::shared_ptr<DensityFilter<D>>>(&made);
      REQUIRE(f != nullptr);
      REQUIRE(*f != nullptr);
      CHECK((*f)->every() == (name == "none" ? 0 : 30));
      return;
    }
    if (slot == "shifting") {
      const auto* sh = std::any_cast<std::shared_ptr<ParticleShifting<D>>>(&made);
      REQUIRE(sh != nullptr);
      REQUIRE(*sh != nullptr);
      CHECK((*sh)->active() == (name == "fickian"));
      return;
    }
    if (slot == "boundary") {
      const auto* b = std::any_cast<std::shared_ptr<BoundaryModel<D>>>(&made);
      REQUIRE(b != nullptr);
      REQUIRE(*b != nullptr);
      // Walls evolve by continuity only with DBC; repulsive walls leave the pair loops.
      CHECK((*b)->walls_evolve_density(s) == (name == "dbc"));  // density_every = 1 by default
      CHECK((*b)->walls_in_pairs() == (name == "dbc" || name == "mdbc"));
      CHECK((*b)->uses_wall_geometry() == (name == "mdbc" || name == "repulsive_monaghan_kos"));
      if (name == "dbc") {
        s.walls.rho = {900.0, 1010.0};
        (*b)->after_update(s, WendlandQuintic<D>(c.h));  // clamp_density_to_rho0 = true by default
        CHECK(s.walls.rho[0] == doctest::Approx(c.rho0));
        CHECK(s.walls.rho[1] == doctest::Approx(1010.0));
      }
      return;
    }
    if (slot == "wall_friction") {
      const auto* w = std::any_cast<std::shared_ptr<WallFriction<D>>>(&made);
      REQUIRE(w != nullptr);
      REQUIRE(*w != nullptr);
      CHECK((*w)->active() == (name == "log_law"));
      CHECK((*w)->uses_wall_geometry() == (name == "log_law"));
      return;
    }
    if (slot == "integrator") {
      const auto* i = std::any_cast<std::shared_ptr<Integrator<D>>>(&made);
      REQUIRE(i != nullptr);
      REQUIRE(*i != nullptr);
      CHECK((*i)->rhs_per_step() == (name == "verlet" ? 1 : 2));
      return;
    }
    if (slot == "time_step") {
      const auto* t = std::any_cast<std::shared_ptr<TimeStepControl<D>>>(&made);
      REQUIRE(t != nullptr);
      REQUIRE(*t != nullptr);
      const TimeStepChoice ch = (*t)->next(s);  // no forces yet: the acoustic bound
      if (name == "fixed")
        CHECK(ch.dt == doctest::Approx(1.0e-4));
      else
        CHECK(ch.dt == doctest::Approx(0.2 * c.h / c.c0));
      return;
    }
  }
  FAIL("no check for a ", slot, " plugin in ", D, "D: add one to check_product");
}

// ---- scenes -------------------------------------------------------------------------

// A small valid scene with the structure of configs/dambreak_box.yaml.
const std::string kScene = R"(schema_version: 1
name: test_scene
dimension: 2
dx: 0.03
h_over_dx: 1.3
lattice: cubic
fluid:
  rho0: 1000
  c0: 44.3
gravity: [0, -9.81]
geometry:
  tank:
    min: [0.015, 0.015]
    max: [1.0, 1.0]
    layers: 2
  fluid_blocks:
    - min: [0.03, 0.03]
      max: [0.3, 0.6]
physics:
  kernel: wendland
  eos: {type: tait}
  density: continuity
  viscosity: {type: artificial, alpha: 0.3}
  density_filter: none
  boundary: {type: dbc}
  xsph: none
integrator: predictor_corrector
time_step: {type: variable, cfl: 0.2}
end_time: 0.1
output:
  interval: 0.05
)";

// kScene with the line `from` (whole line, without newline) replaced by `to` ("" deletes it).
std::string with_line(const std::string& from, const std::string& to, const std::string& base = kScene) {
  const std::string needle = from + "\n";
  const std::size_t at = base.find(needle);
  REQUIRE_MESSAGE(at != std::string::npos, "line not in the scene: ", from);
  std::string out = base;
  out.replace(at, needle.size(), to.empty() ? "" : to + "\n");
  return out;
}

// 1-based line of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  REQUIRE(at != std::string::npos);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

// The issues of a scene that must fail.
std::vector<SceneIssue> issues_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    load_scene_text(text, "test.yaml", overrides);
  } catch (const SceneError& e) {
    REQUIRE(!e.issues().empty());
    // what() carries every issue, formatted.
    for (const auto& i : e.issues()) CHECK(std::string(e.what()).find(i.format()) != std::string::npos);
    return e.issues();
  }
  FAIL("the scene was accepted");
  return {};
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

// ---- registry -----------------------------------------------------------------------

TEST_CASE("builtin registry lists exactly the expected plugins in every slot") {
  const Registry& reg = builtin_registry();
  std::vector<std::string> slots;
  for (const auto& [slot, names] : kExpectedPlugins) slots.push_back(slot);
  CHECK(reg.slots() == slots);
  for (const auto& [slot, names] : kExpectedPlugins) {
    CAPTURE(slot);
    CHECK(reg.has_slot(slot));
    CHECK(reg.names(slot) == names);
    CHECK_FALSE(reg.slot_doc(slot).empty());
    for (const auto& name : names) {
      const PluginEntry* e = reg.find(slot, name);
      REQUIRE(e != nullptr);
      CHECK(&reg.get(slot, name) == e);
      CHECK(e->slot == slot);
      CHECK(e->name == name);
      CHECK_FALSE(e->summary.empty());
      CHECK(static_cast<bool>(e->make));
      CHECK_FALSE(e->dimensions.empty());
      for (const auto& param : e->params) {  // `sph plugins` prints these: each documented
        CAPTURE(param.key);
        CHECK_FALSE(param.doc.empty());
        CHECK((param.fallback.has_value() || param.required));
      }
    }
  }
  CHECK(reg.find("kernel", "no_such_kernel") == nullptr);
  CHECK(reg.find("no_such_slot", "wendland") == nullptr);
  CHECK_THROWS_AS(reg.get("kernel", "no_such_kernel"), std::logic_error);
  CHECK(reg.names("no_such_slot").empty());
}

TEST_CASE("every plugin builds from its defaults in every dimension it declares") {
  const Registry& reg = builtin_registry();
  int built = 0;
  for (const auto& slot : reg.slots())
    for (const auto& name : reg.names(slot)) {
      const PluginEntry& e = reg.get(slot, name);
      const std::string key = slot + "." + name;
      YAML::Node in = YAML::Load(kRequiredParams.count(key) ? kRequiredParams.at(key) : "{}");
      in["type"] = name;
      // A parameter without a default must be listed in kRequiredParams.
      for (const auto& f : e.params)
        if (f.required && !f.fallback) CHECK_MESSAGE(kRequiredParams.count(key), key, " requires ", f.key);
      for (int dim : e.dimensions) {
        CAPTURE(key);
        CAPTURE(dim);
        REQUIRE(e.supports(dim));
        ValidationContext ctx;
        ctx.file = "test";
        ctx.registry = &reg;
        ctx.dimension = dim;
        std::vector<SceneIssue> issues;
        const YAML::Node resolved = validate_plugin(in, slot, "physics." + slot, ctx, issues);
        for (const auto& i : issues) MESSAGE(i.format());
        REQUIRE(issues.empty());
        REQUIRE(resolved.IsMap());
        CHECK(resolved["type"].as<std::string>() == name);
        // Every parameter with a default is filled in.
        for (const auto& f : e.params)
          if (f.fallback) CHECK_MESSAGE(resolved[f.key].IsDefined(), "default of ", f.key, " missing");
        const BuildContext bc = plausible_context(dim);
        std::any made;
        REQUIRE_NOTHROW(made = e.make(Params(resolved), bc));
        REQUIRE(made.has_value());
        switch (dim) {
          case 1:
            check_product<1>(slot, name, made, bc);
            break;
          case 2:
            check_product<2>(slot, name, made, bc);
            break;
          case 3:
            check_product<3>(slot, name, made, bc);
            break;
          default:
            FAIL("dimension ", dim);
        }
        // Registry::build gives the same through the typed interface.
        if (slot == "kernel" && dim == 2) CHECK_NOTHROW(reg.build<Kernel<2>>(slot, resolved, bc));
        ++built;
      }
    }
  // Every plugin was built once in each dimension it declares.
  std::size_t declared = 0;
  for (const auto& [slot, names] : kExpectedPlugins)
    for (const auto& name : names) declared += reg.get(slot, name).dimensions.size();
  CHECK(built == declared);
}

TEST_CASE("registry rejects duplicates, unknown slots and missing factories") {
  Registry r;
  r.add_slot("kernel", "smoothing kernel");
  auto entry = [](std::string name) {
    PluginEntry e;
    e.slot = "kernel";
    e.name = std::move(name);
    e.summary = "test";
    e.make = [](const Params&, const BuildContext&) { return std::any(1); };
    return e;
  };
  REQUIRE_NOTHROW(r.add(entry("a")));
  CHECK_THROWS_AS(r.add(entry("a")), std::logic_error);
  CHECK(r.names("kernel") == std::vector<std::string>{"a"});
  PluginEntry other = entry("b");
  other.slot = "eos";
  CHECK_THROWS_AS(r.add(other), std::logic_error);
  PluginEntry no_factory = entry("c");
  no_factory.make = nullptr;
  CHECK_THROWS_AS(r.add(no_factory), std::logic_error);
  REQUIRE_NOTHROW(r.add(entry("b")));
  CHECK(r.names("kernel") == std::vector<std::string>{"a", "b"});
  // The duplicate did not replace the first entry's factory.
  CHECK(std::any_cast<int>(r.get("kernel", "a").make(Params(), BuildContext{})) == 1);
}

// ---- text matching ------------------------------------------------------------------

TEST_CASE("edit_distance is the Levenshtein distance") {
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("abc", "") == 3);
  CHECK(edit_distance("", "abcd") == 4);
  CHECK(edit_distance("wendland", "wendland") == 0);
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("sitting", "kitten") == 3);
  CHECK(edit_distance("flaw", "lawn") == 2);
  CHECK(edit_distance("wendlnd", "wendland") == 1);    // a deletion
  CHECK(edit_distance("wendlanda", "wendland") == 1);  // an insertion
  CHECK(edit_distance("wemdland", "wendland") == 1);   // a substitution
  CHECK(edit_distance("ab", "ba") == 2);               // no transpositions
  CHECK(edit_distance("A", "a") == 1);                 // case-sensitive
  CHECK(edit_distance("intention", "execution") == 5);
}

TEST_CASE("closest_match suggests only plausible typos") {
  const std::vector<std::string> kernels{"wendland", "cubic_spline", "gaussian"};
  CHECK(closest_match("wendlnd", kernels) == "wendland");
  CHECK(closest_match("gausian", kernels) == "gaussian");
  CHECK(closest_match("cubic", kernels) == "");  // 7 edits away
  CHECK(closest_match("xyz", kernels) == "");
  CHECK(closest_match("wendland", {}) == "");
  // Threshold max(2, |word| / 3): 2 edits for short words, more for long ones.
  CHECK(closest_match("ab", {"xy"}) == "xy");                                // distance 2 <= 2
  CHECK(closest_match("abc", {"xyz"}) == "");                                // distance 3 > 2
  CHECK(closest_match("abcdefghijkl", {"abcdefghwxyz"}) == "abcdefghwxyz");  // 4 <= 12/3
  CHECK(closest_match("abcdefghijkl", {"abcdefgvwxyz"}) == "");              // 5 > 4
  // The closest wins; ties go to the first.
  CHECK(closest_match("alpah", {"beta", "alpha"}) == "alpha");
  CHECK(closest_match("abc", {"abd", "abe"}) == "abd");
  CHECK(closest_match("h_over_dxx", {"dx", "h_over_dx", "lattice"}) == "h_over_dx");
  CHECK(join({"a", "b", "c"}) == "a, b, c");
  CHECK(join({}) == "");
  CHECK(join({"x", "y"}, " | ") == "x | y");
}

// ---- scene validation ---------------------------------------------------------------

TEST_CASE("the test scene is valid and resolved with every default") {
  const Scene s = load_scene_text(kScene, "test.yaml");
  CHECK(s.file == "test.yaml");
  CHECK(s.name == "test_scene");
  CHECK(s.dimension == 2);
  CHECK(s.dx == doctest::Approx(0.03));
  CHECK(s.h == doctest::Approx(1.3 * 0.03));
  CHECK(s.lattice == "cubic");
  CHECK(s.rho0 == doctest::Approx(1000));
  CHECK(s.c0 == doctest::Approx(44.3));
  CHECK(s.gravity[1] == doctest::Approx(-9.81));
  CHECK(s.has_tank);
  CHECK(s.tank_layers == 2);
  REQUIRE(s.fluid_blocks.size() == 1);
  CHECK(s.fluid_blocks[0].box.max[1] == doctest::Approx(0.6));
  CHECK(s.end_time == doctest::Approx(0.1));
  CHECK(s.output_interval == doctest::Approx(0.05));
  CHECK(s.output_directory == "results/test_scene");
  const YAML::Node& r = s.resolved;
  // Defaults filled in.
  CHECK(r["physics"]["eos"]["type"].as<std::string>() == "tait");
  CHECK(r["physics"]["eos"]["gamma"].as<double>() == 7.0);
  CHECK(r["physics"]["viscosity"]["alpha"].as<double>() == doctest::Approx(0.3));
  CHECK(r["physics"]["viscosity"]["beta"].as<double>() == 0.0);
  CHECK(r["physics"]["kernel"]["type"].as<std::string>() == "wendland");  // scalar form normalised to a block
  CHECK(r["physics"]["boundary"]["clamp_density_to_rho0"].as<bool>());
  CHECK(r["physics"]["boundary"]["density_every"].as<long>() == 1);
  CHECK(r["time_step"]["dt_max"].as<double>() == 0.0);
  CHECK(r["max_steps"].as<long>() == 0);
  CHECK(r["output"]["series_interval"].as<double>() == doctest::Approx(0.005));
  CHECK(r["output"]["frames"].as<bool>());
  CHECK(r["output"]["fields"].size() == 4);
  CHECK(r["fluid"]["c0"].as<double>() == doctest::Approx(44.3));
  CHECK(r["geometry"]["fluid_blocks"][0]["velocity"].size() == 2);
  CHECK(r["domain"]["min"].size() == 2);
  // The resolved text is YAML that parses back to the same values.
  const YAML::Node back = YAML::Load(s.resolved_text());
  CHECK(back["physics"]["eos"]["gamma"].as<double>() == 7.0);
  CHECK(back["h_over_dx"].as<double>() == doctest::Approx(1.3));
}

TEST_CASE("omitted sections take their defaults") {
  // No physics block, no h_over_dx, no lattice, no output, c0 from the coefficient.
  std::string text = kScene.substr(0, kScene.find("physics:\n"));
  text = with_line("h_over_dx: 1.3", "", text);
  text = with_line("lattice: cubic", "", text);
  text = with_line("  c0: 44.3", "", text);
  text += "end_time: 0.1\n";
  const Scene s = load_scene_text(text, "test.yaml");
  CHECK(s.h == doctest::Approx(1.3 * 0.03));
  CHECK(s.lattice == "cubic");
  CHECK(s.resolved["physics"]["kernel"]["type"].as<std::string>() == "wendland");
  CHECK(s.resolved["physics"]["density_filter"]["type"].as<std::string>() == "none");
  CHECK(s.resolved["physics"]["eos"]["gamma"].as<double>() == 7.0);
  CHECK(s.resolved["integrator"]["type"].as<std::string>() == "predictor_corrector");
  CHECK(s.resolved["time_step"]["cfl"].as<double>() == doctest::Approx(0.2));
  // c0 = 10 sqrt(g H), H from the tank floor (0.015) to the top of the fluid (0.6).
  CHECK(s.c0 == doctest::Approx(10.0 * std::sqrt(9.81 * (0.6 - 0.015))));
}

TEST_CASE("a misspelled plugin name is located and a correction suggested") {
  SUBCASE("scalar form") {
    const std::string text = with_line("  kernel: wendland", "  kernel: wendlnd");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    const SceneIssue& i = issues[0];
    CHECK(i.file == "test.yaml");
    CHECK(i.line == 20);
    CHECK(i.line == line_of(text, "wendlnd"));
    CHECK(i.column == 11);
    CHECK(i.path == "physics.kernel.type");
    CHECK(contains(i.message, "wendlnd"));
    CHECK(contains(i.message, "allowed: cubic_spline, gaussian, quadratic, wendland"));
    CHECK(contains(i.message, "did you mean 'wendland'"));
    CHECK(contains(i.format(), "test.yaml:20:11: physics.kernel.type: "));
  }
  SUBCASE("block form") {
    const std::string text =
        with_line("  viscosity: {type: artificial, alpha: 0.3}", "  viscosity: {type: artifical, alpha: 0.3}");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(issues[0].line == line_of(text, "artifical"));
    CHECK(issues[0].path == "physics.viscosity.type");
    CHECK(contains(issues[0].message, "allowed: artificial, laminar, laminar_sps, none"));
    CHECK(contains(issues[0].message, "did you mean 'artificial'"));
  }
  SUBCASE("top-level slot, nothing close") {
    const std::string text = with_line("integrator: predictor_corrector", "integrator: leapfrog");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].line == line_of(text, "leapfrog"));
    CHECK(issues[0].path == "integrator.type");
    CHECK(contains(issues[0].message, "predictor_corrector, symplectic, verlet"));
    CHECK_FALSE(contains(issues[0].message, "did you mean"));
  }
  SUBCASE("a plugin block without a type takes the slot's default plugin") {
    const std::string text = with_line("  boundary: {type: dbc}", "  boundary: {clamp_density_to_rho0: false}");
    const Scene s = load_scene_text(text, "test.yaml");
    CHECK(s.resolved["physics"]["boundary"]["type"].as<std::string>() == "dbc");
    CHECK_FALSE(s.resolved["physics"]["boundary"]["clamp_density_to_rho0"].as<bool>());
    // ... and its parameters are still checked against that plugin's schema.
    const std::string bad = with_line("  boundary: {type: dbc}", "  boundary: {clamp_density: true}");
    const auto issues = issues_of(bad);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "physics.boundary.clamp_density");
    CHECK(issues[0].line == line_of(bad, "clamp_density"));
    CHECK(contains(issues[0].message, "clamp_density_to_rho0"));
  }
}

TEST_CASE("an unknown key is located and a correction suggested") {
  SUBCASE("top level") {
    const std::string text = with_line("h_over_dx: 1.3", "h_over_dxx: 1.3");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(issues[0].line == 5);
    CHECK(issues[0].column == 1);
    CHECK(issues[0].path == "h_over_dxx");
    CHECK(contains(issues[0].message, "unknown key 'h_over_dxx'"));
    CHECK(contains(issues[0].message, "did you mean 'h_over_dx'"));
    CHECK(contains(issues[0].message, "end_time"));  // lists the allowed keys
  }
  SUBCASE("a plugin parameter") {
    const std::string text =
        with_line("  viscosity: {type: artificial, alpha: 0.3}", "  viscosity: {type: artificial, alpah: 0.3}");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].line == line_of(text, "alpah"));
    CHECK(issues[0].path == "physics.viscosity.alpah");
    CHECK(contains(issues[0].message, "did you mean 'alpha'"));
    CHECK(contains(issues[0].message, "alpha, beta"));
  }
  SUBCASE("nested, no suggestion") {
    const std::string text = with_line("  rho0: 1000", "  rho0: 1000\n  colour: blue");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].line == line_of(text, "colour"));
    CHECK(issues[0].path == "fluid.colour");
    CHECK_FALSE(contains(issues[0].message, "did you mean"));
  }
}

TEST_CASE("a value of the wrong type is reported") {
  SUBCASE("a word for a number") {
    const std::string text = with_line("dx: 0.03", "dx: abc");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(issues[0].line == 4);
    CHECK(issues[0].column == 5);
    CHECK(issues[0].path == "dx");
    CHECK(contains(issues[0].message, "expected a number"));
    CHECK(contains(issues[0].message, "abc"));
  }
  SUBCASE("a vector of the wrong length") {
    const std::string text = with_line("gravity: [0, -9.81]", "gravity: [0, 0, -9.81]");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].line == line_of(text, "gravity"));
    CHECK(issues[0].path == "gravity");
    CHECK(contains(issues[0].message, "2 numbers"));
  }
  SUBCASE("a fraction for a whole number") {
    const std::string text = with_line("    layers: 2", "    layers: 2.5");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].line == line_of(text, "2.5"));
    CHECK(issues[0].path == "geometry.tank.layers");
    CHECK(contains(issues[0].message, "whole number"));
  }
  SUBCASE("a string outside its choices") {
    const std::string text = with_line("lattice: cubic", "lattice: bbc");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "lattice");
    CHECK(contains(issues[0].message, "cubic, bcc"));
    CHECK(contains(issues[0].message, "did you mean 'bcc'"));
  }
  SUBCASE("a boolean") {
    const std::string text =
        with_line("  boundary: {type: dbc}", "  boundary: {type: dbc, clamp_density_to_rho0: maybe}");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "physics.boundary.clamp_density_to_rho0");
    CHECK(contains(issues[0].message, "true or false"));
  }
}

TEST_CASE("an out-of-range value is reported with the allowed range") {
  SUBCASE("negative dx") {
    const std::string text = with_line("dx: 0.03", "dx: -0.03");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(issues[0].line == 4);
    CHECK(issues[0].path == "dx");
    CHECK(contains(issues[0].message, "out of range"));
    CHECK(contains(issues[0].message, "(0, inf)"));
  }
  SUBCASE("zero dx (the bound is exclusive)") {
    const auto issues = issues_of(with_line("dx: 0.03", "dx: 0"));
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "dx");
  }
  SUBCASE("cfl 1.5") {
    const std::string text =
        with_line("time_step: {type: variable, cfl: 0.2}", "time_step: {type: variable, cfl: 1.5}");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].line == line_of(text, "cfl: 1.5"));
    CHECK(issues[0].path == "time_step.cfl");
    CHECK(contains(issues[0].message, "1.5"));
    CHECK(contains(issues[0].message, "(0, 1]"));
  }
  SUBCASE("cfl 1 is allowed (inclusive upper bound)") {
    const Scene s = load_scene_text(
        with_line("time_step: {type: variable, cfl: 0.2}", "time_step: {type: variable, cfl: 1}"), "test.yaml");
    CHECK(s.resolved["time_step"]["cfl"].as<double>() == 1.0);
  }
  SUBCASE("a wrong schema version") {
    const auto issues = issues_of(with_line("schema_version: 1", "schema_version: 2"));
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].line == 1);
    CHECK(issues[0].path == "schema_version");
  }
  SUBCASE("dimension 4") {
    const auto issues = issues_of(with_line("dimension: 2", "dimension: 4"));
    REQUIRE(!issues.empty());
    CHECK(issues[0].path == "dimension");
    CHECK(issues[0].line == 3);
  }
}

TEST_CASE("a missing required key is reported") {
  SUBCASE("end_time") {
    const auto issues = issues_of(with_line("end_time: 0.1", ""));
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(issues[0].line >= 1);
    CHECK(issues[0].path == "end_time");
    CHECK(contains(issues[0].message, "missing required key 'end_time'"));
  }
  SUBCASE("a required plugin parameter") {
    const std::string text = with_line("time_step: {type: variable, cfl: 0.2}", "time_step: {type: fixed}");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "time_step.dt");
    CHECK(issues[0].line == line_of(text, "time_step"));
    CHECK(contains(issues[0].message, "missing required key 'dt'"));
  }
  SUBCASE("every problem is reported, not just the first") {
    std::string text = with_line("end_time: 0.1", "");
    text = with_line("dx: 0.03", "dx: abc", text);
    text = with_line("  kernel: wendland", "  kernel: wendlnd", text);
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 3);
    std::vector<std::string> paths;
    for (const auto& i : issues) paths.push_back(i.path);
    std::sort(paths.begin(), paths.end());
    CHECK(paths == std::vector<std::string>{"dx", "end_time", "physics.kernel.type"});
  }
}

TEST_CASE("malformed YAML is a parser error with a line number") {
  SUBCASE("an unclosed list") {
    const std::string text = with_line("gravity: [0, -9.81]", "gravity: [0, -9.81");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(issues[0].line >= line_of(text, "gravity"));
    CHECK(contains(issues[0].message, "malformed YAML"));
  }
  SUBCASE("a broken mapping") {
    const std::string text = with_line("dx: 0.03", "dx: 0.03: 0.04");
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(issues[0].line == line_of(text, "dx: 0.03: 0.04"));
    CHECK(issues[0].column > 0);
    CHECK(contains(issues[0].message, "malformed YAML"));
  }
  SUBCASE("not a mapping") {
    const auto issues = issues_of("- just\n- a list\n");
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(contains(issues[0].message, "mapping"));
  }
}

TEST_CASE("a plugin that does not support the dimension is rejected") {
  // Validation of one plugin block in a 1D context: density 'continuity' is 2D/3D only.
  const Registry& reg = builtin_registry();
  ValidationContext ctx;
  ctx.file = "test.yaml";
  ctx.registry = &reg;
  ctx.dimension = 1;
  std::vector<SceneIssue> issues;
  const YAML::Node out = validate_plugin(YAML::Load("continuity"), "density", "physics.density", ctx, issues);
  CHECK_FALSE(out.IsMap());  // nothing resolved
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].path == "physics.density.type");
  CHECK(contains(issues[0].message, "does not support dimension 1"));
  CHECK(contains(issues[0].message, "2, 3"));
  // The same block is fine in 2D.
  ctx.dimension = 2;
  issues.clear();
  CHECK(validate_plugin(YAML::Load("continuity"), "density", "physics.density", ctx, issues).IsMap());
  CHECK(issues.empty());

  // Scenes are 2D or 3D: any built-in plugin missing one of those must be refused by a scene.
  const std::map<std::string, std::string> scene_path = {{"kernel", "physics.kernel"},
                                                         {"eos", "physics.eos"},
                                                         {"density", "physics.density"},
                                                         {"viscosity", "physics.viscosity"},
                                                         {"density_filter", "physics.density_filter"},
                                                         {"boundary", "physics.boundary"},
                                                         {"xsph", "physics.xsph"},
                                                         {"integrator", "integrator"},
                                                         {"time_step", "time_step"}};
  int unsupported = 0;
  for (const auto& slot : reg.slots())
    for (const auto& name : reg.names(slot))
      for (int dim : {2, 3})
        if (!reg.get(slot, name).supports(dim)) {
          ++unsupported;
          std::string text = with_line("dimension: 2", "dimension: " + std::to_string(dim));
          const auto found = issues_of(text, {scene_path.at(slot) + "=" + name});
          bool reported = false;
          for (const auto& i : found) reported = reported || contains(i.message, "does not support dimension");
          CHECK_MESSAGE(reported, slot, ".", name, " in ", dim, "D");
        }
  if (unsupported == 0) MESSAGE("every built-in plugin supports 2D and 3D scenes: scene-level check skipped");
}

TEST_CASE("--set overrides take effect and are validated like the file") {
  SUBCASE("a plugin parameter") {
    const Scene s = load_scene_text(kScene, "test.yaml", {"physics.viscosity.alpha=0.1"});
    CHECK(s.resolved["physics"]["viscosity"]["alpha"].as<double>() == doctest::Approx(0.1));
  }
  SUBCASE("scene numbers") {
    const Scene s = load_scene_text(kScene, "test.yaml", {"dx=0.02", "end_time=2", "output.frames=false"});
    CHECK(s.dx == doctest::Approx(0.02));
    CHECK(s.h == doctest::Approx(1.3 * 0.02));
    CHECK(s.end_time == doctest::Approx(2.0));
    CHECK_FALSE(s.write_frames);
  }
  SUBCASE("a list element") {
    const Scene s = load_scene_text(kScene, "test.yaml", {"geometry.fluid_blocks[0].max=[0.5, 0.5]"});
    REQUIRE(s.fluid_blocks.size() == 1);
    CHECK(s.fluid_blocks[0].box.max[0] == doctest::Approx(0.5));
  }
  SUBCASE("a plugin replaced by name drops the old block's parameters") {
    const Scene s = load_scene_text(kScene, "test.yaml", {"physics.viscosity=none"});
    CHECK(s.resolved["physics"]["viscosity"]["type"].as<std::string>() == "none");
    CHECK_FALSE(s.resolved["physics"]["viscosity"]["alpha"].IsDefined());
  }
  SUBCASE("a new key path is created") {
    const Scene s = load_scene_text(kScene, "test.yaml", {"physics.xsph={type: monaghan, eps: 0.25}"});
    CHECK(s.resolved["physics"]["xsph"]["eps"].as<double>() == doctest::Approx(0.25));
  }
  SUBCASE("an out-of-range override names --set") {
    const auto issues = issues_of(kScene, {"physics.viscosity.alpha=-1"});
    REQUIRE(issues.size() == 1);
    CHECK(contains(issues[0].file, "--set"));
    CHECK(contains(issues[0].file, "physics.viscosity.alpha"));
    CHECK(issues[0].line == 0);
    CHECK(issues[0].path == "physics.viscosity.alpha");
    CHECK(contains(issues[0].message, "out of range"));
    CHECK(contains(issues[0].format(), "--set"));
  }
  SUBCASE("an unknown plugin by override names --set") {
    const auto issues = issues_of(kScene, {"physics.kernel=wendlnd"});
    REQUIRE(issues.size() == 1);
    CHECK(contains(issues[0].file, "--set"));
    CHECK(contains(issues[0].message, "did you mean 'wendland'"));
  }
  SUBCASE("a malformed override") {
    for (const std::string bad : {"physics.viscosity.alpha", "=0.1", "geometry.fluid_blocks[5].max=[1, 1]",
                                  "geometry.fluid_blocks[x].max=[1, 1]", "a..b=1"}) {
      CAPTURE(bad);
      const auto issues = issues_of(kScene, {bad});
      REQUIRE(issues.size() == 1);
      CHECK(issues[0].file == "--set");
    }
  }
  SUBCASE("the file's own errors still point into the file") {
    const auto issues = issues_of(with_line("dx: 0.03", "dx: abc"), {"physics.viscosity.alpha=0.1"});
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "test.yaml");
    CHECK(issues[0].line == 4);
  }
}

TEST_CASE("--set into a scalar value is a scene error, never another exception") {
  // load_scene throws SceneError on bad input; sph maps any other exception to a run
  // failure (exit 3) instead of a scene error (exit 2).
  auto outcome = [](const std::string& text, const std::string& ov) -> std::string {
    try {
      const Scene s = load_scene_text(text, "test.yaml", {ov});
      return "ok:" + s.resolved_text();
    } catch (const SceneError& e) {
      return "scene_error:" + std::string(e.what());
    } catch (const std::exception& e) {
      return "other:" + std::string(e.what());
    }
  };
  SUBCASE("a parameter of a plugin given by name (viscosity: artificial)") {
    const std::string text = with_line("  viscosity: {type: artificial, alpha: 0.3}", "  viscosity: artificial");
    const std::string r = outcome(text, "physics.viscosity.alpha=0.1");
    CAPTURE(r);
    // Either it takes effect or it is refused as a scene error.
    CHECK((r.rfind("scene_error:", 0) == 0 || r.rfind("ok:", 0) == 0));
    if (r.rfind("ok:", 0) == 0)
      CHECK(load_scene_text(text, "test.yaml", {"physics.viscosity.alpha=0.1"})
                .resolved["physics"]["viscosity"]["alpha"]
                .as<double>() == doctest::Approx(0.1));
  }
  SUBCASE("the type of a plugin given by name (kernel: wendland)") {
    const std::string r = outcome(kScene, "physics.kernel.type=wendland");
    CAPTURE(r);
    CHECK((r.rfind("scene_error:", 0) == 0 || r.rfind("ok:", 0) == 0));
  }
  SUBCASE("a key below a number") {
    const std::string r = outcome(kScene, "dx.foo=1");
    CAPTURE(r);
    CHECK(r.rfind("scene_error:", 0) == 0);
  }
}

TEST_CASE("an empty box is reported at the box, not at the top of the file") {
  const std::string text = with_line("    max: [1.0, 1.0]", "    max: [1.0, 0.01]");
  const auto issues = issues_of(text);
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].file == "test.yaml");
  CHECK(issues[0].path == "geometry.tank");
  CHECK(contains(issues[0].message, "must exceed"));
  // The tank block spans lines 12-15 ("  tank:" to "    layers: 2").
  CHECK(issues[0].line >= line_of(text, "  tank:"));
  CHECK(issues[0].line <= line_of(text, "    layers: 2"));
}

TEST_CASE("configs/dambreak_box.yaml loads") {
  const std::filesystem::path file = std::filesystem::path(SPH_SOURCE_DIR) / "configs" / "dambreak_box.yaml";
  REQUIRE(std::filesystem::exists(file));
  const Scene s = load_scene(file);
  CHECK(s.name == "dambreak_box");
  CHECK(s.dimension == 2);
  CHECK(s.dx == doctest::Approx(0.03));
  CHECK(s.h == doctest::Approx(1.3011 * 0.03));
  CHECK(s.lattice == "bcc");
  CHECK(s.c0 == doctest::Approx(44.3));
  CHECK(s.rho0 == doctest::Approx(1000));
  CHECK(s.end_time == doctest::Approx(1.5));
  CHECK(s.has_tank);
  CHECK(s.tank.max[0] == doctest::Approx(3.99));
  REQUIRE(s.fluid_blocks.size() == 1);
  CHECK(s.resolved["physics"]["density_filter"]["type"].as<std::string>() == "mls");
  CHECK(s.resolved["physics"]["density_filter"]["every"].as<long>() == 30);
  CHECK(s.resolved["physics"]["xsph"]["eps"].as<double>() == doctest::Approx(0.5));
  CHECK(s.resolved["time_step"]["cfl"].as<double>() == doctest::Approx(0.2));
  // The particle counts its header gives: 4290 fluid and 798 wall particles.
  CHECK(lattice_points<2>(s.fluid_blocks[0].box, s.dx, s.lattice).size() == 4290);
  CHECK(tank_wall_points<2>(s.tank, s.tank_layers, s.dx, s.lattice).size() == 798);
  // A missing file is a SceneError naming it.
  try {
    load_scene(std::filesystem::path(SPH_SOURCE_DIR) / "configs" / "no_such_scene.yaml");
    FAIL("a missing file was accepted");
  } catch (const SceneError& e) {
    REQUIRE(e.issues().size() == 1);
    CHECK(contains(e.issues()[0].file, "no_such_scene.yaml"));
  }
}

// ---- values the physics cannot run with, and geometry that cannot be built -----------

TEST_CASE("c0 that is not positive is refused") {
  for (const char* value : {"0", "-10"}) {
    CAPTURE(value);
    const std::string text = with_line("  c0: 44.3", std::string("  c0: ") + value);
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "fluid.c0");
    CHECK(issues[0].line == line_of(text, std::string("c0: ") + value));
    CHECK(contains(issues[0].message, "(0, inf)"));
  }
}

TEST_CASE("h_over_dx outside what the kernel supports is refused, naming the kernel's range") {
  SUBCASE("the cubic spline above 1.5 (pairing instability)") {
    std::string text = with_line("  kernel: wendland", "  kernel: cubic_spline");
    text = with_line("h_over_dx: 1.3", "h_over_dx: 1.8", text);
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "h_over_dx");
    CHECK(issues[0].line == line_of(text, "h_over_dx: 1.8"));
    CHECK(contains(issues[0].message, "[1, 1.5]"));
    CHECK(contains(issues[0].message, "cubic_spline"));
    CHECK(contains(issues[0].message, "pairing"));
  }
  SUBCASE("the same h_over_dx is sound for Wendland") {
    const Scene s = load_scene_text(with_line("h_over_dx: 1.3", "h_over_dx: 1.8"), "test.yaml");
    CHECK(s.h == doctest::Approx(1.8 * 0.03));
  }
  SUBCASE("any kernel below 1") {
    const auto issues = issues_of(with_line("h_over_dx: 1.3", "h_over_dx: 0.8"));
    REQUIRE(issues.size() == 1);
    CHECK(contains(issues[0].message, "too few neighbours"));
  }
  SUBCASE("from --set, located at the override") {
    const auto issues = issues_of(kScene, {"h_over_dx=3"});
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].file == "--set h_over_dx");
  }
}

TEST_CASE("fluid blocks the tank or dx cannot hold are refused; the walls carve what they overlap") {
  SUBCASE("a block wholly outside the tank") {
    const std::string text = with_line("    - min: [0.03, 0.03]", "    - min: [1.2, 0.03]",
                                       with_line("      max: [0.3, 0.6]", "      max: [1.5, 0.6]"));
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "geometry.fluid_blocks[0]");
    CHECK(issues[0].line == line_of(text, "min: [1.2"));
    CHECK(contains(issues[0].message, "wholly outside the tank"));
  }
  SUBCASE("a block wholly inside the floor") {
    const std::string text = with_line("    - min: [0.03, 0.03]", "    - min: [0.3, -0.02]",
                                       with_line("      max: [0.3, 0.6]", "      max: [0.6, 0.02]"));
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "geometry.fluid_blocks[0]");
    CHECK(contains(issues[0].message, "wholly beyond the tank's wall surface"));
  }
  SUBCASE("a block thinner than dx") {
    const auto issues = issues_of(with_line("      max: [0.3, 0.6]", "      max: [0.3, 0.05]"));
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "geometry.fluid_blocks[0]");
    CHECK(contains(issues[0].message, "less than dx"));
    CHECK(contains(issues[0].message, "along z"));
  }
  SUBCASE("a flat block (min = max) is a single row") {
    const Scene s = load_scene_text(with_line("      max: [0.3, 0.6]", "      max: [0.3, 0.03]"), "test.yaml");
    CHECK(lattice_points<2>(s.fluid_blocks[0].box, s.dx, s.lattice).size() == 10);  // x = 0.03 ... 0.30
  }
  SUBCASE("a block reaching into the left wall loses the column beyond the wall surface") {
    // Tank inner wall rows at x = 0.015, wall surface dx/2 further in, at 0.03: the
    // lattice column at x = 0 lies in the wall, the one at x = 0.03 on its surface.
    const std::string text = with_line("    - min: [0.03, 0.03]", "    - min: [0.0, 0.03]");
    const Scene s = load_scene_text(text, "test.yaml");
    const std::size_t rows = 20;  // z = 0.03 ... 0.60
    CHECK(s.fluid_blocks[0].carved == rows);
    const std::size_t all = lattice_points<2>(s.fluid_blocks[0].box, s.dx, s.lattice).size();
    Simulation<2> sim(s);
    CHECK(sim.state().fluid.size() == all - rows);
    for (const Vec<2>& x : sim.state().fluid.r) CHECK(x[0] >= 0.03 - 1e-12);
  }
  SUBCASE("a block past the tank's walls loses everything beyond the wall surface, however far") {
    // x from -0.6 (far behind the left wall's two rows) to 0.3: every column left of the
    // surface at x = 0.03 goes, not only those within the walls' band; none stays outside.
    const std::string text = with_line("    - min: [0.03, 0.03]", "    - min: [-0.6, 0.03]");
    const Scene s = load_scene_text(text, "test.yaml");
    const std::size_t rows = 20, beyond = 21;  // x = -0.6 ... 0.0 in steps of dx
    CHECK(s.fluid_blocks[0].carved == rows * beyond);
    Simulation<2> sim(s);
    CHECK(sim.state().fluid.size() == lattice_points<2>(s.fluid_blocks[0].box, s.dx, s.lattice).size() - rows * beyond);
    for (const Vec<2>& x : sim.state().fluid.r) CHECK(x[0] >= 0.03 - 1e-12);
  }
  SUBCASE("a dx so small that the particles would not fit in memory") {
    const std::string text = with_line("dx: 0.03", "dx: 0.00003");  // about 1.1e9 particles
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "dx");
    CHECK(issues[0].line == line_of(text, "dx: 0.00003"));
    CHECK(contains(issues[0].message, "GiB"));
    CHECK(contains(issues[0].message, "raise dx"));
  }
  SUBCASE("a domain that cuts the tank's walls") {
    const std::string text = kScene + "domain:\n  min: [0.0, 0.0]\n  max: [1.2, 2.0]\n";
    const auto issues = issues_of(text);
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "domain");
    CHECK(issues[0].line == line_of(text, "domain:") + 1);
    CHECK(contains(issues[0].message, "does not hold the tank's walls"));
    CHECK(contains(issues[0].message, "along x, z"));
    // Large enough: accepted.
    CHECK_NOTHROW(load_scene_text(kScene + "domain:\n  min: [-0.1, -0.1]\n  max: [1.2, 2.0]\n", "test.yaml"));
  }
}

// ---- the tank's wall rows, whatever dx is -------------------------------------------

TEST_CASE("every wall row of a tank stands on its face, whatever dx is") {
  struct Case {
    const char* what;
    double x0, x1, y1, dx;
    const char* lattice;
    int layers, dim;
  };
  // Extents that are not whole numbers of rows, and one that floating point makes 285.99999 dx.
  const Case cases[] = {
      {"Lobovsky's gate tank at H/100: 537.67 dx", -0.0015, 1.6115, 0, 0.003, "cubic", 2, 2},
      {"DualSPHysics' 4.004 m at 0.014 m, one row", 0.0, 4.004, 0, 0.014, "cubic", 1, 2},
      {"a bcc tank 132.5 dx long (its far wall on the centre sublattice)", 0.015, 3.99, 0, 0.03, "bcc", 2, 2},
      {"a bcc tank 10.3 dx long, three rows", 0.0, 0.309, 0, 0.03, "bcc", 3, 2},
      {"3D, both side axes off the lattice", 0.0, 0.413, 0.217, 0.02, "cubic", 2, 3},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    Box tank;
    tank.min = {c.x0, c.x0, c.x0};
    tank.max = {c.x1, c.dim == 3 ? c.y1 : 0.5, 0.5};
    const double row = row_spacing(c.dx, c.lattice);
    auto check = [&](auto walls, auto dim_tag) {
      constexpr int D = decltype(dim_tag)::value;
      const std::array<bool, 3> none{false, false, false};
      CHECK(tank_row_problems<D>(tank, c.layers, c.dx, c.lattice, none, walls).empty());
      // The far wall's rows: at x1, x1 + row', ... with row' within 1/(2n) of a row.
      std::vector<double> xs;
      for (const auto& x : walls)
        if (x[0] > c.x1 - 1e-9 * c.dx) xs.push_back(x[0]);
      std::sort(xs.begin(), xs.end());
      xs.erase(std::unique(xs.begin(), xs.end(), [&](double a, double b) { return b - a < 1e-9 * c.dx; }), xs.end());
      REQUIRE(xs.size() == static_cast<std::size_t>(c.layers));
      CHECK(xs.front() == doctest::Approx(c.x1).epsilon(1e-12));
      const double n = std::round((c.x1 - c.x0) / row);
      if (c.layers > 1) CHECK(std::abs((xs[1] - xs[0]) / row - 1) <= 0.5 / n + 1e-12);
      // No two wall particles closer than the lattice allows (the far corner is not doubled).
      const double nearest = c.lattice == std::string("bcc") ? c.dx * std::sqrt(D == 2 ? 0.5 : 0.75) : c.dx;
      for (std::size_t i = 0; i < walls.size(); ++i)
        for (std::size_t j = i + 1; j < walls.size(); ++j)
          if ((walls[i] - walls[j]).norm() < 0.9 * nearest * (1 - 0.5 / n)) FAIL("two wall particles coincide");
      // The checker itself: the far wall without its outer row is reported.
      if (c.layers > 1) {
        auto cut = walls;
        std::erase_if(cut, [&](const auto& x) { return x[0] > xs.back() - 1e-9 * c.dx; });
        CHECK(!tank_row_problems<D>(tank, c.layers, c.dx, c.lattice, none, cut).empty());
      }
    };
    if (c.dim == 2)
      check(tank_wall_points<2>(tank, c.layers, c.dx, c.lattice), std::integral_constant<int, 2>{});
    else
      check(tank_wall_points<3>(tank, c.layers, c.dx, c.lattice), std::integral_constant<int, 3>{});
  }
  // A tank a whole number of rows long keeps the lattice's columns exactly (bitwise: dx).
  Box whole;
  whole.min = {0.0, 0.0, 0};
  whole.max = {0.6, 0.6, 0};
  CHECK(tank_column_spacing(whole, 0, 0.01, "cubic") == 0.01);
  whole.max = {4.004, 3.0, 0};
  CHECK(tank_column_spacing(whole, 0, 0.014, "cubic") == 0.014);
}

// ---- what a YAML parser lets through, and names and counts a run cannot use ----------

TEST_CASE("a key given twice in one mapping is refused, naming both lines") {
  const std::string text = kScene + "dx: 0.02\n";  // an override appended at the end
  const auto issues = issues_of(text);
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].path == "dx");
  CHECK(issues[0].line == line_of(text, "dx: 0.02"));
  CHECK(contains(issues[0].message, fmt::format("first at line {}", line_of(text, "dx: 0.03"))));
  // Nested too.
  const auto nested = issues_of(with_line("  rho0: 1000", "  rho0: 1000\n  rho0: 998"));
  REQUIRE(nested.size() == 1);
  CHECK(nested[0].path == "fluid.rho0");
}

TEST_CASE("a scene name that would leave results/ or make an odd folder is refused") {
  for (const char* name : {"../../x", "a/b", "..", "-rf", "with space", "tab\\there"}) {
    CAPTURE(name);
    const auto issues = issues_of(with_line("name: test_scene", fmt::format("name: \"{}\"", name)));
    REQUIRE(issues.size() == 1);
    CHECK(issues[0].path == "name");
    CHECK(contains(issues[0].message, "results folder"));
  }
  CHECK_NOTHROW(load_scene_text(with_line("name: test_scene", "name: run-2.b_3"), "test.yaml"));
}

TEST_CASE("output intervals that would make more rows, frames or checkpoints than a run can use are refused") {
  const std::string text = with_line("  interval: 0.05", "  interval: 0.05\n  series_interval: 1e-20");
  const auto issues = issues_of(text);
  REQUIRE(issues.size() == 1);
  CHECK(issues[0].path == "output.series_interval");
  CHECK(issues[0].line == line_of(text, "series_interval"));
  CHECK(contains(issues[0].message, "1e+19 rows"));
  CHECK(contains(issues[0].message, "at least 1e-07 s"));
  const auto frames = issues_of(with_line("  interval: 0.05", "  interval: 1e-9"));
  REQUIRE(frames.size() == 1);
  CHECK(frames[0].path == "output.interval");
}
