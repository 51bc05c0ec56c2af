// One generation of evolution on the bundled humanoid, beside GAlib running
// the same GA on the same problem (issue 5's bench).
//
// The problem: 100 genomes x 30 evolved DOFs (up to 8 control points each,
// from the humanoid's kick) x 120 frames; each evaluation samples the genes,
// runs FK on every frame (the runtime path, core/runtime: SoA SIMD FK of the
// joints the terms read, docs/RUNTIME.md) and computes the objectives of the paper's
// experiments (toe height, hits of a raised box, no contact with a floor box,
// jerk and joint-limit penalties). Target: <= 20 ms per generation on 2 cores.
//
//   BM_KinevoGeneration/threads:N  kinevo::evolve simple GA, N evaluation threads
//   BM_GalibGeneration             GAlib's GASimpleGA, same sizes, rates and
//                                  objective (GAlib evaluates serially)
//   BM_*Overhead                   the same GAs with a trivial objective: the
//                                  cost of the GA machinery itself
//   BM_EvaluateOneGenome           sampling + FK + objectives of one genome
//
// Counter "per_generation" is seconds per generation (Google Benchmark prints
// it with an SI prefix: "8m" = 8 ms).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "assets/characters/humanoid.h"
#include "assets/motions/motions.h"
#include "core/clip/clip.h"
#include "evolve/fitness/motion_evaluator.h"
#include "evolve/fitness/terms.h"
#include "evolve/ga/ga.h"
#include "evolve/genome/genome_clip.h"
#include "evolve/population/initial.h"

#ifdef KINEVO_HAVE_GALIB
#include <ga/GARealGenome.h>
#include <ga/GAScaling.h>
#include <ga/GASimpleGA.h>
#include <ga/garandom.h>
#endif

namespace {

using namespace kinevo;  // NOLINT: a benchmark file, names from three modules
using evolve::Genome;

constexpr int kPopulation = 100;
constexpr int kEvolvedDofs = 30;
constexpr int kFrames = 120;
constexpr int kMaxPoints = 8;
constexpr double kCrossover = 0.9;
constexpr double kMutation = 0.1;  // per control point
constexpr double kSigma = 0.05;    // of the DOF range

struct Problem {
  std::shared_ptr<const evolve::MotionProblem> motion;
  std::vector<evolve::GeneLimits> limits;
  std::vector<Genome> initial;
};

const Problem& SharedProblem() {
  static const Problem problem = [] {
    Problem p;
    core::Skeleton skeleton = assets::MakeHumanoid();
    core::Clip kick = assets::MakeKick(skeleton, assets::kHumanoidName, "kick");
    kick.frame_rate = static_cast<float>(kFrames - 1) / kick.duration;  // 120 frames
    const int toe = skeleton.FindJoint("r_toe_tip");
    const int ankle = skeleton.FindJoint("r_ankle");
    evolve::WeightedSum fitness;
    fitness.Add(std::make_shared<evolve::MaxHeightTerm>(evolve::EffectorPoint{toe}), 1.0);
    fitness.Add(
        std::make_shared<evolve::BoxHitsTerm>(std::vector<evolve::EffectorPoint>{{toe}, {ankle}},
                                              evolve::Box{{0.0f, 1.3f, 0.6f}, {0.3f, 0.3f, 0.3f}}),
        1.0);
    fitness.Add(std::make_shared<evolve::BoxAvoidanceTerm>(
                    evolve::Box{{0.0f, 0.1f, 0.8f}, {0.6f, 0.2f, 0.3f}}, 3),
                10.0);
    fitness.Add(std::make_shared<evolve::JerkTerm>(), 1e-4);
    fitness.Add(std::make_shared<evolve::JointLimitTerm>(), 1.0);
    std::vector<int> dofs;
    for (int d = 6; d < 6 + kEvolvedDofs; ++d) dofs.push_back(d);  // everything below the hips
    p.limits = evolve::GeneLimitsFor(skeleton, dofs, kMaxPoints);
    const Genome original = evolve::GenomeFromClip(kick, skeleton, dofs, kMaxPoints);
    evolve::SlotChoices choices;
    for (const evolve::Gene& g : original.genes) choices.push_back({g});
    p.initial = evolve::InitialPopulation(choices, p.limits, {.size = kPopulation, .seed = 1});
    p.motion = evolve::MotionProblem::Make(std::move(skeleton), std::move(kick), std::move(fitness))
                   .value();
    return p;
  }();
  return problem;
}

evolve::GaConfig KinevoConfig(int threads) {
  evolve::GaConfig c;
  c.selection.method = evolve::SelectionMethod::kRoulette;
  c.crossover_probability = kCrossover;
  c.mutation.point_probability = kMutation;
  c.mutation.value_sigma = kSigma;
  c.elitism = 1;
  c.seed = 1;
  c.threads = threads;
  return c;
}

void SetPerGeneration(benchmark::State& state) {
  state.counters["per_generation"] = benchmark::Counter(
      1.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_KinevoGeneration(benchmark::State& state) {
  const Problem& p = SharedProblem();
  evolve::GeneticAlgorithm ga(KinevoConfig(static_cast<int>(state.range(0))), p.limits,
                              evolve::MakeEvaluatorFactory(p.motion));
  if (!ga.Initialize(p.initial).ok()) state.SkipWithError("initialisation failed");
  for (auto _ : state) {
    ga.Step();
    benchmark::DoNotOptimize(ga.Stats().best);
  }
  SetPerGeneration(state);
  state.counters["best"] = ga.Stats().best;
}
BENCHMARK(BM_KinevoGeneration)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The best fitness after a fixed 30 generations from the seed, on 1 and 2
// threads: the figure that must not change when evaluation gets faster
// (BM_KinevoGeneration's "best" depends on how many iterations its time
// budget allows).
void BM_KinevoThirtyGenerations(benchmark::State& state) {
  const Problem& p = SharedProblem();
  evolve::GeneticAlgorithm ga(KinevoConfig(static_cast<int>(state.range(0))), p.limits,
                              evolve::MakeEvaluatorFactory(p.motion));
  if (!ga.Initialize(p.initial).ok()) state.SkipWithError("initialisation failed");
  for (auto _ : state) ga.Step();
  SetPerGeneration(state);
  state.counters["best"] = benchmark::Counter(ga.Stats().best);
}
BENCHMARK(BM_KinevoThirtyGenerations)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->Iterations(30)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_EvaluateOneGenome(benchmark::State& state) {
  const Problem& p = SharedProblem();
  evolve::MotionEvaluator evaluator(p.motion);
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(evaluator.Evaluate(p.initial[i], i));
    i = (i + 1) % p.initial.size();
  }
  state.counters["per_frame"] = benchmark::Counter(
      kFrames, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_EvaluateOneGenome)->Unit(benchmark::kMicrosecond);

// A trivial objective: the GA machinery (selection, crossover, mutation,
// copying genomes) is all that is measured.
class SumEvaluator : public evolve::Evaluator {
 public:
  double Evaluate(const Genome& genome, uint64_t) override {
    double s = 0.0;
    for (const evolve::Gene& g : genome.genes) {
      for (const evolve::ControlPoint& c : g.points) s += c.value;
    }
    return s;
  }
};

void BM_KinevoOverhead(benchmark::State& state) {
  const Problem& p = SharedProblem();
  evolve::GeneticAlgorithm ga(KinevoConfig(1), p.limits,
                              [] { return std::make_unique<SumEvaluator>(); });
  if (!ga.Initialize(p.initial).ok()) state.SkipWithError("initialisation failed");
  for (auto _ : state) ga.Step();
  SetPerGeneration(state);
}
BENCHMARK(BM_KinevoOverhead)->Unit(benchmark::kMillisecond);

#ifdef KINEVO_HAVE_GALIB

// GAlib's genome holds the control-point values of the initial genome's
// layout (times stay those of the kick: GAlib's real genome is one flat
// array); the objective writes them into a genome and runs the same pipeline.
struct GalibData {
  const Problem* problem = nullptr;
  std::unique_ptr<evolve::CandidateBaker> baker;  // GAlib evaluates serially: one is enough
  Genome scratch;
  std::vector<float> sigma;  // per value: kSigma * DOF range
  bool trivial = false;
};

float GalibObjective(GAGenome& g) {
  auto& genome = static_cast<GARealGenome&>(g);
  auto* data = static_cast<GalibData*>(g.userData());
  int k = 0;
  double sum = 0.0;
  for (evolve::Gene& gene : data->scratch.genes) {
    for (evolve::ControlPoint& c : gene.points) {
      c.value = genome.gene(static_cast<unsigned>(k++));
      sum += c.value;
    }
  }
  if (data->trivial) return static_cast<float>(sum);
  return static_cast<float>(
      data->problem->motion->fitness().Evaluate(data->baker->Bake(data->scratch, 0)));
}

// Starts from the kick with the same Gaussian noise as the top-up mutants.
void GalibInitializer(GAGenome& g) {
  auto& genome = static_cast<GARealGenome&>(g);
  auto* data = static_cast<GalibData*>(g.userData());
  const Genome& source = data->problem->initial.front();
  int k = 0;
  for (const evolve::Gene& gene : source.genes) {
    for (const evolve::ControlPoint& c : gene.points) {
      const float v = c.value + GAGaussianFloat(data->sigma[static_cast<size_t>(k)]);
      genome.gene(static_cast<unsigned>(k),
                  std::clamp(v, genome.alleleset(k).lower(), genome.alleleset(k).upper()));
      ++k;
    }
  }
}

// The same mutation as kinevo's value part: each value with probability pmut
// gets N(0, (0.05 range)^2), clamped to the DOF limits.
int GalibMutator(GAGenome& g, float pmut) {
  auto& genome = static_cast<GARealGenome&>(g);
  auto* data = static_cast<GalibData*>(g.userData());
  int n = 0;
  for (int k = 0; k < genome.length(); ++k) {
    if (!GAFlipCoin(pmut)) continue;
    const float v = genome.gene(static_cast<unsigned>(k)) +
                    GAGaussianFloat(data->sigma[static_cast<size_t>(k)]);
    genome.gene(static_cast<unsigned>(k),
                std::clamp(v, genome.alleleset(k).lower(), genome.alleleset(k).upper()));
    ++n;
  }
  return n;
}

void RunGalib(benchmark::State& state, bool trivial) {
  const Problem& p = SharedProblem();
  GalibData data;
  data.problem = &p;
  data.baker = std::make_unique<evolve::CandidateBaker>(p.motion);
  data.scratch = p.initial.front();
  data.trivial = trivial;
  GARealAlleleSetArray alleles;
  for (size_t s = 0; s < data.scratch.genes.size(); ++s) {
    const evolve::GeneLimits& l = p.limits[s];
    for (size_t c = 0; c < data.scratch.genes[s].points.size(); ++c) {
      alleles.add(l.min, l.max);
      data.sigma.push_back(static_cast<float>(kSigma * (l.max - l.min)));
    }
  }
  GARealGenome genome(alleles, GalibObjective, &data);
  genome.initializer(GalibInitializer);
  genome.mutator(GalibMutator);
  genome.crossover(GARealOnePointCrossover);
  GASimpleGA ga(genome);
  ga.populationSize(kPopulation);
  ga.pCrossover(static_cast<float>(kCrossover));
  ga.pMutation(static_cast<float>(kMutation));
  ga.elitist(gaTrue);
  ga.scaling(GASigmaTruncationScaling());  // objective values may be negative
  ga.selector(GARouletteWheelSelector());
  ga.scoreFrequency(0);
  ga.flushFrequency(0);
  ga.initialize(1);
  for (auto _ : state) {
    ga.step();
    benchmark::DoNotOptimize(ga.statistics().bestIndividual().score());
  }
  SetPerGeneration(state);
  if (!trivial) state.counters["best"] = ga.statistics().bestIndividual().score();
}

void BM_GalibGeneration(benchmark::State& state) {
  RunGalib(state, false);
}
BENCHMARK(BM_GalibGeneration)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_GalibOverhead(benchmark::State& state) {
  RunGalib(state, true);
}
BENCHMARK(BM_GalibOverhead)->Unit(benchmark::kMillisecond);

#endif  // KINEVO_HAVE_GALIB

}  // namespace

BENCHMARK_MAIN();
