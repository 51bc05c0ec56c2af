// kinevo-make-demo OUT.kinevo: writes the bundled demo project (characters,
// example motions, timeline) built by assets/demo/demo_project.cpp, after
// validating it. `make demo` runs it onto assets/demo/demo.kinevo.
// kinevo-make-demo --variants OUT.kinevo writes the classifier's held-out
// motions instead (assets/demo/variant_project.cpp; `make variants`).
#include <cstdio>
#include <string>

#include "assets/demo/demo_project.h"
#include "assets/demo/variant_project.h"
#include "core/project/project_io.h"

int main(int argc, char** argv) {
  const bool variants = argc == 3 && std::string(argv[1]) == "--variants";
  if (argc != 2 && !variants) {
    std::fprintf(stderr, "usage: kinevo-make-demo [--variants] OUT.kinevo\n");
    return 2;
  }
  const std::string path = argv[argc - 1];
  const kinevo::core::Project project =
      variants ? kinevo::assets::MakeVariantProject() : kinevo::assets::MakeDemoProject();
  if (const kinevo::core::Status valid = project.Validate(); !valid.ok()) {
    std::fprintf(stderr, "kinevo-make-demo: the demo project is invalid: %s\n",
                 valid.message().c_str());
    return 1;
  }
  if (const kinevo::core::Status saved = kinevo::core::SaveProject(project, path); !saved.ok()) {
    std::fprintf(stderr, "kinevo-make-demo: %s\n", saved.message().c_str());
    return 1;
  }
  std::printf("kinevo-make-demo: wrote %s (%zu characters, %zu clips, %zu tracks)\n", path.c_str(),
              project.scene.characters.size(), project.clips.size(),
              project.timeline.tracks.size());
  return 0;
}
