#include "learn/io/json_cursor.h"

namespace kinevo::learn {

nlohmann::json VectorToJson(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

core::Status ReadVector(const core::JsonCursor& parent, std::string_view key, Eigen::Index size,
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
