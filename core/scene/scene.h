// Scene graph: nodes with a local transform (position, rotation, scale about
// a pivot) and children; characters (a node + a skeleton), props and cameras
// hang off nodes.
//
// Nodes live in one vector and refer to their parent by index; a parent
// always precedes its children, so one pass computes world transforms.
#pragma once

#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/math/transform.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {

enum class NodeKind { kGroup, kCharacter, kProp, kCamera };

struct Node {
  std::string name;          // unique in the scene
  int parent = -1;           // -1 for a top-level node; < own index
  glm::vec3 position{0.0f};  // metres, in the parent's space
  glm::quat rotation{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 scale{1.0f};
  glm::vec3 pivot{0.0f};  // rotation and scale happen about this local point
  bool visible = true;
  NodeKind kind = NodeKind::kGroup;
  int payload = -1;  // index into characters / props / cameras for those kinds

  // T(position) * T(pivot) * R * S * T(-pivot).
  glm::mat4 LocalMatrix() const;
  bool operator==(const Node&) const = default;
};

struct Character {
  std::string name;  // unique in the scene; clips refer to it
  int node = -1;     // the node that places the character in the world
  Skeleton skeleton;
};

enum class PropKind { kBox, kTarget, kDoor, kBarrier, kBridge };

struct Prop {
  std::string name;
  int node = -1;
  PropKind kind = PropKind::kBox;
  glm::vec3 size{0.5f};  // full extents in metres (a target uses size.x as its radius)
  bool operator==(const Prop&) const = default;
};

struct Camera {
  std::string name;
  int node = -1;
  float fov_y = 0.8f;  // radians
  float near_plane = 0.05f;
  float far_plane = 200.0f;
  bool operator==(const Camera&) const = default;
};

struct Scene {
  std::vector<Node> nodes;
  std::vector<Character> characters;
  std::vector<Prop> props;
  std::vector<Camera> cameras;

  // Adds a node under `parent` (-1: top level); returns its index.
  int AddNode(const Node& node);
  // AddCharacter / AddProp / AddCamera each add a node of the matching kind
  // (named like the payload, payload index set) and the payload pointing back
  // at it, and return the index of the new character / prop / camera (not of
  // the node: that is characters[i].node etc.).
  int AddCharacter(std::string name, Skeleton skeleton, int parent_node = -1);
  int AddProp(std::string name, PropKind kind, const glm::vec3& position, const glm::vec3& size);
  int AddCamera(std::string name, const glm::vec3& position, const glm::quat& rotation);

  // Index by name, -1 if absent. O(n).
  int FindNode(std::string_view name) const;
  int FindCharacter(std::string_view name) const;
  // Indices of the nodes whose parent is `node` (-1: the top-level nodes), in index order.
  std::vector<int> Children(int node) const;
  // World matrix of every node: world[i] = world[parent] * nodes[i].LocalMatrix().
  std::vector<glm::mat4> WorldMatrices() const;
  // Unique non-empty names, parents before children, finite transforms with
  // unit rotations, payload indices in range and pointing back at their node,
  // every skeleton valid, sane prop sizes and camera planes. The message names
  // the node / character / prop / camera by index and name.
  Status Validate() const;
};

}  // namespace kinevo::core
