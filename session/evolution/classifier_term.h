// The classifier constraint of evolution (Zakaria §3.2, DESIGN §5): the
// session layer plugs learn/'s motion classifier into evolve/'s
// ClassConstraintTerm, so the two modules stay independent of each other.
#pragma once

#include <memory>
#include <string>

#include "core/base/status.h"
#include "core/skeleton/skeleton.h"
#include "evolve/fitness/fitness_term.h"

namespace kinevo::learn {
class MotionClassifier;
}

namespace kinevo::session {

class ClassifierTerm : public evolve::ClassConstraintTerm {
 public:
  // `section` empty: the whole motion's probability; otherwise that
  // section's. The label (and section) must exist in the classifier.
  // `model_file` only names the model in messages.
  ClassifierTerm(std::shared_ptr<const learn::MotionClassifier> classifier, std::string model_file,
                 std::string label, Mode mode, std::string section, int label_index,
                 int section_index);

  // Loads a model saved by learn::SaveClassifier for evolving `character`
  // (its name in the project and its skeleton). Refuses a model trained for
  // another character, or one whose sections read DOFs the skeleton does not
  // have, instead of scoring every candidate 0; errors name the model file,
  // the unknown label or section, the model's and the project's character.
  static core::Expected<std::shared_ptr<const ClassifierTerm>> Load(
      const std::string& model_file, const std::string& label, Mode mode,
      const std::string& section, const std::string& character, const core::Skeleton& skeleton);

  // As Load, from the text learn::SaveClassifier writes (what the project
  // keeps in extensions["classifier"]); `source` names it in messages.
  static core::Expected<std::shared_ptr<const ClassifierTerm>> FromText(
      const std::string& text, const std::string& source, const std::string& label, Mode mode,
      const std::string& section, const std::string& character, const core::Skeleton& skeleton);

  const learn::MotionClassifier& classifier() const { return *classifier_; }
  const std::string& section() const { return section_; }

  // Fails when the classifier reads DOFs the skeleton does not have.
  core::Status Validate(const core::Skeleton& skeleton) const override;
  // The probability of label() for the candidate's baked motion; 0 when the
  // classifier cannot read it (Load and Validate rule that out).
  double ClassProbability(const evolve::Candidate& candidate) const override;

 private:
  std::shared_ptr<const learn::MotionClassifier> classifier_;
  std::string model_file_;
  std::string section_;
  int label_index_;
  int section_index_;  // -1: the whole motion
};

}  // namespace kinevo::session
