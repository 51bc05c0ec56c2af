#include "session/import/unique_name.h"

namespace kinevo::session {

std::string UniqueName(const std::string& base, const std::set<std::string>& taken) {
  if (!taken.count(base)) return base;
  for (int n = 2;; ++n) {
    std::string candidate = base + " (" + std::to_string(n) + ")";
    if (!taken.count(candidate)) return candidate;
  }
}

}  // namespace kinevo::session
