#include "ui/edit/key_edits.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>

#include "core/curve/key_move.h"

namespace kinevo::ui {
namespace {

// Curve::InsertKey's "same time" tolerance: a key found within it is the key
// that was inserted (or replaced) there.
constexpr float kSameTime = 1e-6f;

bool OnFrame(float t, float rate) {
  const double f = static_cast<double>(t) * rate;
  return std::abs(f - std::round(f)) < 1e-3;
}

// The time of frame n, computed as EditorState::SnapTime computes it, so a
// key snapped here lands on the very float a key inserted at frame n has.
float FrameTime(double n, float rate) {
  return static_cast<float>(n) / rate;
}

// t + dt, frame-exact when both lie on frames of `rate` (> 0).
float ShiftTime(float t, float dt, float rate) {
  if (rate > 0.0f && OnFrame(t, rate) && OnFrame(dt, rate)) {
    return FrameTime(
        std::round(static_cast<double>(t) * rate) + std::round(static_cast<double>(dt) * rate),
        rate);
  }
  return t + dt;
}

int FindKeyAt(const core::Curve& curve, float t) {
  for (int i = 0; i < curve.KeyCount(); ++i) {
    if (std::abs(curve.key(i).time - t) <= kSameTime) return i;
  }
  return -1;
}

// The selection grouped by channel, each channel's key indices sorted and
// distinct; refs outside the clip are dropped.
std::map<int, std::vector<int>> ByChannel(const core::Clip& clip,
                                          std::span<const core::KeyRef> keys) {
  std::map<int, std::vector<int>> out;
  for (const core::KeyRef& r : keys) {
    if (r.channel < 0 || r.channel >= static_cast<int>(clip.channels.size())) continue;
    if (r.key < 0 || r.key >= clip.channels[r.channel].curve.KeyCount()) continue;
    out[r.channel].push_back(r.key);
  }
  for (auto& [channel, list] : out) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return out;
}

const char* DofLabel(core::DofKind kind) {
  switch (kind) {
    case core::DofKind::kRotateX:
      return "X Rotation";
    case core::DofKind::kRotateY:
      return "Y Rotation";
    case core::DofKind::kRotateZ:
      return "Z Rotation";
    case core::DofKind::kTranslateX:
      return "X Location";
    case core::DofKind::kTranslateY:
      return "Y Location";
    case core::DofKind::kTranslateZ:
      return "Z Location";
  }
  return "";
}

}  // namespace

std::vector<DopeRow> BuildDopeRows(const core::Clip& clip, const core::Skeleton* skeleton,
                                   const std::set<std::string>& collapsed, int always_joint) {
  std::vector<DopeRow> rows;
  const int channel_count = static_cast<int>(clip.channels.size());
  // DOF index → channel, and the channels that are not DOFs of the skeleton.
  std::map<int, int> dof_channel;
  std::vector<int> orphans, environment, dof_channels;
  for (int c = 0; c < channel_count; ++c) {
    const core::Channel& ch = clip.channels[c];
    if (ch.kind == core::ChannelKind::kEnvironment) {
      environment.push_back(c);
      continue;
    }
    dof_channels.push_back(c);
    const int d = skeleton ? skeleton->FindDof(ch.target) : -1;
    if (d >= 0) {
      dof_channel[d] = c;
    } else {
      orphans.push_back(c);
    }
  }

  DopeRow character;
  character.kind = DopeRowKind::kCharacter;
  character.label = clip.character.empty() ? clip.name : clip.character;
  character.id = character.label;
  character.channels = dof_channels;
  character.collapsed = collapsed.count(character.id) > 0;
  const bool show_joints = !character.collapsed;
  if (!dof_channels.empty() || always_joint >= 0 || environment.empty()) {
    rows.push_back(character);
  }

  if (show_joints && skeleton != nullptr) {
    for (int j = 0; j < skeleton->JointCount(); ++j) {
      const core::Joint& joint = skeleton->joint(j);
      std::vector<int> dofs;
      for (int d : joint.translation_dof) {
        if (d >= 0) dofs.push_back(d);
      }
      for (int d : joint.rotation_dof) {
        if (d >= 0) dofs.push_back(d);
      }
      DopeRow jr;
      jr.kind = DopeRowKind::kJoint;
      jr.label = jr.id = joint.name;
      jr.depth = 1;
      jr.joint = j;
      for (int d : dofs) {
        auto it = dof_channel.find(d);
        if (it != dof_channel.end()) jr.channels.push_back(it->second);
      }
      if (jr.channels.empty() && j != always_joint) continue;
      jr.collapsed = collapsed.count(jr.id) > 0;
      rows.push_back(jr);
      if (jr.collapsed) continue;
      for (int d : dofs) {
        auto it = dof_channel.find(d);
        if (it == dof_channel.end() && j != always_joint) continue;
        DopeRow dr;
        dr.kind = DopeRowKind::kDof;
        dr.label = DofLabel(skeleton->dof(d).kind);
        dr.id = skeleton->dof(d).name;
        dr.depth = 2;
        dr.joint = j;
        dr.dof = d;
        if (it != dof_channel.end()) {
          dr.channel = it->second;
          dr.channels = {it->second};
        }
        rows.push_back(dr);
      }
    }
  }
  if (show_joints) {
    for (int c : orphans) {
      DopeRow dr;
      dr.kind = DopeRowKind::kDof;
      dr.label = dr.id = clip.channels[c].target;
      dr.depth = 1;
      dr.channel = c;
      dr.channels = {c};
      rows.push_back(dr);
    }
  }

  if (!environment.empty()) {
    DopeRow env;
    env.kind = DopeRowKind::kEnvironment;
    env.label = "Environment";
    env.id = "env";
    env.channels = environment;
    env.collapsed = collapsed.count(env.id) > 0;
    rows.push_back(env);
    if (!env.collapsed) {
      for (int c : environment) {
        DopeRow cr;
        cr.kind = DopeRowKind::kChannel;
        cr.label = cr.id = clip.channels[c].target;
        cr.depth = 1;
        cr.channel = c;
        cr.channels = {c};
        rows.push_back(cr);
      }
    }
  }
  return rows;
}

std::pair<int, int> KeysBetween(const core::Curve& curve, float t0, float t1) {
  const auto& keys = curve.keys();
  const auto first = std::lower_bound(keys.begin(), keys.end(), t0,
                                      [](const core::Key& k, float t) { return k.time < t; });
  const auto last = std::upper_bound(first, keys.end(), t1,
                                     [](float t, const core::Key& k) { return t < k.time; });
  return {static_cast<int>(first - keys.begin()), static_cast<int>(last - keys.begin())};
}

std::vector<RowKey> RowKeys(const core::Clip& clip, const DopeRow& row, float frame_rate, float t0,
                            float t1) {
  struct Item {
    float time;
    core::KeyRef ref;
  };
  std::vector<Item> items;
  for (int c : row.channels) {
    if (c < 0 || c >= static_cast<int>(clip.channels.size())) continue;
    const core::Curve& curve = clip.channels[c].curve;
    const auto [first, last] = KeysBetween(curve, t0, t1);
    for (int k = first; k < last; ++k) items.push_back({curve.key(k).time, {c, k}});
  }
  std::stable_sort(items.begin(), items.end(),
                   [](const Item& a, const Item& b) { return a.time < b.time; });
  std::vector<RowKey> out;
  const float half_frame = 0.5f / std::max(frame_rate, 1e-3f);
  for (const Item& it : items) {
    if (out.empty() || it.time - out.back().time >= half_frame) out.push_back({it.time, {}});
    out.back().keys.push_back(it.ref);
  }
  return out;
}

void SelectAdd(std::vector<core::KeyRef>& selection, std::span<const core::KeyRef> keys) {
  for (const core::KeyRef& r : keys) {
    if (std::find(selection.begin(), selection.end(), r) == selection.end()) selection.push_back(r);
  }
}

void SelectRemove(std::vector<core::KeyRef>& selection, std::span<const core::KeyRef> keys) {
  std::erase_if(selection, [&](const core::KeyRef& r) {
    return std::find(keys.begin(), keys.end(), r) != keys.end();
  });
}

bool AllSelected(std::span<const core::KeyRef> selection, std::span<const core::KeyRef> keys) {
  if (keys.empty()) return false;
  return std::all_of(keys.begin(), keys.end(), [&](const core::KeyRef& r) {
    return std::find(selection.begin(), selection.end(), r) != selection.end();
  });
}

namespace {
uint64_t PackKeyRef(core::KeyRef r) {
  return static_cast<uint64_t>(static_cast<uint32_t>(r.channel)) << 32 |
         static_cast<uint32_t>(r.key);
}
}  // namespace

SelectedSet::SelectedSet(std::span<const core::KeyRef> selection) {
  sorted_.reserve(selection.size());
  for (const core::KeyRef& r : selection) sorted_.push_back(PackKeyRef(r));
  std::sort(sorted_.begin(), sorted_.end());
}

bool SelectedSet::Contains(core::KeyRef r) const {
  return !sorted_.empty() && std::binary_search(sorted_.begin(), sorted_.end(), PackKeyRef(r));
}

bool AnySelected(std::span<const core::KeyRef> selection, std::span<const core::KeyRef> keys) {
  return std::any_of(keys.begin(), keys.end(), [&](const core::KeyRef& r) {
    return std::find(selection.begin(), selection.end(), r) != selection.end();
  });
}

std::vector<core::KeyRef> AllKeys(const core::Clip& clip) {
  std::vector<core::KeyRef> out;
  for (int c = 0; c < static_cast<int>(clip.channels.size()); ++c) {
    for (int k = 0; k < clip.channels[c].curve.KeyCount(); ++k) out.push_back({c, k});
  }
  return out;
}

std::vector<core::KeyRef> KeysInBox(const core::Clip& clip, std::span<const DopeRow> rows,
                                    int row_begin, int row_end, float t0, float t1) {
  if (t1 < t0) std::swap(t0, t1);
  if (row_end < row_begin) std::swap(row_begin, row_end);
  row_begin = std::max(row_begin, 0);
  row_end = std::min(row_end, static_cast<int>(rows.size()));
  std::vector<core::KeyRef> out;
  for (int r = row_begin; r < row_end; ++r) {
    for (int c : rows[r].channels) {
      if (c < 0 || c >= static_cast<int>(clip.channels.size())) continue;
      const auto& keys = clip.channels[c].curve.keys();
      for (int k = 0; k < static_cast<int>(keys.size()); ++k) {
        if (keys[k].time >= t0 && keys[k].time <= t1) {
          const core::KeyRef ref{c, k};
          if (std::find(out.begin(), out.end(), ref) == out.end()) out.push_back(ref);
        }
      }
    }
  }
  return out;
}

float TimeTransform::Apply(float t) const {
  if (scale == 1.0f) return snap_rate > 0.0f ? ShiftTime(t, offset, snap_rate) : t + offset;
  const float x = pivot + (t - pivot) * scale + offset;
  if (snap_rate > 0.0f) return FrameTime(std::round(static_cast<double>(x) * snap_rate), snap_rate);
  return x;
}

KeyEdit TransformKeys(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> keys,
                      const TimeTransform& transform, const std::string& label) {
  KeyEdit edit;
  if (!(transform.scale > 0.0f) || !std::isfinite(transform.scale) ||
      !std::isfinite(transform.offset) || !std::isfinite(transform.pivot)) {
    edit.error = label + ": the scale must be a number > 0";
    return edit;
  }
  const std::map<int, std::vector<int>> by_channel = ByChannel(clip, keys);
  if (by_channel.empty()) {
    edit.error = label + ": no keys selected";
    return edit;
  }
  std::vector<std::unique_ptr<core::Command>> commands;
  for (const auto& [channel, indices] : by_channel) {
    const core::Curve& curve = clip.channels[channel].curve;
    std::vector<core::Key> moved;
    // The one key-move rule (core/curve/key_move.h): in time order, so where
    // moved keys meet the latest one is inserted last and wins.
    core::Expected<core::Curve> applied = core::MoveKeys(curve, indices, [&](const core::Key& key) {
      core::Key k = key;
      const float t = transform.Apply(k.time);
      k.left_handle.x = t + (k.left_handle.x - k.time) * transform.scale;
      k.right_handle.x = t + (k.right_handle.x - k.time) * transform.scale;
      k.time = t;
      moved.push_back(k);
      return k;
    });
    assert(applied.ok());  // ByChannel lists existing keys, each once
    const core::Curve result = std::move(applied).value();
    for (const core::Key& k : moved) {
      const int i = FindKeyAt(result, k.time);
      const core::KeyRef ref{channel, i};
      if (i >= 0 &&
          std::find(edit.selection.begin(), edit.selection.end(), ref) == edit.selection.end()) {
        edit.selection.push_back(ref);
      }
    }
    commands.push_back(core::SetCurveCommand(clip_index, channel, std::move(result)));
  }
  edit.command = core::MacroCommand(label, std::move(commands));
  return edit;
}

KeyEdit DeleteKeys(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> keys) {
  KeyEdit edit;
  const std::map<int, std::vector<int>> by_channel = ByChannel(clip, keys);
  if (by_channel.empty()) {
    edit.error = "Delete keys: no keys selected";
    return edit;
  }
  int count = 0;
  std::vector<std::unique_ptr<core::Command>> commands;
  for (const auto& [channel, indices] : by_channel) {
    core::Curve curve = clip.channels[channel].curve;
    // Back to front, so the indices still to remove stay valid.
    for (auto it = indices.rbegin(); it != indices.rend(); ++it) curve.RemoveKey(*it);
    count += static_cast<int>(indices.size());
    commands.push_back(core::SetCurveCommand(clip_index, channel, std::move(curve)));
  }
  edit.command = core::MacroCommand(
      "Delete " + std::to_string(count) + (count == 1 ? " key" : " keys"), std::move(commands));
  return edit;
}

int KeyClipboard::KeyCount() const {
  int n = 0;
  for (const Channel& c : channels) n += static_cast<int>(c.keys.size());
  return n;
}

KeyClipboard CopyKeys(const core::Clip& clip, std::span<const core::KeyRef> keys) {
  KeyClipboard board;
  board.character = clip.character;
  const std::map<int, std::vector<int>> by_channel = ByChannel(clip, keys);
  float base = INFINITY;
  for (const auto& [channel, indices] : by_channel) {
    base = std::min(base, clip.channels[channel].curve.key(indices.front()).time);
  }
  for (const auto& [channel, indices] : by_channel) {
    const core::Channel& ch = clip.channels[channel];
    KeyClipboard::Channel out{ch.target, ch.kind, {}};
    for (int i : indices) {
      core::Key k = ch.curve.key(i);
      k.time -= base;
      k.left_handle.x -= base;
      k.right_handle.x -= base;
      out.keys.push_back(k);
    }
    board.channels.push_back(std::move(out));
  }
  return board;
}

KeyEdit PasteKeys(const core::Project& project, int clip_index, const KeyClipboard& clipboard,
                  float time, float snap_rate) {
  KeyEdit edit;
  if (clip_index < 0 || clip_index >= static_cast<int>(project.clips.size())) {
    edit.error = "Paste keys: pick a clip to paste into";
    return edit;
  }
  if (clipboard.empty()) {
    edit.error = "Paste keys: nothing copied (Ctrl+C copies the selected keys)";
    return edit;
  }
  const core::Clip& clip = project.clips[clip_index];
  const core::Skeleton* skeleton = project.SkeletonFor(clip);
  std::vector<std::string> skipped;
  std::vector<std::unique_ptr<core::Command>> commands;
  int next_new_channel = static_cast<int>(clip.channels.size());
  int count = 0;
  for (const KeyClipboard::Channel& ch : clipboard.channels) {
    if (ch.kind == core::ChannelKind::kDof &&
        (skeleton == nullptr || skeleton->FindDof(ch.target) < 0)) {
      skipped.push_back(ch.target);
      continue;
    }
    std::vector<core::Key> shifted;
    for (core::Key k : ch.keys) {
      const float t = ShiftTime(time, k.time, snap_rate);
      k.left_handle.x += t - k.time;
      k.right_handle.x += t - k.time;
      k.time = t;
      shifted.push_back(k);
    }
    const int existing = clip.FindChannel(ch.target, ch.kind);
    core::Curve result = existing >= 0 ? clip.channels[existing].curve : core::Curve{};
    for (const core::Key& k : shifted) result.InsertKey(k);
    int channel = existing;
    if (existing >= 0) {
      commands.push_back(core::SetCurveCommand(clip_index, existing, result));
    } else {
      // InsertKeyCommand creates the channel (appended) with the first key.
      channel = next_new_channel++;
      for (const core::Key& k : shifted) {
        commands.push_back(core::InsertKeyCommand(clip_index, ch.target, ch.kind, k));
      }
    }
    for (const core::Key& k : shifted) {
      const core::KeyRef ref{channel, FindKeyAt(result, k.time)};
      if (std::find(edit.selection.begin(), edit.selection.end(), ref) == edit.selection.end()) {
        edit.selection.push_back(ref);
      }
    }
    count += static_cast<int>(shifted.size());
  }
  if (!skipped.empty()) {
    edit.error = "Paste keys: '" + clip.character + "' has no ";
    for (size_t i = 0; i < skipped.size(); ++i) {
      edit.error += (i ? ", " : "") + skipped[i];
    }
    edit.error += skipped.size() == 1 ? " (skipped)" : " (skipped them)";
  }
  if (commands.empty()) return edit;
  edit.command = core::MacroCommand(
      "Paste " + std::to_string(count) + (count == 1 ? " key" : " keys"), std::move(commands));
  return edit;
}

// ---- the active key's properties -------------------------------------------------

namespace {

bool ValidRef(const core::Clip& clip, core::KeyRef r) {
  return r.channel >= 0 && r.channel < static_cast<int>(clip.channels.size()) && r.key >= 0 &&
         r.key < clip.channels[r.channel].curve.KeyCount();
}

// "l_elbow.ry key 2" (1-based, as the editor shows keys).
std::string KeyName(const core::Clip& clip, core::KeyRef r) {
  return clip.channels[r.channel].target + " key " + std::to_string(r.key + 1);
}

std::string CountKeys(int n) {
  return std::to_string(n) + (n == 1 ? " key" : " keys");
}

// Applies `edit` to each listed key (times unchanged, so indices stay put),
// one SetCurveCommand per touched channel, all in one MacroCommand named
// `label`. Null when `edit` changed nothing.
std::unique_ptr<core::Command> EditKeys(const core::Clip& clip, int clip_index,
                                        const std::map<int, std::vector<int>>& by_channel,
                                        const std::function<bool(core::Key&)>& edit,
                                        const std::string& label, int* changed) {
  std::vector<std::unique_ptr<core::Command>> commands;
  *changed = 0;
  for (const auto& [channel, indices] : by_channel) {
    core::Curve curve = clip.channels[channel].curve;
    bool touched = false;
    for (int i : indices) {
      core::Key k = curve.key(i);
      if (!edit(k)) continue;
      curve.SetKey(i, k);
      touched = true;
      ++*changed;
    }
    if (touched) commands.push_back(core::SetCurveCommand(clip_index, channel, std::move(curve)));
  }
  if (commands.empty()) return nullptr;
  return core::MacroCommand(label, std::move(commands));
}

}  // namespace

float ChannelDisplayScale(const core::Project& project, const core::Clip& clip, int channel) {
  if (channel < 0 || channel >= static_cast<int>(clip.channels.size())) return 1.0f;
  const core::Channel& ch = clip.channels[channel];
  if (ch.kind != core::ChannelKind::kDof) return 1.0f;
  const core::Skeleton* sk = project.SkeletonFor(clip);
  const int dof = sk ? sk->FindDof(ch.target) : -1;
  if (dof < 0 || !core::IsRotation(sk->dof(dof).kind)) return 1.0f;
  return static_cast<float>(180.0 / std::numbers::pi);
}

KeyEdit SetKeyFrame(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> selection,
                    core::KeyRef active, int frame) {
  KeyEdit edit;
  if (!ValidRef(clip, active)) {
    edit.error = "Key frame: no key selected";
    return edit;
  }
  const float rate = clip.frame_rate;
  if (!(rate > 0.0f)) {
    edit.error = "Key frame: the clip '" + clip.name + "' has no frame rate";
    return edit;
  }
  const core::Curve& curve = clip.channels[active.channel].curve;
  const float t = FrameTime(frame, rate);
  for (int i = 0; i < curve.KeyCount(); ++i) {
    if (i == active.key) continue;
    if (std::abs(static_cast<double>(curve.key(i).time) * rate - frame) < 0.5) {
      edit.error = "Key frame: " + clip.channels[active.channel].target +
                   " already has a key at frame " + std::to_string(frame) + " (key " +
                   std::to_string(i + 1) + "); move or delete that key first";
      return edit;
    }
  }
  core::Key k = curve.key(active.key);
  if (k.time == t) return edit;  // already there: nothing to do
  const float dt = t - k.time;
  k.time = t;
  k.left_handle.x += dt;
  k.right_handle.x += dt;
  // Where every key of the channel lands, by its time before the move.
  core::Curve moved = curve;
  const int new_index = moved.SetKey(active.key, k);
  for (const core::KeyRef& r : selection) {
    if (r == active || !ValidRef(clip, r)) continue;
    if (r.channel != active.channel) {
      edit.selection.push_back(r);
      continue;
    }
    const int i = FindKeyAt(moved, curve.key(r.key).time);
    if (i >= 0) edit.selection.push_back({r.channel, i});
  }
  edit.selection.push_back({active.channel, new_index});
  std::vector<std::unique_ptr<core::Command>> commands;
  commands.push_back(core::SetKeyCommand(clip_index, active.channel, active.key, k));
  edit.command = core::MacroCommand(
      "Move " + KeyName(clip, active) + " to frame " + std::to_string(frame), std::move(commands));
  return edit;
}

KeyEdit SetKeyValue(const core::Project& project, int clip_index,
                    std::span<const core::KeyRef> keys, core::KeyRef active, float display_value) {
  KeyEdit edit;
  if (clip_index < 0 || clip_index >= static_cast<int>(project.clips.size())) {
    edit.error = "Key value: no clip";
    return edit;
  }
  const core::Clip& clip = project.clips[clip_index];
  if (!ValidRef(clip, active)) {
    edit.error = "Key value: no key selected";
    return edit;
  }
  if (!std::isfinite(display_value)) {
    edit.error = "Key value: not a number";
    return edit;
  }
  const float scale = ChannelDisplayScale(project, clip, active.channel);
  const float value = display_value / scale;
  std::vector<core::KeyRef> same_unit;
  int other_unit = 0;
  for (const core::KeyRef& r : keys) {
    if (!ValidRef(clip, r)) continue;
    if (ChannelDisplayScale(project, clip, r.channel) == scale) {
      same_unit.push_back(r);
    } else {
      ++other_unit;
    }
  }
  if (std::find(same_unit.begin(), same_unit.end(), active) == same_unit.end()) {
    same_unit.push_back(active);
  }
  const std::map<int, std::vector<int>> by_channel = ByChannel(clip, same_unit);
  int count = 0;
  for (const auto& [channel, indices] : by_channel) count += static_cast<int>(indices.size());
  const std::string label =
      count == 1 ? "Set value of " + KeyName(clip, active) : "Set value of " + CountKeys(count);
  int changed = 0;
  edit.command = EditKeys(
      clip, clip_index, by_channel,
      [&](core::Key& k) {
        if (k.value == value) return false;
        const float dv = value - k.value;
        k.value = value;
        k.left_handle.y += dv;
        k.right_handle.y += dv;
        return true;
      },
      label, &changed);
  edit.selection.assign(keys.begin(), keys.end());
  if (other_unit > 0) {
    edit.error = "Key value: " + CountKeys(other_unit) + " in " +
                 (scale == 1.0f ? "degrees" : "metres") + " left alone (another unit)";
  }
  return edit;
}

KeyEdit SetKeyHandleType(const core::Clip& clip, int clip_index, std::span<const core::KeyRef> keys,
                         HandleSide side, core::HandleType type) {
  KeyEdit edit;
  const std::map<int, std::vector<int>> by_channel = ByChannel(clip, keys);
  if (by_channel.empty()) {
    edit.error = "Handle type: no keys selected";
    return edit;
  }
  const bool left = side != HandleSide::kRight, right = side != HandleSide::kLeft;
  int count = 0;
  for (const auto& [channel, indices] : by_channel) count += static_cast<int>(indices.size());
  std::string label = std::string(side == HandleSide::kLeft    ? "Set left handles to "
                                  : side == HandleSide::kRight ? "Set right handles to "
                                                               : "Set handle type ") +
                      HandleTypeLabel(type);
  if (count > 1) label += " (" + CountKeys(count) + ")";
  int changed = 0;
  edit.command = EditKeys(
      clip, clip_index, by_channel,
      [&](core::Key& k) {
        const bool change = (left && k.left_type != type) || (right && k.right_type != type);
        if (left) k.left_type = type;
        if (right) k.right_type = type;
        return change;
      },
      label, &changed);
  edit.selection.assign(keys.begin(), keys.end());
  return edit;
}

KeyEdit SetKeyHandle(const core::Project& project, int clip_index, core::KeyRef key, bool left,
                     float frame_offset, float display_value) {
  KeyEdit edit;
  if (clip_index < 0 || clip_index >= static_cast<int>(project.clips.size())) {
    edit.error = "Handle: no clip";
    return edit;
  }
  const core::Clip& clip = project.clips[clip_index];
  if (!ValidRef(clip, key)) {
    edit.error = "Handle: no key selected";
    return edit;
  }
  if (!std::isfinite(frame_offset) || !std::isfinite(display_value) || !(clip.frame_rate > 0.0f)) {
    edit.error = "Handle: not a number";
    return edit;
  }
  const core::Curve& curve = clip.channels[key.channel].curve;
  const core::Key& k = curve.key(key.key);
  const core::HandleType type = left ? k.left_type : k.right_type;
  if (HandleTypeComputed(type)) {
    edit.error = std::string("Handle: the ") + (left ? "left" : "right") + " handle of " +
                 KeyName(clip, key) + " is " + HandleTypeLabel(type) +
                 " (placed by the curve); set its type to Free or Aligned to edit it";
    return edit;
  }
  const float offset = left ? std::min(frame_offset, 0.0f) : std::max(frame_offset, 0.0f);
  const glm::vec2 position(k.time + offset / clip.frame_rate,
                           display_value / ChannelDisplayScale(project, clip, key.channel));
  core::Curve moved = curve;
  moved.MoveHandle(key.key, left, position);
  if (moved.key(key.key) == k) return edit;  // nothing changes
  std::vector<std::unique_ptr<core::Command>> commands;
  commands.push_back(core::SetKeyCommand(clip_index, key.channel, key.key, moved.key(key.key)));
  edit.command = core::MacroCommand(
      std::string("Move the ") + (left ? "left" : "right") + " handle of " + KeyName(clip, key),
      std::move(commands));
  edit.selection = {key};
  return edit;
}

const char* HandleTypeLabel(core::HandleType type) {
  switch (type) {
    case core::HandleType::kFree:
      return "Free";
    case core::HandleType::kAligned:
      return "Aligned";
    case core::HandleType::kVector:
      return "Vector";
    case core::HandleType::kAuto:
      return "Auto";
    case core::HandleType::kAutoClamped:
      return "Auto Clamped";
  }
  return "?";
}

bool HandleTypeComputed(core::HandleType type) {
  return type == core::HandleType::kVector || type == core::HandleType::kAuto ||
         type == core::HandleType::kAutoClamped;
}

}  // namespace kinevo::ui
