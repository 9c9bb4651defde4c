#pragma once
// "Did you mean" for misspelled plugin names and scene keys.
#include <string>
#include <string_view>
#include <vector>

namespace sph {

// Levenshtein distance (insert, delete, substitute), case-sensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word`, or "" if none is close enough to be a plausible typo
// (distance at most max(2, |word| / 3)).
std::string closest_match(std::string_view word, const std::vector<std::string>& candidates);

// "a, b, c"
std::string join(const std::vector<std::string>& items, std::string_view sep = ", ");

}  // namespace sph
