#include "core/io/import_worker.h"

#include <cstdio>

#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/base/subprocess.h"
#include "core/base/status_try.h"
#include "core/project/project.h"
#include "core/project/project_io.h"

namespace kinevo::core {
namespace {

constexpr const char* kExtension = "import";

}  // namespace

std::string ImportResultToWorkerJson(const ImportResult& result, std::string_view name) {
  Project project;
  project.name = std::string(name.empty() ? "import" : name);
  nlohmann::json placed = nlohmann::json::array();
  for (const ImportedCharacter& character : result.characters) {
    const int c = project.scene.AddCharacter(character.name, character.skeleton);
    placed.push_back(character.placement.has_value());
    if (character.placement) {
      Node& node = project.scene.nodes[project.scene.characters[c].node];
      node.position = character.placement->position;
      node.rotation = character.placement->rotation;
      node.scale = character.placement->scale;
    }
  }
  project.clips = result.clips;
  nlohmann::json document = {{"placed", std::move(placed)}, {"warnings", result.warnings}};
  project.extensions[kExtension] =
      document.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  return ProjectToJson(project);
}

Expected<ImportResult> ImportResultFromWorkerJson(std::string_view json, const std::string& file) {
  const std::string source = file + " (as kinevo-import read it)";
  Expected<Project> read = ProjectFromJson(json, source);
  if (!read) return read.status();
  Project& project = read.value();
  const auto found = project.extensions.find(kExtension);
  if (found == project.extensions.end()) {
    return Status::Error(source + ": the worker's output has no \"import\" document");
  }
  const nlohmann::json document = nlohmann::json::parse(found->second, nullptr, false);
  const JsonCursor root(document, source, "/extensions/import");
  KINEVO_TRY(root.ExpectObject());
  KINEVO_TRY(root.ExpectKeys({"placed", "warnings"}));
  Expected<JsonCursor> placed_member = root.Member("placed");
  if (!placed_member) return placed_member.status();
  const JsonCursor& placed = placed_member.value();
  KINEVO_TRY(placed.ExpectArray());
  if (placed.size() != project.scene.characters.size()) {
    return placed.Error("has " + std::to_string(placed.size()) + " entries for " +
                        std::to_string(project.scene.characters.size()) + " characters");
  }
  Expected<JsonCursor> warnings_member = root.Member("warnings");
  if (!warnings_member) return warnings_member.status();
  const JsonCursor& warnings = warnings_member.value();
  KINEVO_TRY(warnings.ExpectArray());

  ImportResult result;
  for (size_t i = 0; i < project.scene.characters.size(); ++i) {
    Character& character = project.scene.characters[i];
    ImportedCharacter out;
    out.name = character.name;
    out.skeleton = std::move(character.skeleton);
    Expected<bool> is_placed = placed.Element(i).Bool();
    if (!is_placed) return is_placed.status();
    if (is_placed.value()) {
      const Node& node = project.scene.nodes[character.node];
      out.placement = ImportedPlacement{node.position, node.rotation, node.scale};
    }
    result.characters.push_back(std::move(out));
  }
  result.clips = std::move(project.clips);
  for (size_t i = 0; i < warnings.size(); ++i) {
    Expected<std::string> warning = warnings.Element(i).String();
    if (!warning) return warning.status();
    result.warnings.push_back(std::move(warning.value()));
  }
  return result;
}

Expected<ImportResult> ImportInWorker(const std::string& worker, const std::string& file,
                                      const ImportWorkerOptions& options) {
  RunProcessOptions run;
  run.timeout_seconds = options.timeout_seconds;
  run.max_output_bytes = kMaxProjectFileBytes;
  Expected<ProcessResult> run_result = RunProcess({worker, file}, run);
  if (!run_result) return Status::Error(file + ": " + run_result.message());
  const ProcessResult& ran = run_result.value();
  if (ran.timed_out) {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", options.timeout_seconds);
    return Status::Error(file + ": the importer did not finish within " + seconds +
                         " s and was stopped; nothing was imported");
  }
  if (ran.signal != 0) {
    return Status::Error(file + ": the importer crashed (" + SignalName(ran.signal) +
                         ") reading it; the file is malformed or uses something the importer "
                         "cannot read. Nothing was imported, and the project is unchanged");
  }
  if (ran.exit_code != 0) {
    // The worker prints the importer's message, which names the file.
    std::string message = ran.err;
    while (!message.empty() && (message.back() == '\n' || message.back() == '\r'))
      message.pop_back();
    if (message.empty()) {
      message = file + ": the importer failed (exit code " + std::to_string(ran.exit_code) + ")";
    }
    return Status::Error(message);
  }
  return ImportResultFromWorkerJson(ran.out, file);
}

}  // namespace kinevo::core
