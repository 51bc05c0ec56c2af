// learn's JSON helpers for Eigen vectors, built on the one JSON reader
// (core/base/json_reader.h), whose JsonCursor, ParseJson and JsonTypeName
// learn's model and dataset readers use.
#pragma once

#include <string_view>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/base/status.h"

namespace kinevo::learn {

// An Eigen vector as a JSON array of numbers (model and classifier files).
nlohmann::json VectorToJson(const Eigen::VectorXd& v);
// Reads parent[key] as an array of exactly `size` numbers into *out; errors
// name the JSON path ("... /hidden_biases: expected 8 numbers, got 7").
core::Status ReadVector(const core::JsonCursor& parent, std::string_view key, Eigen::Index size,
                        Eigen::VectorXd* out);

}  // namespace kinevo::learn
