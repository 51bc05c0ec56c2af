#pragma once

// Where the viewport camera goes for Frame all (Home, View > Frame all, and
// when a project opens) and Frame selected (F, numpad period): the bounds of
// what should be in view, handed to FrameBounds (ui/scene_mesh.h), which
// keeps the camera's direction and backs it off until the box fits.

#include "core/project/project.h"
#include "ui/scene_mesh.h"

namespace kinevo::ui {

// World bounds of every visible character's joints at `samples` times spread
// evenly over [t0, t1] (both ends included), posed as the editor shows them
// with clip index `clip` current (its character plays the clip, the others
// the timeline; clip -1: everyone follows the timeline), padded by the drawn
// joint radius; plus every visible prop. So a jumping character's head stays
// in view over the whole jump. Empty scene: lo > hi.
void SceneBounds(const core::Project& project, int clip, float t0, float t1, int samples,
                 glm::vec3* lo, glm::vec3* hi);

// The number of times Frame all samples the time range.
inline constexpr int kFrameAllSamples = 48;

// `base` turned towards and backed off to the box [lo, hi]; `base` itself when
// the box is empty. A box thinner than `min_size` on an axis is widened to it,
// so framing one joint does not put the camera on top of it.
OrbitCamera FrameBox(glm::vec3 lo, glm::vec3 hi, float aspect, const OrbitCamera& base,
                     float min_size = 0.0f);

}  // namespace kinevo::ui
