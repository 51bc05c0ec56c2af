#include "core/runtime/local_to_model_job.h"

#include <vector>

#include "core/runtime/simd.h"

namespace kinevo::core {

namespace {

using simd::Broadcast;
using simd::F4;
using simd::Load;
using simd::Store;

// One pose: four joints' quaternions to matrices at a time, transposed to
// columns, then each joint times its parent.
void RunOnePose(const RuntimeSkeleton& skeleton, const SoaTransform* input,
                const JointSubset* subset, float* out) {
  const int joints = skeleton.JointCount();
  const int groups = skeleton.GroupCount();
  const int16_t* parents = skeleton.Parents().data();
  const uint8_t* lanes_of = subset != nullptr ? subset->GroupLanes().data() : nullptr;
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
}

// Four poses, lane k = frame k: joint by joint (parents first), the local
// matrix from four frames' quaternions, then the parent's product row by
// row, kept in `model` (12 rows per joint: column c, row r at 3 c + r);
// then each joint's four matrices are transposed out.
void RunFourPoses(const RuntimeSkeleton& skeleton, const SoaTransform* input,
                  std::span<const int> order, F4* model, float* out) {
  const size_t joints = static_cast<size_t>(skeleton.JointCount());
  const size_t groups = static_cast<size_t>(skeleton.GroupCount());
  const int16_t* parents = skeleton.Parents().data();
  const F4 one = simd::Splat(1.0f);
  const F4 two = simd::Splat(2.0f);
  const F4 zero = simd::Zero();
  for (const int j : order) {
    const size_t g = static_cast<size_t>(j / 4);
    const int lane = j % 4;
    alignas(16) float c[7][4];
    for (int k = 0; k < 4; ++k) {
      const SoaTransform& l = input[static_cast<size_t>(k) * groups + g];
      c[0][k] = l.qx[lane], c[1][k] = l.qy[lane], c[2][k] = l.qz[lane], c[3][k] = l.qw[lane];
      c[4][k] = l.tx[lane], c[5][k] = l.ty[lane], c[6][k] = l.tz[lane];
    }
    const F4 x = Load(c[0]), y = Load(c[1]), z = Load(c[2]), w = Load(c[3]);
    // As RunOnePose: glm::mat3_cast.
    const F4 xx = x * x, yy = y * y, zz = z * z;
    const F4 xz = x * z, xy = x * y, yz = y * z;
    const F4 wx = w * x, wy = w * y, wz = w * z;
    const F4 r[4][3] = {{one - two * (yy + zz), two * (xy + wz), two * (xz - wy)},
                        {two * (xy - wz), one - two * (xx + zz), two * (yz + wx)},
                        {two * (xz + wy), two * (yz - wx), one - two * (xx + yy)},
                        {Load(c[4]), Load(c[5]), Load(c[6])}};
    F4* m = model + 12 * static_cast<size_t>(j);
    const int parent = parents[j];
    if (parent < 0) {
      for (int col = 0; col < 4; ++col) {
        for (int row = 0; row < 3; ++row) m[3 * col + row] = r[col][row];
      }
    } else {
      const F4* p = model + 12 * static_cast<size_t>(parent);
      for (int col = 0; col < 3; ++col) {
        for (int row = 0; row < 3; ++row) {
          m[3 * col + row] = p[row] * r[col][0] + p[3 + row] * r[col][1] + p[6 + row] * r[col][2];
        }
      }
      for (int row = 0; row < 3; ++row) {
        m[9 + row] = p[row] * r[3][0] + p[3 + row] * r[3][1] + p[6 + row] * r[3][2] + p[9 + row];
      }
    }
    for (int col = 0; col < 4; ++col) {
      F4 a = m[3 * col], b = m[3 * col + 1], cc = m[3 * col + 2], d = col == 3 ? one : zero;
      simd::Transpose(a, b, cc, d);
      const F4 frame_column[4] = {a, b, cc, d};
      for (size_t k = 0; k < 4; ++k) {
        Store(out + 16 * (k * joints + static_cast<size_t>(j)) + 4 * static_cast<size_t>(col),
              frame_column[k]);
      }
    }
  }
}

}  // namespace

bool LocalToModelJob::Validate() const {
  if (skeleton == nullptr || skeleton->JointCount() == 0 || frames < 1) return false;
  const size_t n = static_cast<size_t>(frames);
  if (input.size() / n < static_cast<size_t>(skeleton->GroupCount())) return false;
  if (output.size() / n < static_cast<size_t>(skeleton->JointCount())) return false;
  if (subset != nullptr && subset->JointCountOfSkeleton() != skeleton->JointCount()) return false;
  return true;
}

bool LocalToModelJob::Run() const {
  if (!Validate()) return false;
  const size_t joints = static_cast<size_t>(skeleton->JointCount());
  const size_t groups = static_cast<size_t>(skeleton->GroupCount());
  float* out = &output[0][0][0];
  int f = 0;
  if (frames >= 4) {
    std::vector<int> all;
    std::span<const int> order;
    if (subset != nullptr) {
      order = subset->joints();
    } else {
      all.resize(joints);
      for (size_t j = 0; j < joints; ++j) all[j] = static_cast<int>(j);
      order = all;
    }
    std::vector<F4> model(12 * joints);
    for (; f + 4 <= frames; f += 4) {
      RunFourPoses(*skeleton, input.data() + static_cast<size_t>(f) * groups, order, model.data(),
                   out + 16 * static_cast<size_t>(f) * joints);
    }
  }
  for (; f < frames; ++f) {
    RunOnePose(*skeleton, input.data() + static_cast<size_t>(f) * groups, subset,
               out + 16 * static_cast<size_t>(f) * joints);
  }
  return true;
}

}  // namespace kinevo::core
