// Stage 3 of the pose pipeline, live: each frame the drive point (the pad's
// pen while it is down, the pad's autopilot pen while it draws, or the
// gamepad's left stick) goes through EditorState::pad_drive into
// EditorState::live_drive, which the next EvaluatePoses applies as the
// user's driven DOFs (ui/pad/pad_drive.h; docs/PAD.md, "Driving a
// character"). Headless.
#pragma once

#include <glm/vec2.hpp>

namespace kinevo::ui {

class EditorState;

// The gamepad's drive point moves this fast at full deflection, canvas
// units per second (the hips path: 1.5 m/s, a brisk walk), with a dead zone
// of 0.15 on each stick.
inline constexpr float kStickSpeed = 0.25f;
inline constexpr float kStickDeadZone = 0.15f;

// Call once per frame after the pad ticked. With nothing to drive (target
// none, the character gone) live_drive is cleared; while the point holds
// still the last values stay, so the character stays where it was left.
void UpdateLiveDrive(EditorState& s, float dt);

// Chooses what the drive point moves, on character `character` (one log
// line either way; a refusal names what the rig lacks). Clears live_drive.
bool SetPadDrive(EditorState& s, int target_index, int character);

}  // namespace kinevo::ui
