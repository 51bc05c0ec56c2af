// One generation of evolution with the classifier constraint on (issue 11's
// bench): 100 genomes x 30 evolved DOFs x 120 frames on the bundled
// humanoid, fitness = the paper's objectives (box hits, the toe's distance
// to the box, no contact with a floor box, jerk) + "must be a kick" scored by
// session::ClassifierTerm over a learn::MotionClassifier with the
// humanoid's five bundled sections. Target: <= 20 ms per generation on 2
// cores. ga_bench.cpp measures the same sizes without the classifier.
//
//   BM_Generation/classifier:C/threads:N  one simple-GA generation, classifier
//                                         term on (C = 1) or off, N threads
//   BM_BakeAndFk                          where the time goes, per generation
//                                         (100 candidates, one thread):
//                                         sampling the genes + FK of every frame
//   BM_Classify                           ... the classifier term alone (FFT
//                                         features of 5 sections + 6 MLPs)
//   BM_Breeding                           ... selection, crossover, mutation,
//                                         copying (a trivial objective)
//
// Counter "per_generation" is seconds per generation. BM_Generation's CPU
// column is the process's CPU time (all threads): on a loaded machine it is
// the work a generation costs, where the wall time also holds the waits.
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "assets/characters/classifier_sections.h"
#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/clip/clip.h"
#include "evolve/fitness/motion_evaluator.h"
#include "evolve/fitness/terms.h"
#include "evolve/ga/ga.h"
#include "evolve/genome/genome_clip.h"
#include "evolve/population/initial.h"
#include "learn/classifier/motion_classifier.h"
#include "session/evolution/classifier_term.h"

namespace {

using namespace kinevo;  // NOLINT: a benchmark file, names from four modules

constexpr int kPopulation = 100;
constexpr int kEvolvedDofs = 30;
constexpr int kFrames = 120;
constexpr int kMaxPoints = 8;

// A classifier of the five standard classes trained briefly on the bundled
// humanoid's keyed clips: its cost per candidate does not depend on how well
// it is trained, only on its sections, spectrum and network sizes (the
// defaults of `kinevo-cli train`: N = 64, K = 8, 8 hidden units).
std::shared_ptr<const learn::MotionClassifier> HumanoidClassifier(const core::Skeleton& s) {
  learn::ClassifierConfig config;
  config.character = std::string(assets::kHumanoidName);
  for (const assets::SectionDofNames& named : assets::ClassifierSections(assets::kHumanoidName)) {
    learn::Section section{named.name, {}};
    for (const std::string& dof : named.dofs) section.dofs.push_back(s.FindDof(dof));
    config.sections.push_back(std::move(section));
  }
  const std::string h(assets::kHumanoidName);
  std::vector<learn::LabelledMotion> examples;
  for (const core::Clip& clip : {assets::MakeWalk(s, h, "walk"), assets::MakeRun(s, h, "run"),
                                 assets::MakeKick(s, h, "kick"), assets::MakePunch(s, h, "punch"),
                                 assets::MakeJump(s, h, "jump")}) {
    examples.push_back({core::Bake(clip, s).value(), clip.name, {}, clip.name});
  }
  auto classifier = learn::MotionClassifier::Create(config).value();
  learn::ClassifierTrainingOptions options;
  options.network.max_epochs = 20;
  options.attempts = 1;
  if (!classifier.Train(examples, options).ok()) std::abort();
  return std::make_shared<const learn::MotionClassifier>(std::move(classifier));
}

struct Problem {
  std::shared_ptr<const evolve::MotionProblem> with_classifier;
  std::shared_ptr<const evolve::MotionProblem> without_classifier;
  std::shared_ptr<const session::ClassifierTerm> term;
  std::vector<evolve::GeneLimits> limits;
  std::vector<evolve::Genome> initial;
};

const Problem& SharedProblem() {
  static const Problem problem = [] {
    Problem p;
    core::Skeleton skeleton = assets::MakeHumanoid();
    const std::string h(assets::kHumanoidName);
    core::Clip kick = assets::MakeKick(skeleton, h, "kick");
    core::Clip jump = assets::MakeJump(skeleton, h, "jump");
    kick.frame_rate = static_cast<float>(kFrames - 1) / kick.duration;  // 120 frames
    const int toe = skeleton.FindJoint("r_toe_tip");
    const int ankle = skeleton.FindJoint("r_ankle");
    const evolve::Box raised{{0.0f, 1.5f, 0.6f}, {0.25f, 0.2f, 0.25f}};
    evolve::WeightedSum fitness;
    fitness.Add(std::make_shared<evolve::BoxHitsTerm>(
                    std::vector<evolve::EffectorPoint>{{toe}, {ankle}}, raised),
                1.0);
    fitness.Add(
        std::make_shared<evolve::TargetDistanceTerm>(evolve::EffectorPoint{toe}, raised.center,
                                                     evolve::TargetDistanceTerm::Aggregate::kMin),
        0.5);
    fitness.Add(std::make_shared<evolve::BoxAvoidanceTerm>(
                    evolve::Box{{0.0f, 0.1f, 0.8f}, {0.6f, 0.2f, 0.3f}}, 3),
                200.0);
    fitness.Add(std::make_shared<evolve::JerkTerm>(), 1e-5);
    std::vector<int> dofs;
    for (int d = 6; d < 6 + kEvolvedDofs; ++d) dofs.push_back(d);  // everything below the hips
    p.limits = evolve::GeneLimitsFor(skeleton, dofs, kMaxPoints);
    // The Cartesian product of the kick's and the jump's curves, sampled.
    const evolve::Genome a = evolve::GenomeFromClip(kick, skeleton, dofs, kMaxPoints);
    const evolve::Genome b = evolve::GenomeFromClip(jump, skeleton, dofs, kMaxPoints);
    evolve::SlotChoices choices;
    for (size_t s = 0; s < a.genes.size(); ++s) choices.push_back({a.genes[s], b.genes[s]});
    p.initial = evolve::InitialPopulation(choices, p.limits, {.size = kPopulation, .seed = 1});
    p.without_classifier = evolve::MotionProblem::Make(skeleton, kick, fitness).value();
    auto classifier = HumanoidClassifier(skeleton);
    p.term = std::make_shared<const session::ClassifierTerm>(
        classifier, "<bench>", "kick", evolve::ClassConstraintTerm::Mode::kMustBe, "",
        classifier->config().LabelIndex("kick"), -1);
    fitness.Add(p.term, 1.0);
    p.with_classifier =
        evolve::MotionProblem::Make(std::move(skeleton), std::move(kick), std::move(fitness))
            .value();
    return p;
  }();
  return problem;
}

evolve::GaConfig Config(int threads) {
  evolve::GaConfig c;
  c.selection.method = evolve::SelectionMethod::kTournament;
  c.selection.tournament_size = 2;
  c.mutation.point_probability = 0.3;
  c.mutation.value_sigma = 0.08;
  c.elitism = 1;
  c.seed = 1;
  c.threads = threads;
  return c;
}

void SetPerGeneration(benchmark::State& state, double generations_per_iteration = 1.0) {
  state.counters["per_generation"] =
      benchmark::Counter(generations_per_iteration, benchmark::Counter::kIsIterationInvariantRate |
                                                        benchmark::Counter::kInvert);
}

void BM_Generation(benchmark::State& state) {
  const Problem& p = SharedProblem();
  const bool classifier = state.range(0) != 0;
  evolve::GeneticAlgorithm ga(
      Config(static_cast<int>(state.range(1))), p.limits,
      evolve::MakeEvaluatorFactory(classifier ? p.with_classifier : p.without_classifier));
  if (!ga.Initialize(p.initial).ok()) state.SkipWithError("initialisation failed");
  for (auto _ : state) {
    ga.Step();
    benchmark::DoNotOptimize(ga.Stats().best);
  }
  SetPerGeneration(state);
  state.counters["best"] = ga.Stats().best;
}
BENCHMARK(BM_Generation)
    ->ArgNames({"classifier", "threads"})
    ->Args({1, 1})
    ->Args({1, 2})
    ->Args({0, 1})
    ->Args({0, 2})
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()  // the CPU column counts both evaluation threads
    ->UseRealTime();

void BM_BakeAndFk(benchmark::State& state) {
  const Problem& p = SharedProblem();
  evolve::CandidateBaker baker(p.with_classifier);
  for (auto _ : state) {
    for (size_t i = 0; i < p.initial.size(); ++i) {
      benchmark::DoNotOptimize(baker.Bake(p.initial[i], i).globals.data());
    }
  }
  SetPerGeneration(state);
}
BENCHMARK(BM_BakeAndFk)->Unit(benchmark::kMillisecond);

void BM_Classify(benchmark::State& state) {
  const Problem& p = SharedProblem();
  // The candidates' baked motions, made once: only the term is timed.
  evolve::CandidateBaker baker(p.with_classifier);
  std::vector<core::BakedClip> motions;
  for (size_t i = 0; i < p.initial.size(); ++i)
    motions.push_back(*baker.Bake(p.initial[i], i).motion);
  evolve::Candidate candidate = baker.Bake(p.initial[0], 0);
  for (auto _ : state) {
    for (const core::BakedClip& m : motions) {
      candidate.motion = &m;
      benchmark::DoNotOptimize(p.term->Evaluate(candidate));
    }
  }
  SetPerGeneration(state);
}
BENCHMARK(BM_Classify)->Unit(benchmark::kMillisecond);

// A trivial objective: the GA machinery (selection, crossover, mutation,
// copying genomes) is all that is measured.
class SumEvaluator : public evolve::Evaluator {
 public:
  double Evaluate(const evolve::Genome& genome, uint64_t) override {
    double s = 0.0;
    for (const evolve::Gene& g : genome.genes) {
      for (const evolve::ControlPoint& c : g.points) s += c.value;
    }
    return s;
  }
};

void BM_Breeding(benchmark::State& state) {
  const Problem& p = SharedProblem();
  evolve::GeneticAlgorithm ga(Config(1), p.limits, [] { return std::make_unique<SumEvaluator>(); });
  if (!ga.Initialize(p.initial).ok()) state.SkipWithError("initialisation failed");
  for (auto _ : state) ga.Step();
  SetPerGeneration(state);
}
BENCHMARK(BM_Breeding)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
