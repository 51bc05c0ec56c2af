// What every kinevo-cli subcommand shares: its argument list, the error line
// it prints, and strict number parsing (the whole argument must be the number).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string>
#include <string_view>

namespace kinevo::app {

using Args = std::span<const std::string_view>;

// Prints "kinevo-cli COMMAND: MESSAGE" to stderr; returns the exit code 1.
inline int Fail(const char* command, const std::string& message) {
  std::fprintf(stderr, "kinevo-cli %s: %s\n", command, message.c_str());
  return 1;
}

// An integer in [min, max] spelling the whole of `text`.
inline bool ParseInt(std::string_view text, long long min, long long max, long long* out) {
  long long v = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || v < min || v > max) return false;
  *out = v;
  return true;
}

// A finite number spelling the whole of `text`.
inline bool ParseDouble(std::string_view text, double* out) {
  const std::string s(text);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// Whether `s` ends with `suffix`, ignoring ASCII case in `s` (for file
// extensions: "WALK.BVH" ends with ".bvh"); `suffix` is lower case.
inline bool EndsWith(std::string_view s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i) {
    char c = s[s.size() - suffix.size() + i];
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    if (c != suffix[i]) return false;
  }
  return true;
}

}  // namespace kinevo::app
