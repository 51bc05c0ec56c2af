#include "core/base/unique_name.h"

namespace kinevo::core {

std::string UniqueName(const std::string& base, const std::set<std::string>& taken,
                       NameNumbering numbering) {
  const std::string stem = base.empty() ? "unnamed" : base;
  if (!taken.count(stem)) return stem;
  for (int n = 2;; ++n) {
    std::string candidate = numbering == NameNumbering::kParenthesised
                                ? stem + " (" + std::to_string(n) + ")"
                                : stem + "_" + std::to_string(n);
    if (!taken.count(candidate)) return candidate;
  }
}

}  // namespace kinevo::core
