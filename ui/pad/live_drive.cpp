#include "ui/pad/live_drive.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "ui/editor_state.h"

namespace kinevo::ui {

namespace {

float DeadZone(float v) {
  const float a = std::abs(v);
  if (a <= kStickDeadZone) return 0.0f;
  return std::copysign((a - kStickDeadZone) / (1.0f - kStickDeadZone), v);
}

}  // namespace

bool SetPadDrive(EditorState& s, int target_index, int character) {
  const auto targets = PadTargets();
  if (target_index < 0 || target_index >= static_cast<int>(targets.size())) return false;
  const PadTarget target = targets[static_cast<size_t>(target_index)];
  s.live_drive.clear();
  s.drive_started = false;
  s.drive_point = glm::vec2(0.5f);
  const auto& chars = s.project.scene.characters;
  if (target != PadTarget::kNone &&
      (character < 0 || character >= static_cast<int>(chars.size()))) {
    s.LogError("The pad cannot drive a character: the project has none");
    return false;
  }
  if (target == PadTarget::kNone) {
    s.pad_drive = PadDrive();
    s.Log("The pad drives nothing");
    return true;
  }
  const core::Character& c = chars[static_cast<size_t>(character)];
  if (core::Status st = s.pad_drive.SetTarget(target, character, c.skeleton); !st) {
    s.LogError(st.message() + " (character '" + c.name + "')");
    return false;
  }
  // The gamepad's point starts where the character is, so a stick moves it
  // from there rather than jumping it to the canvas's centre.
  if (target == PadTarget::kHips && static_cast<size_t>(character) < s.poses.size()) {
    const std::vector<float>& pose = s.poses[static_cast<size_t>(character)];
    const std::vector<int>& dofs = s.pad_drive.dofs();
    if (dofs.size() >= 2 && static_cast<size_t>(std::max(dofs[0], dofs[1])) < pose.size()) {
      s.drive_point = glm::clamp(
          glm::vec2(pose[static_cast<size_t>(dofs[0])], pose[static_cast<size_t>(dofs[1])]) /
                  PadDrive::kGroundSize +
              glm::vec2(0.5f),
          glm::vec2(0.0f), glm::vec2(1.0f));
    }
  }
  s.Log(std::string("The pad drives ") + c.name + "'s " + PadTargetName(target));
  return true;
}

void UpdateLiveDrive(EditorState& s, float dt) {
  PadDrive& drive = s.pad_drive;
  const int c = drive.character();
  const auto& chars = s.project.scene.characters;
  if (drive.target() == PadTarget::kNone || c < 0 || c >= static_cast<int>(chars.size()) ||
      static_cast<size_t>(c) >= s.poses.size()) {
    s.live_drive.clear();
    return;
  }
  // Where the point is and whether it is live.
  bool moving = false;
  glm::vec2 point = s.drive_point;
  if (s.drive_source == EditorState::DriveSource::kGamepad) {
    const glm::vec2 stick(DeadZone(s.gamepad.left.x), DeadZone(s.gamepad.left.y));
    if (s.gamepad.connected && (stick.x != 0.0f || stick.y != 0.0f)) {
      const float step = std::isfinite(dt) ? std::clamp(dt, 0.0f, 0.25f) : 0.0f;
      point = glm::clamp(point + stick * (kStickSpeed * step), glm::vec2(0.0f), glm::vec2(1.0f));
      moving = true;
    }
  } else {
    const DrawAheadPad& pad = s.pad();
    if (s.pad_open && pad.pen().down) {
      point = pad.pen().pos;
      moving = true;
    } else if (s.pad_open && pad.last_step() == PadStepKind::kAutopilot) {
      point = pad.autopilot_pen();
      moving = true;
    }
  }
  if (!moving && !s.live_drive.empty()) return;  // hold what was driven last
  if (!moving && !s.drive_started) return;       // nothing driven yet: the clip shows
  s.drive_point = glm::clamp(point, glm::vec2(0.0f), glm::vec2(1.0f));
  s.drive_started = true;
  std::vector<DofValue> values;
  const core::Skeleton& skeleton = chars[static_cast<size_t>(c)].skeleton;
  drive.Apply(skeleton, s.poses[static_cast<size_t>(c)], s.drive_point, dt, moving, values);
  s.live_drive.clear();
  for (const auto& [dof, value] : values) s.live_drive[{c, dof}] = value;
}

}  // namespace kinevo::ui
