// Training the project's motion classifier from its labelled clips, as the
// editor's Learn panel and `kinevo-cli train PROJECT --character C` both do
// (docs/LEARNING.md "Training in the editor"):
//
//   1. MakeProjectTrainingSet: the labelled clips (core::Clip::label) of one
//      character, each baked on its skeleton, turned into the same
//      in-memory dataset a dataset file would give (sections: the bundled
//      character's, else one per limb under the root; augmentation as the
//      dataset path does, mirror included) and through MakeTrainingSetup.
//   2. TrainingSession::Run: trains the classifier, from scratch or warm
//      from the project's model (the paper's incremental mode, §3.2),
//      publishing progress after every epoch to any thread, cancellable.
//      Deterministic for a seed: nothing in it depends on the thread it runs
//      on or on how many there are.
//   3. SaveModelCommand: the model as project.extensions["classifier"] (the
//      compact text learn::ClassifierText writes, byte for byte what
//      SaveClassifier writes to a file), one undo step.
#pragma once

#include <atomic>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/base/status.h"
#include "core/command/command.h"
#include "core/project/project.h"
#include "learn/classifier/augment.h"
#include "learn/classifier/motion_classifier.h"

namespace kinevo::session {

// The extension name under which a project keeps its trained classifier.
inline constexpr std::string_view kClassifierExtension = "classifier";

// What a training run does; DefaultProjectTraining() is what the panel and
// the CLI use unless told otherwise (so both make the same model).
struct ProjectTrainingOptions {
  // Network sizes, probability mode and targets; sections, labels, spectrum
  // and character are filled in from the project.
  learn::ClassifierConfig base;
  // Epochs, algorithm, validation split, attempts, seed; its on_epoch is
  // ignored (TrainingSession publishes progress instead).
  learn::ClassifierTrainingOptions training;
  // Epochs of an incremental retraining (warm start; >= 1): a few, since the
  // networks start where the saved model left them.
  int incremental_epochs = 20;
  // Variants added to every labelled clip (learn::Augment); example k's
  // variants use seed augment.seed + k, as in a dataset file. The mirror map
  // and still groups are made from the character; `augment_enabled` false
  // trains on the clips alone.
  bool augment_enabled = true;
  learn::AugmentOptions augment;
  // When not empty, only these clips (by name) are used, and one without a
  // label is an error; when empty, every clip of the character is, and
  // unlabelled ones are skipped.
  std::vector<std::string> clips;
};

// The settings of `kinevo-cli train` (100 epochs, 20 % validation, 3
// attempts, seed 1) and the bundled dataset's augmentation (3 variants,
// time warp 0.2, amplitude 0.15, noise 0.01, mirror).
ProjectTrainingOptions DefaultProjectTraining();

// The training material of one character of a project.
struct ProjectTrainingSet {
  std::string character;
  learn::ClassifierConfig config;  // validated: sections, labels, spectrum, character
  // The labelled clips baked (in project order, named by clip), then their
  // augmented variants.
  std::vector<learn::LabelledMotion> examples;
  std::vector<std::string> clips;     // the labelled clips used, in project order
  std::map<std::string, int> counts;  // labelled clips per label (before augmentation)
  // Labelled clips of the character that are not augmented variants:
  // examples[0 .. clips.size()).
  int clip_count() const { return static_cast<int>(clips.size()); }
};

// The sections the classifier of `character` reads: the bundled character's
// (assets::ClassifierSections) when every DOF of them exists on the
// skeleton, else one section per child of the root joint (all DOFs of its
// subtree, named after it) plus "root" for the root's DOFs other than its
// ground-plane position and heading (x, z translation, y rotation).
std::vector<learn::Section> CharacterSections(const core::Skeleton& skeleton,
                                              const std::string& character);

// Fails with a message naming `source` (the project file, or the project's
// name) and the problem: no such character, "clip 'x' of character 'y' has
// no label" (a clip named in options.clips), no labelled clips, "needs at
// least 2 labels", a clip that does not bake. `labels`, when not empty,
// fixes the class order (an incremental retraining keeps the model's) and
// every clip's label must be one of them.
core::Expected<ProjectTrainingSet> MakeProjectTrainingSet(
    const core::Project& project, const std::string& source, const std::string& character,
    const ProjectTrainingOptions& options, const std::vector<std::string>& labels = {});

// The project's saved model (extensions["classifier"]), nullopt when there
// is none; an error naming `source` and the JSON path when it is unreadable.
core::Expected<std::optional<learn::MotionClassifier>> ProjectClassifier(
    const core::Project& project, const std::string& source);

// A snapshot of a running training, safe to take from any thread.
struct TrainingProgress {
  bool running = false;
  bool finished = false;  // Run returned (trained, failed or cancelled)
  bool cancelled = false;
  std::string error;      // when Run failed
  std::string network;    // the network being trained ("left_leg", ..., "motion")
  int network_index = 0;  // 0-based, of network_count
  int network_count = 0;
  int attempt = 0;  // 1-based within the network
  int epoch = 0;    // 1-based within the attempt
  // Overall progress in [0, 1]: networks done plus the current one's share
  // (attempts x epochs at most; early stopping ends a network sooner).
  double fraction = 0.0;
  // The training MSE after every epoch run so far, across networks and
  // attempts in order (the loss plot), and where each network's epochs
  // begin in it.
  std::vector<float> loss;
  std::vector<int> network_starts;
  std::vector<std::string> networks;  // the name of each, in that order
};

// One training run. Make it on the UI thread, call Run from a
// core::BackgroundJob body (or directly), read Progress() each frame, and
// take the result once Progress().finished.
class TrainingSession {
 public:
  // From scratch (`warm_start` empty) or an incremental retraining that
  // continues from `warm_start`'s weights and scaling for
  // options.incremental_epochs. The set must come from
  // MakeProjectTrainingSet (with the warm model's labels when warm).
  TrainingSession(ProjectTrainingSet set, ProjectTrainingOptions options,
                  std::optional<learn::MotionClassifier> warm_start = std::nullopt);

  // Trains; checks `stop` after every epoch (a cancelled run leaves no
  // result). Call once.
  core::Status Run(const std::atomic<bool>* stop = nullptr);

  TrainingProgress Progress() const;
  const ProjectTrainingSet& set() const { return set_; }
  bool incremental() const { return warm_.has_value(); }

  // After a successful Run: the model, its text (ClassifierText) and the
  // confusion of the training examples (the clips and their variants).
  const learn::MotionClassifier* result() const { return result_ ? &*result_ : nullptr; }
  std::string ModelText() const;
  const learn::ConfusionMatrix& training_confusion() const { return confusion_; }
  const learn::ClassifierTrainingReport& report() const { return report_; }

 private:
  ProjectTrainingSet set_;
  ProjectTrainingOptions options_;
  std::optional<learn::MotionClassifier> warm_;
  std::optional<learn::MotionClassifier> result_;
  learn::ConfusionMatrix confusion_;
  learn::ClassifierTrainingReport report_;
  mutable std::mutex mutex_;  // guards progress_
  TrainingProgress progress_;
};

// Sets project.extensions["classifier"] to the model's text: one undo step
// labelled "Train classifier" (or "Retrain classifier" when incremental).
std::unique_ptr<core::Command> SaveModelCommand(const learn::MotionClassifier& model,
                                                bool incremental = false);

// Trains on the calling thread and returns the model: MakeProjectTrainingSet
// plus TrainingSession::Run, warm from the project's model when
// `incremental` (which fails if the project has none). What `kinevo-cli
// train PROJECT` calls, and what the panel's job does step by step.
core::Expected<learn::MotionClassifier> TrainProjectClassifier(
    const core::Project& project, const std::string& source, const std::string& character,
    const ProjectTrainingOptions& options, bool incremental = false);

// The session for the panel: set and warm start as TrainProjectClassifier
// makes them, not run yet.
core::Expected<std::unique_ptr<TrainingSession>> MakeTrainingSession(
    const core::Project& project, const std::string& source, const std::string& character,
    const ProjectTrainingOptions& options, bool incremental);

}  // namespace kinevo::session
