#include "ui/edit/rules_edits.h"

#include <set>
#include <utility>
#include <vector>

#include "core/base/unique_name.h"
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

}  // namespace kinevo::ui
