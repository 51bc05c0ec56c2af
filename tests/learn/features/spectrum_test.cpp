#include "learn/features/spectrum.h"

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace kinevo::learn {
namespace {

constexpr double kPi = std::numbers::pi;

// X_r = sum_k x_k exp(-2 pi i r k / N), in double precision.
std::vector<std::complex<double>> NaiveDft(const std::vector<float>& x) {
  const size_t n = x.size();
  std::vector<std::complex<double>> out(n / 2 + 1);
  for (size_t r = 0; r < out.size(); ++r) {
    std::complex<double> sum = 0.0;
    for (size_t k = 0; k < n; ++k) {
      const double angle = -2.0 * kPi * static_cast<double>(r * k) / static_cast<double>(n);
      sum += static_cast<double>(x[k]) * std::complex<double>(std::cos(angle), std::sin(angle));
    }
    out[r] = sum;
  }
  return out;
}

// --- invalid options first ---

TEST(SpectrumOptions, RejectsSampleCountThatIsNotAPowerOfTwo) {
  SpectrumOptions options;
  options.sample_count = 48;
  const core::Status status = options.Validate();
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(),
            "spectrum sample_count: expected a power of two in [2, 65536], got 48");
  EXPECT_FALSE(SpectrumTransform::Create(options).ok());
}

TEST(SpectrumOptions, RejectsZeroNegativeAndTooLargeSampleCounts) {
  for (int n : {0, -64, 1, 131072}) {
    SpectrumOptions options;
    options.sample_count = n;
    options.bin_count = 1;
    EXPECT_FALSE(options.Validate().ok()) << n;
  }
}

TEST(SpectrumOptions, RejectsBinCountBeyondNyquist) {
  SpectrumOptions options;
  options.sample_count = 16;
  options.bin_count = 10;
  const core::Status status = options.Validate();
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(), "spectrum bin_count: expected 1 .. 9 (N/2 + 1 for N = 16), got 10");
  options.bin_count = 0;
  EXPECT_FALSE(options.Validate().ok());
  options.bin_count = 9;
  EXPECT_TRUE(options.Validate().ok());
}

TEST(SpectrumOptions, RejectsNoParts) {
  SpectrumOptions options;
  options.real = false;
  EXPECT_FALSE(options.Validate().ok());
}

TEST(SpectrumOptions, FeaturesPerDofCountsEnabledParts) {
  SpectrumOptions options;  // defaults: N = 64, K = 8, real only
  EXPECT_TRUE(options.Validate().ok());
  EXPECT_EQ(options.FeaturesPerDof(), 8);
  options.imaginary = true;
  EXPECT_EQ(options.FeaturesPerDof(), 16);
  options.magnitude = true;
  EXPECT_EQ(options.FeaturesPerDof(), 24);
}

// --- the transform ---

TEST(SpectrumTransform, MatchesNaiveDftOnRandomInputs) {
  std::mt19937 rng(12345);
  std::uniform_real_distribution<float> uniform(-2.0f, 2.0f);
  for (int n : {2, 4, 8, 16, 64, 256, 1024}) {
    SpectrumOptions options;
    options.sample_count = n;
    options.bin_count = 1;
    auto transform = SpectrumTransform::Create(options);
    ASSERT_TRUE(transform.ok()) << transform.message();
    for (int trial = 0; trial < 3; ++trial) {
      std::vector<float> x(n);
      for (float& v : x) v = uniform(rng);
      std::vector<std::complex<float>> fast(n / 2 + 1);
      transform->Transform(x, fast);
      const auto slow = NaiveDft(x);
      // Relative to the spectrum's largest bin: float FFT round-off scales
      // with it, not with each (possibly tiny) bin.
      double peak = 0.0;
      for (const auto& c : slow) peak = std::max(peak, std::abs(c));
      for (size_t r = 0; r < slow.size(); ++r) {
        const double error = std::abs(std::complex<double>(fast[r]) - slow[r]);
        EXPECT_LE(error, 1e-4 * peak) << "N=" << n << " bin " << r;
      }
    }
  }
}

TEST(SpectrumTransform, CosinePutsItsEnergyInItsBin) {
  // x_k = a cos(2 pi m k / N) has X_m = X_{N-m} = a N / 2 and nothing else.
  const int n = 64, m = 3;
  const float a = 1.5f;
  SpectrumOptions options;
  options.sample_count = n;
  options.bin_count = 8;
  options.imaginary = true;
  options.magnitude = true;
  auto transform = SpectrumTransform::Create(options);
  ASSERT_TRUE(transform.ok());
  std::vector<float> x(n);
  for (int k = 0; k < n; ++k) x[k] = a * static_cast<float>(std::cos(2.0 * kPi * m * k / n));
  std::vector<float> features(options.FeaturesPerDof());
  transform->FeaturesOfSamples(x, features);
  for (int r = 0; r < 8; ++r) {
    const float want = r == m ? a * n / 2.0f : 0.0f;
    EXPECT_NEAR(features[r], want, 1e-4f) << "real bin " << r;            // Re
    EXPECT_NEAR(features[8 + r], 0.0f, 1e-4f) << "imaginary bin " << r;   // Im
    EXPECT_NEAR(features[16 + r], want, 1e-4f) << "magnitude bin " << r;  // |X|
  }
}

TEST(SpectrumTransform, SinePutsItsEnergyInTheImaginaryPart) {
  // x_k = sin(2 pi m k / N) has X_m = -i N / 2.
  const int n = 32, m = 2;
  SpectrumOptions options;
  options.sample_count = n;
  options.bin_count = 4;
  options.real = true;
  options.imaginary = true;
  auto transform = SpectrumTransform::Create(options);
  ASSERT_TRUE(transform.ok());
  std::vector<float> x(n);
  for (int k = 0; k < n; ++k) x[k] = static_cast<float>(std::sin(2.0 * kPi * m * k / n));
  std::vector<float> features(options.FeaturesPerDof());
  transform->FeaturesOfSamples(x, features);
  for (int r = 0; r < 4; ++r) {
    EXPECT_NEAR(features[r], 0.0f, 1e-4f);
    EXPECT_NEAR(features[4 + r], r == m ? -n / 2.0f : 0.0f, 1e-4f);
  }
}

TEST(SpectrumTransform, NormaliseDividesByN) {
  // A constant c: X_0 = c N, normalised X_0 = c.
  SpectrumOptions options;
  options.sample_count = 16;
  options.bin_count = 2;
  options.normalise = true;
  auto transform = SpectrumTransform::Create(options);
  ASSERT_TRUE(transform.ok());
  std::vector<float> x(16, 0.25f);
  std::vector<float> features(2);
  transform->FeaturesOfSamples(x, features);
  EXPECT_NEAR(features[0], 0.25f, 1e-6f);
  EXPECT_NEAR(features[1], 0.0f, 1e-6f);
}

TEST(SpectrumTransform, CopiesAreIndependent) {
  SpectrumOptions options;
  options.sample_count = 8;
  options.bin_count = 5;
  auto made = SpectrumTransform::Create(options);
  ASSERT_TRUE(made.ok());
  SpectrumTransform a = *made;
  SpectrumTransform b = a;
  std::vector<float> x = {1, 2, 3, 4, 5, 6, 7, 8};
  std::vector<float> fa(5), fb(5);
  a.FeaturesOfSamples(x, fa);
  b.FeaturesOfSamples(x, fb);
  EXPECT_EQ(fa, fb);
  EXPECT_FLOAT_EQ(fa[0], 36.0f);  // sum
  EXPECT_FLOAT_EQ(fa[4], -4.0f);  // Nyquist bin: sum (-1)^k x_k
}

// --- resampling ---

TEST(ResampleLinear, MapsFramesOntoOnePeriod) {
  // 5 frames 0, 1, 2, 3, 4 (a ramp over the clip) onto N = 8: output k is
  // the input at index k * 4 / 8 = k / 2.
  const std::vector<float> frames = {0, 1, 2, 3, 4};
  std::vector<float> out(8);
  ResampleLinear(frames, out);
  for (int k = 0; k < 8; ++k) EXPECT_FLOAT_EQ(out[k], 0.5f * k) << k;
}

TEST(ResampleLinear, SingleFrameIsConstantAndStrideSkipsChannels) {
  std::vector<float> out(4);
  const float one = 7.0f;
  ResampleLinear(&one, 1, 1, out);
  for (float v : out) EXPECT_EQ(v, 7.0f);
  // Two interleaved channels (frame-major): channel 1 is 10, 20, 30.
  const std::vector<float> frames = {0, 10, 0, 20, 0, 30};
  ResampleLinear(frames.data() + 1, 3, 2, out);
  EXPECT_FLOAT_EQ(out[0], 10.0f);
  EXPECT_FLOAT_EQ(out[1], 15.0f);
  EXPECT_FLOAT_EQ(out[2], 20.0f);
  EXPECT_FLOAT_EQ(out[3], 25.0f);
}

TEST(ResampleLinear, LoopingCosineBecomesExactlyOnePeriod) {
  // A looping clip of 31 frames (1 s at 30 fps) of cos(2 pi t): after
  // resampling to 64 the energy sits in bin 1 (linear interpolation loses a
  // little amplitude between frames).
  std::vector<float> frames(31);
  for (int f = 0; f <= 30; ++f) frames[f] = static_cast<float>(std::cos(2.0 * kPi * f / 30.0));
  SpectrumOptions options;
  options.normalise = true;
  auto transform = SpectrumTransform::Create(options);
  ASSERT_TRUE(transform.ok());
  std::vector<float> features(8);
  transform->FeaturesOfSampledCurve(frames, features);
  EXPECT_NEAR(features[1], 0.5f, 5e-3f);
  for (int r : {0, 2, 3, 4, 5, 6, 7}) EXPECT_NEAR(features[r], 0.0f, 2e-3f) << r;
}

// --- sections ---

TEST(Sections, ValidationNamesTheProblem) {
  std::vector<Section> sections = {{"left_leg", {0, 1}}, {"left_leg", {2}}};
  core::Status status = ValidateSections(sections, 4);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(), "section 1 \"left_leg\": the name is used by an earlier section");

  sections = {{"arm", {0, 9}}};
  status = ValidateSections(sections, 4);
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.message(),
            "section 0 \"arm\" dofs/1: DOF index 9 is outside the clip's 4 channels");

  sections = {{"arm", {-1}}};
  EXPECT_EQ(ValidateSections(sections, 4).message(),
            "section 0 \"arm\" dofs/0: DOF index -1 is negative");

  sections = {{"", {0}}};
  EXPECT_FALSE(ValidateSections(sections, 4).ok());
  sections = {{"empty", {}}};
  EXPECT_FALSE(ValidateSections(sections, 4).ok());
  sections = {{"a", {0, 3}}, {"b", {1, 2}}};
  EXPECT_TRUE(ValidateSections(sections, 4).ok());
}

TEST(Sections, ConcatenatesSpectraInSectionOrder) {
  // Three channels over 9 frames: channel c is the constant c + 1, except
  // channel 2 which is a ramp. A section {2, 0} gives channel 2's spectrum
  // then channel 0's.
  std::vector<float> values(27);
  for (int f = 0; f < 9; ++f) {
    values[f * 3 + 0] = 1.0f;
    values[f * 3 + 1] = 2.0f;
    values[f * 3 + 2] = static_cast<float>(f);
  }
  const core::BakedClip clip = core::BakedClip::FromFrames(30.0f, 3, {}, std::move(values)).value();
  SpectrumOptions options;
  options.sample_count = 8;
  options.bin_count = 2;
  auto transform = SpectrumTransform::Create(options);
  ASSERT_TRUE(transform.ok());
  const std::vector<float> features = SectionFeatures(clip, {"s", {2, 0}}, *transform);
  ASSERT_EQ(features.size(), 4u);
  // Channel 2 resampled: 0, 1, ..., 7 (index k * 8 / 8). X_0 = 28,
  // Re X_1 = sum k cos(2 pi k / 8) = -4.
  EXPECT_NEAR(features[0], 28.0f, 1e-4f);
  EXPECT_NEAR(features[1], -4.0f, 1e-4f);
  // Channel 0: X_0 = 8, X_1 = 0.
  EXPECT_NEAR(features[2], 8.0f, 1e-5f);
  EXPECT_NEAR(features[3], 0.0f, 1e-5f);
}

}  // namespace
}  // namespace kinevo::learn
