#include "evolve/fitness/fitness_term.h"

#include <algorithm>
#include <cassert>
#include <numeric>

namespace kinevo::evolve {

std::vector<int> FitnessTerm::JointsRead(const core::Skeleton& skeleton) const {
  std::vector<int> all(static_cast<size_t>(skeleton.JointCount()));
  std::iota(all.begin(), all.end(), 0);
  return all;
}

std::vector<int> WeightedSum::JointsRead(const core::Skeleton& skeleton) const {
  std::vector<int> joints;
  for (const WeightedTerm& t : terms_) {
    const std::vector<int> read = t.term->JointsRead(skeleton);
    joints.insert(joints.end(), read.begin(), read.end());
  }
  std::sort(joints.begin(), joints.end());
  joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
  return joints;
}

core::Status WeightedSum::Validate(const core::Skeleton& skeleton) const {
  for (size_t i = 0; i < terms_.size(); ++i) {
    if (terms_[i].term == nullptr) {
      return core::Status::Error("fitness term " + std::to_string(i) + ": is empty");
    }
    core::Status status = terms_[i].term->Validate(skeleton);
    if (!status.ok()) {
      return core::Status::Error("fitness term " + std::to_string(i) + " (" +
                                 terms_[i].term->Name() + "): " + status.message());
    }
  }
  return core::Status::Ok();
}

double WeightedSum::Evaluate(const Candidate& candidate) const {
  double sum = 0.0;
  for (const WeightedTerm& t : terms_) sum += t.weight * t.term->Evaluate(candidate);
  return sum;
}

void WeightedSum::EvaluateTerms(const Candidate& candidate, std::span<double> out) const {
  assert(out.size() == terms_.size());
  for (size_t i = 0; i < terms_.size(); ++i) out[i] = terms_[i].term->Evaluate(candidate);
}

}  // namespace kinevo::evolve
