#include "assets/motions/motions.h"

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"

#include <string_view>

namespace kinevo::assets {
namespace {

std::vector<core::Clip> AllClips(const core::Skeleton& skeleton, const std::string& character,
                                 const std::string& prefix) {
  return {MakeWalk(skeleton, character, prefix + "walk"),
          MakeRun(skeleton, character, prefix + "run"),
          MakeKick(skeleton, character, prefix + "kick"),
          MakePunch(skeleton, character, prefix + "punch"),
          MakeJump(skeleton, character, prefix + "jump")};
}

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

}  // namespace

core::Clip MirrorClip(const core::Clip& clip) {
  core::Clip mirrored = clip;
  for (core::Channel& channel : mirrored.channels) {
    if (channel.kind != core::ChannelKind::kDof) continue;
    std::string& target = channel.target;
    if (target.starts_with("l_")) {
      target[0] = 'r';
    } else if (target.starts_with("r_")) {
      target[0] = 'l';
    }
    if (EndsWith(target, ".ry") || EndsWith(target, ".rz") || EndsWith(target, ".tx")) {
      std::vector<core::Key> keys = channel.curve.keys();
      for (core::Key& key : keys) {
        key.value = -key.value;
        key.left_handle.y = -key.left_handle.y;
        key.right_handle.y = -key.right_handle.y;
      }
      const core::Extrapolation extrapolation = channel.curve.extrapolation();
      channel.curve = core::Curve(std::move(keys));
      channel.curve.set_extrapolation(extrapolation);
    }
  }
  return mirrored;
}

std::vector<core::Clip> HumanoidVariantClips() {
  const core::Skeleton skeleton = MakeHumanoid();
  const std::string c = kHumanoidName;
  // Each variant changes what a classifier sees in its features: the gait's
  // tempo and reach, a kick's height or side, a punch's arm path, a jump's
  // depth and tuck.
  return {
      MakeWalk(skeleton, c, "walk_long_stride", {1.1f, 1.15f, 1.3f}),
      MakeWalk(skeleton, c, "walk_short_quick", {0.85f, 0.75f, 0.6f}),
      MakeRun(skeleton, c, "run_jog", {1.2f, 0.7f, 0.7f}),
      MakeRun(skeleton, c, "run_sprint", {0.8f, 1.05f, 1.3f}),
      MakeKick(skeleton, c, "kick_low", {-0.75f, 0.7f, false}),
      MakeKick(skeleton, c, "kick_high", {0.30f, 1.0f, false}),
      MakeKick(skeleton, c, "kick_left", {-0.30f, 0.85f, true}),
      MakePunch(skeleton, c, "punch_jab_left", {PunchKind::kJab, true}),
      MakePunch(skeleton, c, "punch_hook", {PunchKind::kHook, false}),
      MakePunch(skeleton, c, "punch_hook_left", {PunchKind::kHook, true}),
      MakeJump(skeleton, c, "jump_hop", {0.45f, 0.5f, 0.5f}),
      MakeJump(skeleton, c, "jump_tuck", {1.0f, 1.4f, 0.8f}),
  };
}

std::vector<core::Clip> HumanoidClips() {
  return AllClips(MakeHumanoid(), kHumanoidName, "");
}

std::vector<core::Clip> WalkerClips() {
  return AllClips(MakeWalker(), kWalkerName, "walker_");
}

}  // namespace kinevo::assets
