#include "core/base/json_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace kinevo::core {

namespace {

void AppendPointerToken(std::string_view key, std::string* out) {
  for (char c : key) {
    if (c == '~') {
      *out += "~0";
    } else if (c == '/') {
      *out += "~1";
    } else {
      *out += c;
    }
  }
}

}  // namespace

std::string JsonPointerToken(std::string_view key) {
  std::string out;
  AppendPointerToken(key, &out);
  return out;
}

std::string JsonTypeName(const nlohmann::json& value) {
  switch (value.type()) {
    case nlohmann::json::value_t::null:
      return "null";
    case nlohmann::json::value_t::object:
      return "an object";
    case nlohmann::json::value_t::array:
      return "an array";
    case nlohmann::json::value_t::string:
      return "a string";
    case nlohmann::json::value_t::boolean:
      return "a boolean";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned:
    case nlohmann::json::value_t::number_float:
      return "a number";
    case nlohmann::json::value_t::binary:
      return "binary data";
    case nlohmann::json::value_t::discarded:
      return "a discarded value";
  }
  return "an unknown value";
}

Expected<nlohmann::json> ParseJson(std::string_view text, std::string_view source) {
  // nlohmann reports the failure position only through its exception; it is
  // caught here and never crosses the module boundary.
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return Status::Error(std::string(source) + ": not valid JSON (byte " + std::to_string(e.byte) +
                         "): " + e.what());
  } catch (const nlohmann::json::exception& e) {
    // A number too large for a double ("1e999") is out_of_range.406, not a
    // parse_error: without this a damaged file crashed every reader.
    return Status::Error(std::string(source) + ": not valid JSON: " + e.what());
  }
}

std::string JsonCursor::MemberPath(std::string_view key) const {
  std::string path;
  // Escapes are rare; reserving for none makes the usual path one allocation.
  path.reserve(path_.size() + 1 + key.size());
  path += path_;
  path += '/';
  AppendPointerToken(key, &path);
  return path;
}

JsonCursor JsonCursor::Child(const nlohmann::json& value, std::string_view key) const {
  return JsonCursor(value, source_, MemberPath(key));
}

Status JsonCursor::Error(std::string_view what) const {
  std::string message;
  message.reserve(source_->size() + path_.size() + what.size() + 4);
  message += *source_;
  message += ' ';
  message += path_.empty() ? std::string_view("/") : std::string_view(path_);
  message += ": ";
  message += what;
  return Status::Error(std::move(message));
}

Status JsonCursor::ErrorAt(std::string_view key, std::string_view what) const {
  return JsonCursor(*value_, source_, MemberPath(key)).Error(what);
}

Status JsonCursor::ExpectObject() const {
  if (!value_->is_object()) return Error("expected an object, got " + JsonTypeName(*value_));
  return Status::Ok();
}

Status JsonCursor::ExpectArray() const {
  if (!value_->is_array()) return Error("expected an array, got " + JsonTypeName(*value_));
  return Status::Ok();
}

bool JsonCursor::Has(std::string_view key) const {
  return value_->is_object() && value_->contains(key);
}

std::optional<JsonCursor> JsonCursor::Find(std::string_view key) const {
  if (!value_->is_object()) return std::nullopt;
  auto it = value_->find(key);
  if (it == value_->end()) return std::nullopt;
  return Child(*it, key);
}

Expected<JsonCursor> JsonCursor::Member(std::string_view key) const {
  if (Status s = ExpectObject(); !s.ok()) return s;
  if (std::optional<JsonCursor> member = Find(key)) return *std::move(member);
  return Error("missing member \"" + std::string(key) + "\"");
}

JsonCursor JsonCursor::Element(size_t i) const {
  char digits[24];
  const auto end = std::to_chars(digits, digits + sizeof(digits), i).ptr;
  std::string path;
  path.reserve(path_.size() + 1 + static_cast<size_t>(end - digits));
  path += path_;
  path += '/';
  path.append(digits, end);
  return JsonCursor((*value_)[i], source_, std::move(path));
}

Expected<double> JsonCursor::Number() const {
  if (!value_->is_number()) return Error("expected a number, got " + JsonTypeName(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) return Error("expected a finite number");
  return v;
}

Expected<int64_t> JsonCursor::Integer(int64_t min, int64_t max) const {
  if (!value_->is_number_integer()) {
    return Error("expected an integer, got " + (value_->is_number()
                                                    ? std::string("a fractional number")
                                                    : JsonTypeName(*value_)));
  }
  int64_t v = 0;
  if (value_->is_number_unsigned()) {
    const uint64_t u = value_->get<uint64_t>();
    if (u > static_cast<uint64_t>(max)) {
      return Error("expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                   "], got " + std::to_string(u));
    }
    v = static_cast<int64_t>(u);
  } else {
    v = value_->get<int64_t>();
  }
  if (v < min || v > max) {
    return Error("expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) +
                 "], got " + std::to_string(v));
  }
  return v;
}

Expected<std::string> JsonCursor::String() const {
  if (!value_->is_string()) return Error("expected a string, got " + JsonTypeName(*value_));
  return value_->get<std::string>();
}

Expected<bool> JsonCursor::Bool() const {
  if (!value_->is_boolean()) return Error("expected a boolean, got " + JsonTypeName(*value_));
  return value_->get<bool>();
}

Expected<double> JsonCursor::NumberAt(std::string_view key) const {
  auto member = Member(key);
  if (!member.ok()) return member.status();
  return member->Number();
}

Expected<int64_t> JsonCursor::IntegerAt(std::string_view key, int64_t min, int64_t max) const {
  auto member = Member(key);
  if (!member.ok()) return member.status();
  return member->Integer(min, max);
}

Expected<std::string> JsonCursor::StringAt(std::string_view key) const {
  auto member = Member(key);
  if (!member.ok()) return member.status();
  return member->String();
}

Status JsonCursor::OptionalNumber(std::string_view key, double lo, double hi, double* out) const {
  if (Status s = ExpectObject(); !s.ok()) return s;
  const std::optional<JsonCursor> member = Find(key);
  if (!member) return Status::Ok();
  Expected<double> v = member->Number();
  if (!v.ok()) return v.status();
  if (!(*v >= lo && *v <= hi)) {
    std::ostringstream s;
    s << "expected a number in [" << lo << ", " << hi << "], got " << *v;
    return member->Error(s.str());
  }
  *out = *v;
  return Status::Ok();
}

Status JsonCursor::OptionalNumber(std::string_view key, double lo, double hi, float* out) const {
  double v = static_cast<double>(*out);
  if (Status s = OptionalNumber(key, lo, hi, &v); !s.ok()) return s;
  *out = static_cast<float>(v);
  return Status::Ok();
}

Status JsonCursor::OptionalInteger(std::string_view key, int64_t lo, int64_t hi,
                                   int64_t* out) const {
  if (Status s = ExpectObject(); !s.ok()) return s;
  const std::optional<JsonCursor> member = Find(key);
  if (!member) return Status::Ok();
  Expected<int64_t> v = member->Integer(lo, hi);
  if (!v.ok()) return v.status();
  *out = *v;
  return Status::Ok();
}

Status JsonCursor::OptionalInteger(std::string_view key, int lo, int hi, int* out) const {
  int64_t v = *out;
  if (Status s = OptionalInteger(key, int64_t{lo}, int64_t{hi}, &v); !s.ok()) return s;
  *out = static_cast<int>(v);
  return Status::Ok();
}

Status JsonCursor::OptionalString(std::string_view key, std::string* out) const {
  if (Status s = ExpectObject(); !s.ok()) return s;
  const std::optional<JsonCursor> member = Find(key);
  if (!member) return Status::Ok();
  Expected<std::string> v = member->String();
  if (!v.ok()) return v.status();
  *out = std::move(v).value();
  return Status::Ok();
}

Status JsonCursor::OptionalBool(std::string_view key, bool* out) const {
  if (Status s = ExpectObject(); !s.ok()) return s;
  const std::optional<JsonCursor> member = Find(key);
  if (!member) return Status::Ok();
  Expected<bool> v = member->Bool();
  if (!v.ok()) return v.status();
  *out = *v;
  return Status::Ok();
}

std::optional<JsonCursor> JsonCursor::FirstUnknownMember(
    std::initializer_list<std::string_view> known) const {
  if (!value_->is_object()) return std::nullopt;
  for (const auto& item : value_->items()) {
    if (std::find(known.begin(), known.end(), item.key()) == known.end()) {
      return Child(item.value(), item.key());
    }
  }
  return std::nullopt;
}

Status JsonCursor::ExpectKeys(std::initializer_list<std::string_view> known) const {
  if (Status s = ExpectObject(); !s.ok()) return s;
  if (std::optional<JsonCursor> unknown = FirstUnknownMember(known)) {
    return unknown->Error("unknown key");
  }
  return Status::Ok();
}

}  // namespace kinevo::core
