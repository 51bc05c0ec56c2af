// The labelled-motion dataset file: the training material of the motion
// classifier, a JSON file the user extends by hand or from the editor.
// docs/LEARNING.md §5 documents every member; in short:
//
//   {
//     "format": "kinevo-motion-dataset",
//     "version": 1,
//     "labels": ["walk", "run", "kick", "punch", "jump", "wave"],   // optional
//     // the skeleton every example is baked on (captures and other
//     // characters' clips are retargeted onto it); optional
//     "character": {"project": "../demo/demo.kinevo", "name": "humanoid"},
//     // optional; DOFs by index, or by name / joint when "character" is set
//     "sections": [{"name": "left_leg", "dofs": ["l_thigh.rx", ...]},
//                  {"name": "right_leg", "joints": ["r_thigh", "r_knee"]}, ...],
//     // optional: the feature settings recommended for these motions
//     "spectrum": {"sample_count": 64, "bin_count": 8, "first_bin": 1},
//     // optional: variants added to the training examples (augment.h)
//     "augment": {"variants_per_example": 4, "max_time_warp": 0.2,
//                 "max_amplitude_change": 0.15, "noise_sigma": 0.01,
//                 "mirror": true, "seed": 1},
//     "examples": [
//       // a clip of a project file (path relative to this file):
//       {"label": "walk", "project": "../demo/demo.kinevo", "clip": "walk"},
//       // a BVH capture or a glTF file, retargeted onto "character", a
//       // window of it (seconds), held out of training for evaluation:
//       {"label": "walk", "bvh": "walk.bvh", "start": 1.2, "end": 2.3,
//        "split": "test", "note": "why this window"},
//       {"label": "kick", "gltf": "kick.glb", "clip": "Kick"},
//       // or inline samples, frame-major, one array of channel values per frame:
//       {"label": "kick", "name": "kick_07", "frame_rate": 30,
//        "frames": [[0.0, 0.1, ...], [0.0, 0.12, ...], ...]},
//       // any example may relabel single sections:
//       {"label": "walk", "section_labels": {"right_arm": "wave"}, ...}
//     ]
//   }
//
// Inline examples may give "dof_count" when their trailing channels are
// environment channels (default: every channel is a DOF). "labels", when
// present, fixes the class order; otherwise it is the standard labels
// followed by any others in order of first use. Errors name the file and
// the JSON path ("train.json /examples/4/frames/12: expected 10 values, got
// 9").
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "core/base/status.h"
#include "core/skeleton/skeleton.h"
#include "learn/classifier/augment.h"
#include "learn/classifier/motion_classifier.h"

namespace kinevo::learn {

inline constexpr int kDatasetFormatVersion = 1;

struct MotionDataset {
  std::vector<std::string> labels;            // empty when the file does not fix them
  std::vector<Section> sections;              // empty when the file does not give them
  std::vector<LabelledMotion> examples;       // "split": "train" (the default)
  std::vector<LabelledMotion> test_examples;  // "split": "test": held out of training

  // The character every example is baked on ("" when the file names none;
  // then examples keep their own skeletons). character_project is the
  // project path as resolved when loading.
  std::string character;
  std::string character_project;
  core::Skeleton skeleton;

  // The "augment" settings; augment.mirror_map is made from the character's
  // DOF names (MirrorMapFromNames) when "mirror" is true.
  // The "spectrum" settings the file recommends for its motions (train's
  // defaults; command-line options override them).
  bool has_spectrum = false;
  SpectrumOptions spectrum;

  bool has_augment = false;
  AugmentOptions augment;
  // Per training example: its "variants" (overriding
  // augment.variants_per_example), or -1.
  std::vector<int> variants;
};

// The class list: `labels` if given, else the standard labels then any other
// label used by an example or a section override, in order of first use.
std::vector<std::string> DatasetLabels(const MotionDataset& dataset);

// Parses a dataset. Project paths are resolved against base_dir (the
// dataset file's directory; "" for the working directory).
core::Expected<MotionDataset> DatasetFromJson(const nlohmann::json& value, std::string_view source,
                                              const std::string& base_dir);
core::Expected<MotionDataset> LoadDataset(const std::string& file);

// The training examples followed by their augmented variants (when the file
// asks for them; example k's variants are drawn with seed augment.seed + k,
// so adding an example does not change the others'); the held-out examples
// are never augmented.
core::Expected<std::vector<LabelledMotion>> TrainingExamples(const MotionDataset& dataset);

// Every example is written inline (so augmented examples can be saved).
nlohmann::json DatasetToJson(const MotionDataset& dataset);
core::Status SaveDataset(const MotionDataset& dataset, const std::string& file);

}  // namespace kinevo::learn
