// The standard easing families (Penner's, as catalogued at easings.net), each
// in three modes. Every easing maps [0, 1] -> R with e(0) = 0 and e(1) = 1;
// back and elastic overshoot outside [0, 1] on purpose.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace kinevo::core {

enum class EasingFamily {
  kLinear,
  kSine,
  kQuad,
  kCubic,
  kQuart,
  kQuint,
  kExpo,
  kCirc,
  kBack,
  kElastic,
  kBounce
};
enum class EasingMode { kIn, kOut, kInOut };

struct Easing {
  EasingFamily family = EasingFamily::kLinear;
  EasingMode mode = EasingMode::kInOut;
  bool operator==(const Easing&) const = default;
};

// e(t) for t in [0, 1]; t outside is clamped.
float Ease(Easing easing, float t);
// The same in double precision (what EasingDeviation integrates).
double EaseExact(Easing easing, double t);

// Every family in every mode, families in enum order, modes in, out, in_out:
// 33 easings, for pickers, tables and tests.
inline constexpr int kEasingCount = 33;
Easing EasingAt(int index);  // index in [0, kEasingCount)

// "sine", "quad", ... and "in", "out", "in_out"; "ease_in_quad" style names via
// EasingName / ParseEasing.
std::string_view EasingFamilyName(EasingFamily family);
std::string_view EasingModeName(EasingMode mode);
std::string EasingName(Easing easing);                     // e.g. "quad.in_out"
std::optional<Easing> ParseEasing(std::string_view name);  // inverse of EasingName

// The deviation of the procedural-animation thesis (Kiss, §5.2):
// D = integral over [0, 1] of |t - e(t)| dt, by adaptive Simpson integration
// to 1e-9. 0 for linear; 1/6 for quad.in.
double EasingDeviation(Easing easing);

}  // namespace kinevo::core
