#pragma once
// Strict validation of a YAML tree against a schema (core/config/schema.hpp) and the
// plugin registry. Every problem becomes a SceneIssue with file:line:column, the key
// path, what is allowed and the closest match; the result is the resolved tree with
// every default filled in.
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/config/errors.hpp"
#include "core/config/schema.hpp"
#include "core/registry/registry.hpp"

namespace sph {

struct ValidationContext {
  std::string file;                    // shown in messages
  const Registry* registry = nullptr;  // for Slot fields
  int dimension = 2;                   // length of Vector fields; plugin support check
  std::set<std::string> overridden;    // key paths set from the command line (--set)
};

// Validates `in` as a mapping with the given keys. Returns the resolved tree, or throws
// SceneError with every issue found.
YAML::Node validate_tree(const YAML::Node& in, const std::vector<Field>& keys, const ValidationContext& ctx);

// Validates one plugin block ({type: NAME, ...}) for `slot`; appends issues to `out`.
YAML::Node validate_plugin(const YAML::Node& in, const std::string& slot, const std::string& path,
                           const ValidationContext& ctx, std::vector<SceneIssue>& out);

// Every key given twice in one mapping anywhere under `root`: yaml-cpp keeps the first
// value and drops the later one without a word, so an override appended at the end of a
// file would do nothing. One issue per repeat, located at it, naming the first's line.
std::vector<SceneIssue> duplicate_keys(const YAML::Node& root, const std::string& file);

}  // namespace sph
