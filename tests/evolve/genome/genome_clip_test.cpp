// Genes <-> keyed curves, and building a clip from a base clip and a genome.
#include "evolve/genome/genome_clip.h"

#include <gtest/gtest.h>

#include "evolve/population/examples.h"
#include "evolve/test_leg.h"

namespace kinevo::evolve {
namespace {

using testing::Leg;
using testing::MakeLeg;

core::Curve Keys(std::initializer_list<std::pair<float, float>> keys) {
  std::vector<core::Key> k;
  for (const auto& [t, v] : keys) k.push_back(core::MakeKey(t, v));
  return core::Curve(std::move(k));
}

TEST(GenomeClip, CurveFromGeneScalesTimeAndPassesThroughThePoints) {
  const Gene gene{0, {{0.0f, 0.2f}, {0.25f, -0.5f}, {0.75f, 1.0f}, {1.0f, 0.0f}}};
  const core::Curve curve = CurveFromGene(gene, 2.0f);
  ASSERT_EQ(curve.KeyCount(), 4);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(curve.key(i).time, gene.points[i].time * 2.0f);
    EXPECT_FLOAT_EQ(curve.key(i).value, gene.points[i].value);
    EXPECT_EQ(curve.key(i).interpolation, core::Interpolation::kBezier);
    EXPECT_EQ(curve.key(i).left_type, core::HandleType::kAutoClamped);
    EXPECT_FLOAT_EQ(curve.Evaluate(gene.points[i].time * 2.0f), gene.points[i].value);
  }
  // Auto-clamped: never beyond the neighbouring key values.
  for (int s = 0; s <= 200; ++s) {
    const float v = curve.Evaluate(s / 100.0f);
    EXPECT_GE(v, -0.5f - 1e-6f);
    EXPECT_LE(v, 1.0f + 1e-6f);
  }
}

TEST(GenomeClip, GeneFromCurveNormalisesAndAddsTheEnds) {
  // Keys at 0.5 s and 1.5 s of a 2 s clip; the ends take the curve's values
  // there (held constant outside the keys).
  const core::Curve curve = Keys({{0.5f, 1.0f}, {1.5f, -1.0f}});
  const Gene gene = GeneFromCurve(4, curve, 2.0f, 16, 0.0f);
  const Gene expected{4, {{0.0f, 1.0f}, {0.25f, 1.0f}, {0.75f, -1.0f}, {1.0f, -1.0f}}};
  EXPECT_EQ(gene, expected);
}

TEST(GenomeClip, GeneFromCurveKeepsKeysAtTheEndsAsEndpoints) {
  const core::Curve curve = Keys({{0.0f, 0.3f}, {1.0f, 0.6f}, {2.0f, 0.1f}});
  const Gene gene = GeneFromCurve(1, curve, 2.0f, 16, 0.0f);
  const Gene expected{1, {{0.0f, 0.3f}, {0.5f, 0.6f}, {1.0f, 0.1f}}};
  EXPECT_EQ(gene, expected);
}

TEST(GenomeClip, GeneFromCurveResamplesDenseCurves) {
  std::vector<core::Key> keys;
  for (int f = 0; f <= 30; ++f)
    keys.push_back(core::MakeKey(f / 30.0f, f / 30.0f, core::Interpolation::kLinear));
  const core::Curve curve(std::move(keys));
  const Gene gene = GeneFromCurve(0, curve, 1.0f, 5, 0.0f);
  ASSERT_EQ(gene.PointCount(), 5);
  for (int i = 0; i < 5; ++i) {
    EXPECT_FLOAT_EQ(gene.points[i].time, i / 4.0f);
    EXPECT_NEAR(gene.points[i].value, i / 4.0f, 1e-6);
  }
}

TEST(GenomeClip, EmptyCurveGivesAConstantGene) {
  const Gene gene = GeneFromCurve(2, core::Curve(), 1.0f, 16, 0.7f);
  const Gene expected{2, {{0.0f, 0.7f}, {1.0f, 0.7f}}};
  EXPECT_EQ(gene, expected);
}

TEST(GenomeClip, GeneCurveRoundTrip) {
  const Gene gene{3, {{0.0f, 0.2f}, {0.1f, -0.5f}, {0.6f, 1.0f}, {1.0f, 0.0f}}};
  const Gene back = GeneFromCurve(3, CurveFromGene(gene, 1.5f), 1.5f, 16, 0.0f);
  ASSERT_EQ(back.PointCount(), gene.PointCount());
  for (int i = 0; i < gene.PointCount(); ++i) {
    EXPECT_NEAR(back.points[i].time, gene.points[i].time, 1e-6);
    EXPECT_FLOAT_EQ(back.points[i].value, gene.points[i].value);
  }
}

core::Clip BaseClip(const Leg& leg) {
  core::Clip clip;
  clip.name = "base";
  clip.character = "leg";
  clip.duration = 2.0f;
  clip.frame_rate = 30.0f;
  clip.channels.push_back(
      {"hip.rx", core::ChannelKind::kDof, Keys({{0.0f, 0.0f}, {1.0f, -1.0f}, {2.0f, 0.0f}})});
  clip.channels.push_back({"hip.tz", core::ChannelKind::kDof, Keys({{0.0f, 0.0f}, {2.0f, 1.0f}})});
  clip.channels.push_back({"box.height", core::ChannelKind::kEnvironment, Keys({{0.0f, 0.4f}})});
  (void)leg;
  return clip;
}

TEST(GenomeClip, BuildClipReplacesEvolvedChannelsAndKeepsTheRest) {
  const Leg leg = MakeLeg();
  const core::Clip base = BaseClip(leg);
  Genome genome;
  genome.genes.push_back({leg.hip_rx, {{0.0f, 0.5f}, {0.5f, -1.5f}, {1.0f, 0.5f}}});
  genome.genes.push_back({leg.knee_rx, {{0.0f, 0.0f}, {1.0f, 1.0f}}});  // not in the base: added
  const core::Expected<core::Clip> clip = BuildClip(base, genome, leg.skeleton);
  ASSERT_TRUE(clip.ok()) << clip.message();
  EXPECT_EQ(clip->name, "base");
  EXPECT_EQ(clip->duration, 2.0f);
  ASSERT_EQ(clip->channels.size(), 4u);
  const core::Curve& hip = clip->channels[clip->FindChannel("hip.rx")].curve;
  EXPECT_EQ(hip, CurveFromGene(genome.genes[0], 2.0f));
  EXPECT_FLOAT_EQ(hip.Evaluate(1.0f), -1.5f);
  EXPECT_EQ(clip->channels[clip->FindChannel("knee.rx")].curve,
            CurveFromGene(genome.genes[1], 2.0f));
  EXPECT_EQ(clip->channels[clip->FindChannel("hip.tz")], base.channels[1]);
  EXPECT_EQ(clip->channels[clip->FindChannel("box.height", core::ChannelKind::kEnvironment)],
            base.channels[2]);
}

TEST(GenomeClip, BuildClipRejectsUnknownAndRepeatedDofs) {
  const Leg leg = MakeLeg();
  Genome genome;
  genome.genes.push_back({9, {{0.0f, 0.0f}}});
  core::Expected<core::Clip> clip = BuildClip(BaseClip(leg), genome, leg.skeleton);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.message(), "genome gene 0: DOF index 9 is not a DOF of the skeleton (4 DOFs)");
  genome.genes = {{leg.hip_rx, {{0.0f, 0.0f}}}, {leg.hip_rx, {{0.0f, 1.0f}}}};
  clip = BuildClip(BaseClip(leg), genome, leg.skeleton);
  ASSERT_FALSE(clip.ok());
  EXPECT_EQ(clip.message(), "genome gene 1: DOF 'hip.rx' is evolved by two genes");
}

TEST(GenomeClip, LimitsComeFromTheSkeleton) {
  const Leg leg = MakeLeg();
  const std::vector<int> dofs = {leg.knee_rx, leg.ty};
  const std::vector<GeneLimits> limits = GeneLimitsFor(leg.skeleton, dofs, 6);
  ASSERT_EQ(limits.size(), 2u);
  EXPECT_EQ(limits[0].min, 0.0f);
  EXPECT_EQ(limits[0].max, 2.5f);
  EXPECT_EQ(limits[1].min, -1.0f);
  EXPECT_EQ(limits[1].max, 2.0f);
  EXPECT_EQ(limits[1].max_points, 6);
  // A DOF the clip does not animate gives its default as a constant gene.
  const Genome g = GenomeFromClip(BaseClip(leg), leg.skeleton, dofs, 6);
  EXPECT_EQ(g.genes[0], (Gene{leg.knee_rx, {{0.0f, 0.0f}, {1.0f, 0.0f}}}));
}

// Three examples mark curves as interesting; each slot's choices are the
// marked curves in example order, or the base curve when none marks it.
TEST(GenomeClip, SlotChoicesFromMarkedExamples) {
  const Leg leg = MakeLeg();
  const core::Clip base = BaseClip(leg);
  auto example = [&](const char* name, float value) {
    core::Clip c = base;
    c.name = name;
    c.duration = 1.0f;
    c.channels = {
        {"hip.rx", core::ChannelKind::kDof, Keys({{0.0f, value}, {1.0f, value}})},
        {"knee.rx", core::ChannelKind::kDof, Keys({{0.0f, value + 0.01f}, {1.0f, value + 0.01f}})},
        {"hip.tz", core::ChannelKind::kDof, Keys({{0.0f, value + 0.02f}, {1.0f, value + 0.02f}})}};
    return c;
  };
  const core::Clip kick = example("kick", 0.1f), punch = example("punch", 0.2f),
                   walk = example("walk", 0.3f);
  const std::vector<ExampleMotion> examples = {
      {&kick, {leg.hip_rx, leg.knee_rx}}, {&punch, {leg.hip_rx, leg.tz}}, {&walk, {leg.knee_rx}}};
  const std::vector<int> slots = {leg.hip_rx, leg.knee_rx, leg.tz, leg.ty};
  const SlotChoices choices = MakeSlotChoices(leg.skeleton, base, examples, slots);
  ASSERT_EQ(choices.size(), 4u);
  ASSERT_EQ(choices[0].size(), 2u);  // hip.rx: kick, punch
  ASSERT_EQ(choices[1].size(), 2u);  // knee.rx: kick, walk
  ASSERT_EQ(choices[2].size(), 1u);  // hip.tz: punch
  ASSERT_EQ(choices[3].size(), 1u);  // hip.ty: nobody marks it -> the base (default 0)
  EXPECT_FLOAT_EQ(choices[0][0].points[0].value, 0.1f);
  EXPECT_FLOAT_EQ(choices[0][1].points[0].value, 0.2f);
  EXPECT_FLOAT_EQ(choices[1][0].points[0].value, 0.11f);
  EXPECT_FLOAT_EQ(choices[1][1].points[0].value, 0.31f);
  EXPECT_FLOAT_EQ(choices[2][0].points[0].value, 0.22f);
  EXPECT_EQ(choices[3][0], (Gene{leg.ty, {{0.0f, 0.0f}, {1.0f, 0.0f}}}));
  // The product: 4 genomes, hip.rx slowest.
  ASSERT_EQ(ProductSize(choices), 4u);
  const std::vector<Genome> all = CartesianProduct(choices);
  const float expected[4][2] = {{0.1f, 0.11f}, {0.1f, 0.31f}, {0.2f, 0.11f}, {0.2f, 0.31f}};
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(all[i].genes[0].points[0].value, expected[i][0]) << i;
    EXPECT_FLOAT_EQ(all[i].genes[1].points[0].value, expected[i][1]) << i;
    EXPECT_EQ(all[i].genes[0].dof, leg.hip_rx);
    EXPECT_EQ(all[i].genes[3].dof, leg.ty);
  }
}

}  // namespace
}  // namespace kinevo::evolve
