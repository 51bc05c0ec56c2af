#pragma once

// Dope sheet and key-property editing as plain functions on core types, so
// every rule is unit-tested without a window (tests/editor/edit/key_edits_test.cpp):
// which rows the dope sheet shows for a clip, which keys a row (or a box)
// holds, the commands that move, scale, delete and paste keys, and those that
// set the active key's frame, value, handles and handle types (the
// inspector's Key section, ui/panels/key_properties.h). Every edit comes back as
// ONE command (a MacroCommand of SetCurveCommand per touched channel) plus the
// key selection that addresses the same keys after it, because moving keys
// re-sorts them and their indices change.

#include <cstdint>
#include <memory>
#include <limits>
#include <utility>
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
// The row's keys grouped by frame, in time order. `frame_rate` > 0. Only
// keys with t0 <= time <= t1 (found by binary search, so a view of a long
// capture costs what it shows, not the whole clip).
std::vector<RowKey> RowKeys(const core::Clip& clip, const DopeRow& row, float frame_rate,
                            float t0 = -std::numeric_limits<float>::infinity(),
                            float t1 = std::numeric_limits<float>::infinity());
// The index range [first, last) of the keys of `curve` with t0 <= time <= t1.
std::pair<int, int> KeysBetween(const core::Curve& curve, float t0, float t1);

// ---- selection ---------------------------------------------------------------
// Selections are lists of distinct KeyRefs, in no particular order.
void SelectAdd(std::vector<core::KeyRef>& selection, std::span<const core::KeyRef> keys);
void SelectRemove(std::vector<core::KeyRef>& selection, std::span<const core::KeyRef> keys);
bool AllSelected(std::span<const core::KeyRef> selection, std::span<const core::KeyRef> keys);
// A selection prepared for many lookups (a panel drawing thousands of keys
// asks for each): sorted once, O(log n) per Contains.
class SelectedSet {
 public:
  explicit SelectedSet(std::span<const core::KeyRef> selection);
  bool Contains(core::KeyRef r) const;
  bool empty() const { return sorted_.empty(); }

 private:
  std::vector<uint64_t> sorted_;  // channel << 32 | key
};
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

// ---- the active key's properties -------------------------------------------------
// Values are typed and shown in display units: degrees for rotational DOF
// channels, metres (or the channel's own unit) otherwise. Frames count from
// the clip's start: frame n is time n / frame_rate, the very float a key
// inserted at frame n has.

// Display units per stored unit for a channel of `clip`: 180/pi for a channel
// driving a rotational DOF of the clip's character, 1 otherwise.
float ChannelDisplayScale(const core::Project& project, const core::Clip& clip, int channel);

// Moves key `active` to `frame`; its handles keep their offsets. Refused
// (null command, `error` saying why) when another key of the channel sits on
// that frame (within half a frame), as Blender refuses to stack keys. The
// other keys of `selection` are followed to their new indices; `active` comes
// back last (it stays the active key).
KeyEdit SetKeyFrame(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> selection,
                    core::KeyRef active, int frame);

// Sets the value of `keys` to `display_value` (display units of `active`'s
// channel) in one undo step; handles move with their key. Keys whose channel
// has another unit (a translation while the active key is a rotation) are
// left alone and named in `error` (the edit still runs for the rest).
KeyEdit SetKeyValue(const core::Project& project, int clip_index,
                    std::span<const core::KeyRef> keys, core::KeyRef active, float display_value);

enum class HandleSide { kLeft, kRight, kBoth };
// Sets the handle type of `keys` (one side or both) in one undo step; the
// curve then resolves the handles as core::Curve::RecalculateHandles does
// (vector: a third toward the neighbour; auto / auto clamped: smooth).
// Null command, empty error when every key already has that type.
KeyEdit SetKeyHandleType(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> keys,
                         HandleSide side, core::HandleType type);

// Moves the left (or right) handle of `key` to `frame_offset` frames from the
// key (<= 0 on the left, >= 0 on the right; clamped so) and `display_value`,
// as dragging it does (core::Curve::MoveHandle: an aligned partner turns to
// stay collinear). Refused for vector and auto handles, which the curve
// computes: the error says to choose Free or Aligned first.
KeyEdit SetKeyHandle(const core::Project& project, int clip_index, core::KeyRef key, bool left,
                     float frame_offset, float display_value);

// "Free", "Aligned", "Vector", "Auto", "Auto Clamped": how menus show a type.
const char* HandleTypeLabel(core::HandleType type);
// Handles of this type are placed by the curve, not by the animator.
bool HandleTypeComputed(core::HandleType type);

}  // namespace kinevo::ui
