#pragma once

// Dope sheet editing as plain functions on core types, so every rule is
// unit-tested without a window (tests/ui/key_edits_test.cpp): which rows the
// dope sheet shows for a clip, which keys a row (or a box) holds, and the
// commands that move, scale, delete and paste keys. Every edit comes back as
// ONE command (a MacroCommand of SetCurveCommand per touched channel) plus the
// key selection that addresses the same keys after it, because moving keys
// re-sorts them and their indices change.

#include <memory>
#include <set>
#include <span>
#include <string>
#include <vector>

#include "core/command/command.h"
#include "core/project/project.h"

namespace kinevo::ui {

enum class DopeRowKind {
  kCharacter,    // summary of every channel of the clip
  kJoint,        // summary of one joint's DOF channels
  kDof,          // one DOF channel
  kEnvironment,  // summary of the clip's environment channels
  kChannel,      // one environment channel
};

struct DopeRow {
  DopeRowKind kind = DopeRowKind::kDof;
  std::string label;  // what the row header shows: "humanoid", "l_knee", "rx", "box.height"
  // Stable identity for collapsing and script anchors: the character name,
  // the joint name, the DOF or environment channel name; "env" for the
  // environment summary.
  std::string id;
  int depth = 0;              // indent level: 0 character / environment, 1 joint, 2 DOF
  int joint = -1;             // skeleton joint (joint and DOF rows), else -1
  int dof = -1;               // skeleton DOF (DOF rows), else -1
  int channel = -1;           // clip channel of a DOF / channel row; -1 for a DOF not animated yet
  std::vector<int> channels;  // clip channels whose keys the row shows (summaries: the union)
  bool collapsed = false;     // a summary row whose children are hidden
  bool summary() const {
    return kind == DopeRowKind::kCharacter || kind == DopeRowKind::kJoint ||
           kind == DopeRowKind::kEnvironment;
  }
};

// The dope sheet's rows for `clip`: a character summary row, then for every
// joint with an animated DOF (in skeleton order) a joint summary row and its
// DOF rows, then the environment channels under an "Environment" summary.
// The joint `always_joint` (the selected joint; -1 for none) is listed even
// when nothing of it is keyed, with all its DOFs, so the animator sees where
// keys will go. Rows whose id is in `collapsed` hide their children.
// `skeleton` may be null (a clip of environment channels only); DOF channels
// naming no DOF of it are listed under the character row by their name.
std::vector<DopeRow> BuildDopeRows(const core::Clip& clip, const core::Skeleton* skeleton,
                                   const std::set<std::string>& collapsed, int always_joint);

// One column of keys on a row: every key of the row's channels within half a
// frame of `time` (on a DOF row, exactly one key).
struct RowKey {
  float time = 0.0f;  // the earliest of the grouped keys' times
  std::vector<core::KeyRef> keys;
};
// The row's keys grouped by frame, in time order. `frame_rate` > 0.
std::vector<RowKey> RowKeys(const core::Clip& clip, const DopeRow& row, float frame_rate);

// ---- selection ---------------------------------------------------------------
// Selections are lists of distinct KeyRefs, in no particular order.
void SelectAdd(std::vector<core::KeyRef>& selection, std::span<const core::KeyRef> keys);
void SelectRemove(std::vector<core::KeyRef>& selection, std::span<const core::KeyRef> keys);
bool AllSelected(std::span<const core::KeyRef> selection, std::span<const core::KeyRef> keys);
bool AnySelected(std::span<const core::KeyRef> selection, std::span<const core::KeyRef> keys);
// Every key of every channel of the clip.
std::vector<core::KeyRef> AllKeys(const core::Clip& clip);
// The keys of rows [row_begin, row_end) with times in [t0, t1] (either order).
std::vector<core::KeyRef> KeysInBox(const core::Clip& clip, std::span<const DopeRow> rows,
                                    int row_begin, int row_end, float t0, float t1);

// ---- edits ---------------------------------------------------------------------
// An edit ready to run: `command` is null when there is nothing to do or the
// edit is refused, with the reason in `error`. `selection` addresses the
// edited keys once the command has run.
struct KeyEdit {
  std::unique_ptr<core::Command> command;
  std::vector<core::KeyRef> selection;
  std::string error;
};

// t' = pivot + (t - pivot) * scale + offset. With snap_rate > 0 the result
// is snapped to that frame rate: a pure move (scale 1) by whole frames keeps
// keys that sit on frames exactly on frames (frame n lands on the same float
// time n / rate as a key inserted there) and shifts off-frame keys by the
// offset; a scale rounds every moved key to its nearest frame.
struct TimeTransform {
  float pivot = 0.0f;
  float scale = 1.0f;   // > 0
  float offset = 0.0f;  // seconds
  float snap_rate = 0.0f;
  float Apply(float t) const;
};

// Moves / scales the keys in time (values unchanged, handles move with their
// key and scale their time offsets). A moved key landing on the time of a key
// that is not moved replaces it; moved keys landing on the same time keep the
// one that was latest. One undo step named `label`.
KeyEdit TransformKeys(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> keys,
                      const TimeTransform& transform, const std::string& label);
// Deletes the keys, from any number of channels, in one undo step; the
// selection comes back empty.
KeyEdit DeleteKeys(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> keys);

// Copied keys, by channel, with times (and handle times) relative to the
// earliest copied key.
struct KeyClipboard {
  struct Channel {
    std::string target;
    core::ChannelKind kind = core::ChannelKind::kDof;
    std::vector<core::Key> keys;
  };
  std::vector<Channel> channels;
  std::string character;  // the character of the clip copied from
  bool empty() const { return channels.empty(); }
  int KeyCount() const;
};
KeyClipboard CopyKeys(const core::Clip& clip, std::span<const core::KeyRef> keys);
// Pastes at `time` (the earliest copied key lands there) into the channels of
// the same targets in clip `clip_index` of the project, creating channels the
// clip lacks; keys already at a pasted time are replaced. DOFs the clip's
// character does not have are skipped and named in `error` (the edit still
// runs when anything is left). With snap_rate > 0, copied keys that sat on
// whole frames from the earliest land exactly on frames.
KeyEdit PasteKeys(const core::Project& project, int clip_index, const KeyClipboard& clipboard,
                  float time, float snap_rate);

}  // namespace kinevo::ui
