// Test helper: trains a small motion classifier on the demo walker's five
// clips (plus amplitude-scaled and noisy variants) and saves it, so the
// evolve CLI test can use a classifier constraint without a train command.
// usage: make_classifier DEMO_PROJECT OUT_MODEL
#include <cstdio>
#include <string>
#include <vector>

#include "core/project/project_io.h"
#include "learn/classifier/augment.h"
#include "learn/classifier/motion_classifier.h"

int main(int argc, char** argv) {
  using namespace kinevo;
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_classifier DEMO_PROJECT OUT_MODEL\n");
    return 2;
  }
  auto project = core::LoadProject(argv[1]);
  if (!project.ok()) {
    std::fprintf(stderr, "%s\n", project.message().c_str());
    return 1;
  }
  const core::Skeleton& s =
      project->scene.characters[static_cast<size_t>(project->scene.FindCharacter("walker"))]
          .skeleton;
  learn::ClassifierConfig config;
  auto section = [&](const char* name, std::initializer_list<const char*> dofs) {
    learn::Section sec{name, {}};
    for (const char* d : dofs) sec.dofs.push_back(s.FindDof(d));
    config.sections.push_back(sec);
  };
  section("left_leg", {"l_thigh.rx", "l_knee.rx", "l_ankle.rx"});
  section("right_leg", {"r_thigh.rx", "r_knee.rx", "r_ankle.rx"});
  section("body", {"hips.ty", "l_upper_arm.rx", "r_upper_arm.rx"});
  config.section_hidden_units = 4;
  config.motion_hidden_units = 4;
  std::vector<learn::LabelledMotion> examples;
  for (const char* label : {"walk", "run", "kick", "punch", "jump"}) {
    const int ci = project->FindClip(std::string("walker_") + label);
    auto baked = core::Bake(project->clips[static_cast<size_t>(ci)], s);
    if (!baked.ok()) {
      std::fprintf(stderr, "%s\n", baked.message().c_str());
      return 1;
    }
    for (double scale : {0.9, 1.0, 1.1}) {
      examples.push_back({learn::ScaleAmplitude(baked.value(), scale), label, {}, label});
      examples.push_back({learn::AddNoise(baked.value(), 0.01, static_cast<uint64_t>(scale * 100)),
                          label,
                          {},
                          label});
    }
  }
  auto classifier = learn::MotionClassifier::Create(config);
  if (!classifier.ok()) {
    std::fprintf(stderr, "%s\n", classifier.message().c_str());
    return 1;
  }
  learn::ClassifierTrainingOptions options;
  options.network.max_epochs = 60;
  options.attempts = 1;
  options.seed = 3;
  auto report = classifier->Train(examples, options);
  if (!report.ok()) {
    std::fprintf(stderr, "%s\n", report.message().c_str());
    return 1;
  }
  if (core::Status st = learn::SaveClassifier(classifier.value(), argv[2]); !st.ok()) {
    std::fprintf(stderr, "%s\n", st.message().c_str());
    return 1;
  }
  return 0;
}
