// Fourier features of motion curves (DESIGN §4, the evolution paper §3.2.1).
//
// A DOF curve is resampled to N samples (N a power of two, default 64) over
// one clip, transformed with a real FFT (KissFFT's kiss_fftr), and the first K
// bins (default 8) of the spectrum are kept:
//
//   X_r = sum_{k=0}^{N-1} x_k exp(-2 pi i r k / N),   r = 0 .. K-1.
//
// The paper keeps the real part only ("almost all the information is in the
// low frequencies", "the real spectrum is sufficient"); the imaginary part and
// the magnitude |X_r| are options, measured in docs/LEARNING.md.
//
// Limbs are grouped into sections (left leg, right leg, ... — a list of DOF
// indices supplied by the caller); a section's feature vector is the
// concatenation of its DOFs' spectra, in the section's DOF order.
#pragma once

#include <complex>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/curve/curve.h"

struct kiss_fftr_state;

namespace kinevo::learn {

struct SpectrumOptions {
  // N: samples per curve; a power of two in [2, 65536].
  int sample_count = 64;
  // K: bins kept per curve, 1 <= K <= N/2 + 1 (bin 0 is the mean times N).
  int bin_count = 8;
  // The first bin kept: bins first_bin .. first_bin + K - 1 enter the
  // features, first_bin + K <= N/2 + 1. 1 drops the mean X_0, i.e. the
  // curve's offset: what differs between two skeletons' rest poses (a
  // capture retargeted from another rig) rather than between motions.
  int first_bin = 0;
  // Which parts of each kept bin enter the features. Per DOF the layout is
  // Re X_0..X_{K-1}, then Im X_0..X_{K-1}, then |X_0|..|X_{K-1}| (each block
  // only when enabled). Note Im X_0 is always 0. At least one must be set.
  bool real = true;
  bool imaginary = false;
  bool magnitude = false;
  // Divide the spectrum by N, so X_0 is the curve's mean and a cosine of
  // amplitude a puts a/2 into its bin, independently of N.
  bool normalise = false;

  // Fails with a message naming the bad field.
  core::Status Validate() const;
  // K times the number of enabled parts.
  int FeaturesPerDof() const;

  bool operator==(const SpectrumOptions&) const = default;
};

// Linear resampling of a uniformly sampled curve onto out.size() samples over
// one period: the input's samples x_0 .. x_{M-1} span the clip from its first
// to its last frame (as a BakedClip's frames do); output k is the input at
// fractional index k (M - 1) / N, so the output covers [0, duration) and a
// looping clip (last frame == first frame) becomes exactly one period for the
// DFT. `stride` is the distance between consecutive input samples (a
// BakedClip channel has stride channel_count). M == 1 gives a constant.
// Requires count >= 1.
void ResampleLinear(const float* samples, int count, int stride, std::span<float> out);
inline void ResampleLinear(std::span<const float> samples, std::span<float> out) {
  ResampleLinear(samples.data(), static_cast<int>(samples.size()), 1, out);
}

// Samples an editable curve at t_k = start + k duration / N, k = 0 .. N-1
// (N = out.size()), with a sequential cursor.
void ResampleCurve(const core::Curve& curve, float start, float duration, std::span<float> out);

// A reusable real FFT of size N plus the feature extraction above. Holds
// scratch buffers, so one object must not be used by two threads at once;
// copy it to give each thread its own (a copy allocates a fresh plan).
class SpectrumTransform {
 public:
  // Validates the options and allocates the KissFFT plan.
  static core::Expected<SpectrumTransform> Create(const SpectrumOptions& options);

  SpectrumTransform(const SpectrumTransform& other);
  SpectrumTransform& operator=(const SpectrumTransform& other);
  SpectrumTransform(SpectrumTransform&& other) noexcept;
  SpectrumTransform& operator=(SpectrumTransform&& other) noexcept;
  ~SpectrumTransform();

  const SpectrumOptions& options() const { return options_; }
  int sample_count() const { return options_.sample_count; }
  int FeaturesPerDof() const { return options_.FeaturesPerDof(); }

  // The half spectrum X_0 .. X_{N/2} of exactly N real samples, not
  // normalised. spectrum.size() must be N/2 + 1.
  void Transform(std::span<const float> samples, std::span<std::complex<float>> spectrum);

  // Features of exactly N samples (already resampled) into out
  // (FeaturesPerDof() values).
  void FeaturesOfSamples(std::span<const float> samples, std::span<float> out);
  // Resamples a curve given as `count` samples at `stride` (see ResampleLinear)
  // to N, then extracts its features into out.
  void FeaturesOfSampledCurve(const float* samples, int count, int stride, std::span<float> out);
  void FeaturesOfSampledCurve(std::span<const float> samples, std::span<float> out) {
    FeaturesOfSampledCurve(samples.data(), static_cast<int>(samples.size()), 1, out);
  }
  // Samples an editable curve over [start, start + duration), then extracts.
  void FeaturesOfCurve(const core::Curve& curve, float start, float duration, std::span<float> out);

 private:
  explicit SpectrumTransform(const SpectrumOptions& options);
  void Allocate();
  void ExtractFromTime(std::span<float> out);  // time_ holds N samples

  SpectrumOptions options_;
  kiss_fftr_state* plan_ = nullptr;
  std::vector<float> time_;                     // N samples
  std::vector<std::complex<float>> frequency_;  // N/2 + 1 bins
};

// A group of limbs whose spectra are concatenated into one input vector.
struct Section {
  std::string name;       // "left_leg", "spine_head", ... unique in a classifier
  std::vector<int> dofs;  // channel indices into a BakedClip (DOF indices of its skeleton)

  bool operator==(const Section&) const = default;
};

// Checks names are non-empty and unique, every section has at least one DOF,
// and every DOF index lies in [0, channel_count).
core::Status ValidateSections(std::span<const Section> sections, int channel_count);

// Appends the section's features — FeaturesPerDof() values for each DOF in
// section order — to *out. The section must be valid for the clip
// (ValidateSections) and the clip must have at least one frame.
void AppendSectionFeatures(const core::BakedClip& clip, const Section& section,
                           SpectrumTransform& transform, std::vector<float>* out);
// The section's features as a new vector.
std::vector<float> SectionFeatures(const core::BakedClip& clip, const Section& section,
                                   SpectrumTransform& transform);

}  // namespace kinevo::learn
