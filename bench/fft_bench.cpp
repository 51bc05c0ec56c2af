// The real FFT of learn/features (KissFFT's kiss_fftr, through
// SpectrumTransform) beside FFTW's single-precision r2c (libfftw3-dev), same
// sizes N = 64 ... 1024, same input, same machine. FFTW plans with
// FFTW_MEASURE (its fast path; planning time is excluded). Also the whole
// feature pipeline of one humanoid clip: 50 DOFs x 120 frames resampled to
// N = 64, transformed, first 8 real bins kept.
#include <complex>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <fftw3.h>

#include "core/clip/clip.h"
#include "learn/features/spectrum.h"

namespace {

using kinevo::learn::Section;
using kinevo::learn::SpectrumOptions;
using kinevo::learn::SpectrumTransform;

std::vector<float> RandomSignal(int n) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<float> x(n);
  for (float& v : x) v = u(rng);
  return x;
}

void BM_KissFftReal(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  SpectrumOptions options;
  options.sample_count = n;
  options.bin_count = 1;
  auto transform = SpectrumTransform::Create(options);
  if (!transform.ok()) {
    state.SkipWithError(transform.message().c_str());
    return;
  }
  const std::vector<float> x = RandomSignal(n);
  std::vector<std::complex<float>> spectrum(n / 2 + 1);
  for (auto _ : state) {
    transform->Transform(x, spectrum);
    benchmark::DoNotOptimize(spectrum.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_FftwReal(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  float* in = fftwf_alloc_real(n);
  fftwf_complex* out = fftwf_alloc_complex(n / 2 + 1);
  fftwf_plan plan = fftwf_plan_dft_r2c_1d(n, in, out, FFTW_MEASURE);
  // FFTW_MEASURE overwrites the arrays while planning; fill afterwards.
  const std::vector<float> x = RandomSignal(n);
  std::copy(x.begin(), x.end(), in);
  for (auto _ : state) {
    fftwf_execute(plan);
    benchmark::DoNotOptimize(out);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  fftwf_destroy_plan(plan);
  fftwf_free(out);
  fftwf_free(in);
}

// One humanoid-sized clip through the feature pipeline.
void BM_ClipFeatures(benchmark::State& state) {
  constexpr int kDofs = 50, kFrames = 120;
  const kinevo::core::BakedClip clip =
      kinevo::core::BakedClip::FromFrames(30.0f, kDofs, {}, RandomSignal(kDofs * kFrames)).value();
  Section all{"all", {}};
  for (int d = 0; d < kDofs; ++d) all.dofs.push_back(d);
  auto transform = SpectrumTransform::Create(SpectrumOptions{});
  std::vector<float> features;
  for (auto _ : state) {
    features.clear();
    kinevo::learn::AppendSectionFeatures(clip, all, *transform, &features);
    benchmark::DoNotOptimize(features.data());
  }
  state.SetItemsProcessed(state.iterations() * kDofs);  // curves per second
}

BENCHMARK(BM_KissFftReal)->RangeMultiplier(2)->Range(64, 1024);
BENCHMARK(BM_FftwReal)->RangeMultiplier(2)->Range(64, 1024);
BENCHMARK(BM_ClipFeatures);

}  // namespace

BENCHMARK_MAIN();
