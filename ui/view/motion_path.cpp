#include "ui/view/motion_path.h"

#include <algorithm>
#include <cmath>

#include "ui/pose/pose_pipeline.h"

namespace kinevo::ui {
namespace {

// Half-sizes in metres: a frame's cross, and a key's dot.
constexpr float kFrameTick = 0.008f;
constexpr float kKeyDot = 0.014f;
// Alpha at the far ends of the window (1 next to the playhead).
constexpr float kEndAlpha = 0.3f;

}  // namespace

void MotionPathCache::Clear() {
  valid_ = false;
  points_.clear();
  keyed_.clear();
}

bool MotionPathCache::Update(const core::Project& project, const MotionPathKey& key) {
  if (valid_ && key == key_) return false;
  valid_ = true;
  key_ = key;
  ++computations_;
  points_.clear();
  keyed_.clear();
  const auto& chars = project.scene.characters;
  const Selection& sel = key.joint;
  if (sel.character < 0 || sel.character >= static_cast<int>(chars.size())) return true;
  const core::Character& ch = chars[sel.character];
  const core::Skeleton& sk = ch.skeleton;
  if (sel.joint < 0 || sel.joint >= sk.JointCount() || ch.node < 0) return true;
  const ViewRange& r = key.range;
  if (!(r.frame_rate > 0.0f) || !(r.end >= r.start)) return true;
  const double span = static_cast<double>(r.end - r.start) * r.frame_rate;
  const int frames = static_cast<int>(std::min<double>(std::llround(span) + 1.0, kMaxPathFrames));
  const core::Clip* clip = key.clip >= 0 && key.clip < static_cast<int>(project.clips.size())
                               ? &project.clips[key.clip]
                               : nullptr;
  const PoseSource source = SourceFor(project, clip, sel.character);
  const glm::mat4 base = project.scene.WorldMatrices()[ch.node];
  std::vector<float> pose;
  std::vector<glm::mat4> global(sk.JointCount());
  points_.reserve(frames);
  for (int f = 0; f < frames; ++f) {
    const float t = std::min(r.start + static_cast<float>(f) / r.frame_rate, r.end);
    EvaluateSource(sk, source, t, pose);
    sk.Forward(pose, global);
    points_.emplace_back(base * global[sel.joint][3]);
  }
  // The keys that shape this path: those of the joint and of every joint
  // above it (a hand's path bends at a shoulder key too). Blender marks only
  // the bone's own keys; a joint without DOFs (a toe tip) would show none.
  std::vector<std::string> dofs;
  for (int j = sel.joint; j >= 0; j = sk.joint(j).parent) {
    const core::Joint& joint = sk.joint(j);
    for (int d : joint.translation_dof) {
      if (d >= 0) dofs.push_back(sk.dof(d).name);
    }
    for (int d : joint.rotation_dof) {
      if (d >= 0) dofs.push_back(sk.dof(d).name);
    }
  }
  keyed_.assign(frames, 0);
  if (!dofs.empty()) {
    for (float t : SourceKeyTimes(source, dofs)) {
      const long f = std::lround((t - r.start) * r.frame_rate);
      if (f >= 0 && f < frames) keyed_[f] = 1;
    }
  }
  return true;
}

void MotionPathCache::AppendTo(const MotionPathOptions& options, float time,
                               ViewportOverlays* overlays) const {
  if (!options.enabled || points_.empty()) return;
  const int n = static_cast<int>(points_.size());
  const ViewRange& r = key_.range;
  const float now = (time - r.start) * r.frame_rate;  // the playhead in frames
  int first = 0, last = n - 1;
  if (!options.whole_range) {
    first = std::max(0, static_cast<int>(std::floor(now)) - options.before);
    last = std::min(n - 1, static_cast<int>(std::ceil(now)) + options.after);
  }
  if (last < first) return;
  MotionPath path;
  const int count = last - first + 1;
  path.points.assign(points_.begin() + first, points_.begin() + last + 1);
  path.colors.reserve(count);
  const float reach_past = std::max(now - static_cast<float>(first), 1.0f);
  const float reach_future = std::max(static_cast<float>(last) - now, 1.0f);
  for (int f = first; f <= last; ++f) {
    const bool past = static_cast<float>(f) <= now;
    const float distance = std::abs(static_cast<float>(f) - now);
    const float u = std::min(distance / (past ? reach_past : reach_future), 1.0f);
    const glm::vec3 rgb = past ? options.past_color : options.future_color;
    path.colors.emplace_back(rgb, 1.0f - (1.0f - kEndAlpha) * u);
  }
  if (options.frame_ticks) {
    path.ticks.assign(count, kFrameTick);
    for (int f = first; f <= last; ++f) {
      if (keyed_[f]) path.dots.push_back(f - first);
    }
    path.dot_radius = kKeyDot;
  }
  overlays->paths.push_back(std::move(path));
}

}  // namespace kinevo::ui
