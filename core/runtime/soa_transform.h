// Local joint transforms four joints at a time, structure of arrays (SoA):
// lane i of every member belongs to joint 4 * group + i. This is what
// SamplingJob writes and LocalToModelJob reads, so both process four joints
// per instruction without shuffling.
#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

namespace kinevo::core {

struct alignas(16) SoaTransform {
  // Unit rotation quaternion of each lane's joint relative to its parent,
  // rest rotation and DOF rotations already composed.
  float qx[4], qy[4], qz[4], qw[4];
  // Translation from the parent (metres), rest offset and DOFs already added.
  float tx[4], ty[4], tz[4];
};

// The number of SoaTransform groups that hold `joints` joints.
constexpr int SoaGroupCount(int joints) {
  return (joints + 3) / 4;
}

// Writes joint `lane` (0..3) of group g; reads its rotation back.
inline void SetLane(SoaTransform& g, int lane, const glm::quat& q, const glm::vec3& t) {
  g.qx[lane] = q.x;
  g.qy[lane] = q.y;
  g.qz[lane] = q.z;
  g.qw[lane] = q.w;
  g.tx[lane] = t.x;
  g.ty[lane] = t.y;
  g.tz[lane] = t.z;
}
inline glm::quat LaneQuat(const SoaTransform& g, int lane) {
  return glm::quat(g.qw[lane], g.qx[lane], g.qy[lane], g.qz[lane]);
}

}  // namespace kinevo::core
