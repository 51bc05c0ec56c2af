// The labelled-motion dataset file: the training material of the motion
// classifier, a JSON file the user extends by hand or from the editor.
//
//   {
//     "format": "kinevo-motion-dataset",
//     "version": 1,
//     "labels": ["walk", "run", "kick", "punch", "jump", "wave"],   // optional
//     "sections": [{"name": "left_leg", "dofs": [6, 7, 8]}, ...],   // optional
//     "examples": [
//       // a clip of a project file (path relative to this file), baked
//       // against its character's skeleton:
//       {"label": "walk", "project": "../demo/demo.kinevo", "clip": "walk"},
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
#include "learn/classifier/motion_classifier.h"

namespace kinevo::learn {

inline constexpr int kDatasetFormatVersion = 1;

struct MotionDataset {
  std::vector<std::string> labels;  // empty when the file does not fix them
  std::vector<Section> sections;    // empty when the file does not give them
  std::vector<LabelledMotion> examples;
};

// The class list: `labels` if given, else the standard labels then any other
// label used by an example or a section override, in order of first use.
std::vector<std::string> DatasetLabels(const MotionDataset& dataset);

// Parses a dataset. Project paths are resolved against base_dir (the
// dataset file's directory; "" for the working directory).
core::Expected<MotionDataset> DatasetFromJson(const nlohmann::json& value, std::string_view source,
                                              const std::string& base_dir);
core::Expected<MotionDataset> LoadDataset(const std::string& file);

// Every example is written inline (so augmented examples can be saved).
nlohmann::json DatasetToJson(const MotionDataset& dataset);
core::Status SaveDataset(const MotionDataset& dataset, const std::string& file);

}  // namespace kinevo::learn
