// The fitness terms on hand-computed motions of the test leg (test_leg.h):
// heights, distances, box entries counted exactly, penetration depth, time
// above a height, limit excess and jerk.
#include "evolve/fitness/terms.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "evolve/test_leg.h"
#include "support/test_humanoid.h"

namespace kinevo::evolve {
namespace {

using testing::kPi;
using testing::Leg;
using testing::MakeLeg;
using testing::ManualCandidate;
using testing::PosesOf;

TEST(Terms, BoxContainsAndPenetration) {
  const Box box{{0.0f, 1.0f, 2.0f}, {2.0f, 1.0f, 0.5f}};
  EXPECT_TRUE(box.Contains({0.9f, 1.4f, 2.2f}));
  EXPECT_TRUE(box.Contains({1.0f, 1.0f, 2.0f}));  // on the surface
  EXPECT_FALSE(box.Contains({0.0f, 1.6f, 2.0f}));
  EXPECT_FLOAT_EQ(box.Penetration({0.0f, 1.0f, 2.0f}), 0.25f);  // nearest faces: z
  EXPECT_FLOAT_EQ(box.Penetration({0.0f, 1.4f, 2.0f}), 0.1f);   // top face 0.1 away
  EXPECT_FLOAT_EQ(box.Penetration({0.0f, 3.0f, 2.0f}), 0.0f);
}

TEST(Terms, MaxHeightOfTheAnkle) {
  const Leg leg = MakeLeg();
  // Ankle height 1 - cos a: 0, 0.5, 1, 1 - sqrt(2)/2.
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.hip_rx, {0.0f, -kPi / 3, -kPi / 2, -kPi / 4}),
                    10.0f);
  EXPECT_NEAR(MaxHeightTerm({leg.ankle}).Evaluate(m.candidate), 1.0, 1e-6);
  // The knee is at height 1 - 0.5 cos a: also 1 at a = -pi/2.
  EXPECT_NEAR(MaxHeightTerm({leg.knee}).Evaluate(m.candidate), 1.0, 1e-6);
  // A toe 0.1 m along the ankle's local +Z: at a = -pi/2 local +Z points up.
  EXPECT_NEAR(MaxHeightTerm({leg.ankle, {0.0f, 0.0f, 0.1f}}).Evaluate(m.candidate), 1.1, 1e-6);
  // Height along +Z instead ("how far forward"): -sin a, max 1 at a = -pi/2.
  EXPECT_NEAR(MaxHeightTerm({leg.ankle}, {0.0f, 0.0f, 1.0f}).Evaluate(m.candidate), 1.0, 1e-6);
}

TEST(Terms, DistanceToATarget) {
  const Leg leg = MakeLeg();
  // Ankle (0, 1 - cos a, -sin a) to target (0, 1, 1): sqrt(2 + 2 sin a).
  const std::vector<float> a = {0.0f, -kPi / 3, -kPi / 2, -kPi / 4};
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.hip_rx, a), 10.0f);
  const glm::vec3 target{0.0f, 1.0f, 1.0f};
  const double d0 = std::sqrt(2.0), d1 = std::sqrt(2.0 - std::sqrt(3.0)), d2 = 0.0,
               d3 = std::sqrt(2.0 - std::sqrt(2.0));
  using A = TargetDistanceTerm::Aggregate;
  EXPECT_NEAR(TargetDistanceTerm({leg.ankle}, target, A::kMean).Evaluate(m.candidate),
              -(d0 + d1 + d2 + d3) / 4, 1e-5);
  EXPECT_NEAR(TargetDistanceTerm({leg.ankle}, target, A::kMin).Evaluate(m.candidate), -d2, 1e-3);
  EXPECT_NEAR(TargetDistanceTerm({leg.ankle}, target, A::kFinal).Evaluate(m.candidate), -d3, 1e-5);
}

// The ankle is inside the box centred on its swing's extreme (0, 1, 1), of
// size 0.2, when |a| >= acos... i.e. cos a <= 0.1 and sin a <= -0.9: |a| >= 1.4706.
const Box kKickBox{{0.0f, 1.0f, 1.0f}, {0.2f, 0.2f, 0.2f}};

TEST(Terms, BoxHitsCountEntries) {
  const Leg leg = MakeLeg();
  // Inside at frames 2, 5-6 and 8: three separate entries.
  ManualCandidate m(leg.skeleton,
                    PosesOf(leg, leg.hip_rx,
                            {0.0f, -1.2f, -1.55f, -1.2f, -0.3f, -1.5f, -1.57f, -0.2f, -1.5f, 0.0f}),
                    30.0f);
  EXPECT_EQ(BoxHitsTerm({{leg.ankle}}, kKickBox).Evaluate(m.candidate), 3.0);
  // A box raised 0.5 m above the kick is never hit.
  const Box raised{{0.0f, 1.5f, 1.0f}, {0.2f, 0.2f, 0.2f}};
  EXPECT_EQ(BoxHitsTerm({{leg.ankle}}, raised).Evaluate(m.candidate), 0.0);
}

TEST(Terms, BoxHitsCountAFootStartingInsideOnce) {
  const Leg leg = MakeLeg();
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.hip_rx, {-1.5f, -1.55f, -1.0f, -1.5f}), 30.0f);
  EXPECT_EQ(BoxHitsTerm({{leg.ankle}}, kKickBox).Evaluate(m.candidate), 2.0);
}

TEST(Terms, BoxHitsUseAnyPointOfTheFoot) {
  const Leg leg = MakeLeg();
  // At a = -1.3 the ankle is at (0, 0.7325, 0.9636): outside (y too low). A
  // toe 0.3 m along the ankle's local +Z is at ankle + 0.3 (0, -sin a, cos a)
  // = (0, 1.0215, 1.0439): inside.
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.hip_rx, {0.0f, -1.3f, 0.0f}), 30.0f);
  EXPECT_EQ(BoxHitsTerm({{leg.ankle}}, kKickBox).Evaluate(m.candidate), 0.0);
  EXPECT_EQ(
      BoxHitsTerm({{leg.ankle}, {leg.ankle, {0.0f, 0.0f, 0.3f}}}, kKickBox).Evaluate(m.candidate),
      1.0);
}

TEST(Terms, BoxAvoidancePenalisesPenetrationOfBones) {
  const Leg leg = MakeLeg();
  // The leg stands vertical (ankle on the floor) and slides forward along Z
  // through a floor box z in [0.8, 1.2], y in [0, 0.2]. At tz = 0.9 and 1.0
  // the bone point at y = 0.1 (4 samples per bone) is 0.1 deep.
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.tz, {0.0f, 0.5f, 0.9f, 1.0f, 1.5f}), 10.0f);
  const Box floor_box{{0.0f, 0.1f, 1.0f}, {0.4f, 0.2f, 0.4f}};
  EXPECT_NEAR(BoxAvoidanceTerm(floor_box, 4).Evaluate(m.candidate), -(0.1 + 0.1) / 10.0, 1e-6);
  // Joints alone (the ankle on the surface, the knee above) touch nothing.
  EXPECT_EQ(BoxAvoidanceTerm(floor_box, 0).Evaluate(m.candidate), 0.0);
  // A box off to the side is never touched.
  const Box aside{{1.0f, 0.1f, 1.0f}, {0.4f, 0.2f, 0.4f}};
  EXPECT_EQ(BoxAvoidanceTerm(aside, 4).Evaluate(m.candidate), 0.0);
}

// The term takes joints four at a time: on the humanoid (28 joints, the
// last group full, and every joint's lane) it must equal the definition,
// evaluated here one point at a time with Box::Penetration.
TEST(Terms, BoxAvoidanceEqualsThePointByPointDefinition) {
  const core::Skeleton skeleton = core::testing::Humanoid();
  std::vector<std::vector<float>> poses;
  for (int f = 0; f < 12; ++f) {
    std::vector<float> q = skeleton.DefaultPose();
    for (size_t d = 0; d < q.size(); ++d) q[d] += 0.3f * std::sin(0.7f * f + 1.3f * d);
    poses.push_back(q);
  }
  ManualCandidate m(skeleton, poses, 30.0f);
  for (const Box& box :
       {Box{{0.0f, 0.9f, 0.0f}, {0.5f, 0.6f, 0.4f}}, Box{{0.1f, 0.1f, 0.2f}, {0.6f, 0.2f, 0.3f}}}) {
    double sum = 0.0;
    for (int f = 0; f < m.candidate.FrameCount(); ++f) {
      float deepest = 0.0f;
      for (int j = 0; j < skeleton.JointCount(); ++j) {
        const glm::vec3 p = m.candidate.Position(f, j);
        deepest = std::max(deepest, box.Penetration(p));
        const int parent = skeleton.joint(j).parent;
        if (parent < 0) continue;
        const glm::vec3 q = m.candidate.Position(f, parent);
        for (int s = 1; s <= 3; ++s) {
          deepest = std::max(deepest, box.Penetration(q + (s / 4.0f) * (p - q)));
        }
      }
      sum += deepest;
    }
    EXPECT_GT(sum, 1e-3);  // both boxes are touched: the test can fail
    EXPECT_EQ(BoxAvoidanceTerm(box, 3).Evaluate(m.candidate), -sum / 30.0);
  }
}

TEST(Terms, KickDurationInterpolatesCrossings) {
  const Leg leg = MakeLeg();
  // Ankle height = ty. Above 1.0: half of step 1-2, all of 2-3, half of 3-4:
  // 0.05 + 0.1 + 0.05 = 0.2 s.
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.ty, {0.0f, 0.5f, 1.5f, 1.5f, 0.5f, 0.0f}),
                    10.0f);
  EXPECT_NEAR(KickDurationTerm({leg.ankle}, 1.0f).Evaluate(m.candidate), 0.2, 1e-6);
  // Above 1.25: a quarter of each crossing step plus the full step: 0.025 + 0.1 + 0.025.
  EXPECT_NEAR(KickDurationTerm({leg.ankle}, 1.25f).Evaluate(m.candidate), 0.15, 1e-6);
  EXPECT_EQ(KickDurationTerm({leg.ankle}, 2.0f).Evaluate(m.candidate), 0.0);
}

TEST(Terms, JointLimitPenaltyIsTheMeanExcess) {
  const Leg leg = MakeLeg();
  // Knee limits [0, 2.5]: excess 0.1, 0, 0.2, 0 over 4 frames.
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.knee_rx, {-0.1f, 0.0f, 2.7f, 1.0f}), 10.0f);
  EXPECT_NEAR(JointLimitTerm().Evaluate(m.candidate), -0.3 / 4, 1e-6);
  EXPECT_NEAR(JointLimitTerm({leg.knee_rx}).Evaluate(m.candidate), -0.3 / 4, 1e-6);
  EXPECT_EQ(JointLimitTerm({leg.hip_rx}).Evaluate(m.candidate), 0.0);
}

TEST(Terms, JerkOfACubicIsSixTimesItsCoefficient) {
  const Leg leg = MakeLeg();
  // hip.rx = k t^3 (k = 0.5) has jerk 6k = 3 everywhere; the knee holds still.
  // RMS over the two DOFs: sqrt((9 + 0) / 2).
  std::vector<float> v;
  for (int f = 0; f < 12; ++f) {
    const float t = f / 10.0f;
    v.push_back(0.5f * t * t * t);
  }
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.hip_rx, v), 10.0f);
  EXPECT_NEAR(JerkTerm({leg.hip_rx, leg.knee_rx}).Evaluate(m.candidate), -3.0 / std::sqrt(2.0),
              1e-3);
  EXPECT_NEAR(JerkTerm({leg.hip_rx}).Evaluate(m.candidate), -3.0, 1e-3);
  EXPECT_EQ(JerkTerm({leg.knee_rx}).Evaluate(m.candidate), 0.0);
}

TEST(Terms, JerkDefaultsToTheEvolvedDofs) {
  const Leg leg = MakeLeg();
  std::vector<float> v;
  for (int f = 0; f < 8; ++f) v.push_back(0.5f * std::pow(f / 10.0f, 3.0f));
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.hip_rx, v), 10.0f);
  Genome genome;
  genome.genes.push_back({leg.hip_rx, {{0.0f, 0.0f}, {1.0f, 0.0f}}});
  m.candidate.genome = &genome;
  EXPECT_NEAR(JerkTerm().Evaluate(m.candidate), -3.0, 1e-3);
  genome.genes[0].dof = leg.knee_rx;
  EXPECT_EQ(JerkTerm().Evaluate(m.candidate), 0.0);
}

class FixedClassifier : public ClassConstraintTerm {
 public:
  FixedClassifier(Mode mode, double p) : ClassConstraintTerm("kick", mode), p_(p) {}
  double ClassProbability(const Candidate&) const override { return p_; }

 private:
  double p_;
};

TEST(Terms, ClassConstraintScoresThePositiveOrNegativeClass) {
  const Leg leg = MakeLeg();
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.hip_rx, {0.0f, 0.1f}), 10.0f);
  const FixedClassifier must(ClassConstraintTerm::Mode::kMustBe, 0.8);
  const FixedClassifier must_not(ClassConstraintTerm::Mode::kMustNotBe, 0.8);
  EXPECT_DOUBLE_EQ(must.Evaluate(m.candidate), 0.8);
  EXPECT_NEAR(must_not.Evaluate(m.candidate), 0.2, 1e-12);
  EXPECT_EQ(must.Name(), "is a kick");
  EXPECT_EQ(must_not.Name(), "is not a kick");
}

TEST(Terms, WeightedSumAddsWeightedTerms) {
  const Leg leg = MakeLeg();
  ManualCandidate m(leg.skeleton, PosesOf(leg, leg.hip_rx, {0.0f, -kPi / 2, 0.0f}), 10.0f);
  WeightedSum sum;
  sum.Add(std::make_shared<MaxHeightTerm>(EffectorPoint{leg.ankle}), 2.0);
  sum.Add(std::make_shared<BoxHitsTerm>(std::vector<EffectorPoint>{{leg.ankle}}, kKickBox), 0.5);
  EXPECT_TRUE(sum.Validate(leg.skeleton).ok());
  EXPECT_NEAR(sum.Evaluate(m.candidate), 2.0 * 1.0 + 0.5 * 1.0, 1e-6);
  double parts[2];
  sum.EvaluateTerms(m.candidate, parts);
  EXPECT_NEAR(parts[0], 1.0, 1e-6);
  EXPECT_EQ(parts[1], 1.0);
}

TEST(Terms, ValidationNamesTheTermAndTheJoint) {
  const Leg leg = MakeLeg();
  WeightedSum sum;
  sum.Add(std::make_shared<JerkTerm>(), 1.0);
  sum.Add(std::make_shared<MaxHeightTerm>(EffectorPoint{7}), 1.0);
  const core::Status s = sum.Validate(leg.skeleton);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.message(),
            "fitness term 1 (max height of joint 7): effector joint index 7 is not a joint of the "
            "skeleton (3 joints)");
  WeightedSum dofs;
  dofs.Add(std::make_shared<JointLimitTerm>(std::vector<int>{9}), 1.0);
  EXPECT_EQ(
      dofs.Validate(leg.skeleton).message(),
      "fitness term 0 (joint-limit penalty): DOF index 9 is not a DOF of the skeleton (4 DOFs)");
}

}  // namespace
}  // namespace kinevo::evolve
