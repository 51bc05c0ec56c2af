// Transform: TRS matrices, composition and inversion.
#include "core/math/transform.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

constexpr float kHalfPi = 1.57079632679f;

void ExpectVecNear(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

Transform RandomTransform(std::mt19937& rng, bool uniform_scale) {
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_real_distribution<float> s(0.5f, 2.0f);
  Transform t;
  t.translation = {u(rng) * 3, u(rng) * 3, u(rng) * 3};
  t.rotation = glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)));
  const float k = s(rng);
  t.scale = uniform_scale ? glm::vec3(k) : glm::vec3(k, s(rng), s(rng));
  return t;
}

TEST(Transform, IdentityLeavesPointsAlone) {
  const Transform t = Transform::Identity();
  ExpectVecNear(t.TransformPoint({1, -2, 3}), {1, -2, 3}, 0.0f);
  const glm::mat4 m = t.ToMatrix();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_EQ(m[c][r], c == r ? 1.0f : 0.0f);
}

TEST(Transform, AppliesScaleThenRotationThenTranslation) {
  Transform t;
  t.translation = {1, 2, 3};
  t.rotation = glm::angleAxis(kHalfPi, glm::vec3(0, 0, 1));
  t.scale = glm::vec3(2.0f);
  // (1,0,0) -> scale (2,0,0) -> Rz(90) (0,2,0) -> + (1,2,3).
  ExpectVecNear(t.TransformPoint({1, 0, 0}), {1, 4, 3}, 1e-6f);
  // (0,0,1) -> (0,0,2) -> (0,0,2) -> (1,2,5).
  ExpectVecNear(t.TransformPoint({0, 0, 1}), {1, 2, 5}, 1e-6f);
  const glm::mat4 m = t.ToMatrix();
  ExpectVecNear(glm::vec3(m * glm::vec4(1, 0, 0, 1)), {1, 4, 3}, 1e-6f);
  EXPECT_FLOAT_EQ(m[0][3], 0.0f);
  EXPECT_FLOAT_EQ(m[3][3], 1.0f);
  ExpectVecNear(glm::vec3(m[3]), {1, 2, 3}, 0.0f);
}

TEST(Transform, MatrixAgreesWithTransformPointForNonUniformScale) {
  std::mt19937 rng(3);
  for (int n = 0; n < 100; ++n) {
    const Transform t = RandomTransform(rng, false);
    const glm::vec3 p(0.3f, -1.2f, 2.0f);
    ExpectVecNear(glm::vec3(t.ToMatrix() * glm::vec4(p, 1.0f)), t.TransformPoint(p), 1e-5f);
  }
}

TEST(Compose, EqualsApplyingChildThenParent) {
  std::mt19937 rng(5);
  for (int n = 0; n < 100; ++n) {
    const Transform parent = RandomTransform(rng, true);
    const Transform child = RandomTransform(rng, false);
    const Transform both = Compose(parent, child);
    const glm::vec3 p(0.7f, 0.1f, -0.4f);
    ExpectVecNear(both.TransformPoint(p), parent.TransformPoint(child.TransformPoint(p)), 1e-4f);
    const glm::mat4 product = parent.ToMatrix() * child.ToMatrix();
    const glm::mat4 composed = both.ToMatrix();
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(composed[c][r], product[c][r], 1e-4f);
  }
}

TEST(Inverse, UndoesTheTransform) {
  std::mt19937 rng(9);
  for (int n = 0; n < 100; ++n) {
    const Transform t = RandomTransform(rng, true);
    const Transform inv = Inverse(t);
    const glm::vec3 p(-2.0f, 0.5f, 1.5f);
    ExpectVecNear(inv.TransformPoint(t.TransformPoint(p)), p, 1e-4f);
    ExpectVecNear(t.TransformPoint(inv.TransformPoint(p)), p, 1e-4f);
    const Transform id = Compose(t, inv);
    ExpectVecNear(id.translation, glm::vec3(0.0f), 1e-5f);
    ExpectVecNear(id.scale, glm::vec3(1.0f), 1e-6f);
    EXPECT_NEAR(std::abs(id.rotation.w), 1.0f, 1e-6f);
  }
  // Closed form: T(1,2,3) Rz(90) S(2) inverts to S(1/2) Rz(-90) T(-1,-2,-3).
  Transform t;
  t.translation = {1, 2, 3};
  t.rotation = glm::angleAxis(kHalfPi, glm::vec3(0, 0, 1));
  t.scale = glm::vec3(2.0f);
  const Transform inv = Inverse(t);
  ExpectVecNear(inv.scale, glm::vec3(0.5f), 1e-7f);
  // -(1/2) Rz(-90) (1,2,3) = -(1/2) (2,-1,3) = (-1, 0.5, -1.5).
  ExpectVecNear(inv.translation, {-1.0f, 0.5f, -1.5f}, 1e-6f);
}

}  // namespace
}  // namespace kinevo::core
