// Solving a directed scene (paper 002's four layers end to end): plan the
// roots with the collaboration layer (planner.h), fit each character's gait
// cycle to its planned trajectory with the motion overlays of its modes
// (gait_fit.h), plant the feet by IK during stance, then check the result
// frame by frame for interpenetration and measure the foot slide. The output
// is ordinary clips, one per character, applied to a project as one undo
// step by SolveCommand.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/command/command.h"
#include "core/direct/collision.h"
#include "core/direct/direct_scene.h"
#include "core/direct/kalman.h"
#include "core/direct/planner.h"
#include "core/project/project.h"

namespace kinevo::core::direct {

struct SolveOptions {
  float frame_rate = 30.0f;  // of the plan and of the output clips
  float horizon = 3.0f;      // collision prediction, seconds ahead
  float time_limit = 600.0f;
  // The space-time pass after the gait fit (spacetime.h, DIRECTING.md
  // "Solving: space-time"): the root's ground displacement that keeps each
  // stance foot within its leg's reach and the bodies apart, changed least.
  bool spacetime = true;
  float smoothness = 200.0f;    // lambda, against the change's second difference
  float reach_margin = 0.998f;  // a stance foot kept within this share of its leg's length
  float keep_out = 0.01f;       // metres of clearance asked between bodies that touched
  int keep_out_rounds = 4;      // re-solves of the characters still touching
  // The Kalman RTS smoother on every limb DOF (below the root) after the
  // space-time pass and before the feet are planted; off when `filter_limbs`
  // is false. Its dt is set from frame_rate.
  bool filter_limbs = true;
  KalmanSettings limb_filter;
};

// A stretch of the path walked in one mode.
struct ModeSpan {
  Mode mode = Mode::kWalk;
  Input cause = Input::kClear;
  float t0 = 0.0f, t1 = 0.0f;  // seconds
  float s0 = 0.0f, s1 = 0.0f;  // metres along the path
};

struct CharacterReport {
  std::string character;
  std::string clip;  // the output clip's name
  float path_length = 0.0f;
  float arrival = -1.0f;  // seconds, -1 when it did not reach its end
  std::vector<ModeSpan> modes;
  int collisions_found = 0;    // predicted collisions this character was in
  int collisions_avoided = 0;  // of those, how many never became a contact
  int yielded = 0;             // how many of them it avoided itself
  // Horizontal drift of an ankle from where it was planted, over every
  // stance frame (the gait's planted phases; both feet while standing).
  float foot_slide_max = 0.0f;  // metres
  float foot_slide_mean = 0.0f;
  int stance_frames = 0;
  int ik_unreached = 0;  // stance frames whose leg could not reach the plant
  // The space-time pass: constraints it held (reach and keep-out rows active
  // at the end) and the largest ground displacement of the root it made.
  int spacetime_active = 0;
  float root_shift_max = 0.0f;  // metres
};

struct SolveReport {
  std::vector<CharacterReport> characters;
  std::vector<CollisionEvent> collisions;
  std::vector<ResourceUse> resources;
  // Frames in which two characters' bodies overlap (handshake partners
  // shaking hands excepted), and the smallest gap seen between bodies whose
  // roots were within d_max (metres; +inf when none came that close).
  int interpenetrating_frames = 0;
  float min_gap = 0.0f;
  float duration = 0.0f;  // seconds solved
  int frames = 0;         // frames solved (duration x rate + 1)

  // What `kinevo-cli direct` prints: per character the modes chosen,
  // collisions found and avoided, and foot slide.
  std::string Text(const DirectScene& scene) const;
};

struct SolveResult {
  std::vector<Clip> clips;  // one per directed character, in scene order
  SolveReport report;
  // How many characters this solve fitted (cycle extension, overlays, feet)
  // and how many it took unchanged from a SolveCache; fitted + reused = the
  // directed characters.
  int fitted = 0;
  int reused = 0;
  Plan plan;
  // World joint positions per character per frame (for tests and overlays).
  std::vector<std::vector<BodyPose>> bodies;
  std::vector<BodyShape> shapes;
};

// What the last solve fitted per character, so that solving again after an
// edit fits only the characters whose inputs changed ("changing a path or a
// prop and solving again updates only what changed", issue 15).
//
// The collaboration layer (PlanScene) couples every character: a moved path
// can change anyone's avoidance, resource queue or handshake, so the plan is
// always made whole. What is cached is the per-character work that follows
// it: the gait fit (cycle extension, mode overlays) and the first pass of
// the space-time solve, the limb filter and the foot IK; the keep-out
// rounds between bodies that still touch run again every solve (they
// couple characters), from the cached first passes. An entry's key is the
// bytes of everything those passes read: the character's gait cycle,
// skeleton, node and rest pose, its path, its planned states frame by
// frame, its handshake partner's planned roots, the props, the frame rate,
// the space-time and filter options and the output clip's name. A character
// that collided with a changed one has changed planned states, so it is
// fitted again; everyone else's passes come from the cache. The result
// equals a solve without a cache byte for byte (every pass is
// deterministic).
// A new input of the per-character fit must be added to the key
// (solver.cpp, FitKey).
struct SolveCache {
  struct Entry {
    std::string key;
    // The gait fit (frames x DOFs, planted feet, heading per frame).
    std::vector<float> fit_q;
    std::vector<std::array<bool, 2>> fit_planted;
    std::vector<float> fit_heading;
    // The first pass after it (space-time without keep-out rows, the limb
    // filter, the feet): its pose, world bodies and statistics. The
    // keep-out rounds between touching bodies run again on every solve.
    std::vector<float> first_q;
    std::vector<BodyPose> first_bodies;
    float slide_max = 0.0f, slide_sum = 0.0f;
    int stance_frames = 0, ik_unreached = 0;
    int rect_rounds = 0, rect_active = 0;
    float rect_shift_max = 0.0f;
  };
  std::map<std::string, Entry> entries;  // by character name
};

// Fails, naming `source` (the project file) and the character, when a
// directed character or its clip is missing, the clip is no walkable gait,
// or the character's node is rotated or scaled. With a cache, characters
// whose fit inputs equal their entry's are not fitted again (see
// SolveCache) and the cache is updated to this solve (characters no longer
// directed leave it); on failure the cache is left as it was.
Expected<SolveResult> SolveScene(const Project& project, const DirectScene& scene,
                                 const SolveOptions& options = {},
                                 std::string_view source = "project", SolveCache* cache = nullptr);
// Reads Project::extensions["direct"] (errors name `source` and the JSON
// path) and solves it.
Expected<SolveResult> SolveProject(const Project& project, const SolveOptions& options = {},
                                   std::string_view source = "project",
                                   SolveCache* cache = nullptr);

// One undo step: every output clip replaces the project's clip of that name
// (or is added), and each character's timeline track (added if absent) plays
// exactly its clip from 0; the timeline's end grows to the longest clip.
std::unique_ptr<Command> SolveCommand(std::vector<Clip> clips);

}  // namespace kinevo::core::direct
