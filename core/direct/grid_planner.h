// Automatic path planning for the decision layer (issue 15: "optional
// automatic path planning around obstacles on a grid", which paper 002's
// system still left to the animator): A* on an 8-connected grid over the
// ground, the blocking props as blocked cells grown by the character's
// radius, the cell path then smoothed by line of sight to a few points that
// become an ordinary editable path.
//
// Deterministic: ties in A*'s open list are broken by the cell index, so the
// same props, start and goal always give the same points.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/base/status.h"
#include "core/direct/direct_scene.h"

namespace kinevo::core::direct {

struct GridPlanOptions {
  // Side of a grid cell, metres, [0.05, 2]. 0.2 m is a third of a stride: a
  // path squeezes through any gap a character fits through to within it.
  float cell = 0.2f;
  // The character's radius, metres, [0, 2]: props grow by it, so a path
  // keeps the body (not only the root) clear of them.
  float radius = 0.3f;
  // Metres of free ground searched around the box holding the start, the
  // goal and every blocking prop, [0, 100].
  float margin = 2.0f;
  // Bound on the grid's size: a plan needing more cells is refused (a goal
  // kilometres away), never allocated.
  int max_cells = 1 << 20;
  // Which props block. Barriers and traps are crossed by spanning and doors,
  // tunnels and bridges are the openings a path goes through, so by default
  // only barriers and traps are walked around.
  bool block_barrier = true, block_trap = true;
  bool block_door = false, block_tunnel = false, block_bridge = false;
};

struct GridPlan {
  // From the start to the goal, both exactly as given; consecutive points
  // see each other past every blocking prop grown by the radius.
  std::vector<glm::vec2> points;
  float length = 0.0f;       // metres along `points`
  float grid_length = 0.0f;  // metres along the cell path before smoothing
  int expanded = 0;          // cells A* closed
  glm::ivec2 grid{0};        // the grid's size in cells (x, z)
};

// Fails, with a message an animator can act on, on a bad option, a start or
// goal inside a blocking prop grown by the radius, a grid over max_cells, or
// when the props close the goal off from the start.
Expected<GridPlan> PlanGridPath(std::span<const DirectProp> props, glm::vec2 start, glm::vec2 goal,
                                const GridPlanOptions& options = {});

}  // namespace kinevo::core::direct
