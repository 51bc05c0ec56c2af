// Commands on a channel's modifier stack and on a clip's Feel rating.
#include <utility>

#include "core/clip/modifier_bake.h"
#include "core/command/command.h"
#include "core/command/command_checks.h"

namespace kinevo::core {
namespace {

using namespace command_detail;

class SetModifiers final : public Command {
 public:
  SetModifiers(int clip, int channel, std::vector<Modifier> stack, std::string label)
      : clip_(clip), channel_(channel), stack_(std::move(stack)), label_(std::move(label)) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Modifiers";
    if (Status s = CheckChannel(p, clip_, channel_); !s) return Failed(kAction, s);
    if (stack_.size() > static_cast<size_t>(kMaxModifiers)) {
      return Failed(kAction,
                    Status::Error(Count(stack_.size(), "modifier") + " exceed the limit of " +
                                  std::to_string(kMaxModifiers)));
    }
    for (size_t i = 0; i < stack_.size(); ++i) {
      if (std::string problem = ModifierProblem(stack_[i]); !problem.empty()) {
        return Failed(kAction,
                      Status::Error("modifier " + std::to_string(i) + " (" +
                                    std::string(ModifierKindName(stack_[i])) + "): " + problem));
      }
    }
    std::vector<Modifier>& target = p.clips[clip_].channels[channel_].modifiers;
    old_ = target;
    target = stack_;
    return Status::Ok();
  }
  void Revert(Project& p) override { p.clips[clip_].channels[channel_].modifiers = old_; }
  std::string Label() const override { return label_; }
  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetModifiers*>(&next);
    if (n == nullptr || n->clip_ != clip_ || n->channel_ != channel_ || n->label_ != label_) {
      return false;
    }
    stack_ = n->stack_;
    return true;
  }

 private:
  int clip_;
  int channel_;
  std::vector<Modifier> stack_;
  std::string label_;
  std::vector<Modifier> old_;
};

class BakeModifiersEdit final : public Command {
 public:
  BakeModifiersEdit(int clip, int channel, float tolerance)
      : clip_(clip), channel_(channel), tolerance_(tolerance) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Bake modifiers";
    if (Status s = CheckChannel(p, clip_, channel_); !s) return Failed(kAction, s);
    if (!(tolerance_ > 0.0f) || !Finite(tolerance_)) {
      return Failed(kAction, Status::Error("the tolerance " + Num(tolerance_) + " must be > 0"));
    }
    const Clip& clip = p.clips[clip_];
    Channel& ch = p.clips[clip_].channels[channel_];
    if (ch.modifiers.empty()) {
      return Failed(kAction, Status::Error("channel '" + ch.target + "' has no modifiers"));
    }
    old_ = ch;
    ch.curve = BakeModifiers(ch, clip.frame_rate, clip.duration, tolerance_);
    ch.modifiers.clear();
    return Status::Ok();
  }
  void Revert(Project& p) override { p.clips[clip_].channels[channel_] = old_; }
  std::string Label() const override { return "Bake Modifiers"; }

 private:
  int clip_;
  int channel_;
  float tolerance_;
  Channel old_;
};

class SetClipFeel final : public Command {
 public:
  SetClipFeel(int clip, int feel) : clip_(clip), feel_(feel) {}

  Status Apply(Project& p) override {
    constexpr const char* kAction = "Clip feel";
    if (Status s = CheckClip(p, clip_); !s) return Failed(kAction, s);
    if (feel_ < 0 || feel_ > 5) {
      return Failed(kAction, Status::Error("the rating " + std::to_string(feel_) +
                                           " is not 1..5 (0 clears it)"));
    }
    old_ = p.clips[clip_].feel;
    p.clips[clip_].feel = feel_;
    return Status::Ok();
  }
  void Revert(Project& p) override { p.clips[clip_].feel = old_; }
  std::string Label() const override {
    return feel_ == 0 ? "Clear Clip Feel" : "Rate Clip Feel " + std::to_string(feel_);
  }
  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetClipFeel*>(&next);
    if (n == nullptr || n->clip_ != clip_) return false;
    feel_ = n->feel_;
    return true;
  }

 private:
  int clip_;
  int feel_;
  int old_ = 0;
};

}  // namespace

std::unique_ptr<Command> SetModifiersCommand(int clip, int channel, std::vector<Modifier> stack,
                                             std::string label) {
  return std::make_unique<SetModifiers>(clip, channel, std::move(stack), std::move(label));
}
std::unique_ptr<Command> BakeModifiersCommand(int clip, int channel, float tolerance) {
  return std::make_unique<BakeModifiersEdit>(clip, channel, tolerance);
}
std::unique_ptr<Command> SetClipFeelCommand(int clip, int feel) {
  return std::make_unique<SetClipFeel>(clip, feel);
}

}  // namespace kinevo::core
