#include "ui/camera_framing.h"

#include <algorithm>
#include <limits>

#include "core/clip/clip.h"
#include "core/timeline/timeline.h"

namespace kinevo::ui {
namespace {

// The largest radius drawn around a joint (the selected joint's sphere).
constexpr float kJointPad = 0.06f;

void Grow(glm::vec3 p, float pad, glm::vec3* lo, glm::vec3* hi) {
  *lo = glm::min(*lo, p - glm::vec3(pad));
  *hi = glm::max(*hi, p + glm::vec3(pad));
}

}  // namespace

void SceneBounds(const core::Project& project, int clip, float t0, float t1, int samples,
                 glm::vec3* lo, glm::vec3* hi) {
  *lo = glm::vec3(std::numeric_limits<float>::max());
  *hi = glm::vec3(-std::numeric_limits<float>::max());
  const core::Scene& scene = project.scene;
  const std::vector<glm::mat4> world = scene.WorldMatrices();
  const core::Clip* current =
      clip >= 0 && clip < static_cast<int>(project.clips.size()) ? &project.clips[clip] : nullptr;
  samples = std::max(samples, 2);
  for (const core::Character& ch : scene.characters) {
    if (ch.node < 0 || !scene.nodes[ch.node].visible) continue;
    const core::Skeleton& sk = ch.skeleton;
    const bool plays_clip = current != nullptr && current->character == ch.name;
    const std::vector<int> map =
        plays_clip ? core::ResolveDofChannels(*current, sk) : std::vector<int>{};
    std::vector<float> q;
    std::vector<glm::mat4> global(sk.JointCount());
    for (int i = 0; i < samples; ++i) {
      const float t = t0 + (t1 - t0) * static_cast<float>(i) / static_cast<float>(samples - 1);
      q = sk.DefaultPose();
      if (plays_clip) {
        core::SamplePose(*current, map, sk, t, q);
      } else {
        core::EvaluateTimeline(project.timeline, project.clips, ch.name, sk, t, q);
      }
      sk.Forward(q, global);
      for (const glm::mat4& g : global) Grow(glm::vec3(world[ch.node] * g[3]), kJointPad, lo, hi);
    }
  }
  for (const core::Prop& prop : scene.props) {
    if (prop.node < 0 || !scene.nodes[prop.node].visible) continue;
    const glm::mat4& m = world[prop.node];
    if (prop.kind == core::PropKind::kTarget) {
      Grow(glm::vec3(m[3]), std::max(prop.size.x, 0.02f), lo, hi);
      continue;
    }
    const glm::vec3 half = 0.5f * prop.size;
    for (int c = 0; c < 8; ++c) {
      const glm::vec3 corner((c & 1) ? half.x : -half.x, (c & 2) ? half.y : -half.y,
                             (c & 4) ? half.z : -half.z);
      Grow(glm::vec3(m * glm::vec4(corner, 1.0f)), 0.0f, lo, hi);
    }
  }
}

OrbitCamera FrameBox(glm::vec3 lo, glm::vec3 hi, float aspect, const OrbitCamera& base,
                     float min_size) {
  if (lo.x > hi.x || lo.y > hi.y || lo.z > hi.z) return base;
  const glm::vec3 center = 0.5f * (lo + hi);
  const glm::vec3 half = glm::max(0.5f * (hi - lo), glm::vec3(0.5f * min_size));
  return FrameBounds(center - half, center + half, aspect, base);
}

}  // namespace kinevo::ui
