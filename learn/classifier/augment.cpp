#include "learn/classifier/augment.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "core/base/random.h"

namespace kinevo::learn {

core::BakedClip TimeWarp(const core::BakedClip& clip, double amount) {
  assert(amount > -1.0 && amount < 1.0);
  const int frames = clip.frame_count();
  if (frames < 2) return clip;
  std::vector<float> out = clip.values();
  const int channels = clip.channel_count();
  for (int f = 0; f < frames; ++f) {
    const double u = static_cast<double>(f) / (frames - 1);
    const double x = (u + amount * u * (1.0 - u)) * (frames - 1);
    int i = std::clamp(static_cast<int>(x), 0, frames - 2);
    const double w = std::clamp(x - i, 0.0, 1.0);
    for (int c = 0; c < channels; ++c) {
      const double a = clip.at(i, c), b = clip.at(i + 1, c);
      out[static_cast<size_t>(f) * channels + c] = static_cast<float>(a + (b - a) * w);
    }
  }
  // Blends of finite samples are finite: the checks of WithValues cannot fail.
  return clip.WithValues(std::move(out)).value();
}

core::BakedClip ScaleAmplitude(const core::BakedClip& clip, double factor) {
  if (clip.frame_count() < 1) return clip;
  std::vector<float> out = clip.values();
  const int dofs = std::min(clip.dof_count(), clip.channel_count());
  for (int c = 0; c < dofs; ++c) {
    double mean = 0.0;
    for (int f = 0; f < clip.frame_count(); ++f) mean += clip.at(f, c);
    mean /= clip.frame_count();
    for (int f = 0; f < clip.frame_count(); ++f) {
      out[static_cast<size_t>(f) * clip.channel_count() + c] =
          static_cast<float>(mean + factor * (clip.at(f, c) - mean));
    }
  }
  // Finite samples scaled by a finite factor stay finite.
  return clip.WithValues(std::move(out)).value();
}

core::BakedClip AddNoise(const core::BakedClip& clip, double sigma, uint64_t seed) {
  if (clip.frame_count() < 1) return clip;
  std::vector<float> out = clip.values();
  core::Rng random(seed);
  const int dofs = std::min(clip.dof_count(), clip.channel_count());
  for (int f = 0; f < clip.frame_count(); ++f) {
    for (int c = 0; c < dofs; ++c) {
      out[static_cast<size_t>(f) * clip.channel_count() + c] +=
          static_cast<float>(sigma * random.Normal());
    }
  }
  // Normal draws are finite, so the noisy samples are too.
  return clip.WithValues(std::move(out)).value();
}

core::Status MirrorMap::Validate(int dof_count) const {
  if (partner.size() != static_cast<size_t>(dof_count) ||
      sign.size() != static_cast<size_t>(dof_count)) {
    return core::Status::Error("mirror map: expected " + std::to_string(dof_count) +
                               " partners and signs (one per DOF), got " +
                               std::to_string(partner.size()) + " and " +
                               std::to_string(sign.size()));
  }
  for (int d = 0; d < dof_count; ++d) {
    const int p = partner[d];
    if (p < 0 || p >= dof_count) {
      return core::Status::Error("mirror map partner/" + std::to_string(d) + ": DOF " +
                                 std::to_string(p) + " is outside the " +
                                 std::to_string(dof_count) + " DOFs");
    }
    if (partner[p] != d) {
      return core::Status::Error("mirror map partner/" + std::to_string(d) + ": DOF " +
                                 std::to_string(d) + " mirrors to " + std::to_string(p) + " but " +
                                 std::to_string(p) + " mirrors to " + std::to_string(partner[p]));
    }
    if (sign[d] != 1.0f && sign[d] != -1.0f) {
      return core::Status::Error("mirror map sign/" + std::to_string(d) + ": expected 1 or -1");
    }
  }
  return core::Status::Ok();
}

core::Expected<core::BakedClip> Mirror(const core::BakedClip& clip, const MirrorMap& map) {
  if (core::Status s = map.Validate(clip.dof_count()); !s.ok()) return s;
  if (clip.frame_count() < 1) return clip;
  std::vector<float> out = clip.values();
  for (int f = 0; f < clip.frame_count(); ++f) {
    for (int d = 0; d < clip.dof_count(); ++d) {
      out[static_cast<size_t>(f) * clip.channel_count() + d] =
          map.sign[d] * clip.at(f, map.partner[d]);
    }
  }
  return clip.WithValues(std::move(out));
}

core::Status AugmentOptions::Validate() const {
  if (variants_per_example < 0) {
    return core::Status::Error("augment variants_per_example: expected >= 0");
  }
  if (!(max_time_warp >= 0.0 && max_time_warp < 1.0)) {
    return core::Status::Error("augment max_time_warp: expected in [0, 1)");
  }
  if (!(max_amplitude_change >= 0.0 && max_amplitude_change < 1.0)) {
    return core::Status::Error("augment max_amplitude_change: expected in [0, 1)");
  }
  if (!(noise_sigma >= 0.0)) return core::Status::Error("augment noise_sigma: expected >= 0");
  if (!(still_probability >= 0.0 && still_probability <= 1.0)) {
    return core::Status::Error("augment still_probability: expected in [0, 1]");
  }
  if (still_probability > 0.0 && still_groups.empty()) {
    return core::Status::Error("augment still_probability: needs the DOF groups to hold still");
  }
  return core::Status::Ok();
}

namespace {

// Sets each DOF of `dofs` (those the clip has) to its mean over the clip.
void HoldStill(const std::vector<int>& dofs, core::BakedClip* clip) {
  for (int d : dofs) {
    if (d < 0 || d >= clip->dof_count()) continue;
    double sum = 0.0;
    for (int f = 0; f < clip->frame_count(); ++f) sum += clip->at(f, d);
    const float mean = static_cast<float>(sum / std::max(clip->frame_count(), 1));
    const std::vector<float> still(static_cast<size_t>(clip->frame_count()), mean);
    // The mean of finite samples is finite and the column has one per frame.
    const core::Status s = clip->SetChannel(d, still);
    assert(s.ok());
    (void)s;
  }
}

}  // namespace

core::Expected<std::vector<LabelledMotion>> Augment(std::span<const LabelledMotion> examples,
                                                    const AugmentOptions& options) {
  if (core::Status s = options.Validate(); !s.ok()) return s;
  core::Rng rng(options.seed);
  std::vector<LabelledMotion> out;
  for (size_t i = 0; i < examples.size(); ++i) {
    const LabelledMotion& example = examples[i];
    // An index, not a pointer: `out` reallocates as it grows.
    size_t mirror_index = 0;
    if (options.mirror) {
      auto mirrored = Mirror(example.clip, options.mirror_map);
      if (!mirrored.ok()) {
        return core::Status::Error("examples/" + std::to_string(i) + ": " + mirrored.message());
      }
      LabelledMotion m;
      m.clip = std::move(mirrored).value();
      m.label = example.label;
      m.name = example.name + "~mirror";
      for (const auto& [section, label] : example.section_labels) {
        std::string target = section;
        for (const auto& [a, b] : options.mirror_map.section_pairs) {
          if (section == a) target = b;
          if (section == b) target = a;
        }
        m.section_labels[target] = label;
      }
      out.push_back(std::move(m));
      mirror_index = out.size() - 1;
    }
    const int base_count = options.mirror ? 2 : 1;
    for (int b = 0; b < base_count; ++b) {
      for (int k = 0; k < options.variants_per_example; ++k) {
        const LabelledMotion base = b == 0 ? example : out[mirror_index];
        const double warp = rng.Uniform(-options.max_time_warp, options.max_time_warp);
        const double factor =
            rng.Uniform(1.0 - options.max_amplitude_change, 1.0 + options.max_amplitude_change);
        const uint64_t noise_seed = rng.Below(UINT64_MAX);
        LabelledMotion v;
        v.clip = AddNoise(ScaleAmplitude(TimeWarp(base.clip, warp), factor), options.noise_sigma,
                          noise_seed);
        v.label = base.label;
        v.section_labels = base.section_labels;
        v.name = base.name + "~variant" + std::to_string(k);
        if (options.still_probability > 0.0 && rng.Uniform(0.0, 1.0) < options.still_probability) {
          const size_t g = rng.Below(options.still_groups.size());
          HoldStill(options.still_groups[g], &v.clip);
          v.name += "~still" + std::to_string(g);
        }
        out.push_back(std::move(v));
      }
    }
  }
  return out;
}

}  // namespace kinevo::learn
