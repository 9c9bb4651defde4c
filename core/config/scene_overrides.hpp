#pragma once
// `--set key.path=value` overrides, applied to the YAML tree before validation so they
// get exactly the same checks as the file.
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace sph {

// Applies each "a.b[1].c=value" to `root` (value parsed as YAML: 0.1, true, [1, 2], {type: x}).
// Returns the normalised key paths that were set. Throws SceneError on a malformed override.
std::set<std::string> apply_overrides(YAML::Node& root, const std::vector<std::string>& overrides);

}  // namespace sph
