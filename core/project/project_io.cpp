// .kinevo project files: save (atomic, with a backup), autosave, load. The
// text itself is written by project_writer.cpp and read by
// project_reader.cpp; the bytes go through core/base/atomic_file.
#include "core/project/project_io.h"

#include <string>
#include <string_view>

#include "core/base/atomic_file.h"
#include "core/project/project_format.h"

namespace kinevo::core {
namespace {

using project_format::ParseProject;
using project_format::WriteProject;

// The project text, or an error when a value would not read back.
Expected<std::string> SerializeForSave(const Project& project, const std::string& path) {
  std::string issue;
  std::string text = WriteProject(project, &issue);
  if (!issue.empty()) return Status::Error("cannot save " + path + ": " + issue);
  // A file that fails validation could not be opened again, so it is not
  // written at all.
  if (Status s = project.Validate(); !s) {
    return Status::Error("cannot save " + path + ": the project is invalid: " + s.message());
  }
  return text;
}

}  // namespace

std::string ProjectToJson(const Project& project) {
  return WriteProject(project, nullptr);
}

Expected<Project> ProjectFromJson(std::string_view json, std::string_view source_name) {
  return ParseProject(json,
                      source_name.empty() ? std::string("<project>") : std::string(source_name));
}

std::string RecoveryPathFor(const std::string& path) {
  constexpr std::string_view kExtension = ".kinevo";
  const bool has_extension =
      path.size() > kExtension.size() &&
      path.compare(path.size() - kExtension.size(), kExtension.size(), kExtension) == 0;
  return (has_extension ? path.substr(0, path.size() - kExtension.size()) : path) +
         ".recovery.kinevo";
}

Status SaveProject(const Project& project, const std::string& path) {
  Expected<std::string> text = SerializeForSave(project, path);
  if (!text) return text.status();
  return WriteFileAtomic(path, *text, /*keep_backup=*/true);
}

Status SaveRecovery(const Project& project, const std::string& path) {
  const std::string recovery = RecoveryPathFor(path);
  Expected<std::string> text = SerializeForSave(project, recovery);
  if (!text) return text.status();
  return WriteFileAtomic(recovery, *text, /*keep_backup=*/false);
}

Expected<Project> LoadProject(const std::string& path) {
  Expected<std::string> bytes = ReadFile(path, kMaxProjectFileBytes);
  if (!bytes) return bytes.status();
  return ParseProject(*bytes, path);
}

std::string_view PropKindName(PropKind kind) {
  return project_format::NameOf(project_format::kPropKinds, kind);
}

}  // namespace kinevo::core
