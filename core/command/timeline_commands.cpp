// Timeline commands: strips, tracks and the range.

#include "core/command/command.h"

#include <utility>

#include "core/command/command_checks.h"

namespace kinevo::core {
namespace {

using namespace command_detail;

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

}  // namespace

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

}  // namespace kinevo::core
