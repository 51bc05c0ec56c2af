#include "core/curve/key_move.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace kinevo::core {
namespace {

Status CheckIndices(const Curve& curve, std::span<const int> indices) {
  if (indices.empty()) return Status::Error("no keys selected");
  for (size_t i = 0; i < indices.size(); ++i) {
    const int k = indices[i];
    if (k < 0 || k >= curve.KeyCount()) {
      const int n = curve.KeyCount();
      return Status::Error("key " + std::to_string(k) + " does not exist (the curve has " +
                           std::to_string(n) + (n == 1 ? " key)" : " keys)"));
    }
    if (std::find(indices.begin(), indices.begin() + static_cast<std::ptrdiff_t>(i), k) !=
        indices.begin() + static_cast<std::ptrdiff_t>(i)) {
      return Status::Error("key " + std::to_string(k) + " is listed twice");
    }
  }
  return Status::Ok();
}

}  // namespace

Expected<Curve> MoveKeys(const Curve& curve, std::span<const int> indices,
                         const std::function<Key(const Key&)>& move) {
  if (Status s = CheckIndices(curve, indices); !s) return s;
  std::vector<Key> still;
  std::vector<Key> moved;
  for (int i = 0; i < curve.KeyCount(); ++i) {
    if (std::find(indices.begin(), indices.end(), i) == indices.end()) {
      still.push_back(curve.key(i));
    } else {
      moved.push_back(move(curve.key(i)));
    }
  }
  Curve result(std::move(still));
  for (const Key& k : moved) result.InsertKey(k);
  result.set_extrapolation(curve.extrapolation());
  return result;
}

Expected<Curve> MoveKeys(const Curve& curve, std::span<const int> indices, float dt, float dv) {
  if (!std::isfinite(dt) || !std::isfinite(dv)) return Status::Error("the offset is not finite");
  const glm::vec2 d(dt, dv);
  return MoveKeys(curve, indices, [&](const Key& key) {
    Key k = key;
    k.time += dt;
    k.value += dv;
    k.left_handle += d;
    k.right_handle += d;
    return k;
  });
}

}  // namespace kinevo::core
