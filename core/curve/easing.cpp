// The easing families in their closed forms (Penner's equations as catalogued
// at easings.net), their names, and the deviation integral D of the
// procedural-animation thesis.
//
// Every family is written once as its "in" curve e_in; the "out" and "in-out"
// modes derive from it (out(t) = 1 - in(1 - t); in_out halves in and out),
// except back and elastic, whose in-out forms use their own constants (c2, c5)
// as in the reference equations. Bounce is defined by its out form.
#include "core/curve/easing.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cctype>
#include <cmath>
#include <vector>

namespace kinevo::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
// Back: overshoot constants (10 % overshoot for c1; c2 for the in-out form).
constexpr double kBackC1 = 1.70158;
constexpr double kBackC2 = kBackC1 * 1.525;
constexpr double kBackC3 = kBackC1 + 1.0;
// Elastic: angular frequencies of the in/out (c4) and in-out (c5) forms.
constexpr double kElasticC4 = 2.0 * kPi / 3.0;
constexpr double kElasticC5 = 2.0 * kPi / 4.5;
// Bounce: four parabolic arcs of height 1, 1/4, 1/16, 1/64 below 1.
constexpr double kBounceN1 = 7.5625;
constexpr double kBounceD1 = 2.75;

constexpr std::array<EasingFamily, 11> kFamilies = {
    EasingFamily::kLinear, EasingFamily::kSine,    EasingFamily::kQuad,  EasingFamily::kCubic,
    EasingFamily::kQuart,  EasingFamily::kQuint,   EasingFamily::kExpo,  EasingFamily::kCirc,
    EasingFamily::kBack,   EasingFamily::kElastic, EasingFamily::kBounce};
static_assert(kFamilies.size() * 3 == kEasingCount);
constexpr std::array<EasingMode, 3> kModes = {EasingMode::kIn, EasingMode::kOut,
                                              EasingMode::kInOut};

double BounceOut(double t) {
  if (t < 1.0 / kBounceD1) return kBounceN1 * t * t;
  if (t < 2.0 / kBounceD1) {
    t -= 1.5 / kBounceD1;
    return kBounceN1 * t * t + 0.75;
  }
  if (t < 2.5 / kBounceD1) {
    t -= 2.25 / kBounceD1;
    return kBounceN1 * t * t + 0.9375;
  }
  t -= 2.625 / kBounceD1;
  return kBounceN1 * t * t + 0.984375;
}

// The "in" curve of every family but bounce (whose out curve is primary).
double In(EasingFamily family, double t) {
  switch (family) {
    case EasingFamily::kLinear:
      return t;
    case EasingFamily::kSine:
      return 1.0 - std::cos(t * kPi / 2.0);
    case EasingFamily::kQuad:
      return t * t;
    case EasingFamily::kCubic:
      return t * t * t;
    case EasingFamily::kQuart:
      return t * t * t * t;
    case EasingFamily::kQuint:
      return t * t * t * t * t;
    case EasingFamily::kExpo:
      return t <= 0.0 ? 0.0 : std::exp2(10.0 * t - 10.0);
    case EasingFamily::kCirc:
      return 1.0 - std::sqrt(std::max(0.0, 1.0 - t * t));
    case EasingFamily::kBack:
      return kBackC3 * t * t * t - kBackC1 * t * t;
    case EasingFamily::kElastic:
      if (t <= 0.0) return 0.0;
      if (t >= 1.0) return 1.0;
      return -std::exp2(10.0 * t - 10.0) * std::sin((t * 10.0 - 10.75) * kElasticC4);
    case EasingFamily::kBounce:
      return 1.0 - BounceOut(1.0 - t);
  }
  return t;
}

double Out(EasingFamily family, double t) {
  if (family == EasingFamily::kBounce) return BounceOut(t);
  // Expo's out form is exact at 1 (1 - 2^-10t would stop at 1 - 2^-10).
  if (family == EasingFamily::kExpo) return t >= 1.0 ? 1.0 : 1.0 - std::exp2(-10.0 * t);
  return 1.0 - In(family, 1.0 - t);
}

double InOut(EasingFamily family, double t) {
  switch (family) {
    case EasingFamily::kBack: {
      if (t < 0.5) {
        const double s = 2.0 * t;
        return s * s * ((kBackC2 + 1.0) * s - kBackC2) / 2.0;
      }
      const double s = 2.0 * t - 2.0;
      return (s * s * ((kBackC2 + 1.0) * s + kBackC2) + 2.0) / 2.0;
    }
    case EasingFamily::kElastic:
      if (t <= 0.0) return 0.0;
      if (t >= 1.0) return 1.0;
      if (t < 0.5)
        return -(std::exp2(20.0 * t - 10.0) * std::sin((20.0 * t - 11.125) * kElasticC5)) / 2.0;
      return std::exp2(-20.0 * t + 10.0) * std::sin((20.0 * t - 11.125) * kElasticC5) / 2.0 + 1.0;
    case EasingFamily::kExpo:
      if (t <= 0.0) return 0.0;
      if (t >= 1.0) return 1.0;
      break;
    default:
      break;
  }
  if (t < 0.5) return In(family, 2.0 * t) / 2.0;
  return (1.0 + Out(family, 2.0 * t - 1.0)) / 2.0;
}

std::string Lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

std::optional<EasingFamily> ParseFamily(std::string_view name) {
  for (EasingFamily f : kFamilies) {
    if (EasingFamilyName(f) == name) return f;
  }
  return std::nullopt;
}

std::optional<EasingMode> ParseMode(std::string_view name) {
  if (name == "in") return EasingMode::kIn;
  if (name == "out") return EasingMode::kOut;
  if (name == "in_out" || name == "inout") return EasingMode::kInOut;
  return std::nullopt;
}

// Adaptive Simpson on [a, b] with the classic Richardson-corrected stopping
// rule |S(left) + S(right) - S| <= 15 eps.
template <typename F>
double Simpson(const F& f, double a, double b, double fa, double fm, double fb, double whole,
               double eps, int depth) {
  const double m = 0.5 * (a + b);
  const double lm = 0.5 * (a + m);
  const double rm = 0.5 * (m + b);
  const double flm = f(lm);
  const double frm = f(rm);
  const double left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
  const double right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
  const double delta = left + right - whole;
  if (depth <= 0 || std::abs(delta) <= 15.0 * eps) return left + right + delta / 15.0;
  return Simpson(f, a, m, fa, flm, fm, left, eps / 2.0, depth - 1) +
         Simpson(f, m, b, fm, frm, fb, right, eps / 2.0, depth - 1);
}

template <typename F>
double Integrate(const F& f, double a, double b, double eps) {
  const double fa = f(a);
  const double fb = f(b);
  const double fm = f(0.5 * (a + b));
  const double whole = (b - a) / 6.0 * (fa + 4.0 * fm + fb);
  return Simpson(f, a, b, fa, fm, fb, whole, eps, 50);
}

}  // namespace

double EaseExact(Easing easing, double t) {
  // Exact ends for every family (1 - cos(pi/2) and friends round off 0).
  if (!(t > 0.0)) return 0.0;
  if (t >= 1.0) return 1.0;
  switch (easing.mode) {
    case EasingMode::kIn:
      return In(easing.family, t);
    case EasingMode::kOut:
      return Out(easing.family, t);
    case EasingMode::kInOut:
      return InOut(easing.family, t);
  }
  return t;
}

float Ease(Easing easing, float t) {
  return static_cast<float>(EaseExact(easing, t));
}

Easing EasingAt(int index) {
  assert(index >= 0 && index < kEasingCount);
  return Easing{kFamilies[index / 3], kModes[index % 3]};
}

std::string_view EasingFamilyName(EasingFamily family) {
  switch (family) {
    case EasingFamily::kLinear:
      return "linear";
    case EasingFamily::kSine:
      return "sine";
    case EasingFamily::kQuad:
      return "quad";
    case EasingFamily::kCubic:
      return "cubic";
    case EasingFamily::kQuart:
      return "quart";
    case EasingFamily::kQuint:
      return "quint";
    case EasingFamily::kExpo:
      return "expo";
    case EasingFamily::kCirc:
      return "circ";
    case EasingFamily::kBack:
      return "back";
    case EasingFamily::kElastic:
      return "elastic";
    case EasingFamily::kBounce:
      return "bounce";
  }
  return "linear";
}

std::string_view EasingModeName(EasingMode mode) {
  switch (mode) {
    case EasingMode::kIn:
      return "in";
    case EasingMode::kOut:
      return "out";
    case EasingMode::kInOut:
      return "in_out";
  }
  return "in_out";
}

std::string EasingName(Easing easing) {
  std::string name(EasingFamilyName(easing.family));
  name += '.';
  name += EasingModeName(easing.mode);
  return name;
}

std::optional<Easing> ParseEasing(std::string_view name) {
  std::string s = Lower(name);
  // "family.mode", the canonical form.
  if (const size_t dot = s.find('.'); dot != std::string::npos) {
    const auto family = ParseFamily(std::string_view(s).substr(0, dot));
    const auto mode = ParseMode(std::string_view(s).substr(dot + 1));
    if (!family || !mode) return std::nullopt;
    return Easing{*family, *mode};
  }
  // A bare family (mode in_out, the most common choice): "quad", "linear".
  if (const auto family = ParseFamily(s)) return Easing{*family, EasingMode::kInOut};
  // easings.net style: "ease_in_out_quad", "easeInOutQuad" (lowered above).
  std::string compact;
  for (char c : s) {
    if (c != '_' && c != '-') compact += c;
  }
  if (compact.rfind("ease", 0) != 0) return std::nullopt;
  std::string_view rest = std::string_view(compact).substr(4);
  EasingMode mode;
  if (rest.rfind("inout", 0) == 0) {
    mode = EasingMode::kInOut;
    rest.remove_prefix(5);
  } else if (rest.rfind("in", 0) == 0) {
    mode = EasingMode::kIn;
    rest.remove_prefix(2);
  } else if (rest.rfind("out", 0) == 0) {
    mode = EasingMode::kOut;
    rest.remove_prefix(3);
  } else {
    return std::nullopt;
  }
  const auto family = ParseFamily(rest);
  if (!family) return std::nullopt;
  return Easing{*family, mode};
}

double EasingDeviation(Easing easing) {
  const auto g = [easing](double t) { return t - EaseExact(easing, t); };
  const auto f = [&g](double t) { return std::abs(g(t)); };

  // |g| has kinks where g changes sign, and g itself has kinks at 0.5 (in-out)
  // and at the bounce arcs' junctions. Simpson converges slowly across kinks,
  // so integrate piecewise between them: sign changes are bracketed on a fine
  // grid (finer than the shortest elastic/bounce lobe) and refined by bisection.
  std::vector<double> cuts = {0.0, 0.5, 1.0};
  constexpr int kGrid = 2048;
  double t0 = 0.0;
  double g0 = g(t0);
  for (int i = 1; i <= kGrid; ++i) {
    const double t1 = static_cast<double>(i) / kGrid;
    const double g1 = g(t1);
    if ((g0 < 0.0 && g1 > 0.0) || (g0 > 0.0 && g1 < 0.0)) {
      double lo = t0, hi = t1, glo = g0;
      for (int k = 0; k < 60 && hi - lo > 1e-16; ++k) {
        const double mid = 0.5 * (lo + hi);
        const double gm = g(mid);
        if ((gm < 0.0) == (glo < 0.0)) {
          lo = mid;
          glo = gm;
        } else {
          hi = mid;
        }
      }
      cuts.push_back(0.5 * (lo + hi));
    }
    t0 = t1;
    g0 = g1;
  }
  if (easing.family == EasingFamily::kBounce) {
    // Junctions of the out curve's arcs, mapped into each mode's time.
    for (double j : {1.0 / kBounceD1, 2.0 / kBounceD1, 2.5 / kBounceD1}) {
      switch (easing.mode) {
        case EasingMode::kOut:
          cuts.push_back(j);
          break;
        case EasingMode::kIn:
          cuts.push_back(1.0 - j);
          break;
        case EasingMode::kInOut:
          cuts.push_back((1.0 - j) / 2.0);
          cuts.push_back((1.0 + j) / 2.0);
          break;
      }
    }
  }
  std::sort(cuts.begin(), cuts.end());

  double total = 0.0;
  const double eps = 1e-12;  // per piece; a few dozen pieces stay far below 1e-9
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i];
    const double b = cuts[i + 1];
    if (b - a <= 0.0) continue;
    // Expo and elastic are exactly 0 and 1 at the ends by definition while
    // their formulas tend to 2^-10 off 1 there; one point does not change the
    // integral, and the adaptive refinement absorbs it in a few levels.
    total += Integrate(f, a, b, eps);
  }
  return total;
}

}  // namespace kinevo::core
