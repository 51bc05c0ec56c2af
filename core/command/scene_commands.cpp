// Scene commands: a node's transform, a DOF's rest value.

#include "core/command/command.h"

#include <cassert>
#include <utility>

#include "core/command/command_checks.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

using namespace command_detail;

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
    const Dof& dof = skeleton.dof(dof_);
    if (!(value_ >= dof.min && value_ <= dof.max)) {
      return Failed(kAction, Status::Error("value " + Num(value_) + " lies outside the limits [" +
                                           Num(dof.min) + ", " + Num(dof.max) + "] of DOF '" +
                                           dof.name + "'"));
    }
    old_ = dof.default_value;
    return SetDefault(skeleton, value_);
  }

  void Revert(Project& p) override {
    // The old default was valid before Apply, so rebuilding cannot fail.
    Status s = SetDefault(p.scene.characters[character_].skeleton, old_);
    assert(s.ok());
    (void)s;
  }

  std::string Label() const override { return "Set Rest Value"; }

  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetDofDefault*>(&next);
    if (n == nullptr || n->character_ != character_ || n->dof_ != dof_) return false;
    value_ = n->value_;
    return true;
  }

 private:
  // A Skeleton is read-only: the edit rebuilds it with one default changed.
  Status SetDefault(Skeleton& skeleton, float value) const {
    SkeletonBuilder builder(skeleton);
    builder.SetDofDefault(dof_, value);
    Expected<Skeleton> built = builder.Build();
    if (!built.ok()) return built.status();
    skeleton = std::move(built).value();
    return Status::Ok();
  }

  int character_;
  int dof_;
  float value_;
  float old_ = 0.0f;
};

// A layer's document in Project::extensions, replaced whole. The command
// holds whichever text is not in the project (the new one before Apply, the
// old one after) and swaps it in and out, so a document of megabytes (a long
// evolution session) is never copied by an edit, an undo or a redo.
class SetExtension final : public Command {
 public:
  SetExtension(std::string name, std::optional<std::string> text, std::string label)
      : name_(std::move(name)), other_(std::move(text)), label_(std::move(label)) {}

  Status Apply(Project& p) override {
    if (!IsExtensionName(name_)) {
      return Status::Error(label_ + ": '" + name_ +
                           "' is not an extension name (1-64 of a-z, 0-9, '_', '.', '-')");
    }
    if (other_ && other_->empty()) return Status::Error(label_ + ": empty document");
    Swap(p);
    return Status::Ok();
  }

  void Revert(Project& p) override { Swap(p); }

  std::string Label() const override { return label_; }

  // Consecutive edits of one document under one label (ranking drags in the
  // Evolve panel) become one undo step that reverts to the first one's old
  // text, which this command holds already: `next` (applied) put its text in
  // the project.
  bool MergeWith(const Command& next) override {
    const auto* n = dynamic_cast<const SetExtension*>(&next);
    return n != nullptr && n->name_ == name_ && n->label_ == label_;
  }

 private:
  void Swap(Project& p) {
    const auto it = p.extensions.find(name_);
    std::optional<std::string> current;
    if (it != p.extensions.end()) current = std::move(it->second);
    if (other_) {
      p.extensions[name_] = std::move(*other_);
    } else if (it != p.extensions.end()) {
      p.extensions.erase(it);
    }
    other_ = std::move(current);
  }

  std::string name_;
  std::optional<std::string> other_;
  std::string label_;
};

}  // namespace

std::unique_ptr<Command> SetExtensionCommand(std::string name, std::optional<std::string> text,
                                             std::string label) {
  return std::make_unique<SetExtension>(std::move(name), std::move(text), std::move(label));
}
std::unique_ptr<Command> SetNodeTransformCommand(int node, glm::vec3 position, glm::quat rotation,
                                                 glm::vec3 scale) {
  return std::make_unique<SetNodeTransform>(node, position, rotation, scale);
}
std::unique_ptr<Command> SetDofDefaultCommand(int character, int dof, float value) {
  return std::make_unique<SetDofDefault>(character, dof, value);
}

}  // namespace kinevo::core
