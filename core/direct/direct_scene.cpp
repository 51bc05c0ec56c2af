#include "core/direct/direct_scene.h"

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"

namespace kinevo::core::direct {

namespace {

constexpr const char* kAvoidanceNames[] = {"turn", "speed", "both"};
constexpr const char* kPropNames[] = {"barrier", "door", "tunnel", "trap", "bridge"};

Status ReadCoordinate(const JsonCursor& c, std::string_view key, float* out) {
  auto v = c.Member(key);
  if (!v.ok()) return v.status();
  auto n = v->Number();
  if (!n.ok()) return n.status();
  if (!std::isfinite(*n) || std::abs(*n) > kMaxCoordinate)
    return v->Error("expected a coordinate within " + std::to_string(int(kMaxCoordinate)) +
                    " m of the origin");
  *out = static_cast<float>(*n);
  return Status::Ok();
}

Status ReadCharacter(const JsonCursor& c, DirectedCharacter* out) {
  KINEVO_TRY(
      c.ExpectKeys({"character", "clip", "blend", "path", "speed", "avoidance", "priority"}));
  auto name = c.StringAt("character");
  if (!name.ok()) return name.status();
  if (name->empty()) return c.ErrorAt("character", "expected a character's name");
  out->character = *name;
  KINEVO_TRY(c.OptionalString("blend", &out->blend));
  if (out->blend.empty() || c.Has("clip")) {
    auto clip = c.StringAt("clip");
    if (!clip.ok()) return clip.status();
    out->clip = *clip;
  }
  KINEVO_TRY(c.OptionalNumber("speed", 0.05, 10.0, &out->speed));
  KINEVO_TRY(c.OptionalInteger("priority", -1000, 1000, &out->priority));
  std::string avoidance = AvoidanceName(out->avoidance);
  KINEVO_TRY(c.OptionalString("avoidance", &avoidance));
  auto a = ParseAvoidance(avoidance);
  if (!a)
    return c.ErrorAt("avoidance",
                     "expected \"turn\", \"speed\" or \"both\", got \"" + avoidance + "\"");
  out->avoidance = *a;
  auto path = c.Member("path");
  if (!path.ok()) return path.status();
  KINEVO_TRY(path->ExpectArray());
  if (path->size() < 2 || path->size() > size_t(kMaxPathPoints))
    return path->Error("expected 2 to " + std::to_string(kMaxPathPoints) + " points, got " +
                       std::to_string(path->size()));
  float last_time = -1.0f;
  for (size_t i = 0; i < path->size(); ++i) {
    JsonCursor p = path->Element(i);
    KINEVO_TRY(p.ExpectKeys({"x", "z", "t"}));
    PathPoint point;
    KINEVO_TRY(ReadCoordinate(p, "x", &point.xz.x));
    KINEVO_TRY(ReadCoordinate(p, "z", &point.xz.y));
    KINEVO_TRY(p.OptionalNumber("t", 0.0, 3600.0, &point.time));
    if (point.time >= 0.0f) {
      if (point.time <= last_time)
        return p.ErrorAt(
            "t", "expected a time after the previous point's " + std::to_string(last_time) + " s");
      last_time = point.time;
    }
    if (i > 0 && glm::distance(point.xz, out->path.back().xz) < 1e-4f)
      return p.Error("the point repeats the previous one");
    out->path.push_back(point);
  }
  return Status::Ok();
}

Status ReadProp(const JsonCursor& c, DirectProp* out) {
  KINEVO_TRY(c.ExpectKeys({"name", "kind", "x", "z", "yaw", "width", "depth", "height"}));
  auto name = c.StringAt("name");
  if (!name.ok()) return name.status();
  out->name = *name;
  auto kind = c.StringAt("kind");
  if (!kind.ok()) return kind.status();
  auto k = ParsePropKind(*kind);
  if (!k)
    return c.ErrorAt("kind",
                     "expected barrier, door, tunnel, trap or bridge, got \"" + *kind + "\"");
  out->kind = *k;
  KINEVO_TRY(ReadCoordinate(c, "x", &out->xz.x));
  KINEVO_TRY(ReadCoordinate(c, "z", &out->xz.y));
  KINEVO_TRY(c.OptionalNumber("yaw", -10.0, 10.0, &out->yaw));
  KINEVO_TRY(c.OptionalNumber("width", 0.01, 1000.0, &out->width));
  KINEVO_TRY(c.OptionalNumber("depth", 0.01, 1000.0, &out->depth));
  KINEVO_TRY(c.OptionalNumber("height", 0.0, 100.0, &out->height));
  return Status::Ok();
}

Status ReadTable(const JsonCursor& c, ModeTable* table) {
  KINEVO_TRY(c.ExpectObject());
  for (const auto& [key, value] : c.value().items()) {
    if (key == "hold") {
      JsonCursor hold = *c.Find("hold");
      KINEVO_TRY(hold.ExpectObject());
      for (const auto& [mode_name, v] : hold.value().items()) {
        auto mode = ParseMode(mode_name);
        if (!mode) return hold.ErrorAt(mode_name, "unknown motion mode");
        KINEVO_TRY(hold.OptionalNumber(mode_name, 0.0, ModeTable::kMaxHold,
                                       &table->hold[static_cast<int>(*mode)]));
      }
      continue;
    }
    auto from = ParseMode(key);
    if (!from)
      return c.ErrorAt(key,
                       "unknown motion mode (walk, run, skip, span, duck, nod, "
                       "handshake, wait) or \"hold\"");
    JsonCursor row = *c.Find(key);
    KINEVO_TRY(row.ExpectObject());
    for (const auto& [input_name, v] : row.value().items()) {
      auto input = ParseInput(input_name);
      if (!input) return row.ErrorAt(input_name, "unknown input");
      auto to_name = row.StringAt(input_name);
      if (!to_name.ok()) return to_name.status();
      auto to = ParseMode(*to_name);
      if (!to) return row.ErrorAt(input_name, "unknown motion mode \"" + *to_name + "\"");
      if (const char* why = ModeTable::Refusal(*from, *input, *to))
        return row.ErrorAt(input_name, std::string("\"") + *to_name + "\" refused: " + why);
      table->next[static_cast<int>(*from)][static_cast<int>(*input)] = *to;
    }
  }
  return Status::Ok();
}

Status ReadScene(const JsonCursor& root, DirectScene* scene) {
  KINEVO_TRY(root.ExpectKeys({"characters", "props", "collaborations", "table", "clip_prefix"}));
  KINEVO_TRY(root.OptionalString("clip_prefix", &scene->clip_prefix));
  auto characters = root.Member("characters");
  if (!characters.ok()) return characters.status();
  KINEVO_TRY(characters->ExpectArray());
  if (characters->size() < 1 || characters->size() > size_t(kMaxCharacters))
    return characters->Error("expected 1 to " + std::to_string(kMaxCharacters) +
                             " characters, got " + std::to_string(characters->size()));
  for (size_t i = 0; i < characters->size(); ++i) {
    DirectedCharacter c;
    KINEVO_TRY(ReadCharacter(characters->Element(i), &c));
    if (scene->FindCharacter(c.character) >= 0)
      return characters->Element(i).ErrorAt("character", "'" + c.character + "' is directed twice");
    scene->characters.push_back(std::move(c));
  }
  if (auto props = root.Find("props")) {
    KINEVO_TRY(props->ExpectArray());
    if (props->size() > size_t(kMaxProps))
      return props->Error("expected at most " + std::to_string(kMaxProps) + " props");
    for (size_t i = 0; i < props->size(); ++i) {
      DirectProp p;
      KINEVO_TRY(ReadProp(props->Element(i), &p));
      scene->props.push_back(std::move(p));
    }
  }
  if (auto collabs = root.Find("collaborations")) {
    KINEVO_TRY(collabs->ExpectArray());
    if (collabs->size() > size_t(kMaxCollaborations))
      return collabs->Error("expected at most " + std::to_string(kMaxCollaborations) +
                            " collaborations");
    for (size_t i = 0; i < collabs->size(); ++i) {
      JsonCursor c = collabs->Element(i);
      KINEVO_TRY(c.ExpectKeys({"kind", "a", "b", "x", "z", "duration"}));
      auto kind = c.StringAt("kind");
      if (!kind.ok()) return kind.status();
      if (*kind != "handshake") return c.ErrorAt("kind", "expected \"handshake\"");
      Collaboration h;
      auto a = c.StringAt("a");
      if (!a.ok()) return a.status();
      auto b = c.StringAt("b");
      if (!b.ok()) return b.status();
      h.a = *a;
      h.b = *b;
      if (scene->FindCharacter(h.a) < 0)
        return c.ErrorAt("a", "'" + h.a + "' is not a directed character");
      if (scene->FindCharacter(h.b) < 0)
        return c.ErrorAt("b", "'" + h.b + "' is not a directed character");
      if (h.a == h.b) return c.ErrorAt("b", "a character cannot shake its own hand");
      KINEVO_TRY(ReadCoordinate(c, "x", &h.xz.x));
      KINEVO_TRY(ReadCoordinate(c, "z", &h.xz.y));
      KINEVO_TRY(c.OptionalNumber("duration", 0.1, 60.0, &h.duration));
      scene->collaborations.push_back(std::move(h));
    }
  }
  if (auto table = root.Find("table")) KINEVO_TRY(ReadTable(*table, &scene->table));
  return Status::Ok();
}

}  // namespace

const char* AvoidanceName(Avoidance a) {
  return kAvoidanceNames[static_cast<int>(a)];
}
std::optional<Avoidance> ParseAvoidance(std::string_view name) {
  for (int i = 0; i < 3; ++i)
    if (name == kAvoidanceNames[i]) return static_cast<Avoidance>(i);
  return std::nullopt;
}
const char* PropKindName(PropKind k) {
  return kPropNames[static_cast<int>(k)];
}
std::optional<PropKind> ParsePropKind(std::string_view name) {
  for (int i = 0; i < 5; ++i)
    if (name == kPropNames[i]) return static_cast<PropKind>(i);
  return std::nullopt;
}

bool DirectProp::Contains(glm::vec2 p, float margin) const {
  const glm::vec2 d = p - xz;
  const float c = std::cos(yaw), s = std::sin(yaw);
  // Local axes: X = (cos, -sin), Z = (sin, cos) in (x, z), a rotation about +Y.
  const float lx = d.x * c - d.y * s;
  const float lz = d.x * s + d.y * c;
  return std::abs(lx) <= 0.5f * width + margin && std::abs(lz) <= 0.5f * depth + margin;
}

int DirectScene::FindCharacter(std::string_view name) const {
  for (size_t i = 0; i < characters.size(); ++i)
    if (characters[i].character == name) return static_cast<int>(i);
  return -1;
}

Expected<DirectScene> ReadDirectScene(std::string_view text, std::string_view source) {
  auto json = ParseJson(text, source);
  if (!json.ok()) return json.status();
  DirectScene scene;
  KINEVO_TRY(ReadScene(JsonCursor(*json, std::string(source)), &scene));
  return scene;
}

std::string WriteDirectScene(const DirectScene& scene) {
  nlohmann::json root;
  nlohmann::json characters = nlohmann::json::array();
  for (const DirectedCharacter& c : scene.characters) {
    nlohmann::json path = nlohmann::json::array();
    for (const PathPoint& p : c.path) {
      nlohmann::json point = {{"x", p.xz.x}, {"z", p.xz.y}};
      if (p.time >= 0.0f) point["t"] = p.time;
      path.push_back(point);
    }
    characters.push_back({{"character", c.character},
                          {"clip", c.clip},
                          {"path", path},
                          {"speed", c.speed},
                          {"avoidance", AvoidanceName(c.avoidance)},
                          {"priority", c.priority}});
    if (!c.blend.empty()) characters.back()["blend"] = c.blend;
  }
  root["characters"] = characters;
  nlohmann::json props = nlohmann::json::array();
  for (const DirectProp& p : scene.props)
    props.push_back({{"name", p.name},
                     {"kind", PropKindName(p.kind)},
                     {"x", p.xz.x},
                     {"z", p.xz.y},
                     {"yaw", p.yaw},
                     {"width", p.width},
                     {"depth", p.depth},
                     {"height", p.height}});
  root["props"] = props;
  nlohmann::json collabs = nlohmann::json::array();
  for (const Collaboration& h : scene.collaborations)
    collabs.push_back({{"kind", "handshake"},
                       {"a", h.a},
                       {"b", h.b},
                       {"x", h.xz.x},
                       {"z", h.xz.y},
                       {"duration", h.duration}});
  root["collaborations"] = collabs;
  // Only what differs from the default table, so a document stays short and
  // reading it back (default, then these entries) gives the same table.
  const ModeTable def = ModeTable::Default();
  nlohmann::json table = nlohmann::json::object();
  for (int q = 0; q < kModeCount; ++q)
    for (int s = 0; s < kInputCount; ++s)
      if (scene.table.next[q][s] != def.next[q][s])
        table[ModeName(Mode(q))][InputName(Input(s))] = ModeName(scene.table.next[q][s]);
  for (int q = 0; q < kModeCount; ++q)
    if (scene.table.hold[q] != def.hold[q]) table["hold"][ModeName(Mode(q))] = scene.table.hold[q];
  if (!table.empty()) root["table"] = table;
  root["clip_prefix"] = scene.clip_prefix;
  return root.dump();
}

}  // namespace kinevo::core::direct
