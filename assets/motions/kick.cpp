// A front kick with the right leg, 1.2 s: ready, anticipation (weight onto the
// left foot, the right foot drawn back onto its ball, guard up), chamber (knee
// high and folded), strike (the knee snaps straight, toes pointed, the body
// leans back against it), follow-through (the leg carries higher), re-chamber
// (recoil), plant (the foot comes down where it started, the knees absorb),
// settle.
#include <iterator>

#include "assets/motions/clip_builder.h"
#include "assets/motions/foot_placement.h"
#include "assets/motions/motions.h"

namespace kinevo::assets {
namespace {

struct Arms {
  float l_rx, l_rz, l_elbow, r_rx, r_rz, r_elbow;
};

void KeyArms(ClipBuilder& clip, float t, const Arms& a, Segment s = {}) {
  clip.Key("l_upper_arm.rx", t, a.l_rx, s);
  clip.Key("r_upper_arm.rx", t, a.r_rx, s);
  clip.KeyIfPresent("l_upper_arm.rz", t, a.l_rz, s);
  clip.KeyIfPresent("r_upper_arm.rz", t, a.r_rz, s);
  clip.KeyIfPresent("l_elbow.rx", t, a.l_elbow, s);
  clip.KeyIfPresent("r_elbow.rx", t, a.r_elbow, s);
}

void KeyTorso(ClipBuilder& clip, float t, float spine_rx, float chest_rx, float neck_rx,
              Segment s = {}) {
  clip.KeyIfPresent("spine.rx", t, spine_rx, s);
  clip.KeyIfPresent("chest.rx", t, chest_rx, s);
  clip.KeyIfPresent("neck.rx", t, neck_rx, s);
}

}  // namespace

core::Clip MakeKick(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name) {
  return MakeKick(skeleton, character, clip_name, KickVariant{});
}

core::Clip MakeKick(const core::Skeleton& skeleton, const std::string& character,
                    const std::string& clip_name, const KickVariant& variant) {
  const BipedRig rig = MakeBipedRig(skeleton);
  ClipBuilder clip(clip_name, character, skeleton, kKickDuration, /*loop=*/false);
  const FootTarget planted = FootTarget::Flat(rig.left.heel.x);  // the rest stance
  const Segment snap = Segment::Eased(core::EasingFamily::kCubic, core::EasingMode::kOut);

  // The kicking leg in the air, by its thigh's angle in the world (the pelvis
  // may tilt under it), knee, ankle and toe.
  auto kick_leg = [&](float t, const RootPose& root, float thigh_world, float knee, float ankle,
                      float toe, Segment s = {}) {
    const float pelvis = rig.root_rotates ? root.rx : 0.0f;
    clip.Key("r_thigh.rx", t, thigh_world - pelvis, s);
    clip.KeyIfPresent("r_thigh.rz", t, 0.0f, s);
    clip.Key("r_knee.rx", t, knee, s);
    clip.Key("r_ankle.rx", t, ankle, s);
    clip.KeyIfPresent("r_toe.rx", t, toe, s);
  };
  auto support = [&](float t, const RootPose& root, Segment s = {}) {
    KeyRoot(clip, rig, t, root, s);
    KeyLeg(clip, rig, rig.left, t, root, planted, s);
  };

  // Ready.
  const RootPose ready{0.0f, -0.02f, 0.0f, 0.0f, 0.0f, 0.0f};
  KeyLowerBody(clip, rig, 0.0f, ready, planted, planted);
  KeyArms(clip, 0.0f, {-0.05f, 0.12f, -0.35f, -0.05f, -0.12f, -0.35f});
  KeyTorso(clip, 0.0f, 0.0f, 0.0f, 0.0f);

  // Anticipation: sink onto the left leg, draw the right foot back.
  const RootPose coil{0.06f, -0.08f, 0.0f, 0.12f, -0.10f, 0.0f};
  KeyLowerBody(clip, rig, 0.30f, coil, planted, FootTarget::Ball(-0.20f, 0.45f));
  KeyArms(clip, 0.30f, {-0.50f, 0.30f, -1.70f, -0.40f, -0.30f, -1.70f});
  KeyTorso(clip, 0.30f, 0.10f, 0.05f, -0.10f);

  // Chamber: the knee comes up folded. The segment leaving it snaps.
  const RootPose chamber{0.07f, -0.05f, 0.0f, -0.05f, 0.05f, 0.0f};
  support(0.48f, chamber, snap);
  kick_leg(0.48f, chamber, -1.50f - 0.5f * variant.height, 2.00f * variant.chamber, 0.30f, 0.20f,
           snap);
  KeyArms(clip, 0.48f, {-0.70f, 0.45f, -1.20f, 0.20f, -0.35f, -1.30f}, snap);
  KeyTorso(clip, 0.48f, -0.05f, 0.0f, 0.05f, snap);

  // Strike: the leg straight out above the hips, toes pointed; the arms
  // counter-balance (left forward, right back).
  const RootPose strike{0.07f, -0.03f, 0.0f, -0.28f, 0.12f, 0.0f};
  const float strike_thigh = (rig.root_rotates ? -1.83f : -1.75f) - variant.height;
  support(0.60f, strike);
  kick_leg(0.60f, strike, strike_thigh, 0.05f, 0.75f, 0.30f);
  KeyArms(clip, 0.60f, {-0.90f, 0.60f, -0.90f, 0.60f, -0.50f, -0.70f});
  KeyTorso(clip, 0.60f, -0.10f, -0.05f, 0.25f);

  // Follow-through: momentum carries the leg a little higher.
  const RootPose follow{0.07f, -0.04f, 0.0f, -0.30f, 0.15f, 0.0f};
  support(0.70f, follow);
  kick_leg(0.70f, follow, strike_thigh - 0.12f, 0.20f, 0.70f, 0.25f);
  KeyArms(clip, 0.70f, {-0.95f, 0.62f, -0.85f, 0.65f, -0.52f, -0.70f});
  KeyTorso(clip, 0.70f, -0.12f, -0.05f, 0.28f);

  // Re-chamber: the knee folds back, the body comes upright.
  const RootPose recoil{0.065f, -0.05f, 0.0f, -0.08f, 0.05f, 0.0f};
  support(0.86f, recoil);
  kick_leg(0.86f, recoil, -1.25f - 0.5f * variant.height, 1.80f * variant.chamber, 0.35f, 0.10f);
  KeyArms(clip, 0.86f, {-0.55f, 0.35f, -1.50f, -0.20f, -0.30f, -1.50f});
  KeyTorso(clip, 0.86f, 0.0f, 0.0f, 0.05f);

  // Plant: the right foot lands back in place, both knees take the weight.
  const RootPose plant{0.02f, -0.06f, 0.0f, 0.05f, 0.0f, 0.0f};
  KeyLowerBody(clip, rig, 1.02f, plant, planted, planted);
  KeyArms(clip, 1.02f, {-0.20f, 0.15f, -0.80f, -0.20f, -0.15f, -0.80f});
  KeyTorso(clip, 1.02f, 0.05f, 0.0f, 0.0f);

  // Settle back to ready.
  KeyLowerBody(clip, rig, kKickDuration, ready, planted, planted);
  KeyArms(clip, kKickDuration, {-0.05f, 0.12f, -0.35f, -0.05f, -0.12f, -0.35f});
  KeyTorso(clip, kKickDuration, 0.0f, 0.0f, 0.0f);

  // Breakdowns, now that the root is keyed: the right foot lifts clear as it
  // is drawn back and as it comes down to plant; the support foot stays
  // planted between every pair of key poses; the right foot too once down.
  KeyLeg(clip, rig, rig.right, 0.15f, RootAt(clip, rig, 0.15f),
         FootTarget::Air(-0.10f, 0.13f, 0.2f));
  KeyLeg(clip, rig, rig.right, 0.95f, RootAt(clip, rig, 0.95f),
         FootTarget::Air(0.02f, 0.16f, 0.0f));
  const float keys[] = {0.0f, 0.30f, 0.48f, 0.60f, 0.70f, 0.86f, 1.02f, kKickDuration};
  for (size_t i = 0; i + 1 < std::size(keys); ++i) {
    PinFoot(clip, rig, rig.left, keys[i], keys[i + 1], planted, planted);
  }
  PinFoot(clip, rig, rig.right, 1.02f, kKickDuration, planted, planted);
  return variant.left ? MirrorClip(clip.Build()) : clip.Build();
}

}  // namespace kinevo::assets
