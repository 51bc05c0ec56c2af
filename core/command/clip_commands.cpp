// Clip commands: add, remove, set a clip's properties.

#include "core/command/command.h"

#include <algorithm>
#include <cassert>
#include <utility>

#include "core/command/command_checks.h"

namespace kinevo::core {
namespace {

using namespace command_detail;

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

class SetClipLabel final : public Command {
 public:
  SetClipLabel(int clip, std::string label) : clip_(clip), label_(std::move(label)) {}

  Status Apply(Project& p) override {
    if (Status s = CheckClip(p, clip_); !s) return Failed("Clip label", s);
    old_ = p.clips[clip_].label;
    p.clips[clip_].label = label_;
    return Status::Ok();
  }
  void Revert(Project& p) override { p.clips[clip_].label = old_; }
  std::string Label() const override {
    return label_.empty() ? "Clear Clip Label" : "Label Clip '" + label_ + "'";
  }
  // Typing a label is one undo step.
  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetClipLabel*>(&next);
    if (n == nullptr || n->clip_ != clip_) return false;
    label_ = n->label_;
    return true;
  }

 private:
  int clip_;
  std::string label_;
  std::string old_;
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

}  // namespace

std::unique_ptr<Command> AddClipCommand(Clip clip) {
  return std::make_unique<AddClip>(std::move(clip));
}
std::unique_ptr<Command> RemoveClipCommand(int clip) {
  return std::make_unique<RemoveClip>(clip);
}
std::unique_ptr<Command> SetClipLabelCommand(int clip, std::string label) {
  return std::make_unique<SetClipLabel>(clip, std::move(label));
}
std::unique_ptr<Command> SetClipPropertiesCommand(int clip, std::string name, float duration,
                                                  float frame_rate, bool loop) {
  return std::make_unique<SetClipProperties>(clip, std::move(name), duration, frame_rate, loop);
}

}  // namespace kinevo::core
