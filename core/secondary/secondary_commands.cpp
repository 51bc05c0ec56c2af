#include "core/secondary/secondary_commands.h"

#include <cmath>
#include <set>
#include <utility>
#include <vector>

#include "core/base/unique_name.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core::secondary {

namespace {

// Replaces a clip's content (what a bake computed), restoring it on undo.
class ReplaceClip final : public Command {
 public:
  ReplaceClip(int clip, Clip value, std::string label)
      : clip_(clip), value_(std::move(value)), label_(std::move(label)) {}
  Status Apply(Project& p) override {
    if (clip_ < 0 || clip_ >= static_cast<int>(p.clips.size()))
      return Status::Error(label_ + ": clip " + std::to_string(clip_) + " does not exist");
    std::swap(p.clips[clip_], value_);
    return Status::Ok();
  }
  void Revert(Project& p) override { std::swap(p.clips[clip_], value_); }
  std::string Label() const override { return label_; }

 private:
  int clip_;
  Clip value_;  // the new clip before Apply, the old one after
  std::string label_;
};

// Replaces a character's skeleton with one that extends it (new joints
// appended: every existing joint and DOF keeps its index).
class ExtendSkeleton final : public Command {
 public:
  ExtendSkeleton(int character, Skeleton value) : character_(character), value_(std::move(value)) {}
  Status Apply(Project& p) override {
    if (character_ < 0 || character_ >= static_cast<int>(p.scene.characters.size()))
      return Status::Error("Add spring tail: character " + std::to_string(character_) +
                           " does not exist");
    std::swap(p.scene.characters[character_].skeleton, value_);
    return Status::Ok();
  }
  void Revert(Project& p) override { std::swap(p.scene.characters[character_].skeleton, value_); }
  std::string Label() const override { return "Add spring tail"; }

 private:
  int character_;
  Skeleton value_;
};

std::unique_ptr<Command> SetDoc(const SecondaryDoc& doc, std::string label) {
  if (doc.chains.empty() && doc.ragdoll == RagdollSettings{})
    return SetExtensionCommand(kExtensionName, std::nullopt, std::move(label));
  return SetExtensionCommand(kExtensionName, WriteSecondary(doc), std::move(label));
}

}  // namespace

Expected<SecondaryDoc> ProjectSecondary(const Project& project, std::string_view source) {
  auto it = project.extensions.find(kExtensionName);
  if (it == project.extensions.end()) return SecondaryDoc{};
  return ReadSecondary(it->second, source);
}

Expected<std::unique_ptr<Command>> MakeSetSecondary(const SecondaryDoc& doc, std::string label) {
  // The same checks as reading it back: what is stored must load.
  auto back = ReadSecondary(WriteSecondary(doc), label);
  if (!back.ok()) return back.status();
  return SetDoc(doc, std::move(label));
}

Expected<std::unique_ptr<Command>> MakeAddSpringTail(const Project& project,
                                                     const SpringTail& tail) {
  const std::string what = "Add spring tail: ";
  if (tail.character < 0 || tail.character >= static_cast<int>(project.scene.characters.size()))
    return Status::Error(what + "character " + std::to_string(tail.character) + " does not exist");
  if (tail.links < 1 || tail.links > kMaxChainLinks)
    return Status::Error(what + "expected 1 to " + std::to_string(kMaxChainLinks) + " links, got " +
                         std::to_string(tail.links));
  if (!(tail.length >= 0.01f && tail.length <= 10.0f))
    return Status::Error(what + "the length must be within 0.01 to 10 m");
  if (!(glm::length(tail.direction) > 1e-6f) || !std::isfinite(glm::length(tail.direction)))
    return Status::Error(what + "the direction must not be zero");
  auto doc = ProjectSecondary(project, project.name);
  if (!doc.ok()) return doc.status();
  if (doc->chains.size() >= size_t(kMaxChains))
    return Status::Error(what + "the project already has " + std::to_string(kMaxChains) +
                         " chains");
  const Character& character = project.scene.characters[tail.character];
  const Skeleton& skeleton = character.skeleton;
  const int parent = skeleton.FindJoint(tail.parent);
  if (parent < 0)
    return Status::Error(what + "character '" + character.name + "' has no joint '" + tail.parent +
                         "'");

  // The tail's links in the parent's frame at rest, so the new joints can
  // carry no rest rotation of their own.
  const std::vector<glm::mat4> rest = skeleton.Forward(skeleton.DefaultPose());
  const glm::mat3 to_parent = glm::transpose(glm::mat3(rest[parent]));
  const glm::vec3 link =
      to_parent * (glm::normalize(tail.direction) * (tail.length / float(tail.links)));

  std::set<std::string> taken;
  for (const Joint& j : skeleton.Joints()) taken.insert(j.name);
  std::set<std::string> chain_names;
  for (const SpringChain& c : doc->chains) chain_names.insert(c.name);
  const std::string base = tail.name.empty() ? "tail" : tail.name;
  SpringChain chain;
  chain.name = UniqueName(base, chain_names, NameNumbering::kUnderscore);
  chain.character = character.name;
  SkeletonBuilder builder(skeleton);
  int previous = parent;
  for (int i = 0; i <= tail.links; ++i) {
    const std::string name =
        UniqueName(chain.name + "_" + std::to_string(i + 1), taken, NameNumbering::kUnderscore);
    taken.insert(name);
    std::vector<DofSpec> dofs;
    if (i < tail.links)
      for (DofKind k : {DofKind::kRotateX, DofKind::kRotateY, DofKind::kRotateZ})
        dofs.push_back(DofSpec{k, -2.0f, 2.0f, 0.0f});
    previous = builder.AddJoint(name, previous, i == 0 ? glm::vec3(0.0f) : link,
                                glm::quat(1.0f, 0.0f, 0.0f, 0.0f), RotationOrder::kXYZ, dofs);
    chain.joints.push_back(name);
  }
  auto built = builder.Build();
  if (!built.ok()) return Status::Error(what + built.message());
  SecondaryDoc next = *doc;
  next.chains.push_back(chain);
  std::vector<std::unique_ptr<Command>> steps;
  steps.push_back(std::make_unique<ExtendSkeleton>(tail.character, std::move(built).value()));
  steps.push_back(SetDoc(next, "Add spring tail"));
  return MacroCommand("Add spring tail", std::move(steps));
}

Expected<std::unique_ptr<Command>> MakeBakeChains(const Project& project, int clip) {
  if (clip < 0 || clip >= static_cast<int>(project.clips.size()))
    return Status::Error("Bake spring chains: clip " + std::to_string(clip) + " does not exist");
  const Clip& c = project.clips[clip];
  const Skeleton* skeleton = project.SkeletonFor(c);
  if (skeleton == nullptr)
    return Status::Error("Bake spring chains: clip '" + c.name + "' has no character");
  auto doc = ProjectSecondary(project, project.name);
  if (!doc.ok()) return doc.status();
  Clip baked = c;
  int count = 0;
  for (const SpringChain& chain : doc->chains) {
    if (chain.character != c.character) continue;
    auto next = BakeChain(baked, *skeleton, chain);
    if (!next.ok()) return Status::Error("Bake spring chains: " + next.message());
    baked = std::move(next).value();
    ++count;
  }
  if (count == 0)
    return Status::Error("Bake spring chains: character '" + c.character + "' has no spring chain");
  return std::unique_ptr<Command>(
      std::make_unique<ReplaceClip>(clip, std::move(baked), "Bake spring chains"));
}

Expected<std::unique_ptr<Command>> MakeRagdoll(const Project& project, int clip, float start) {
  if (clip < 0 || clip >= static_cast<int>(project.clips.size()))
    return Status::Error("Ragdoll: clip " + std::to_string(clip) + " does not exist");
  const Clip& c = project.clips[clip];
  const Skeleton* skeleton = project.SkeletonFor(c);
  if (skeleton == nullptr) return Status::Error("Ragdoll: clip '" + c.name + "' has no character");
  auto doc = ProjectSecondary(project, project.name);
  if (!doc.ok()) return doc.status();
  auto fall = BakeRagdoll(c, *skeleton, start, doc->ragdoll);
  if (!fall.ok()) return fall.status();
  return std::unique_ptr<Command>(
      std::make_unique<ReplaceClip>(clip, std::move(fall->clip), "Ragdoll fall"));
}

}  // namespace kinevo::core::secondary
