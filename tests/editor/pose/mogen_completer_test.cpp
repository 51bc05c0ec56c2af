// The MoGen completer in the pose pipeline's stage 4 (ui/pose/mogen_completer.h):
// released DOFs follow the learned motion, the others are left alone, and the
// result depends only on the memory, the history and the inputs.
#include "ui/pose/mogen_completer.h"

#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::ui {
namespace {

using Mask = std::vector<uint8_t>;

// root (tx, rz) and elbow (ry, rz).
core::Skeleton Arm() {
  core::SkeletonBuilder sk;
  const int root = sk.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
                               {core::DofSpec{core::DofKind::kTranslateX, -50.0f, 50.0f, 0.0f},
                                core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  sk.AddJoint("elbow", root, {1, 0, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
              {core::DofSpec{core::DofKind::kRotateY, -3.0f, 3.0f, 0.0f},
               core::DofSpec{core::DofKind::kRotateZ, -3.0f, 3.0f, 0.0f}});
  return sk.Build().value();
}

// A swing of period 24 steps: the root walks along x, rz and the elbow swing.
std::vector<float> Swing(int t) {
  const double x = 2.0 * 3.14159265358979 * t / 24.0;
  return {0.02f * static_cast<float>(t), static_cast<float>(0.5 * std::sin(x)),
          static_cast<float>(0.8 * std::sin(x + 1.0) + 0.2 * std::sin(2 * x)),
          static_cast<float>(0.3 * std::cos(x))};
}

std::shared_ptr<learn::mogen::Generator> Trained(const core::Skeleton& arm, int steps) {
  const learn::mogen::PoseChannels layout = learn::mogen::ChannelsFor(arm);
  auto g =
      std::make_shared<learn::mogen::Generator>(layout.channels, learn::mogen::GeneratorSettings{});
  std::vector<float> before;
  for (int t = 0; t < steps; ++t) {
    std::vector<float> pose = Swing(t);
    std::vector<float> dim = pose;
    dim[0] = before.empty() ? 0.0f : pose[0] - before[0];  // root.tx per step
    g->Observe(dim, std::vector<uint8_t>(4, 1));
    g->Step();
    before = pose;
  }
  return g;
}

TEST(MogenCompleter, ReleasedDofsFollowTheLearnedMotion) {
  const core::Skeleton arm = Arm();
  MogenCompleter completer(Trained(arm, 240), arm);
  const std::vector<uint8_t> released{0, 0, 1, 1};  // the elbow is let go
  const std::vector<uint8_t> driven{1, 1, 0, 0};
  double worst = 0.0, hold_worst = 0.0;
  for (int t = 250; t < 274; ++t) {
    std::vector<PoseStep> history;
    for (int k = t - 8; k < t; ++k) history.push_back({k / 30.0, Swing(k), {1, 1, 0, 0}});
    std::vector<float> pose = Swing(t);
    pose[2] = pose[3] = 9.0f;  // what stages 1-3 left there: to be replaced
    completer.Complete(history, driven, released, t / 30.0, pose);
    const std::vector<float> truth = Swing(t);
    EXPECT_EQ(pose[0], truth[0]);  // not released: untouched
    EXPECT_EQ(pose[1], truth[1]);
    for (int d = 2; d < 4; ++d) {
      worst = std::max(worst, static_cast<double>(std::fabs(pose[d] - truth[d])));
      hold_worst = std::max(hold_worst, static_cast<double>(std::fabs(Swing(t - 1)[d] - truth[d])));
    }
  }
  EXPECT_LT(worst, 0.05);
  EXPECT_GT(hold_worst, 0.15);  // holding would be visibly off
}

TEST(MogenCompleter, ReleasedRootTranslationContinuesItsVelocity) {
  const core::Skeleton arm = Arm();
  MogenCompleter completer(Trained(arm, 240), arm);
  std::vector<PoseStep> history;
  for (int k = 242; k < 250; ++k) history.push_back({k / 30.0, Swing(k), {0, 1, 1, 1}});
  std::vector<float> pose = Swing(250);
  pose[0] = 0.0f;
  completer.Complete(history, Mask{0, 1, 1, 1}, Mask{1, 0, 0, 0}, 250 / 30.0, pose);
  EXPECT_NEAR(pose[0], Swing(250)[0], 1e-3);  // 0.02 m a step on from the last one
}

TEST(MogenCompleter, SameCallsSamePoseAndNoHistoryLeavesThePose) {
  const core::Skeleton arm = Arm();
  MogenCompleter completer(Trained(arm, 120), arm);
  std::vector<PoseStep> history;
  for (int k = 112; k < 120; ++k) history.push_back({k / 30.0, Swing(k), {1, 1, 0, 0}});
  std::vector<float> a = Swing(120), b = Swing(120);
  completer.Complete(history, Mask{1, 1, 0, 0}, Mask{0, 0, 1, 1}, 4.0, a);
  completer.Complete(history, Mask{1, 1, 0, 0}, Mask{0, 0, 1, 1}, 4.0, b);
  EXPECT_EQ(a, b);
  std::vector<float> c = Swing(3);
  completer.Complete(std::span<const PoseStep>(), Mask{1, 1, 0, 0}, Mask{0, 0, 1, 1}, 0.1, c);
  EXPECT_EQ(c, Swing(3));
}

}  // namespace
}  // namespace kinevo::ui
