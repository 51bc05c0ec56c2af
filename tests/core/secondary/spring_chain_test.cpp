#include "core/secondary/spring_chain.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/command/command.h"
#include "core/secondary/secondary_commands.h"
#include "core/secondary/secondary_doc.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core::secondary {
namespace {

constexpr int kLinks = 5;
constexpr float kLink = 0.1f;

// hips (root, 1 m up, translating) -> tail_1 (at the hips) -> ... -> tail_6,
// pointing back along -Z.
Skeleton TailSkeleton() {
  SkeletonBuilder b;
  const glm::quat id(1.0f, 0.0f, 0.0f, 0.0f);
  int parent = b.AddJoint("hips", -1, {0, 1, 0}, id, RotationOrder::kXYZ,
                          {{DofKind::kTranslateX, -10, 10},
                           {DofKind::kTranslateY, -10, 10},
                           {DofKind::kTranslateZ, -10, 10},
                           {DofKind::kRotateX},
                           {DofKind::kRotateY},
                           {DofKind::kRotateZ}});
  for (int i = 0; i <= kLinks; ++i) {
    std::vector<DofSpec> dofs;
    if (i < kLinks) dofs = {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}};
    parent = b.AddJoint("tail_" + std::to_string(i + 1), parent,
                        i == 0 ? glm::vec3(0.0f) : glm::vec3(0, 0, -kLink), id, RotationOrder::kXYZ,
                        dofs);
  }
  return std::move(b.Build()).value();
}

SpringChain Tail() {
  SpringChain c;
  c.name = "tail";
  c.character = "hero";
  for (int i = 0; i <= kLinks; ++i) c.joints.push_back("tail_" + std::to_string(i + 1));
  return c;
}

Clip StillClip(float duration) {
  Clip clip;
  clip.name = "still";
  clip.character = "hero";
  clip.duration = duration;
  return clip;
}

// The hips stand for 0.5 s, slide 1 m along +X in 0.5 s, then hold.
Clip SlideClip(float frame_rate) {
  Clip clip = StillClip(4.0f);
  clip.name = "slide";
  clip.frame_rate = frame_rate;
  Channel& tx = clip.GetOrAddChannel("hips.tx");
  tx.curve = Curve(
      {MakeKey(0.5f, 0.0f, Interpolation::kLinear), MakeKey(1.0f, 1.0f, Interpolation::kLinear)});
  return clip;
}

// Simulates the rig over `clip` for `seconds`, calling visit(t, rig) every substep.
template <typename Visit>
void Simulate(const Skeleton& s, const Clip& clip, float seconds, Visit visit) {
  ChainRig rig(s, Tail(), std::move(ResolveChain(Tail(), s)).value());
  const std::vector<int> map = ResolveDofChannels(clip, s);
  std::vector<float> q(s.DofCount()), q1(s.DofCount());
  SamplePose(clip, map, s, 0.0f, q);
  SamplePose(clip, map, s, kSubstep, q1);
  rig.Reset(q, q1);
  const int steps = int(std::lround(seconds / kSubstep));
  for (int i = 1; i <= steps; ++i) {
    SamplePose(clip, map, s, std::min(i * kSubstep, clip.duration), q);
    rig.Step(q);
    visit(i * kSubstep, rig);
  }
}

// ---- invalid inputs first ------------------------------------------------

TEST(SpringChain, RefusesAJointThatIsNotAChildOfThePrevious) {
  SpringChain c = Tail();
  std::swap(c.joints[2], c.joints[3]);
  auto r = ResolveChain(c, TailSkeleton());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "spring chain 'tail': joint 'tail_4' is not a child of 'tail_2'");
}

TEST(SpringChain, RefusesAMissingJoint) {
  SpringChain c = Tail();
  c.joints[1] = "fin";
  auto r = ResolveChain(c, TailSkeleton());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "spring chain 'tail': character 'hero' has no joint 'fin'");
}

TEST(SpringChain, RefusesAStiffnessThatRingsFasterThanTheSubstep) {
  SpringChain c = Tail();
  c.stiffness = 10000.0f;
  c.mass = 0.01f;
  EXPECT_EQ(ChainProblem(c),
            "stiffness / mass 1e+06 is above 14400 (the chain would ring faster than the 240 Hz "
            "substep)");
}

TEST(SecondaryDoc, RefusesABadNumberWithItsPath) {
  auto d = ReadSecondary(
      R"({"chains":[{"name":"t","character":"hero","joints":["a","b"],"damping":-1}]})",
      "demo.kinevo");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("demo.kinevo /extensions/secondary/chains/0/damping"),
            std::string::npos)
      << d.message();
}

TEST(SecondaryDoc, RefusesTooFewJointsAndDuplicateNames) {
  auto few =
      ReadSecondary(R"({"chains":[{"name":"t","character":"hero","joints":["a"]}]})", "p.kinevo");
  ASSERT_FALSE(few.ok());
  EXPECT_EQ(few.message(),
            "p.kinevo /extensions/secondary/chains/0/joints: expected 2 to 65 joints, got 1");
  auto twice = ReadSecondary(R"({"chains":[{"name":"t","character":"h","joints":["a","b"]},
                                           {"name":"t","character":"h","joints":["a","b"]}]})",
                             "p.kinevo");
  ASSERT_FALSE(twice.ok());
  EXPECT_EQ(twice.message(),
            "p.kinevo /extensions/secondary/chains/1/name: a chain named 't' is already in the "
            "document");
}

TEST(SecondaryDoc, RefusesAnUnknownMemberAndBadRagdoll) {
  auto d = ReadSecondary(R"({"ragdoll":{"friction":2}})", "p.kinevo");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.message().find("p.kinevo /extensions/secondary/ragdoll/friction"), std::string::npos)
      << d.message();
  EXPECT_FALSE(ReadSecondary(R"({"chain":[]})", "p.kinevo").ok());
}

TEST(SecondaryDoc, RoundTrips) {
  SecondaryDoc doc;
  doc.chains.push_back(Tail());
  doc.chains[0].stiffness = 33.5f;
  doc.ragdoll.friction = 0.25f;
  auto back = ReadSecondary(WriteSecondary(doc), "p");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(*back, doc);
}

// ---- the physics -----------------------------------------------------------

TEST(SpringChain, AtRestUnderGravityStaysAtRest) {
  const Skeleton s = TailSkeleton();
  const Clip still = StillClip(3.0f);
  std::vector<glm::vec3> start;
  float drift = 0.0f;
  Simulate(s, still, 3.0f, [&](float, const ChainRig& rig) {
    if (start.empty()) start = rig.state().x;
    for (size_t i = 0; i < start.size(); ++i)
      drift = std::max(drift, glm::length(rig.state().x[i] - start[i]));
  });
  EXPECT_LT(drift, 1e-5f);
  // And the bake keys the rest pose.
  auto baked = BakeChain(still, s, Tail());
  ASSERT_TRUE(baked.ok()) << baked.message();
  for (const Channel& c : baked->channels)
    for (float t = 0.0f; t <= 3.0f; t += 0.1f) EXPECT_NEAR(c.curve.Evaluate(t), 0.0f, 1e-4f);
}

TEST(SpringChain, EnergyDecaysAfterAKickWhenDamped) {
  const Skeleton s = TailSkeleton();
  ChainRig rig(s, Tail(), std::move(ResolveChain(Tail(), s)).value());
  const std::vector<float> q = s.DefaultPose();
  rig.Reset(q, q);
  ChainState state = rig.state();
  const ChainDrive drive = rig.drive();
  const SpringChain chain = Tail();
  const std::vector<float> lengths(kLinks, kLink);
  const double rest = ChainEnergy(chain, drive, state);
  state.v.back() = glm::vec3(1.0f, 0.0f, 0.0f);  // a sideways kick at the tip
  const double kicked = ChainEnergy(chain, drive, state) - rest;
  ASSERT_NEAR(kicked, 0.5 * chain.mass * 1.0, 1e-9);
  double previous = kicked;
  for (int window = 1; window <= 16; ++window) {  // 0.25 s windows over 4 s
    for (int i = 0; i < 60; ++i) StepChain(chain, lengths, drive, kSubstep, state);
    const double e = ChainEnergy(chain, drive, state) - rest;
    EXPECT_LT(e, previous) << "window " << window;
    previous = e;
  }
  EXPECT_LT(previous, 0.01 * kicked);
}

TEST(SpringChain, ADrivenRootMakesTheTipLagThenSettle) {
  const Skeleton s = TailSkeleton();
  float lag_at_half = 0.0f, max_lag = 0.0f;
  glm::vec3 final_offset(0.0f);
  Simulate(s, SlideClip(30.0f), 4.0f, [&](float t, const ChainRig& rig) {
    const float lag = rig.state().x[0].x - rig.state().x.back().x;  // tip behind the anchor in X
    max_lag = std::max(max_lag, lag);
    if (std::abs(t - 0.75f) < 1e-4f) lag_at_half = lag;
    final_offset = rig.state().x.back() - rig.state().x[0];
  });
  EXPECT_GT(lag_at_half, 0.05f);  // the tip trails by more than 5 cm
  EXPECT_GT(max_lag, lag_at_half - 1e-6f);
  // Settled: the tip is back at its rest offset (0, 0, -0.5) within 2 mm.
  EXPECT_NEAR(final_offset.x, 0.0f, 2e-3f);
  EXPECT_NEAR(final_offset.y, 0.0f, 2e-3f);
  EXPECT_NEAR(final_offset.z, -kLinks * kLink, 2e-3f);
}

TEST(SpringChain, BakesTheSameMotionAtEveryFrameRate) {
  const Skeleton s = TailSkeleton();
  auto reference = BakeChain(SlideClip(120.0f), s, Tail());
  ASSERT_TRUE(reference.ok()) << reference.message();
  float swing = 0.0f;  // how far the tail turns: the bound below is small against it
  for (const Channel& c : reference->channels)
    for (float t = 0.0f; t <= 4.0f; t += 0.05f)
      swing = std::max(swing, std::abs(c.curve.Evaluate(t)));
  EXPECT_GT(swing, 0.2f);
  for (float rate : {24.0f, 30.0f, 60.0f}) {
    auto baked = BakeChain(SlideClip(rate), s, Tail());
    ASSERT_TRUE(baked.ok());
    float worst = 0.0f;
    for (const Channel& c : baked->channels) {
      const Channel& r = reference->channels[reference->FindChannel(c.target)];
      for (int k = 0; k <= 24; ++k) {  // every 1/6 s: a frame at all four rates
        const float t = k / 6.0f;
        worst = std::max(worst, std::abs(c.curve.Evaluate(t) - r.curve.Evaluate(t)));
      }
    }
    EXPECT_LT(worst, 2e-4f) << rate << " fps";
    std::printf("%g fps: worst %.3g rad of a %.3g rad swing\n", rate, worst, swing);
  }
}

// ---- the commands ------------------------------------------------------------

Project HeroProject() {
  Project p;
  p.name = "p";
  SkeletonBuilder b;
  b.AddJoint("hips", -1, {0, 1, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kXYZ,
             {{DofKind::kTranslateX, -10, 10}, {DofKind::kRotateY}});
  p.scene.AddCharacter("hero", std::move(b.Build()).value());
  p.clips.push_back(SlideClip(30.0f));
  return p;
}

TEST(SecondaryCommands, AddSpringTailThenBakeThenUndoBoth) {
  Project p = HeroProject();
  const Project before = p;
  UndoStack undo;
  SpringTail tail;
  tail.parent = "hips";
  tail.links = 4;
  tail.length = 0.4f;
  auto add = MakeAddSpringTail(p, tail);
  ASSERT_TRUE(add.ok()) << add.message();
  ASSERT_TRUE(undo.Execute(p, std::move(add).value()).ok());
  const Skeleton& s = p.scene.characters[0].skeleton;
  EXPECT_EQ(s.JointCount(), 1 + 5);
  EXPECT_EQ(s.DofCount(), 2 + 4 * 3);
  EXPECT_NEAR(glm::length(s.joint(s.FindJoint("tail_3")).rest_translation), 0.1f, 1e-6f);
  auto doc = ProjectSecondary(p, "p");
  ASSERT_TRUE(doc.ok());
  ASSERT_EQ(doc->chains.size(), 1u);
  EXPECT_EQ(doc->chains[0].joints.front(), "tail_1");
  EXPECT_EQ(doc->chains[0].joints.back(), "tail_5");
  EXPECT_EQ(undo.UndoLabel(), "Add spring tail");

  const Project added = p;
  auto bake = MakeBakeChains(p, 0);
  ASSERT_TRUE(bake.ok()) << bake.message();
  ASSERT_TRUE(undo.Execute(p, std::move(bake).value()).ok());
  const int ch = p.clips[0].FindChannel("tail_1.ry");
  ASSERT_GE(ch, 0);
  // Sliding along +X, a tail pointing -Z swings about Y: the keys move.
  float most = 0.0f;
  for (const Key& k : p.clips[0].channels[ch].curve.keys())
    most = std::max(most, std::abs(k.value));
  EXPECT_GT(most, 0.05f);
  EXPECT_TRUE(p.Validate().ok()) << p.Validate().message();

  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(p == added);
  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(p == before);
}

TEST(SecondaryCommands, BakeRefusesACharacterWithoutChains) {
  Project p = HeroProject();
  auto bake = MakeBakeChains(p, 0);
  ASSERT_FALSE(bake.ok());
  EXPECT_EQ(bake.message(), "Bake spring chains: character 'hero' has no spring chain");
}

}  // namespace
}  // namespace kinevo::core::secondary
