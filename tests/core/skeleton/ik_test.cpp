// IK: two-bone, CCD and FABRIK reach reachable targets within 1e-4 m, keep
// every DOF within its limits, touch only the chain's DOFs, and stretch toward
// unreachable targets.
#include "core/skeleton/ik.h"
#include "core/skeleton/skeleton_builder.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kHalfPi = 0.5f * kPi;
const glm::quat kNoRotation(1.0f, 0.0f, 0.0f, 0.0f);

// A torso (6 DOFs) carrying the seed's 7-DOF arm (shoulder 3, elbow 1,
// wrist 3, then a fingertip), a leg (hip 3, knee 1, ankle 2, toe) and a head.
struct Body {
  Skeleton skeleton;
  int torso, shoulder, elbow, wrist, fingertip, hip, knee, ankle, toe, head;
};

Body MakeBody() {
  Body b;
  SkeletonBuilder s;
  b.torso = s.AddJoint("torso", -1, {0, 1.2f, 0}, kNoRotation, RotationOrder::kXYZ,
                       {{DofKind::kTranslateX, -5, 5, 0},
                        {DofKind::kTranslateY, -5, 5, 0},
                        {DofKind::kTranslateZ, -5, 5, 0},
                        {DofKind::kRotateX},
                        {DofKind::kRotateY},
                        {DofKind::kRotateZ}});
  b.shoulder = s.AddJoint("shoulder", b.torso, {0.2f, 0.3f, 0}, kNoRotation, RotationOrder::kXYZ,
                          {{DofKind::kRotateX, -2.0f, 2.0f, 0},
                           {DofKind::kRotateY, -1.6f, 1.6f, 0},
                           {DofKind::kRotateZ, -1.4f, 2.6f, 0}});
  b.elbow = s.AddJoint("elbow", b.shoulder, {0.3f, 0, 0}, kNoRotation, RotationOrder::kXYZ,
                       {{DofKind::kRotateZ, 0.0f, 2.6f, 0}});
  b.wrist = s.AddJoint("wrist", b.elbow, {0.28f, 0, 0}, kNoRotation, RotationOrder::kYZX,
                       {{DofKind::kRotateX, -1.5f, 1.5f, 0},
                        {DofKind::kRotateY, -0.5f, 0.5f, 0},
                        {DofKind::kRotateZ, -1.2f, 1.2f, 0}});
  b.fingertip =
      s.AddJoint("fingertip", b.wrist, {0.1f, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  b.hip = s.AddJoint("hip", b.torso, {0.1f, -0.1f, 0}, kNoRotation, RotationOrder::kZXY,
                     {{DofKind::kRotateX, -2.0f, 0.6f, 0},
                      {DofKind::kRotateY, -0.8f, 0.8f, 0},
                      {DofKind::kRotateZ, -0.6f, 0.9f, 0}});
  b.knee = s.AddJoint("knee", b.hip, {0, -0.45f, 0}, kNoRotation, RotationOrder::kXYZ,
                      {{DofKind::kRotateX, 0.0f, 2.6f, 0}});
  b.ankle = s.AddJoint("ankle", b.knee, {0, -0.45f, 0}, kNoRotation, RotationOrder::kXZY,
                       {{DofKind::kRotateX, -0.8f, 0.6f, 0}, {DofKind::kRotateZ, -0.4f, 0.4f, 0}});
  b.toe = s.AddJoint("toe", b.ankle, {0, -0.08f, 0.15f}, kNoRotation, RotationOrder::kXYZ, {});
  b.head = s.AddJoint("head", b.torso, {0, 0.45f, 0}, kNoRotation, RotationOrder::kXYZ,
                      {{DofKind::kRotateX, -0.8f, 0.8f, 0}, {DofKind::kRotateY, -1.2f, 1.2f, 0}});
  b.skeleton = s.Build().value();
  return b;
}

// The torso somewhere off the origin and turned, so chains have a
// non-trivial base frame.
std::vector<float> StartPose(const Skeleton& s) {
  std::vector<float> q = s.DefaultPose();
  q[0] = 0.4f;
  q[1] = -0.2f;
  q[2] = 1.5f;
  q[3] = 0.2f;
  q[4] = -0.7f;
  q[5] = 0.1f;
  q[s.FindDof("head.ry")] = 0.3f;
  return q;
}

std::vector<int> ChainDofs(const Skeleton& s, const std::vector<int>& chain) {
  std::vector<int> dofs;
  for (size_t m = 0; m + 1 < chain.size(); ++m)
    for (int d : s.joint(chain[m]).rotation_dof)
      if (d >= 0) dofs.push_back(d);
  return dofs;
}

// A random pose of the chain's DOFs within limits (other DOFs from `base`).
std::vector<float> RandomChainPose(const Skeleton& s, const std::vector<int>& chain,
                                   std::vector<float> base, std::mt19937& rng) {
  for (int d : ChainDofs(s, chain)) {
    std::uniform_real_distribution<float> u(s.dof(d).min, s.dof(d).max);
    base[d] = u(rng);
  }
  return base;
}

glm::vec3 JointPosition(const Skeleton& s, std::span<const float> q, int joint) {
  return glm::vec3(s.Forward(q)[joint][3]);
}

void ExpectWithinLimits(const Skeleton& s, const std::vector<float>& q) {
  for (int d = 0; d < s.DofCount(); ++d) {
    EXPECT_GE(q[d], s.dof(d).min) << s.dof(d).name;
    EXPECT_LE(q[d], s.dof(d).max) << s.dof(d).name;
  }
}

void ExpectOnlyChainDofsChanged(const Skeleton& s, const std::vector<int>& chain,
                                const std::vector<float>& before, const std::vector<float>& after) {
  const std::vector<int> owned = ChainDofs(s, chain);
  for (int d = 0; d < s.DofCount(); ++d) {
    if (std::find(owned.begin(), owned.end(), d) != owned.end()) continue;
    EXPECT_EQ(before[d], after[d]) << s.dof(d).name << " is not in the chain";
  }
}

enum class Solver { kTwoBone, kCcd, kFabrik };

IkResult Solve(Solver solver, const Skeleton& s, const std::vector<int>& chain,
               const glm::vec3& target, const glm::vec3& pole, std::vector<float>& q,
               const IkOptions& options = {}) {
  switch (solver) {
    case Solver::kTwoBone:
      return SolveTwoBone(s, chain, target, pole, q, options);
    case Solver::kCcd:
      return SolveCcd(s, chain, target, q, options);
    case Solver::kFabrik:
      return SolveFabrik(s, chain, target, q, options);
  }
  return {};
}

// Targets are end-effector positions of random in-limit poses, so each is
// reachable; the solver starts from StartPose.
void ExpectReachesRandomTargets(Solver solver, const Body& body, int base, int end, uint32_t seed) {
  const Skeleton& s = body.skeleton;
  const std::vector<int> chain = IkChain(s, base, end).value();
  const std::vector<float> start = StartPose(s);
  std::mt19937 rng(seed);
  int reached = 0;
  const int kTargets = 60;
  for (int n = 0; n < kTargets; ++n) {
    const std::vector<float> goal = RandomChainPose(s, chain, start, rng);
    const glm::vec3 target = JointPosition(s, goal, end);
    // Pole: where the goal pose has its mid joint, pushed away from the line.
    const glm::vec3 pole = JointPosition(s, goal, chain[1]);
    std::vector<float> q = start;
    const IkResult r = Solve(solver, s, chain, target, pole, q);
    const float error = glm::distance(JointPosition(s, q, end), target);
    EXPECT_LE(error, 1e-4f) << "target " << n;
    EXPECT_NEAR(r.error, error, 1e-5f);
    EXPECT_TRUE(r.reached) << "target " << n << " error " << r.error;
    EXPECT_GE(r.iterations, 1);
    ExpectWithinLimits(s, q);
    ExpectOnlyChainDofsChanged(s, chain, start, q);
    reached += r.reached;
  }
  EXPECT_EQ(reached, kTargets);
}

TEST(IkChain, ListsJointsFromBaseToEndEffector) {
  const Body b = MakeBody();
  const auto arm = IkChain(b.skeleton, b.shoulder, b.fingertip);
  ASSERT_TRUE(arm.ok()) << arm.message();
  EXPECT_EQ(*arm, (std::vector<int>{b.shoulder, b.elbow, b.wrist, b.fingertip}));
  const auto leg = IkChain(b.skeleton, b.torso, b.ankle);
  ASSERT_TRUE(leg.ok());
  EXPECT_EQ(*leg, (std::vector<int>{b.torso, b.hip, b.knee, b.ankle}));
}

TEST(IkChain, RejectsAnEndEffectorOutsideTheBasesSubtree) {
  const Body b = MakeBody();
  const auto r = IkChain(b.skeleton, b.shoulder, b.ankle);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "IK chain: end effector 'ankle' is not a descendant of base 'shoulder'");
  const auto same = IkChain(b.skeleton, b.knee, b.knee);
  ASSERT_FALSE(same.ok());
  EXPECT_EQ(same.message(), "IK chain: end effector 'knee' is not a descendant of base 'knee'");
  const auto up = IkChain(b.skeleton, b.knee, b.hip);
  ASSERT_FALSE(up.ok());
  EXPECT_EQ(up.message(), "IK chain: end effector 'hip' is not a descendant of base 'knee'");
}

TEST(IkChain, RejectsIndicesOutOfRange) {
  const Body b = MakeBody();
  EXPECT_EQ(IkChain(b.skeleton, -1, 3).message(),
            "IK chain: base joint index -1 is out of range (skeleton has 10 joints)");
  EXPECT_EQ(IkChain(b.skeleton, 0, 10).message(),
            "IK chain: end effector joint index 10 is out of range (skeleton has 10 joints)");
}

TEST(IkTwoBone, ReachesRandomTargetsWithTheArm) {
  const Body b = MakeBody();
  ExpectReachesRandomTargets(Solver::kTwoBone, b, b.shoulder, b.wrist, 11);
}

TEST(IkTwoBone, ReachesRandomTargetsWithTheLeg) {
  const Body b = MakeBody();
  ExpectReachesRandomTargets(Solver::kTwoBone, b, b.hip, b.ankle, 12);
}

TEST(IkCcd, ReachesRandomTargetsWithTheSevenDofArm) {
  const Body b = MakeBody();
  ExpectReachesRandomTargets(Solver::kCcd, b, b.shoulder, b.fingertip, 21);
}

TEST(IkCcd, ReachesRandomTargetsWithTheLeg) {
  const Body b = MakeBody();
  ExpectReachesRandomTargets(Solver::kCcd, b, b.hip, b.toe, 22);
}

TEST(IkFabrik, ReachesRandomTargetsWithTheSevenDofArm) {
  const Body b = MakeBody();
  ExpectReachesRandomTargets(Solver::kFabrik, b, b.shoulder, b.fingertip, 31);
}

TEST(IkFabrik, ReachesRandomTargetsWithTheLeg) {
  const Body b = MakeBody();
  ExpectReachesRandomTargets(Solver::kFabrik, b, b.hip, b.toe, 32);
}

// Two unit links bending about Z, elbow limited to [0, pi]: the only
// solution for target (1, 1, 0) is shoulder 0, elbow +90 deg (elbow at
// (1, 0, 0)).
TEST(Ik, PlanarTwoLinkArmFindsTheUniqueSolution) {
  SkeletonBuilder s_builder;
  const int shoulder =
      s_builder.AddJoint("shoulder", -1, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ,
                         {{DofKind::kRotateZ, -kPi, kPi, 0.3f}});
  const int elbow = s_builder.AddJoint("elbow", shoulder, {1, 0, 0}, kNoRotation,
                                       RotationOrder::kXYZ, {{DofKind::kRotateZ, 0.0f, kPi, 0.2f}});
  const int hand =
      s_builder.AddJoint("hand", elbow, {1, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  Skeleton s = s_builder.Build().value();
  ASSERT_TRUE(s.Validate().ok());
  const std::vector<int> chain = IkChain(s, shoulder, hand).value();
  IkOptions options;
  options.tolerance = 1e-5f;
  options.max_iterations = 500;
  for (Solver solver : {Solver::kTwoBone, Solver::kCcd, Solver::kFabrik}) {
    std::vector<float> q = s.DefaultPose();
    const IkResult r = Solve(solver, s, chain, {1, 1, 0}, {2, -1, 0}, q, options);
    EXPECT_TRUE(r.reached) << static_cast<int>(solver) << " error " << r.error;
    EXPECT_NEAR(q[0], 0.0f, 1e-3f) << static_cast<int>(solver);
    EXPECT_NEAR(q[1], kHalfPi, 1e-3f) << static_cast<int>(solver);
  }
}

// A leg whose knee may bend either way: only the pole decides the side.
struct FreeLeg {
  Skeleton skeleton;
  std::vector<int> chain;
};

FreeLeg MakeFreeLeg() {
  FreeLeg leg;
  SkeletonBuilder s;
  const int hip = s.AddJoint("hip", -1, {0, 1, 0}, kNoRotation, RotationOrder::kXYZ,
                             {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}});
  const int knee = s.AddJoint("knee", hip, {0, -0.5f, 0}, kNoRotation, RotationOrder::kXYZ,
                              {{DofKind::kRotateX, -2.6f, 2.6f, 0}});
  const int ankle = s.AddJoint("ankle", knee, {0, -0.4f, 0}, kNoRotation, RotationOrder::kXYZ, {});
  leg.skeleton = s.Build().value();
  leg.chain = IkChain(leg.skeleton, hip, ankle).value();
  return leg;
}

TEST(IkTwoBone, AnalyticStepAloneReachesTheTarget) {
  // With a 3-DOF root and a hinge free in both directions nothing needs CCD:
  // with zero refinement passes the target must already be reached.
  const FreeLeg leg = MakeFreeLeg();
  IkOptions options;
  options.max_iterations = 0;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (int n = 0; n < 50; ++n) {
    glm::vec3 dir = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
    // In [0.3, 0.88]: the knee bend |phi| = pi - interior angle stays
    // below its 2.6 rad limit (d > 0.26) and the leg is not fully straight.
    const float dist = 0.3f + 0.58f * (0.5f + 0.5f * u(rng));
    const glm::vec3 target = glm::vec3(0, 1, 0) + dist * dir;
    const glm::vec3 pole = glm::vec3(0, 1, 0) + glm::vec3(u(rng), u(rng), u(rng));
    std::vector<float> q = leg.skeleton.DefaultPose();
    const IkResult r = SolveTwoBone(leg.skeleton, leg.chain, target, pole, q, options);
    EXPECT_EQ(r.iterations, 1);
    EXPECT_TRUE(r.reached) << n << " error " << r.error;
    EXPECT_LE(glm::distance(JointPosition(leg.skeleton, q, 2), target), 1e-4f);
  }
}

TEST(IkTwoBone, PoleChoosesTheSideTheKneeBendsTo) {
  const FreeLeg leg = MakeFreeLeg();
  const glm::vec3 hip(0, 1, 0);
  const glm::vec3 target(0, 0.4f, 0.1f);
  for (float side : {1.0f, -1.0f}) {
    const glm::vec3 pole(0, 0.7f, side * 2.0f);
    std::vector<float> q = leg.skeleton.DefaultPose();
    const IkResult r = SolveTwoBone(leg.skeleton, leg.chain, target, pole, q);
    ASSERT_TRUE(r.reached) << r.error;
    const glm::vec3 knee = JointPosition(leg.skeleton, q, 1);
    // Distance of the knee from the hip-target line, toward the pole.
    const glm::vec3 axis = glm::normalize(target - hip);
    const auto off_line = [&](const glm::vec3& p) {
      const glm::vec3 v = p - hip;
      return v - glm::dot(v, axis) * axis;
    };
    const glm::vec3 knee_off = off_line(knee);
    EXPECT_GT(glm::dot(knee_off, glm::normalize(off_line(pole))), 0.1f) << side;
    // The knee lies in the plane of hip, target and pole.
    const glm::vec3 normal = glm::normalize(glm::cross(target - hip, pole - hip));
    EXPECT_NEAR(glm::dot(knee - hip, normal), 0.0f, 1e-4f) << side;
  }
}

// Unreachable targets: the chain stretches toward the target (error close to
// distance minus reach), reports reached = false and stays within limits.
void ExpectStretchesToward(Solver solver, const Body& body, int base, int end,
                           const glm::vec3& direction_in_rest) {
  const Skeleton& s = body.skeleton;
  const std::vector<int> chain = IkChain(s, base, end).value();
  std::vector<float> q = s.DefaultPose();  // torso at rest so the direction is model space
  const std::vector<float> before = q;
  const glm::vec3 origin = JointPosition(s, q, base);
  float reach = 0.0f;
  for (size_t m = 0; m + 1 < chain.size(); ++m) {
    reach += glm::distance(JointPosition(s, q, chain[m]), JointPosition(s, q, chain[m + 1]));
  }
  const float distance = 3.0f;
  const glm::vec3 target = origin + distance * glm::normalize(direction_in_rest);
  const IkResult r = Solve(solver, s, chain, target, origin + glm::vec3(0, 0, 1), q);
  EXPECT_FALSE(r.reached);
  EXPECT_GE(r.error, distance - reach - 1e-4f);
  // Straight chains cannot point exactly at an off-axis target with these
  // limits, so allow 1 cm of slack.
  EXPECT_LE(r.error, distance - reach + 1e-2f) << static_cast<int>(solver);
  ExpectWithinLimits(s, q);
  ExpectOnlyChainDofsChanged(s, chain, before, q);
}

TEST(Ik, UnreachableTargetsStretchTheChainAndReportNotReached) {
  const Body b = MakeBody();
  for (Solver solver : {Solver::kCcd, Solver::kFabrik}) {
    ExpectStretchesToward(solver, b, b.shoulder, b.fingertip, {1.0f, 0.4f, 0.3f});
    ExpectStretchesToward(solver, b, b.hip, b.ankle, {0.1f, -1.0f, 0.2f});
  }
  ExpectStretchesToward(Solver::kTwoBone, b, b.shoulder, b.wrist, {1.0f, 0.4f, 0.3f});
  ExpectStretchesToward(Solver::kTwoBone, b, b.hip, b.ankle, {0.1f, -1.0f, 0.2f});
}

TEST(Ik, OutOfLimitChainDofsAreClampedAndOthersKept) {
  const Body b = MakeBody();
  const Skeleton& s = b.skeleton;
  const std::vector<int> chain = IkChain(s, b.hip, b.ankle).value();
  std::vector<float> q = StartPose(s);
  q[s.FindDof("knee.rx")] = -1.0f;  // below its min of 0
  q[s.FindDof("head.rx")] = 5.0f;   // outside its limits but not in the chain: left alone
  const std::vector<float> before = q;
  const glm::vec3 target = JointPosition(s, q, b.hip) + glm::vec3(0.1f, -0.7f, 0.2f);
  for (Solver solver : {Solver::kTwoBone, Solver::kCcd, Solver::kFabrik}) {
    q = before;
    Solve(solver, s, chain, target, target + glm::vec3(0, 0, 1), q);
    EXPECT_GE(q[s.FindDof("knee.rx")], 0.0f);
    EXPECT_EQ(q[s.FindDof("head.rx")], 5.0f);
    ExpectOnlyChainDofsChanged(s, chain, before, q);
  }
}

TEST(Ik, TextbookCcdAndFabrikWithoutPolishOrRestartsStillConverge) {
  // Pure CCD / FABRIK (no least-squares polish, no restarts) on the planar
  // two-link arm: linear convergence, but it gets there.
  SkeletonBuilder s_builder;
  const int shoulder =
      s_builder.AddJoint("shoulder", -1, {0, 0, 0}, kNoRotation, RotationOrder::kXYZ,
                         {{DofKind::kRotateZ, -kPi, kPi, 0.3f}});
  const int elbow = s_builder.AddJoint("elbow", shoulder, {1, 0, 0}, kNoRotation,
                                       RotationOrder::kXYZ, {{DofKind::kRotateZ, 0.0f, kPi, 0.2f}});
  const int hand =
      s_builder.AddJoint("hand", elbow, {1, 0, 0}, kNoRotation, RotationOrder::kXYZ, {});
  Skeleton s = s_builder.Build().value();
  const std::vector<int> chain = IkChain(s, shoulder, hand).value();
  IkOptions options;
  options.polish = false;
  options.restarts = 0;
  options.max_iterations = 1000;
  for (Solver solver : {Solver::kCcd, Solver::kFabrik}) {
    std::vector<float> q = s.DefaultPose();
    const IkResult r = Solve(solver, s, chain, {0.5f, 1.2f, 0}, {}, q, options);
    EXPECT_TRUE(r.reached) << static_cast<int>(solver) << " error " << r.error;
    EXPECT_GT(r.iterations, 1);
    EXPECT_LE(glm::distance(JointPosition(s, q, hand), glm::vec3(0.5f, 1.2f, 0)), 1e-4f);
  }
}

TEST(Ik, SameSeedSameResult) {
  // Restarts draw from options.seed: two solves of a hard target agree bit
  // for bit.
  const Body b = MakeBody();
  const Skeleton& s = b.skeleton;
  const std::vector<int> chain = IkChain(s, b.shoulder, b.fingertip).value();
  std::mt19937 rng(99);
  for (int n = 0; n < 20; ++n) {
    const glm::vec3 target =
        JointPosition(s, RandomChainPose(s, chain, StartPose(s), rng), b.fingertip);
    std::vector<float> q1 = StartPose(s), q2 = StartPose(s);
    const IkResult r1 = SolveCcd(s, chain, target, q1);
    const IkResult r2 = SolveCcd(s, chain, target, q2);
    EXPECT_EQ(q1, q2);
    EXPECT_EQ(r1.iterations, r2.iterations);
    EXPECT_EQ(r1.error, r2.error);
  }
}

}  // namespace
}  // namespace kinevo::core
