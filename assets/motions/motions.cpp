#include "assets/motions/motions.h"

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"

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

}  // namespace

std::vector<core::Clip> HumanoidClips() {
  return AllClips(MakeHumanoid(), kHumanoidName, "");
}

std::vector<core::Clip> WalkerClips() {
  return AllClips(MakeWalker(), kWalkerName, "walker_");
}

}  // namespace kinevo::assets
