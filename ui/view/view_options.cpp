#include "ui/view/view_options.h"

#include "core/base/status_try.h"

namespace kinevo::ui {
namespace {

nlohmann::ordered_json Color(const glm::vec3& c) {
  return nlohmann::ordered_json::array({c.r, c.g, c.b});
}

// An optional [r, g, b] member with each channel in [0, 1].
core::Status OptionalColor(const core::JsonCursor& at, std::string_view key, glm::vec3* out) {
  const std::optional<core::JsonCursor> member = at.Find(key);
  if (!member) return core::Status::Ok();
  if (!member->value().is_array() || member->size() != 3) {
    return member->Error("expected a colour [r, g, b] with channels in [0, 1]");
  }
  glm::vec3 c;
  for (size_t i = 0; i < 3; ++i) {
    const core::JsonCursor channel = member->Element(i);
    core::Expected<double> v = channel.Number();
    if (!v.ok()) return v.status();
    if (!(*v >= 0.0 && *v <= 1.0)) return channel.Error("expected a channel in [0, 1]");
    c[static_cast<int>(i)] = static_cast<float>(*v);
  }
  *out = c;
  return core::Status::Ok();
}

core::Status ReadOnion(const core::JsonCursor& at, OnionSkinOptions* o) {
  KINEVO_TRY(at.ExpectKeys({"enabled", "before", "after", "step", "keyed", "selected_only",
                            "opacity", "past_color", "future_color"}));
  KINEVO_TRY(at.OptionalBool("enabled", &o->enabled));
  KINEVO_TRY(at.OptionalInteger("before", 0, kMaxGhostsPerSide, &o->before));
  KINEVO_TRY(at.OptionalInteger("after", 0, kMaxGhostsPerSide, &o->after));
  KINEVO_TRY(at.OptionalInteger("step", 1, kMaxGhostStep, &o->step));
  KINEVO_TRY(at.OptionalBool("keyed", &o->keyed));
  KINEVO_TRY(at.OptionalBool("selected_only", &o->selected_only));
  KINEVO_TRY(at.OptionalNumber("opacity", 0.01, 1.0, &o->opacity));
  KINEVO_TRY(OptionalColor(at, "past_color", &o->past_color));
  return OptionalColor(at, "future_color", &o->future_color);
}

core::Status ReadPaths(const core::JsonCursor& at, MotionPathOptions* o) {
  KINEVO_TRY(at.ExpectKeys(
      {"enabled", "before", "after", "whole_range", "frame_ticks", "past_color", "future_color"}));
  KINEVO_TRY(at.OptionalBool("enabled", &o->enabled));
  KINEVO_TRY(at.OptionalInteger("before", 0, kMaxPathFramesAround, &o->before));
  KINEVO_TRY(at.OptionalInteger("after", 0, kMaxPathFramesAround, &o->after));
  KINEVO_TRY(at.OptionalBool("whole_range", &o->whole_range));
  KINEVO_TRY(at.OptionalBool("frame_ticks", &o->frame_ticks));
  KINEVO_TRY(OptionalColor(at, "past_color", &o->past_color));
  return OptionalColor(at, "future_color", &o->future_color);
}

}  // namespace

nlohmann::ordered_json ViewOptionsToJson(const ViewOptions& v) {
  nlohmann::ordered_json onion;
  onion["enabled"] = v.onion.enabled;
  onion["before"] = v.onion.before;
  onion["after"] = v.onion.after;
  onion["step"] = v.onion.step;
  onion["keyed"] = v.onion.keyed;
  onion["selected_only"] = v.onion.selected_only;
  onion["opacity"] = v.onion.opacity;
  onion["past_color"] = Color(v.onion.past_color);
  onion["future_color"] = Color(v.onion.future_color);
  nlohmann::ordered_json paths;
  paths["enabled"] = v.paths.enabled;
  paths["before"] = v.paths.before;
  paths["after"] = v.paths.after;
  paths["whole_range"] = v.paths.whole_range;
  paths["frame_ticks"] = v.paths.frame_ticks;
  paths["past_color"] = Color(v.paths.past_color);
  paths["future_color"] = Color(v.paths.future_color);
  nlohmann::ordered_json j;
  j["onion"] = std::move(onion);
  j["paths"] = std::move(paths);
  return j;
}

core::Status ViewOptionsFromJson(const core::JsonCursor& at, ViewOptions* options) {
  KINEVO_TRY(at.ExpectKeys({"onion", "paths"}));
  // Read into a copy: a file that fails half way leaves *options as it was.
  ViewOptions v = *options;
  if (std::optional<core::JsonCursor> onion = at.Find("onion")) {
    KINEVO_TRY(ReadOnion(*onion, &v.onion));
  }
  if (std::optional<core::JsonCursor> paths = at.Find("paths")) {
    KINEVO_TRY(ReadPaths(*paths, &v.paths));
  }
  *options = v;
  return core::Status::Ok();
}

}  // namespace kinevo::ui
