// Walk and run cycles: the gait tables (gait.h) for both characters.
#include "assets/motions/gait.h"
#include "assets/motions/motions.h"

namespace kinevo::assets {
namespace {

using F = FootTarget;

// A variant's arm swing and the reach of the feet in the air (the planted
// feet follow the stance positions, already scaled); 1 leaves the values exact.
void ApplyVariant(GaitSpec& g, const GaitVariant& v) {
  for (GaitPose& p : g.poses) {
    p.arm_swing *= v.arm_scale;
    p.arm_swing_other *= v.arm_scale;
    for (FootTarget* foot : {&p.lead, &p.trail}) {
      if (foot->contact == FootTarget::Contact::kAir) foot->z *= v.stride_scale;
    }
  }
}

// Walk: four poses per step. The left foot strikes at 0.27 m ahead (heel
// first, toes up 17 degrees); the ground then carries it back at kWalkSpeed:
// flat at "down", under the hips at "passing", heel peeling off at "up",
// rolling on the ball when the right heel strikes, pushing off a pose later,
// then swinging through (passing high enough to clear the toes) and reaching
// forward for the next strike. The hips are lowest at "down" (the leg takes
// the weight) and highest at "up": twice per cycle. The pelvis turns the
// reaching leg forward, lists toward the swing side, sways over the stance foot.
GaitSpec WalkSpec(const GaitVariant& v) {
  const float cycle = kWalkCycle * v.cycle_scale;
  const float step_length = kWalkSpeed * kWalkCycle * 0.5f * v.stride_scale;
  const float carry = step_length / 4.0f;       // ground travel between two poses
  const float strike = 0.27f * v.stride_scale;  // heel z at contact
  auto stance = [&](int pose) { return strike - carry * pose; };
  GaitSpec g;
  g.name = "walk";
  g.cycle = cycle;
  g.arm_abduction = 0.1f;
  g.spine_lean = -0.02f;
  g.chest_lean = 0.0f;
  g.head_pitch = -0.03f;
  // clang-format off
  // Columns: phase of the step; lead foot (the left in the first step);
  // trail foot; root {tx, ty, tz, rx, ry, rz}; upper_arm.rx of the lead side
  // and of the trail side (> 0: back); elbow.rx of the lead and trail side.
  g.poses = {
    {0.00f, F::Heel(stance(0), -0.30f), F::Ball(stance(4), 0.45f),    {0.000f, -0.045f, 0.0f, 0.05f, -0.070f, 0.00f},  0.22f, -0.32f, -0.25f, -0.60f},  // contact
    {0.25f, F::Flat(stance(1)),         F::Ball(stance(5), 0.85f),    {0.012f, -0.058f, 0.0f, 0.06f, -0.045f, 0.05f},  0.28f, -0.36f, -0.22f, -0.62f},  // down
    {0.50f, F::Flat(stance(2)),         F::Air(-0.05f, 0.16f, 0.15f), {0.020f, -0.020f, 0.0f, 0.05f,  0.000f, 0.03f},  0.08f, -0.10f, -0.30f, -0.45f},  // passing
    {0.75f, F::Ball(stance(3), 0.08f),  F::Air(0.24f, 0.13f, -0.20f), {0.012f, -0.008f, 0.0f, 0.04f,  0.045f, 0.01f}, -0.18f,  0.12f, -0.45f, -0.30f},  // up
  };
  // clang-format on
  ApplyVariant(g, v);
  return g;
}

// Run: five poses per step and a breakdown, a third of the cycle on each foot
// and a flight between. Contact on the heel-midfoot just ahead of the hips,
// "down" with the knee bent 50 degrees and the hips lowest, "passing" as the
// heel peels off, a breakdown keeping the rolling foot on the ground, push-off
// on the ball, then flight with the hips highest; the free leg folds
// its heel up under the hips and reaches forward. The body leans forward, the
// elbows hold 90 degrees and the arms pump against the thighs: an arm is
// furthest back as its leg reaches for contact, furthest forward as that leg
// pushes off behind.
GaitSpec RunSpec(const GaitVariant& v) {
  const float strike = 0.22f * v.stride_scale;
  const float step = kRunCycle * 0.5f;
  auto stance = [&](float phase) { return strike - kRunSpeed * step * v.stride_scale * phase; };
  GaitSpec g;
  g.name = "run";
  g.cycle = kRunCycle * v.cycle_scale;
  g.arm_abduction = 0.15f;
  g.spine_lean = 0.04f;
  g.chest_lean = 0.02f;
  g.head_pitch = -0.15f;
  // The swinging leg's foot follows the shin (Swing keys the ankle DOF);
  // only just before contact is its pitch in the world what matters.
  // clang-format off
  // Columns as in the walk.
  g.poses = {
    {0.00f, F::Heel(stance(0.00f), -0.12f), F::Swing(-0.45f, 0.40f, 0.20f),  {0.000f, -0.050f, 0.0f, 0.120f, -0.10f, 0.00f},  0.50f, -0.50f, -1.35f, -1.75f},  // contact
    {0.18f, F::Flat(stance(0.18f)),         F::Swing(-0.25f, 0.52f, 0.10f),  {0.010f, -0.085f, 0.0f, 0.140f, -0.06f, 0.04f},  0.30f, -0.20f, -1.40f, -1.60f},  // down
    {0.40f, F::Ball(stance(0.40f), 0.15f),  F::Swing(0.05f, 0.46f, -0.05f),  {0.012f, -0.070f, 0.0f, 0.120f,  0.00f, 0.02f}, -0.10f,  0.15f, -1.55f, -1.45f},  // passing
    {0.55f, F::Ball(stance(0.55f), 0.45f),  F::Swing(0.19f, 0.40f, -0.10f),  {0.009f, -0.050f, 0.0f, 0.115f,  0.03f, 0.01f}, -0.33f,  0.33f, -1.65f, -1.40f},  // breakdown
    {0.68f, F::Ball(stance(0.68f), 0.75f),  F::Swing(0.33f, 0.30f, -0.15f),  {0.005f, -0.030f, 0.0f, 0.110f,  0.06f, 0.00f}, -0.55f,  0.50f, -1.75f, -1.35f},  // push-off
    {0.86f, F::Air(-0.52f, 0.26f, 0.95f),   F::Air(0.30f, 0.15f, -0.15f),    {0.000f, -0.020f, 0.0f, 0.110f,  0.09f, 0.00f}, -0.65f,  0.60f, -1.80f, -1.32f},  // flight
  };
  // clang-format on
  ApplyVariant(g, v);
  return g;
}

}  // namespace

core::Clip MakeWalk(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name) {
  return MakeWalk(skeleton, character, clip_name, GaitVariant{});
}

core::Clip MakeRun(const core::Skeleton& skeleton, const std::string& character,
                   const std::string& clip_name) {
  return MakeRun(skeleton, character, clip_name, GaitVariant{});
}

core::Clip MakeWalk(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name, const GaitVariant& variant) {
  GaitSpec spec = WalkSpec(variant);
  spec.name = clip_name;
  return MakeGaitClip(spec, skeleton, character);
}

core::Clip MakeRun(const core::Skeleton& skeleton, const std::string& character,
                   const std::string& clip_name, const GaitVariant& variant) {
  GaitSpec spec = RunSpec(variant);
  spec.name = clip_name;
  return MakeGaitClip(spec, skeleton, character);
}

}  // namespace kinevo::assets
