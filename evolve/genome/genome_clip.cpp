#include "evolve/genome/genome_clip.h"

#include <algorithm>
#include <string>

namespace kinevo::evolve {

core::Curve CurveFromGene(const Gene& gene, float duration) {
  std::vector<core::Key> keys;
  keys.reserve(gene.points.size());
  for (const ControlPoint& p : gene.points) {
    keys.push_back(core::MakeKey(p.time * duration, p.value, core::Interpolation::kBezier));
  }
  return core::Curve(std::move(keys));
}

Gene GeneFromCurve(int dof, const core::Curve& curve, float duration, int max_points,
                   float empty_value) {
  Gene gene;
  gene.dof = dof;
  max_points = std::max(2, max_points);
  if (curve.empty() || !(duration > 0.0f)) {
    const float v = curve.empty() ? empty_value : curve.Evaluate(0.0f);
    gene.points = {{0.0f, v}, {1.0f, v}};
    return gene;
  }
  int interior = 0;
  for (const core::Key& k : curve.keys()) {
    const float u = k.time / duration;
    if (u >= kMinTimeGap && u <= 1.0f - kMinTimeGap) ++interior;
  }
  if (interior + 2 > max_points) {
    gene.points.reserve(static_cast<size_t>(max_points));
    for (int i = 0; i < max_points; ++i) {
      const float u = static_cast<float>(i) / static_cast<float>(max_points - 1);
      gene.points.push_back({u, curve.Evaluate(u * duration)});
    }
    return gene;
  }
  gene.points.reserve(static_cast<size_t>(interior + 2));
  gene.points.push_back({0.0f, curve.Evaluate(0.0f)});
  for (const core::Key& k : curve.keys()) {
    const float u = k.time / duration;
    if (u < kMinTimeGap || u > 1.0f - kMinTimeGap) continue;
    if (u - gene.points.back().time < kMinTimeGap) continue;
    gene.points.push_back({u, k.value});
  }
  gene.points.push_back({1.0f, curve.Evaluate(duration)});
  return gene;
}

Gene GeneFromClip(const core::Clip& clip, const core::Skeleton& skeleton, int dof, int max_points) {
  assert(dof >= 0 && dof < skeleton.DofCount());
  const core::Dof& d = skeleton.dof(dof);
  const int channel = clip.FindChannel(d.name, core::ChannelKind::kDof);
  static const core::Curve kEmpty;
  if (channel >= 0 && !clip.channels[static_cast<size_t>(channel)].modifiers.empty()) {
    // The gene follows what the channel plays, modifiers included: its
    // samples at max_points evenly spaced times.
    const core::Channel& ch = clip.channels[static_cast<size_t>(channel)];
    max_points = std::max(2, max_points);
    std::vector<core::Key> keys;
    for (int i = 0; i < max_points; ++i) {
      const float t = clip.duration * static_cast<float>(i) / static_cast<float>(max_points - 1);
      keys.push_back(core::MakeKey(t, core::EvaluateChannel(ch, clip.frame_rate, t),
                                   core::Interpolation::kBezier));
    }
    return GeneFromCurve(dof, core::Curve(std::move(keys)), clip.duration, max_points,
                         d.default_value);
  }
  const core::Curve& curve =
      channel >= 0 ? clip.channels[static_cast<size_t>(channel)].curve : kEmpty;
  return GeneFromCurve(dof, curve, clip.duration, max_points, d.default_value);
}

Genome GenomeFromClip(const core::Clip& clip, const core::Skeleton& skeleton,
                      std::span<const int> dofs, int max_points) {
  Genome genome;
  genome.genes.reserve(dofs.size());
  for (int dof : dofs) genome.genes.push_back(GeneFromClip(clip, skeleton, dof, max_points));
  return genome;
}

std::vector<GeneLimits> GeneLimitsFor(const core::Skeleton& skeleton, std::span<const int> dofs,
                                      int max_points) {
  std::vector<GeneLimits> limits;
  limits.reserve(dofs.size());
  for (int dof : dofs) {
    assert(dof >= 0 && dof < skeleton.DofCount());
    limits.push_back({skeleton.dof(dof).min, skeleton.dof(dof).max, max_points});
  }
  return limits;
}

core::Expected<core::Clip> BuildClip(const core::Clip& base, const Genome& genome,
                                     const core::Skeleton& skeleton) {
  core::Clip clip = base;
  std::vector<bool> seen(static_cast<size_t>(skeleton.DofCount()), false);
  for (int s = 0; s < genome.GeneCount(); ++s) {
    const Gene& gene = genome.genes[static_cast<size_t>(s)];
    if (gene.dof < 0 || gene.dof >= skeleton.DofCount()) {
      return core::Status::Error("genome gene " + std::to_string(s) + ": DOF index " +
                                 std::to_string(gene.dof) + " is not a DOF of the skeleton (" +
                                 std::to_string(skeleton.DofCount()) + " DOFs)");
    }
    if (seen[static_cast<size_t>(gene.dof)]) {
      return core::Status::Error("genome gene " + std::to_string(s) + ": DOF '" +
                                 skeleton.dof(gene.dof).name + "' is evolved by two genes");
    }
    seen[static_cast<size_t>(gene.dof)] = true;
    clip.GetOrAddChannel(skeleton.dof(gene.dof).name, core::ChannelKind::kDof).curve =
        CurveFromGene(gene, base.duration);
  }
  return clip;
}

}  // namespace kinevo::evolve
