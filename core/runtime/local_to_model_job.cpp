#include "core/runtime/local_to_model_job.h"

#include "core/runtime/simd.h"

namespace kinevo::core {

bool LocalToModelJob::Validate() const {
  if (skeleton == nullptr || skeleton->JointCount() == 0) return false;
  if (input.size() < static_cast<size_t>(skeleton->GroupCount())) return false;
  if (output.size() < static_cast<size_t>(skeleton->JointCount())) return false;
  if (subset != nullptr && subset->JointCountOfSkeleton() != skeleton->JointCount()) return false;
  return true;
}

bool LocalToModelJob::Run() const {
  if (!Validate()) return false;
  using simd::Broadcast;
  using simd::F4;
  using simd::Load;
  using simd::Store;
  const int joints = skeleton->JointCount();
  const int groups = skeleton->GroupCount();
  const int16_t* parents = skeleton->Parents().data();
  const uint8_t* lanes_of = subset != nullptr ? subset->GroupLanes().data() : nullptr;
  float* out = &output[0][0][0];
  const F4 one = simd::Splat(1.0f);
  const F4 two = simd::Splat(2.0f);
  for (int g = 0; g < groups; ++g) {
    const int lanes_in_group = joints - 4 * g < 4 ? joints - 4 * g : 4;
    unsigned lanes = lanes_of != nullptr ? lanes_of[g] : (1u << lanes_in_group) - 1u;
    if (lanes == 0) continue;
    const SoaTransform& l = input[static_cast<size_t>(g)];
    const F4 x = Load(l.qx), y = Load(l.qy), z = Load(l.qz), w = Load(l.qw);
    // glm::mat3_cast, four joints at once (column c, row r = m[c][r]).
    const F4 xx = x * x, yy = y * y, zz = z * z;
    const F4 xz = x * z, xy = x * y, yz = y * z;
    const F4 wx = w * x, wy = w * y, wz = w * z;
    F4 c0[4] = {one - two * (yy + zz), two * (xy + wz), two * (xz - wy), simd::Zero()};
    F4 c1[4] = {two * (xy - wz), one - two * (xx + zz), two * (yz + wx), simd::Zero()};
    F4 c2[4] = {two * (xz + wy), two * (yz - wx), one - two * (xx + yy), simd::Zero()};
    F4 c3[4] = {Load(l.tx), Load(l.ty), Load(l.tz), one};
    // From "component c of the four joints" to "column of joint i".
    simd::Transpose(c0[0], c0[1], c0[2], c0[3]);
    simd::Transpose(c1[0], c1[1], c1[2], c1[3]);
    simd::Transpose(c2[0], c2[1], c2[2], c2[3]);
    simd::Transpose(c3[0], c3[1], c3[2], c3[3]);
    for (int lane = 0; lane < lanes_in_group; ++lane) {
      if ((lanes & (1u << lane)) == 0) continue;
      const int j = 4 * g + lane;
      float* m = out + 16 * static_cast<size_t>(j);
      const int parent = parents[j];
      if (parent < 0) {
        Store(m, c0[lane]);
        Store(m + 4, c1[lane]);
        Store(m + 8, c2[lane]);
        Store(m + 12, c3[lane]);
        continue;
      }
      // Affine product as Skeleton::Forward: the parent's axes (w = 0) times
      // the local rotation, its origin (w = 1) plus its axes times the offset.
      const float* pm = out + 16 * static_cast<size_t>(parent);
      const F4 p0 = Load(pm), p1 = Load(pm + 4), p2 = Load(pm + 8), p3 = Load(pm + 12);
      const F4 r0 = c0[lane], r1 = c1[lane], r2 = c2[lane], t = c3[lane];
      Store(m, p0 * Broadcast<0>(r0) + p1 * Broadcast<1>(r0) + p2 * Broadcast<2>(r0));
      Store(m + 4, p0 * Broadcast<0>(r1) + p1 * Broadcast<1>(r1) + p2 * Broadcast<2>(r1));
      Store(m + 8, p0 * Broadcast<0>(r2) + p1 * Broadcast<1>(r2) + p2 * Broadcast<2>(r2));
      Store(m + 12, p0 * Broadcast<0>(t) + p1 * Broadcast<1>(t) + p2 * Broadcast<2>(t) + p3);
    }
  }
  return true;
}

}  // namespace kinevo::core
