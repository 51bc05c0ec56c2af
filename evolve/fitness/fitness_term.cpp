#include "evolve/fitness/fitness_term.h"

#include <cassert>

namespace kinevo::evolve {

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
