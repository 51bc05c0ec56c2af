// The fitness-term interface that evolve/ declares and the app fills in
// (DESIGN §2: evolve and learn stay independent; app/ wraps a learn/
// classifier as a FitnessTerm), and the user-weighted sum of terms.
//
// Convention: every term returns "higher is better"; penalties return a
// value <= 0. The user's weights are then plain importances (>= 0), though a
// negative weight is allowed to invert a term.
#pragma once

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "evolve/fitness/candidate.h"

namespace kinevo::evolve {

class FitnessTerm {
 public:
  virtual ~FitnessTerm() = default;
  // A short description for the UI and logs ("max height of r_ankle").
  virtual std::string Name() const = 0;
  // Checks the term's joints / DOFs exist in the skeleton; called once when
  // the problem is set up, so Evaluate may assume valid indices.
  virtual core::Status Validate(const core::Skeleton& skeleton) const {
    (void)skeleton;
    return core::Status::Ok();
  }
  // The joints whose Global / Position / Point the term's Evaluate reads, so
  // the GA's evaluator runs FK on those (and their ancestors) alone. The
  // default, every joint, is always right; a term that reads only DOF
  // values returns none. A term must not read a joint it does not list:
  // the GA's candidates leave the others' matrices unspecified.
  virtual std::vector<int> JointsRead(const core::Skeleton& skeleton) const;
  // The term's value for a candidate; higher is better. Called concurrently
  // from the evaluation threads (each with its own candidate): must not
  // modify shared state.
  virtual double Evaluate(const Candidate& candidate) const = 0;
};

// The classifier constraint (Zakaria §3.2) as evolve sees it: the app
// implements ClassProbability with a recogniser (learn/), evolve only knows
// the contract. A positive constraint ("must be a kick") scores p, a
// negative one ("must not be a walk") scores 1 - p.
class ClassConstraintTerm : public FitnessTerm {
 public:
  enum class Mode { kMustBe, kMustNotBe };
  ClassConstraintTerm(std::string label, Mode mode) : label_(std::move(label)), mode_(mode) {}

  // The probability in [0, 1] that the candidate's motion is of class label().
  virtual double ClassProbability(const Candidate& candidate) const = 0;

  std::string Name() const override {
    return (mode_ == Mode::kMustBe ? "is a " : "is not a ") + label_;
  }
  double Evaluate(const Candidate& candidate) const final {
    const double p = ClassProbability(candidate);
    return mode_ == Mode::kMustBe ? p : 1.0 - p;
  }
  const std::string& label() const { return label_; }
  Mode mode() const { return mode_; }

 private:
  std::string label_;
  Mode mode_;
};

struct WeightedTerm {
  std::shared_ptr<const FitnessTerm> term;
  double weight = 1.0;
};

// fitness = sum_i weight_i * term_i(candidate).
class WeightedSum {
 public:
  void Add(std::shared_ptr<const FitnessTerm> term, double weight = 1.0) {
    terms_.push_back({std::move(term), weight});
  }
  const std::vector<WeightedTerm>& terms() const { return terms_; }
  bool empty() const { return terms_.empty(); }

  // The union of the terms' JointsRead, sorted, without repeats.
  std::vector<int> JointsRead(const core::Skeleton& skeleton) const;
  // Validates every term against the skeleton; the error names the term.
  core::Status Validate(const core::Skeleton& skeleton) const;
  double Evaluate(const Candidate& candidate) const;
  // The unweighted value of each term (out.size() == terms().size()), for
  // the UI's breakdown of a candidate's fitness.
  void EvaluateTerms(const Candidate& candidate, std::span<double> out) const;

 private:
  std::vector<WeightedTerm> terms_;
};

}  // namespace kinevo::evolve
