// The time axis shared by the dope sheet and the track view (ui/panels/time_ruler.h).
#include "ui/panels/time_ruler.h"

#include <gtest/gtest.h>

namespace kinevo::ui {
namespace {

TEST(TimeAxis, SecondsAndPixelsRoundTrip) {
  const TimeAxis axis{100.0f, 900.0f, 0.0f, 2.0f, 30.0f};
  EXPECT_FLOAT_EQ(axis.ToX(0.0f), 100.0f);
  EXPECT_FLOAT_EQ(axis.ToX(1.0f), 500.0f);
  EXPECT_FLOAT_EQ(axis.ToTime(700.0f), 1.5f);
  EXPECT_FLOAT_EQ(axis.PixelsPerFrame(), 800.0f / 60.0f);
}

TEST(RulerStep, LabelsStayAtLeast46PixelsApart) {
  // 800 px over 60 frames: 13.3 px a frame, so every 5th frame is labelled.
  EXPECT_EQ(RulerStep(TimeAxis{100.0f, 900.0f, 0.0f, 2.0f, 30.0f}), 5);
  // Zoomed in to 4 frames: 200 px a frame, every frame.
  EXPECT_EQ(RulerStep(TimeAxis{100.0f, 900.0f, 0.0f, 4.0f / 30.0f, 30.0f}), 1);
  // A 7 s timeline at 30 fps on 800 px: 3.8 px a frame, every 20th.
  EXPECT_EQ(RulerStep(TimeAxis{100.0f, 900.0f, 0.0f, 7.0f, 30.0f}), 20);
}

}  // namespace
}  // namespace kinevo::ui
