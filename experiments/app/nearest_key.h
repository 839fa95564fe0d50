// "Did you mean ...?" for misspelt config keys and names.
#pragma once

#include <string>
#include <vector>

namespace motionopt {

// Levenshtein distance (insertions, deletions, substitutions all cost 1).
int edit_distance(const std::string& a, const std::string& b);

// The candidate closest to `word`, or "" when none is close enough to be a plausible typo
// (distance at most max(2, |word| / 3)). Ties go to the earlier candidate.
std::string nearest_key(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace motionopt
