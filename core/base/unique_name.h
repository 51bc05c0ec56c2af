// The one rule for names that must not clash (clips, characters, joints,
// nodes): the name itself when it is free, else the same name numbered from
// 2 on. Two spellings of the number: "walk (2)" as Blender and the Finder
// show it, for names a user reads (clips, characters); "hip_2" where the name
// must stay one identifier-like word (joints: DOF names are "<joint>.rx").
#pragma once

#include <set>
#include <string>

namespace kinevo::core {

enum class NameNumbering {
  kParenthesised,  // "walk (2)", "walk (3)", ...
  kUnderscore,     // "hip_2", "hip_3", ...
};

// `base` when `taken` does not hold it, else the first free numbered form,
// n >= 2. An empty base is named "unnamed" first.
std::string UniqueName(const std::string& base, const std::set<std::string>& taken,
                       NameNumbering numbering = NameNumbering::kParenthesised);

}  // namespace kinevo::core
