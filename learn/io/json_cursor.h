// JsonCursor: a JSON value together with the file it came from and its JSON
// pointer path, so every read that fails says where ("model.json
// /hidden_weights/3/2: expected a number, got a string"). Used by learn/'s
// model and dataset readers. Never throws.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "core/base/status.h"

namespace kinevo::learn {

class JsonCursor {
 public:
  // `value` must outlive the cursor and every cursor made from it.
  JsonCursor(const nlohmann::json& value, std::string source, std::string path = "")
      : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& source() const { return source_; }
  // The JSON pointer of this value; "" for the document root.
  const std::string& path() const { return path_; }

  // "<source> <path>: <what>" (the root's path prints as "/").
  core::Status Error(std::string_view what) const;

  // Type checks with an "expected an object, got a string" message.
  core::Status ExpectObject() const;
  core::Status ExpectArray() const;

  bool Has(std::string_view key) const;
  // A member of an object; fails with "missing member \"key\"" when absent.
  core::Expected<JsonCursor> Member(std::string_view key) const;
  // An element of an array; i < size().
  JsonCursor Element(size_t i) const;
  size_t size() const { return value_->size(); }

  core::Expected<double> Number() const;
  // An integer within [min, max].
  core::Expected<int64_t> Integer(int64_t min, int64_t max) const;
  core::Expected<std::string> String() const;
  core::Expected<bool> Bool() const;

  // Member(key) then the typed read, in one step.
  core::Expected<double> NumberAt(std::string_view key) const;
  core::Expected<int64_t> IntegerAt(std::string_view key, int64_t min, int64_t max) const;
  core::Expected<std::string> StringAt(std::string_view key) const;

 private:
  const nlohmann::json* value_;
  std::string source_;
  std::string path_;
};

// The JSON type name used in messages: "a number", "a string", "null"...
std::string JsonTypeName(const nlohmann::json& value);

// Parses text without exceptions; the error names the source and the byte
// offset nlohmann reports.
core::Expected<nlohmann::json> ParseJson(std::string_view text, std::string_view source);

// An Eigen vector as a JSON array of numbers (model and classifier files).
nlohmann::json VectorToJson(const Eigen::VectorXd& v);
// Reads parent[key] as an array of exactly `size` numbers into *out; errors
// name the JSON path ("... /hidden_biases: expected 8 numbers, got 7").
core::Status ReadVector(const JsonCursor& parent, std::string_view key, Eigen::Index size,
                        Eigen::VectorXd* out);

}  // namespace kinevo::learn
