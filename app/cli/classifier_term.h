// The classifier constraint of evolution (Zakaria §3.2, DESIGN §5): app/
// plugs learn/'s motion classifier into evolve/'s ClassConstraintTerm, so
// the two modules stay independent of each other.
#pragma once

#include <memory>
#include <string>

#include "core/base/status.h"
#include "evolve/fitness/fitness_term.h"

namespace kinevo::learn {
class MotionClassifier;
}

namespace kinevo::app {

class ClassifierTerm : public evolve::ClassConstraintTerm {
 public:
  // `section` empty: the whole motion's probability; otherwise that
  // section's. The label (and section) must exist in the classifier.
  ClassifierTerm(std::shared_ptr<const learn::MotionClassifier> classifier, std::string label,
                 Mode mode, std::string section, int label_index, int section_index);

  // Loads a model saved by learn::SaveClassifier; errors name the file, the
  // unknown label or section.
  static core::Expected<std::shared_ptr<const ClassifierTerm>> Load(const std::string& model_file,
                                                                    const std::string& label,
                                                                    Mode mode,
                                                                    const std::string& section);

  // Fails when the classifier reads DOFs the skeleton does not have.
  core::Status Validate(const core::Skeleton& skeleton) const override;
  // The probability of label() for the candidate's baked motion; 0 when the
  // classifier cannot read it (Validate rules that out).
  double ClassProbability(const evolve::Candidate& candidate) const override;

 private:
  std::shared_ptr<const learn::MotionClassifier> classifier_;
  std::string section_;
  int label_index_;
  int section_index_;  // -1: the whole motion
};

}  // namespace kinevo::app
