// Automatic joint mapping (core::AutoMap) of a 100-joint rig onto the
// bundled humanoid: issue 17 asks for <= 1 ms. The rig is Mixamo-named with
// what production rigs carry besides the body: five three-joint fingers per
// hand, twist bones on every limb segment, eyes, a jaw and end joints.
#include <benchmark/benchmark.h>

#include <string>

#include "assets/characters/humanoid.h"
#include "core/io/retarget/rig_map.h"
#include "core/skeleton/skeleton_builder.h"

namespace {

using kinevo::core::DofKind;
using kinevo::core::DofSpec;
using kinevo::core::RotationOrder;

kinevo::core::Skeleton HundredJointRig() {
  kinevo::core::SkeletonBuilder b;
  const glm::quat id(1, 0, 0, 0);
  const std::vector<DofSpec> rot = {{DofKind::kRotateX}, {DofKind::kRotateY}, {DofKind::kRotateZ}};
  std::vector<DofSpec> root = {{DofKind::kTranslateX, -100, 100, 0},
                               {DofKind::kTranslateY, -100, 100, 0},
                               {DofKind::kTranslateZ, -100, 100, 0}};
  root.insert(root.end(), rot.begin(), rot.end());
  const std::string p = "mixamorig:";
  auto add = [&](const std::string& n, int parent, glm::vec3 o) {
    return b.AddJoint(p + n, parent, o, id, RotationOrder::kXYZ, rot);
  };
  const int hips = b.AddJoint(p + "Hips", -1, {0, 1.0f, 0}, id, RotationOrder::kXYZ, root);
  int spine = add("Spine", hips, {0, 0.1f, 0});
  spine = add("Spine1", spine, {0, 0.15f, 0});
  const int chest = add("Spine2", spine, {0, 0.15f, 0});
  const int neck = add("Neck", chest, {0, 0.2f, 0});
  const int head = add("Head", neck, {0, 0.1f, 0});
  add("HeadTop_End", head, {0, 0.16f, 0});
  add("LeftEye", head, {0.03f, 0.08f, 0.08f});
  add("RightEye", head, {-0.03f, 0.08f, 0.08f});
  add("Jaw", head, {0, 0.02f, 0.06f});
  for (const auto& [side, s] : {std::pair<std::string, float>{"Left", 1.0f}, {"Right", -1.0f}}) {
    const int clav = add(side + "Shoulder", chest, {s * 0.03f, 0.18f, 0});
    const int ua = add(side + "Arm", clav, {s * 0.15f, 0, 0});
    add(side + "ArmTwist", ua, {s * 0.14f, 0, 0});
    const int fa = add(side + "ForeArm", ua, {s * 0.28f, 0, 0});
    add(side + "ForeArmTwist", fa, {s * 0.13f, 0, 0});
    const int hand = add(side + "Hand", fa, {s * 0.26f, 0, 0});
    for (const char* f : {"Thumb", "Index", "Middle", "Ring", "Pinky"}) {
      int j = hand;
      for (int k = 1; k <= 3; ++k)
        j = add(side + "Hand" + f + std::to_string(k), j, {s * 0.03f, 0, 0});
    }
    const int th = add(side + "UpLeg", hips, {s * 0.09f, -0.05f, 0});
    add(side + "UpLegTwist", th, {0, -0.2f, 0});
    const int sh = add(side + "Leg", th, {0, -0.44f, 0});
    add(side + "LegTwist", sh, {0, -0.2f, 0});
    const int ft = add(side + "Foot", sh, {0, -0.43f, 0});
    const int toe = add(side + "ToeBase", ft, {0, -0.06f, 0.13f});
    add(side + "Toe_End", toe, {0, 0, 0.07f});
  }
  // Pad with end joints to exactly 100.
  for (int i = b.JointCount(); i < 100; ++i)
    add("Helper_End" + std::to_string(i), head, {0, 0.01f, 0});
  return b.Build().value();
}

void BM_AutoMap100Joints(benchmark::State& state) {
  const kinevo::core::Skeleton rig = HundredJointRig();
  const kinevo::core::Skeleton humanoid = kinevo::assets::MakeHumanoid();
  state.counters["joints"] = rig.JointCount();
  for (auto _ : state) {
    auto map = kinevo::core::AutoMap(rig, humanoid);
    if (!map.ok() || map->entries.size() < 21) state.SkipWithError("the rig did not map");
    benchmark::DoNotOptimize(map);
  }
}
BENCHMARK(BM_AutoMap100Joints)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
