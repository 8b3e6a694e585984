#pragma once
// "Did you mean ...?" for misspelt keys and enum values: the nearest candidate by edit distance.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace softplan::scene_detail {

// Optimal-string-alignment distance: insertions, deletions, substitutions and transpositions of
// adjacent characters each cost 1 ("stiffnes" -> "stiffness" = 1, "dampnig" -> "damping" = 1).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `word` when it is close enough to be a plausible typo (distance at
// most max(2, |word| / 3), 1 for words of up to 3 letters, or equal ignoring case), else the first
// candidate that `word` (3+ letters) is a prefix of. The first of equally near candidates wins, so
// the answer depends only on the candidate order.
std::optional<std::string> nearest_candidate(std::string_view word,
                                             std::span<const std::string_view> candidates);

// "a, b, c" for messages.
std::string join_names(std::span<const std::string_view> names);

}  // namespace softplan::scene_detail
