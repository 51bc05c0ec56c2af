// A standing vertical jump, 1.3 s: stand, crouch (anticipation: hips down and
// back, torso forward, arms swung back; eased in and out), take-off (the legs
// drive straight onto the toes, arms swing up; the segment accelerates, quad
// in), flight (the root follows a ballistic arc: quad out to the apex, quad in
// from it, timed for g = 9.81 m/s^2 with the speed continuous at take-off), an airborne tuck at the
// apex, the legs reaching down before touch-down on the balls of the feet, absorption (knees and
// hips fold, decelerating, quad out), recovery to standing.
#include <cmath>

#include "assets/motions/clip_builder.h"
#include "assets/motions/foot_placement.h"
#include "assets/motions/motions.h"

namespace kinevo::assets {

core::Clip MakeJump(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name) {
  return MakeJump(skeleton, character, clip_name, JumpVariant{});
}

core::Clip MakeJump(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name, const JumpVariant& variant) {
  const BipedRig rig = MakeBipedRig(skeleton);
  const bool full = rig.root_rotates;  // the humanoid: pelvis, spine, elbows
  ClipBuilder clip(clip_name, character, skeleton, kJumpDuration, /*loop=*/false);
  const FootTarget flat = FootTarget::Flat(rig.left.heel.x);
  using core::EasingFamily;
  using core::EasingMode;
  const Segment ease = Segment::Eased(EasingFamily::kSine, EasingMode::kInOut);
  const Segment push = Segment::Eased(EasingFamily::kQuad, EasingMode::kIn);
  const Segment rise = Segment::Eased(EasingFamily::kQuad, EasingMode::kOut);
  const Segment fall = Segment::Eased(EasingFamily::kQuad, EasingMode::kIn);

  auto arms = [&](float t, float rx, float rz, float elbow, Segment s) {
    clip.Key("l_upper_arm.rx", t, rx, s);
    clip.Key("r_upper_arm.rx", t, rx, s);
    clip.KeyIfPresent("l_upper_arm.rz", t, rz, s);
    clip.KeyIfPresent("r_upper_arm.rz", t, -rz, s);
    clip.KeyIfPresent("l_elbow.rx", t, elbow, s);
    clip.KeyIfPresent("r_elbow.rx", t, elbow, s);
  };
  auto torso = [&](float t, float spine, float neck, Segment s) {
    clip.KeyIfPresent("spine.rx", t, spine, s);
    clip.KeyIfPresent("chest.rx", t, 0.4f * spine, s);
    clip.KeyIfPresent("neck.rx", t, neck, s);
  };
  // Both legs in the air, by the thigh's world angle.
  auto air_legs = [&](float t, float pelvis, float thigh_world, float knee, float ankle,
                      Segment s) {
    for (const char* p : {"l_", "r_"}) {
      const std::string side = p;
      clip.Key(side + "thigh.rx", t, thigh_world - (full ? pelvis : 0.0f), s);
      clip.KeyIfPresent(side + "thigh.rz", t, 0.0f, s);
      clip.Key(side + "knee.rx", t, knee, s);
      clip.Key(side + "ankle.rx", t, ankle, s);
      clip.KeyIfPresent(side + "toe.rx", t, 0.0f, s);
    }
  };

  // Timing from the heights, under gravity. The push from the crouch is a
  // constant acceleration (quad in) over `push_time`, reaching the take-off
  // speed v = 2 d / push_time; from there the root rises as a ballistic body
  // does, decelerating to rest at the apex in v / g (exactly quad out), and
  // falls back from it (quad in) in sqrt(2 h / g). The speed is continuous
  // at take-off.
  constexpr float kGravity = 9.81f;
  const float depth = variant.height_scale;
  const RootPose crouch =
      full ? RootPose{0.0f, -0.27f * depth, -0.11f * depth, 0.42f * depth, 0.0f, 0.0f}
           : RootPose{0.0f, -0.20f * depth, -0.04f * depth, 0.0f, 0.0f, 0.0f};
  const float arm = variant.arm_scale;
  const float crouch_time = 0.25f, takeoff_time = 0.50f;
  const float takeoff_height = 0.05f, touch_height = 0.03f;
  const float takeoff_speed = 2.0f * (takeoff_height - crouch.ty) / (takeoff_time - crouch_time);
  const float apex_height = takeoff_height + takeoff_speed * takeoff_speed / (2.0f * kGravity);
  const float apex_time = takeoff_time + takeoff_speed / kGravity;
  const float touch_time = apex_time + std::sqrt(2.0f * (apex_height - touch_height) / kGravity);
  const float absorb_time = touch_time + 0.13f;

  // Stand.
  const RootPose stand{0.0f, -0.01f, 0.0f, 0.0f, 0.0f, 0.0f};
  KeyLowerBody(clip, rig, 0.0f, stand, flat, flat, ease);
  arms(0.0f, 0.0f, 0.08f, -0.15f, ease);
  torso(0.0f, 0.0f, 0.0f, ease);

  // Crouch.
  KeyLowerBody(clip, rig, crouch_time, crouch, flat, flat, push);
  arms(crouch_time, 0.85f * arm, 0.15f, -0.30f, push);
  torso(crouch_time, 0.12f, -0.35f, push);

  // Take-off: on the toes, legs straight, arms up.
  const RootPose takeoff{0.0f, takeoff_height, -0.02f, full ? 0.08f : 0.0f, 0.0f, 0.0f};
  const FootTarget toes = FootTarget::Ball(rig.left.heel.x, 0.75f);
  KeyLowerBody(clip, rig, takeoff_time, takeoff, toes, toes, rise);
  arms(takeoff_time, -2.40f * arm, 0.20f, -0.25f, {});
  torso(takeoff_time, 0.02f, -0.05f, {});

  // Apex: tucked.
  const RootPose apex{0.0f, apex_height, 0.0f, full ? 0.12f : 0.0f, 0.0f, 0.0f};
  KeyRoot(clip, rig, apex_time, apex, fall);
  air_legs(apex_time, apex.rx, -0.98f * variant.tuck, 1.50f * variant.tuck, 0.35f, {});
  arms(apex_time, -2.20f * arm, 0.20f, -0.40f, {});
  torso(apex_time, 0.15f, -0.10f, {});

  // Reaching down for the ground (legs only: the root stays ballistic).
  air_legs(touch_time - 0.10f, 0.11f, -0.30f, 0.40f, 0.45f, {});

  // Touch-down on the balls of the feet; the segment after it decelerates.
  const RootPose touch{0.0f, touch_height, 0.02f, full ? 0.10f : 0.0f, 0.0f, 0.0f};
  const FootTarget balls = FootTarget::Ball(rig.left.heel.x, 0.45f);
  KeyLowerBody(clip, rig, touch_time, touch, balls, balls, rise);
  arms(touch_time, -1.20f * arm, 0.20f, -0.35f, rise);
  torso(touch_time, 0.05f, -0.05f, rise);

  // Absorb.
  // A lower jump lands slower: the absorption is as much shallower as the crouch.
  const RootPose absorb =
      full ? RootPose{0.0f, -0.22f * depth, -0.08f * depth, 0.35f * depth, 0.0f, 0.0f}
           : RootPose{0.0f, -0.17f * depth, -0.03f * depth, 0.0f, 0.0f, 0.0f};
  KeyLowerBody(clip, rig, absorb_time, absorb, flat, flat, ease);
  arms(absorb_time, -0.50f * arm, 0.15f, -0.50f, ease);
  torso(absorb_time, 0.10f, -0.25f, ease);

  // Recover.
  KeyLowerBody(clip, rig, kJumpDuration, stand, flat, flat);
  arms(kJumpDuration, 0.0f, 0.08f, -0.15f, {});
  torso(kJumpDuration, 0.0f, 0.0f, {});

  // While on the ground the feet stay planted between the key poses: flat in
  // the crouch, rolling onto the balls during the push, rolling back down
  // during the absorption. The root is keyed by now, so IK can follow it.
  const FootTarget rolled_flat = FootTarget::Ball(rig.left.heel.x, 0.0f);
  for (const LegRig* leg : {&rig.left, &rig.right}) {
    PinFoot(clip, rig, *leg, 0.0f, crouch_time, flat, flat, ease);
    PinFoot(clip, rig, *leg, crouch_time, takeoff_time, rolled_flat, toes, push);
    PinFoot(clip, rig, *leg, touch_time, absorb_time, balls, rolled_flat, rise);
    PinFoot(clip, rig, *leg, absorb_time, kJumpDuration, flat, flat, ease);
  }
  return clip.Build();
}

}  // namespace kinevo::assets
