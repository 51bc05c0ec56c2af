#include "core/command/command.h"

#include <cassert>
#include <utility>

// The undo stack and MacroCommand; the commands themselves live in
// key_commands.cpp, clip_commands.cpp, scene_commands.cpp and
// timeline_commands.cpp, their shared checks in command_checks.h.

namespace kinevo::core {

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

namespace {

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

std::unique_ptr<Command> MacroCommand(std::string label,
                                      std::vector<std::unique_ptr<Command>> commands) {
  return std::make_unique<Macro>(std::move(label), std::move(commands));
}

}  // namespace kinevo::core
