// The motions the runtime is checked on: every clip of the bundled demo
// project and every BVH / glTF capture under tests/data that imports, each
// with its skeleton.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/clip/clip.h"
#include "core/io/bvh/bvh_import.h"
#include "core/io/gltf/gltf_import.h"
#include "core/project/project_io.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core::testing {

struct RuntimeTestMotion {
  std::string source;  // file the motion came from
  Skeleton skeleton;
  Clip clip;
};

inline void AddImported(const std::string& path, const ImportResult& result,
                        std::vector<RuntimeTestMotion>& out) {
  for (const Clip& clip : result.clips) {
    const int c = result.FindCharacter(clip.character);
    if (c < 0) continue;
    out.push_back({path, result.characters[static_cast<size_t>(c)].skeleton, clip});
  }
}

inline std::vector<RuntimeTestMotion> LoadRuntimeTestMotions() {
  namespace fs = std::filesystem;
  std::vector<RuntimeTestMotion> out;
  const std::string demo = std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo";
  Expected<Project> project = LoadProject(demo);
  EXPECT_TRUE(project.ok()) << project.message();
  if (project.ok()) {
    for (const Clip& clip : project->clips) {
      const int c = project->scene.FindCharacter(clip.character);
      if (c < 0) continue;
      out.push_back({demo, project->scene.characters[static_cast<size_t>(c)].skeleton, clip});
    }
  }
  const std::string data = KINEVO_TEST_DATA_DIR;
  std::vector<std::string> files;
  for (const char* dir : {"/bvh/cmu", "/rigs", "/gltf"}) {
    for (const auto& e : fs::recursive_directory_iterator(data + dir)) {
      const std::string ext = e.path().extension().string();
      if (ext == ".bvh" || ext == ".gltf" || ext == ".glb") files.push_back(e.path().string());
    }
  }
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) {
    Expected<ImportResult> r = fs::path(f).extension() == ".bvh" ? ImportBvh(f) : ImportGltf(f);
    if (r.ok()) AddImported(f, *r, out);
  }
  return out;
}

}  // namespace kinevo::core::testing
