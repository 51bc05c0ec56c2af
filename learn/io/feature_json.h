// JSON forms of the feature settings shared by model and dataset files:
//   spectrum: {"sample_count": 64, "bin_count": 8, "real": true,
//              "imaginary": false, "magnitude": false, "normalise": false}
//   sections: [{"name": "left_leg", "dofs": [6, 7, 8]}, ...]
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/status.h"
#include "learn/features/spectrum.h"
#include "core/base/json_reader.h"

namespace kinevo::learn {

nlohmann::json SpectrumOptionsToJson(const SpectrumOptions& options);
// Absent members keep their defaults; the result is validated, with the
// error naming the JSON path.
core::Expected<SpectrumOptions> SpectrumOptionsFromJson(const core::JsonCursor& cursor);

nlohmann::json SectionsToJson(const std::vector<Section>& sections);
// Names must be unique and non-empty, DOF indices >= 0.
core::Expected<std::vector<Section>> SectionsFromJson(const core::JsonCursor& cursor);

}  // namespace kinevo::learn
