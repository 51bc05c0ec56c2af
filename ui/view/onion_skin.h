#pragma once

// Onion skinning (Blender's Grease Pencil onion skin, Maya's ghosting,
// Spine's onion skin): ghosts of a character at frames before and after the
// playhead, or at its keyed frames, fading with their distance in time, in
// one colour for the past and one for the future. Produces ui::Ghost entries
// in the viewport's overlays; every ghost pose is stage 1 of the pose
// pipeline (EvaluateSource) at the ghost's time, so a ghost is exactly what
// the viewport shows when the playhead is there. Headless.

#include <span>
#include <vector>

#include "core/project/project.h"
#include "ui/pose/pose_pipeline.h"
#include "ui/scene_mesh.h"
#include "ui/view/view_options.h"

namespace kinevo::ui {

// The time range the playhead moves in: the current clip's [0, duration] or
// the timeline's [start, end], at its frame rate (> 0).
struct ViewRange {
  float start = 0.0f;
  float end = 1.0f;
  float frame_rate = 30.0f;
  // Playback loops (the timeline's Loop): ghosts past an end wrap around to
  // the other, so a cycle's last frames show its first ones ahead.
  bool loop = false;
  bool operator==(const ViewRange&) const = default;
};

// One ghost to draw: its time, which side of the playhead it is on and its
// rank there (1 = nearest), and its alpha.
struct GhostTime {
  float time = 0.0f;
  int rank = 1;        // 1 .. before (past) or 1 .. after (future)
  bool past = false;   // before the playhead
  float alpha = 1.0f;  // options.opacity * (1 - (rank - 1) / count on its side)
};

// The ghosts for a playhead at `time`, past ones first (nearest first), then
// future ones (nearest first). Step mode: time -/+ rank * step / frame_rate
// for rank 1 .. before / after, dropping those outside the range (a little
// slack for float error), or with range.loop wrapping them by the range's
// length. Keyed mode: the `before` latest and `after` earliest of
// `key_times` (sorted, unique) more than half a frame from the playhead,
// inside the range; with range.loop the search wraps around the range's
// ends (each key at most once, never the playhead's own). Opacity fades linearly with rank, so the
// nearest ghost has options.opacity and the farthest of n has opacity / n.
std::vector<GhostTime> OnionSkinTimes(const OnionSkinOptions& options, float time,
                                      const ViewRange& range, std::span<const float> key_times);

// Where keys of `source` fall in the time of its range, sorted and unique
// (within 1e-4 s): a clip's key times, or for the timeline every strip's
// clip keys mapped through the strip (offset, speed, loops), inside the
// strip. `dofs`, when not empty, keeps only the channels of those DOF names
// (a joint's keys). At most kMaxKeyTimes are returned (the earliest).
inline constexpr size_t kMaxKeyTimes = 100000;
std::vector<float> SourceKeyTimes(const PoseSource& source, std::span<const std::string> dofs = {});

// Appends the ghosts of every visible character that its source animates
// (the current clip, or a timeline track with strips: a character nothing
// moves would only be ghosted onto itself) — or only `selected_character`
// with options.selected_only; none when it is -1 — for the playhead at
// `time`, their poses from SourceFor(project, current_clip, c). Does nothing when options.enabled
// is false.
void AddOnionSkin(const core::Project& project, const core::Clip* current_clip,
                  const ViewRange& range, float time, int selected_character,
                  const OnionSkinOptions& options, ViewportOverlays* overlays);

}  // namespace kinevo::ui
