// A straight right punch (a cross), 0.8 s, from a bladed guard (left foot
// forward, fists at the chin): wind-up (the right shoulder and hip turn back,
// the fist pulls in, the body dips), extension (hips, spine and chest whip
// round, the arm shoots straight out at shoulder height, the right heel pivots
// up; the segment eases out cubically so the fist snaps and decelerates),
// a short hold at full reach, recoil (the fist returns along its line), guard.
#include <iterator>

#include "assets/motions/clip_builder.h"
#include "assets/motions/foot_placement.h"
#include "assets/motions/motions.h"

namespace kinevo::assets {

core::Clip MakePunch(const core::Skeleton& skeleton, const std::string& character,
                     const std::string& clip_name) {
  return MakePunch(skeleton, character, clip_name, PunchVariant{});
}

core::Clip MakePunch(const core::Skeleton& skeleton, const std::string& character,
                     const std::string& clip_name, const PunchVariant& variant) {
  const BipedRig rig = MakeBipedRig(skeleton);
  const bool has_elbows = skeleton.FindDof("r_elbow.rx") >= 0;
  ClipBuilder clip(clip_name, character, skeleton, kPunchDuration, /*loop=*/false);
  const Segment snap = Segment::Eased(core::EasingFamily::kCubic, core::EasingMode::kOut);
  const FootTarget front = FootTarget::Flat(0.08f);
  const FootTarget back = FootTarget::Flat(-0.20f);
  // A jab leaves the back heel down; a hook pivots on it as the cross does.
  const bool jab = variant.kind == PunchKind::kJab;
  const bool hook = variant.kind == PunchKind::kHook;
  const FootTarget pivot = FootTarget::Ball(-0.20f, jab ? 0.10f : 0.35f);
  // The body's turn into the punch (hips, spine, chest), as a multiple of the cross's.
  const float turn = jab ? 0.35f : hook ? 1.45f : 1.0f;

  // Right arm: shoulder flexion, abduction, elbow, clavicle; left arm likewise.
  // The walker's arm is one straight bone, so it gets its own angles.
  struct Arms {
    float r_rx, r_rz, r_elbow, r_clavicle, l_rx, l_rz, l_elbow;
  };
  auto key_upper = [&](float t, const Arms& humanoid, float walker_r, float walker_l,
                       float hips_twist, float spine_twist, float chest_twist, Segment s) {
    clip.Key("r_upper_arm.rx", t, has_elbows ? humanoid.r_rx : walker_r, s);
    clip.Key("l_upper_arm.rx", t, has_elbows ? humanoid.l_rx : walker_l, s);
    clip.KeyIfPresent("r_upper_arm.rz", t, humanoid.r_rz, s);
    clip.KeyIfPresent("l_upper_arm.rz", t, humanoid.l_rz, s);
    clip.KeyIfPresent("r_elbow.rx", t, humanoid.r_elbow, s);
    clip.KeyIfPresent("l_elbow.rx", t, humanoid.l_elbow, s);
    clip.KeyIfPresent("r_shoulder.ry", t, humanoid.r_clavicle, s);
    clip.KeyIfPresent("spine.ry", t, spine_twist, s);
    clip.KeyIfPresent("chest.ry", t, chest_twist, s);
    // The head keeps facing the opponent.
    clip.KeyIfPresent("neck.ry", t, -(hips_twist + spine_twist + chest_twist), s);
    clip.KeyIfPresent("spine.rx", t, 0.05f, s);
  };

  // Guard.
  const RootPose guard{0.0f, -0.05f, 0.0f, 0.05f, -0.12f, 0.0f};
  const Arms guard_arms{-0.45f, -0.30f, -2.20f, 0.0f, -0.55f, 0.25f, -2.10f};
  KeyLowerBody(clip, rig, 0.0f, guard, front, back);
  key_upper(0.0f, guard_arms, -0.50f, -0.50f, guard.ry, 0.0f, -0.05f, {});

  // Wind-up; the segment leaving it is the snap of the extension.
  const RootPose windup{0.0f, -0.07f, -0.01f, 0.06f, jab ? -0.14f : -0.20f, 0.0f};
  KeyLowerBody(clip, rig, 0.22f, windup, front, back, snap);
  key_upper(0.22f, {-0.30f, -0.25f, -2.30f, -0.15f, -0.55f, 0.25f, -2.10f}, 0.50f, -0.55f,
            windup.ry, jab ? -0.02f : -0.05f, jab ? -0.07f : -0.12f, snap);

  // Extension: full reach.
  // The cross reaches straight out; the jab a little short of it; the hook
  // comes round with the upper arm raised sideways and the elbow bent.
  const RootPose reach{0.0f, -0.05f, 0.04f, 0.05f, 0.12f * turn, 0.0f};
  const Arms cross_reach{-1.50f, -0.45f, -0.05f, 0.25f, -0.45f, 0.30f, -2.30f};
  const Arms jab_reach{-1.45f, -0.35f, -0.25f, 0.12f, -0.50f, 0.28f, -2.20f};
  const Arms hook_reach{-0.95f, -1.25f, -1.55f, 0.30f, -0.45f, 0.30f, -2.30f};
  KeyLowerBody(clip, rig, 0.34f, reach, front, pivot);
  key_upper(0.34f,
            jab    ? jab_reach
            : hook ? hook_reach
                   : cross_reach,
            hook ? -1.20f : -1.57f, 0.30f, reach.ry, 0.15f * turn, 0.25f * turn, {});

  // Hold, just starting to come back.
  const RootPose hold{0.0f, -0.05f, 0.035f, 0.05f, 0.11f * turn, 0.0f};
  const Arms cross_hold{-1.42f, -0.42f, -0.25f, 0.22f, -0.45f, 0.30f, -2.30f};
  const Arms jab_hold{-1.35f, -0.33f, -0.45f, 0.10f, -0.50f, 0.28f, -2.20f};
  const Arms hook_hold{-0.90f, -1.15f, -1.65f, 0.27f, -0.45f, 0.30f, -2.30f};
  KeyLowerBody(clip, rig, 0.46f, hold, front, pivot);
  key_upper(0.46f,
            jab    ? jab_hold
            : hook ? hook_hold
                   : cross_hold,
            hook ? -1.10f : -1.45f, 0.25f, hold.ry, 0.14f * turn, 0.22f * turn, {});

  // Recoil to the chin.
  const RootPose recoil{0.0f, -0.055f, 0.01f, 0.05f, -0.08f, 0.0f};
  KeyLowerBody(clip, rig, 0.62f, recoil, front, back);
  key_upper(0.62f, {-0.50f, -0.30f, -2.10f, 0.0f, -0.55f, 0.25f, -2.10f}, -0.45f, -0.50f, recoil.ry,
            0.0f, -0.02f, {});

  // Guard again.
  KeyLowerBody(clip, rig, kPunchDuration, guard, front, back);
  key_upper(kPunchDuration, guard_arms, -0.50f, -0.50f, guard.ry, 0.0f, -0.05f, {});

  // The feet stay planted while the hips turn: the front foot throughout, the
  // back foot pivoting onto its ball with the extension and back down.
  const float keys[] = {0.0f, 0.22f, 0.34f, 0.46f, 0.62f, kPunchDuration};
  for (size_t i = 0; i + 1 < std::size(keys); ++i) {
    PinFoot(clip, rig, rig.left, keys[i], keys[i + 1], front, front);
  }
  const FootTarget back_rolled = FootTarget::Ball(-0.20f, 0.0f);
  PinFoot(clip, rig, rig.right, 0.0f, 0.22f, back, back);
  PinFoot(clip, rig, rig.right, 0.22f, 0.34f, back_rolled, pivot, snap);
  PinFoot(clip, rig, rig.right, 0.34f, 0.46f, pivot, pivot);
  PinFoot(clip, rig, rig.right, 0.46f, 0.62f, pivot, back_rolled);
  PinFoot(clip, rig, rig.right, 0.62f, kPunchDuration, back, back);
  return variant.left ? MirrorClip(clip.Build()) : clip.Build();
}

}  // namespace kinevo::assets
