#include "session/learning/classifier_setup.h"

// Section index: Training (SectionsFor, MakeTrainingSetup); Recognition
// (targets, the retarget-or-bake rule, motion sources).

#include "assets/characters/classifier_sections.h"
#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"
#include "core/project/project_io.h"

namespace kinevo::session {

// ---- Training -----------------------------------------------------------------

core::Expected<std::vector<learn::Section>> SectionsFor(const learn::MotionDataset& dataset,
                                                        const std::string& dataset_path) {
  if (!dataset.sections.empty()) return dataset.sections;
  if (dataset.character.empty()) {
    return core::Status::Error(dataset_path +
                               ": gives neither \"sections\" nor a \"character\" whose sections "
                               "Kinevo knows");
  }
  std::vector<learn::Section> sections;
  for (const assets::SectionDofNames& named : assets::ClassifierSections(dataset.character)) {
    learn::Section section{named.name, {}};
    for (const std::string& dof : named.dofs) {
      const int d = dataset.skeleton.FindDof(dof);
      if (d < 0) {
        return core::Status::Error(dataset_path + " /character: character \"" + dataset.character +
                                   "\" has no DOF \"" + dof + "\" of the bundled " +
                                   dataset.character + "'s sections");
      }
      section.dofs.push_back(d);
    }
    sections.push_back(std::move(section));
  }
  if (sections.empty()) {
    return core::Status::Error(dataset_path + ": character \"" + dataset.character +
                               "\" is not a bundled character (humanoid, walker): list its "
                               "\"sections\" in the dataset");
  }
  return sections;
}

core::Expected<TrainingSetup> MakeTrainingSetup(const learn::MotionDataset& dataset,
                                                const std::string& dataset_path,
                                                learn::ClassifierConfig base,
                                                const SpectrumOverride& spectrum, bool augment) {
  TrainingSetup setup;
  setup.config = std::move(base);
  learn::ClassifierConfig& config = setup.config;
  auto sections = SectionsFor(dataset, dataset_path);
  if (!sections.ok()) return sections.status();
  config.sections = std::move(sections).value();
  if (dataset.has_spectrum) config.spectrum = dataset.spectrum;
  if (spectrum.features) {
    config.spectrum.real = spectrum.features->real;
    config.spectrum.imaginary = spectrum.features->imaginary;
    config.spectrum.magnitude = spectrum.features->magnitude;
  }
  if (spectrum.sample_count > 0) config.spectrum.sample_count = spectrum.sample_count;
  if (spectrum.bin_count > 0) config.spectrum.bin_count = spectrum.bin_count;
  if (spectrum.first_bin >= 0) config.spectrum.first_bin = spectrum.first_bin;
  config.labels = learn::DatasetLabels(dataset);
  config.character = dataset.character;
  if (core::Status s = config.Validate(); !s.ok()) return s;
  core::Expected<std::vector<learn::LabelledMotion>> examples = core::Status::Error("");
  if (augment) {
    examples = learn::TrainingExamples(dataset);
  } else {
    learn::MotionDataset plain = dataset;
    plain.has_augment = false;
    examples = learn::TrainingExamples(plain);
  }
  if (!examples.ok()) return core::Status::Error(dataset_path + " /augment: " + examples.message());
  if (examples->empty()) return core::Status::Error(dataset_path + ": has no training examples");
  setup.examples = std::move(examples).value();
  return setup;
}

// ---- Recognition ----------------------------------------------------------------

core::Expected<ClassifierTarget> BundledTarget(const learn::MotionClassifier& classifier) {
  const std::string& name = classifier.config().character;
  if (name == assets::kHumanoidName) return ClassifierTarget{name, assets::MakeHumanoid()};
  if (name == assets::kWalkerName) return ClassifierTarget{name, assets::MakeWalker()};
  return core::Status::Error(name.empty() ? "the model does not say which character it reads"
                                          : "the model reads character \"" + name +
                                                "\", which is not bundled");
}

core::Expected<ClassifierTarget> ProjectTarget(const core::Project& project,
                                               const std::string& project_path,
                                               const std::string& name) {
  const int c = project.scene.FindCharacter(name);
  if (c < 0) return core::Status::Error(project_path + ": has no character \"" + name + "\"");
  return ClassifierTarget{name, project.scene.characters[static_cast<size_t>(c)].skeleton};
}

core::Expected<core::BakedClip> MotionOnTarget(const core::Clip& clip,
                                               const core::Skeleton& clip_skeleton,
                                               const ClassifierTarget& target,
                                               const core::JointMap& map) {
  core::Expected<core::BakedClip> baked = core::Status::Error("");
  if (clip.character == target.name && clip_skeleton.DofCount() == target.skeleton.DofCount()) {
    baked = core::Bake(clip, clip_skeleton);
  } else {
    auto retargeted = core::RetargetClip(
        clip, clip_skeleton, target.skeleton, target.name,
        map.empty() ? learn::JointMapByName(clip_skeleton, target.skeleton) : map);
    if (!retargeted.ok()) {
      return core::Status::Error("cannot retarget clip \"" + clip.name + "\" onto " + target.name +
                                 ": " + retargeted.message());
    }
    baked = core::Bake(*retargeted, target.skeleton);
  }
  if (!baked.ok()) return core::Status::Error("clip \"" + clip.name + "\": " + baked.message());
  return baked;
}

core::Expected<std::vector<learn::NamedMotion>> ProjectMotions(const core::Project& project,
                                                               const std::string& project_path,
                                                               const std::string& clip_name,
                                                               const ClassifierTarget& target,
                                                               const core::JointMap& map) {
  std::vector<learn::NamedMotion> motions;
  for (const core::Clip& clip : project.clips) {
    if (!clip_name.empty() && clip.name != clip_name) continue;
    const core::Skeleton* skeleton = project.SkeletonFor(clip);
    if (skeleton == nullptr) {
      return core::Status::Error(project_path + ": clip \"" + clip.name + "\" names character \"" +
                                 clip.character + "\", which the project does not have");
    }
    auto baked = MotionOnTarget(clip, *skeleton, target, map);
    if (!baked.ok()) return core::Status::Error(project_path + ": " + baked.message());
    motions.push_back({project_path + ":" + clip.name, std::move(baked).value()});
  }
  if (motions.empty()) {
    return core::Status::Error(project_path + (clip_name.empty()
                                                   ? ": has no clips"
                                                   : ": has no clip \"" + clip_name + "\""));
  }
  return motions;
}

core::Expected<std::vector<learn::NamedMotion>> LoadMotions(const std::string& source,
                                                            const ClassifierTarget& target,
                                                            const core::JointMap& map) {
  std::string path = source, clip_name;
  const size_t kinevo = source.rfind(".kinevo:");
  if (kinevo != std::string::npos) {
    path = source.substr(0, kinevo + 7);
    clip_name = source.substr(kinevo + 8);
  }
  if (!path.ends_with(".kinevo")) {
    return learn::LoadCaptureMotions(path, target.skeleton, target.name, map);
  }
  auto project = core::LoadProject(path);
  if (!project.ok()) return project.status();
  return ProjectMotions(*project, path, clip_name, target, map);
}

}  // namespace kinevo::session
