#include "core/crowd/crowd_bake.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include <glm/geometric.hpp>

#include "core/base/unique_name.h"
#include "core/direct/solver.h"

namespace kinevo::core::crowd {
namespace {

constexpr float kRate = 30.0f;  // boids steps per second, as the editor plays them

}  // namespace

Expected<BakedCrowd> BakeAgents(const Project& project, const CrowdSpec& spec,
                                std::span<const int> agents, const BakeOptions& options) {
  if (agents.empty()) return Status::Error("crowd bake: no agents chosen");
  if (static_cast<int>(agents.size()) > kMaxBaked)
    return Status::Error("crowd bake: " + std::to_string(agents.size()) + " agents, at most " +
                         std::to_string(kMaxBaked));
  if (!(options.seconds > 0.0f && options.seconds <= 120.0f))
    return Status::Error("crowd bake: seconds must be in (0, 120]");
  if (!(options.path_spacing >= 1.0f / kRate && options.path_spacing <= options.seconds))
    return Status::Error("crowd bake: path spacing must be in [1/30 s, seconds]");
  const int c = project.scene.FindCharacter(spec.character);
  if (c < 0) return Status::Error("crowd bake: no character '" + spec.character + "'");
  const int walk = project.FindClip(spec.clip);
  if (walk < 0) return Status::Error("crowd bake: no clip '" + spec.clip + "'");
  auto flock = MakeFlock(spec, project);
  if (!flock.ok()) return flock.status();
  for (int a : agents)
    if (a < 0 || a >= flock->size())
      return Status::Error("crowd bake: agent " + std::to_string(a) + " of " +
                           std::to_string(flock->size()) + " does not exist");

  // The trajectories, one timed point every path_spacing seconds.
  const int steps = static_cast<int>(std::lround(options.seconds * kRate));
  const int every = std::max(1, static_cast<int>(std::lround(options.path_spacing * kRate)));
  std::vector<std::vector<direct::PathPoint>> paths(agents.size());
  auto record = [&](int step) {
    for (size_t k = 0; k < agents.size(); ++k) {
      const glm::vec2 p = flock->state().position[static_cast<size_t>(agents[k])];
      // A standing agent adds no point: the path's points must be distinct.
      if (!paths[k].empty() && glm::distance(paths[k].back().xz, p) < 0.05f) continue;
      paths[k].push_back({p, static_cast<float>(step) / kRate});
    }
  };
  record(0);
  for (int step = 1; step <= steps; ++step) {
    flock->Step(1.0f / kRate);
    if (step % every == 0 || step == steps) record(step);
  }

  for (size_t k = 0; k < agents.size(); ++k)
    if (paths[k].size() < 2)
      return Status::Error("crowd bake: agent " + std::to_string(agents[k]) + " does not move in " +
                           std::to_string(options.seconds) + " s");

  // A project to solve in: the new characters and a copy of the walk each
  // (the solver fits a character's own clip).
  Project work = project;
  std::set<std::string> taken;
  for (const Node& n : project.scene.nodes) taken.insert(n.name);
  for (const Character& ch : project.scene.characters) taken.insert(ch.name);
  BakedCrowd baked;
  baked.skeleton = project.scene.characters[static_cast<size_t>(c)].skeleton;
  direct::DirectScene scene;
  scene.clip_prefix = "crowd_";
  for (size_t k = 0; k < agents.size(); ++k) {
    const std::string name = UniqueName(spec.character + " agent " + std::to_string(agents[k]),
                                        taken, NameNumbering::kUnderscore);
    taken.insert(name);
    baked.names.push_back(name);
    work.scene.AddCharacter(name, baked.skeleton);
    Clip cycle = project.clips[static_cast<size_t>(walk)];
    cycle.character = name;
    cycle.name = UniqueName(name + " walk", {}, NameNumbering::kUnderscore);
    work.clips.push_back(cycle);
    direct::DirectedCharacter d;
    d.character = name;
    d.clip = cycle.name;
    d.path = paths[k];
    d.speed = spec.speed;
    scene.characters.push_back(std::move(d));
  }
  auto solved = direct::SolveScene(work, scene, {}, "crowd bake");
  if (!solved.ok()) return solved.status();
  baked.clips = std::move(solved->clips);
  return baked;
}

Status AddBaked(const BakedCrowd& baked, Project* project) {
  Project next = *project;
  for (const std::string& name : baked.names) {
    if (next.scene.FindCharacter(name) >= 0 || next.scene.FindNode(name) >= 0)
      return Status::Error("Crowd: bake: the scene already has '" + name + "'");
    next.scene.AddCharacter(name, baked.skeleton);
  }
  if (Status s = direct::SolveCommand(baked.clips)->Apply(next); !s.ok()) return s;
  if (Status s = next.Validate(); !s.ok()) return Status::Error("Crowd: bake: " + s.message());
  *project = std::move(next);
  return Status::Ok();
}

}  // namespace kinevo::core::crowd
