// Crowd agents as characters: one gait cycle, fitted once from a walk clip
// (core/direct's AnalyseGait), baked into one shared runtime clip that
// walks on the spot; each agent has only its own phase and heading. The
// phase advances by the agent's speed over the cycle's stride (so the feet
// keep pace with the ground) and the heading turns toward the agent's
// velocity; posing is the runtime path's SamplingJob + LocalToModelJob
// (core/runtime), then the agent's placement on the ground.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/crowd/boids.h"
#include "core/runtime/runtime_clip.h"
#include "core/runtime/runtime_skeleton.h"
#include "core/runtime/soa_transform.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {
class ThreadPool;
}

namespace kinevo::core::crowd {

// The shared body every agent plays: read-only after Build.
class CrowdBody {
 public:
  // Fits the gait cycle of `walk` (a clip of `skeleton`'s character, named
  // `character` in messages) and bakes it on the spot: the root's horizontal
  // translation removed, facing +Z. Fails with AnalyseGait's or the runtime
  // builders' message.
  static Expected<CrowdBody> Build(const Skeleton& skeleton, const Clip& walk,
                                   std::string_view character);

  float period() const { return period_; }  // seconds per cycle (two steps)
  float stride() const { return stride_; }  // metres walked per cycle
  int JointCount() const { return skeleton_.JointCount(); }
  const RuntimeSkeleton& skeleton() const { return skeleton_; }
  const RuntimeClip& clip() const { return clip_; }
  // The cycle's own heading about +Y (0 faces +Z), which posing turns away.
  float source_yaw() const { return source_yaw_; }
  // Parent of each joint (-1 for the root), for drawing limbs.
  std::span<const int16_t> Parents() const { return skeleton_.Parents(); }

 private:
  RuntimeSkeleton skeleton_;
  RuntimeClip clip_;
  float period_ = 1.0f, stride_ = 1.0f;
  float source_yaw_ = 0.0f;  // the cycle's heading about +Y, removed by the bake
};

// Per agent: where it is in its cycle and which way it faces.
class CrowdAnimation {
 public:
  // The most an agent's heading turns per second (rad/s): a walker turns
  // over a step or two, and a standing agent's jitter does not spin it.
  static constexpr float kTurnRate = 4.0f;

  explicit CrowdAnimation(const CrowdBody* body) : body_(body) {}

  // Matches the flock's size: new agents start at a phase from their index
  // (so neighbours are not in step) and face their velocity.
  void Reset(const AgentState& agents);
  // Advances every agent by dt: phase += speed * dt / stride, heading
  // toward the velocity (when faster than 5 cm/s).
  void Advance(const AgentState& agents, float dt);
  // World-space joint positions of agents [0, count), count * JointCount()
  // entries (agent-major) into `out`, resized. Parallel over fixed chunks
  // of agents with a pool; the same result on any thread count.
  void Pose(const AgentState& agents, std::vector<glm::vec3>* out, ThreadPool* pool = nullptr);

  std::span<const float> phases() const { return phase_; }
  std::span<const float> yaws() const { return yaw_; }
  const CrowdBody& body() const { return *body_; }

 private:
  void PoseRange(const AgentState& agents, int begin, int end, int worker, glm::vec3* out);
  const CrowdBody* body_;
  std::vector<float> phase_;  // [0, 1)
  std::vector<float> yaw_;    // radians about +Y; 0 faces +Z
  // Per worker: SoA locals and model matrices of one pose.
  std::vector<std::vector<SoaTransform>> locals_;
  std::vector<std::vector<glm::mat4>> models_;
};

}  // namespace kinevo::core::crowd
