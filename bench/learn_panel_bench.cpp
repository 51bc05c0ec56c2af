// The Learn panel's costs (ui/learn/classifier_training.h), on the demo
// project with three of the humanoid's clips labelled (walk, kick, jump),
// the panel's default settings (session::DefaultProjectTraining: 100 epochs,
// 3 attempts, 3 variants + mirror per clip = 24 motions):
//   - BM_TrainFromScratch / BM_RetrainIncrementally: the whole run, on the
//     background job's thread (what the progress bar spans);
//   - the UI thread's share, which must stay far inside a frame:
//     BM_ProgressSnapshot (the panel copies the progress every frame, here
//     with a finished run's full loss history), BM_ConfusionAfterAnEdit
//     (the model's confusion, recomputed once after each project edit while
//     the window is open), BM_ApplyModel (the finished run's model put into
//     the project as one undo step, then undone).
// No peer: nothing on Debian trains this classifier.
#include <benchmark/benchmark.h>

#include <string>

#include "core/project/project_io.h"
#include "session/learning/project_training.h"
#include "ui/learn/classifier_training.h"

namespace {

using namespace kinevo;

core::Project LabelledDemo() {
  auto project = core::LoadProject(std::string(KINEVO_SOURCE_DIR) + "/assets/demo/demo.kinevo");
  if (!project.ok()) std::abort();
  for (const char* clip : {"walk", "kick", "jump"}) {
    project->clips[static_cast<size_t>(project->FindClip(clip))].label = clip;
  }
  return std::move(project).value();
}

const std::string& ModelText() {
  static const std::string text = [] {
    auto model = session::TrainProjectClassifier(LabelledDemo(), "demo", "humanoid",
                                                 session::DefaultProjectTraining());
    if (!model.ok()) std::abort();
    return learn::ClassifierText(*model);
  }();
  return text;
}

void BM_TrainFromScratch(benchmark::State& state) {
  const core::Project project = LabelledDemo();
  for (auto _ : state) {
    auto model = session::TrainProjectClassifier(project, "demo", "humanoid",
                                                 session::DefaultProjectTraining());
    benchmark::DoNotOptimize(model.ok());
  }
}
BENCHMARK(BM_TrainFromScratch)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_RetrainIncrementally(benchmark::State& state) {
  core::Project project = LabelledDemo();
  project.extensions["classifier"] = ModelText();
  for (auto _ : state) {
    auto model = session::TrainProjectClassifier(project, "demo", "humanoid",
                                                 session::DefaultProjectTraining(), true);
    benchmark::DoNotOptimize(model.ok());
  }
}
BENCHMARK(BM_RetrainIncrementally)->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_ProgressSnapshot(benchmark::State& state) {
  auto session = session::MakeTrainingSession(LabelledDemo(), "demo", "humanoid",
                                              session::DefaultProjectTraining(), false);
  if (!session.ok() || !(*session)->Run().ok()) std::abort();
  state.counters["loss_points"] = static_cast<double>((*session)->Progress().loss.size());
  for (auto _ : state) {
    session::TrainingProgress p = (*session)->Progress();
    benchmark::DoNotOptimize(p.loss.data());
  }
}
BENCHMARK(BM_ProgressSnapshot)->Unit(benchmark::kMicrosecond);

void BM_ConfusionAfterAnEdit(benchmark::State& state) {
  ui::EditorState s;
  s.SetProject(LabelledDemo(), "demo.kinevo");
  s.project.extensions["classifier"] = ModelText();
  ui::ClassifierTraining training;
  const int walk = s.project.FindClip("walk");
  bool flip = false;
  for (auto _ : state) {
    state.PauseTiming();
    // Any edit moves the undo revision, which is what invalidates the cache.
    s.Execute(core::SetClipPropertiesCommand(walk, "walk", 1.1f, 30.0f, flip = !flip));
    state.ResumeTiming();
    benchmark::DoNotOptimize(training.Confusion(s));
  }
}
BENCHMARK(BM_ConfusionAfterAnEdit)->Unit(benchmark::kMillisecond);

void BM_ApplyModel(benchmark::State& state) {
  core::Project project = LabelledDemo();
  auto model = learn::ClassifierFromText(ModelText(), "model");
  if (!model.ok()) std::abort();
  core::UndoStack undo;
  state.counters["model_bytes"] = static_cast<double>(ModelText().size());
  for (auto _ : state) {
    // As Tick does: the text is made from the trained model, then applied.
    if (!undo.Execute(project, session::SaveModelCommand(*model)).ok()) std::abort();
    undo.Undo(project);
  }
}
BENCHMARK(BM_ApplyModel)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
