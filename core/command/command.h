// Commands and the undo/redo stack. Every edit of a Project goes through a
// Command pushed on an UndoStack, so that undo restores the exact previous
// state (bit for bit: tests compare whole projects with ==).
//
// A command stores what it needs to undo itself when it is first applied.
// Apply() may fail (bad index, name clash); a failed command changes nothing
// and is not pushed.
//
// This is the one public header of core/command. The stack and MacroCommand
// are in command.cpp; the commands by what they edit in key_commands.cpp,
// clip_commands.cpp, scene_commands.cpp (also extensions) and
// timeline_commands.cpp; the checks
// and message pieces they share in command_checks.h (private).
#pragma once

#include <memory>
#include <optional>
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

// Keeps at most max_depth undo steps; pushing one more drops the oldest.
class UndoStack {
 public:
  explicit UndoStack(size_t max_depth = 1000) : max_depth_(max_depth) {}

  // Applies the command to the project and, on success, pushes it (dropping
  // the redo history). With `merge`, tries to merge into the top command;
  // only when there was nothing to redo (after an undo, an edit is a new step).
  // A failed command is dropped, and the stack and the project are unchanged.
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
// Every command checks its indices and values when applied and fails with a
// message naming the action and what is wrong ("Set key: clip 3 does not
// exist (the project has 2 clips)"), leaving the project untouched. Commands
// that set absolute values (node transform, rest value, clip numbers, strip,
// track properties, timeline range) merge with the next command of the same
// kind on the same thing executed with merge = true, so a slider drag is one
// undo step.

// Inserts (or replaces at the same time) a key in a clip channel, creating the
// channel when `target` has none.
std::unique_ptr<Command> InsertKeyCommand(int clip, std::string target, ChannelKind kind, Key key);
// Replaces key `key_index` of a channel (moving it in time re-sorts).
std::unique_ptr<Command> SetKeyCommand(int clip, int channel, int key_index, Key key);
std::unique_ptr<Command> RemoveKeyCommand(int clip, int channel, int key_index);
// Moves keys by (dt, dv); `keys` lists (channel, key index) pairs. Used for
// dragging selections in the dope sheet and curve editor; merges while dragging
// (consecutive moves of the same clip and the same KeyRef list). Handles move
// with their keys; a moved key landing on an unmoved key's time replaces it.
// Keys may re-sort, so after a move past a neighbour the selection's indices
// change and the next move is a new command.
struct KeyRef {
  int channel = 0;
  int key = 0;
  bool operator==(const KeyRef&) const = default;
};
std::unique_ptr<Command> MoveKeysCommand(int clip, std::vector<KeyRef> keys, float dt, float dv);
// Replaces a whole channel curve (GA, MoGen, paste, bake operations).
std::unique_ptr<Command> SetCurveCommand(int clip, int channel, Curve curve);
std::unique_ptr<Command> AddClipCommand(Clip clip);
// Removes the clip and every timeline strip that plays it (undo restores both).
std::unique_ptr<Command> RemoveClipCommand(int clip);
// Sets clip properties (name, duration, frame rate, loop); channels and the
// clip's character untouched. The name must stay unique; a rename also renames
// the clip in every timeline strip that plays it. Merges only while the name
// does not change.
std::unique_ptr<Command> SetClipPropertiesCommand(int clip, std::string name, float duration,
                                                  float frame_rate, bool loop);
// Sets the clip's label (its motion class for the classifier; "" clears it).
// Merges while typing (the same clip, merge = true).
std::unique_ptr<Command> SetClipLabelCommand(int clip, std::string label);
// Sets the clip's Feel, the animator's rating 1..5 (0 clears it). Merges
// with the next feel edit of the same clip (merge = true).
std::unique_ptr<Command> SetClipFeelCommand(int clip, int feel);
// Replaces a channel's whole modifier stack (core/curve/modifier.h): adding,
// editing, muting, reordering and removing modifiers are all this one edit.
// Every modifier must pass ModifierProblem, and the stack hold at most
// kMaxModifiers. `label` is what Edit > Undo shows ("Add Noise Modifier").
// Merges with the next stack edit of the same channel and label (dragging a
// parameter is one step).
std::unique_ptr<Command> SetModifiersCommand(int clip, int channel, std::vector<Modifier> stack,
                                             std::string label);
// Bakes the channel's keys and modifiers to linear keys at the clip's frame
// rate (BakeModifiers in core/clip/modifier_bake.h, within `tolerance`) and
// removes the stack; undo restores keys and stack. Fails on a channel
// without modifiers.
std::unique_ptr<Command> BakeModifiersCommand(int clip, int channel, float tolerance = 1e-4f);
std::unique_ptr<Command> SetNodeTransformCommand(int node, glm::vec3 position, glm::quat rotation,
                                                 glm::vec3 scale);
// Sets a DOF's default (rest) value on a character's skeleton; the value must
// lie within the DOF's limits.
std::unique_ptr<Command> SetDofDefaultCommand(int character, int dof, float value);
// Strips are kept sorted by start: Add inserts after strips with the same
// start, Set re-sorts (the strip may change index).
std::unique_ptr<Command> AddStripCommand(int track, ClipStrip strip);
std::unique_ptr<Command> SetStripCommand(int track, int strip, ClipStrip value);
std::unique_ptr<Command> RemoveStripCommand(int track, int strip);
// Appends a track (its character must exist, its strips be valid and sorted).
std::unique_ptr<Command> AddTrackCommand(Track track);
std::unique_ptr<Command> RemoveTrackCommand(int track);
std::unique_ptr<Command> SetTrackPropertiesCommand(int track, std::string name, float weight,
                                                   bool mute);
std::unique_ptr<Command> SetTimelineRangeCommand(float start, float end, float frame_rate,
                                                 PlayMode mode);

// Sets (or, with `text` = nullopt, removes) the extension document `name`
// (Project::extensions): one undo step of a layer above core, such as an
// evolution generation. `text` is compact JSON its owner made; core keeps it
// verbatim. `label` is what Edit > Undo shows ("Evolve generation 3").
// Fails on a name IsExtensionName refuses or an empty text.
std::unique_ptr<Command> SetExtensionCommand(std::string name, std::optional<std::string> text,
                                             std::string label);

// Several commands as one undo step (keying every DOF of a joint, pasting a
// pose). Applies them in order; if one fails, the ones already applied are
// reverted and the whole command fails. Reverts in reverse order.
std::unique_ptr<Command> MacroCommand(std::string label,
                                      std::vector<std::unique_ptr<Command>> commands);

}  // namespace kinevo::core
