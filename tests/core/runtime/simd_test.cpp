#include "core/runtime/simd.h"

#include <gtest/gtest.h>

#include <cmath>

namespace kinevo::core::simd {
namespace {

// SinCos against libm's sincosf over [-pi, pi] (the half angles of any DOF
// within its default limits) and a wider range (unwrapped captures).
TEST(SimdTest, SinCosMatchesSincosf) {
  for (const float range : {3.14159265f, 400.0f}) {
    float worst = 0.0f;
    for (int i = 0; i <= 20000; i += 4) {
      alignas(16) float a[4], s[4], c[4];
      for (int k = 0; k < 4; ++k)
        a[k] = -range + 2.0f * range * static_cast<float>(i + k) / 20003.0f;
      F4 sv, cv;
      SinCos(Load(a), &sv, &cv);
      Store(s, sv);
      Store(c, cv);
      for (int k = 0; k < 4; ++k) {
        float es, ec;
        ::sincosf(a[k], &es, &ec);
        worst = std::max({worst, std::abs(s[k] - es), std::abs(c[k] - ec)});
      }
    }
    EXPECT_LE(worst, range < 10.0f ? 2.5e-7f : 2e-6f) << "range " << range;
  }
}

TEST(SimdTest, SinCosGivesTheQuadrantsSigns) {
  alignas(16) const float a[4] = {0.5f, 2.0f, -2.5f, 4.5f};
  alignas(16) float s[4], c[4];
  F4 sv, cv;
  SinCos(Load(a), &sv, &cv);
  Store(s, sv);
  Store(c, cv);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(s[k], std::sin(a[k]), 3e-7f) << a[k];
    EXPECT_NEAR(c[k], std::cos(a[k]), 3e-7f) << a[k];
  }
}

}  // namespace
}  // namespace kinevo::core::simd
