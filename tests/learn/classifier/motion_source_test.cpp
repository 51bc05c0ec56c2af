#include "learn/classifier/motion_source.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "learn/classifier/augment.h"
#include "learn/features/spectrum.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::learn {
namespace {

// hips (ty, ry), l_knee (rx, rz), r_knee (rx, rz).
core::Skeleton TwoLegs() {
  core::SkeletonBuilder s_builder;
  const int hips = s_builder.AddJoint("hips", -1, glm::vec3(0.0f), glm::quat(1, 0, 0, 0),
                                      core::RotationOrder::kXYZ,
                                      {core::DofSpec{core::DofKind::kTranslateY, -1, 1, 0},
                                       core::DofSpec{core::DofKind::kRotateY, -1, 1, 0}});
  for (const char* side : {"l_knee", "r_knee"}) {
    s_builder.AddJoint(side, hips, glm::vec3(0.0f, -0.5f, 0.0f), glm::quat(1, 0, 0, 0),
                       core::RotationOrder::kXYZ,
                       {core::DofSpec{core::DofKind::kRotateX, -1, 1, 0},
                        core::DofSpec{core::DofKind::kRotateZ, -1, 1, 0}});
  }
  core::Skeleton s = s_builder.Build().value();
  return s;
}

core::BakedClip Ramp(int frames, int channels, float rate) {
  std::vector<float> values;
  for (int f = 0; f < frames; ++f) {
    for (int c = 0; c < channels; ++c) values.push_back(static_cast<float>(f * 10 + c));
  }
  return core::BakedClip::FromFrames(rate, channels, {}, std::move(values)).value();
}

TEST(MirrorMapFromNames, SwapsSidesAndFlipsYawAndRoll) {
  const core::Skeleton s = TwoLegs();
  ASSERT_TRUE(s.Validate().ok());
  const MirrorMap map = MirrorMapFromNames(s, {"left_leg", "right_leg", "spine_head"});
  ASSERT_TRUE(map.Validate(s.DofCount()).ok());
  const int lrx = s.FindDof("l_knee.rx"), rrx = s.FindDof("r_knee.rx");
  const int lrz = s.FindDof("l_knee.rz"), ry = s.FindDof("hips.ry"), ty = s.FindDof("hips.ty");
  EXPECT_EQ(map.partner[lrx], rrx);
  EXPECT_EQ(map.partner[rrx], lrx);
  EXPECT_EQ(map.partner[ty], ty);
  EXPECT_EQ(map.sign[lrx], 1.0f);
  EXPECT_EQ(map.sign[lrz], -1.0f);
  EXPECT_EQ(map.sign[ry], -1.0f);
  EXPECT_EQ(map.sign[ty], 1.0f);
  ASSERT_EQ(map.section_pairs.size(), 1u);
  EXPECT_EQ(map.section_pairs[0],
            std::make_pair(std::string("left_leg"), std::string("right_leg")));
}

TEST(CutWindow, KeepsTheFramesOfTheWindowBothEndsIncluded) {
  const core::BakedClip clip = Ramp(121, 2, 120.0f);
  auto window = CutWindow(clip, 0.25, 0.5);
  ASSERT_TRUE(window.ok()) << window.message();
  EXPECT_EQ(window->frame_count(), 31);  // frames 30 .. 60
  EXPECT_EQ(window->at(0, 1), 301.0f);
  EXPECT_EQ(window->at(30, 0), 600.0f);
  auto tail = CutWindow(clip, 0.5, -1.0);
  ASSERT_TRUE(tail.ok());
  EXPECT_EQ(tail->frame_count(), 61);
}

TEST(CutWindow, RefusesAWindowOutsideTheClip) {
  const core::BakedClip clip = Ramp(31, 1, 30.0f);
  auto late = CutWindow(clip, 0.5, 2.0);
  ASSERT_FALSE(late.ok());
  EXPECT_EQ(late.message(),
            "the window 0.500 s to 2.000 s does not lie inside the motion (0 to 1.000 s) or holds "
            "fewer than 2 frames");
  EXPECT_FALSE(CutWindow(clip, 0.6, 0.5).ok());
}

// Found in the fuzzing audit: the window's frames were rounded to long and
// narrowed to int before the range check, so an end of (2^32 + 5) / 30 s
// became frame 5 and a window far past the clip was accepted.
TEST(CutWindow, RefusesAnEndSoLateItsFrameDoesNotFitAnInt) {
  const core::BakedClip clip = Ramp(31, 1, 30.0f);
  const double end = (4294967296.0 + 5.0) / 30.0;
  auto far = CutWindow(clip, 0.0, end);
  ASSERT_FALSE(far.ok());
  EXPECT_NE(far.message().find("does not lie inside the motion (0 to 1.000 s)"), std::string::npos)
      << far.message();
  EXPECT_FALSE(CutWindow(clip, 1e300, -1.0).ok());
  EXPECT_FALSE(CutWindow(clip, 0.0, 1e300).ok());
}

TEST(Augment, StillProbabilityOneHoldsOneGroupAtItsMean) {
  LabelledMotion m{Ramp(11, 3, 30.0f), "walk", {}, "ramp"};
  AugmentOptions options;
  options.variants_per_example = 4;
  options.max_time_warp = 0.0;
  options.max_amplitude_change = 0.0;
  options.noise_sigma = 0.0;
  options.still_probability = 1.0;
  options.still_groups = {{0}, {1, 2}};
  auto variants = Augment(std::span(&m, 1), options);
  ASSERT_TRUE(variants.ok()) << variants.message();
  ASSERT_EQ(variants->size(), 4u);
  for (const LabelledMotion& v : *variants) {
    const bool first = v.name.ends_with("~still0");
    ASSERT_TRUE(first || v.name.ends_with("~still1")) << v.name;
    for (int f = 0; f < 11; ++f) {
      // Channel c's mean over frames 0..10 is 50 + c.
      EXPECT_FLOAT_EQ(v.clip.at(f, 0), first ? 50.0f : static_cast<float>(f * 10));
      EXPECT_FLOAT_EQ(v.clip.at(f, 2), first ? static_cast<float>(f * 10 + 2) : 52.0f);
    }
  }
}

TEST(SpectrumOptions, FirstBinSkipsTheMean) {
  SpectrumOptions options;
  options.sample_count = 8;
  options.bin_count = 2;
  options.first_bin = 1;
  ASSERT_TRUE(options.Validate().ok());
  auto transform = SpectrumTransform::Create(options);
  ASSERT_TRUE(transform.ok());
  std::vector<float> x(8), out(2);
  for (int k = 0; k < 8; ++k) x[k] = 3.0f + std::cos(2.0f * std::numbers::pi_v<float> * k / 8.0f);
  transform->FeaturesOfSamples(x, out);
  EXPECT_NEAR(out[0], 4.0f, 1e-5);  // Re X_1 = N/2 for a unit cosine; the mean 3 is gone
  EXPECT_NEAR(out[1], 0.0f, 1e-5);
  options.first_bin = 4;
  EXPECT_EQ(options.Validate().message(),
            "spectrum first_bin: expected 0 .. 3 (first_bin + bin_count <= 5), got 4");
}

}  // namespace
}  // namespace kinevo::learn
