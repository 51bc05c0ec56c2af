#include "learn/features/spectrum.h"

#include <cassert>
#include <cmath>
#include <set>
#include <utility>

#include <kiss_fftr.h>

namespace kinevo::learn {

namespace {

bool IsPowerOfTwo(int n) {
  return n > 0 && (n & (n - 1)) == 0;
}

// std::complex<float> is layout-compatible with float[2] (the standard
// guarantees it), and so with kiss_fft_cpx {r, i}.
static_assert(sizeof(std::complex<float>) == sizeof(kiss_fft_cpx));

}  // namespace

core::Status SpectrumOptions::Validate() const {
  if (!IsPowerOfTwo(sample_count) || sample_count < 2 || sample_count > 65536) {
    return core::Status::Error(
        "spectrum sample_count: expected a power of two in [2, 65536], got " +
        std::to_string(sample_count));
  }
  const int max_bins = sample_count / 2 + 1;
  if (bin_count < 1 || bin_count > max_bins) {
    return core::Status::Error("spectrum bin_count: expected 1 .. " + std::to_string(max_bins) +
                               " (N/2 + 1 for N = " + std::to_string(sample_count) + "), got " +
                               std::to_string(bin_count));
  }
  if (first_bin < 0 || first_bin + bin_count > max_bins) {
    return core::Status::Error("spectrum first_bin: expected 0 .. " +
                               std::to_string(max_bins - bin_count) +
                               " (first_bin + bin_count <= " + std::to_string(max_bins) +
                               "), got " + std::to_string(first_bin));
  }
  if (!real && !imaginary && !magnitude) {
    return core::Status::Error("spectrum parts: enable at least one of real, imaginary, magnitude");
  }
  return core::Status::Ok();
}

int SpectrumOptions::FeaturesPerDof() const {
  return bin_count * ((real ? 1 : 0) + (imaginary ? 1 : 0) + (magnitude ? 1 : 0));
}

void ResampleLinear(const float* samples, int count, int stride, std::span<float> out) {
  assert(count >= 1 && stride >= 1);
  const size_t n = out.size();
  if (count == 1) {
    for (float& v : out) v = samples[0];
    return;
  }
  const double step = static_cast<double>(count - 1) / static_cast<double>(n);
  for (size_t k = 0; k < n; ++k) {
    const double x = step * static_cast<double>(k);
    int i = static_cast<int>(x);
    if (i >= count - 1) i = count - 2;  // x < count - 1 always, but guard rounding
    const float f = static_cast<float>(x - i);
    const float a = samples[static_cast<size_t>(i) * stride];
    const float b = samples[static_cast<size_t>(i + 1) * stride];
    out[k] = a + (b - a) * f;
  }
}

void ResampleCurve(const core::Curve& curve, float start, float duration, std::span<float> out) {
  core::CurveCursor cursor(curve);
  const double step = static_cast<double>(duration) / static_cast<double>(out.size());
  for (size_t k = 0; k < out.size(); ++k) {
    out[k] = cursor.Evaluate(static_cast<float>(start + step * static_cast<double>(k)));
  }
}

SpectrumTransform::SpectrumTransform(const SpectrumOptions& options) : options_(options) {
  Allocate();
}

core::Expected<SpectrumTransform> SpectrumTransform::Create(const SpectrumOptions& options) {
  if (core::Status s = options.Validate(); !s.ok()) return s;
  return SpectrumTransform(options);
}

void SpectrumTransform::Allocate() {
  plan_ = kiss_fftr_alloc(options_.sample_count, 0, nullptr, nullptr);
  assert(plan_ != nullptr);
  time_.assign(static_cast<size_t>(options_.sample_count), 0.0f);
  frequency_.assign(static_cast<size_t>(options_.sample_count / 2 + 1), {});
}

SpectrumTransform::SpectrumTransform(const SpectrumTransform& other) : options_(other.options_) {
  Allocate();
}

SpectrumTransform& SpectrumTransform::operator=(const SpectrumTransform& other) {
  if (this != &other) {
    kiss_fftr_free(plan_);
    options_ = other.options_;
    Allocate();
  }
  return *this;
}

SpectrumTransform::SpectrumTransform(SpectrumTransform&& other) noexcept
    : options_(other.options_),
      plan_(std::exchange(other.plan_, nullptr)),
      time_(std::move(other.time_)),
      frequency_(std::move(other.frequency_)) {}

SpectrumTransform& SpectrumTransform::operator=(SpectrumTransform&& other) noexcept {
  if (this != &other) {
    kiss_fftr_free(plan_);
    options_ = other.options_;
    plan_ = std::exchange(other.plan_, nullptr);
    time_ = std::move(other.time_);
    frequency_ = std::move(other.frequency_);
  }
  return *this;
}

SpectrumTransform::~SpectrumTransform() {
  kiss_fftr_free(plan_);
}

void SpectrumTransform::Transform(std::span<const float> samples,
                                  std::span<std::complex<float>> spectrum) {
  assert(plan_ != nullptr);
  assert(samples.size() == static_cast<size_t>(options_.sample_count));
  assert(spectrum.size() == static_cast<size_t>(options_.sample_count / 2 + 1));
  kiss_fftr(plan_, samples.data(), reinterpret_cast<kiss_fft_cpx*>(spectrum.data()));
}

void SpectrumTransform::ExtractFromTime(std::span<float> out) {
  assert(out.size() == static_cast<size_t>(FeaturesPerDof()));
  Transform(time_, frequency_);
  const int k_count = options_.bin_count;
  const std::complex<float>* bins = frequency_.data() + options_.first_bin;
  const float scale = options_.normalise ? 1.0f / static_cast<float>(options_.sample_count) : 1.0f;
  size_t o = 0;
  if (options_.real) {
    for (int r = 0; r < k_count; ++r) out[o++] = bins[r].real() * scale;
  }
  if (options_.imaginary) {
    for (int r = 0; r < k_count; ++r) out[o++] = bins[r].imag() * scale;
  }
  if (options_.magnitude) {
    for (int r = 0; r < k_count; ++r) out[o++] = std::abs(bins[r]) * scale;
  }
}

void SpectrumTransform::FeaturesOfSamples(std::span<const float> samples, std::span<float> out) {
  assert(samples.size() == time_.size());
  std::copy(samples.begin(), samples.end(), time_.begin());
  ExtractFromTime(out);
}

void SpectrumTransform::FeaturesOfSampledCurve(const float* samples, int count, int stride,
                                               std::span<float> out) {
  ResampleLinear(samples, count, stride, time_);
  ExtractFromTime(out);
}

void SpectrumTransform::FeaturesOfCurve(const core::Curve& curve, float start, float duration,
                                        std::span<float> out) {
  ResampleCurve(curve, start, duration, time_);
  ExtractFromTime(out);
}

core::Status ValidateSections(std::span<const Section> sections, int channel_count) {
  std::set<std::string> names;
  for (size_t s = 0; s < sections.size(); ++s) {
    const Section& section = sections[s];
    const std::string where = "section " + std::to_string(s) +
                              (section.name.empty() ? std::string() : " \"" + section.name + "\"");
    if (section.name.empty()) return core::Status::Error(where + ": the name is empty");
    if (!names.insert(section.name).second) {
      return core::Status::Error(where + ": the name is used by an earlier section");
    }
    if (section.dofs.empty()) return core::Status::Error(where + ": lists no DOFs");
    for (size_t d = 0; d < section.dofs.size(); ++d) {
      const int dof = section.dofs[d];
      if (dof < 0) {
        return core::Status::Error(where + " dofs/" + std::to_string(d) + ": DOF index " +
                                   std::to_string(dof) + " is negative");
      }
      if (dof >= channel_count) {
        return core::Status::Error(where + " dofs/" + std::to_string(d) + ": DOF index " +
                                   std::to_string(dof) + " is outside the clip's " +
                                   std::to_string(channel_count) + " channels");
      }
    }
  }
  return core::Status::Ok();
}

void AppendSectionFeatures(const core::BakedClip& clip, const Section& section,
                           SpectrumTransform& transform, std::vector<float>* out) {
  assert(clip.frame_count() >= 1);
  const size_t per_dof = static_cast<size_t>(transform.FeaturesPerDof());
  const size_t begin = out->size();
  out->resize(begin + per_dof * section.dofs.size());
  for (size_t d = 0; d < section.dofs.size(); ++d) {
    const int channel = section.dofs[d];
    assert(channel >= 0 && channel < clip.channel_count());
    transform.FeaturesOfSampledCurve(clip.values().data() + channel, clip.frame_count(),
                                     clip.channel_count(),
                                     std::span<float>(out->data() + begin + d * per_dof, per_dof));
  }
}

std::vector<float> SectionFeatures(const core::BakedClip& clip, const Section& section,
                                   SpectrumTransform& transform) {
  std::vector<float> out;
  AppendSectionFeatures(clip, section, transform, &out);
  return out;
}

}  // namespace kinevo::learn
