// The classifier as a user's session uses it, in `kinevo-cli train` /
// `classify` and the editor alike: a dataset turned into a validated
// classifier config and its training examples (the bundled characters'
// sections when the dataset gives none), and the retarget-or-bake rule that
// turns a clip or a capture into baked motions on the skeleton the
// classifier reads.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/io/retarget/retarget.h"
#include "core/project/project.h"
#include "core/skeleton/skeleton.h"
#include "learn/classifier/dataset.h"
#include "learn/classifier/motion_classifier.h"
#include "learn/classifier/motion_source.h"

namespace kinevo::session {

// ---- Training -----------------------------------------------------------------

// The dataset's sections, or the bundled character's
// (assets::ClassifierSections) resolved on the dataset's skeleton. Errors
// name `dataset_path`.
core::Expected<std::vector<learn::Section>> SectionsFor(const learn::MotionDataset& dataset,
                                                        const std::string& dataset_path);

// Spectrum settings that override the dataset's recommendation (the
// command line's --features, --samples, --bins, --first-bin).
struct SpectrumOverride {
  // When set, its real / imaginary / magnitude flags replace the dataset's.
  std::optional<learn::SpectrumOptions> features;
  int sample_count = -1;  // N, when > 0
  int bin_count = -1;     // K, when > 0
  int first_bin = -1;     // when >= 0
};

struct TrainingSetup {
  learn::ClassifierConfig config;               // validated
  std::vector<learn::LabelledMotion> examples;  // the training set, augmented; never empty
};

// `base` carries the network sizes and probability settings; sections,
// spectrum, labels and character come from `dataset` (then `spectrum`).
// With `augment` false the dataset's "augment" settings are ignored. Errors
// name `dataset_path` ("DATASET /augment: ...", "DATASET: has no training
// examples").
core::Expected<TrainingSetup> MakeTrainingSetup(const learn::MotionDataset& dataset,
                                                const std::string& dataset_path,
                                                learn::ClassifierConfig base,
                                                const SpectrumOverride& spectrum, bool augment);

// ---- Recognition: the skeleton a classifier reads ------------------------------

struct ClassifierTarget {
  std::string name;  // the character's name
  core::Skeleton skeleton;
};

// The bundled character (humanoid, walker) the model names. Fails when it
// names none or one that is not bundled ("the model reads character "x",
// which is not bundled"); the caller then asks for a project's character.
core::Expected<ClassifierTarget> BundledTarget(const learn::MotionClassifier& classifier);

// Character `name` of `project`; errors name `project_path`.
core::Expected<ClassifierTarget> ProjectTarget(const core::Project& project,
                                               const std::string& project_path,
                                               const std::string& name);

// The retarget-or-bake rule: a clip of the target's own character (same
// name and DOF count) is baked as it is; any other is retargeted onto the
// target by `map` (learn::JointMapByName when empty), then baked. Errors
// say which ("cannot retarget clip "x" onto walker: ...", "clip "x": ...").
core::Expected<core::BakedClip> MotionOnTarget(const core::Clip& clip,
                                               const core::Skeleton& clip_skeleton,
                                               const ClassifierTarget& target,
                                               const core::JointMap& map = {});

// Every clip of `project` (only `clip_name` when not empty) as motions on
// the target, named "PROJECT_PATH:CLIP". Errors name `project_path`.
core::Expected<std::vector<learn::NamedMotion>> ProjectMotions(const core::Project& project,
                                                               const std::string& project_path,
                                                               const std::string& clip_name,
                                                               const ClassifierTarget& target,
                                                               const core::JointMap& map = {});

// A motion source named as on the command line: "PROJECT.kinevo" (all its
// clips), "PROJECT.kinevo:CLIP", or a capture file (BVH, glTF, GLB;
// learn::LoadCaptureMotions), as motions on the target.
core::Expected<std::vector<learn::NamedMotion>> LoadMotions(const std::string& source,
                                                            const ClassifierTarget& target,
                                                            const core::JointMap& map = {});

}  // namespace kinevo::session
