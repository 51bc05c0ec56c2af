// Commands and the undo/redo stack. Every edit of a Project goes through a
// Command pushed on an UndoStack, so that undo restores the exact previous
// state (bit for bit: tests compare whole projects with ==).
//
// A command stores what it needs to undo itself when it is first applied.
// Apply() may fail (bad index, name clash); a failed command changes nothing
// and is not pushed.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/project/project.h"

namespace kinevo::core {

class Command {
 public:
  virtual ~Command() = default;
  // Applies the edit. On failure the project is unchanged.
  virtual Status Apply(Project& project) = 0;
  // Restores the state from before Apply(). Only called after a successful Apply().
  virtual void Revert(Project& project) = 0;
  // Shown in Edit > Undo "<label>".
  virtual std::string Label() const = 0;
  // Consecutive commands of the same kind on the same thing (dragging a key,
  // scrubbing a slider) may merge into one undo step. Return true after
  // absorbing `next` (already applied) into this command.
  virtual bool MergeWith(const Command& next) {
    (void)next;
    return false;
  }
};

class UndoStack {
 public:
  explicit UndoStack(size_t max_depth = 1000) : max_depth_(max_depth) {}

  // Applies the command to the project and, on success, pushes it (dropping
  // the redo history). With `merge`, tries to merge into the top command.
  Status Execute(Project& project, std::unique_ptr<Command> command, bool merge = false);
  bool CanUndo() const { return cursor_ > 0; }
  bool CanRedo() const { return cursor_ < commands_.size(); }
  // Returns false when there is nothing to undo / redo.
  bool Undo(Project& project);
  bool Redo(Project& project);
  void Clear();

  std::string UndoLabel() const;  // "" when nothing to undo
  std::string RedoLabel() const;
  size_t size() const { return commands_.size(); }
  // Increases with every Execute / Undo / Redo; lets the editor mark the
  // document dirty relative to the last save.
  uint64_t revision() const { return revision_; }

 private:
  std::vector<std::unique_ptr<Command>> commands_;
  size_t cursor_ = 0;  // commands_[0 .. cursor_) are applied
  size_t max_depth_;
  uint64_t revision_ = 0;
};

// ---- Edits --------------------------------------------------------------
// Addressing is by clip index and channel index into Project::clips.

// Inserts (or replaces at the same time) a key in a clip channel, creating the
// channel when `target` has none.
std::unique_ptr<Command> InsertKeyCommand(int clip, std::string target, ChannelKind kind, Key key);
// Replaces key `key_index` of a channel (moving it in time re-sorts).
std::unique_ptr<Command> SetKeyCommand(int clip, int channel, int key_index, Key key);
std::unique_ptr<Command> RemoveKeyCommand(int clip, int channel, int key_index);
// Moves keys by (dt, dv); `keys` lists (channel, key index) pairs. Used for
// dragging selections in the dope sheet and curve editor; merges while dragging.
struct KeyRef {
  int channel = 0;
  int key = 0;
  bool operator==(const KeyRef&) const = default;
};
std::unique_ptr<Command> MoveKeysCommand(int clip, std::vector<KeyRef> keys, float dt, float dv);
// Replaces a whole channel curve (GA, MoGen, paste, bake operations).
std::unique_ptr<Command> SetCurveCommand(int clip, int channel, Curve curve);
std::unique_ptr<Command> AddClipCommand(Clip clip);
std::unique_ptr<Command> RemoveClipCommand(int clip);
// Sets clip properties (name, duration, frame rate, loop, character); channels untouched.
std::unique_ptr<Command> SetClipPropertiesCommand(int clip, std::string name, float duration,
                                                  float frame_rate, bool loop);
std::unique_ptr<Command> SetNodeTransformCommand(int node, glm::vec3 position, glm::quat rotation,
                                                 glm::vec3 scale);
// Sets a DOF's default (rest) value on a character's skeleton.
std::unique_ptr<Command> SetDofDefaultCommand(int character, int dof, float value);
std::unique_ptr<Command> AddStripCommand(int track, ClipStrip strip);
std::unique_ptr<Command> SetStripCommand(int track, int strip, ClipStrip value);
std::unique_ptr<Command> RemoveStripCommand(int track, int strip);
std::unique_ptr<Command> AddTrackCommand(Track track);
std::unique_ptr<Command> SetTimelineRangeCommand(float start, float end, float frame_rate,
                                                 PlayMode mode);

}  // namespace kinevo::core
