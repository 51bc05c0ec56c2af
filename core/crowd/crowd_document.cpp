#include "core/crowd/crowd_document.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"
#include "core/project/project.h"

namespace kinevo::core::crowd {
namespace {

Status ReadPoint(const JsonCursor& c, glm::vec2* out) {
  for (int axis = 0; axis < 2; ++axis) {
    const char* key = axis == 0 ? "x" : "z";
    auto v = c.Member(key);
    if (!v.ok()) return v.status();
    auto n = v->Number();
    if (!n.ok()) return n.status();
    if (!std::isfinite(*n) || std::abs(*n) > direct::kMaxCoordinate)
      return v->Error("expected a coordinate within " +
                      std::to_string(static_cast<int>(direct::kMaxCoordinate)) +
                      " m of the origin");
    (*out)[axis] = static_cast<float>(*n);
  }
  return Status::Ok();
}

Status ReadSpec(const JsonCursor& c, CrowdSpec* out) {
  KINEVO_TRY(c.ExpectObject());
  KINEVO_TRY(c.ExpectKeys({"count", "seed", "character", "clip", "spawn", "goal", "path", "follow",
                           "speed", "radius", "neighbour_radius", "weights"}));
  KINEVO_TRY(c.OptionalInteger("count", 0, kMaxAgents, &out->count));
  int64_t seed = static_cast<int64_t>(out->seed);
  KINEVO_TRY(c.OptionalInteger("seed", 0, int64_t{1} << 53, &seed));
  out->seed = static_cast<uint64_t>(seed);
  auto character = c.StringAt("character");
  if (!character.ok()) return character.status();
  out->character = *character;
  auto clip = c.StringAt("clip");
  if (!clip.ok()) return clip.status();
  out->clip = *clip;
  if (auto spawn = c.Find("spawn")) {
    KINEVO_TRY(spawn->ExpectKeys({"x", "z", "width", "depth"}));
    KINEVO_TRY(ReadPoint(*spawn, &out->spawn_centre));
    KINEVO_TRY(spawn->OptionalNumber("width", 0.0, 2000.0, &out->spawn_size.x));
    KINEVO_TRY(spawn->OptionalNumber("depth", 0.0, 2000.0, &out->spawn_size.y));
  }
  const int targets = c.Has("goal") + c.Has("path") + c.Has("follow");
  if (targets > 1) return c.Error("give at most one of \"goal\", \"path\" and \"follow\"");
  if (auto goal = c.Find("goal")) {
    KINEVO_TRY(goal->ExpectKeys({"x", "z"}));
    glm::vec2 g;
    KINEVO_TRY(ReadPoint(*goal, &g));
    out->goal = g;
  }
  if (auto path = c.Find("path")) {
    KINEVO_TRY(path->ExpectArray());
    if (path->size() < 2 || path->size() > size_t(direct::kMaxPathPoints))
      return path->Error("expected 2 to " + std::to_string(direct::kMaxPathPoints) +
                         " points, got " + std::to_string(path->size()));
    for (size_t i = 0; i < path->size(); ++i) {
      JsonCursor p = path->Element(i);
      KINEVO_TRY(p.ExpectKeys({"x", "z"}));
      glm::vec2 point;
      KINEVO_TRY(ReadPoint(p, &point));
      if (i > 0 && glm::distance(point, out->path.back()) < 1e-4f)
        return p.Error("the point repeats the previous one");
      out->path.push_back(point);
    }
  }
  KINEVO_TRY(c.OptionalString("follow", &out->follow));
  KINEVO_TRY(c.OptionalNumber("speed", 0.05, 5.0, &out->speed));
  KINEVO_TRY(c.OptionalNumber("radius", 0.05, 2.0, &out->radius));
  KINEVO_TRY(c.OptionalNumber("neighbour_radius", 0.1, 20.0, &out->neighbour_radius));
  if (out->neighbour_radius < 2.0f * out->radius)
    return c.ErrorAt("neighbour_radius", "expected at least twice the radius (" +
                                             std::to_string(2.0f * out->radius) + " m)");
  if (auto w = c.Find("weights")) {
    KINEVO_TRY(w->ExpectKeys({"separation", "alignment", "cohesion", "goal", "obstacles"}));
    KINEVO_TRY(w->OptionalNumber("separation", 0.0, 100.0, &out->weights.separation));
    KINEVO_TRY(w->OptionalNumber("alignment", 0.0, 100.0, &out->weights.alignment));
    KINEVO_TRY(w->OptionalNumber("cohesion", 0.0, 100.0, &out->weights.cohesion));
    KINEVO_TRY(w->OptionalNumber("goal", 0.0, 100.0, &out->weights.goal));
    KINEVO_TRY(w->OptionalNumber("obstacles", 0.0, 100.0, &out->weights.obstacles));
  }
  return Status::Ok();
}

}  // namespace

Expected<CrowdSpec> ReadCrowdSpec(std::string_view text, std::string_view source) {
  auto json = ParseJson(text, source);
  if (!json.ok()) return json.status();
  CrowdSpec spec;
  KINEVO_TRY(ReadSpec(JsonCursor(*json, std::string(source)), &spec));
  return spec;
}

std::string WriteCrowdSpec(const CrowdSpec& spec) {
  nlohmann::json root;
  root["count"] = spec.count;
  root["seed"] = spec.seed;
  root["character"] = spec.character;
  root["clip"] = spec.clip;
  root["spawn"] = {{"x", spec.spawn_centre.x},
                   {"z", spec.spawn_centre.y},
                   {"width", spec.spawn_size.x},
                   {"depth", spec.spawn_size.y}};
  if (spec.goal) root["goal"] = {{"x", spec.goal->x}, {"z", spec.goal->y}};
  if (!spec.path.empty()) {
    nlohmann::json path = nlohmann::json::array();
    for (const glm::vec2& p : spec.path) path.push_back({{"x", p.x}, {"z", p.y}});
    root["path"] = path;
  }
  if (!spec.follow.empty()) root["follow"] = spec.follow;
  root["speed"] = spec.speed;
  root["radius"] = spec.radius;
  root["neighbour_radius"] = spec.neighbour_radius;
  root["weights"] = {{"separation", spec.weights.separation},
                     {"alignment", spec.weights.alignment},
                     {"cohesion", spec.weights.cohesion},
                     {"goal", spec.weights.goal},
                     {"obstacles", spec.weights.obstacles}};
  return root.dump();
}

Expected<Flock> MakeFlock(const CrowdSpec& spec, const Project& project) {
  BoidParams params;
  params.speed = spec.speed;
  params.max_speed = std::max(1.5f * spec.speed, spec.speed + 0.5f);
  params.body_radius = spec.radius;
  params.separation_radius = std::max(3.5f * spec.radius, 2.0f * spec.radius + 0.2f);
  params.neighbour_radius = std::max(spec.neighbour_radius, params.separation_radius);
  params.weights = spec.weights;

  std::vector<direct::DirectProp> obstacles;
  std::optional<direct::DirectScene> directed;
  if (auto it = project.extensions.find(direct::kExtensionName); it != project.extensions.end()) {
    auto scene = direct::ReadDirectScene(it->second, "crowd: the \"direct\" document");
    if (!scene.ok()) return scene.status();
    directed = std::move(*scene);
    obstacles = directed->props;
  }
  BoidTarget target;
  glm::vec2 heading(0.0f, 1.0f);
  std::vector<direct::PathPoint> path;
  for (const glm::vec2& p : spec.path) path.push_back({p, -1.0f});
  if (!spec.follow.empty()) {
    const int c = directed ? directed->FindCharacter(spec.follow) : -1;
    if (c < 0)
      return Status::Error("crowd: follow '" + spec.follow +
                           "': the project directs no such character");
    path = directed->characters[static_cast<size_t>(c)].path;
  }
  if (!path.empty()) {
    target.kind = BoidTarget::Kind::kPath;
    target.path = direct::GroundPath(path);
    // A crowd walks the path as a band about as wide as it spawned.
    target.lane = std::max(target.lane, 0.4f * spec.spawn_size.x);
    heading = target.path.Tangent(0.0f);
  } else if (spec.goal) {
    target.kind = BoidTarget::Kind::kGoal;
    target.goal = *spec.goal;
    const glm::vec2 to = *spec.goal - spec.spawn_centre;
    if (glm::dot(to, to) > 1e-6f) heading = glm::normalize(to);
  }
  Flock flock(params, std::move(target), std::move(obstacles));
  flock.Spawn(spec.count, spec.seed, spec.spawn_centre, 0.5f * spec.spawn_size, heading);
  return flock;
}

}  // namespace kinevo::core::crowd
