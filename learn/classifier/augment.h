// Data augmentation for the motion classifier: more labelled examples from
// the few an animator provides, by the variations that do not change what a
// motion is — a little time warp, a little more or less amplitude, sensor-
// like noise, and the mirror image (a left kick is still a kick).
//
// All functions are pure: they return a new BakedClip and never touch the
// input. Random ones take a seed.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "learn/classifier/motion_classifier.h"

namespace kinevo::learn {

// Re-times the clip (same frame count, same duration) by the monotonic warp
// of normalised time u in [0, 1]
//   s(u) = u + amount u (1 - u),   -1 < amount < 1 (so s' > 0),
// i.e. frame f shows the original at normalised time s(f / (F - 1)),
// linearly interpolated. amount > 0 plays the start faster and the end
// slower. Every channel is warped (environment too); the end frames stay.
core::BakedClip TimeWarp(const core::BakedClip& clip, double amount);

// Scales every DOF channel about its mean over the clip:
// x' = mean + factor (x - mean). Environment channels are left alone.
core::BakedClip ScaleAmplitude(const core::BakedClip& clip, double factor);

// Adds independent Gaussian noise of standard deviation sigma (radians or
// metres) to every DOF sample. Environment channels are left alone.
core::BakedClip AddNoise(const core::BakedClip& clip, double sigma, uint64_t seed);

// Left/right symmetry of a skeleton's DOFs (in practice made from its DOF
// names by the caller: "l_knee.rx" <-> "r_knee.rx", with the signs of the
// rotations whose axis flips under the mirror plane).
struct MirrorMap {
  // partner[d]: the DOF that d's value comes from in the mirror image (d
  // itself for a DOF on the centre line). Must be an involution.
  std::vector<int> partner;
  // sign[d]: +1 or -1, applied after the swap (e.g. -1 for yaw and roll of
  // centre-line joints when mirroring across the sagittal plane).
  std::vector<float> sign;
  // Sections that trade places ("left_leg" <-> "right_leg"), so per-section
  // labels follow the limb.
  std::vector<std::pair<std::string, std::string>> section_pairs;

  // partner and sign have dof_count entries each, partner is an involution
  // within [0, dof_count), every sign is +-1.
  core::Status Validate(int dof_count) const;
};

// The mirror image: DOF d of every frame becomes sign[d] * q[partner[d]].
// Fails when the map does not fit the clip's DOFs.
core::Expected<core::BakedClip> Mirror(const core::BakedClip& clip, const MirrorMap& map);

struct AugmentOptions {
  int variants_per_example = 4;       // random variants of each base example, >= 0
  double max_time_warp = 0.3;         // amount uniform in [-max, max], < 1
  double max_amplitude_change = 0.2;  // factor uniform in [1 - max, 1 + max], in [0, 1)
  double noise_sigma = 0.01;          // >= 0
  // When set, the mirror image of each example is added too and is itself
  // a base for random variants.
  bool mirror = false;
  MirrorMap mirror_map;
  uint64_t seed = 1;
  // With this probability a random variant holds one group of DOFs (one of
  // still_groups, in practice the classifier's sections) still at its mean
  // over the clip, keeping the label: a kick is still a kick when the arms
  // do not move. It teaches the whole-motion network not to lean on any one
  // section, which is what a character with fewer moving parts (the walker's
  // motions on the humanoid) or a capture with a stiff torso needs.
  // 0 (the default) draws no extra random numbers, so variants stay as
  // they were without it.
  double still_probability = 0.0;  // in [0, 1]
  std::vector<std::vector<int>> still_groups;

  core::Status Validate() const;
};

// Returns only the new examples (append them to the originals yourself):
// for each example, its mirror image if enabled, then variants_per_example
// random variants of each base (time warp, then amplitude, then noise).
// Names get "~mirror" and "~variant<k>" suffixes; labels are kept, and a
// mirrored example's section_labels follow MirrorMap::section_pairs.
core::Expected<std::vector<LabelledMotion>> Augment(std::span<const LabelledMotion> examples,
                                                    const AugmentOptions& options);

}  // namespace kinevo::learn
