#include "core/blend/blend_space.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/base/random.h"
#include "core/clip/metrics.h"
#include "core/command/command.h"
#include "core/direct/gait_fit.h"
#include "core/direct/solver.h"
#include "core/math/euler.h"
#include "core/project/project.h"
#include "core/project/project_io.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core::blend {
namespace {

const std::string kDemo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";

void ExpectRefused(const std::string& text, const std::string& message) {
  auto d = ReadBlendDocument(text, "b.kinevo /extensions/blend");
  ASSERT_FALSE(d.ok()) << text;
  EXPECT_EQ(d.message(), message);
}

// --- The document: invalid inputs first ------------------------------------

TEST(BlendDocument, RefusesBadDocumentsWithTheirPath) {
  ExpectRefused(R"({"spaces": 3})",
                "b.kinevo /extensions/blend /spaces: expected an array, got a number");
  ExpectRefused(R"({"spaces": [], "extra": 1})", "b.kinevo /extensions/blend /extra: unknown key");
  ExpectRefused(R"({"spaces": [{"name": "l", "character": "h", "samples": []}]})",
                "b.kinevo /extensions/blend /spaces/0/samples: expected 1 to 64 samples, got 0");
  ExpectRefused(
      R"({"spaces": [{"name": "l", "character": "h", "samples": [{"clip": "walk", "at": [1, 2]}]}]})",
      "b.kinevo /extensions/blend /spaces/0/samples/0/at: expected 1 number (a 1D space), got 2");
  ExpectRefused(
      R"({"spaces": [{"name": "l", "character": "h", "samples": [{"clip": "walk", "at": ["x"]}]}]})",
      "b.kinevo /extensions/blend /spaces/0/samples/0/at/0: expected a number, got a string");
  ExpectRefused(R"({"spaces": [{"name": "l", "character": "h", "samples": [
                      {"clip": "walk", "at": [1.1]}, {"clip": "run", "at": [1.1]}]}]})",
                "b.kinevo /extensions/blend /spaces/0/samples/1/at: the point repeats the sample "
                "of clip 'walk'");
  ExpectRefused(R"({"spaces": [{"name": "l", "character": "h", "dimensions": 2, "samples": [
                      {"clip": "a", "at": [0, 0]}, {"clip": "b", "at": [1, 1]},
                      {"clip": "c", "at": [2, 2]}]}]})",
                "b.kinevo /extensions/blend /spaces/0/samples: the samples of a 2D space lie on "
                "one line (make it 1D)");
  ExpectRefused(R"({"spaces": [{"name": "l", "character": "h", "dimensions": 3, "samples": []}]})",
                "b.kinevo /extensions/blend /spaces/0/dimensions: expected an integer in [1, 2], "
                "got 3");
  ExpectRefused(
      R"({"spaces": [{"name": "l", "character": "h", "samples": [{"clip": "w", "at": [0]}]},
                               {"name": "l", "character": "h", "samples": [{"clip": "w", "at": [0]}]}]})",
      "b.kinevo /extensions/blend /spaces/1/name: 'l' names two blend spaces");
  ExpectRefused(
      R"({"spaces": [{"name": "l", "character": "h", "samples": [{"clip": "w", "at": [1e9]}]}]})",
      "b.kinevo /extensions/blend /spaces/0/samples/0/at/0: expected a number within "
      "1000 of 0");
}

TEST(BlendDocument, RoundTripsExactly) {
  BlendDocument doc;
  BlendSpace s;
  s.name = "locomotion";
  s.character = "humanoid";
  s.samples = {{"walk", {1.1f, 0.0f}}, {"run", {3.0f, 0.0f}}};
  BlendSpace t;
  t.name = "grid";
  t.character = "humanoid";
  t.dimensions = 2;
  t.axis_y = "turn";
  t.samples = {{"a", {0, 0}}, {"b", {1, 0}}, {"c", {0, 1}}, {"d", {1, 1}}};
  doc.spaces = {s, t};
  const std::string text = WriteBlendDocument(doc);
  auto back = ReadBlendDocument(text, "x");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(*back, doc);
  EXPECT_EQ(WriteBlendDocument(*back), text);
}

// --- Weights ---------------------------------------------------------------

TEST(BlendWeights, OneDimensionIsLinearBetweenNeighboursAndClamped) {
  const std::vector<float> xs = {3.0f, 1.0f, 2.0f};  // unsorted on purpose
  EXPECT_EQ(Weights1D(xs, 1.0f), (std::vector<float>{0, 1, 0}));
  EXPECT_EQ(Weights1D(xs, 2.0f), (std::vector<float>{0, 0, 1}));
  EXPECT_EQ(Weights1D(xs, 3.0f), (std::vector<float>{1, 0, 0}));
  EXPECT_EQ(Weights1D(xs, 0.0f), (std::vector<float>{0, 1, 0}));
  EXPECT_EQ(Weights1D(xs, 9.0f), (std::vector<float>{1, 0, 0}));
  const std::vector<float> w = Weights1D(xs, 2.25f);
  EXPECT_FLOAT_EQ(w[0], 0.25f);
  EXPECT_FLOAT_EQ(w[1], 0.0f);
  EXPECT_FLOAT_EQ(w[2], 0.75f);
}

TEST(BlendWeights, GradientBandSumsToOneEverywhereAndHitsEachSample) {
  // A speed x direction layout as an animator makes one: idle-less, walk
  // and run forward, strafes at +-90 degrees, and an off-grid diagonal.
  const std::vector<glm::vec2> points = {{1.1f, 0.0f},   {3.0f, 0.0f},  {1.1f, 1.57f},
                                         {1.1f, -1.57f}, {3.0f, 1.57f}, {2.2f, -0.8f}};
  const glm::vec2 scale(1.9f, 3.14f);
  for (size_t i = 0; i < points.size(); ++i) {
    const std::vector<float> w = WeightsGradientBand(points, points[i], scale);
    for (size_t j = 0; j < points.size(); ++j) EXPECT_FLOAT_EQ(w[j], i == j ? 1.0f : 0.0f);
  }
  Rng rng(16);
  int interior_mixes = 0;
  for (int k = 0; k < 10000; ++k) {
    const glm::vec2 p(rng.Uniform(0.0f, 4.0f), rng.Uniform(-2.5f, 2.5f));
    const std::vector<float> w = WeightsGradientBand(points, p, scale);
    float sum = 0.0f;
    int positive = 0;
    for (float x : w) {
      ASSERT_GE(x, 0.0f);
      sum += x;
      positive += x > 0.0f;
    }
    ASSERT_NEAR(sum, 1.0f, 1e-5f) << p.x << ", " << p.y;
    interior_mixes += positive >= 2;
  }
  EXPECT_GT(interior_mixes, 5000);  // the space mixes, not snaps to the nearest
}

TEST(BlendWeights, TwoDimensionCornersGiveThePureClipsAndTheCentreAnEvenMix) {
  BlendSpace s;
  s.dimensions = 2;
  s.samples = {{"a", {1, -1}}, {"b", {3, -1}}, {"c", {1, 1}}, {"d", {3, 1}}};
  for (size_t i = 0; i < 4; ++i) {
    const std::vector<float> w = BlendWeights(s, s.samples[i].at);
    for (size_t j = 0; j < 4; ++j) EXPECT_FLOAT_EQ(w[j], i == j ? 1.0f : 0.0f);
  }
  for (float x : BlendWeights(s, {2.0f, 0.0f})) EXPECT_FLOAT_EQ(x, 0.25f);
  // Halfway along an edge: the edge's two corners only, evenly.
  const std::vector<float> edge = BlendWeights(s, {2.0f, -1.0f});
  EXPECT_FLOAT_EQ(edge[0], 0.5f);
  EXPECT_FLOAT_EQ(edge[1], 0.5f);
  EXPECT_FLOAT_EQ(edge[2], 0.0f);
  EXPECT_FLOAT_EQ(edge[3], 0.0f);
}

// --- Mixing the demo's walk and run -----------------------------------------

class DemoBlend : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    auto p = LoadProject(kDemo);
    ASSERT_TRUE(p.ok()) << p.message();
    project_ = new Project(std::move(*p));
  }
  static void TearDownTestSuite() { delete project_; }

  static BlendSpace WalkRun() {
    BlendSpace s;
    s.name = "locomotion";
    s.character = "humanoid";
    s.samples = {{"walk", {1.1f, 0.0f}}, {"run", {3.0f, 0.0f}}};
    return s;
  }
  // The space an animator gets from "New from clips": each clip at its
  // measured speed.
  static BlendSpace AtMeasuredSpeeds() {
    const std::vector<std::string> clips = {"walk", "run"};
    auto s = MakeSpeedSpace(*project_, "locomotion", clips);
    EXPECT_TRUE(s.ok()) << s.message();
    return *s;
  }
  const Skeleton& skeleton() const {
    return project_->scene.characters[project_->scene.FindCharacter("humanoid")].skeleton;
  }
  static Project* project_;
};
Project* DemoBlend::project_ = nullptr;

// A ball joint turned a quarter about X by one clip and about Y by the
// other: the half-way mix is the rotation half-way between them (nlerp of
// the quaternions), not the Euler angles' mean, which is another rotation.
TEST(BlendPose, ABallJointMixesRotationsNotEulerAngles) {
  Project p;
  SkeletonBuilder sk;
  sk.AddJoint("ball", -1, {0, 1, 0}, {1, 0, 0, 0}, RotationOrder::kXYZ,
              {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}});
  Node node;
  node.name = "ball";
  node.kind = NodeKind::kCharacter;
  node.payload = 0;
  p.scene.nodes.push_back(node);
  p.scene.characters.push_back({"ball", 0, std::move(sk.Build()).value()});
  const float quarter = 1.5707963f;
  for (const char* dof : {"ball.rx", "ball.ry"}) {
    Clip c;
    c.name = dof;
    c.character = "ball";
    c.duration = 1.0f;
    c.channels.push_back(
        {dof, ChannelKind::kDof, Curve({MakeKey(0.0f, quarter), MakeKey(1.0f, quarter)}), {}});
    p.clips.push_back(c);
  }
  BlendSpace space;
  space.name = "turn";
  space.character = "ball";
  space.samples = {{"ball.rx", {0.0f, 0.0f}}, {"ball.ry", {1.0f, 0.0f}}};
  auto e = BlendEvaluator::Build(p, space);
  ASSERT_TRUE(e.ok()) << e.message();
  const BlendMix mix = e->MixAt({0.5f, 0.0f});
  ASSERT_NEAR(mix.weights[0], 0.5f, 1e-6f);
  std::vector<float> q(3);
  e->PoseAt(mix, 0.25f, q);
  const glm::quat a = EulerToQuat(RotationOrder::kXYZ, {quarter, 0, 0});
  const glm::quat b = EulerToQuat(RotationOrder::kXYZ, {0, quarter, 0});
  const glm::quat want = glm::normalize(a + b);
  const glm::quat got = EulerToQuat(RotationOrder::kXYZ, {q[0], q[1], q[2]});
  EXPECT_GT(std::abs(glm::dot(got, want)), 1.0f - 1e-6f);
  // The Euler mean (pi/4, pi/4, 0) is a different rotation: ~16 degrees away.
  const glm::quat euler = EulerToQuat(RotationOrder::kXYZ, {quarter / 2, quarter / 2, 0});
  const float apart = 2.0f * std::acos(std::min(1.0f, std::abs(glm::dot(euler, want))));
  EXPECT_GT(apart, 0.2f);
  // Nor is it the Euler mean's angles: the mix reads back with a Z turn.
  EXPECT_GT(std::abs(q[2]), 0.1f);
  // At the corners the pure clips come back exactly.
  e->PoseAt(e->MixAt({0.0f, 0.0f}), 0.25f, q);
  EXPECT_NEAR(q[0], quarter, 1e-5f);
  EXPECT_NEAR(q[1], 0.0f, 1e-5f);
  EXPECT_NEAR(q[2], 0.0f, 1e-5f);
}

TEST_F(DemoBlend, BuildRefusesMissingClipsAndOtherCharacters) {
  BlendSpace s = WalkRun();
  s.samples[1].clip = "sprint";
  auto e = BlendEvaluator::Build(*project_, s);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.message(), "blend space 'locomotion': clip 'sprint' does not exist");
  s.samples[1].clip = "walker_run";
  e = BlendEvaluator::Build(*project_, s);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.message(),
            "blend space 'locomotion': clip 'walker_run' animates 'walker', not 'humanoid'");
  s.character = "nobody";
  e = BlendEvaluator::Build(*project_, s);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.message(), "blend space 'locomotion': character 'nobody' does not exist");
}

TEST_F(DemoBlend, FindsEachGaitsSpeedPeriodAndLeftTouchdown) {
  auto e = BlendEvaluator::Build(*project_, WalkRun());
  ASSERT_TRUE(e.ok()) << e.message();
  const SourceCycle& walk = e->sources()[0];
  const SourceCycle& run = e->sources()[1];
  EXPECT_TRUE(walk.gait);
  EXPECT_TRUE(run.gait);
  EXPECT_NEAR(walk.period, 1.1f, 0.02f);
  EXPECT_NEAR(run.period, 0.7f, 0.02f);
  // The demo's gaits: the planted foot carried back at 1.1 and 3.0 m/s.
  EXPECT_NEAR(walk.speed, 1.1f, 0.055f);
  // The run's planted foot is carried back at 3.0 m/s, but measured against
  // the ankle or ball that moved back more, its body advances 2.5 m/s.
  EXPECT_NEAR(run.speed, 2.5f, 0.1f);
  // Both are keyed from the left heel's strike at phase 0; the foot is
  // planted (flat, still) within the first eighth of the cycle.
  auto from_zero = [](float u) { return std::min(u, 1.0f - u); };
  EXPECT_LT(from_zero(walk.phase), 0.125f) << walk.phase;
  EXPECT_LT(from_zero(run.phase), 0.125f) << run.phase;
}

TEST_F(DemoBlend, PureSamplesBakeTheirOwnClip) {
  auto e = BlendEvaluator::Build(*project_, WalkRun());
  ASSERT_TRUE(e.ok()) << e.message();
  const Clip baked = e->Bake({1.1f, 0.0f}, "pure_walk");
  const Clip& walk = project_->clips[project_->FindClip("walk")];
  EXPECT_NEAR(baked.duration, walk.duration, 0.02f);
  const auto bc = ResolveDofChannels(baked, skeleton());
  const auto wc = ResolveDofChannels(walk, skeleton());
  std::vector<float> a(skeleton().DofCount()), b(skeleton().DofCount());
  float worst = 0.0f;
  const int keys = baked.channels[0].curve.KeyCount();
  ASSERT_EQ(keys, 34);  // 1.1 s at 30 fps, both ends
  for (int f = 0; f < keys; ++f) {
    const float u = f / float(keys - 1);
    SamplePose(baked, bc, skeleton(), u * baked.duration, a);
    SamplePose(walk, wc, skeleton(), u * walk.duration, b);
    for (size_t d = 0; d < a.size(); ++d) worst = std::max(worst, std::abs(a[d] - b[d]));
  }
  EXPECT_LT(worst, 1e-4f);  // at the baked keys, the walk itself
}

// The baked mix's speed, measured like any gait (AnalyseGait: the body
// against its planted feet), against the speed parameter.
TEST_F(DemoBlend, BlendedSpeedMatchesTheParameterWithinFivePercent) {
  const BlendSpace space = AtMeasuredSpeeds();
  EXPECT_NEAR(space.samples[0].at.x, 1.1f, 0.055f);
  EXPECT_NEAR(space.samples[1].at.x, 2.5f, 0.1f);
  auto e = BlendEvaluator::Build(*project_, space);
  ASSERT_TRUE(e.ok()) << e.message();
  const float lo = space.samples[0].at.x, hi = space.samples[1].at.x;
  for (float s : {0.0f, 0.2f, 0.4f, 0.5f, 0.6f, 0.8f, 1.0f}) {
    const float v = lo + s * (hi - lo);
    const BlendMix mix = e->MixAt({v, 0.0f});
    EXPECT_NEAR(mix.speed, v, 0.05f * v);
    const Clip baked = e->Bake({v, 0.0f}, "mix");
    const float measured = MeasuredSpeed(skeleton(), "humanoid", baked);
    std::printf("blend speed: parameter %.3f mix %.3f measured %.3f period %.3f\n", v, mix.speed,
                measured, mix.period);
    EXPECT_NEAR(measured, v, 0.05f * v) << "at " << v << " m/s (period " << mix.period << " s)";
  }
}

// The left and right touchdowns of the baked mix alternate, one of each a
// cycle, half a cycle apart; with the run's phase origin ignored (the run
// started half a cycle late, as a capture cut anywhere would be) the
// aligner still finds it and the feet still alternate.
TEST_F(DemoBlend, PhaseAlignmentKeepsLeftAndRightContactsInOrder) {
  Project shifted = *project_;
  // The run rotated by half a cycle: it now starts on the right foot.
  Clip& run = shifted.clips[shifted.FindClip("run")];
  for (Channel& ch : run.channels) {
    std::vector<Key> keys;
    const float d = run.duration;
    for (int f = 0; f <= 42; ++f) {
      const float t = d * f / 42.0f;
      keys.push_back(
          MakeKey(t, ch.curve.Evaluate(std::fmod(t + 0.5f * d, d)), Interpolation::kLinear));
    }
    ch.curve = Curve(std::move(keys));
  }
  auto joints = direct::BipedJoints::Find(skeleton(), "humanoid");
  ASSERT_TRUE(joints.ok()) << joints.message();
  for (const Project* p : {project_, &shifted}) {
    auto e = BlendEvaluator::Build(*p, AtMeasuredSpeeds());
    ASSERT_TRUE(e.ok()) << e.message();
    if (p == &shifted) {
      EXPECT_NEAR(e->sources()[1].phase, 0.5f, 0.13f);
    }
    for (float v : {1.4f, 1.8f, 2.2f}) {
      const Clip baked = e->Bake({v, 0.0f}, "mix");
      auto cycle = direct::AnalyseGait(skeleton(), *joints, baked);
      ASSERT_TRUE(cycle.ok()) << cycle.message();
      // Touchdowns of each foot over one cycle, airborne gaps under an
      // eighth of the cycle not counted (a swing lasts 40-65 % of it).
      const int n = cycle->frames;
      const auto planted = std::span(cycle->planted).first(size_t(n));
      std::vector<std::pair<float, int>> downs;
      for (int foot = 0; foot < 2; ++foot)
        for (int k : Touchdowns(planted, foot, n / 8)) downs.push_back({float(k) / n, foot});
      std::sort(downs.begin(), downs.end());
      for (int foot = 0; foot < 2 && downs.size() != 2; ++foot) {
        std::string line;
        for (int k = 0; k < n; ++k) line += planted[k][foot] ? '#' : '.';
        std::printf("foot %d at %.1f m/s: %s\n", foot, v, line.c_str());
      }
      ASSERT_EQ(downs.size(), 2u) << "at " << v << " m/s";
      EXPECT_NE(downs[0].second, downs[1].second) << "at " << v << " m/s";
      EXPECT_NEAR(downs[1].first - downs[0].first, 0.5f, 0.1f) << "at " << v << " m/s";
    }
  }
}

// The thesis's measures of a baked mix; the figures go to PROCEDURAL.md.
TEST_F(DemoBlend, MetricsOfABakedBlend) {
  auto e = BlendEvaluator::Build(*project_, AtMeasuredSpeeds());
  ASSERT_TRUE(e.ok()) << e.message();
  const Clip baked = e->Bake({1.8f, 0.0f}, "mix");
  auto measured = MeasureClip(baked, true);
  ASSERT_TRUE(measured.ok()) << measured.message();
  const ClipMetrics& m = *measured;
  const int keys = baked.channels[0].curve.KeyCount();
  std::printf("blend metrics: D %.4f R %.3f s %.2f C %d P %.1f ns keys %d\n", m.deviation,
              m.repetition.period, m.repetition.strength, m.control, m.ns_per_frame,
              baked.channels[0].curve.KeyCount());
  // Linear keys at every frame: no deviation from the line between keys,
  // and 2 numbers per key on every channel (a bake is dense by nature; the
  // space itself is steered by its parameter). Within 1e-4, not 0: the
  // quaternion mix gives some joints' third axis a small real motion, and D
  // scales each segment by its own rise, so float rounding on segments of a
  // few 1e-5 rad weighs more (2.5e-5 here; 0 with the Euler mean).
  EXPECT_NEAR(m.deviation, 0.0, 1e-4);
  EXPECT_EQ(m.control, 2 * keys * int(baked.channels.size()));
  // One cycle: no lag up to half the clip repeats it.
  EXPECT_EQ(m.repetition.period, 0.0);
  // Played three times over (the loop as the timeline plays it), the clip
  // repeats at the mix's period (within a frame at 30 fps), strongly.
  Clip thrice = baked;
  thrice.duration = 3.0f * baked.duration;
  for (Channel& ch : thrice.channels) {
    std::vector<Key> keys;
    for (int r = 0; r < 3; ++r)
      for (int k = r == 0 ? 0 : 1; k < ch.curve.KeyCount(); ++k)
        keys.push_back(MakeKey(ch.curve.key(k).time + r * baked.duration, ch.curve.key(k).value,
                               Interpolation::kLinear));
    ch.curve = Curve(std::move(keys));
  }
  auto m3 = MeasureClip(thrice, true);
  ASSERT_TRUE(m3.ok()) << m3.message();
  std::printf("blend metrics, 3 cycles: D %.4f R %.3f s %.2f C %d P %.1f ns\n", m3->deviation,
              m3->repetition.period, m3->repetition.strength, m3->control, m3->ns_per_frame);
  EXPECT_NEAR(m3->repetition.period, baked.duration, 1.5f / 30.0f);
  EXPECT_GT(m3->repetition.strength, 0.9);
}

// New and Bake are one undo step each; undo restores the project exactly.
TEST_F(DemoBlend, NewAndBakeAreOneUndoStepEach) {
  Project p = *project_;
  const Project before = p;
  UndoStack undo;
  auto put = PutBlendSpaceCommand(p, AtMeasuredSpeeds());
  ASSERT_TRUE(put.ok()) << put.message();
  ASSERT_TRUE(undo.Execute(p, std::move(*put)).ok());
  EXPECT_EQ(undo.UndoLabel(), "New blend space 'locomotion'");
  auto doc = ProjectBlendDocument(p);
  ASSERT_TRUE(doc.ok()) << doc.message();
  ASSERT_EQ(doc->spaces.size(), 1u);
  const Project with_space = p;

  auto missing = BakeBlendCommand(p, "sprint", {1.8f, 0.0f}, "mix");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.message(), "Bake blend: no blend space 'sprint'");
  auto bake = BakeBlendCommand(p, "locomotion", {1.8f, 0.0f}, "walk");
  ASSERT_TRUE(bake.ok()) << bake.message();
  ASSERT_TRUE(undo.Execute(p, std::move(*bake)).ok());
  EXPECT_EQ(undo.UndoLabel(), "Bake blend space 'locomotion'");
  ASSERT_EQ(p.clips.size(), before.clips.size() + 1);
  const Clip& baked = p.clips.back();
  EXPECT_EQ(baked.name, "walk (2)");  // made unique against the walk
  EXPECT_TRUE(baked.loop);
  EXPECT_EQ(baked.character, "humanoid");
  auto e = BlendEvaluator::Build(p, doc->spaces[0]);
  ASSERT_TRUE(e.ok()) << e.message();
  EXPECT_FLOAT_EQ(baked.duration, e->MixAt({1.8f, 0.0f}).period);
  ASSERT_TRUE(ValidateClip(baked, skeleton()).ok());

  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(p == with_space);
  ASSERT_TRUE(undo.Undo(p));
  EXPECT_TRUE(p == before);
}

// A document that does not read is refused with its path, not used.
TEST_F(DemoBlend, ABadStoredDocumentIsRefusedWithItsPath) {
  Project p = *project_;
  p.extensions["blend"] = R"({"spaces":[{"name":"l","character":"humanoid","samples":[]}]})";
  auto doc = ProjectBlendDocument(p, "demo.kinevo");
  ASSERT_FALSE(doc.ok());
  EXPECT_EQ(doc.message(),
            "demo.kinevo /extensions/blend /spaces/0/samples: expected 1 to 64 samples, got 0");
  EXPECT_FALSE(BakeBlendCommand(p, "l", {1.0f, 0.0f}, "x").ok());
}

// The directing solver with a blend space: the character's cycle is the mix
// at its path speed, so its cadence is the mix's, not the walk's sped up.
TEST_F(DemoBlend, DirectingPicksTheGaitForThePathSpeed) {
  Project p = *project_;
  BlendDocument doc;
  doc.spaces.push_back(AtMeasuredSpeeds());
  p.extensions["blend"] = WriteBlendDocument(doc);
  direct::DirectScene scene;
  direct::DirectedCharacter c;
  c.character = "humanoid";
  c.blend = "locomotion";
  c.speed = 1.8f;
  c.path = {{{0.0f, 0.0f}, -1.0f}, {{0.0f, 12.0f}, -1.0f}};
  scene.characters.push_back(c);
  auto joints = direct::BipedJoints::Find(skeleton(), "humanoid");
  ASSERT_TRUE(joints.ok());
  auto solved = direct::SolveScene(p, scene);
  ASSERT_TRUE(solved.ok()) << solved.message();
  // The same path with the walk alone: its stride, a faster cadence.
  scene.characters[0].blend.clear();
  scene.characters[0].clip = "walk";
  auto walked = direct::SolveScene(p, scene);
  ASSERT_TRUE(walked.ok()) << walked.message();
  auto e = BlendEvaluator::Build(p, doc.spaces[0]);
  ASSERT_TRUE(e.ok());
  const float mix_period = e->MixAt({1.8f, 0.0f}).period;
  // Left-foot plants along the path: runs of frames with the ankle low and
  // still (under 0.2 m/s), closer than 0.3 s joined.
  const int ankle = joints->legs[0][2];
  auto plants = [&](const direct::SolveResult& r) {
    const std::vector<direct::BodyPose>& body = r.bodies[0];
    const float fps = r.clips[0].frame_rate;
    float low = 1e30f;
    for (const direct::BodyPose& b : body) low = std::min(low, b.joints[ankle].y);
    int count = 0, last = -1000;
    for (size_t f = 1; f < body.size(); ++f) {
      const glm::vec3 d = body[f].joints[ankle] - body[f - 1].joints[ankle];
      const bool still = std::hypot(d.x, d.z) * fps < 0.2f && body[f].joints[ankle].y < low + 0.05f;
      if (still && int(f) - last > int(0.3f * fps)) ++count;
      if (still) last = int(f);
    }
    return count;
  };
  const float mix_stride = 1.8f * mix_period;
  const float walk_stride = e->sources()[0].speed * e->sources()[0].period;
  const int blended = plants(*solved), walking = plants(*walked);
  std::printf("left plants over 12 m: blend %d (stride %.3f m), walk %d (stride %.3f m)\n", blended,
              mix_stride, walking, walk_stride);
  EXPECT_NEAR(blended, 12.0f / mix_stride, 1.5f);
  EXPECT_NEAR(walking, 12.0f / walk_stride, 1.5f);
  EXPECT_LT(blended, walking);  // a longer stride: fewer steps over the same path
}

}  // namespace
}  // namespace kinevo::core::blend
