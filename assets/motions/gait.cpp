#include "assets/motions/gait.h"

#include "assets/motions/clip_builder.h"

namespace kinevo::assets {
namespace {

// The second step: the same pose with the sides exchanged.
RootPose Mirror(RootPose r) {
  r.tx = -r.tx;
  r.ry = -r.ry;
  r.rz = -r.rz;
  return r;
}

}  // namespace

core::Clip MakeGaitClip(const GaitSpec& gait, const core::Skeleton& skeleton,
                        const std::string& character) {
  const BipedRig rig = MakeBipedRig(skeleton);
  ClipBuilder clip(gait.name, character, skeleton, gait.cycle, /*loop=*/true);
  const float step = gait.cycle * 0.5f;
  for (int side = 0; side < 2; ++side) {
    const bool left_leads = side == 0;
    const std::string lead = left_leads ? "l_" : "r_";
    const std::string trail = left_leads ? "r_" : "l_";
    for (const GaitPose& pose : gait.poses) {
      const float t = (side + pose.phase) * step;
      const RootPose root = left_leads ? pose.root : Mirror(pose.root);
      KeyRoot(clip, rig, t, root);
      const LegRig& lead_leg = left_leads ? rig.left : rig.right;
      const LegRig& trail_leg = left_leads ? rig.right : rig.left;
      KeyLeg(clip, rig, lead_leg, t, root, pose.lead);
      KeyLeg(clip, rig, trail_leg, t, root, pose.trail);

      // Arms in opposition: the arm on the lead leg's side swings back while
      // that leg reaches forward. The clavicle follows the swing (protracts
      // as the arm comes forward: ry < 0 on the left, > 0 on the right).
      const float lead_sign = left_leads ? 1.0f : -1.0f;
      clip.Key(lead + "upper_arm.rx", t, pose.arm_swing);
      clip.Key(trail + "upper_arm.rx", t, pose.arm_swing_other);
      clip.KeyIfPresent(lead + "upper_arm.rz", t, lead_sign * gait.arm_abduction);
      clip.KeyIfPresent(trail + "upper_arm.rz", t, -lead_sign * gait.arm_abduction);
      clip.KeyIfPresent(lead + "shoulder.ry", t, lead_sign * 0.15f * pose.arm_swing);
      clip.KeyIfPresent(trail + "shoulder.ry", t, -lead_sign * 0.15f * pose.arm_swing_other);
      clip.KeyIfPresent(lead + "elbow.rx", t, pose.elbow);
      clip.KeyIfPresent(trail + "elbow.rx", t, pose.elbow_other);

      // The torso counter-rotates against the pelvis (the shoulders turn with
      // the arms) and leans against its list; the neck undoes what is left so
      // the head looks ahead.
      const float twist = -gait.counter_twist * root.ry;
      clip.KeyIfPresent("spine.rx", t, gait.spine_lean);
      clip.KeyIfPresent("spine.ry", t, 0.45f * twist);
      clip.KeyIfPresent("spine.rz", t, -0.5f * root.rz);
      clip.KeyIfPresent("chest.rx", t, gait.chest_lean);
      clip.KeyIfPresent("chest.ry", t, 0.55f * twist);
      clip.KeyIfPresent("chest.rz", t, -0.3f * root.rz);
      clip.KeyIfPresent("neck.rx", t, gait.head_pitch);
      clip.KeyIfPresent("neck.ry", t, -(root.ry + twist));
      clip.KeyIfPresent("neck.rz", t, -0.2f * root.rz);
    }
  }
  return clip.Build();
}

}  // namespace kinevo::assets
