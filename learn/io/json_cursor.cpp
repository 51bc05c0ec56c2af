#include "learn/io/json_cursor.h"

#include <cmath>

namespace kinevo::learn {

namespace {

// JSON pointer escaping (RFC 6901): '~' -> "~0", '/' -> "~1".
std::string EscapePointerToken(std::string_view key) {
  std::string out;
  for (char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace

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

core::Expected<nlohmann::json> ParseJson(std::string_view text, std::string_view source) {
  // nlohmann reports the failure position only through its exception; it is
  // caught here and never crosses the module boundary.
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return core::Status::Error(std::string(source) + ": not valid JSON (byte " +
                               std::to_string(e.byte) + "): " + e.what());
  }
}

core::Status JsonCursor::Error(std::string_view what) const {
  return core::Status::Error(source_ + " " + (path_.empty() ? std::string("/") : path_) + ": " +
                             std::string(what));
}

core::Status JsonCursor::ExpectObject() const {
  if (!value_->is_object()) return Error("expected an object, got " + JsonTypeName(*value_));
  return core::Status::Ok();
}

core::Status JsonCursor::ExpectArray() const {
  if (!value_->is_array()) return Error("expected an array, got " + JsonTypeName(*value_));
  return core::Status::Ok();
}

bool JsonCursor::Has(std::string_view key) const {
  return value_->is_object() && value_->contains(key);
}

core::Expected<JsonCursor> JsonCursor::Member(std::string_view key) const {
  if (core::Status s = ExpectObject(); !s.ok()) return s;
  auto it = value_->find(key);
  if (it == value_->end()) return Error("missing member \"" + std::string(key) + "\"");
  return JsonCursor(*it, source_, path_ + "/" + EscapePointerToken(key));
}

JsonCursor JsonCursor::Element(size_t i) const {
  return JsonCursor((*value_)[i], source_, path_ + "/" + std::to_string(i));
}

core::Expected<double> JsonCursor::Number() const {
  if (!value_->is_number()) return Error("expected a number, got " + JsonTypeName(*value_));
  const double v = value_->get<double>();
  if (!std::isfinite(v)) return Error("expected a finite number");
  return v;
}

core::Expected<int64_t> JsonCursor::Integer(int64_t min, int64_t max) const {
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

core::Expected<std::string> JsonCursor::String() const {
  if (!value_->is_string()) return Error("expected a string, got " + JsonTypeName(*value_));
  return value_->get<std::string>();
}

core::Expected<bool> JsonCursor::Bool() const {
  if (!value_->is_boolean()) return Error("expected a boolean, got " + JsonTypeName(*value_));
  return value_->get<bool>();
}

core::Expected<double> JsonCursor::NumberAt(std::string_view key) const {
  auto member = Member(key);
  if (!member.ok()) return member.status();
  return member->Number();
}

core::Expected<int64_t> JsonCursor::IntegerAt(std::string_view key, int64_t min,
                                              int64_t max) const {
  auto member = Member(key);
  if (!member.ok()) return member.status();
  return member->Integer(min, max);
}

core::Expected<std::string> JsonCursor::StringAt(std::string_view key) const {
  auto member = Member(key);
  if (!member.ok()) return member.status();
  return member->String();
}

nlohmann::json VectorToJson(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

core::Status ReadVector(const JsonCursor& parent, std::string_view key, Eigen::Index size,
                        Eigen::VectorXd* out) {
  auto array = parent.Member(key);
  if (!array.ok()) return array.status();
  if (core::Status s = array->ExpectArray(); !s.ok()) return s;
  if (static_cast<Eigen::Index>(array->size()) != size) {
    return array->Error("expected " + std::to_string(size) + " numbers, got " +
                        std::to_string(array->size()));
  }
  out->resize(size);
  for (Eigen::Index i = 0; i < size; ++i) {
    auto v = array->Element(static_cast<size_t>(i)).Number();
    if (!v.ok()) return v.status();
    (*out)(i) = *v;
  }
  return core::Status::Ok();
}

}  // namespace kinevo::learn
