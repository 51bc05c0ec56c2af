// kinevo-make-direct OUT.kinevo: writes the motion-fusion scenario of paper
// 002's figure 6 (assets/direct/figure6.h) to OUT, after validating it;
// assets/direct/figure6.kinevo is its committed output.
#include <cstdio>

#include "assets/direct/figure6.h"
#include "core/project/project_io.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: kinevo-make-direct OUT.kinevo\n");
    return 2;
  }
  const kinevo::core::Project project = kinevo::assets::MakeFigure6Project();
  if (const kinevo::core::Status valid = project.Validate(); !valid.ok()) {
    std::fprintf(stderr, "kinevo-make-direct: the scenario is invalid: %s\n",
                 valid.message().c_str());
    return 1;
  }
  if (const kinevo::core::Status saved = kinevo::core::SaveProject(project, argv[1]); !saved.ok()) {
    std::fprintf(stderr, "kinevo-make-direct: %s\n", saved.message().c_str());
    return 1;
  }
  std::printf("kinevo-make-direct: wrote %s\n", argv[1]);
  return 0;
}
