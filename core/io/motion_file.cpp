#include "core/io/motion_file.h"

#include <cctype>

#include "core/io/assimp/assimp_import.h"
#include "core/io/bvh/bvh_import.h"
#include "core/io/gltf/gltf_import.h"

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

}  // namespace

const std::vector<std::string>& MotionFileExtensions() {
  static const std::vector<std::string> kExtensions = {
      ".gltf", ".glb", ".bvh", ".fbx", ".dae", ".x", ".smd", ".md5mesh", ".b3d", ".ms3d", ".ogex"};
  return kExtensions;
}

Expected<ImportResult> ImportMotionFile(const std::string& path) {
  if (EndsWithNoCase(path, ".bvh")) return ImportBvh(path);
  if (EndsWithNoCase(path, ".gltf") || EndsWithNoCase(path, ".glb")) return ImportGltf(path);
  if (IsAssimpFile(path)) return ImportAssimp(path);
  return Status::Error(path +
                       ": unknown file type (expected .gltf, .glb, .bvh, .fbx, .dae, .x, "
                       ".smd, .md5mesh, .b3d, .ms3d or .ogex)");
}

}  // namespace kinevo::core
