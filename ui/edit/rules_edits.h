// The Rules window's edits, headless: the project's "rules" document
// (core/rules/rules_document.h) read with a default when absent, each change
// of it one undo step (core::SetExtensionCommand), and the bakes of the Life
// board and the L-system plant as one undo step each: a new character and its
// clip of keys (session::AddCharacterCommand + core::AddClipCommand in a
// macro), named so they do not clash. tests/editor/edit/rules_edits_test.cpp.
#pragma once

#include <memory>
#include <string>

#include "core/base/status.h"
#include "core/command/command.h"
#include "core/project/project.h"
#include "core/rules/rules_document.h"

namespace kinevo::ui {

// The project's document, DefaultRulesDocument() when it has none; an error
// names the JSON path ("rules /extensions/rules/life/width: ...").
core::Expected<core::rules::RulesDocument> ProjectRules(const core::Project& project);

// Sets the document as one undo step labelled `label` ("Rules: step Life").
// Null when it equals what the project holds already (nothing to undo).
std::unique_ptr<core::Command> SetRulesCommand(const core::Project& project,
                                               const core::rules::RulesDocument& document,
                                               std::string label);

// One Life generation of the document's board (generation + 1).
core::rules::RulesDocument StepLifeBoard(core::rules::RulesDocument document);

enum class RuleSystem { kLife, kPlant };

// Bakes the document's Life board or plant: "Bake Life board (N keys)".
// Fails with the bake's message (a limit, an unmatched bracket).
core::Expected<std::unique_ptr<core::Command>> BakeRulesCommand(
    const core::Project& project, const core::rules::RulesDocument& document, RuleSystem which);

// Bakes binding `index` of the document (core/rules/rule_drive.h) into its
// clip: the DOF's channel replaced by one key per generation (created when
// the clip has none), the clip lengthened when the keys run past its end; one
// undo step "Bake rule drive <signal> -> <dof> (N keys)". Fails with the JSON
// path of what is missing ("rules /extensions/rules/bindings/0/dof: ...").
core::Expected<std::unique_ptr<core::Command>> BakeBindingCommand(
    const core::Project& project, const core::rules::RulesDocument& document, int index);

}  // namespace kinevo::ui
