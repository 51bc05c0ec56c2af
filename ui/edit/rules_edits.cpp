#include "ui/edit/rules_edits.h"

#include <set>
#include <utility>
#include <vector>

#include "core/base/unique_name.h"
#include "core/rules/rule_drive.h"
#include "session/import/import_command.h"

namespace kinevo::ui {

namespace rules = core::rules;

core::Expected<rules::RulesDocument> ProjectRules(const core::Project& project) {
  const auto it = project.extensions.find(rules::kRulesExtension);
  if (it == project.extensions.end()) return rules::DefaultRulesDocument();
  return rules::ReadRulesDocument(it->second, "rules");
}

std::unique_ptr<core::Command> SetRulesCommand(const core::Project& project,
                                               const rules::RulesDocument& document,
                                               std::string label) {
  std::string text = rules::WriteRulesDocument(document);
  const auto it = project.extensions.find(rules::kRulesExtension);
  if (it != project.extensions.end() && it->second == text) return nullptr;
  return core::SetExtensionCommand(rules::kRulesExtension, std::move(text), std::move(label));
}

rules::RulesDocument StepLifeBoard(rules::RulesDocument document) {
  document.life.grid = rules::StepLife(document.life.grid, document.life.rule);
  ++document.life.generation;
  return document;
}

core::Expected<std::unique_ptr<core::Command>> BakeRulesCommand(
    const core::Project& project, const rules::RulesDocument& document, RuleSystem which) {
  core::Expected<rules::RuleBake> bake = which == RuleSystem::kLife
                                             ? rules::BakeLifeBoard(document.life)
                                             : rules::BakePlant(document.plant);
  if (!bake.ok()) return bake.status();
  std::set<std::string> characters, clips;
  for (const core::Character& c : project.scene.characters) characters.insert(c.name);
  for (const core::Node& n : project.scene.nodes) characters.insert(n.name);
  for (const core::Clip& c : project.clips) clips.insert(c.name);
  const std::string character = core::UniqueName(bake->character, characters);
  bake->clip.character = character;
  bake->clip.name = core::UniqueName(bake->clip.name, clips, core::NameNumbering::kUnderscore);
  size_t keys = 0;
  for (const core::Channel& ch : bake->clip.channels) keys += ch.curve.keys().size();
  const std::string label =
      std::string(which == RuleSystem::kLife ? "Bake Life board" : "Bake plant") + " (" +
      std::to_string(keys) + " keys)";
  std::vector<std::unique_ptr<core::Command>> commands;
  commands.push_back(session::AddCharacterCommand(character, std::move(bake->skeleton)));
  commands.push_back(core::AddClipCommand(std::move(bake->clip)));
  return core::MacroCommand(label, std::move(commands));
}

core::Expected<std::unique_ptr<core::Command>> BakeBindingCommand(
    const core::Project& project, const rules::RulesDocument& document, int index) {
  const bool named = index >= 0 && index < static_cast<int>(document.bindings.size());
  const int clip_index = named ? project.FindClip(document.bindings[index].clip) : -1;
  const core::Clip* found = clip_index >= 0 ? &project.clips[clip_index] : nullptr;
  auto bake = rules::BakeBinding(document, index, found,
                                 found ? project.SkeletonFor(*found) : nullptr, "rules");
  if (!bake.ok()) return bake.status();
  const core::Clip& clip = *found;
  const rules::RuleBinding& b = document.bindings[static_cast<size_t>(index)];
  const std::string label = "Bake rule drive " + std::string(rules::RuleSignalName(b.signal)) +
                            " -> " + bake->target + " (" + std::to_string(bake->curve.KeyCount()) +
                            " keys)";
  std::vector<std::unique_ptr<core::Command>> commands;
  int channel = -1;
  for (size_t i = 0; i < clip.channels.size(); ++i)
    if (clip.channels[i].kind == core::ChannelKind::kDof && clip.channels[i].target == bake->target)
      channel = static_cast<int>(i);
  if (channel < 0) {
    // A new channel: its first key creates it (at the end of the list).
    commands.push_back(core::InsertKeyCommand(clip_index, bake->target, core::ChannelKind::kDof,
                                              bake->curve.key(0)));
    channel = static_cast<int>(clip.channels.size());
  }
  commands.push_back(core::SetCurveCommand(clip_index, channel, bake->curve));
  if (bake->duration > clip.duration)
    commands.push_back(core::SetClipPropertiesCommand(clip_index, clip.name, bake->duration,
                                                      clip.frame_rate, clip.loop));
  return core::MacroCommand(label, std::move(commands));
}

}  // namespace kinevo::ui
