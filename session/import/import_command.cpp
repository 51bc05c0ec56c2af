#include "session/import/import_command.h"

#include <cctype>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "core/io/motion_file.h"
#include "core/io/retarget/foot_lock.h"
#include "core/io/retarget/rig_map.h"
#include "core/base/unique_name.h"
#include "core/clip/key_reduction.h"

namespace kinevo::session {
namespace {

constexpr float kDegreesToRadians = 3.14159265358979f / 180.0f;

class AddCharacter : public core::Command {
 public:
  AddCharacter(std::string name, core::Skeleton skeleton,
               std::optional<core::ImportedPlacement> placement)
      : name_(std::move(name)), skeleton_(std::move(skeleton)), placement_(placement) {}
  core::Status Apply(core::Project& project) override {
    if (project.scene.FindCharacter(name_) >= 0 || project.scene.FindNode(name_) >= 0) {
      return core::Status::Error("Add character: the scene already has a '" + name_ + "'");
    }
    before_ = project.scene;
    const float x = 1.5f * static_cast<float>(project.scene.characters.size());
    const int c = project.scene.AddCharacter(name_, skeleton_);
    core::Node& node = project.scene.nodes[project.scene.characters[c].node];
    if (placement_) {  // the file's placement
      node.position = placement_->position;
      node.rotation = placement_->rotation;
      node.scale = placement_->scale;
    } else {
      node.position.x = x;
    }
    return core::Status::Ok();
  }
  void Revert(core::Project& project) override { project.scene = before_; }
  std::string Label() const override { return "Add character " + name_; }

 private:
  std::string name_;
  core::Skeleton skeleton_;
  std::optional<core::ImportedPlacement> placement_;
  core::Scene before_;
};

std::string FileName(const std::string& path) {
  return std::filesystem::path(path).filename().string();
}

}  // namespace

std::unique_ptr<core::Command> AddCharacterCommand(
    std::string name, core::Skeleton skeleton, std::optional<core::ImportedPlacement> placement) {
  return std::make_unique<AddCharacter>(std::move(name), std::move(skeleton), placement);
}

namespace {

core::Expected<core::ImportResult> ImportFile(const std::string& file) {
  return core::ImportMotionFile(file);
}

// The automatic map with `overrides` laid over it; when the rig is refused,
// the overrides alone, or the refusal when there are none.
core::Expected<core::JointMap> ResolveMap(const core::Skeleton& source,
                                          const core::Skeleton& target,
                                          const core::JointMap& overrides, bool auto_map) {
  if (!auto_map) return overrides;
  core::Expected<core::AutoJointMap> automatic = core::AutoMap(source, target);
  if (!automatic) {
    if (!overrides.empty()) return overrides;
    return automatic.status();
  }
  core::JointMap map = automatic->ToJointMap();
  for (const auto& [t, s] : overrides) map[t] = s;
  return map;
}

}  // namespace

core::Expected<ImportMapping> MapImport(const core::Project& project, const std::string& file,
                                        const std::string& onto_character,
                                        const core::JointMap& overrides) {
  const int target = project.scene.FindCharacter(onto_character);
  if (target < 0) {
    return core::Status::Error("Import " + FileName(file) + ": the project has no character '" +
                               onto_character + "' to retarget onto");
  }
  core::Expected<core::ImportResult> imported = ImportFile(file);
  if (!imported) return imported.status();
  if (imported->characters.empty())
    return core::Status::Error(file + ": the file holds no skeleton");
  const core::ImportedCharacter& source = imported->characters[0];
  const core::Skeleton& target_skeleton = project.scene.characters[target].skeleton;
  ImportMapping out;
  out.source_character = source.name;
  for (const core::Joint& j : source.skeleton.Joints()) out.source_joints.push_back(j.name);
  for (const core::Joint& j : target_skeleton.Joints()) {
    if (j.rotation_dof[0] >= 0 || j.rotation_dof[1] >= 0 || j.rotation_dof[2] >= 0)
      out.target_joints.push_back(j.name);
  }
  core::Expected<core::AutoJointMap> automatic = core::AutoMap(source.skeleton, target_skeleton);
  if (automatic) {
    out.automatic = std::move(automatic).value();
    out.map = out.automatic.ToJointMap();
  } else {
    out.refusal = file + ": " + automatic.message();
  }
  for (const auto& [t, s] : overrides) out.map[t] = s;
  return out;
}

core::Expected<std::unique_ptr<core::Command>> BuildImportCommand(
    const core::Project& project, const std::string& file, const ImportOptions& options,
    std::vector<std::string>* warnings) {
  core::Expected<core::ImportResult> imported = ImportFile(file);
  if (!imported) return imported.status();
  if (warnings != nullptr) {
    warnings->insert(warnings->end(), imported->warnings.begin(), imported->warnings.end());
  }
  if (options.require_animation && imported->clips.empty()) {
    return core::Status::Error(file + ": the file holds no animation");
  }

  const core::KeyReductionTolerance reduction{options.reduce_tolerance * kDegreesToRadians,
                                              options.reduce_tolerance * 0.001f};
  std::set<std::string> clip_names;
  for (const core::Clip& c : project.clips) clip_names.insert(c.name);
  std::vector<std::unique_ptr<core::Command>> commands;
  std::string what;
  const std::string& onto = options.onto_character;
  if (!onto.empty()) {
    const int target = project.scene.FindCharacter(onto);
    if (target < 0) {
      return core::Status::Error("Import " + FileName(file) + ": the project has no character '" +
                                 onto + "' to retarget onto");
    }
    const core::Skeleton& target_skeleton = project.scene.characters[target].skeleton;
    for (const core::Clip& clip : imported->clips) {
      const int source = imported->FindCharacter(clip.character);
      if (source < 0)
        return core::Status::Error(file + ": clip '" + clip.name + "' has no skeleton");
      const core::Skeleton& source_skeleton = imported->characters[source].skeleton;
      core::Expected<core::JointMap> map =
          ResolveMap(source_skeleton, target_skeleton, options.joint_map, options.auto_map);
      if (!map) return core::Status::Error(file + ": " + map.message());
      core::Expected<core::Clip> r =
          core::RetargetClip(clip, source_skeleton, target_skeleton, onto, *map);
      if (!r) return core::Status::Error(file + ": " + r.message());
      core::Clip c = std::move(r).value();
      if (options.foot_lock) {
        core::Expected<core::FootLockReport> locked = core::LockFeet(c, target_skeleton);
        if (!locked) return core::Status::Error(file + ": foot locking: " + locked.message());
      }
      if (options.reduce_tolerance > 0.0f) core::ReduceClipKeys(c, target_skeleton, reduction);
      c.name = core::UniqueName(c.name, clip_names);
      clip_names.insert(c.name);
      commands.push_back(core::AddClipCommand(std::move(c)));
    }
    what = " onto " + onto;
  } else {
    std::set<std::string> names;
    for (const core::Character& c : project.scene.characters) names.insert(c.name);
    for (const core::Node& n : project.scene.nodes) names.insert(n.name);
    if (options.reduce_tolerance > 0.0f) {
      for (core::Clip& clip : imported->clips) {
        const int source = imported->FindCharacter(clip.character);
        if (source >= 0) {
          core::ReduceClipKeys(clip, imported->characters[source].skeleton, reduction);
        }
      }
    }
    std::map<std::string, std::string> renamed;
    for (core::ImportedCharacter& c : imported->characters) {
      const std::string name = core::UniqueName(c.name, names);
      names.insert(name);
      renamed[c.name] = name;
      commands.push_back(AddCharacterCommand(name, std::move(c.skeleton), c.placement));
    }
    for (core::Clip& clip : imported->clips) {
      clip.character = renamed[clip.character];
      clip.name = core::UniqueName(clip.name, clip_names);
      clip_names.insert(clip.name);
      commands.push_back(core::AddClipCommand(std::move(clip)));
    }
  }
  const size_t clips = imported->clips.size();
  return core::MacroCommand("Import " + FileName(file) + " (" + std::to_string(clips) +
                                (clips == 1 ? " clip" : " clips") + what + ")",
                            std::move(commands));
}

}  // namespace kinevo::session
