#pragma once

// The crowd in the editor (headless half): plays the project's "crowd"
// document (core/crowd, docs/DIRECTING.md "Crowds") — a flock stepped at a
// fixed 30 Hz while playing, every agent posed through the runtime path —
// and turns the poses into instanced limbs for the viewport (one draw for
// all limbs, one for all heads). The player is view state, not project
// data: the document is the only thing saved, and the player rebuilds from
// it whenever its text changes (an edit, undo, a load).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "core/command/command.h"
#include "core/crowd/crowd_animation.h"
#include "core/crowd/crowd_bake.h"
#include "core/crowd/crowd_document.h"
#include "core/project/project.h"
#include "ui/scene_mesh.h"

namespace kinevo::ui {

// What a panel and a script read about the crowd now.
struct CrowdStats {
  int agents = 0;
  float seconds = 0.0f;       // simulated since the last reset
  float min_distance = 0.0f;  // closest two agents' centres, metres
  float mean_travel = 0.0f;   // mean distance from the spawn place, metres
  float step_ms = 0.0f;       // the last frame's boids steps
  float pose_ms = 0.0f;       // the last frame's posing and instances
};

// A default document for `project`: 1,000 agents of its first character
// that has a walk (a clip named or labelled "walk"), spawned 36 m x 30 m
// and walking an 80 m path; nullopt when no character has one.
std::optional<core::crowd::CrowdSpec> DefaultCrowdSpec(const core::Project& project);

// One undo step adding baked crowd agents as characters
// (core::crowd::AddBaked): "Crowd: bake N agents".
std::unique_ptr<core::Command> BakeCrowdCommand(core::crowd::BakedCrowd baked);

class CrowdPlayer {
 public:
  static constexpr float kStep = 1.0f / 30.0f;  // seconds per boids step

  // Rebuilds when the project's document text differs from the one played
  // (a new document starts paused at its spawn); cheap otherwise.
  void Sync(const core::Project& project);
  // Advances by dt seconds of wall time while playing (whole steps of kStep,
  // at most 4 a frame so a slow frame does not snowball).
  void Advance(float dt);
  // Back to the spawn, paused.
  void Reset();
  void SetPlaying(bool playing) { playing_ = playing && flock_.has_value(); }

  bool playing() const { return playing_; }
  bool has_crowd() const { return flock_.has_value(); }
  // Why the document does not play ("" when it does or there is none).
  const std::string& error() const { return error_; }
  const std::optional<core::crowd::CrowdSpec>& spec() const { return spec_; }
  CrowdStats Stats() const;
  const core::crowd::Flock* flock() const { return flock_ ? &*flock_ : nullptr; }

  // Appends the agents as instanced limbs and heads; `eye` picks a lower
  // detail far away (beyond 35 m only the trunk and legs).
  void AppendTo(SceneGeometry* geometry, glm::vec3 eye);

 private:
  void Build(const core::Project& project);

  std::string text_;  // the document played; "" = none
  bool playing_ = false;
  std::string error_;
  std::optional<core::crowd::CrowdSpec> spec_;
  std::unique_ptr<core::crowd::CrowdBody> body_;
  std::optional<core::crowd::Flock> flock_;
  std::unique_ptr<core::crowd::CrowdAnimation> animation_;
  core::crowd::AgentState initial_;  // as spawned, for Reset
  std::vector<glm::vec3> joints_;
  std::vector<float> limb_radius_;  // per joint: its limb's radius (0: no limb)
  std::vector<uint8_t> limb_far_;   // per joint: drawn at the low detail too
  int head_ = -1;
  bool posed_ = false;  // joints_ hold the current state
  float accumulator_ = 0.0f, seconds_ = 0.0f, step_ms_ = 0.0f, pose_ms_ = 0.0f;
};

}  // namespace kinevo::ui
