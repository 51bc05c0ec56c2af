// Key reduction for resampled animation channels, and the interpolation rules
// of glTF samplers that both the exporter (to check its error) and the
// importer (to evaluate) use, so the two agree to the last bit.
//
// Reduction is greedy: from each kept sample, the next kept sample is the
// furthest one such that interpolating between the two (lerp, or slerp for
// rotations) reproduces every sample in between within the tolerance. The
// furthest fit is found by galloping then bisection: O(L log L) per kept
// segment of L samples, so O(n log L) for a channel of n samples (linear in n
// for a bounded key spacing). A probe costs O(L) with no transcendental call
// per sample (the slerp angle advances by a rotation recurrence). The first
// and last samples, and samples marked `keep`, are always kept. Exact for
// piecewise-linear data: a straight run collapses to its ends.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace kinevo::core {

// Indices (increasing) of the samples to keep. `times` strictly increasing,
// same size as `values`; `keep` empty or same size (non-zero = must keep).
// Tolerance: Euclidean distance for vec3, absolute difference for scalars.
std::vector<int> ReduceLinearSamples(std::span<const float> times,
                                     std::span<const glm::vec3> values, float tolerance,
                                     std::span<const char> keep = {});
std::vector<int> ReduceScalarSamples(std::span<const float> times, std::span<const float> values,
                                     float tolerance, std::span<const char> keep = {});
// Rotations: the tolerance is the angle (radians) between the slerp
// reconstruction and the sample. Consecutive samples must already lie in one
// hemisphere (dot >= 0); a kept pair never spans more than a half turn.
std::vector<int> ReduceSlerpSamples(std::span<const float> times, std::span<const glm::quat> values,
                                    float tolerance, std::span<const char> keep = {});

// glTF's slerp (KHR spec, appendix on interpolation): shortest path, computed
// in double; nlerp-exact for nearly equal inputs. u in [0, 1].
glm::quat GltfSlerp(const glm::quat& a, const glm::quat& b, float u);

// GltfSlerp over one key segment with the per-segment work (hemisphere, angle)
// done once: At(u) equals GltfSlerp(a, b, u) bit for bit.
class GltfSlerpSegment {
 public:
  GltfSlerpSegment(const glm::quat& a, const glm::quat& b);
  glm::quat At(float u) const;

 private:
  glm::dquat qa_, qb_;
  bool lerp_ = false;
  double theta_ = 0.0, s_ = 1.0;
};

// glTF cubic spline (Hermite) of one component: values v0, v1, out-tangent b0
// of key 0, in-tangent a1 of key 1, key spacing dt, u in [0, 1].
float GltfCubicSpline(float v0, float b0, float a1, float v1, float dt, float u);

}  // namespace kinevo::core
