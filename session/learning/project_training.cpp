#include "session/learning/project_training.h"

// Section index: options; sections; the training set; the project's model;
// TrainingSession; commands and one-call training.

#include <algorithm>
#include <cmath>

#include "assets/characters/classifier_sections.h"
#include "learn/classifier/dataset.h"
#include "learn/classifier/motion_source.h"
#include "session/learning/classifier_setup.h"

namespace kinevo::session {

// ---- Options ------------------------------------------------------------------

ProjectTrainingOptions DefaultProjectTraining() {
  ProjectTrainingOptions o;
  // The bundled dataset's spectrum (tests/data/learn/standard_motions.json):
  // bin 0, the curve's mean, says where a limb rests, not how it moves.
  o.base.spectrum.first_bin = 1;
  o.training.network.max_epochs = 100;
  o.training.network.validation_fraction = 0.2;
  o.training.seed = 1;
  o.training.network.split_seed = 1;
  // One thread per core: the networks train at once, and the model is the
  // same for every thread count (learn/classifier/motion_classifier.h).
  o.training.thread_count = 0;
  o.augment.variants_per_example = 3;
  o.augment.max_time_warp = 0.2;
  o.augment.max_amplitude_change = 0.15;
  o.augment.noise_sigma = 0.01;
  o.augment.mirror = true;
  o.augment.seed = 1;
  return o;
}

// ---- Sections -----------------------------------------------------------------

namespace {

void SubtreeDofs(const core::Skeleton& skeleton, int joint, std::vector<int>* dofs) {
  const core::Joint& j = skeleton.joint(joint);
  for (int d : j.translation_dof) {
    if (d >= 0) dofs->push_back(d);
  }
  for (int d : j.rotation_dof) {
    if (d >= 0) dofs->push_back(d);
  }
  for (int child : skeleton.Children(joint)) SubtreeDofs(skeleton, child, dofs);
}

}  // namespace

std::vector<learn::Section> CharacterSections(const core::Skeleton& skeleton,
                                              const std::string& character) {
  std::vector<learn::Section> sections;
  bool complete = true;
  for (const assets::SectionDofNames& named : assets::ClassifierSections(character)) {
    learn::Section section{named.name, {}};
    for (const std::string& dof : named.dofs) {
      const int d = skeleton.FindDof(dof);
      complete &= d >= 0;
      section.dofs.push_back(d);
    }
    sections.push_back(std::move(section));
  }
  if (complete && !sections.empty()) return sections;

  // The rule for any other character: a limb is what hangs off the root.
  sections.clear();
  if (skeleton.empty()) return sections;
  const core::Joint& root = skeleton.joint(0);
  learn::Section root_section{"root", {}};
  for (int axis = 0; axis < 3; ++axis) {
    // Where the figure stands (x, z) and which way it faces (y rotation)
    // say nothing about what it does (classifier_sections.h).
    if (axis != 0 && axis != 2 && root.translation_dof[axis] >= 0) {
      root_section.dofs.push_back(root.translation_dof[axis]);
    }
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (axis != 1 && root.rotation_dof[axis] >= 0)
      root_section.dofs.push_back(root.rotation_dof[axis]);
  }
  for (int child : skeleton.Children(0)) {
    learn::Section section{skeleton.joint(child).name, {}};
    SubtreeDofs(skeleton, child, &section.dofs);
    std::sort(section.dofs.begin(), section.dofs.end());
    if (!section.dofs.empty()) sections.push_back(std::move(section));
  }
  if (!root_section.dofs.empty()) sections.push_back(std::move(root_section));
  return sections;
}

// ---- The training set -----------------------------------------------------------

namespace {

std::string Quoted(std::string_view s) {
  return "'" + std::string(s) + "'";
}

std::string JoinQuoted(const std::vector<std::string>& items) {
  std::string out;
  for (const std::string& item : items) out += (out.empty() ? "" : ", ") + Quoted(item);
  return out;
}

// The standard labels in their order, then any others in order of first use.
std::vector<std::string> LabelOrder(const std::vector<learn::LabelledMotion>& examples) {
  std::vector<std::string> labels;
  auto used = [&](std::string_view label) {
    return std::any_of(examples.begin(), examples.end(),
                       [&](const learn::LabelledMotion& e) { return e.label == label; });
  };
  for (std::string_view standard : learn::kStandardLabels) {
    if (used(standard)) labels.emplace_back(standard);
  }
  for (const learn::LabelledMotion& e : examples) {
    if (std::find(labels.begin(), labels.end(), e.label) == labels.end()) labels.push_back(e.label);
  }
  return labels;
}

}  // namespace

core::Expected<ProjectTrainingSet> MakeProjectTrainingSet(const core::Project& project,
                                                          const std::string& source,
                                                          const std::string& character,
                                                          const ProjectTrainingOptions& options,
                                                          const std::vector<std::string>& labels) {
  const int c = project.scene.FindCharacter(character);
  if (c < 0) return core::Status::Error(source + ": has no character " + Quoted(character));
  const core::Skeleton& skeleton = project.scene.characters[static_cast<size_t>(c)].skeleton;

  learn::MotionDataset dataset;
  dataset.character = character;
  dataset.skeleton = skeleton;
  dataset.sections = CharacterSections(skeleton, character);
  if (dataset.sections.empty()) {
    return core::Status::Error(source + ": character " + Quoted(character) +
                               " has no DOFs to classify");
  }
  ProjectTrainingSet set;
  set.character = character;
  for (const std::string& name : options.clips) {
    const int k = project.FindClip(name);
    if (k < 0 || project.clips[static_cast<size_t>(k)].character != character) {
      return core::Status::Error(source + ": has no clip " + Quoted(name) + " of character " +
                                 Quoted(character));
    }
  }
  for (const core::Clip& clip : project.clips) {
    if (clip.character != character) continue;
    const bool named =
        std::find(options.clips.begin(), options.clips.end(), clip.name) != options.clips.end();
    if (!options.clips.empty() && !named) continue;
    if (clip.label.empty()) {
      if (!named) continue;  // unlabelled clips are simply not training material
      return core::Status::Error(source + ": clip " + Quoted(clip.name) + " of character " +
                                 Quoted(character) + " has no label");
    }
    if (!labels.empty() && std::find(labels.begin(), labels.end(), clip.label) == labels.end()) {
      return core::Status::Error(source + ": clip " + Quoted(clip.name) + " is labelled " +
                                 Quoted(clip.label) + ", which the project's classifier does not " +
                                 "know (it knows " + JoinQuoted(labels) +
                                 "): train it afresh instead of retraining");
    }
    auto baked = core::Bake(clip, skeleton);
    if (!baked.ok()) {
      return core::Status::Error(source + ": clip " + Quoted(clip.name) + ": " + baked.message());
    }
    dataset.examples.push_back({std::move(baked).value(), clip.label, {}, clip.name});
    set.clips.push_back(clip.name);
    ++set.counts[clip.label];
  }
  if (dataset.examples.empty()) {
    return core::Status::Error(source + ": character " + Quoted(character) +
                               " has no labelled clips (give clips a label in the inspector)");
  }
  dataset.labels = labels.empty() ? LabelOrder(dataset.examples) : labels;
  if (set.counts.size() < 2) {
    return core::Status::Error(source + ": character " + Quoted(character) +
                               ": training needs at least 2 labels, the labelled clips use only " +
                               Quoted(set.counts.begin()->first));
  }
  if (options.augment_enabled) {
    dataset.has_augment = true;
    dataset.augment = options.augment;
    std::vector<std::string> section_names;
    for (const learn::Section& s : dataset.sections) section_names.push_back(s.name);
    if (dataset.augment.mirror) {
      dataset.augment.mirror_map = learn::MirrorMapFromNames(skeleton, section_names);
    }
    dataset.augment.still_groups.clear();
    if (dataset.augment.still_probability > 0.0) {
      for (const learn::Section& s : dataset.sections)
        dataset.augment.still_groups.push_back(s.dofs);
    }
    if (core::Status s = dataset.augment.Validate(); !s.ok()) {
      return core::Status::Error(source + ": augmentation: " + s.message());
    }
  }
  auto setup = MakeTrainingSetup(dataset, source, options.base, {}, options.augment_enabled);
  if (!setup.ok()) return setup.status();
  set.config = std::move(setup->config);
  set.examples = std::move(setup->examples);
  return set;
}

// ---- The project's model ----------------------------------------------------------

core::Expected<std::optional<learn::MotionClassifier>> ProjectClassifier(
    const core::Project& project, const std::string& source) {
  const auto it = project.extensions.find(std::string(kClassifierExtension));
  if (it == project.extensions.end()) return std::optional<learn::MotionClassifier>();
  auto model = learn::ClassifierFromText(it->second, source + " /extensions/classifier");
  if (!model.ok()) return model.status();
  return std::optional<learn::MotionClassifier>(std::move(model).value());
}

// ---- TrainingSession ----------------------------------------------------------------

TrainingSession::TrainingSession(ProjectTrainingSet set, ProjectTrainingOptions options,
                                 std::optional<learn::MotionClassifier> warm_start)
    : set_(std::move(set)), options_(std::move(options)), warm_(std::move(warm_start)) {
  progress_.network_count = static_cast<int>(set_.config.sections.size()) + 1;
}

core::Status TrainingSession::Run(const std::atomic<bool>* stop) {
  learn::ClassifierTrainingOptions training = options_.training;
  std::optional<learn::MotionClassifier> classifier;
  if (warm_) {
    classifier = *warm_;
    training.reinitialise = false;
    training.network.max_epochs = std::max(1, options_.incremental_epochs);
  } else {
    auto created = learn::MotionClassifier::Create(set_.config);
    if (!created.ok()) return created.status();
    classifier = std::move(created).value();
    training.reinitialise = true;
  }
  const int attempts = training.reinitialise ? std::max(1, training.attempts) : 1;
  const double per_network = static_cast<double>(attempts) * training.network.max_epochs;
  {
    std::lock_guard lock(mutex_);
    progress_.running = true;
  }
  training.on_epoch = [&](std::string_view network, const learn::EpochReport& r) {
    std::lock_guard lock(mutex_);
    TrainingProgress& p = progress_;
    if (p.network_starts.empty() || network != p.network) {
      if (!p.network_starts.empty()) ++p.network_index;
      p.network = std::string(network);
      p.attempt = 0;
      p.network_starts.push_back(static_cast<int>(p.loss.size()));
      p.networks.push_back(p.network);
    }
    if (r.epoch == 1) ++p.attempt;
    p.epoch = r.epoch;
    p.loss.push_back(static_cast<float>(r.train_mse));
    const double done = ((p.attempt - 1) * training.network.max_epochs + r.epoch) / per_network;
    p.fraction = std::min(1.0, (p.network_index + std::min(done, 1.0)) / p.network_count);
    return stop == nullptr || !stop->load(std::memory_order_relaxed);
  };
  auto report = classifier->Train(set_.examples, training);
  core::Status status = core::Status::Ok();
  if (!report.ok()) {
    status = report.status();
  } else if (!report->cancelled) {
    auto confusion = learn::Evaluate(*classifier, set_.examples);
    if (confusion.ok()) {
      confusion_ = std::move(confusion).value();
      report_ = std::move(report).value();
      result_ = std::move(classifier);
    } else {
      status = confusion.status();
    }
  }
  std::lock_guard lock(mutex_);
  progress_.running = false;
  progress_.finished = true;
  progress_.cancelled = report.ok() && report->cancelled;
  if (!status.ok()) progress_.error = status.message();
  if (result_) progress_.fraction = 1.0;
  return status;
}

TrainingProgress TrainingSession::Progress() const {
  std::lock_guard lock(mutex_);
  return progress_;
}

std::string TrainingSession::ModelText() const {
  return result_ ? learn::ClassifierText(*result_) : std::string();
}

// ---- Commands and one-call training ----------------------------------------------------

std::unique_ptr<core::Command> SaveModelCommand(const learn::MotionClassifier& model,
                                                bool incremental) {
  return core::SetExtensionCommand(std::string(kClassifierExtension), learn::ClassifierText(model),
                                   incremental ? "Retrain classifier" : "Train classifier");
}

core::Expected<std::unique_ptr<TrainingSession>> MakeTrainingSession(
    const core::Project& project, const std::string& source, const std::string& character,
    const ProjectTrainingOptions& options, bool incremental) {
  std::optional<learn::MotionClassifier> warm;
  std::vector<std::string> labels;
  if (incremental) {
    auto model = ProjectClassifier(project, source);
    if (!model.ok()) return model.status();
    if (!model->has_value()) {
      return core::Status::Error(source + ": has no classifier to retrain yet (train one first)");
    }
    warm = std::move(**model);
    if (warm->config().character != character) {
      return core::Status::Error(source + ": the project's classifier reads character " +
                                 Quoted(warm->config().character) + ", not " + Quoted(character) +
                                 ": train it afresh instead of retraining");
    }
    labels = warm->labels();
  }
  auto set = MakeProjectTrainingSet(project, source, character, options, labels);
  if (!set.ok()) return set.status();
  if (warm && (warm->config().sections != set->config.sections ||
               !(warm->config().spectrum == set->config.spectrum))) {
    return core::Status::Error(source + ": the project's classifier reads other sections or " +
                               "features than character " + Quoted(character) +
                               " has now: train it afresh instead of retraining");
  }
  return std::make_unique<TrainingSession>(std::move(set).value(), options, std::move(warm));
}

core::Expected<learn::MotionClassifier> TrainProjectClassifier(
    const core::Project& project, const std::string& source, const std::string& character,
    const ProjectTrainingOptions& options, bool incremental) {
  auto session = MakeTrainingSession(project, source, character, options, incremental);
  if (!session.ok()) return session.status();
  if (core::Status s = (*session)->Run(); !s.ok()) return s;
  return *(*session)->result();
}

}  // namespace kinevo::session
