#include "evolve/ga/ga.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

#include "evolve/operators/crossover.h"

namespace kinevo::evolve {

namespace {

// a is strictly fitter than b; non-finite values are below every finite one.
bool Fitter(double a, double b) {
  const bool fa = std::isfinite(a), fb = std::isfinite(b);
  if (fa != fb) return fa;
  return fa && a > b;
}

}  // namespace

GeneticAlgorithm::GeneticAlgorithm(GaConfig config, std::vector<GeneLimits> limits,
                                   EvaluatorFactory factory)
    : config_(std::move(config)), limits_(std::move(limits)), pool_(config_.threads) {
  evaluators_.reserve(static_cast<size_t>(pool_.ThreadCount()));
  for (int w = 0; w < pool_.ThreadCount(); ++w) evaluators_.push_back(factory());
}

GeneticAlgorithm::~GeneticAlgorithm() = default;

core::Status GeneticAlgorithm::Initialize(std::vector<Genome> initial) {
  if (initial.size() < 2) {
    return core::Status::Error("evolution: the initial population needs at least 2 genomes, got " +
                               std::to_string(initial.size()));
  }
  for (size_t i = 0; i < initial.size(); ++i) {
    core::Status status = ValidateGenome(initial[i], limits_);
    if (!status.ok()) {
      return core::Status::Error("evolution: initial genome " + std::to_string(i) + ": " +
                                 status.message());
    }
    // Crossover exchanges genes slot by slot, so slot s must animate the same
    // DOF in every genome.
    for (int s = 0; s < initial[i].GeneCount(); ++s) {
      const int dof = initial[i].genes[static_cast<size_t>(s)].dof;
      const int first = initial[0].genes[static_cast<size_t>(s)].dof;
      if (dof != first) {
        return core::Status::Error("evolution: initial genome " + std::to_string(i) + ": gene " +
                                   std::to_string(s) + " animates DOF " + std::to_string(dof) +
                                   " but genome 0's gene " + std::to_string(s) + " animates DOF " +
                                   std::to_string(first));
      }
    }
  }
  std::vector<Individual> population(initial.size());
  for (size_t i = 0; i < initial.size(); ++i) {
    population[i].genome = std::move(initial[i]);
    population[i].id = i;
  }
  Evaluate(population, 0);
  population_ = std::move(population);
  next_id_ = population_.size();
  generation_ = 0;
  last_evaluations_ = static_cast<int>(population_.size());
  return core::Status::Ok();
}

core::Status GeneticAlgorithm::Restore(std::vector<Individual> population, int generation,
                                       uint64_t next_id) {
  auto fail = [](const std::string& what) { return core::Status::Error("evolution: " + what); };
  if (population.size() < 2) {
    return fail("a restored population needs at least 2 individuals, got " +
                std::to_string(population.size()));
  }
  if (generation < 0) return fail("restored generation " + std::to_string(generation) + " < 0");
  std::vector<uint64_t> ids;
  ids.reserve(population.size());
  for (size_t i = 0; i < population.size(); ++i) {
    const Individual& ind = population[i];
    const std::string who =
        "restored individual " + std::to_string(i) + " (id " + std::to_string(ind.id) + "): ";
    if (core::Status st = ValidateGenome(ind.genome, limits_); !st.ok()) {
      return fail(who + st.message());
    }
    for (int s = 0; s < ind.genome.GeneCount(); ++s) {
      const int dof = ind.genome.genes[static_cast<size_t>(s)].dof;
      const int first = population[0].genome.genes[static_cast<size_t>(s)].dof;
      if (dof != first) {
        return fail(who + "gene " + std::to_string(s) + " animates DOF " + std::to_string(dof) +
                    " but individual 0's animates DOF " + std::to_string(first));
      }
    }
    if (ind.id >= next_id) {
      return fail(who + "the id is not below the next id " + std::to_string(next_id));
    }
    ids.push_back(ind.id);
  }
  std::sort(ids.begin(), ids.end());
  if (auto dup = std::adjacent_find(ids.begin(), ids.end()); dup != ids.end()) {
    return fail("restored population: id " + std::to_string(*dup) + " appears twice");
  }
  population_ = std::move(population);
  generation_ = generation;
  next_id_ = next_id;
  last_evaluations_ = 0;
  parents_.clear();
  return core::Status::Ok();
}

void GeneticAlgorithm::Evaluate(std::vector<Individual>& individuals, size_t begin) {
  const int count = static_cast<int>(individuals.size() - begin);
  pool_.ParallelFor(count, [&](int i, int worker) {
    Individual& ind = individuals[begin + static_cast<size_t>(i)];
    ind.fitness = evaluators_[static_cast<size_t>(worker)]->Evaluate(ind.genome, ind.id);
  });
}

void GeneticAlgorithm::Reevaluate() {
  Evaluate(population_, 0);
  last_evaluations_ = static_cast<int>(population_.size());
}

std::vector<int> GeneticAlgorithm::ParentPool() const {
  std::vector<int> pool;
  for (size_t i = 0; i < population_.size(); ++i) {
    if (std::find(parents_.begin(), parents_.end(), population_[i].id) != parents_.end()) {
      pool.push_back(static_cast<int>(i));
    }
  }
  if (pool.empty()) {
    pool.resize(population_.size());
    std::iota(pool.begin(), pool.end(), 0);
  }
  return pool;
}

void GeneticAlgorithm::Breed(int count, std::vector<Individual>& out) {
  const std::vector<int> pool = ParentPool();
  std::vector<double> fitness(pool.size());
  for (size_t i = 0; i < pool.size(); ++i) {
    fitness[i] = population_[static_cast<size_t>(pool[i])].fitness;
  }
  const Selector selector(config_.selection, fitness);
  const int gene_count = population_.front().genome.GeneCount();
  const uint64_t g = static_cast<uint64_t>(generation_) + 1;  // the generation being bred
  // A branch of the history draws from the streams of a seed derived from
  // (seed, salt); salt 0 keeps the plain seed, so an unbranched run is
  // unchanged.
  constexpr uint64_t kBranchTag = 0x6272616e6368ULL;  // "branch"
  const uint64_t seed =
      salt_ == 0 ? config_.seed : core::Rng::Stream(config_.seed, kBranchTag, salt_).Next();
  auto parent = [&](core::Rng& rng) -> const Genome& {
    const int k = pool[static_cast<size_t>(selector.Draw(rng))];
    return population_[static_cast<size_t>(k)].genome;
  };

  for (int m = 0; 2 * m < count; ++m) {
    core::Rng rng = core::Rng::Stream(seed, g, static_cast<uint64_t>(m));
    const Genome& a = parent(rng);
    const Genome& b = parent(rng);
    Individual c1, c2;
    if (rng.Bernoulli(config_.crossover_probability)) {
      const int cut = gene_count >= 2 ? DrawCut(gene_count, rng) : 0;
      SinglePointCrossover(a, b, cut, &c1.genome, &c2.genome);
      if (config_.curve_crossover_probability > 0.0) {
        for (int s = 0; s < gene_count; ++s) {
          if (!rng.Bernoulli(config_.curve_crossover_probability)) continue;
          const float tau = DrawCutTime(rng);
          const int max_points = limits_[static_cast<size_t>(s)].max_points;
          c1.genome.genes[static_cast<size_t>(s)] = CurveCrossover(
              a.genes[static_cast<size_t>(s)], b.genes[static_cast<size_t>(s)], tau, max_points);
          c2.genome.genes[static_cast<size_t>(s)] = CurveCrossover(
              b.genes[static_cast<size_t>(s)], a.genes[static_cast<size_t>(s)], tau, max_points);
        }
      }
    } else {
      c1.genome = a;
      c2.genome = b;
    }
    MutateGenome(c1.genome, limits_, config_.mutation, rng);
    MutateGenome(c2.genome, limits_, config_.mutation, rng);
    c1.id = next_id_++;
    out.push_back(std::move(c1));
    if (2 * m + 1 < count) {
      c2.id = next_id_++;
      out.push_back(std::move(c2));
    }
  }
}

void GeneticAlgorithm::Step() {
  assert(!population_.empty() && "Initialize first");
  const int n = static_cast<int>(population_.size());
  if (config_.variant == GaVariant::kSimple) {
    // Elites come from the breeding pool: with picked parents, the fittest
    // of those.
    std::vector<int> order = ParentPool();
    const int elites = std::clamp(config_.elitism, 0, static_cast<int>(order.size()));
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
      return Fitter(population_[static_cast<size_t>(x)].fitness,
                    population_[static_cast<size_t>(y)].fitness);
    });
    std::vector<Individual> next;
    next.reserve(static_cast<size_t>(n));
    for (int e = 0; e < elites; ++e) next.push_back(population_[static_cast<size_t>(order[e])]);
    Breed(n - elites, next);
    Evaluate(next, static_cast<size_t>(elites));
    population_ = std::move(next);
    last_evaluations_ = n - elites;
  } else {
    const int m = std::clamp(static_cast<int>(std::lround(config_.replacement_fraction * n)), 1, n);
    std::vector<Individual> children;
    children.reserve(static_cast<size_t>(m));
    Breed(m, children);
    Evaluate(children, 0);
    // Rank parents and children together, worst first: lower fitness; on
    // equal fitness children before incumbents, then later index first.
    struct Entry {
      double fitness;
      bool child;
      int index;
    };
    std::vector<Entry> all;
    all.reserve(static_cast<size_t>(n + m));
    for (int i = 0; i < n; ++i)
      all.push_back({population_[static_cast<size_t>(i)].fitness, false, i});
    for (int i = 0; i < m; ++i) all.push_back({children[static_cast<size_t>(i)].fitness, true, i});
    std::sort(all.begin(), all.end(), [](const Entry& x, const Entry& y) {
      if (Fitter(y.fitness, x.fitness)) return true;
      if (Fitter(x.fitness, y.fitness)) return false;
      if (x.child != y.child) return x.child;
      return x.index > y.index;
    });
    std::vector<bool> drop_incumbent(static_cast<size_t>(n), false);
    std::vector<bool> drop_child(static_cast<size_t>(m), false);
    for (int r = 0; r < m; ++r) {
      const Entry& e = all[static_cast<size_t>(r)];
      (e.child ? drop_child : drop_incumbent)[static_cast<size_t>(e.index)] = true;
    }
    // Surviving children take the freed slots, both in index order.
    int slot = 0;
    for (int c = 0; c < m; ++c) {
      if (drop_child[static_cast<size_t>(c)]) continue;
      while (!drop_incumbent[static_cast<size_t>(slot)]) ++slot;
      population_[static_cast<size_t>(slot)] = std::move(children[static_cast<size_t>(c)]);
      ++slot;
    }
    last_evaluations_ = m;
  }
  parents_.clear();
  ++generation_;
}

RunResult GeneticAlgorithm::Run(int generations, const ProgressCallback& progress) {
  RunResult result;
  for (int i = 0; i < generations; ++i) {
    // exchange: the run that stops consumes the request.
    if (cancel_.exchange(false)) {
      result.cancelled = true;
      break;
    }
    Step();
    ++result.generations;
    if (progress && !progress(Stats())) {
      result.cancelled = true;
      break;
    }
  }
  // A request that came during the last generation was meant for this run,
  // which ended anyway: it must not stop the next one.
  if (result.generations > 0 && result.generations == generations) cancel_.store(false);
  return result;
}

const Individual& GeneticAlgorithm::Best() const {
  assert(!population_.empty());
  size_t best = 0;
  for (size_t i = 1; i < population_.size(); ++i) {
    if (Fitter(population_[i].fitness, population_[best].fitness)) best = i;
  }
  return population_[best];
}

GenerationStats GeneticAlgorithm::Stats() const {
  GenerationStats stats;
  stats.generation = generation_;
  stats.evaluations = last_evaluations_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  stats.best = stats.mean = stats.worst = nan;
  if (population_.empty()) return stats;
  const Individual& best = Best();
  stats.best_id = best.id;
  double sum = 0.0;
  int finite = 0;
  double worst = std::numeric_limits<double>::infinity();
  for (const Individual& ind : population_) {
    if (!std::isfinite(ind.fitness)) continue;
    sum += ind.fitness;
    worst = std::min(worst, ind.fitness);
    ++finite;
  }
  if (finite > 0) {
    stats.best = best.fitness;
    stats.mean = sum / finite;
    stats.worst = worst;
  }
  return stats;
}

}  // namespace kinevo::evolve
