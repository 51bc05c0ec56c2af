// EditorState::CheckInvariants: what the editor monkey checks after every
// step holds for a fresh state and names each thing that can break.
#include "ui/editor_state.h"

#include <gtest/gtest.h>

#include "core/skeleton/skeleton_builder.h"

namespace kinevo::ui {
namespace {

core::Project ArmProject() {
  core::SkeletonBuilder b;
  b.AddJoint("root", -1, {0, 1, 0}, {1, 0, 0, 0}, core::RotationOrder::kXYZ,
             {core::DofSpec{core::DofKind::kRotateZ, -2.0f, 2.0f, 0.0f}});
  core::Project p;
  p.scene.AddCharacter("arm", b.Build().value());
  core::Clip clip;
  clip.name = "c";
  clip.character = "arm";
  clip.duration = 1.0f;
  clip.GetOrAddChannel("root.rz").curve.InsertKey(core::MakeKey(0.0f, 0.0f));
  p.clips.push_back(std::move(clip));
  return p;
}

TEST(EditorStateInvariants, HoldForAFreshStateAndNameWhatBreaks) {
  EditorState s;
  s.SetProject(ArmProject(), "");
  s.SwitchClip(0);
  ASSERT_TRUE(s.CheckInvariants()) << s.CheckInvariants().message();

  s.current_clip = 4;
  EXPECT_NE(s.CheckInvariants().message().find("current_clip 4 is out of range (1 clips)"),
            std::string::npos);
  s.current_clip = 0;

  s.selection = {0, 3};
  EXPECT_NE(s.CheckInvariants().message().find("selection (character 0, joint 3)"),
            std::string::npos);
  s.selection = {0, 0};
  ASSERT_TRUE(s.CheckInvariants());

  s.selected_keys = {{0, 5}};
  EXPECT_NE(s.CheckInvariants().message().find("not in clip 'c'"), std::string::npos);
  s.selected_keys = {{0, 0}};
  ASSERT_TRUE(s.CheckInvariants());

  s.time = 3.0f;
  EXPECT_NE(s.CheckInvariants().message().find("outside [0"), std::string::npos);
  s.time = 0.5f;

  s.project.clips[0].duration = -1.0f;
  EXPECT_NE(s.CheckInvariants().message().find("does not validate"), std::string::npos);
}

}  // namespace
}  // namespace kinevo::ui
