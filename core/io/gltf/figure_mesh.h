// A stand-in body for a skeleton, so that any glTF viewer shows a figure: one
// box per bone (parent joint -> child joint), a small cube on every leaf joint,
// each rigidly weighted to one joint. Built in model space at the pose whose
// joint matrices are `bind` (the skin's bind pose).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "core/skeleton/skeleton.h"

namespace kinevo::core {

struct FigureMesh {
  std::vector<glm::vec3> positions;  // metres, model space
  std::vector<glm::vec3> normals;    // unit length, flat per face
  std::vector<uint16_t> joints;      // one joint index per vertex
  std::vector<uint32_t> indices;     // triangles, counter-clockwise seen from outside
};

// `bind` holds skeleton.JointCount() model-space joint matrices. Bones shorter
// than 0.1 mm are skipped; a skeleton of one joint gets one cube.
FigureMesh BuildFigureMesh(const Skeleton& skeleton, std::span<const glm::mat4> bind);

}  // namespace kinevo::core
