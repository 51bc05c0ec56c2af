// Import as one undoable command, shared by File > Import in the editor and
// `kinevo-cli import` (which applies the command to the project, then saves):
// a glTF / GLB / BVH file's clips, retargeted onto a character of the
// project or added with the file's own characters.
//
// It lives in the session layer, not in core, because it is a user's
// operation that joins several core parts (the importers, retargeting, the
// command stack) the way both front ends must agree on.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/command/command.h"
#include "core/io/retarget/imported_motion.h"
#include "core/io/retarget/retarget.h"
#include "core/io/retarget/rig_map.h"
#include "core/project/project.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::session {

struct ImportOptions {
  // A character of the project that every clip is retargeted onto; empty:
  // the file's characters are added as new characters with their clips.
  std::string onto_character;
  // With onto_character: target joint -> source joint (core::LoadJointMap),
  // entries that override the automatic map's (core::AutoMap) for each
  // clip's skeleton; a rig the automatic map refuses takes this map alone.
  // Empty: the automatic map, and its refusal is the import's error.
  core::JointMap joint_map;
  // Off: `joint_map` is the whole map (the Import dialog's edited table).
  bool auto_map = true;
  // Whether a file without animation is an error ("the file holds no
  // animation"). The editor has nothing to add then; the CLI may import a
  // bare skeleton as a character.
  bool require_animation = true;
  // Key reduction of the imported clips (core::ReduceClipKeys) within this
  // tolerance: degrees for rotation DOFs, millimetres for translations and
  // environment channels; 0 keeps one key per frame, as the file has them.
  float reduce_tolerance = 0.0f;
  // With onto_character: plant the feet while they stand
  // (core::LockFeet, core/io/retarget/foot_lock.h), before key reduction.
  // On by default: every retargeted capture's feet slide otherwise.
  bool foot_lock = true;
};

// Imports `file` (.gltf / .glb / .bvh by extension, any case) against
// `project` without changing it. Clip, character and node names are made
// unique (UniqueName: " (2)"); clips follow their character's new name; a
// new character stands where the file places it (a glTF armature root), else
// 1.5 m along +X beside the previous ones. With options.reduce_tolerance > 0
// every clip's linear channels are key-reduced after retargeting. The macro
// command, labelled "Import FILE (N clips[ onto CHARACTER])", holds one
// AddCharacterCommand per character and one core::AddClipCommand per clip:
// one undo step. `warnings` receives the importer's notes. Errors name the
// file and the place in it.
core::Expected<std::unique_ptr<core::Command>> BuildImportCommand(
    const core::Project& project, const std::string& file, const ImportOptions& options,
    std::vector<std::string>* warnings = nullptr);

// What retargeting `file` onto `onto_character` would map, for the CLI to
// print and the Import dialog to show as an editable table: the automatic
// map of the file's first character (with its confidences and unmapped
// lists), `overrides` laid over it, and the source's joint names.
struct ImportMapping {
  std::string source_character;
  std::vector<std::string> source_joints;  // in skeleton order
  std::vector<std::string> target_joints;  // the target's joints with rotation DOFs
  core::AutoJointMap automatic;            // empty entries when `refusal` is set
  std::string refusal;                     // AutoMap's message when it refused the rig
  core::JointMap map;                      // automatic, then the overrides
};
core::Expected<ImportMapping> MapImport(const core::Project& project, const std::string& file,
                                        const std::string& onto_character,
                                        const core::JointMap& overrides = {});

// Adds a character (a top-level node + `skeleton`) named `name`, at
// `placement` when given, else 1.5 m along +X per character already in the
// scene (as in the demo: beside the others, not inside them). Apply fails
// when a character or node already has the name. Undo restores the scene as
// it was, which is exact because nothing else changes the scene in between
// on an undo stack.
std::unique_ptr<core::Command> AddCharacterCommand(
    std::string name, core::Skeleton skeleton,
    std::optional<core::ImportedPlacement> placement = std::nullopt);

}  // namespace kinevo::session
