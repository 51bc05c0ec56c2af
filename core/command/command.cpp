#include "core/command/command.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "core/curve/key_move.h"

namespace kinevo::core {

// ---- UndoStack ----------------------------------------------------------

Status UndoStack::Execute(Project& project, std::unique_ptr<Command> command, bool merge) {
  assert(command != nullptr);
  // Only a command continuing the latest edit merges: after an undo the next
  // edit starts a new step even if it is of the same kind.
  const bool can_merge = merge && cursor_ > 0 && cursor_ == commands_.size();
  if (Status s = command->Apply(project); !s) return s;
  ++revision_;
  commands_.resize(cursor_);  // a new edit drops the redo history
  if (can_merge && commands_.back()->MergeWith(*command)) return Status::Ok();
  commands_.push_back(std::move(command));
  ++cursor_;
  if (commands_.size() > max_depth_) {
    const size_t drop = commands_.size() - max_depth_;
    commands_.erase(commands_.begin(), commands_.begin() + static_cast<std::ptrdiff_t>(drop));
    cursor_ -= drop;
  }
  return Status::Ok();
}

bool UndoStack::Undo(Project& project) {
  if (!CanUndo()) return false;
  commands_[--cursor_]->Revert(project);
  ++revision_;
  return true;
}

bool UndoStack::Redo(Project& project) {
  if (!CanRedo()) return false;
  // The project is exactly as it was when the command first succeeded, so it
  // succeeds again; a failure here means something edited the project behind
  // the stack's back.
  const Status s = commands_[cursor_]->Apply(project);
  assert(s.ok());
  if (!s.ok()) return false;
  ++cursor_;
  ++revision_;
  return true;
}

void UndoStack::Clear() {
  commands_.clear();
  cursor_ = 0;
  ++revision_;
}

std::string UndoStack::UndoLabel() const {
  return CanUndo() ? commands_[cursor_ - 1]->Label() : std::string();
}

std::string UndoStack::RedoLabel() const {
  return CanRedo() ? commands_[cursor_]->Label() : std::string();
}

// ---- Edits --------------------------------------------------------------

namespace {

// A number as messages show it ("0.5", not "0.500000").
std::string Num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
  return buf;
}

std::string Count(size_t n, const char* noun) {
  return std::to_string(n) + " " + noun + (n == 1 ? "" : "s");
}

bool Finite(float v) {
  return std::isfinite(v);
}
bool Finite(const glm::vec2& v) {
  return Finite(v.x) && Finite(v.y);
}
bool Finite(const glm::vec3& v) {
  return Finite(v.x) && Finite(v.y) && Finite(v.z);
}

bool FiniteKey(const Key& k) {
  return Finite(k.time) && Finite(k.value) && Finite(k.left_handle) && Finite(k.right_handle);
}

Status CheckClip(const Project& p, int clip) {
  if (clip < 0 || clip >= static_cast<int>(p.clips.size())) {
    return Status::Error("clip " + std::to_string(clip) + " does not exist (the project has " +
                         Count(p.clips.size(), "clip") + ")");
  }
  return Status::Ok();
}

Status CheckChannel(const Project& p, int clip, int channel) {
  if (Status s = CheckClip(p, clip); !s) return s;
  const Clip& c = p.clips[clip];
  if (channel < 0 || channel >= static_cast<int>(c.channels.size())) {
    return Status::Error("clip '" + c.name + "' has no channel " + std::to_string(channel) +
                         " (it has " + Count(c.channels.size(), "channel") + ")");
  }
  return Status::Ok();
}

Status CheckKey(const Project& p, int clip, int channel, int key) {
  if (Status s = CheckChannel(p, clip, channel); !s) return s;
  const Channel& ch = p.clips[clip].channels[channel];
  if (key < 0 || key >= ch.curve.KeyCount()) {
    return Status::Error("channel '" + ch.target + "' of clip '" + p.clips[clip].name +
                         "' has no key " + std::to_string(key) + " (it has " +
                         Count(static_cast<size_t>(ch.curve.KeyCount()), "key") + ")");
  }
  return Status::Ok();
}

Status CheckTrack(const Project& p, int track) {
  const auto& tracks = p.timeline.tracks;
  if (track < 0 || track >= static_cast<int>(tracks.size())) {
    return Status::Error("timeline track " + std::to_string(track) +
                         " does not exist (the timeline has " + Count(tracks.size(), "track") +
                         ")");
  }
  return Status::Ok();
}

Status CheckStrip(const Project& p, int track, int strip) {
  if (Status s = CheckTrack(p, track); !s) return s;
  const Track& t = p.timeline.tracks[track];
  if (strip < 0 || strip >= static_cast<int>(t.strips.size())) {
    return Status::Error("timeline track '" + t.name + "' has no strip " + std::to_string(strip) +
                         " (it has " + Count(t.strips.size(), "strip") + ")");
  }
  return Status::Ok();
}

// A strip about to enter the timeline: valid numbers and an existing clip.
Status CheckNewStrip(const Project& p, const ClipStrip& strip) {
  if (p.FindClip(strip.clip) < 0) return Status::Error("clip '" + strip.clip + "' does not exist");
  if (Status s = ValidateStrip(strip); !s) {
    return Status::Error("strip of clip '" + strip.clip + "': " + s.message());
  }
  return Status::Ok();
}

// The clip-level numbers by the clip module's own rules (positive duration and
// rate, a sane frame count), checked on a channel-less copy.
Status CheckClipNumbers(const std::string& name, float duration, float frame_rate) {
  Clip numbers;
  numbers.name = name;
  numbers.duration = duration;
  numbers.frame_rate = frame_rate;
  return ValidateClip(numbers, Skeleton());
}

Status CheckWeight(float weight) {
  if (!(weight >= 0.0f && weight <= 1.0f)) {
    return Status::Error("weight " + Num(weight) + " must lie in [0, 1]");
  }
  return Status::Ok();
}

Status CheckCurve(const Curve& curve) {
  for (int i = 0; i < curve.KeyCount(); ++i) {
    if (!FiniteKey(curve.key(i)))
      return Status::Error("key " + std::to_string(i) + " is not finite");
    if (i > 0 && !(curve.key(i).time > curve.key(i - 1).time)) {
      return Status::Error("key " + std::to_string(i) + " at " + Num(curve.key(i).time) +
                           " s does not come after key " + std::to_string(i - 1));
    }
  }
  return Status::Ok();
}

// Position at which a strip starting at `start` is inserted so the track
// stays sorted by start (after strips with the same start).
int SortedInsertIndex(const std::vector<ClipStrip>& strips, float start) {
  const auto it = std::upper_bound(strips.begin(), strips.end(), start,
                                   [](float s, const ClipStrip& strip) { return s < strip.start; });
  return static_cast<int>(it - strips.begin());
}

Status Failed(const char* action, const Status& why) {
  return Status::Error(std::string(action) + ": " + why.message());
}

// ---- Keys and curves ----

class InsertKey final : public Command {
 public:
  InsertKey(int clip, std::string target, ChannelKind kind, Key key)
      : clip_(clip), target_(std::move(target)), kind_(kind), key_(key) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Insert key";
    if (Status s = CheckClip(p, clip_); !s) return Failed(kAction, s);
    if (!FiniteKey(key_)) return Failed(kAction, Status::Error("the key is not finite"));
    if (target_.empty()) return Failed(kAction, Status::Error("the channel has no name"));
    Clip& clip = p.clips[clip_];
    channel_ = clip.FindChannel(target_, kind_);
    created_ = channel_ < 0;
    if (created_) {
      if (kind_ == ChannelKind::kDof) {
        const Skeleton* skeleton = p.SkeletonFor(clip);
        if (skeleton == nullptr) {
          return Failed(kAction, Status::Error("clip '" + clip.name + "' has no character '" +
                                               clip.character + "' in the scene"));
        }
        if (skeleton->FindDof(target_) < 0) {
          return Failed(kAction, Status::Error("character '" + clip.character + "' has no DOF '" +
                                               target_ + "'"));
        }
      }
      clip.channels.push_back(Channel{target_, kind_, Curve{}});
      channel_ = static_cast<int>(clip.channels.size()) - 1;
    } else {
      before_ = clip.channels[channel_].curve;
    }
    clip.channels[channel_].curve.InsertKey(key_);
    return Status::Ok();
  }

  void Revert(Project& p) override {
    Clip& clip = p.clips[clip_];
    if (created_) {
      assert(channel_ == static_cast<int>(clip.channels.size()) - 1);
      clip.channels.pop_back();
    } else {
      clip.channels[channel_].curve = before_;
    }
  }

  std::string Label() const override { return "Insert Key " + target_; }

 private:
  int clip_;
  std::string target_;
  ChannelKind kind_;
  Key key_;
  int channel_ = -1;
  bool created_ = false;
  Curve before_;  // the whole curve: inserting recalculates the neighbours' handles
};

// Replaces one channel's curve with whatever `edit` makes of it, keeping the
// whole previous curve for undo (editing a key recalculates the handles of
// its neighbours, so the old key alone would not restore them).
class CurveEdit : public Command {
 public:
  CurveEdit(int clip, int channel) : clip_(clip), channel_(channel) {}

  void Revert(Project& p) override { p.clips[clip_].channels[channel_].curve = before_; }

 protected:
  Curve& Begin(Project& p) {
    Curve& curve = p.clips[clip_].channels[channel_].curve;
    before_ = curve;
    return curve;
  }

  int clip_;
  int channel_;

 private:
  Curve before_;
};

class SetKey final : public CurveEdit {
 public:
  SetKey(int clip, int channel, int key_index, Key key)
      : CurveEdit(clip, channel), key_index_(key_index), key_(key) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Set key";
    if (Status s = CheckKey(p, clip_, channel_, key_index_); !s) return Failed(kAction, s);
    if (!FiniteKey(key_)) return Failed(kAction, Status::Error("the key is not finite"));
    Begin(p).SetKey(key_index_, key_);
    return Status::Ok();
  }
  std::string Label() const override { return "Set Key"; }

 private:
  int key_index_;
  Key key_;
};

class RemoveKey final : public CurveEdit {
 public:
  RemoveKey(int clip, int channel, int key_index)
      : CurveEdit(clip, channel), key_index_(key_index) {}

  Status Apply(Project& p) override {
    if (Status s = CheckKey(p, clip_, channel_, key_index_); !s) return Failed("Delete key", s);
    Begin(p).RemoveKey(key_index_);
    return Status::Ok();
  }
  std::string Label() const override { return "Delete Key"; }

 private:
  int key_index_;
};

class SetCurve final : public CurveEdit {
 public:
  SetCurve(int clip, int channel, Curve curve)
      : CurveEdit(clip, channel), curve_(std::move(curve)) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Set curve";
    if (Status s = CheckChannel(p, clip_, channel_); !s) return Failed(kAction, s);
    if (Status s = CheckCurve(curve_); !s) return Failed(kAction, s);
    Begin(p) = curve_;
    return Status::Ok();
  }
  std::string Label() const override { return "Set Curve"; }

 private:
  Curve curve_;
};

class MoveKeyEdit final : public Command {
 public:
  MoveKeyEdit(int clip, std::vector<KeyRef> keys, float dt, float dv)
      : clip_(clip), keys_(std::move(keys)), dt_(dt), dv_(dv) {}

  Status Apply(Project& p) override {
    if (applied_) {
      // Redo: restore the recorded result. After merging, the result of
      // several drags is not what one move by the summed delta computes
      // (float addition does not associate), so it is never recomputed.
      for (const auto& [channel, curve] : after_) p.clips[clip_].channels[channel].curve = curve;
      return Status::Ok();
    }
    constexpr const char* kAction = "Move keys";
    if (keys_.empty()) return Failed(kAction, Status::Error("no keys selected"));
    if (!Finite(dt_) || !Finite(dv_))
      return Failed(kAction, Status::Error("the offset is not finite"));
    std::map<int, std::vector<int>> by_channel;
    for (const KeyRef& ref : keys_) {
      if (Status s = CheckKey(p, clip_, ref.channel, ref.key); !s) return Failed(kAction, s);
      std::vector<int>& list = by_channel[ref.channel];
      if (std::find(list.begin(), list.end(), ref.key) != list.end()) {
        return Failed(kAction, Status::Error("key " + std::to_string(ref.key) + " of channel " +
                                             std::to_string(ref.channel) + " is listed twice"));
      }
      list.push_back(ref.key);
    }
    before_.clear();
    after_.clear();
    for (auto& [channel, indices] : by_channel) {
      Curve& curve = p.clips[clip_].channels[channel].curve;
      // The one key-move rule (core/curve/key_move.h); the indices were checked above.
      Expected<Curve> moved = MoveKeys(curve, indices, dt_, dv_);
      assert(moved.ok());
      before_.emplace_back(channel, curve);
      curve = std::move(moved).value();
      after_.emplace_back(channel, curve);
    }
    applied_ = true;
    return Status::Ok();
  }

  void Revert(Project& p) override {
    for (const auto& [channel, curve] : before_) p.clips[clip_].channels[channel].curve = curve;
  }

  std::string Label() const override { return "Move Keys"; }

  bool MergeWith(const Command& next) override {
    const auto* move = dynamic_cast<const MoveKeyEdit*>(&next);
    if (move == nullptr || move->clip_ != clip_ || move->keys_ != keys_) return false;
    after_ = move->after_;
    dt_ += move->dt_;
    dv_ += move->dv_;
    return true;
  }

 private:
  int clip_;
  std::vector<KeyRef> keys_;
  float dt_;
  float dv_;
  bool applied_ = false;
  std::vector<std::pair<int, Curve>> before_;
  std::vector<std::pair<int, Curve>> after_;
};

// ---- Clips ----

class AddClip final : public Command {
 public:
  explicit AddClip(Clip clip) : clip_(std::move(clip)) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Add clip";
    if (clip_.name.empty()) return Failed(kAction, Status::Error("the clip has no name"));
    if (p.FindClip(clip_.name) >= 0) {
      return Failed(kAction, Status::Error("a clip named '" + clip_.name + "' already exists"));
    }
    const Skeleton* skeleton = p.SkeletonFor(clip_);
    const Skeleton none;
    if (skeleton == nullptr) {
      for (const Channel& ch : clip_.channels) {
        if (ch.kind == ChannelKind::kDof) {
          return Failed(kAction, Status::Error("clip '" + clip_.name + "': character '" +
                                               clip_.character + "' is not in the scene"));
        }
      }
      skeleton = &none;
    }
    if (Status s = ValidateClip(clip_, *skeleton); !s) return Failed(kAction, s);
    p.clips.push_back(clip_);
    return Status::Ok();
  }

  void Revert(Project& p) override { p.clips.pop_back(); }
  std::string Label() const override { return "Add Clip " + clip_.name; }

 private:
  Clip clip_;
};

class RemoveClip final : public Command {
 public:
  explicit RemoveClip(int clip) : clip_(clip) {}

  Status Apply(Project& p) override {
    if (Status s = CheckClip(p, clip_); !s) return Failed("Delete clip", s);
    removed_ = std::move(p.clips[clip_]);
    p.clips.erase(p.clips.begin() + clip_);
    // Strips playing the clip go with it (and come back on undo).
    tracks_before_.clear();
    for (int k = 0; k < static_cast<int>(p.timeline.tracks.size()); ++k) {
      std::vector<ClipStrip>& strips = p.timeline.tracks[k].strips;
      const auto uses = [&](const ClipStrip& s) { return s.clip == removed_.name; };
      if (std::none_of(strips.begin(), strips.end(), uses)) continue;
      tracks_before_.emplace_back(k, strips);
      strips.erase(std::remove_if(strips.begin(), strips.end(), uses), strips.end());
    }
    return Status::Ok();
  }

  void Revert(Project& p) override {
    for (auto& [track, strips] : tracks_before_) p.timeline.tracks[track].strips = strips;
    p.clips.insert(p.clips.begin() + clip_, removed_);
  }

  std::string Label() const override { return "Delete Clip"; }

 private:
  int clip_;
  Clip removed_;
  std::vector<std::pair<int, std::vector<ClipStrip>>> tracks_before_;
};

class SetClipProperties final : public Command {
 public:
  SetClipProperties(int clip, std::string name, float duration, float frame_rate, bool loop)
      : clip_(clip),
        name_(std::move(name)),
        duration_(duration),
        frame_rate_(frame_rate),
        loop_(loop) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Clip properties";
    if (Status s = CheckClip(p, clip_); !s) return Failed(kAction, s);
    if (name_.empty()) return Failed(kAction, Status::Error("the clip needs a name"));
    const int same_name = p.FindClip(name_);
    if (same_name >= 0 && same_name != clip_) {
      return Failed(kAction, Status::Error("a clip named '" + name_ + "' already exists"));
    }
    if (Status s = CheckClipNumbers(name_, duration_, frame_rate_); !s) return Failed(kAction, s);
    Clip& clip = p.clips[clip_];
    old_name_ = clip.name;
    old_duration_ = clip.duration;
    old_frame_rate_ = clip.frame_rate;
    old_loop_ = clip.loop;
    // A rename follows into the strips that play the clip.
    renamed_.clear();
    if (name_ != old_name_) {
      for (int k = 0; k < static_cast<int>(p.timeline.tracks.size()); ++k) {
        std::vector<ClipStrip>& strips = p.timeline.tracks[k].strips;
        for (int s = 0; s < static_cast<int>(strips.size()); ++s) {
          if (strips[s].clip != old_name_) continue;
          strips[s].clip = name_;
          renamed_.emplace_back(k, s);
        }
      }
    }
    clip.name = name_;
    clip.duration = duration_;
    clip.frame_rate = frame_rate_;
    clip.loop = loop_;
    return Status::Ok();
  }

  void Revert(Project& p) override {
    Clip& clip = p.clips[clip_];
    clip.name = old_name_;
    clip.duration = old_duration_;
    clip.frame_rate = old_frame_rate_;
    clip.loop = old_loop_;
    for (const auto& [track, strip] : renamed_)
      p.timeline.tracks[track].strips[strip].clip = old_name_;
  }

  std::string Label() const override { return "Clip Properties"; }

  // Scrubbing duration or rate merges; a rename is a step of its own.
  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetClipProperties*>(&next);
    if (n == nullptr || n->clip_ != clip_ || n->name_ != name_ || name_ != old_name_) return false;
    duration_ = n->duration_;
    frame_rate_ = n->frame_rate_;
    loop_ = n->loop_;
    return true;
  }

 private:
  int clip_;
  std::string name_;
  float duration_;
  float frame_rate_;
  bool loop_;
  std::string old_name_;
  float old_duration_ = 0.0f;
  float old_frame_rate_ = 0.0f;
  bool old_loop_ = false;
  std::vector<std::pair<int, int>> renamed_;  // (track, strip) renamed with the clip
};

// ---- Scene ----

class SetNodeTransform final : public Command {
 public:
  SetNodeTransform(int node, glm::vec3 position, glm::quat rotation, glm::vec3 scale)
      : node_(node), position_(position), rotation_(rotation), scale_(scale) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Transform";
    const auto& nodes = p.scene.nodes;
    if (node_ < 0 || node_ >= static_cast<int>(nodes.size())) {
      return Failed(kAction, Status::Error("node " + std::to_string(node_) +
                                           " does not exist (the scene has " +
                                           Count(nodes.size(), "node") + ")"));
    }
    const bool finite = Finite(position_) && Finite(scale_) && Finite(rotation_.w) &&
                        Finite(rotation_.x) && Finite(rotation_.y) && Finite(rotation_.z);
    if (!finite) return Failed(kAction, Status::Error("the transform is not finite"));
    if (std::abs(glm::length(rotation_) - 1.0f) > 1e-3f) {
      return Failed(kAction, Status::Error("the rotation is not a unit quaternion"));
    }
    Node& n = p.scene.nodes[node_];
    old_position_ = n.position;
    old_rotation_ = n.rotation;
    old_scale_ = n.scale;
    n.position = position_;
    n.rotation = rotation_;
    n.scale = scale_;
    return Status::Ok();
  }

  void Revert(Project& p) override {
    Node& n = p.scene.nodes[node_];
    n.position = old_position_;
    n.rotation = old_rotation_;
    n.scale = old_scale_;
  }

  std::string Label() const override { return "Transform"; }

  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetNodeTransform*>(&next);
    if (n == nullptr || n->node_ != node_) return false;
    position_ = n->position_;
    rotation_ = n->rotation_;
    scale_ = n->scale_;
    return true;
  }

 private:
  int node_;
  glm::vec3 position_;
  glm::quat rotation_;
  glm::vec3 scale_;
  glm::vec3 old_position_{0.0f};
  glm::quat old_rotation_{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 old_scale_{1.0f};
};

class SetDofDefault final : public Command {
 public:
  SetDofDefault(int character, int dof, float value)
      : character_(character), dof_(dof), value_(value) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Set rest value";
    const auto& characters = p.scene.characters;
    if (character_ < 0 || character_ >= static_cast<int>(characters.size())) {
      return Failed(kAction, Status::Error("character " + std::to_string(character_) +
                                           " does not exist (the scene has " +
                                           Count(characters.size(), "character") + ")"));
    }
    Skeleton& skeleton = p.scene.characters[character_].skeleton;
    if (dof_ < 0 || dof_ >= skeleton.DofCount()) {
      return Failed(kAction,
                    Status::Error("character '" + characters[character_].name + "' has no DOF " +
                                  std::to_string(dof_) + " (it has " +
                                  Count(static_cast<size_t>(skeleton.DofCount()), "DOF") + ")"));
    }
    Dof& dof = skeleton.mutable_dof(dof_);
    if (!(value_ >= dof.min && value_ <= dof.max)) {
      return Failed(kAction, Status::Error("value " + Num(value_) + " lies outside the limits [" +
                                           Num(dof.min) + ", " + Num(dof.max) + "] of DOF '" +
                                           dof.name + "'"));
    }
    old_ = dof.default_value;
    dof.default_value = value_;
    return Status::Ok();
  }

  void Revert(Project& p) override {
    p.scene.characters[character_].skeleton.mutable_dof(dof_).default_value = old_;
  }

  std::string Label() const override { return "Set Rest Value"; }

  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetDofDefault*>(&next);
    if (n == nullptr || n->character_ != character_ || n->dof_ != dof_) return false;
    value_ = n->value_;
    return true;
  }

 private:
  int character_;
  int dof_;
  float value_;
  float old_ = 0.0f;
};

// ---- Timeline ----

class AddStrip final : public Command {
 public:
  AddStrip(int track, ClipStrip strip) : track_(track), strip_(std::move(strip)) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Add strip";
    if (Status s = CheckTrack(p, track_); !s) return Failed(kAction, s);
    if (Status s = CheckNewStrip(p, strip_); !s) return Failed(kAction, s);
    std::vector<ClipStrip>& strips = p.timeline.tracks[track_].strips;
    index_ = SortedInsertIndex(strips, strip_.start);
    strips.insert(strips.begin() + index_, strip_);
    return Status::Ok();
  }

  void Revert(Project& p) override {
    std::vector<ClipStrip>& strips = p.timeline.tracks[track_].strips;
    strips.erase(strips.begin() + index_);
  }

  std::string Label() const override { return "Add Strip " + strip_.clip; }

 private:
  int track_;
  ClipStrip strip_;
  int index_ = 0;
};

class SetStrip final : public Command {
 public:
  SetStrip(int track, int strip, ClipStrip value)
      : track_(track), strip_(strip), value_(std::move(value)) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Edit strip";
    if (Status s = CheckStrip(p, track_, strip_); !s) return Failed(kAction, s);
    if (Status s = CheckNewStrip(p, value_); !s) return Failed(kAction, s);
    std::vector<ClipStrip>& strips = p.timeline.tracks[track_].strips;
    old_ = strips[strip_];
    // Re-sorted: the strip may move past its neighbours.
    strips.erase(strips.begin() + strip_);
    index_ = SortedInsertIndex(strips, value_.start);
    strips.insert(strips.begin() + index_, value_);
    return Status::Ok();
  }

  void Revert(Project& p) override {
    std::vector<ClipStrip>& strips = p.timeline.tracks[track_].strips;
    strips.erase(strips.begin() + index_);
    strips.insert(strips.begin() + strip_, old_);
  }

  std::string Label() const override { return "Edit Strip"; }

  // Dragging a strip: the next edit addresses the strip where this one left
  // it. Applying the last value to the original state gives the same order
  // as the sequence did, because the other strips never change order.
  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetStrip*>(&next);
    if (n == nullptr || n->track_ != track_ || n->strip_ != index_) return false;
    value_ = n->value_;
    index_ = n->index_;
    return true;
  }

 private:
  int track_;
  int strip_;
  ClipStrip value_;
  ClipStrip old_;
  int index_ = 0;  // where the strip is after Apply
};

class RemoveStrip final : public Command {
 public:
  RemoveStrip(int track, int strip) : track_(track), strip_(strip) {}

  Status Apply(Project& p) override {
    if (Status s = CheckStrip(p, track_, strip_); !s) return Failed("Delete strip", s);
    std::vector<ClipStrip>& strips = p.timeline.tracks[track_].strips;
    old_ = strips[strip_];
    strips.erase(strips.begin() + strip_);
    return Status::Ok();
  }

  void Revert(Project& p) override {
    std::vector<ClipStrip>& strips = p.timeline.tracks[track_].strips;
    strips.insert(strips.begin() + strip_, old_);
  }

  std::string Label() const override { return "Delete Strip"; }

 private:
  int track_;
  int strip_;
  ClipStrip old_;
};

class AddTrack final : public Command {
 public:
  explicit AddTrack(Track track) : track_(std::move(track)) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Add track";
    if (p.scene.FindCharacter(track_.character) < 0) {
      return Failed(kAction,
                    Status::Error("character '" + track_.character + "' is not in the scene"));
    }
    if (Status s = CheckWeight(track_.weight); !s) return Failed(kAction, s);
    for (size_t i = 0; i < track_.strips.size(); ++i) {
      if (Status s = CheckNewStrip(p, track_.strips[i]); !s) return Failed(kAction, s);
      if (i > 0 && track_.strips[i].start < track_.strips[i - 1].start) {
        return Failed(kAction, Status::Error("strips must be sorted by start (strip " +
                                             std::to_string(i) + ")"));
      }
    }
    p.timeline.tracks.push_back(track_);
    return Status::Ok();
  }

  void Revert(Project& p) override { p.timeline.tracks.pop_back(); }
  std::string Label() const override { return "Add Track " + track_.name; }

 private:
  Track track_;
};

class RemoveTrack final : public Command {
 public:
  explicit RemoveTrack(int track) : track_(track) {}

  Status Apply(Project& p) override {
    if (Status s = CheckTrack(p, track_); !s) return Failed("Delete track", s);
    auto& tracks = p.timeline.tracks;
    old_ = std::move(tracks[track_]);
    tracks.erase(tracks.begin() + track_);
    return Status::Ok();
  }

  void Revert(Project& p) override {
    auto& tracks = p.timeline.tracks;
    tracks.insert(tracks.begin() + track_, old_);
  }

  std::string Label() const override { return "Delete Track"; }

 private:
  int track_;
  Track old_;
};

class SetTrackProperties final : public Command {
 public:
  SetTrackProperties(int track, std::string name, float weight, bool mute)
      : track_(track), name_(std::move(name)), weight_(weight), mute_(mute) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Track properties";
    if (Status s = CheckTrack(p, track_); !s) return Failed(kAction, s);
    if (Status s = CheckWeight(weight_); !s) return Failed(kAction, s);
    Track& t = p.timeline.tracks[track_];
    old_name_ = t.name;
    old_weight_ = t.weight;
    old_mute_ = t.mute;
    t.name = name_;
    t.weight = weight_;
    t.mute = mute_;
    return Status::Ok();
  }

  void Revert(Project& p) override {
    Track& t = p.timeline.tracks[track_];
    t.name = old_name_;
    t.weight = old_weight_;
    t.mute = old_mute_;
  }

  std::string Label() const override { return "Track Properties"; }

  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetTrackProperties*>(&next);
    if (n == nullptr || n->track_ != track_) return false;
    name_ = n->name_;
    weight_ = n->weight_;
    mute_ = n->mute_;
    return true;
  }

 private:
  int track_;
  std::string name_;
  float weight_;
  bool mute_;
  std::string old_name_;
  float old_weight_ = 1.0f;
  bool old_mute_ = false;
};

class SetTimelineRange final : public Command {
 public:
  SetTimelineRange(float start, float end, float frame_rate, PlayMode mode)
      : start_(start), end_(end), frame_rate_(frame_rate), mode_(mode) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Timeline range";
    if (!Finite(start_) || !Finite(end_) || !(end_ > start_)) {
      return Failed(kAction, Status::Error("the range [" + Num(start_) + ", " + Num(end_) +
                                           "] needs end > start"));
    }
    if (!(frame_rate_ > 0.0f) || !Finite(frame_rate_)) {
      return Failed(kAction, Status::Error("frame rate " + Num(frame_rate_) + " must be > 0"));
    }
    Timeline& t = p.timeline;
    old_start_ = t.start;
    old_end_ = t.end;
    old_frame_rate_ = t.frame_rate;
    old_mode_ = t.mode;
    t.start = start_;
    t.end = end_;
    t.frame_rate = frame_rate_;
    t.mode = mode_;
    return Status::Ok();
  }

  void Revert(Project& p) override {
    Timeline& t = p.timeline;
    t.start = old_start_;
    t.end = old_end_;
    t.frame_rate = old_frame_rate_;
    t.mode = old_mode_;
  }

  std::string Label() const override { return "Timeline Range"; }

  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetTimelineRange*>(&next);
    if (n == nullptr) return false;
    start_ = n->start_;
    end_ = n->end_;
    frame_rate_ = n->frame_rate_;
    mode_ = n->mode_;
    return true;
  }

 private:
  float start_;
  float end_;
  float frame_rate_;
  PlayMode mode_;
  float old_start_ = 0.0f;
  float old_end_ = 0.0f;
  float old_frame_rate_ = 0.0f;
  PlayMode old_mode_ = PlayMode::kLoop;
};

// ---- Grouping ----

class Macro final : public Command {
 public:
  Macro(std::string label, std::vector<std::unique_ptr<Command>> commands)
      : label_(std::move(label)), commands_(std::move(commands)) {}

  Status Apply(Project& p) override {
    if (commands_.empty()) return Status::Error(label_ + ": nothing to do");
    for (size_t i = 0; i < commands_.size(); ++i) {
      if (Status s = commands_[i]->Apply(p); !s) {
        // All or nothing: take back the steps already made.
        for (size_t j = i; j-- > 0;) commands_[j]->Revert(p);
        return Status::Error(label_ + " (step " + std::to_string(i + 1) + " of " +
                             std::to_string(commands_.size()) + "): " + s.message());
      }
    }
    return Status::Ok();
  }

  void Revert(Project& p) override {
    for (size_t j = commands_.size(); j-- > 0;) commands_[j]->Revert(p);
  }

  std::string Label() const override { return label_; }

 private:
  std::string label_;
  std::vector<std::unique_ptr<Command>> commands_;
};

}  // namespace

std::unique_ptr<Command> InsertKeyCommand(int clip, std::string target, ChannelKind kind, Key key) {
  return std::make_unique<InsertKey>(clip, std::move(target), kind, key);
}
std::unique_ptr<Command> SetKeyCommand(int clip, int channel, int key_index, Key key) {
  return std::make_unique<SetKey>(clip, channel, key_index, key);
}
std::unique_ptr<Command> RemoveKeyCommand(int clip, int channel, int key_index) {
  return std::make_unique<RemoveKey>(clip, channel, key_index);
}
std::unique_ptr<Command> MoveKeysCommand(int clip, std::vector<KeyRef> keys, float dt, float dv) {
  return std::make_unique<MoveKeyEdit>(clip, std::move(keys), dt, dv);
}
std::unique_ptr<Command> SetCurveCommand(int clip, int channel, Curve curve) {
  return std::make_unique<SetCurve>(clip, channel, std::move(curve));
}
std::unique_ptr<Command> AddClipCommand(Clip clip) {
  return std::make_unique<AddClip>(std::move(clip));
}
std::unique_ptr<Command> RemoveClipCommand(int clip) {
  return std::make_unique<RemoveClip>(clip);
}
std::unique_ptr<Command> SetClipPropertiesCommand(int clip, std::string name, float duration,
                                                  float frame_rate, bool loop) {
  return std::make_unique<SetClipProperties>(clip, std::move(name), duration, frame_rate, loop);
}
std::unique_ptr<Command> SetNodeTransformCommand(int node, glm::vec3 position, glm::quat rotation,
                                                 glm::vec3 scale) {
  return std::make_unique<SetNodeTransform>(node, position, rotation, scale);
}
std::unique_ptr<Command> SetDofDefaultCommand(int character, int dof, float value) {
  return std::make_unique<SetDofDefault>(character, dof, value);
}
std::unique_ptr<Command> AddStripCommand(int track, ClipStrip strip) {
  return std::make_unique<AddStrip>(track, std::move(strip));
}
std::unique_ptr<Command> SetStripCommand(int track, int strip, ClipStrip value) {
  return std::make_unique<SetStrip>(track, strip, std::move(value));
}
std::unique_ptr<Command> RemoveStripCommand(int track, int strip) {
  return std::make_unique<RemoveStrip>(track, strip);
}
std::unique_ptr<Command> AddTrackCommand(Track track) {
  return std::make_unique<AddTrack>(std::move(track));
}
std::unique_ptr<Command> RemoveTrackCommand(int track) {
  return std::make_unique<RemoveTrack>(track);
}
std::unique_ptr<Command> SetTrackPropertiesCommand(int track, std::string name, float weight,
                                                   bool mute) {
  return std::make_unique<SetTrackProperties>(track, std::move(name), weight, mute);
}
std::unique_ptr<Command> SetTimelineRangeCommand(float start, float end, float frame_rate,
                                                 PlayMode mode) {
  return std::make_unique<SetTimelineRange>(start, end, frame_rate, mode);
}
std::unique_ptr<Command> MacroCommand(std::string label,
                                      std::vector<std::unique_ptr<Command>> commands) {
  return std::make_unique<Macro>(std::move(label), std::move(commands));
}

}  // namespace kinevo::core
