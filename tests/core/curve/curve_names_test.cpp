// The shared names of the curve enums (core/curve/curve_names.h): every
// value has a name that parses back to it, the tables are in enum order, and
// the names are the ones project files have always used.
#include "core/curve/curve_names.h"

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

TEST(CurveNames, EveryHandleTypeRoundTripsInEnumOrder) {
  int i = 0;
  for (const EnumName<HandleType>& e : kHandleTypeNames) {
    EXPECT_EQ(static_cast<int>(e.value), i++);
    EXPECT_EQ(HandleTypeName(e.value), e.name);
    EXPECT_EQ(ParseHandleType(e.name), e.value);
  }
  EXPECT_EQ(i, 5);
  EXPECT_EQ(HandleTypeName(HandleType::kAutoClamped), "auto_clamped");
  EXPECT_EQ(ParseHandleType("Auto Clamped"), std::nullopt);
}

TEST(CurveNames, EveryInterpolationAndExtrapolationRoundTrips) {
  int i = 0;
  for (const EnumName<Interpolation>& e : kInterpolationNames) {
    EXPECT_EQ(static_cast<int>(e.value), i++);
    EXPECT_EQ(ParseInterpolation(InterpolationName(e.value)), e.value);
  }
  EXPECT_EQ(i, 4);
  EXPECT_EQ(InterpolationName(Interpolation::kBezier), "bezier");
  EXPECT_STREQ(InterpolationName(Interpolation::kEasing).data(), "easing");
  EXPECT_EQ(ParseInterpolation("cubic"), std::nullopt);
  for (const EnumName<Extrapolation>& e : kExtrapolationNames) {
    EXPECT_EQ(ParseExtrapolation(ExtrapolationName(e.value)), e.value);
  }
  EXPECT_EQ(ExtrapolationName(Extrapolation::kCycle), "cycle");
}

}  // namespace
}  // namespace kinevo::core
