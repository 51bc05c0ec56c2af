#include "learn/classifier/augment.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::learn {
namespace {

// `frames` frames of `dofs` DOFs plus `env` environment channels; DOF d of
// frame f holds 10 d + f, environment channels hold 100 + f.
core::BakedClip Ramps(int frames, int dofs, int env = 0) {
  std::vector<std::string> names;
  std::vector<float> values;
  for (int e = 0; e < env; ++e) names.push_back("env" + std::to_string(e));
  for (int f = 0; f < frames; ++f) {
    for (int d = 0; d < dofs; ++d) values.push_back(static_cast<float>(10 * d + f));
    for (int e = 0; e < env; ++e) values.push_back(static_cast<float>(100 + f));
  }
  return core::BakedClip::FromFrames(30.0f, dofs, std::move(names), std::move(values)).value();
}

TEST(TimeWarp, ZeroIsTheIdentityAndTheEndsStay) {
  const core::BakedClip clip = Ramps(11, 2);
  EXPECT_EQ(TimeWarp(clip, 0.0).values(), clip.values());
  const core::BakedClip warped = TimeWarp(clip, 0.5);
  EXPECT_FLOAT_EQ(warped.at(0, 1), clip.at(0, 1));
  EXPECT_FLOAT_EQ(warped.at(10, 1), clip.at(10, 1));
}

TEST(TimeWarp, FollowsTheQuadraticWarp) {
  // Channel 0 is the frame index f, so the warped frame f holds
  // s(u) (F - 1) with u = f / (F - 1), s(u) = u + a u (1 - u).
  const core::BakedClip clip = Ramps(11, 1, 1);
  const double a = 0.4;
  const core::BakedClip warped = TimeWarp(clip, a);
  for (int f = 0; f <= 10; ++f) {
    const double u = f / 10.0;
    EXPECT_NEAR(warped.at(f, 0), 10.0 * (u + a * u * (1 - u)), 1e-5) << f;
    EXPECT_NEAR(warped.at(f, 1), 100.0 + 10.0 * (u + a * u * (1 - u)), 1e-4) << f;  // env too
  }
  // Monotonic, as |a| < 1 promises.
  const core::BakedClip strong = TimeWarp(clip, -0.95);
  for (int f = 1; f <= 10; ++f) EXPECT_GT(strong.at(f, 0), strong.at(f - 1, 0));
}

TEST(ScaleAmplitude, ScalesDofsAboutTheirMeanAndLeavesEnvironment) {
  const core::BakedClip clip = Ramps(5, 2, 1);  // DOF 1: 10, 11, 12, 13, 14 (mean 12)
  const core::BakedClip scaled = ScaleAmplitude(clip, 1.5);
  EXPECT_FLOAT_EQ(scaled.at(0, 1), 9.0f);
  EXPECT_FLOAT_EQ(scaled.at(2, 1), 12.0f);
  EXPECT_FLOAT_EQ(scaled.at(4, 1), 15.0f);
  EXPECT_FLOAT_EQ(scaled.at(4, 2), 104.0f);  // environment unchanged
}

TEST(AddNoise, IsSeededAndHasTheRequestedSpread) {
  const core::BakedClip still =
      core::BakedClip::FromFrames(30.0f, 2, {"env"}, std::vector<float>(15000, 1.0f)).value();
  const core::BakedClip a = AddNoise(still, 0.05, 7);
  const core::BakedClip b = AddNoise(still, 0.05, 7);
  const core::BakedClip c = AddNoise(still, 0.05, 8);
  EXPECT_EQ(a.values(), b.values());
  EXPECT_NE(a.values(), c.values());
  double sum = 0.0, sum_sq = 0.0;
  for (int f = 0; f < 5000; ++f) {
    for (int d = 0; d < 2; ++d) {
      const double e = a.at(f, d) - 1.0;
      sum += e;
      sum_sq += e * e;
    }
    EXPECT_EQ(a.at(f, 2), 1.0f);  // environment untouched
  }
  const double mean = sum / 10000, sd = std::sqrt(sum_sq / 10000 - mean * mean);
  EXPECT_NEAR(mean, 0.0, 0.002);  // 4 standard errors
  EXPECT_NEAR(sd, 0.05, 0.0015);
}

TEST(Mirror, SwapsPartnersAndFlipsSigns) {
  const core::BakedClip clip = Ramps(3, 3);  // DOFs 0 and 2 are a left/right pair, 1 the spine
  MirrorMap map;
  map.partner = {2, 1, 0};
  map.sign = {1, -1, 1};
  auto mirrored = Mirror(clip, map);
  ASSERT_TRUE(mirrored.ok()) << mirrored.message();
  for (int f = 0; f < 3; ++f) {
    EXPECT_EQ(mirrored->at(f, 0), clip.at(f, 2));
    EXPECT_EQ(mirrored->at(f, 1), -clip.at(f, 1));
    EXPECT_EQ(mirrored->at(f, 2), clip.at(f, 0));
  }
  // Mirroring twice gives the original back.
  auto back = Mirror(*mirrored, map);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->values(), clip.values());
}

TEST(Mirror, RejectsMapsThatAreNotInvolutions) {
  const core::BakedClip clip = Ramps(3, 3);
  MirrorMap map;
  map.partner = {2, 1};
  map.sign = {1, 1};
  EXPECT_EQ(Mirror(clip, map).message(),
            "mirror map: expected 3 partners and signs (one per DOF), got 2 and 2");
  map.partner = {1, 2, 0};
  map.sign = {1, 1, 1};
  EXPECT_EQ(Mirror(clip, map).message(),
            "mirror map partner/0: DOF 0 mirrors to 1 but 1 mirrors to 2");
  map.partner = {0, 1, 5};
  EXPECT_EQ(Mirror(clip, map).message(), "mirror map partner/2: DOF 5 is outside the 3 DOFs");
  map.partner = {0, 1, 2};
  map.sign = {1, 0.5f, 1};
  EXPECT_EQ(Mirror(clip, map).message(), "mirror map sign/1: expected 1 or -1");
}

TEST(Augment, MakesMirrorsAndVariantsWithLabelsAndNames) {
  LabelledMotion kick;
  kick.clip = Ramps(20, 3);
  kick.label = "kick";
  kick.name = "kick_01";
  kick.section_labels["left"] = "kick";
  kick.section_labels["right"] = "walk";
  AugmentOptions options;
  options.variants_per_example = 2;
  options.mirror = true;
  options.mirror_map.partner = {2, 1, 0};
  options.mirror_map.sign = {1, 1, 1};
  options.mirror_map.section_pairs = {{"left", "right"}};
  options.seed = 5;
  const std::vector<LabelledMotion> examples = {kick};
  auto out = Augment(examples, options);
  ASSERT_TRUE(out.ok()) << out.message();
  // The mirror, then 2 variants of the original and 2 of the mirror.
  ASSERT_EQ(out->size(), 5u);
  EXPECT_EQ((*out)[0].name, "kick_01~mirror");
  EXPECT_EQ((*out)[0].section_labels.at("left"), "walk");
  EXPECT_EQ((*out)[0].section_labels.at("right"), "kick");
  EXPECT_EQ((*out)[1].name, "kick_01~variant0");
  EXPECT_EQ((*out)[2].name, "kick_01~variant1");
  EXPECT_EQ((*out)[3].name, "kick_01~mirror~variant0");
  EXPECT_EQ((*out)[3].section_labels.at("left"), "walk");
  for (const LabelledMotion& m : *out) {
    EXPECT_EQ(m.label, "kick");
    EXPECT_EQ(m.clip.frame_count(), 20);
    EXPECT_EQ(m.clip.channel_count(), 3);
  }
  // Variants differ from their base and from each other, within the bounds:
  // amplitude at most 1.2x about the mean plus a little noise.
  EXPECT_NE((*out)[1].clip.values(), kick.clip.values());
  EXPECT_NE((*out)[1].clip.values(), (*out)[2].clip.values());
  for (int f = 0; f < 20; ++f) {
    EXPECT_NEAR((*out)[1].clip.at(f, 0), 9.5, 1.2 * 9.5 + 0.1);
  }
  // Seeded.
  auto again = Augment(examples, options);
  ASSERT_TRUE(again.ok());
  for (size_t i = 0; i < out->size(); ++i)
    EXPECT_EQ((*out)[i].clip.values(), (*again)[i].clip.values());
}

TEST(Augment, RejectsBadOptions) {
  AugmentOptions options;
  options.max_time_warp = 1.0;
  EXPECT_EQ(Augment({}, options).message(), "augment max_time_warp: expected in [0, 1)");
  options = {};
  options.variants_per_example = -1;
  EXPECT_FALSE(Augment({}, options).ok());
  options = {};
  options.mirror = true;  // empty map for a 3-DOF clip
  LabelledMotion m;
  m.clip = Ramps(4, 3);
  m.label = "walk";
  const std::vector<LabelledMotion> examples = {m};
  EXPECT_EQ(Augment(examples, options).message(),
            "examples/0: mirror map: expected 3 partners and signs (one per DOF), got 0 and 0");
}

}  // namespace
}  // namespace kinevo::learn
