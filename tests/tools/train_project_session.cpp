// Test helper: trains the classifier of a project's character through the
// session API alone (session::TrainProjectClassifier with the defaults the
// Learn panel uses) and writes learn::ClassifierText, so
// train_project_cli.sh can assert that `kinevo-cli train PROJECT` writes
// the byte-identical model from the same project and seed.
// usage: train_project_session PROJECT CHARACTER OUT_MODEL [--incremental]
#include <cstdio>
#include <string>

#include "core/base/atomic_file.h"
#include "core/project/project_io.h"
#include "session/learning/project_training.h"

int main(int argc, char** argv) {
  using namespace kinevo;
  const bool incremental = argc == 5 && std::string(argv[4]) == "--incremental";
  if (argc != 4 && !incremental) {
    std::fprintf(stderr,
                 "usage: train_project_session PROJECT CHARACTER OUT_MODEL [--incremental]\n");
    return 2;
  }
  auto project = core::LoadProject(argv[1]);
  if (!project.ok()) {
    std::fprintf(stderr, "%s\n", project.message().c_str());
    return 1;
  }
  auto model = session::TrainProjectClassifier(*project, argv[1], argv[2],
                                               session::DefaultProjectTraining(), incremental);
  if (!model.ok()) {
    std::fprintf(stderr, "%s\n", model.message().c_str());
    return 1;
  }
  if (core::Status s = core::WriteFileAtomic(argv[3], learn::ClassifierText(*model), false);
      !s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 1;
  }
  return 0;
}
