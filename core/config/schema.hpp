#pragma once
// Typed schema of a scene key or a plugin parameter: one description drives YAML
// validation, `sph plugins`, the resolved scene and the generated docs.
#include <optional>
#include <string>
#include <vector>

namespace sph {

enum class FieldKind {
  Real,     // a number
  Integer,  // a whole number
  Boolean,  // true / false
  String,   // free text, or one of `choices`
  Vector,   // a list of `dimension` numbers (a point or direction in the scene's space)
  Map,      // a mapping with the keys in `children`
  List,     // a list whose elements follow children[0]
  Slot,     // a plugin chosen by name: `{type: NAME, ...parameters}` or just `NAME`
};

struct Field {
  std::string key;
  FieldKind kind = FieldKind::Real;
  std::string doc;
  std::string unit;                     // SI unit, "" when dimensionless
  std::optional<std::string> fallback;  // default as YAML text; none and !required -> optional
  bool required = false;
  std::optional<double> min, max;  // inclusive unless the *_exclusive flag says otherwise
  bool min_exclusive = false, max_exclusive = false;
  std::vector<std::string> choices;  // allowed strings (String)
  std::vector<Field> children;       // Map: keys; List: the element schema
  std::string slot;                  // Slot: registry slot name

  // Builders, so schemas read like tables.
  static Field real(std::string key, std::string doc, std::string unit = "");
  static Field integer(std::string key, std::string doc);
  static Field boolean(std::string key, std::string doc);
  static Field string(std::string key, std::string doc, std::vector<std::string> choices = {});
  static Field vector(std::string key, std::string doc, std::string unit = "");
  static Field map(std::string key, std::string doc, std::vector<Field> children);
  static Field list(std::string key, std::string doc, Field element);
  static Field plugin(std::string key, std::string slot, std::string doc, std::string fallback);

  Field&& def(std::string yaml_text) && {
    fallback = std::move(yaml_text);
    return std::move(*this);
  }
  Field&& req() && {
    required = true;
    return std::move(*this);
  }
  Field&& range(std::optional<double> lo, std::optional<double> hi) && {
    min = lo;
    max = hi;
    return std::move(*this);
  }
  Field&& positive() && {
    min = 0.0;
    min_exclusive = true;
    return std::move(*this);
  }

  std::string kind_name() const;
  std::string range_text() const;  // "[0, 1]", "(0, inf)", "" when unbounded
};

}  // namespace sph
