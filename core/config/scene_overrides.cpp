#include "core/config/scene_overrides.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "core/config/errors.hpp"

namespace sph {

namespace {

struct Step {
  std::string key;  // map key, or "" for an index
  long index = -1;
};

std::vector<Step> parse_path(const std::string& path, const std::string& whole) {
  std::vector<Step> steps;
  std::size_t i = 0;
  auto fail = [&](const std::string& why) {
    throw SceneError({SceneIssue{"--set", 0, 0, path, fmt::format("malformed override '{}': {}", whole, why)}});
  };
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) fail("missing ']'");
      // Digits only: std::stol would read [0x1] as [0] and [-1] as an index.
      const std::string digits = path.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.size() > 9 ||
          !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
        fail(fmt::format("list index [{}] must be a whole number 0, 1, 2, ...", digits));
      steps.push_back({"", std::stol(digits)});
      i = close + 1;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) fail("empty key after the last '.'");
      }
    } else {
      std::size_t end = path.find_first_of(".[", i);
      if (end == std::string::npos) end = path.size();
      if (end == i) fail("empty key");
      steps.push_back({path.substr(i, end - i), -1});
      i = end;
      if (i < path.size() && path[i] == '.') {
        ++i;
        if (i == path.size()) fail("empty key after the last '.'");
      }
    }
  }
  if (steps.empty()) fail("empty key path");
  return steps;
}

void set_path(YAML::Node& root, const std::vector<Step>& steps, const YAML::Node& value, const std::string& path) {
  YAML::Node cur;
  cur.reset(root);
  for (std::size_t s = 0; s + 1 < steps.size(); ++s) {
    YAML::Node next;
    if (steps[s].index >= 0) {
      if (!cur.IsSequence() || steps[s].index >= static_cast<long>(cur.size()))
        throw SceneError({SceneIssue{"--set", 0, 0, path, fmt::format("no list element [{}] here", steps[s].index)}});
      next.reset(cur[static_cast<std::size_t>(steps[s].index)]);
    } else {
      if (!cur[steps[s].key].IsDefined() || cur[steps[s].key].IsNull()) {
        cur[steps[s].key] = YAML::Node(YAML::NodeType::Map);
      } else if (cur[steps[s].key].IsScalar()) {
        // `kernel: wendland` and --set physics.kernel.x=...: the plugin name becomes {type: NAME}.
        YAML::Node block(YAML::NodeType::Map);
        block["type"] = cur[steps[s].key].Scalar();
        cur[steps[s].key] = block;
      }
      next.reset(cur[steps[s].key]);
    }
    cur.reset(next);
  }
  const Step& last = steps.back();
  if (last.index >= 0) {
    if (!cur.IsSequence() || last.index >= static_cast<long>(cur.size()))
      throw SceneError({SceneIssue{"--set", 0, 0, path, fmt::format("no list element [{}] here", last.index)}});
    cur[static_cast<std::size_t>(last.index)] = value;
  } else if (cur[last.key].IsMap() && value.IsScalar() && last.key != "type") {
    // `--set physics.kernel=cubic` replaces a plugin block by {type: cubic}: the old
    // block's parameters belong to the old plugin.
    YAML::Node block = YAML::Node(YAML::NodeType::Map);
    block["type"] = value;
    cur[last.key] = block;
  } else {
    cur[last.key] = value;
  }
}

}  // namespace

std::set<std::string> apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides) {
  std::set<std::string> paths;
  for (const auto& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw SceneError({SceneIssue{"--set", 0, 0, o, fmt::format("malformed override '{}': expected KEY=VALUE", o)}});
    const std::string path = o.substr(0, eq);
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw SceneError({SceneIssue{"--set", 0, 0, path, fmt::format("value is not valid YAML: {}", e.msg)}});
    }
    const auto steps = parse_path(path, o);
    try {
      set_path(root, steps, value, path);
    } catch (const YAML::Exception& e) {
      throw SceneError({SceneIssue{"--set", 0, 0, path, fmt::format("cannot set '{}' here: {}", path, e.msg)}});
    }
    std::string norm;
    for (const auto& st : steps)
      norm += st.index >= 0 ? fmt::format("[{}]", st.index) : (norm.empty() ? "" : ".") + st.key;
    paths.insert(norm);
  }
  return paths;
}

}  // namespace sph
