#include "core/crowd/crowd_animation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "core/base/thread_pool.h"
#include "core/direct/gait_fit.h"
#include "core/runtime/local_to_model_job.h"
#include "core/runtime/sampling_job.h"

namespace kinevo::core::crowd {
namespace {

constexpr int kChunk = 128;  // agents per parallel chunk (fixed: results do not depend on it)
constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

float WrapAngle(float a) {
  a = std::fmod(a + std::numbers::pi_v<float>, kTwoPi);
  if (a < 0.0f) a += kTwoPi;
  return a - std::numbers::pi_v<float>;
}

}  // namespace

Expected<CrowdBody> CrowdBody::Build(const Skeleton& skeleton, const Clip& walk,
                                     std::string_view character) {
  auto joints = direct::BipedJoints::Find(skeleton, character);
  if (!joints.ok()) return joints.status();
  auto cycle = direct::AnalyseGait(skeleton, *joints, walk);
  if (!cycle.ok()) return cycle.status();
  CrowdBody body;
  body.period_ = cycle->period;
  body.stride_ = cycle->advance;
  body.source_yaw_ = std::atan2(cycle->heading.x, cycle->heading.y);

  // The cycle as a looping clip, one linear key per sample, walking on the
  // spot: the agents' positions carry the travel.
  Clip clip;
  clip.name = walk.name + " (crowd cycle)";
  clip.character = walk.character;
  clip.duration = cycle->period;
  clip.frame_rate = static_cast<float>(cycle->frames) / cycle->period;
  clip.loop = true;
  const int dofs = cycle->dof_count;
  for (int d = 0; d < dofs; ++d) {
    Channel& channel = clip.GetOrAddChannel(skeleton.dof(d).name);
    const bool horizontal = d == joints->root_translation[0] || d == joints->root_translation[2];
    for (int k = 0; k <= cycle->frames; ++k) {
      const float value = horizontal
                              ? 0.0f
                              : cycle->pose[static_cast<size_t>(k) * static_cast<size_t>(dofs) +
                                            static_cast<size_t>(d)];
      channel.curve.InsertKey(
          MakeKey(static_cast<float>(k) / clip.frame_rate, value, Interpolation::kLinear));
    }
  }
  auto runtime_skeleton = RuntimeSkeletonBuilder::Build(skeleton);
  if (!runtime_skeleton.ok()) return runtime_skeleton.status();
  auto runtime_clip = RuntimeClipBuilder::Build(clip, skeleton);
  if (!runtime_clip.ok()) return runtime_clip.status();
  body.skeleton_ = std::move(*runtime_skeleton);
  body.clip_ = std::move(*runtime_clip);
  return body;
}

void CrowdAnimation::Reset(const AgentState& agents) {
  const size_t n = agents.position.size();
  phase_.resize(n);
  yaw_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    // The golden ratio spreads consecutive agents' phases evenly.
    phase_[i] = std::fmod(static_cast<float>(i) * 0.618034f, 1.0f);
    const glm::vec2 v = agents.velocity[i];
    yaw_[i] = glm::dot(v, v) > 1e-8f ? std::atan2(v.x, v.y) : 0.0f;
  }
}

void CrowdAnimation::Advance(const AgentState& agents, float dt) {
  if (phase_.size() != agents.position.size()) Reset(agents);
  const float stride = std::max(body_->stride(), 1e-3f);
  const float max_turn = kTurnRate * dt;
  for (size_t i = 0; i < phase_.size(); ++i) {
    const glm::vec2 v = agents.velocity[i];
    const float speed = std::sqrt(glm::dot(v, v));
    float phase = phase_[i] + speed * dt / stride;
    phase_[i] = phase - std::floor(phase);
    if (speed > 0.05f) {
      const float turn = WrapAngle(std::atan2(v.x, v.y) - yaw_[i]);
      yaw_[i] = WrapAngle(yaw_[i] + std::clamp(turn, -max_turn, max_turn));
    }
  }
}

void CrowdAnimation::PoseRange(const AgentState& agents, int begin, int end, int worker,
                               glm::vec3* out) {
  const RuntimeSkeleton& skeleton = body_->skeleton();
  std::vector<SoaTransform>& locals = locals_[static_cast<size_t>(worker)];
  std::vector<glm::mat4>& models = models_[static_cast<size_t>(worker)];
  const int joints = skeleton.JointCount();
  for (int i = begin; i < end; ++i) {
    const size_t ui = static_cast<size_t>(i);
    SamplingJob sample{&body_->clip(), nullptr, phase_[ui] * body_->clip().duration(), locals};
    sample.Run();
    LocalToModelJob fk{&skeleton, locals, nullptr, models};
    fk.Run();
    const float yaw = yaw_[ui] - body_->source_yaw();
    const float c = std::cos(yaw), s = std::sin(yaw);
    const glm::vec2 p = agents.position[ui];
    glm::vec3* o = out + ui * static_cast<size_t>(joints);
    for (int j = 0; j < joints; ++j) {
      const glm::vec4& t = models[static_cast<size_t>(j)][3];
      // Rotation about +Y by yaw, then the agent's place on the ground.
      o[j] = glm::vec3(p.x + c * t.x + s * t.z, t.y, p.y - s * t.x + c * t.z);
    }
  }
}

void CrowdAnimation::Pose(const AgentState& agents, std::vector<glm::vec3>* out, ThreadPool* pool) {
  if (phase_.size() != agents.position.size()) Reset(agents);
  const int n = static_cast<int>(phase_.size());
  const int joints = body_->JointCount();
  out->resize(static_cast<size_t>(n) * static_cast<size_t>(joints));
  const int workers = pool != nullptr ? pool->ThreadCount() : 1;
  if (static_cast<int>(locals_.size()) < workers) {
    locals_.resize(static_cast<size_t>(workers));
    models_.resize(static_cast<size_t>(workers));
  }
  for (int w = 0; w < workers; ++w) {
    locals_[static_cast<size_t>(w)].resize(static_cast<size_t>(body_->skeleton().GroupCount()));
    models_[static_cast<size_t>(w)].resize(static_cast<size_t>(joints));
  }
  const int chunks = (n + kChunk - 1) / kChunk;
  if (pool == nullptr || workers == 1 || chunks <= 1) {
    PoseRange(agents, 0, n, 0, out->data());
    return;
  }
  pool->ParallelFor(chunks, [&](int c, int worker) {
    PoseRange(agents, c * kChunk, std::min(n, (c + 1) * kChunk), worker, out->data());
  });
}

}  // namespace kinevo::core::crowd
