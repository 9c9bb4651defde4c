#include "core/sweep/sweep_file.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "core/config/errors.hpp"
#include "core/config/yaml_schema.hpp"

namespace sph::sweep {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kOutcomes = {"completed", "failed", "invalid"};
const std::vector<std::string> kCauses = {"nan",           "density_bound", "through_walls",
                                          "out_of_domain", "dt_collapse",   "other"};

// Collects the problems of one sweep file, each located by its node.
struct Reader {
  std::string file;
  std::vector<SceneIssue> issues;

  void fail(const YAML::Node& at, const std::string& path, const std::string& message) {
    const YAML::Mark m = at.Mark();
    issues.push_back({file, m.is_null() ? 0 : m.line + 1, m.is_null() ? 0 : m.column + 1, path, message});
  }

  // Whether `node` is a mapping; if not, that is the problem at `path`.
  bool is_map(const YAML::Node& node, const std::string& path) {
    if (node.IsMap()) return true;
    fail(node, path, "expected a mapping KEY: value");
    return false;
  }

  // The keys of map `node` must be among `allowed`.
  void only(const YAML::Node& node, const std::string& path, const std::vector<std::string>& allowed) {
    for (const auto& kv : node) {
      const std::string key = kv.first.Scalar();
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
        fail(kv.first, path.empty() ? key : path + "." + key,
             fmt::format("unknown key; allowed: {}", fmt::join(allowed, ", ")));
    }
  }

  std::string string(const YAML::Node& node, const std::string& path, const std::string& fallback = "") {
    if (!node) return fallback;
    if (!node.IsScalar()) {
      fail(node, path, "expected a string");
      return fallback;
    }
    return node.Scalar();
  }

  double number(const YAML::Node& node, const std::string& path, double fallback, bool positive = false) {
    if (!node) return fallback;
    try {
      const double v = node.as<double>();
      if (positive && !(v > 0)) fail(node, path, "must be > 0");
      return v;
    } catch (const YAML::Exception&) {
      fail(node, path, "expected a number");
      return fallback;
    }
  }

  std::vector<std::string> strings(const YAML::Node& node, const std::string& path) {
    std::vector<std::string> out;
    if (!node) return out;
    if (!node.IsSequence()) {
      fail(node, path, "expected a list of strings, e.g. [dx=0.02, end_time=0.5]");
      return out;
    }
    for (std::size_t i = 0; i < node.size(); ++i) out.push_back(string(node[i], fmt::format("{}[{}]", path, i)));
    return out;
  }

  std::optional<Expect> expect(const YAML::Node& node, const std::string& path) {
    if (!node) return std::nullopt;
    Expect e;
    std::string text;  // completed | invalid | failed | failed:CAUSE, alternatives joined by |
    if (node.IsScalar()) {
      text = node.Scalar();
    } else if (node.IsMap()) {
      only(node, path, {"outcome", "max_particles_out"});
      text = string(node["outcome"], path + ".outcome", "completed");
      e.max_particles_out = static_cast<long long>(number(node["max_particles_out"], path + ".max_particles_out", -1));
    } else {
      fail(node, path,
           "expected completed, invalid, failed, failed:CAUSE (alternatives joined by |) or "
           "{outcome: ..., max_particles_out: N}");
      return std::nullopt;
    }
    e.outcomes.clear();
    std::stringstream ss(text);
    for (std::string alt; std::getline(ss, alt, '|');) {
      const auto colon = alt.find(':');
      Expect::Outcome o{alt.substr(0, colon), colon == std::string::npos ? "" : alt.substr(colon + 1)};
      if (std::find(kOutcomes.begin(), kOutcomes.end(), o.outcome) == kOutcomes.end())
        fail(node, path, fmt::format("unknown outcome '{}'; allowed: {}", o.outcome, fmt::join(kOutcomes, ", ")));
      if (!o.cause.empty() && o.outcome != "failed") fail(node, path, "a cause goes with outcome failed only");
      if (!o.cause.empty() && std::find(kCauses.begin(), kCauses.end(), o.cause) == kCauses.end())
        fail(node, path, fmt::format("unknown cause '{}'; allowed: {}", o.cause, fmt::join(kCauses, ", ")));
      e.outcomes.push_back(o);
    }
    if (e.outcomes.empty()) fail(node, path, "an empty expectation");
    return e;
  }
};

// A YAML value as --set writes it: scalars as written, lists and maps in flow style.
std::string value_text(const YAML::Node& v) {
  if (v.IsScalar()) return v.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << v;
  return e.c_str();
}

// A partial run: what it chooses and sets so far.
struct Partial {
  std::vector<std::pair<std::string, std::string>> choices;
  std::vector<std::string> sets;
  std::optional<Expect> expect;
  std::string label;  // a combination's own name (combinations: name:)
};

std::vector<Partial> cross(const std::vector<Partial>& a, const std::vector<Partial>& b) {
  std::vector<Partial> out;
  for (const auto& x : a)
    for (const auto& y : b) {
      Partial p = x;
      p.choices.insert(p.choices.end(), y.choices.begin(), y.choices.end());
      p.sets.insert(p.sets.end(), y.sets.begin(), y.sets.end());
      if (y.expect) p.expect = y.expect;
      if (!y.label.empty()) p.label = p.label.empty() ? y.label : p.label + "+" + y.label;
      out.push_back(std::move(p));
    }
  return out;
}

// The slot whose scene key is `key` ("physics.viscosity" -> viscosity), "" if none.
std::string slot_of_key(const Registry& reg, const std::string& key) {
  for (const auto& slot : reg.slots())
    if (slot_key(slot) == key) return slot;
  return "";
}

// The overrides that choose plugin `name` of `slot`: its block (with the sweep's
// plugin_parameters for it, if any) and what it needs of other slots.
Partial choose_plugin(const Registry& reg, const std::map<std::string, std::string>& params, const std::string& slot,
                      const std::string& name) {
  const auto p = params.find(slot + "." + name);
  Partial out;
  out.choices.push_back({slot_key(slot), name});
  out.sets = reg.overrides_choosing(slot, name, p != params.end() ? p->second : "");
  return out;
}

std::string sanitize(const std::string& s) {
  std::string o;
  for (char c : s)
    o += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '=' || c == '+') ? c : '_';
  return o;
}

std::string run_name(const std::string& group, const Partial& p) {
  if (!p.label.empty()) return sanitize(group + "-" + p.label);
  std::string name = group;
  for (std::size_t i = 0; i < p.choices.size(); ++i) {
    std::string key = p.choices[i].first;
    if (key.rfind("physics.", 0) == 0) key = key.substr(8);
    name += (i == 0 ? "-" : "+") + key + "=" + p.choices[i].second;
  }
  name = sanitize(name);
  if (name.size() > 120) name = name.substr(0, 120);
  return name;
}

}  // namespace

SweepFile load_sweep(const fs::path& file, const Registry& reg) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SceneError({{file.string(), 0, 0, "", "cannot read the sweep file"}});
  std::stringstream text;
  text << in.rdbuf();
  return load_sweep_text(text.str(), file, reg);
}

SweepFile load_sweep_text(const std::string& text, const fs::path& file, const Registry& reg) {
  Reader rd{file.string(), {}};
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw SceneError({{file.string(), e.mark.line + 1, e.mark.column + 1, "", e.msg}});
  }
  if (std::vector<SceneIssue> twice = duplicate_keys(root, file.string()); !twice.empty())
    throw SceneError(std::move(twice));
  if (!root.IsMap()) throw SceneError({{file.string(), 0, 0, "", "a sweep file is a mapping (docs/sweeps.md)"}});
  rd.only(root, "",
          {"sweep_version", "name", "base", "set", "plugin_parameters", "expect", "groups", "axes", "combinations",
           "each_plugin", "expect_where", "metrics", "charts", "expected_errors", "tolerance"});
  if (!root["sweep_version"] || rd.number(root["sweep_version"], "sweep_version", 0) != 1)
    rd.fail(root["sweep_version"] ? root["sweep_version"] : root, "sweep_version", "required: sweep_version: 1");

  const fs::path dir = file.parent_path();
  auto path_of = [&](const YAML::Node& n, const std::string& key) -> fs::path {
    const std::string s = rd.string(n, key);
    if (s.empty()) return {};
    const fs::path p = fs::path(s).is_absolute() ? fs::path(s) : dir / s;
    std::error_code ec;  // a name too long or unreadable is "no such file", not an exception
    if (!fs::exists(p, ec)) rd.fail(n, key, fmt::format("no such file: {}", p.string()));
    return p.lexically_normal();
  };

  SweepFile sw;
  sw.file = file;
  sw.name = rd.string(root["name"], "name", sanitize(file.stem().string()));
  // The sweep's folder is results/sweeps/NAME: one path component.
  if (sw.name.empty() || sw.name.size() > 200 || sw.name == "." || sw.name == ".." || sw.name.front() == '-' ||
      sanitize(sw.name) != sw.name || sw.name.find_first_of("=+") != std::string::npos)
    rd.fail(root["name"] ? root["name"] : root, "name",
            fmt::format("'{}' cannot name the sweep's folder (results/sweeps/NAME): use 1 to 200 letters, digits, "
                        "'_', '-' and '.' (not '.' or '..', not starting with '-')",
                        sw.name));
  const fs::path base = root["base"] ? path_of(root["base"], "base") : fs::path{};
  const std::vector<std::string> common = rd.strings(root["set"], "set");
  const std::optional<Expect> expect_all = rd.expect(root["expect"], "expect");

  std::map<std::string, std::string> params;  // "slot.name" -> plugin block
  if (const YAML::Node pp = root["plugin_parameters"]; pp) {
    if (!pp.IsMap())
      rd.fail(pp, "plugin_parameters", "expected a mapping SLOT.NAME: {type: NAME, ...}");
    else
      for (const auto& kv : pp) params[kv.first.Scalar()] = value_text(kv.second);
  }

  // The groups: `groups:` or the top-level axes / combinations / each_plugin as one.
  std::vector<std::pair<YAML::Node, std::string>> groups;
  if (root["groups"]) {
    if (root["axes"] || root["combinations"] || root["each_plugin"])
      rd.fail(root["groups"], "groups", "either groups or top-level axes / combinations / each_plugin, not both");
    if (!root["groups"].IsSequence() || root["groups"].size() == 0)
      rd.fail(root["groups"], "groups", "expected a list of groups");
    else
      for (std::size_t i = 0; i < root["groups"].size(); ++i)
        groups.push_back({root["groups"][i], fmt::format("groups[{}]", i)});
  } else {
    groups.push_back({root, ""});
  }

  // More runs than any machine would run is a mistake in the file (an axis too many), and
  // expanding it would exhaust the memory first.
  constexpr std::size_t kMaxRuns = 100000;
  std::size_t total = 0;
  auto cross_within = [&](const std::vector<Partial>& a, const std::vector<Partial>& b, const YAML::Node& at,
                          const std::string& path) {
    if (!a.empty() && !b.empty() && (a.size() > kMaxRuns / b.size() || total + a.size() * b.size() > kMaxRuns)) {
      rd.fail(at, path, fmt::format("the sweep would have more than {} runs", kMaxRuns));
      throw SceneError(rd.issues);
    }
    return cross(a, b);
  };
  std::set<std::string> names;
  std::map<std::string, int> next_suffix;
  for (const auto& [g, gpath] : groups) {
    const std::string pre = gpath.empty() ? "" : gpath + ".";
    if (!g.IsMap()) {
      rd.fail(g, gpath, "a group is a mapping: name, base, set, axes, combinations, each_plugin, expect");
      continue;
    }
    if (!gpath.empty()) rd.only(g, gpath, {"name", "base", "set", "axes", "combinations", "each_plugin", "expect"});
    const std::string gname = gpath.empty() ? sw.name : rd.string(g["name"], pre + "name", gpath);
    const fs::path gbase = (!gpath.empty() && g["base"]) ? path_of(g["base"], pre + "base") : base;
    if (gbase.empty()) rd.fail(g, pre + "base", "no base scene: give `base:` (a scene file, relative to the sweep)");
    std::vector<std::string> gsets = common;
    if (!gpath.empty()) {
      const auto more = rd.strings(g["set"], pre + "set");
      gsets.insert(gsets.end(), more.begin(), more.end());
    }
    std::optional<Expect> gexpect = gpath.empty() ? expect_all : rd.expect(g["expect"], pre + "expect");
    if (!gexpect) gexpect = expect_all;

    std::vector<Partial> runs{Partial{}};
    if (const YAML::Node ep = g["each_plugin"]; ep) {  // every plugin of these slots, one at a time
      std::vector<std::string> slots;
      if (ep.IsScalar() && ep.Scalar() == "all")
        slots = reg.slots();
      else
        slots = rd.strings(ep, pre + "each_plugin");
      std::vector<Partial> each;
      for (const auto& slot : slots) {
        if (!reg.has_slot(slot)) {
          rd.fail(ep, pre + "each_plugin",
                  fmt::format("unknown slot '{}'; slots: {}", slot, fmt::join(reg.slots(), ", ")));
          continue;
        }
        for (const auto& n : reg.names(slot)) each.push_back(choose_plugin(reg, params, slot, n));
      }
      runs = cross_within(runs, each, ep, pre + "each_plugin");
    }
    if (const YAML::Node cs = g["combinations"]; cs) {  // an explicit list
      if (!cs.IsSequence()) {
        rd.fail(cs, pre + "combinations", "expected a list of mappings KEY: VALUE (and name:, expect:)");
      } else {
        std::vector<Partial> list;
        for (std::size_t i = 0; i < cs.size(); ++i) {
          const std::string cpath = fmt::format("{}combinations[{}]", pre, i);
          if (!cs[i].IsMap()) {
            rd.fail(cs[i], cpath, "expected a mapping KEY: VALUE");
            continue;
          }
          Partial p;
          for (const auto& kv : cs[i]) {
            const std::string key = kv.first.Scalar();
            if (key == "expect") {
              p.expect = rd.expect(kv.second, cpath + ".expect");
              continue;
            }
            if (key == "name") {  // the run's name in place of one made of its values
              p.label = rd.string(kv.second, cpath + ".name");
              continue;
            }
            const std::string v = value_text(kv.second);
            p.choices.push_back({key, v});
            p.sets.push_back(key + "=" + v);
          }
          list.push_back(std::move(p));
        }
        runs = cross_within(runs, list, cs, pre + "combinations");
      }
    }
    if (const YAML::Node axes = g["axes"]; axes) {  // full factorial, the first axis outermost
      if (!axes.IsMap() || axes.size() == 0) {
        rd.fail(axes, pre + "axes", "expected a non-empty mapping KEY: [values]");
      } else {
        for (const auto& kv : axes) {
          const std::string key = kv.first.Scalar();
          const std::string apath = pre + "axes." + key;
          if (!kv.second.IsSequence() || kv.second.size() == 0) {
            rd.fail(kv.second, apath, "expected a non-empty list of values");
            continue;
          }
          std::vector<Partial> values;
          for (const auto& v : kv.second) {
            if (v.IsScalar() && v.Scalar() == "*") {  // every plugin of the slot this key chooses
              const std::string slot = slot_of_key(reg, key);
              if (slot.empty()) {
                rd.fail(v, apath, "'*' (every plugin) needs a slot's key, e.g. physics.viscosity");
                continue;
              }
              for (const auto& n : reg.names(slot)) values.push_back(choose_plugin(reg, params, slot, n));
              continue;
            }
            Partial p;
            p.choices.push_back({key, value_text(v)});
            p.sets.push_back(key + "=" + value_text(v));
            values.push_back(std::move(p));
          }
          runs = cross_within(runs, values, kv.first, apath);
        }
      }
    }
    for (auto& p : runs) {
      Combination c;
      c.group = gname;
      c.base = gbase;
      // Unique names: a repeated one gets -2, -3, ... (each base name remembers its next).
      const std::string stem = run_name(gname, p);
      c.name = stem;
      for (int& k = next_suffix.try_emplace(stem, 2).first->second; names.count(c.name); ++k)
        c.name = stem + fmt::format("-{}", k);
      names.insert(c.name);
      c.choices = p.choices;
      c.sets = gsets;
      c.sets.insert(c.sets.end(), p.sets.begin(), p.sets.end());
      c.expect = p.expect ? p.expect : gexpect;
      sw.runs.push_back(std::move(c));
    }
    total = sw.runs.size();
  }

  // expect_where: the expectation of the runs whose choices match, over the groups' (known
  // failures, each with its reason in the file); later rules win.
  if (const YAML::Node ew = root["expect_where"]; ew) {
    if (!ew.IsSequence())
      rd.fail(ew, "expect_where", "expected a list of {where: {KEY: value or [values]}, expect: E}");
    for (std::size_t i = 0; ew.IsSequence() && i < ew.size(); ++i) {
      const std::string rp = fmt::format("expect_where[{}]", i);
      const YAML::Node rule = ew[i];
      if (!rule.IsMap() || !rule["where"] || !rule["where"].IsMap() || !rule["expect"]) {
        rd.fail(rule, rp, "expected {where: {KEY: value or [values]}, expect: E}");
        continue;
      }
      rd.only(rule, rp, {"where", "expect"});
      const std::optional<Expect> e = rd.expect(rule["expect"], rp + ".expect");
      std::size_t matched = 0;
      for (auto& c : sw.runs) {
        bool all = true;
        for (const auto& kv : rule["where"]) {
          const std::string key = kv.first.Scalar();
          std::vector<std::string> allowed;
          if (kv.second.IsSequence())
            for (const auto& v : kv.second) allowed.push_back(value_text(v));
          else
            allowed.push_back(value_text(kv.second));
          bool hit = false;
          for (const auto& [ck, cv] : c.choices)
            hit |= ck == key && std::find(allowed.begin(), allowed.end(), cv) != allowed.end();
          all &= hit;
        }
        if (all) {
          c.expect = e;
          ++matched;
        }
      }
      if (matched == 0) rd.fail(rule["where"], rp + ".where", "matches no run of the sweep");
    }
  }

  if (const YAML::Node m = root["metrics"]; m && rd.is_map(m, "metrics")) {
    rd.only(m, "metrics", {"front", "pressure", "probe", "noise_window", "t_min", "t_max"});
    // The keys every data set has: data (required), t_column, value_column, time_scale.
    auto data_columns = [&](const YAML::Node& n, const std::string& path, DataColumns& d) {
      if (!n["data"]) rd.fail(n, path + ".data", "required: the data file (CSV)");
      d.file = path_of(n["data"], path + ".data");
      d.t_column = rd.string(n["t_column"], path + ".t_column", d.t_column);
      d.value_column = rd.string(n["value_column"], path + ".value_column", d.value_column);
      d.time_scale = rd.number(n["time_scale"], path + ".time_scale", 1, true);
    };
    const std::vector<std::string> data_keys = {"data", "t_column", "value_column", "time_scale"};
    auto with_data = [&](std::vector<std::string> own) {
      own.insert(own.begin(), data_keys.begin(), data_keys.end());
      return own;
    };
    if (const YAML::Node f = m["front"]; f && rd.is_map(f, "metrics.front")) {
      rd.only(f, "metrics.front", with_data({"length", "origin", "series_column"}));
      FrontMetric fm;
      data_columns(f, "metrics.front", fm.data);
      fm.length = rd.number(f["length"], "metrics.front.length", 1, true);
      fm.origin = rd.number(f["origin"], "metrics.front.origin", 0);
      fm.series_column = rd.string(f["series_column"], "metrics.front.series_column", fm.series_column);
      sw.metrics.front = fm;
    }
    if (const YAML::Node p = m["pressure"]; p && rd.is_map(p, "metrics.pressure")) {
      rd.only(p, "metrics.pressure", with_data({"scale", "filter"}));
      PressureMetric pm;
      data_columns(p, "metrics.pressure", pm.data);
      pm.scale = rd.number(p["scale"], "metrics.pressure.scale", 1, true);
      pm.filter = rd.number(p["filter"], "metrics.pressure.filter", pm.filter, true);
      sw.metrics.pressure = pm;
      if (!m["probe"]) rd.fail(p, "metrics.probe", "the pressure metric needs the probe it reads (a probe's name)");
    }
    sw.metrics.probe = rd.string(m["probe"], "metrics.probe");
    sw.metrics.noise_window = rd.number(m["noise_window"], "metrics.noise_window", sw.metrics.noise_window, true);
    sw.metrics.t_min = rd.number(m["t_min"], "metrics.t_min", 0);
    sw.metrics.t_max = rd.number(m["t_max"], "metrics.t_max", sw.metrics.t_max, true);
  }
  if (const YAML::Node c = root["charts"]; c && rd.is_map(c, "charts")) {
    rd.only(c, "charts", {"maps", "error"});
    sw.charts.error = rd.string(c["error"], "charts.error", "front");
    if (sw.charts.error != "front" && sw.charts.error != "pressure")
      rd.fail(c["error"], "charts.error", "allowed: front, pressure");
    if (const YAML::Node maps = c["maps"]; maps) {
      if (!maps.IsSequence())
        rd.fail(maps, "charts.maps", "expected a list of {x: KEY, y: KEY, panels: KEY, group: NAME}");
      for (std::size_t i = 0; maps.IsSequence() && i < maps.size(); ++i) {
        const std::string mp = fmt::format("charts.maps[{}]", i);
        if (!maps[i].IsMap()) {
          rd.fail(maps[i], mp, "expected {x: KEY, y: KEY, panels: KEY, group: NAME}");
          continue;
        }
        rd.only(maps[i], mp, {"x", "y", "panels", "group"});
        StabilityMap sm{rd.string(maps[i]["x"], mp + ".x"), rd.string(maps[i]["y"], mp + ".y"),
                        rd.string(maps[i]["panels"], mp + ".panels"), rd.string(maps[i]["group"], mp + ".group")};
        if (sm.x.empty() || sm.y.empty()) rd.fail(maps[i], mp, "a map needs x and y (keys the runs choose)");
        sw.charts.maps.push_back(sm);
      }
    }
  }
  if (root["expected_errors"]) {  // may not exist yet: --write-expected makes it
    const std::string s = rd.string(root["expected_errors"], "expected_errors");
    sw.expected_errors = (fs::path(s).is_absolute() ? fs::path(s) : dir / s).lexically_normal();
    // Read now, not after the runs: a cell that is not a number is said before hours of runs.
    std::error_code ec;
    if (std::ifstream in(sw.expected_errors); in && fs::is_regular_file(sw.expected_errors, ec)) {
      std::string line;
      int n = 0;
      bool header = true;
      while (std::getline(in, line)) {
        ++n;
        if (line.empty() || line[0] == '#') continue;
        if (header) {
          header = false;
          continue;
        }
        std::stringstream cells(line);
        std::string cell;
        std::getline(cells, cell, ',');  // the run's name
        for (int k = 0; k < 2 && std::getline(cells, cell, ','); ++k) {
          char* end = nullptr;
          if (!cell.empty()) std::strtod(cell.c_str(), &end);
          if (!cell.empty() && (end == cell.c_str() || *end != '\0' || cell.find_first_of("xXpP") != std::string::npos))
            throw SceneError({{sw.expected_errors.string(), n, 0, "",
                               fmt::format("'{}' is not a number (columns: name,front_error_pct,pressure_error_pct; "
                                           "empty for none)",
                                           cell)}});
        }
      }
    }
  }
  if (const YAML::Node t = root["tolerance"]; t && rd.is_map(t, "tolerance")) {
    rd.only(t, "tolerance", {"relative", "absolute"});
    sw.tolerance.relative = rd.number(t["relative"], "tolerance.relative", sw.tolerance.relative);
    sw.tolerance.absolute = rd.number(t["absolute"], "tolerance.absolute", sw.tolerance.absolute);
  }
  if (sw.runs.empty() && rd.issues.empty()) rd.fail(root, "", "the sweep has no runs");
  if (!rd.issues.empty()) throw SceneError(rd.issues);
  return sw;
}

}  // namespace sph::sweep
