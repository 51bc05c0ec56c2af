#include "core/clip/key_reduction.h"

#include <algorithm>
#include <vector>

#include "core/io/gltf/key_reduction.h"  // ReduceScalarSamples: the exporter's reduction

namespace kinevo::core {

size_t ReduceClipKeys(Clip& clip, const Skeleton& skeleton, KeyReductionTolerance tolerance) {
  size_t removed = 0;
  std::vector<float> times, values;
  for (Channel& ch : clip.channels) {
    float tol = tolerance.translation;
    if (ch.kind == ChannelKind::kDof) {
      const int d = skeleton.FindDof(ch.target);
      if (d < 0) continue;
      tol = IsRotation(skeleton.dof(d).kind) ? tolerance.rotation : tolerance.translation;
    }
    const std::vector<Key>& keys = ch.curve.keys();
    if (!(tol > 0.0f) || keys.size() < 3) continue;
    if (!std::all_of(keys.begin(), keys.end(),
                     [](const Key& k) { return k.interpolation == Interpolation::kLinear; })) {
      continue;
    }
    times.resize(keys.size());
    values.resize(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) {
      times[i] = keys[i].time;
      values[i] = keys[i].value;
    }
    const std::vector<int> kept = ReduceScalarSamples(times, values, tol);
    if (kept.size() == keys.size()) continue;
    std::vector<Key> reduced;
    reduced.reserve(kept.size());
    for (int k : kept) reduced.push_back(keys[static_cast<size_t>(k)]);
    removed += keys.size() - reduced.size();
    const Extrapolation extrapolation = ch.curve.extrapolation();
    ch.curve = Curve(std::move(reduced));
    ch.curve.set_extrapolation(extrapolation);
  }
  return removed;
}

}  // namespace kinevo::core
