#include "ui/crowd/crowd_player.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <utility>

#include <glm/geometric.hpp>

namespace kinevo::ui {
namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr int kTubeSides = 6;
constexpr float kFarDistance = 35.0f;  // beyond: only limbs of 8 cm and longer

// A hexagonal prism of radius 1 from y = 0 to y = 1, capped, counter-
// clockwise from outside: the limb every instance stretches.
void MakeTube(InstancedMesh* m) {
  m->vertices.clear();
  m->indices.clear();
  const glm::vec4 white(1.0f);
  for (int i = 0; i <= kTubeSides; ++i) {
    const float a = 2.0f * kPi * static_cast<float>(i) / kTubeSides;
    const glm::vec3 n(std::cos(a), 0.0f, std::sin(a));
    m->vertices.push_back({n, n, white});
    m->vertices.push_back({n + glm::vec3(0, 1, 0), n, white});
  }
  for (uint32_t i = 0; i < kTubeSides; ++i) {
    const uint32_t b0 = 2 * i, t0 = b0 + 1, b1 = b0 + 2, t1 = b0 + 3;
    m->indices.insert(m->indices.end(), {b0, t0, t1, b0, t1, b1});
  }
  for (int cap = 0; cap < 2; ++cap) {
    const float y = static_cast<float>(cap);
    const glm::vec3 n(0.0f, cap == 1 ? 1.0f : -1.0f, 0.0f);
    const uint32_t c = static_cast<uint32_t>(m->vertices.size());
    m->vertices.push_back({glm::vec3(0, y, 0), n, white});
    for (int i = 0; i <= kTubeSides; ++i) {
      const float a = 2.0f * kPi * static_cast<float>(i) / kTubeSides;
      m->vertices.push_back({glm::vec3(std::cos(a), y, std::sin(a)), n, white});
    }
    for (uint32_t i = 0; i < kTubeSides; ++i) {
      const uint32_t p0 = c + 1 + i, p1 = p0 + 1;
      if (cap == 1) {
        m->indices.insert(m->indices.end(), {c, p1, p0});
      } else {
        m->indices.insert(m->indices.end(), {c, p0, p1});
      }
    }
  }
}

// A unit sphere of 5 rings x 8 segments (the viewport's sphere, coarser).
void MakeSphere(InstancedMesh* m) {
  constexpr int kRings = 5, kSegments = 8;
  m->vertices.clear();
  m->indices.clear();
  for (int i = 0; i <= kRings; ++i) {
    for (int j = 0; j <= kSegments; ++j) {
      const float th = kPi * static_cast<float>(i) / kRings;
      const float ph = 2.0f * kPi * static_cast<float>(j) / kSegments;
      const glm::vec3 p(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
      m->vertices.push_back({p, p, glm::vec4(1.0f)});
    }
  }
  constexpr uint32_t kRow = kSegments + 1;
  for (uint32_t i = 0; i < kRings; ++i) {
    for (uint32_t j = 0; j < kSegments; ++j) {
      const uint32_t p00 = i * kRow + j, p01 = p00 + 1, p10 = p00 + kRow, p11 = p10 + 1;
      if (i != 0) m->indices.insert(m->indices.end(), {p00, p01, p11});
      if (i != kRings - 1) m->indices.insert(m->indices.end(), {p00, p11, p10});
    }
  }
}

// Rows of the affine map taking the unit tube onto the segment a -> b.
MeshInstance Limb(glm::vec3 a, glm::vec3 b, float radius, glm::vec4 color) {
  const glm::vec3 y = b - a;
  const glm::vec3 dir = glm::normalize(y);
  const glm::vec3 helper = std::abs(dir.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 x = glm::normalize(glm::cross(helper, dir)) * radius;
  // z = x cross y keeps the map right-handed, so the winding survives.
  const glm::vec3 z = glm::normalize(glm::cross(x, y)) * radius;
  return {
      {glm::vec4(x.x, y.x, z.x, a.x), glm::vec4(x.y, y.y, z.y, a.y), glm::vec4(x.z, y.z, z.z, a.z)},
      color};
}

glm::vec4 AgentColor(int i) {
  // Muted clothing colours, a fixed choice per agent (golden-ratio hues).
  const float h = std::fmod(static_cast<float>(i) * 0.618034f, 1.0f) * 6.0f;
  const float f = h - std::floor(h);
  glm::vec3 rgb;
  switch (static_cast<int>(h)) {
    case 0:
      rgb = {1, f, 0};
      break;
    case 1:
      rgb = {1 - f, 1, 0};
      break;
    case 2:
      rgb = {0, 1, f};
      break;
    case 3:
      rgb = {0, 1 - f, 1};
      break;
    case 4:
      rgb = {f, 0, 1};
      break;
    default:
      rgb = {1, 0, 1 - f};
      break;
  }
  return glm::vec4(glm::mix(glm::vec3(0.62f), rgb, 0.45f), 1.0f);
}

bool NameHas(const std::string& name, std::initializer_list<const char*> parts) {
  std::string lower = name;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (const char* p : parts)
    if (lower.find(p) != std::string::npos) return true;
  return false;
}

class ApplyBake final : public core::Command {
 public:
  explicit ApplyBake(core::crowd::BakedCrowd baked) : baked_(std::move(baked)) {}
  core::Status Apply(core::Project& project) override {
    core::Project before = project;
    if (core::Status s = core::crowd::AddBaked(baked_, &project); !s.ok()) return s;
    before_ = std::move(before);
    return core::Status::Ok();
  }
  void Revert(core::Project& project) override { project = before_; }
  std::string Label() const override {
    return "Crowd: bake " + std::to_string(baked_.names.size()) + " agents";
  }

 private:
  core::crowd::BakedCrowd baked_;
  core::Project before_;
};

}  // namespace

std::unique_ptr<core::Command> BakeCrowdCommand(core::crowd::BakedCrowd baked) {
  return std::make_unique<ApplyBake>(std::move(baked));
}

std::optional<core::crowd::CrowdSpec> DefaultCrowdSpec(const core::Project& project) {
  for (const core::Character& character : project.scene.characters) {
    for (const core::Clip& clip : project.clips) {
      if (clip.character != character.name) continue;
      if (clip.name != "walk" && clip.label != "walk") continue;
      core::crowd::CrowdSpec spec;
      spec.count = 1000;
      spec.character = character.name;
      spec.clip = clip.name;
      // About 1.1 m apart: a loose crowd, not a queue.
      spec.spawn_centre = {0.0f, -16.0f};
      spec.spawn_size = {36.0f, 30.0f};
      spec.path = {{0.0f, -16.0f}, {0.0f, 24.0f}, {24.0f, 60.0f}};
      return spec;
    }
  }
  return std::nullopt;
}

void CrowdPlayer::Sync(const core::Project& project) {
  auto it = project.extensions.find(core::crowd::kExtensionName);
  const std::string& text = it == project.extensions.end() ? std::string() : it->second;
  if (text == text_ && (text.empty() || flock_ || !error_.empty())) return;
  text_ = text;
  Build(project);
}

void CrowdPlayer::Build(const core::Project& project) {
  flock_.reset();
  animation_.reset();
  body_.reset();
  spec_.reset();
  error_.clear();
  playing_ = false;
  posed_ = false;
  accumulator_ = seconds_ = 0.0f;
  if (text_.empty()) return;
  auto spec = core::crowd::ReadCrowdSpec(text_, "/extensions/crowd");
  if (!spec.ok()) {
    error_ = spec.message();
    return;
  }
  const int c = project.scene.FindCharacter(spec->character);
  if (c < 0) {
    error_ = "crowd: no character '" + spec->character + "' in the scene";
    return;
  }
  const core::Clip* walk = nullptr;
  for (const core::Clip& clip : project.clips)
    if (clip.name == spec->clip) walk = &clip;
  if (walk == nullptr) {
    error_ = "crowd: no clip '" + spec->clip + "'";
    return;
  }
  const core::Skeleton& skeleton = project.scene.characters[static_cast<size_t>(c)].skeleton;
  auto body = core::crowd::CrowdBody::Build(skeleton, *walk, spec->character);
  if (!body.ok()) {
    error_ = body.message();
    return;
  }
  auto flock = core::crowd::MakeFlock(*spec, project);
  if (!flock.ok()) {
    error_ = flock.message();
    return;
  }
  spec_ = std::move(*spec);
  body_ = std::make_unique<core::crowd::CrowdBody>(std::move(*body));
  flock_ = std::move(*flock);
  initial_ = flock_->state();
  animation_ = std::make_unique<core::crowd::CrowdAnimation>(body_.get());
  animation_->Reset(flock_->state());

  // Limb radii by joint name: a thick trunk, thin limbs, a sphere head.
  const int joints = body_->JointCount();
  limb_radius_.assign(static_cast<size_t>(joints), 0.0f);
  limb_far_.assign(static_cast<size_t>(joints), 0);
  head_ = -1;
  const std::vector<glm::mat4> rest = skeleton.Forward(skeleton.DefaultPose());
  for (int j = 0; j < joints; ++j) {
    const std::string& name = body_->skeleton().JointName(j);
    if (head_ < 0 && NameHas(name, {"head"})) head_ = j;
    const int parent = body_->Parents()[static_cast<size_t>(j)];
    if (parent < 0 || parent == head_) continue;  // the head is a sphere
    const float length = glm::distance(glm::vec3(rest[static_cast<size_t>(j)][3]),
                                       glm::vec3(rest[static_cast<size_t>(parent)][3]));
    if (length < 0.01f) continue;
    const bool trunk =
        NameHas(body_->skeleton().JointName(parent), {"hip", "spine", "chest", "pelvis"}) &&
        NameHas(name, {"spine", "chest", "neck"});
    limb_radius_[static_cast<size_t>(j)] = trunk ? 0.11f : 0.05f;
    limb_far_[static_cast<size_t>(j)] = length >= 0.08f;
  }
}

void CrowdPlayer::Reset() {
  if (!flock_) return;
  flock_->SetState(initial_);
  animation_->Reset(flock_->state());
  playing_ = false;
  posed_ = false;
  accumulator_ = seconds_ = 0.0f;
}

void CrowdPlayer::Advance(float dt) {
  step_ms_ = 0.0f;
  if (!flock_ || !playing_) return;
  const auto start = std::chrono::steady_clock::now();
  accumulator_ = std::min(accumulator_ + std::max(dt, 0.0f), 4.0f * kStep);
  while (accumulator_ >= kStep) {
    flock_->Step(kStep);
    animation_->Advance(flock_->state(), kStep);
    accumulator_ -= kStep;
    seconds_ += kStep;
    posed_ = false;
  }
  step_ms_ =
      std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start).count();
}

CrowdStats CrowdPlayer::Stats() const {
  CrowdStats s;
  if (!flock_) return s;
  const core::crowd::AgentState& a = flock_->state();
  s.agents = a.size();
  s.seconds = seconds_;
  s.step_ms = step_ms_;
  s.pose_ms = pose_ms_;
  float travel = 0.0f;
  for (int i = 0; i < a.size(); ++i)
    travel += glm::distance(a.position[static_cast<size_t>(i)],
                            initial_.position[static_cast<size_t>(i)]);
  s.mean_travel = a.size() > 0 ? travel / static_cast<float>(a.size()) : 0.0f;
  // The closest pair through the flock's grid (cell = neighbour radius): a
  // pair farther apart than that is not the closest unless all are.
  float best = 1e30f;
  core::crowd::UniformGrid grid;
  grid.Build(a.position, flock_->params().neighbour_radius);
  for (int i = 0; i < a.size(); ++i) {
    const glm::vec2 p = a.position[static_cast<size_t>(i)];
    grid.ForEachWithin(a.position, p, flock_->params().neighbour_radius, [&](int j) {
      if (j != i) best = std::min(best, glm::distance(p, a.position[static_cast<size_t>(j)]));
    });
  }
  s.min_distance = best < 1e29f ? best : flock_->params().neighbour_radius;
  return s;
}

void CrowdPlayer::AppendTo(SceneGeometry* geometry, glm::vec3 eye) {
  if (!flock_) return;
  const auto start = std::chrono::steady_clock::now();
  if (!posed_) {
    animation_->Pose(flock_->state(), &joints_);
    posed_ = true;
  }
  if (geometry->instanced.size() < 2) {
    geometry->instanced.resize(2);
    MakeTube(&geometry->instanced[0]);
    MakeSphere(&geometry->instanced[1]);
  }
  std::vector<MeshInstance>& limbs = geometry->instanced[0].instances;
  std::vector<MeshInstance>& heads = geometry->instanced[1].instances;
  const int joints = body_->JointCount();
  const std::span<const int16_t> parents = body_->Parents();
  const int n = flock_->size();
  limbs.reserve(limbs.size() + static_cast<size_t>(n) * static_cast<size_t>(joints));
  for (int a = 0; a < n; ++a) {
    const glm::vec3* q = joints_.data() + static_cast<size_t>(a) * static_cast<size_t>(joints);
    const bool far = glm::distance(q[0], eye) > kFarDistance;
    const glm::vec4 color = AgentColor(a);
    for (int j = 0; j < joints; ++j) {
      const float r = limb_radius_[static_cast<size_t>(j)];
      if (r <= 0.0f || (far && !limb_far_[static_cast<size_t>(j)])) continue;
      const int parent = parents[static_cast<size_t>(j)];
      limbs.push_back(Limb(q[parent], q[j], r, color));
    }
    if (head_ >= 0) {
      // Between the head joint and its child (the crown) where it has one.
      glm::vec3 centre = q[head_] + glm::vec3(0.0f, 0.1f, 0.0f);
      for (int j = head_ + 1; j < joints; ++j)
        if (parents[static_cast<size_t>(j)] == head_) centre = 0.5f * (q[head_] + q[j]);
      const float r = 0.11f;
      const glm::vec4 skin(0.93f, 0.8f, 0.68f, 1.0f);
      heads.push_back({{glm::vec4(r, 0, 0, centre.x), glm::vec4(0, r, 0, centre.y),
                        glm::vec4(0, 0, r, centre.z)},
                       skin});
    }
  }
  pose_ms_ =
      std::chrono::duration<float, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace kinevo::ui
