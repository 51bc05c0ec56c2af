#include "ui/learn/label_track.h"

#include "session/learning/classifier_setup.h"
#include "session/learning/project_training.h"

namespace kinevo::ui {

void LabelTrack::Update(const core::Project& project, int clip, uint64_t revision) {
  const auto it = project.extensions.find(std::string(session::kClassifierExtension));
  const std::string text = it == project.extensions.end() ? std::string() : it->second;
  if (clip == clip_ && revision == revision_ && text == classifier_text_) return;
  clip_ = clip;
  revision_ = revision;
  classifier_text_ = text;
  segments_.clear();
  status_.clear();
  ++computations_;
  if (clip < 0 || clip >= static_cast<int>(project.clips.size())) {
    status_ = "no clip (pick one to see its labels)";
    return;
  }
  auto model = session::ProjectClassifier(project, "the project");
  if (!model.ok()) {
    status_ = model.message();
    return;
  }
  if (!model->has_value() || !(*model)->trained()) {
    status_ = "no trained classifier in the project (Learn > Classifier...)";
    return;
  }
  const learn::MotionClassifier& classifier = **model;
  const core::Clip& c = project.clips[static_cast<size_t>(clip)];
  const core::Skeleton* skeleton = project.SkeletonFor(c);
  if (skeleton == nullptr) {
    status_ = "clip " + c.name + ": its character is not in the scene";
    return;
  }
  // The classifier's character in this project (a capture imported onto the
  // humanoid), else the bundled one it names.
  auto target = session::ProjectTarget(project, "the project", classifier.config().character);
  if (!target.ok()) target = session::BundledTarget(classifier);
  if (!target.ok()) {
    status_ = target.message();
    return;
  }
  auto baked = session::MotionOnTarget(c, *skeleton, *target);
  if (!baked.ok()) {
    status_ = baked.message();
    return;
  }
  auto segmented = learn::SegmentMotion(classifier, *baked);
  if (!segmented.ok()) {
    status_ = "clip " + c.name + ": " + segmented.message();
    return;
  }
  segments_ = std::move(segmented->segments);
}

}  // namespace kinevo::ui
