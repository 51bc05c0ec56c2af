// The one rule for names that must not clash (clips, characters, nodes):
// the name itself when it is free, else "NAME (2)", "NAME (3)", ... as
// Blender and the Finder do.
#pragma once

#include <set>
#include <string>

namespace kinevo::session {

// `base` when `taken` does not hold it, else the first free "base (n)", n >= 2.
std::string UniqueName(const std::string& base, const std::set<std::string>& taken);

}  // namespace kinevo::session
