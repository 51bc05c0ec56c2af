// The collaboration layer of motion fusion (paper 002) at the level of the
// characters' roots: a fixed-step simulation in which every character walks
// its path, perceives what is ahead (props, other characters, meeting points,
// exclusive resources), lets the mode table pick its motion mode, predicts
// collisions ahead in time and avoids them with its strategy, and queues for
// exclusive resources. Poses come later (solver.h); the solver plugs its
// joint-level test in as `confirm`, so a predicted collision is "roots closer
// than d_max, then joints against the other's limbs", as the paper does it.
//
// Deterministic: every decision of a step reads the previous step's states
// of all characters, in index order, with no randomness.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/direct/direct_scene.h"
#include "core/direct/mode_table.h"
#include "core/direct/path.h"

namespace kinevo::core::direct {

// Where a character is at one instant.
struct AgentState {
  float s = 0.0f;        // arc length along its path, metres
  float lateral = 0.0f;  // offset to the right of the path (avoidance), metres
  float speed = 0.0f;    // m/s along the path
  Mode mode = Mode::kWalk;
  int partner = -1;  // the character it shakes hands with, while in kHandshake
  // The input that made it enter `mode` (the constraint the report and the
  // window's mode strip name).
  Input cause = Input::kClear;
};

struct PlanOptions {
  float frame_rate = 30.0f;   // simulation steps per second, (0, 240]
  float horizon = 3.0f;       // seconds a collision is predicted ahead
  float time_limit = 600.0f;  // seconds simulated at most (a character that has
                              // not arrived by then "did not reach its end")
  // Priority an exclusive resource's waiting character gains per second of
  // waiting, so a low-priority character is never starved.
  float aging = 1.0f;
  float fast_speed = 1.9f;  // m/s above which the path asks for a run
  // Heights of the characters (metres), one per DirectScene character;
  // empty = 1.75 each. d_max = half the height (the paper's threshold).
  std::vector<float> heights;
  // The joint-level test of two predicted states: true when the bodies would
  // touch. Unset: roots closer than the clearance count as a collision.
  std::function<bool(int a, const AgentState& sa, int b, const AgentState& sb)> confirm;
};

struct CollisionEvent {
  int a = -1, b = -1;                     // the pair (a < b)
  int yielder = -1;                       // who changed its motion
  float time = 0.0f;                      // when it was first predicted, seconds
  float predicted = 0.0f;                 // when the contact would have happened, seconds
  glm::vec2 where{0.0f};                  // midpoint of the roots at the predicted contact
  Avoidance strategy = Avoidance::kBoth;  // what the yielder did first
  // The yielder's own strategy; differs from `strategy` when that one could
  // not clear the prediction (slowing down never clears a meeting on one
  // line) and the yielder stepped aside instead.
  Avoidance requested = Avoidance::kBoth;
};

struct ResourceUse {
  int prop = -1;  // index into DirectScene::props (a bridge)
  int character = -1;
  float requested = 0.0f, granted = 0.0f, released = -1.0f;  // seconds
};

struct Plan {
  float frame_rate = 30.0f;
  int frame_count = 0;  // every character has this many states
  std::vector<GroundPath> paths;
  std::vector<std::vector<AgentState>> states;  // [character][frame]
  std::vector<float> arrival;                   // seconds when each reached its end, -1 if never
  std::vector<CollisionEvent> collisions;
  std::vector<ResourceUse> resources;

  // World position of a character's root on the ground for a state.
  glm::vec2 Root(int character, const AgentState& s) const;
};

// Fails on a bad option; the scene is taken as ReadDirectScene checked it.
Expected<Plan> PlanScene(const DirectScene& scene, const PlanOptions& options);

}  // namespace kinevo::core::direct
