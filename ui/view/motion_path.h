#pragma once

// Motion paths (Blender's Motion Paths, Maya's motion trail): the world-space
// trajectory of the selected joint over the clip or the timeline, one point
// per frame, drawn as a polyline whose past and future have their own
// colours, with a cross at every frame and a dot at the keys that move it
// (its own and those of the joints above it).
//
// FK of every frame costs a few hundred microseconds on a long timeline, so
// the points are cached: MotionPathCache recomputes them only when what they
// depend on changes (the undo revision, the project, the clip shown, the
// selected joint, the range); moving the playhead only re-colours the
// window it shows. The points are stage 1 of the pose pipeline
// (EvaluateSource) at each frame, unkeyed overrides excluded, as Blender's
// paths show keyed motion. Headless.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/project/project.h"
#include "ui/scene_mesh.h"
#include "ui/view/onion_skin.h"
#include "ui/view/view_options.h"

namespace kinevo::ui {

// A path covers at most this many frames (9 minutes at 30 fps); a longer
// range is cut at its end.
inline constexpr int kMaxPathFrames = 16384;

// What the cached points depend on.
struct MotionPathKey {
  uint64_t revision = 0;        // UndoStack::revision()
  uint64_t project_serial = 0;  // EditorState::project_serial
  int clip = -1;                // EditorState::current_clip
  Selection joint;              // the joint whose path it is
  ViewRange range;
  bool operator==(const MotionPathKey&) const = default;
};

class MotionPathCache {
 public:
  // Brings the points up to date for `key` (its clip index into
  // project.clips, -1 for the timeline): recomputes them when the key
  // differs from the last one, else does nothing. Returns true when it
  // recomputed. A joint that does not exist leaves the path empty.
  bool Update(const core::Project& project, const MotionPathKey& key);
  // Drops the points; the next Update recomputes.
  void Clear();

  // World position of the joint at frame f (time range.start + f /
  // frame_rate, the last one clamped to range.end), f = 0 .. size - 1.
  std::span<const glm::vec3> points() const { return points_; }
  // 1 where the joint or a joint above it has a key at that frame.
  std::span<const uint8_t> keyed() const { return keyed_; }
  // How many times Update recomputed, for tests and the UI script.
  int computations() const { return computations_; }
  const MotionPathKey& key() const { return key_; }

  // Appends the part of the path options ask for (a window around `time`,
  // or all of it), past and future in their colours, fading towards the
  // window's ends; with frame_ticks, a cross per frame and a dot per key.
  // Does nothing when options.enabled is false or there are no points.
  void AppendTo(const MotionPathOptions& options, float time, ViewportOverlays* overlays) const;

 private:
  bool valid_ = false;
  MotionPathKey key_;
  std::vector<glm::vec3> points_;
  std::vector<uint8_t> keyed_;
  int computations_ = 0;
};

}  // namespace kinevo::ui
