// Labelling a long capture over time (learn/classifier/segments.h; issue
// 17's target: a 60 s capture segmented and classified in <= 50 ms).
//
// The capture: CMU 02_01 (a walk, 120 Hz) retargeted onto the bundled
// humanoid, its frames tiled to 60 s (7,201 frames of 50 DOFs). The
// classifier: the humanoid's five sections with the bundled network sizes
// (8 hidden units), trained for a few epochs on windows of the same capture
// (the time of Classify depends on the sizes, not on how well it learnt).
// Windows of 2 s every 0.25 s: 233 classifications.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>

#include "assets/characters/humanoid.h"
#include "assets/characters/section.h"
#include "learn/classifier/motion_source.h"
#include "learn/classifier/segments.h"

namespace {

using namespace kinevo;

struct Setup {
  learn::MotionClassifier classifier;
  core::BakedClip capture;
};

const Setup& Prepared() {
  static const Setup setup = [] {
    const core::Skeleton humanoid = assets::MakeHumanoid();
    auto motions = learn::LoadCaptureMotions(
        std::string(KINEVO_SOURCE_DIR) + "/tests/data/bvh/cmu/cmu_02_01_walk.bvh", humanoid,
        assets::kHumanoidName);
    if (!motions.ok() || motions->empty()) {
      std::fprintf(stderr, "segments_bench: %s\n", motions.message().c_str());
      std::abort();
    }
    const core::BakedClip& walk = (*motions)[0].clip;
    const int c = walk.channel_count();
    const int frames = static_cast<int>(60.0 * walk.frame_rate()) + 1;
    std::vector<float> values;
    values.reserve(static_cast<size_t>(frames) * c);
    for (int f = 0; f < frames; ++f) {
      const int from = f % (walk.frame_count() - 1);
      values.insert(values.end(), walk.values().begin() + static_cast<ptrdiff_t>(from) * c,
                    walk.values().begin() + static_cast<ptrdiff_t>(from + 1) * c);
    }
    learn::ClassifierConfig config;
    for (const assets::Section& section : assets::HumanoidSections())
      config.sections.push_back({section.name, assets::SectionDofs(humanoid, section)});
    config.character = assets::kHumanoidName;
    auto classifier = learn::MotionClassifier::Create(config);
    std::vector<learn::LabelledMotion> examples;
    for (int k = 0; k < 10; ++k) {
      learn::LabelledMotion m;
      m.label = std::string(learn::kStandardLabels[static_cast<size_t>(k) % 5]);
      m.clip = learn::CutWindow(walk, 0.1 * k, 0.1 * k + 1.0).value();
      examples.push_back(std::move(m));
    }
    learn::ClassifierTrainingOptions training;
    training.network.max_epochs = 5;
    training.attempts = 1;
    if (!classifier.ok() || !classifier->Train(examples, training).ok()) std::abort();
    return Setup{std::move(classifier).value(), walk.WithValues(std::move(values)).value()};
  }();
  return setup;
}

void BM_Segment60s(benchmark::State& state) {
  const Setup& s = Prepared();
  learn::SegmentOptions options;
  size_t windows = 0;
  for (auto _ : state) {
    auto result = learn::SegmentMotion(s.classifier, s.capture, options);
    if (!result.ok()) state.SkipWithError(result.message().c_str());
    windows = result->windows.size();
    benchmark::DoNotOptimize(result);
  }
  state.counters["windows"] = static_cast<double>(windows);
  state.counters["frames"] = s.capture.frame_count();
}
BENCHMARK(BM_Segment60s)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
