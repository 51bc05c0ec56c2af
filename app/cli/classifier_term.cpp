#include "app/cli/classifier_term.h"

#include "learn/classifier/motion_classifier.h"

namespace kinevo::app {

ClassifierTerm::ClassifierTerm(std::shared_ptr<const learn::MotionClassifier> classifier,
                               std::string label, Mode mode, std::string section, int label_index,
                               int section_index)
    : ClassConstraintTerm(std::move(label), mode),
      classifier_(std::move(classifier)),
      section_(std::move(section)),
      label_index_(label_index),
      section_index_(section_index) {}

core::Expected<std::shared_ptr<const ClassifierTerm>> ClassifierTerm::Load(
    const std::string& model_file, const std::string& label, Mode mode,
    const std::string& section) {
  auto loaded = learn::LoadClassifier(model_file);
  if (!loaded.ok()) return core::Status::Error(loaded.message());
  auto classifier = std::make_shared<const learn::MotionClassifier>(std::move(loaded.value()));
  if (!classifier->trained()) {
    return core::Status::Error(model_file + ": the classifier is not trained");
  }
  const int label_index = classifier->config().LabelIndex(label);
  if (label_index < 0) {
    std::string known;
    for (const std::string& l : classifier->labels()) known += (known.empty() ? "" : ", ") + l;
    return core::Status::Error(model_file + " has no class \"" + label + "\" (it knows " + known +
                               ")");
  }
  int section_index = -1;
  if (!section.empty()) {
    const auto& sections = classifier->config().sections;
    for (size_t i = 0; i < sections.size(); ++i) {
      if (sections[i].name == section) section_index = static_cast<int>(i);
    }
    if (section_index < 0) {
      return core::Status::Error(model_file + " has no section \"" + section + "\"");
    }
  }
  return std::make_shared<const ClassifierTerm>(std::move(classifier), label, mode, section,
                                                label_index, section_index);
}

core::Status ClassifierTerm::Validate(const core::Skeleton& skeleton) const {
  for (const learn::Section& s : classifier_->config().sections) {
    for (int d : s.dofs) {
      if (d < 0 || d >= skeleton.DofCount()) {
        return core::Status::Error("the classifier's section \"" + s.name + "\" reads DOF " +
                                   std::to_string(d) + ", but the character has " +
                                   std::to_string(skeleton.DofCount()) + " DOFs");
      }
    }
  }
  return core::Status::Ok();
}

double ClassifierTerm::ClassProbability(const evolve::Candidate& candidate) const {
  auto c = classifier_->Classify(*candidate.motion);
  if (!c.ok()) return 0.0;
  const std::vector<double>& p =
      section_index_ < 0 ? c->probabilities
                         : c->sections[static_cast<size_t>(section_index_)].probabilities;
  return static_cast<size_t>(label_index_) < p.size() ? p[static_cast<size_t>(label_index_)] : 0.0;
}

}  // namespace kinevo::app
