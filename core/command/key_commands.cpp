// Key and curve commands: insert, set, remove and move keys, replace a curve.

#include "core/command/command.h"

#include <algorithm>
#include <cassert>
#include <map>
#include <utility>

#include "core/curve/key_move.h"
#include "core/command/command_checks.h"

namespace kinevo::core {
namespace {

using namespace command_detail;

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
      clip.channels.push_back(Channel{target_, kind_, Curve{}, {}});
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

}  // namespace kinevo::core
