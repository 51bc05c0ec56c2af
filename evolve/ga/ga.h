// The genetic algorithm: Goldberg's simple GA and a steady-state variant over
// genomes of DOF curves (Zakaria §3.1.2; Goldberg, "Genetic Algorithms in
// Search, Optimization and Machine Learning", 1989).
//
//   Simple GA (non-overlapping generations): each generation the `elitism`
//     fittest individuals are copied unchanged, and the rest of the new
//     population is bred: two parents selected, crossed over with
//     probability crossover_probability (single point, optionally also within
//     curves), both children mutated, evaluated.
//   Steady state: each step breeds max(1, round(replacement_fraction * n))
//     children the same way; then the worst of parents and children together
//     are dropped so the population keeps its size (on equal fitness a child
//     goes before an incumbent). The best fitness never decreases.
//
// Determinism: breeding pair m of generation g draws from its own stream
// core::Rng::Stream(seed, g, m), and fitness depends on the genome (and id) only,
// so the same seed and initial population give the same populations whatever
// the number of threads. Evaluation runs on a core::ThreadPool, one Evaluator
// per thread.
//
// Fitness: higher is better; a non-finite value ranks below every finite one.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "core/base/status.h"
#include "core/base/thread_pool.h"
#include "evolve/genome/genome.h"
#include "evolve/operators/mutation.h"
#include "evolve/operators/selection.h"

namespace kinevo::evolve {

struct Individual {
  Genome genome;
  double fitness = 0.0;
  // Unique within a run: the initial population gets 0 .. n-1 and every bred
  // child the next number, in breeding order (so ids are deterministic too).
  // Elites and steady-state survivors keep theirs. The user's ranking refers
  // to candidates by id.
  uint64_t id = 0;
};

// Computes fitness. The GA makes one per thread and calls each from one
// thread at a time, so an Evaluator may keep scratch buffers.
class Evaluator {
 public:
  virtual ~Evaluator() = default;
  // The fitness of `genome` (higher is better); must depend only on the
  // genome and id (and state the caller changes only between generations).
  virtual double Evaluate(const Genome& genome, uint64_t id) = 0;
};
using EvaluatorFactory = std::function<std::unique_ptr<Evaluator>()>;

enum class GaVariant { kSimple, kSteadyState };

struct GaConfig {
  GaVariant variant = GaVariant::kSimple;
  SelectionConfig selection;
  double crossover_probability = 0.9;  // per breeding pair
  // Per gene slot of a crossed pair: the slot's curves are also crossed at a
  // random time (CurveCrossover). 0 disables within-curve crossover.
  double curve_crossover_probability = 0.0;
  MutationConfig mutation;             // applied to every child
  int elitism = 1;                     // simple GA: fittest individuals copied unchanged
  double replacement_fraction = 0.25;  // steady state: children per step / population size
  uint64_t seed = 1;
  int threads = 0;  // evaluation threads; 0 = hardware concurrency
};

struct GenerationStats {
  int generation = 0;  // 0 for the initial population
  double best = 0.0;   // over finite fitness values (NaN if none is finite)
  double mean = 0.0;
  double worst = 0.0;
  uint64_t best_id = 0;
  int evaluations = 0;  // fitness evaluations made for this generation
};

// Called after each generation, on the thread running the GA (the population
// is consistent then). Return false to stop the run.
using ProgressCallback = std::function<bool(const GenerationStats&)>;

struct RunResult {
  int generations = 0;  // generations completed by this call
  bool cancelled = false;
};

class GeneticAlgorithm {
 public:
  // limits[s] bounds gene slot s of every genome. The factory is called once
  // per evaluation thread, here.
  GeneticAlgorithm(GaConfig config, std::vector<GeneLimits> limits, EvaluatorFactory factory);
  ~GeneticAlgorithm();
  GeneticAlgorithm(const GeneticAlgorithm&) = delete;
  GeneticAlgorithm& operator=(const GeneticAlgorithm&) = delete;

  // Starts a run from `initial` (at least 2 genomes, each valid against the
  // limits, gene s animating the same DOF in all): assigns ids 0 .. n-1,
  // evaluates, generation 0. Fails, leaving the GA as it was, when a genome
  // is invalid (the message names it).
  core::Status Initialize(std::vector<Genome> initial);

  // Breeds one generation (simple) or one replacement step (steady state).
  // Initialize must have succeeded.
  void Step();

  // Restores a stored generation exactly (a resumed session): the
  // population with its ids and fitness (not re-evaluated), the generation
  // number and the next id to give. Validated like Initialize, plus unique
  // ids below next_id and generation >= 0; the message names the bad
  // individual ("evolution: restored individual 3 (id 17): ..."). Fails
  // leaving the GA as it was.
  core::Status Restore(std::vector<Individual> population, int generation, uint64_t next_id);

  // Steps `generations` times, calling `progress` after each; stops early
  // when it returns false or a cancel was requested. A cancel requested
  // before Run stops it before its first step; the run that stops consumes
  // the request.
  RunResult Run(int generations, const ProgressCallback& progress = {});

  // Thread-safe: asks a Run (in progress or the next one) to stop after the
  // current generation.
  void RequestCancel() { cancel_.store(true); }
  // Drops a pending cancel request.
  void ClearCancel() { cancel_.store(false); }
  bool CancelRequested() const { return cancel_.load(); }

  // Salts the breeding streams: 0 (the default) is the plain run; another
  // value draws every later generation from different streams of the same
  // seed (a branch of the history). Between steps.
  void SetStreamSalt(uint64_t salt) { salt_ = salt; }
  uint64_t stream_salt() const { return salt_; }
  // The next Step breeds only from the individuals with these ids (the
  // user's "pick as parent"); a simple GA's elites are then the fittest of
  // them. Unknown ids are ignored; empty (or all unknown) breeds from the
  // whole population. Cleared by that Step.
  void SetParents(std::vector<uint64_t> ids) { parents_ = std::move(ids); }
  uint64_t next_id() const { return next_id_; }

  // Evaluates the whole population again, e.g. after the user changed the
  // ranking that a fitness term reads.
  void Reevaluate();

  const std::vector<Individual>& population() const { return population_; }
  // The fittest individual (the first of equals).
  const Individual& Best() const;
  int generation() const { return generation_; }
  GenerationStats Stats() const;
  const GaConfig& config() const { return config_; }
  int ThreadCount() const { return pool_.ThreadCount(); }

 private:
  // Breeds `count` children from the current population into `out`.
  void Breed(int count, std::vector<Individual>& out);
  void Evaluate(std::vector<Individual>& individuals, size_t begin);
  // Indices of the breeding pool: the picked parents, or everyone.
  std::vector<int> ParentPool() const;

  GaConfig config_;
  std::vector<GeneLimits> limits_;
  core::ThreadPool pool_;
  std::vector<std::unique_ptr<Evaluator>> evaluators_;  // one per pool thread
  std::vector<Individual> population_;
  int generation_ = 0;
  int last_evaluations_ = 0;
  uint64_t next_id_ = 0;
  std::atomic<bool> cancel_{false};
  uint64_t salt_ = 0;
  std::vector<uint64_t> parents_;
};

}  // namespace kinevo::evolve
