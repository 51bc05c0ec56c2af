// Collision between two characters' bodies, as paper 002 tests it: only when
// their roots are closer than d_max (about half the height) are the joints
// looked at; then each of one character's limb segments is tested against
// the other's. A limb is a capsule: the segment from a joint to its parent,
// thickened by a radius (the trunk, from the root to the head, thicker than
// the arms and legs), so "touching" means two capsules overlap.
#pragma once

#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/skeleton/skeleton.h"

namespace kinevo::core::direct {

// Which segments of a skeleton are limbs, and how thick: built once per
// skeleton.
struct BodyShape {
  std::vector<int> child;      // segment k goes from parent_of[k] to child[k]
  std::vector<int> parent_of;  // the child's parent joint
  std::vector<float> radius;
  int root = 0;

  // Every joint with a parent at least 2 cm away becomes a segment; those on
  // the chain from the root to `head` (the highest joint at rest when head
  // < 0) get `trunk_radius`, the rest `limb_radius`.
  static BodyShape For(const Skeleton& skeleton, float limb_radius = 0.045f,
                       float trunk_radius = 0.12f, int head = -1);
};

// A body at one instant: world positions of every joint.
struct BodyPose {
  std::vector<glm::vec3> joints;
};

// The distance between segments [p0, p1] and [q0, q1].
float SegmentDistance(glm::vec3 p0, glm::vec3 p1, glm::vec3 q0, glm::vec3 q1);

struct ContactTest {
  bool roots_close = false;  // the roots' ground distance < d_max
  bool touching = false;     // some capsule pair overlaps (only tested when roots_close)
  // The smallest surface gap over the capsule pairs (metres, < 0 when they
  // overlap); +inf when the joints were not tested.
  float gap = 0.0f;
};

// The paper's two-stage test with d_max given (half the taller character's
// height in the solver).
ContactTest TestContact(const BodyShape& shape_a, const BodyPose& a, const BodyShape& shape_b,
                        const BodyPose& b, float d_max);

}  // namespace kinevo::core::direct
