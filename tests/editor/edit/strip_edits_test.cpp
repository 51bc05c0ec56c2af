// Dragging clip strips on timeline tracks (ui/edit/strip_edits.h): moving,
// trimming both edges and the blend handles, always leaving a valid strip.
#include "ui/edit/strip_edits.h"

#include <gtest/gtest.h>

namespace kinevo::ui {
namespace {

constexpr float kRate = 30.0f;

core::ClipStrip Walk() {
  core::ClipStrip s;
  s.clip = "walk";
  s.start = 1.0f;
  s.offset = 0.5f;
  s.length = 2.0f;
  s.speed = 1.0f;
  s.blend_in = 0.2f;
  s.blend_out = 0.4f;
  return s;
}

TEST(DragStrip, BodyMovesTheStartSnappedToFrames) {
  core::ClipStrip s = DragStrip(Walk(), StripPart::kBody, 0.51f, kRate);
  EXPECT_FLOAT_EQ(s.start, 45.0f / kRate);  // 1.51 s → frame 45
  EXPECT_FLOAT_EQ(s.length, 2.0f);
  EXPECT_FLOAT_EQ(s.offset, 0.5f);
  EXPECT_FLOAT_EQ(s.blend_in, 0.2f);
}

TEST(DragStrip, TrimInMovesStartAndOffsetAndKeepsTheEnd) {
  core::ClipStrip s = DragStrip(Walk(), StripPart::kTrimIn, 0.3f, 0.0f);
  EXPECT_FLOAT_EQ(s.start, 1.3f);
  EXPECT_FLOAT_EQ(s.End(), 3.0f);
  EXPECT_FLOAT_EQ(s.offset, 0.8f);
  // Past the clip's start: stops where the strip shows clip time 0.
  s = DragStrip(Walk(), StripPart::kTrimIn, -2.0f, 0.0f);
  EXPECT_FLOAT_EQ(s.start, 0.5f);
  EXPECT_FLOAT_EQ(s.offset, 0.0f);
  EXPECT_FLOAT_EQ(s.length, 2.5f);
  // At double speed a second of trim is two seconds of clip.
  core::ClipStrip fast = Walk();
  fast.speed = 2.0f;
  s = DragStrip(fast, StripPart::kTrimIn, 0.25f, 0.0f);
  EXPECT_FLOAT_EQ(s.offset, 1.0f);
}

TEST(DragStrip, TrimOutKeepsAFrameAndShortensTheBlends) {
  core::ClipStrip s = DragStrip(Walk(), StripPart::kTrimOut, 1.0f, kRate);
  EXPECT_FLOAT_EQ(s.start, 1.0f);
  EXPECT_FLOAT_EQ(s.length, 3.0f);
  s = DragStrip(Walk(), StripPart::kTrimOut, -5.0f, kRate);
  EXPECT_FLOAT_EQ(s.length, 1.0f / kRate);
  EXPECT_LE(s.blend_in + s.blend_out, s.length + 1e-6f);
  EXPECT_TRUE(core::ValidateStrip(s));
}

TEST(DragStrip, BlendHandlesStayWithinTheStrip) {
  core::ClipStrip s = DragStrip(Walk(), StripPart::kBlendIn, 0.3f, 0.0f);
  EXPECT_NEAR(s.blend_in, 0.5f, 1e-6f);
  s = DragStrip(Walk(), StripPart::kBlendIn, -1.0f, 0.0f);
  EXPECT_FLOAT_EQ(s.blend_in, 0.0f);
  s = DragStrip(Walk(), StripPart::kBlendIn, 5.0f, 0.0f);
  EXPECT_FLOAT_EQ(s.blend_in, 1.6f);                         // up to the fade-out
  s = DragStrip(Walk(), StripPart::kBlendOut, -0.2f, 0.0f);  // left lengthens the fade-out
  EXPECT_NEAR(s.blend_out, 0.6f, 1e-6f);
  s = DragStrip(Walk(), StripPart::kBlendOut, 1.0f, 0.0f);
  EXPECT_FLOAT_EQ(s.blend_out, 0.0f);
}

TEST(MakeStrip, PlaysTheWholeClipOnce) {
  core::ClipStrip s = MakeStrip("run", 0.7f, 2.0f);
  EXPECT_EQ(s.clip, "run");
  EXPECT_FLOAT_EQ(s.start, 2.0f);
  EXPECT_FLOAT_EQ(s.length, 0.7f);
  EXPECT_FLOAT_EQ(s.offset, 0.0f);
  EXPECT_TRUE(core::ValidateStrip(s));
}

}  // namespace
}  // namespace kinevo::ui
