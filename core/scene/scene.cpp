#include "core/scene/scene.h"

#include <cmath>
#include <cstdio>
#include <string>
#include <unordered_set>
#include <utility>

#include <glm/gtc/matrix_transform.hpp>

namespace kinevo::core {
namespace {

// A number as messages show it ("0.5", not "0.500000").
std::string Num(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", static_cast<double>(v));
  return buf;
}

bool IsFinite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool IsFinite(const glm::quat& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}

const char* KindName(NodeKind kind) {
  switch (kind) {
    case NodeKind::kGroup:
      return "group";
    case NodeKind::kCharacter:
      return "character";
    case NodeKind::kProp:
      return "prop";
    case NodeKind::kCamera:
      return "camera";
  }
  return "?";
}

std::string NodeLabel(const Scene& scene, int i) {
  return "node " + std::to_string(i) + " '" + scene.nodes[i].name + "'";
}

// The node of a character / prop / camera must point back at it: node.kind
// matches and node.payload is the payload's index.
Status CheckBackLink(const Scene& scene, int index, int node, NodeKind kind) {
  if (node < 0 || node >= static_cast<int>(scene.nodes.size())) {
    return Status::Error("node index " + std::to_string(node) + " out of range (scene has " +
                         std::to_string(scene.nodes.size()) + " nodes)");
  }
  const Node& n = scene.nodes[node];
  if (n.kind != kind || n.payload != index) {
    return Status::Error("its " + NodeLabel(scene, node) + " is a " + KindName(n.kind) +
                         " with payload " + std::to_string(n.payload) + ", expected a " +
                         KindName(kind) + " with payload " + std::to_string(index));
  }
  return Status::Ok();
}

}  // namespace

glm::mat4 Node::LocalMatrix() const {
  // T(position) * T(pivot) * R * S * T(-pivot): the pivot is a local point
  // that rotation and scale leave in place.
  glm::mat4 m = glm::translate(glm::mat4(1.0f), position + pivot);
  m = m * glm::mat4_cast(rotation);
  m = glm::scale(m, scale);
  return glm::translate(m, -pivot);
}

int Scene::AddNode(const Node& node) {
  assert(node.parent >= -1 && node.parent < static_cast<int>(nodes.size()));
  nodes.push_back(node);
  return static_cast<int>(nodes.size()) - 1;
}

int Scene::AddCharacter(std::string name, Skeleton skeleton, int parent_node) {
  Node node;
  node.name = name;
  node.parent = parent_node;
  node.kind = NodeKind::kCharacter;
  node.payload = static_cast<int>(characters.size());
  Character character;
  character.name = std::move(name);
  character.node = AddNode(node);
  character.skeleton = std::move(skeleton);
  characters.push_back(std::move(character));
  return static_cast<int>(characters.size()) - 1;
}

int Scene::AddProp(std::string name, PropKind kind, const glm::vec3& position,
                   const glm::vec3& size) {
  Node node;
  node.name = name;
  node.position = position;
  node.kind = NodeKind::kProp;
  node.payload = static_cast<int>(props.size());
  Prop prop;
  prop.name = std::move(name);
  prop.node = AddNode(node);
  prop.kind = kind;
  prop.size = size;
  props.push_back(std::move(prop));
  return static_cast<int>(props.size()) - 1;
}

int Scene::AddCamera(std::string name, const glm::vec3& position, const glm::quat& rotation) {
  Node node;
  node.name = name;
  node.position = position;
  node.rotation = rotation;
  node.kind = NodeKind::kCamera;
  node.payload = static_cast<int>(cameras.size());
  Camera camera;
  camera.name = std::move(name);
  camera.node = AddNode(node);
  cameras.push_back(std::move(camera));
  return static_cast<int>(cameras.size()) - 1;
}

int Scene::FindNode(std::string_view name) const {
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int Scene::FindCharacter(std::string_view name) const {
  for (size_t i = 0; i < characters.size(); ++i) {
    if (characters[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> Scene::Children(int node) const {
  std::vector<int> children;
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].parent == node) children.push_back(static_cast<int>(i));
  }
  return children;
}

std::vector<glm::mat4> Scene::WorldMatrices() const {
  std::vector<glm::mat4> world(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) {
    const glm::mat4 local = nodes[i].LocalMatrix();
    const int parent = nodes[i].parent;
    // A parent that does not precede the node (an invalid scene; Validate
    // reports it) is treated as absent rather than read before it is computed.
    world[i] = (parent >= 0 && parent < static_cast<int>(i)) ? world[parent] * local : local;
  }
  return world;
}

Status Scene::Validate() const {
  const int node_count = static_cast<int>(nodes.size());
  std::unordered_set<std::string> names;
  for (int i = 0; i < node_count; ++i) {
    const Node& n = nodes[i];
    if (n.name.empty()) return Status::Error("node " + std::to_string(i) + ": empty name");
    if (!names.insert(n.name).second) {
      return Status::Error(NodeLabel(*this, i) + ": another node has the same name");
    }
    if (n.parent < -1 || n.parent >= i) {
      return Status::Error(NodeLabel(*this, i) + ": parent " + std::to_string(n.parent) +
                           " must be -1 or an earlier node (0.." + std::to_string(i - 1) + ")");
    }
    if (!IsFinite(n.position) || !IsFinite(n.rotation) || !IsFinite(n.scale) ||
        !IsFinite(n.pivot)) {
      return Status::Error(NodeLabel(*this, i) + ": transform has a non-finite value");
    }
    const float rotation_length = glm::length(n.rotation);
    if (std::abs(rotation_length - 1.0f) > 1e-3f) {
      return Status::Error(NodeLabel(*this, i) + ": rotation is not a unit quaternion (length " +
                           Num(rotation_length) + ")");
    }
    int payload_count = 0;
    switch (n.kind) {
      case NodeKind::kGroup:
        payload_count = 0;
        break;
      case NodeKind::kCharacter:
        payload_count = static_cast<int>(characters.size());
        break;
      case NodeKind::kProp:
        payload_count = static_cast<int>(props.size());
        break;
      case NodeKind::kCamera:
        payload_count = static_cast<int>(cameras.size());
        break;
    }
    if (n.kind == NodeKind::kGroup) {
      if (n.payload != -1) {
        return Status::Error(NodeLabel(*this, i) + ": a group node has payload " +
                             std::to_string(n.payload) + ", expected -1");
      }
    } else if (n.payload < 0 || n.payload >= payload_count) {
      return Status::Error(NodeLabel(*this, i) + ": " + KindName(n.kind) + " payload " +
                           std::to_string(n.payload) + " out of range (scene has " +
                           std::to_string(payload_count) + ")");
    }
  }

  std::unordered_set<std::string> character_names;
  for (int c = 0; c < static_cast<int>(characters.size()); ++c) {
    const Character& ch = characters[c];
    const std::string label = "character " + std::to_string(c) + " '" + ch.name + "'";
    if (ch.name.empty()) return Status::Error("character " + std::to_string(c) + ": empty name");
    if (!character_names.insert(ch.name).second) {
      return Status::Error(label + ": another character has the same name");
    }
    if (Status s = CheckBackLink(*this, c, ch.node, NodeKind::kCharacter); !s) {
      return Status::Error(label + ": " + s.message());
    }
    if (Status s = ch.skeleton.Validate(); !s) {
      return Status::Error(label + " skeleton: " + s.message());
    }
  }
  for (int p = 0; p < static_cast<int>(props.size()); ++p) {
    const Prop& prop = props[p];
    const std::string label = "prop " + std::to_string(p) + " '" + prop.name + "'";
    if (Status s = CheckBackLink(*this, p, prop.node, NodeKind::kProp); !s) {
      return Status::Error(label + ": " + s.message());
    }
    if (!IsFinite(prop.size) || prop.size.x < 0.0f || prop.size.y < 0.0f || prop.size.z < 0.0f) {
      return Status::Error(label + ": size must be finite and >= 0");
    }
  }
  for (int k = 0; k < static_cast<int>(cameras.size()); ++k) {
    const Camera& cam = cameras[k];
    const std::string label = "camera " + std::to_string(k) + " '" + cam.name + "'";
    if (Status s = CheckBackLink(*this, k, cam.node, NodeKind::kCamera); !s) {
      return Status::Error(label + ": " + s.message());
    }
    if (!(cam.fov_y > 0.0f && cam.fov_y < 3.14159265f)) {
      return Status::Error(label + ": fov_y " + Num(cam.fov_y) + " must lie in (0, pi) radians");
    }
    if (!(cam.near_plane > 0.0f && cam.far_plane > cam.near_plane)) {
      return Status::Error(label + ": planes must satisfy 0 < near < far (near " +
                           Num(cam.near_plane) + ", far " + Num(cam.far_plane) + ")");
    }
  }
  return Status::Ok();
}

}  // namespace kinevo::core
