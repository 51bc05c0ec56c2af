#include "core/direct/gait_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "core/base/random.h"
#include "core/direct/kalman.h"
#include "core/direct/solver.h"
#include "core/direct/spacetime.h"
#include "core/io/bvh/bvh_import.h"
#include "core/project/project.h"

namespace kinevo::core::direct {
namespace {

const std::string kWalk = std::string(KINEVO_TEST_DATA_DIR) + "/bvh/cmu/cmu_02_01_walk.bvh";

struct Capture {
  Project project;
  std::string character, clip;
};

Capture LoadWalk() {
  auto imported = ImportBvh(kWalk);
  EXPECT_TRUE(imported.ok()) << imported.message();
  Capture c;
  c.character = imported->characters[0].name;
  c.clip = imported->clips[0].name;
  c.project.scene.AddCharacter(c.character, imported->characters[0].skeleton);
  c.project.clips.push_back(imported->clips[0]);
  return c;
}

// Where a foot stood still: the centre of every run of frames in which the
// ankle moved less than 0.1 m/s horizontally and was within 6 cm of its
// lowest over the clip (captures drift up a few centimetres: 5 cm allowed); runs closer than 30 cm
// are one plant (a capture's noise splits a stance).
std::vector<glm::vec2> Plants(const std::vector<glm::vec3>& ankle, float fps) {
  float low = 1e30f;
  for (const glm::vec3& a : ankle) low = std::min(low, a.y);
  std::vector<glm::vec2> plants;
  glm::vec2 sum(0.0f);
  int count = 0;
  for (size_t f = 0; f + 1 < ankle.size(); ++f) {
    const float v = glm::distance(glm::vec2(ankle[f + 1].x, ankle[f + 1].z),
                                  glm::vec2(ankle[f].x, ankle[f].z)) *
                    fps;
    if (v < 0.1f && ankle[f].y < low + 0.06f) {
      sum += glm::vec2(ankle[f].x, ankle[f].z);
      ++count;
    } else if (count > 0) {
      const glm::vec2 p = sum / float(count);
      if (count >= 3 && (plants.empty() || glm::distance(plants.back(), p) > 0.3f))
        plants.push_back(p);
      sum = glm::vec2(0.0f);
      count = 0;
    }
  }
  if (count >= 3) plants.push_back(sum / float(count));
  return plants;
}

TEST(AnalyseGait, RefusesAClipThatDoesNotTravelOrIsTooShort) {
  Capture c = LoadWalk();
  const Skeleton& s = c.project.scene.characters[0].skeleton;
  auto joints = BipedJoints::Find(s, c.character);
  ASSERT_TRUE(joints.ok()) << joints.message();
  Clip still;
  still.name = "still";
  still.character = c.character;
  still.duration = 2.0f;
  EXPECT_EQ(AnalyseGait(s, *joints, still).message(),
            "clip 'still': does not travel (the body moves 0.000000 m per cycle against its "
            "planted foot)");
  Clip brief = c.project.clips[0];
  brief.name = "brief";
  brief.duration = 0.5f;
  EXPECT_EQ(AnalyseGait(s, *joints, brief).message(),
            "clip 'brief': too short to hold a gait cycle (at least 0.9 s needed)");
}

TEST(AnalyseGait, FindsTheCmuWalksCycle) {
  Capture c = LoadWalk();
  const Skeleton& s = c.project.scene.characters[0].skeleton;
  auto joints = BipedJoints::Find(s, c.character);
  ASSERT_TRUE(joints.ok());
  auto cycle = AnalyseGait(s, *joints, c.project.clips[0]);
  ASSERT_TRUE(cycle.ok()) << cycle.message();
  // A person walking: about a second per two steps, 1.0-1.6 m per cycle.
  EXPECT_GT(cycle->period, 0.85f);
  EXPECT_LT(cycle->period, 1.4f);
  EXPECT_GT(cycle->advance, 1.0f);
  EXPECT_LT(cycle->advance, 1.6f);
  // Each foot is planted for part of the cycle, and not all of it.
  for (int side = 0; side < 2; ++side) {
    int planted = 0;
    for (const auto& p : cycle->planted) planted += p[side];
    EXPECT_GT(planted, cycle->frames / 5) << side;
    EXPECT_LT(planted, cycle->frames * 4 / 5) << side;
  }
}

TEST(CycleExtension, TheCmuWalkOverTwentyMetresKeepsItsStride) {
  Capture c = LoadWalk();
  const Skeleton& s = c.project.scene.characters[0].skeleton;
  const int l_ankle = s.FindJoint("LeftFoot");
  // The source's own stride, measured the same way on the raw capture.
  std::vector<glm::vec3> raw;
  const std::vector<int> dof_channel = ResolveDofChannels(c.project.clips[0], s);
  std::vector<float> q(s.DofCount());
  for (float t = 0.0f; t <= c.project.clips[0].duration; t += 1.0f / 30.0f) {
    SamplePose(c.project.clips[0], dof_channel, s, t, q);
    raw.push_back(glm::vec3(s.Forward(q)[l_ankle][3]));
  }
  const std::vector<glm::vec2> source = Plants(raw, 30.0f);
  ASSERT_GE(source.size(), 2u);
  const float source_stride = glm::distance(source[0], source[1]);

  DirectScene scene;
  DirectedCharacter d;
  d.character = c.character;
  d.clip = c.clip;
  d.path = {{{0.0f, 0.0f}, -1.0f}, {{20.0f, 0.0f}, -1.0f}};
  scene.characters.push_back(d);
  // The fit alone (cycle extension) keeps every stride within 5 %; the
  // space-time pass then moves the root up to 4 cm where the capture's
  // straight stance leg would lose its plant, which changes the first stride
  // by 5.5 %: within 6 %, and the feet then do not slide.
  SolveOptions fit_only;
  fit_only.spacetime = false;
  fit_only.filter_limbs = false;
  float advance = 0.0f;
  for (const auto& [options, tolerance] :
       {std::pair{fit_only, 0.05f}, std::pair{SolveOptions{}, 0.06f}}) {
    auto solved = SolveScene(c.project, scene, options);
    ASSERT_TRUE(solved.ok()) << solved.message();
    EXPECT_GT(solved->report.characters[0].arrival, 0.0f);
    std::vector<glm::vec3> out;
    for (const BodyPose& b : solved->bodies[0]) out.push_back(b.joints[l_ankle]);
    const std::vector<glm::vec2> plants = Plants(out, 30.0f);
    advance = solved->report.characters[0].path_length;
    ASSERT_GE(plants.size(), 12u);  // 20 m of ~1.3 m strides
    for (size_t k = 1; k + 1 < plants.size(); ++k) {
      const float stride = glm::distance(plants[k - 1], plants[k]);
      EXPECT_NEAR(stride, source_stride, tolerance * source_stride) << "stride " << k;
      EXPECT_NEAR(plants[k].y, plants[0].y, 0.05f);  // straight on: no drift sideways
    }
    if (options.spacetime) {
      EXPECT_LE(solved->report.characters[0].foot_slide_max, 0.001f);
      EXPECT_EQ(solved->report.characters[0].ik_unreached, 0);
    }
  }
  EXPECT_NEAR(advance, 20.0f, 1e-3f);
}

TEST(DisplacementMapping, ACurvedPathKeepsTheFeetOnIt) {
  Capture c = LoadWalk();
  const Skeleton& s = c.project.scene.characters[0].skeleton;
  DirectScene scene;
  DirectedCharacter d;
  d.character = c.character;
  d.clip = c.clip;
  const float r = 4.0f;
  for (int k = 0; k <= 24; ++k) {
    const float a = std::numbers::pi_v<float> * k / 24.0f;
    d.path.push_back({{r * std::cos(a), r * std::sin(a)}, -1.0f});
  }
  scene.characters.push_back(d);
  auto solved = SolveScene(c.project, scene);
  ASSERT_TRUE(solved.ok()) << solved.message();
  const CharacterReport& rep = solved->report.characters[0];
  EXPECT_GT(rep.arrival, 0.0f);
  EXPECT_LE(rep.foot_slide_max, 0.01f);
  EXPECT_GT(rep.stance_frames, 100);
  // Every planted foot is within a foot's width of the half circle, on
  // either side of it, and the body follows the turn (no drift outward).
  float worst = 0.0f;
  for (int side : {s.FindJoint("LeftFoot"), s.FindJoint("RightFoot")}) {
    std::vector<glm::vec3> ankle;
    for (const BodyPose& b : solved->bodies[0]) ankle.push_back(b.joints[side]);
    const std::vector<glm::vec2> plants = Plants(ankle, 30.0f);
    EXPECT_GE(plants.size(), 7u);
    for (const glm::vec2& p : plants) worst = std::max(worst, std::abs(glm::length(p) - r));
  }
  EXPECT_LT(worst, 0.2f);
}

// ---- the space-time pass (spacetime.h) -----------------------------------------

TEST(SpaceTime, RefusesTermsOutsideTheProblemAndSizesOverTheBound) {
  SpaceTimeProblem p;
  p.frames = 3;
  p.channels = 1;
  p.equalities.push_back({{{3, 0, 1.0f}}, 0.0f});
  auto r = SolveSpaceTime(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "space-time solve: equality 0: a term at frame 3, channel 0 is outside the problem (3 "
            "frames x 1 channels) or not finite");
  p.equalities = {{{}, 0.0f}};
  r = SolveSpaceTime(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "space-time solve: equality 0: has no terms or a value that is not finite");
  p.equalities.clear();
  p.frames = 100001;
  p.channels = 2;
  r = SolveSpaceTime(p);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "space-time solve: 100001 frames x 2 channels is over 200000 unknowns");
}

TEST(SpaceTime, WithoutConstraintsTheMotionIsUnchanged) {
  SpaceTimeProblem p;
  p.frames = 50;
  p.channels = 2;
  p.smoothness = 200.0f;
  // An inequality the unchanged motion already meets changes nothing either.
  p.inequalities.push_back({{{10, 0, 1.0f}, {10, 1, 1.0f}}, 0.05f});
  auto r = SolveSpaceTime(p);
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->displacement.size(), 100u);
  for (float d : r->displacement) EXPECT_EQ(d, 0.0f);
  EXPECT_EQ(r->active, 0);
}

// Three frames, one channel, d1 = v: minimising d0^2 + d1^2 + d2^2 +
// lambda (d0 - 2 d1 + d2)^2 over d0 = d2 = x gives 4x + 8 lambda (x - v) = 0,
// x = 2 lambda v / (1 + 2 lambda): the constraint met exactly, the rest
// moved least.
// Both ways of solving (the Schur complement, the sparse KKT) give it.
TEST(SpaceTime, ADisplacedConstraintIsMetExactlyAndTheRestMovesLeast) {
  for (float lambda : {0.0f, 0.5f, 3.0f})
    for (bool sparse : {false, true}) {
      SpaceTimeProblem p;
      p.sparse_kkt = sparse;
      p.frames = 3;
      p.channels = 1;
      p.smoothness = lambda;
      const float v = 0.1f;
      p.equalities.push_back({{{1, 0, 1.0f}}, v});
      auto r = SolveSpaceTime(p);
      ASSERT_TRUE(r.ok()) << r.message();
      const float x = 2.0f * lambda * v / (1.0f + 2.0f * lambda);
      EXPECT_NEAR(r->displacement[1], v, 1e-6f) << lambda << sparse;
      EXPECT_NEAR(r->displacement[0], x, 1e-6f) << lambda << sparse;
      EXPECT_NEAR(r->displacement[2], x, 1e-6f) << lambda << sparse;
    }
}

// A foot's reach row couples two frames: d(f) - d(f0) <= b. Violated by the
// unchanged motion when b < 0; the least change splits it, d(f) = b / 2,
// d(f0) = -b / 2 (no smoothness), and the row ends active.
TEST(SpaceTime, AViolatedInequalityIsHeldAtItsBoundary) {
  for (bool sparse : {false, true}) {
    SpaceTimeProblem p;
    p.sparse_kkt = sparse;
    p.frames = 4;
    p.channels = 2;
    p.inequalities.push_back({{{3, 1, 1.0f}, {0, 1, -1.0f}}, -0.08f});
    p.inequalities.push_back({{{2, 0, 1.0f}}, 1.0f});  // met throughout
    auto r = SolveSpaceTime(p);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_NEAR(r->displacement[3 * 2 + 1], -0.04f, 1e-6f);
    EXPECT_NEAR(r->displacement[0 * 2 + 1], 0.04f, 1e-6f);
    EXPECT_NEAR(r->displacement[2 * 2 + 0], 0.0f, 1e-6f);
    EXPECT_EQ(r->active, 1);
    EXPECT_LT(r->worst_violation, 1e-6f);
  }
}

// On a long smooth problem with many rows the two ways agree to 1e-6.
TEST(SpaceTime, TheSchurComplementAndTheSparseKktAgree) {
  std::vector<float> result[2];
  for (bool sparse : {false, true}) {
    SpaceTimeProblem p;
    p.frames = 400;
    p.channels = 2;
    p.smoothness = 200.0f;
    p.sparse_kkt = sparse;
    p.equalities.push_back({{{0, 0, 1.0f}}, 0.0f});
    p.equalities.push_back({{{399, 1, 1.0f}}, 0.0f});
    for (int f = 20; f < 380; f += 7)
      p.inequalities.push_back({{{f, 0, 0.6f}, {f, 1, 0.8f}, {f - 5, 0, -0.6f}, {f - 5, 1, -0.8f}},
                                0.02f * std::sin(0.05f * f) - 0.01f});
    auto r = SolveSpaceTime(p);
    ASSERT_TRUE(r.ok()) << r.message();
    EXPECT_LT(r->worst_violation, 1e-6f);
    EXPECT_GT(r->active, 10);
    result[sparse] = r->displacement;
  }
  for (size_t i = 0; i < result[0].size(); ++i) EXPECT_NEAR(result[0][i], result[1][i], 1e-6f) << i;
}

// ---- the limb filter (kalman.h) ---------------------------------------------

// A 1 Hz swing of 0.5 rad (a walking limb) sampled at 30 Hz for 10 s with
// seeded Gaussian jitter of 0.03 rad: the smoother with r = 0.03^2 and q =
// 20 (the swing's peak acceleration is 0.5 (2 pi)^2 = 20 rad/s^2) cuts the
// error by more than 1.7x (white jitter up to 15 Hz, the smoother's corner
// near 2 Hz) and does not lag (a forward filter alone would); with
// the solver's settings (a 7 Hz corner) the clean swing is kept within
// 2 mrad.
TEST(Kalman, TheRtsSmootherReducesTheJitterOfAKnownSignal) {
  constexpr int kFrames = 300;
  constexpr float kFps = 30.0f, kSigma = 0.03f;
  Rng rng(7);
  std::vector<float> truth(kFrames), noisy(kFrames);
  for (int f = 0; f < kFrames; ++f) {
    truth[f] = 0.5f * std::sin(2.0f * std::numbers::pi_v<float> * f / kFps);
    noisy[f] = truth[f] + kSigma * static_cast<float>(rng.Normal());
  }
  auto rms = [&](const std::vector<float>& x) {
    double e = 0.0;
    for (int f = 0; f < kFrames; ++f) e += (x[f] - truth[f]) * (x[f] - truth[f]);
    return std::sqrt(e / kFrames);
  };
  std::vector<float> smoothed = noisy;
  KalmanSettings k;
  k.dt = 1.0f / kFps;
  k.measure_noise = kSigma * kSigma;
  k.accel_noise = 20.0f;
  SmoothConstantVelocity(smoothed, k);
  const double before = rms(noisy), after = rms(smoothed);
  EXPECT_NEAR(before, kSigma, 0.005);
  EXPECT_LT(after, before / 1.7) << before << " -> " << after;  // 0.0303 -> 0.0165
  // No lag: the smoothed peak is where the true one is (within a frame).
  int peak = 0;
  for (int f = 0; f < 30; ++f)
    if (smoothed[f] > smoothed[peak]) peak = f;
  EXPECT_NEAR(peak, 7.5, 1.5);
  std::vector<float> clean = truth;
  KalmanSettings solver;
  solver.dt = 1.0f / kFps;
  SmoothConstantVelocity(clean, solver);
  float worst = 0.0f;
  for (int f = 0; f < kFrames; ++f) worst = std::max(worst, std::abs(clean[f] - truth[f]));
  EXPECT_LT(worst, 0.002f);
}

TEST(Kalman, TooFewValuesOrBadSettingsLeaveTheSeriesAlone) {
  std::vector<float> one{0.3f};
  SmoothConstantVelocity(one, {});
  EXPECT_EQ(one[0], 0.3f);
  std::vector<float> x{0.0f, 1.0f, 0.0f};
  KalmanSettings bad;
  bad.measure_noise = 0.0f;
  SmoothConstantVelocity(x, bad);
  EXPECT_EQ(x, (std::vector<float>{0.0f, 1.0f, 0.0f}));
}

}  // namespace
}  // namespace kinevo::core::direct
