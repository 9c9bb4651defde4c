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

// `text` as one shell word: as it is when it holds only letters, digits and _ . / - + :,
// else in single quotes (a ' inside as '\''), for commands a user copies from a message.
std::string shell_quoted(std::string_view text);

}  // namespace sph
