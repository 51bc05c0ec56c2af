#include "core/io/motion_file.h"

#include <cctype>
#include <mutex>

#include "core/io/assimp/assimp_import.h"
#include "core/io/bvh/bvh_import.h"
#include "core/io/gltf/gltf_import.h"
#include "core/io/import_worker.h"

namespace kinevo::core {
namespace {

bool EndsWithNoCase(std::string_view s, std::string_view suffix) {
  if (s.size() < suffix.size()) return false;
  for (size_t i = 0; i < suffix.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i])
      return false;
  }
  return true;
}

std::mutex worker_mutex;
std::string& WorkerPath() {
  static std::string path;
  return path;
}

}  // namespace

void SetImportWorker(std::string path) {
  std::lock_guard lock(worker_mutex);
  WorkerPath() = std::move(path);
}

std::string ImportWorker() {
  std::lock_guard lock(worker_mutex);
  return WorkerPath();
}

const std::vector<std::string>& MotionFileExtensions() {
  static const std::vector<std::string> kExtensions = {
      ".gltf", ".glb", ".bvh", ".fbx", ".dae", ".x", ".smd", ".md5mesh", ".b3d", ".ms3d", ".ogex"};
  return kExtensions;
}

Expected<ImportResult> ImportMotionFile(const std::string& path) {
  if (IsAssimpFile(path)) {
    const std::string worker = ImportWorker();
    if (!worker.empty()) return ImportInWorker(worker, path);
  }
  return ImportMotionFileInProcess(path);
}

Expected<ImportResult> ImportMotionFileInProcess(const std::string& path) {
  if (EndsWithNoCase(path, ".bvh")) return ImportBvh(path);
  if (EndsWithNoCase(path, ".gltf") || EndsWithNoCase(path, ".glb")) return ImportGltf(path);
  if (IsAssimpFile(path)) return ImportAssimp(path);
  return Status::Error(path +
                       ": unknown file type (expected .gltf, .glb, .bvh, .fbx, .dae, .x, "
                       ".smd, .md5mesh, .b3d, .ms3d or .ogex)");
}

}  // namespace kinevo::core
