#include "core/config/yaml_schema.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "core/config/text_match.hpp"

namespace sph {

// ---- errors -------------------------------------------------------------------------

std::string SceneIssue::format() const {
  std::string where = file;
  if (line > 0) where += fmt::format(":{}:{}", line, column);
  return fmt::format("{}: {}{}", where, path.empty() ? "" : path + ": ", message);
}

static std::string join_issues(const std::vector<SceneIssue>& issues) {
  std::string s;
  for (const auto& i : issues) {
    if (!s.empty()) s += '\n';
    s += i.format();
  }
  return s;
}

SceneError::SceneError(std::vector<SceneIssue> issues)
    : std::runtime_error(join_issues(issues)), issues_(std::move(issues)) {}

// ---- field builders -----------------------------------------------------------------

Field Field::real(std::string key, std::string doc, std::string unit) {
  Field f;
  f.key = std::move(key);
  f.kind = FieldKind::Real;
  f.doc = std::move(doc);
  f.unit = std::move(unit);
  return f;
}
Field Field::integer(std::string key, std::string doc) {
  Field f = real(std::move(key), std::move(doc));
  f.kind = FieldKind::Integer;
  return f;
}
Field Field::boolean(std::string key, std::string doc) {
  Field f = real(std::move(key), std::move(doc));
  f.kind = FieldKind::Boolean;
  return f;
}
Field Field::string(std::string key, std::string doc, std::vector<std::string> choices) {
  Field f = real(std::move(key), std::move(doc));
  f.kind = FieldKind::String;
  f.choices = std::move(choices);
  return f;
}
Field Field::vector(std::string key, std::string doc, std::string unit) {
  Field f = real(std::move(key), std::move(doc), std::move(unit));
  f.kind = FieldKind::Vector;
  return f;
}
Field Field::map(std::string key, std::string doc, std::vector<Field> children) {
  Field f = real(std::move(key), std::move(doc));
  f.kind = FieldKind::Map;
  f.children = std::move(children);
  return f;
}
Field Field::list(std::string key, std::string doc, Field element) {
  Field f = real(std::move(key), std::move(doc));
  f.kind = FieldKind::List;
  f.children.push_back(std::move(element));
  return f;
}
Field Field::plugin(std::string key, std::string slot, std::string doc, std::string fallback) {
  Field f = real(std::move(key), std::move(doc));
  f.kind = FieldKind::Slot;
  f.slot = std::move(slot);
  f.fallback = std::move(fallback);
  return f;
}

std::string Field::kind_name() const {
  switch (kind) {
    case FieldKind::Real:
      return "real";
    case FieldKind::Integer:
      return "integer";
    case FieldKind::Boolean:
      return "boolean";
    case FieldKind::String:
      return "string";
    case FieldKind::Vector:
      return "vector";
    case FieldKind::Map:
      return "map";
    case FieldKind::List:
      return "list";
    case FieldKind::Slot:
      return "plugin";
  }
  return "?";
}

static std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return fmt::format("{}", v);
}

std::string Field::range_text() const {
  if (!min && !max) return "";
  return fmt::format("{}{}, {}{}", min && !min_exclusive ? "[" : "(", min ? num(*min) : "-inf", max ? num(*max) : "inf",
                     max && !max_exclusive ? "]" : ")");
}

// ---- validation ---------------------------------------------------------------------

namespace {

struct Walker {
  const ValidationContext& ctx;
  std::vector<SceneIssue>& out;

  bool is_overridden(const std::string& path) const {
    for (const auto& o : ctx.overridden)
      if (path == o || path.rfind(o + ".", 0) == 0 || path.rfind(o + "[", 0) == 0) return true;
    return false;
  }

  void issue(const YAML::Node& at, const YAML::Mark& parent, const std::string& path, std::string msg) {
    SceneIssue i;
    i.path = path;
    i.message = std::move(msg);
    if (is_overridden(path)) {
      i.file = "--set " + path;
    } else {
      i.file = ctx.file;
      YAML::Mark m = (at.IsDefined() && at.Mark().line >= 0) ? at.Mark() : parent;
      if (m.line >= 0) {
        i.line = m.line + 1;
        i.column = m.column + 1;
      }
    }
    out.push_back(std::move(i));
  }

  static YAML::Mark mark_of(const YAML::Node& n, const YAML::Mark& parent) {
    return (n.IsDefined() && n.Mark().line >= 0) ? n.Mark() : parent;
  }

  bool check_range(const Field& f, double v, const YAML::Node& n, const YAML::Mark& pm, const std::string& path) {
    const bool low = f.min && (f.min_exclusive ? v <= *f.min : v < *f.min);
    const bool high = f.max && (f.max_exclusive ? v >= *f.max : v > *f.max);
    if (!std::isfinite(v) || low || high) {
      issue(n, pm, path,
            fmt::format("value {} is out of range; allowed: {}{}", num(v), f.range_text(),
                        f.unit.empty() ? "" : " " + f.unit));
      return false;
    }
    return true;
  }

  std::optional<double> as_number(const YAML::Node& n, const YAML::Mark& pm, const std::string& path) {
    if (!n.IsScalar()) {
      issue(n, pm, path, "expected a number");
      return std::nullopt;
    }
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      issue(n, pm, path, fmt::format("expected a number, got '{}'", n.Scalar()));
      return std::nullopt;
    }
  }

  YAML::Node scalar_copy(const YAML::Node& n) {
    YAML::Node c(n.Scalar());
    return c;
  }

  YAML::Node walk(const YAML::Node& n, const Field& f, const std::string& path, const YAML::Mark& pm) {
    switch (f.kind) {
      case FieldKind::Real: {
        auto v = as_number(n, pm, path);
        if (v && check_range(f, *v, n, pm, path)) return scalar_copy(n);
        return {};
      }
      case FieldKind::Integer: {
        long v = 0;
        try {
          if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
          v = n.as<long>();
        } catch (const YAML::Exception&) {
          issue(n, pm, path, fmt::format("expected a whole number, got '{}'", n.IsScalar() ? n.Scalar() : "a block"));
          return {};
        }
        if (check_range(f, static_cast<double>(v), n, pm, path)) return scalar_copy(n);
        return {};
      }
      case FieldKind::Boolean: {
        try {
          if (!n.IsScalar()) throw YAML::Exception(YAML::Mark::null_mark(), "");
          return YAML::Node(n.as<bool>());
        } catch (const YAML::Exception&) {
          issue(n, pm, path, fmt::format("expected true or false, got '{}'", n.IsScalar() ? n.Scalar() : "a block"));
          return {};
        }
      }
      case FieldKind::String: {
        if (!n.IsScalar()) {
          issue(n, pm, path, "expected a string");
          return {};
        }
        const std::string s = n.Scalar();
        if (!f.choices.empty() && std::find(f.choices.begin(), f.choices.end(), s) == f.choices.end()) {
          const std::string near = closest_match(s, f.choices);
          issue(n, pm, path,
                fmt::format("'{}' is not allowed; allowed values: {}{}", s, join(f.choices),
                            near.empty() ? "" : fmt::format("; did you mean '{}'?", near)));
          return {};
        }
        return scalar_copy(n);
      }
      case FieldKind::Vector: {
        if (!n.IsSequence() || static_cast<int>(n.size()) != ctx.dimension) {
          issue(n, pm, path,
                fmt::format("expected a list of {} numbers (the scene has dimension {}){}", ctx.dimension,
                            ctx.dimension, f.unit.empty() ? "" : ", in " + f.unit));
          return {};
        }
        YAML::Node outv(YAML::NodeType::Sequence);
        outv.SetStyle(YAML::EmitterStyle::Flow);
        bool ok = true;
        for (std::size_t i = 0; i < n.size(); ++i) {
          auto v = as_number(n[i], mark_of(n, pm), fmt::format("{}[{}]", path, i));
          if (!v || !check_range(f, *v, n[i], mark_of(n, pm), fmt::format("{}[{}]", path, i)))
            ok = false;
          else
            outv.push_back(scalar_copy(n[i]));
        }
        return ok ? outv : YAML::Node();
      }
      case FieldKind::Map:
        return walk_map(n, f.children, path, pm);
      case FieldKind::List: {
        if (!n.IsSequence()) {
          issue(n, pm, path, "expected a list");
          return {};
        }
        YAML::Node outl(YAML::NodeType::Sequence);
        for (std::size_t i = 0; i < n.size(); ++i)
          outl.push_back(walk(n[i], f.children.at(0), fmt::format("{}[{}]", path, i), mark_of(n, pm)));
        return outl;
      }
      case FieldKind::Slot: {
        if (n.IsMap() && !n["type"].IsDefined() && f.fallback) {
          // Parameters of the default plugin (e.g. --set physics.eos.gamma=8 with no eos block).
          YAML::Node with_type(YAML::NodeType::Map);
          with_type["type"] = *f.fallback;
          for (const auto& kv : n) with_type[kv.first] = kv.second;
          return walk_plugin(with_type, f.slot, path, mark_of(n, pm));
        }
        return walk_plugin(n, f.slot, path, pm);
      }
    }
    return {};
  }

  YAML::Node walk_map(const YAML::Node& n, const std::vector<Field>& keys, const std::string& path,
                      const YAML::Mark& pm, const std::string& skip_key = "") {
    YAML::Node outm(YAML::NodeType::Map);
    if (n.IsDefined() && !n.IsNull() && !n.IsMap()) {
      issue(n, pm, path, "expected a mapping (key: value lines)");
      return outm;
    }
    const YAML::Mark here = mark_of(n, pm);
    std::vector<std::string> known;
    for (const auto& k : keys) known.push_back(k.key);
    if (n.IsMap()) {
      for (const auto& kv : n) {
        if (!kv.first.IsScalar()) {  // `[a, b]: x` or `{a: b}: x` (fuzz: regressions/tank_key_is_a_sequence.yaml)
          issue(kv.first, here, path, "a key must be a plain word, not a list or a mapping");
          continue;
        }
        const std::string k = kv.first.as<std::string>();
        if (k == skip_key) continue;
        if (k == "<<") {  // yaml-cpp reads a merge key as a plain key and merges nothing
          issue(kv.first, here, path.empty() ? k : path + "." + k,
                "YAML merge keys (<<: *anchor) are not supported: write the keys out (an anchor and alias of a "
                "whole value, key: *anchor, works)");
          continue;
        }
        if (std::find(known.begin(), known.end(), k) == known.end()) {
          const std::string near = closest_match(k, known);
          const std::string kp = path.empty() ? k : path + "." + k;
          issue(kv.first, here, kp,
                fmt::format("unknown key '{}'{}; allowed keys here: {}", k,
                            near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near),
                            known.empty() ? "(none)" : join(known)));
        }
      }
    }
    for (const auto& f : keys) {
      const std::string kp = path.empty() ? f.key : path + "." + f.key;
      YAML::Node child = n.IsMap() ? n[f.key] : YAML::Node();
      if (child.IsDefined() && !child.IsNull()) {
        YAML::Node r = walk(child, f, kp, here);
        if (r.IsDefined()) outm[f.key] = r;
      } else if (f.fallback) {
        YAML::Node d = YAML::Load(*f.fallback);
        if (!d.IsNull() || f.kind == FieldKind::Map) {
          YAML::Node r = walk(d, f, kp, here);
          if (r.IsDefined()) outm[f.key] = r;
        }
      } else if (f.required) {
        issue(n, pm, kp,
              fmt::format("missing required key '{}' ({}{}: {})", f.key, f.kind_name(),
                          f.unit.empty() ? "" : ", " + f.unit, f.doc));
      }
    }
    return outm;
  }

  YAML::Node walk_plugin(const YAML::Node& n, const std::string& slot, const std::string& path, const YAML::Mark& pm) {
    const Registry& reg = *ctx.registry;
    std::string name;
    YAML::Node type_node;
    if (n.IsScalar()) {
      name = n.Scalar();
      type_node = n;
    } else if (n.IsMap() && n["type"].IsDefined() && n["type"].IsScalar()) {
      type_node = n["type"];
      name = type_node.Scalar();
    } else {
      issue(n, pm, path + ".type",
            fmt::format("choose a {} plugin with 'type: NAME'; allowed: {}", slot, join(reg.names(slot))));
      return {};
    }
    const PluginEntry* e = reg.find(slot, name);
    if (!e) {
      const auto names = reg.names(slot);
      const std::string near = closest_match(name, names);
      issue(type_node, pm, path + ".type",
            fmt::format("unknown {} plugin '{}'{}; allowed: {}", slot, name,
                        near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near), join(names)));
      return {};
    }
    if (!e->supports(ctx.dimension)) {
      std::vector<std::string> dims;
      for (int d : e->dimensions) dims.push_back(std::to_string(d));
      issue(type_node, pm, path + ".type",
            fmt::format("{} plugin '{}' does not support dimension {}; it supports: {}", slot, name, ctx.dimension,
                        join(dims)));
      return {};
    }
    YAML::Node outp =
        walk_map(n.IsMap() ? n : YAML::Node(YAML::NodeType::Map), e->params, path, mark_of(n, pm), "type");
    YAML::Node result(YAML::NodeType::Map);
    result["type"] = name;
    for (const auto& kv : outp) result[kv.first] = kv.second;
    return result;
  }
};

}  // namespace

YAML::Node validate_tree(const YAML::Node& in, const std::vector<Field>& keys, const ValidationContext& ctx) {
  std::vector<SceneIssue> issues;
  Walker w{ctx, issues};
  YAML::Node out = w.walk_map(in, keys, "", in.Mark());
  if (!issues.empty()) throw SceneError(std::move(issues));
  return out;
}

YAML::Node validate_plugin(const YAML::Node& in, const std::string& slot, const std::string& path,
                           const ValidationContext& ctx, std::vector<SceneIssue>& out) {
  Walker w{ctx, out};
  return w.walk_plugin(in, slot, path, in.Mark());
}

namespace {

// `budget`: nodes left to visit; aliases can make a small file a tree of 2^n nodes.
void find_duplicates(const YAML::Node& node, const std::string& path, const std::string& file, int depth, long& budget,
                     std::vector<SceneIssue>& out) {
  if (depth > 64 || --budget < 0) return;
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      find_duplicates(node[i], fmt::format("{}[{}]", path, i), file, depth + 1, budget, out);
    return;
  }
  if (!node.IsMap()) return;
  std::vector<std::pair<std::string, YAML::Mark>> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string();
    const std::string here = path.empty() ? key : path + "." + key;
    if (kv.first.IsScalar()) {
      const auto first = std::find_if(seen.begin(), seen.end(), [&](const auto& p) { return p.first == key; });
      if (first != seen.end()) {
        const YAML::Mark m = kv.first.Mark();
        out.push_back(SceneIssue{file, m.line + 1, m.column + 1, here,
                                 fmt::format("key '{}' is given twice in one mapping (first at line {}): the later "
                                             "value would be ignored; keep one",
                                             key, first->second.line + 1)});
      } else {
        seen.emplace_back(key, kv.first.Mark());
      }
    }
    find_duplicates(kv.second, here, file, depth + 1, budget, out);
  }
}

}  // namespace

std::vector<SceneIssue> duplicate_keys(const YAML::Node& root, const std::string& file) {
  std::vector<SceneIssue> out;
  long budget = 1000000;
  find_duplicates(root, "", file, 0, budget, out);
  return out;
}

}  // namespace sph
