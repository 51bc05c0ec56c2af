// JsonCursor: a JSON value together with the file it came from and its JSON
// pointer path, so every read that fails says where ("model.json
// /hidden_weights/3/2: expected a number, got a string"). The one JSON reader
// of Kinevo: learn's model and dataset files, the evolution config, the
// editor's preferences and .kinevo projects (a sticky-error layer over it in
// core/project/project_reader.cpp) are all read through it. Never throws.
//
// Messages are "<source> <pointer>: <what>" (the root prints as "/"):
//   wrong type      "expected a number, got a string"
//   out of range    "expected an integer in [1, 10], got 12"
//                   "expected a number in [0, 1], got 1.5"
//   missing member  "missing member \"key\""
//   unknown member  "unknown key" (at the member's own path; ExpectKeys)
//
// Cursors are cheap to copy and to descend: the source name is shared (one
// immutable string for a whole document), a member is found with one lookup
// (Find), and a child's path is built with one allocation. A schema reader
// can therefore make a cursor per value it reads.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "core/base/status.h"

namespace kinevo::core {

class JsonCursor {
 public:
  // `value` must outlive the cursor and every cursor made from it.
  JsonCursor(const nlohmann::json& value, std::string source, std::string path = "")
      : value_(&value),
        source_(std::make_shared<const std::string>(std::move(source))),
        path_(std::move(path)) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& source() const { return *source_; }
  // The JSON pointer of this value; "" for the document root.
  const std::string& path() const { return path_; }

  // "<source> <path>: <what>" (the root's path prints as "/").
  Status Error(std::string_view what) const;
  // The same at member `key` of this value, whether or not it is there
  // ("<source> <path>/<key>: <what>").
  Status ErrorAt(std::string_view key, std::string_view what) const;

  // Type checks with an "expected an object, got a string" message.
  Status ExpectObject() const;
  Status ExpectArray() const;

  bool Has(std::string_view key) const;
  // A member of an object, or nullopt when this is not an object or has no
  // such member; one lookup, for readers with their own missing-member words.
  std::optional<JsonCursor> Find(std::string_view key) const;
  // A member of an object; fails with "missing member \"key\"" when absent.
  Expected<JsonCursor> Member(std::string_view key) const;
  // An element of an array; i < size().
  JsonCursor Element(size_t i) const;
  size_t size() const { return value_->size(); }

  Expected<double> Number() const;
  // An integer within [min, max].
  Expected<int64_t> Integer(int64_t min, int64_t max) const;
  Expected<std::string> String() const;
  Expected<bool> Bool() const;

  // Member(key) then the typed read, in one step.
  Expected<double> NumberAt(std::string_view key) const;
  Expected<int64_t> IntegerAt(std::string_view key, int64_t min, int64_t max) const;
  Expected<std::string> StringAt(std::string_view key) const;

  // Optional members with a range: an absent key leaves *out unchanged and
  // is OK; a present one must have the type (and lie in [lo, hi]). This
  // value must be an object.
  Status OptionalNumber(std::string_view key, double lo, double hi, double* out) const;
  Status OptionalNumber(std::string_view key, double lo, double hi, float* out) const;
  Status OptionalInteger(std::string_view key, int64_t lo, int64_t hi, int64_t* out) const;
  Status OptionalInteger(std::string_view key, int lo, int hi, int* out) const;
  Status OptionalString(std::string_view key, std::string* out) const;
  Status OptionalBool(std::string_view key, bool* out) const;

  // This value is an object whose members are all in `known`; the first
  // other member fails as "<source> <path>/<member>: unknown key", so a
  // misspelt key is not silently ignored.
  Status ExpectKeys(std::initializer_list<std::string_view> known) const;
  // The first member of this object whose key is not in `known`, or nullopt
  // (also when this is not an object), for readers that word the refusal
  // themselves.
  std::optional<JsonCursor> FirstUnknownMember(std::initializer_list<std::string_view> known) const;

 private:
  JsonCursor(const nlohmann::json& value, std::shared_ptr<const std::string> source,
             std::string path)
      : value_(&value), source_(std::move(source)), path_(std::move(path)) {}

  // A cursor at `value`, the member `key` of this object.
  JsonCursor Child(const nlohmann::json& value, std::string_view key) const;
  std::string MemberPath(std::string_view key) const;

  const nlohmann::json* value_;
  // Shared by every cursor of the document, so a copy costs no allocation.
  std::shared_ptr<const std::string> source_;
  std::string path_;
};

// A JSON pointer reference token (RFC 6901): "~" -> "~0", "/" -> "~1".
std::string JsonPointerToken(std::string_view key);

// The JSON type name used in messages: "a number", "a string", "null"...
std::string JsonTypeName(const nlohmann::json& value);

// Parses text without exceptions; the error names the source and the byte
// offset nlohmann reports.
Expected<nlohmann::json> ParseJson(std::string_view text, std::string_view source);

}  // namespace kinevo::core
