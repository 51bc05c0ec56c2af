#include "learn/mogen/memory_file.h"

#include <cmath>

#include <nlohmann/json.hpp>

#include "core/base/atomic_file.h"
#include "core/base/json_reader.h"

namespace kinevo::learn::mogen {
namespace {

using core::Expected;
using core::JsonCursor;
using core::Status;
using nlohmann::json;

constexpr const char* kFormat = "kinevo-mogen-memory";
constexpr int kVersion = 2;  // 2: the window match's settings and "replay"
constexpr size_t kMaxFileBytes = size_t{1} << 30;

json SettingsToJson(const GeneratorSettings& s) {
  return {{"maxlen", s.maxlen},
          {"sigma", s.sigma},
          {"maxima", s.maxima},
          {"group_ratio", s.group_ratio},
          {"relation_weight", s.relation_weight},
          {"persistence", s.persistence},
          {"attention_decay", s.attention_decay},
          {"attention_keys", s.attention_keys},
          {"driven_weight", s.driven_weight},
          {"balance_driven", s.balance_driven},
          {"rule", StepRuleName(s.rule)},
          {"blend_decay", s.blend_decay},
          {"max_segment_length", s.max_segment_length},
          {"max_segments", s.max_segments},
          {"max_occurrences", s.max_occurrences},
          {"st1_occurrences", s.st1_occurrences},
          {"window", s.window},
          {"blend", s.blend},
          {"max_span", s.max_span}};
}

}  // namespace

std::string MemoryToJson(const Generator& g) {
  const Generator::State s = g.SaveState();
  const size_t n = static_cast<size_t>(g.channel_count());
  json doc = {{"format", kFormat}, {"version", kVersion}};
  doc["settings"] = SettingsToJson(g.settings());
  json channels = json::array();
  for (const DimChannel& c : g.channels()) {
    channels.push_back({{"name", c.name}, {"tolerance", c.tolerance}});
  }
  doc["channels"] = std::move(channels);
  doc["steps"] = s.steps;
  json recent = json::array();
  for (int f = 0; f < s.recent_count; ++f) {
    recent.push_back(
        std::vector<float>(s.recent_frames.begin() + static_cast<std::ptrdiff_t>(f * n),
                           s.recent_frames.begin() + static_cast<std::ptrdiff_t>((f + 1) * n)));
  }
  doc["recent"] = std::move(recent);
  doc["driven"] = s.driven;
  json state = json::array();
  for (size_t i = 0; i < n; ++i) {
    const SegmentMemory& m = s.memory[i];
    json segments = json::array();
    for (const SegmentMemory::Segment& seg : m.segments()) {
      if (seg.starts.empty()) {
        segments.push_back(nullptr);
        continue;
      }
      segments.push_back({{"values", seg.values},
                          {"direction", seg.direction},
                          {"hits", seg.hits},
                          {"starts", seg.starts}});
    }
    json attention = json::array();
    for (const AttentionKey& k : s.attention[i]) attention.push_back({k.time, k.value});
    const std::span<const float> open = m.open_values();
    state.push_back({{"segments", std::move(segments)},
                     {"open",
                      {{"start", m.open_start()},
                       {"direction", m.open_direction()},
                       {"values", std::vector<float>(open.begin(), open.end())}}},
                     {"attention", std::move(attention)},
                     {"selected", s.selected[i]},
                     {"offset", s.offset[i]},
                     {"jumped", s.jumped[i]},
                     {"bends", s.bends[i]},
                     {"last_bend", s.last_bend[i]}});
  }
  doc["state"] = std::move(state);
  json relation = json::array();
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n; ++j) {
      if (s.co_bends[i * n + j] != 0) relation.push_back({i, j, s.co_bends[i * n + j]});
    }
  }
  doc["relation"] = std::move(relation);
  json groups = json::array();
  for (const AttentionGroup& gr : s.groups) {
    groups.push_back({{"time", gr.time},
                      {"area", gr.area},
                      {"continued", gr.continued},
                      {"channels", gr.channels}});
  }
  doc["groups"] = std::move(groups);
  json replay = json::array();
  for (const ReplayTime& p : s.replay) replay.push_back({p.time, p.weight, p.distance});
  doc["replay"] = std::move(replay);
  return doc.dump();
}

Status SaveMemory(const Generator& generator, const std::string& path) {
  return core::WriteFileAtomic(path, MemoryToJson(generator), /*keep_backup=*/false);
}

namespace {

// A JSON array of at most `max` entries at cursor c.
Status ArrayUpTo(const JsonCursor& c, size_t min, size_t max, std::string_view what) {
  if (Status s = c.ExpectArray(); !s) return s;
  if (c.size() < min || c.size() > max) {
    return c.Error("expected " + std::to_string(min) + " to " + std::to_string(max) + " " +
                   std::string(what) + ", got " + std::to_string(c.size()));
  }
  return Status::Ok();
}

Status ReadFloats(const JsonCursor& c, size_t min, size_t max, std::vector<float>* out) {
  if (Status s = ArrayUpTo(c, min, max, "values"); !s) return s;
  out->resize(c.size());
  for (size_t k = 0; k < c.size(); ++k) {
    auto v = c.Element(k).Number();
    if (!v) return v.status();
    if (!std::isfinite(*v) || std::fabs(*v) > 3.0e38) {
      return c.Element(k).Error("expected a finite number");
    }
    (*out)[k] = static_cast<float>(*v);
  }
  return Status::Ok();
}

// Version 1 files come from before the driven-window match: they read as
// the generator that wrote them (window 0, blend 1, ST1 over every
// remembered occurrence), so they continue as they did.
Status ReadSettings(const JsonCursor& c, int64_t version, GeneratorSettings* s) {
  if (version == 1) {
    s->window = 0;
    s->blend = 1;
    s->st1_occurrences = 1024;
  }
  if (Status st = c.ExpectKeys({"maxlen", "sigma", "maxima", "group_ratio", "relation_weight",
                                "persistence", "attention_decay", "attention_keys", "driven_weight",
                                "balance_driven", "rule", "blend_decay", "max_segment_length",
                                "max_segments", "max_occurrences", "st1_occurrences", "window",
                                "blend", "max_span"});
      !st) {
    return st;
  }
  Status st;
  if (!(st = c.OptionalInteger("maxlen", 0, 64, &s->maxlen))) return st;
  if (!(st = c.OptionalNumber("sigma", 0.25, 8.0, &s->sigma))) return st;
  if (!(st = c.OptionalInteger("maxima", 1, 64, &s->maxima))) return st;
  if (!(st = c.OptionalNumber("group_ratio", 1e-6, 1.0, &s->group_ratio))) return st;
  if (!(st = c.OptionalNumber("relation_weight", 0.0, 100.0, &s->relation_weight))) return st;
  if (!(st = c.OptionalNumber("persistence", 0.0, 100.0, &s->persistence))) return st;
  if (!(st = c.OptionalNumber("attention_decay", 0.0, 0.999, &s->attention_decay))) return st;
  if (!(st = c.OptionalInteger("attention_keys", 1, 64, &s->attention_keys))) return st;
  if (!(st = c.OptionalNumber("driven_weight", 0.0, 100.0, &s->driven_weight))) return st;
  if (!(st = c.OptionalBool("balance_driven", &s->balance_driven))) return st;
  if (!(st = c.OptionalNumber("blend_decay", 0.0, 0.999, &s->blend_decay))) return st;
  if (!(st = c.OptionalInteger("max_segment_length", 2, 1024, &s->max_segment_length))) return st;
  if (!(st = c.OptionalInteger("max_segments", 1, 65536, &s->max_segments))) return st;
  if (!(st = c.OptionalInteger("max_occurrences", 1, 1024, &s->max_occurrences))) return st;
  if (!(st = c.OptionalInteger("window", 0, 64, &s->window))) return st;
  if (!(st = c.OptionalInteger("blend", 1, 16, &s->blend))) return st;
  s->st1_occurrences = std::min(s->st1_occurrences, s->max_occurrences);
  if (!(st = c.OptionalInteger("st1_occurrences", 1, s->max_occurrences, &s->st1_occurrences))) {
    return st;
  }
  if (!(st = c.OptionalInteger("max_span", 16, int64_t{1} << 22, &s->max_span))) return st;
  std::string rule = StepRuleName(s->rule);
  if (!(st = c.OptionalString("rule", &rule))) return st;
  if (!ParseStepRule(rule, &s->rule)) {
    return c.ErrorAt("rule", "expected \"copy\", \"velocity\" or \"blend\", got \"" + rule + "\"");
  }
  if (std::string why = ValidateSettings(*s); !why.empty()) return c.Error(why);
  return Status::Ok();
}

Status ReadChannelState(const JsonCursor& c, const GeneratorSettings& settings, float tolerance,
                        int64_t steps, size_t index, Generator::State* state) {
  if (Status st = c.ExpectKeys(
          {"segments", "open", "attention", "selected", "offset", "jumped", "bends", "last_bend"});
      !st) {
    return st;
  }
  SegmentLimits limits;
  limits.tolerance = tolerance;
  limits.max_length = settings.max_segment_length;
  limits.max_segments = settings.max_segments;
  limits.max_occurrences = settings.max_occurrences;
  limits.max_span = settings.max_span;

  auto segs = c.Member("segments");
  if (!segs) return segs.status();
  // Free slots are kept (as null) so lookups visit segments in the order the
  // generator did; a memory never holds more slots than twice its limit.
  if (Status st =
          ArrayUpTo(*segs, 0, 2 * static_cast<size_t>(settings.max_segments) + 1, "segment slots");
      !st) {
    return st;
  }
  std::vector<SegmentMemory::Segment> segments(segs->size());
  for (size_t k = 0; k < segs->size(); ++k) {
    const JsonCursor e = segs->Element(k);
    if (e.value().is_null()) continue;
    if (Status st = e.ExpectKeys({"values", "direction", "hits", "starts"}); !st) return st;
    SegmentMemory::Segment& seg = segments[k];
    auto values = e.Member("values");
    if (!values) return values.status();
    if (Status st = ReadFloats(*values, 2, static_cast<size_t>(settings.max_segment_length) + 1,
                               &seg.values);
        !st) {
      return st;
    }
    auto dir = e.IntegerAt("direction", -1, 1);
    if (!dir) return dir.status();
    seg.direction = static_cast<int8_t>(*dir);
    auto hits = e.IntegerAt("hits", 0, int64_t{1} << 62);
    if (!hits) return hits.status();
    seg.hits = *hits;
    auto starts = e.Member("starts");
    if (!starts) return starts.status();
    if (Status st = ArrayUpTo(*starts, 1, static_cast<size_t>(settings.max_occurrences), "starts");
        !st) {
      return st;
    }
    for (size_t j = 0; j < starts->size(); ++j) {
      auto t = starts->Element(j).Integer(0, steps);
      if (!t) return t.status();
      seg.starts.push_back(*t);
    }
  }
  auto open = c.Member("open");
  if (!open) return open.status();
  if (Status st = open->ExpectKeys({"start", "direction", "values"}); !st) return st;
  auto open_start = open->IntegerAt("start", 0, std::max<int64_t>(steps, 0));
  if (!open_start) return open_start.status();
  auto open_dir = open->IntegerAt("direction", -1, 1);
  if (!open_dir) return open_dir.status();
  auto open_values_at = open->Member("values");
  if (!open_values_at) return open_values_at.status();
  std::vector<float> open_values;
  if (Status st = ReadFloats(*open_values_at, 0,
                             static_cast<size_t>(settings.max_segment_length) + 1, &open_values);
      !st) {
    return st;
  }
  std::string why;
  std::optional<SegmentMemory> memory =
      SegmentMemory::FromParts(limits, std::move(segments), *open_start, std::move(open_values),
                               static_cast<int>(*open_dir), steps, &why);
  if (!memory) return c.ErrorAt("segments", why);
  state->memory.push_back(std::move(*memory));

  auto attention = c.Member("attention");
  if (!attention) return attention.status();
  if (Status st =
          ArrayUpTo(*attention, 0, static_cast<size_t>(settings.attention_keys), "attention keys");
      !st) {
    return st;
  }
  std::vector<AttentionKey> keys;
  for (size_t k = 0; k < attention->size(); ++k) {
    const JsonCursor e = attention->Element(k);
    if (Status st = ArrayUpTo(e, 2, 2, "numbers ([time, value])"); !st) return st;
    auto t = e.Element(0).Number();
    if (!t) return t.status();
    auto v = e.Element(1).Number();
    if (!v) return v.status();
    if (!std::isfinite(*t) || !std::isfinite(*v)) return e.Error("expected finite numbers");
    keys.push_back({*t, static_cast<float>(*v)});
  }
  state->attention.push_back(std::move(keys));
  auto selected = c.NumberAt("selected");
  if (!selected) return selected.status();
  if (!std::isfinite(*selected) || *selected < -1.0 || *selected > static_cast<double>(steps)) {
    return c.ErrorAt("selected", "expected a step in [-1, " + std::to_string(steps) + "]");
  }
  state->selected.push_back(*selected);
  auto offset = c.NumberAt("offset");
  if (!offset) return offset.status();
  if (!std::isfinite(*offset)) return c.ErrorAt("offset", "expected a finite number");
  state->offset.push_back(static_cast<float>(*offset));
  auto jumped = c.IntegerAt("jumped", 0, 1);
  if (!jumped) return jumped.status();
  state->jumped.push_back(static_cast<uint8_t>(*jumped));
  auto bends = c.IntegerAt("bends", 0, UINT32_MAX);
  if (!bends) return bends.status();
  state->bends.push_back(static_cast<uint32_t>(*bends));
  auto last_bend = c.IntegerAt("last_bend", -1000, steps);
  if (!last_bend) return last_bend.status();
  state->last_bend.push_back(*last_bend);
  (void)index;
  return Status::Ok();
}

}  // namespace

Expected<std::unique_ptr<Generator>> MemoryFromJson(std::string_view text,
                                                    const std::string& source) {
  auto parsed = core::ParseJson(text, source);
  if (!parsed) return parsed.status();
  const JsonCursor root(*parsed, source);
  if (Status st = root.ExpectKeys({"format", "version", "settings", "channels", "steps", "recent",
                                   "driven", "state", "relation", "groups", "replay"});
      !st) {
    return st;
  }
  auto format = root.StringAt("format");
  if (!format) return format.status();
  if (*format != kFormat) {
    return root.ErrorAt("format",
                        "expected \"" + std::string(kFormat) + "\", got \"" + *format + "\"");
  }
  auto version = root.IntegerAt("version", 1, kVersion);
  if (!version) return version.status();

  GeneratorSettings settings;
  auto settings_at = root.Member("settings");
  if (!settings_at) return settings_at.status();
  if (Status st = ReadSettings(*settings_at, *version, &settings); !st) return st;
  if (*version == 1) settings.st1_occurrences = settings.max_occurrences;

  auto channels_at = root.Member("channels");
  if (!channels_at) return channels_at.status();
  if (Status st = ArrayUpTo(*channels_at, 1, kMaxChannels, "channels"); !st) return st;
  std::vector<DimChannel> channels;
  for (size_t i = 0; i < channels_at->size(); ++i) {
    const JsonCursor e = channels_at->Element(i);
    if (Status st = e.ExpectKeys({"name", "tolerance"}); !st) return st;
    DimChannel c;
    auto name = e.StringAt("name");
    if (!name) return name.status();
    c.name = *name;
    auto tol = e.NumberAt("tolerance");
    if (!tol) return tol.status();
    if (!(*tol >= 0.0 && *tol <= 1e6))
      return e.ErrorAt("tolerance", "expected a number in [0, 1e6]");
    c.tolerance = static_cast<float>(*tol);
    channels.push_back(std::move(c));
  }
  const size_t n = channels.size();

  auto steps = root.IntegerAt("steps", 0, int64_t{1} << 52);
  if (!steps) return steps.status();
  Generator::State state;
  state.steps = *steps;

  auto recent = root.Member("recent");
  if (!recent) return recent.status();
  const size_t max_recent = static_cast<size_t>(settings.maxlen) + 2;
  const size_t want_recent =
      static_cast<size_t>(std::min<int64_t>(*steps, static_cast<int64_t>(max_recent)));
  if (Status st = ArrayUpTo(*recent, want_recent, want_recent, "frames"); !st) return st;
  for (size_t f = 0; f < recent->size(); ++f) {
    std::vector<float> frame;
    if (Status st = ReadFloats(recent->Element(f), n, n, &frame); !st) return st;
    state.recent_frames.insert(state.recent_frames.end(), frame.begin(), frame.end());
  }
  state.recent_count = static_cast<int>(recent->size());

  auto driven = root.Member("driven");
  if (!driven) return driven.status();
  if (Status st = ArrayUpTo(*driven, n, n, "flags"); !st) return st;
  for (size_t i = 0; i < n; ++i) {
    auto d = driven->Element(i).Integer(0, 1);
    if (!d) return d.status();
    state.driven.push_back(static_cast<uint8_t>(*d));
  }

  auto state_at = root.Member("state");
  if (!state_at) return state_at.status();
  if (Status st = ArrayUpTo(*state_at, n, n, "channel states"); !st) return st;
  for (size_t i = 0; i < n; ++i) {
    if (Status st = ReadChannelState(state_at->Element(i), settings, channels[i].tolerance, *steps,
                                     i, &state);
        !st) {
      return st;
    }
  }

  auto relation = root.Member("relation");
  if (!relation) return relation.status();
  if (Status st = ArrayUpTo(*relation, 0, n * n, "entries"); !st) return st;
  state.co_bends.assign(n * n, 0);
  for (size_t k = 0; k < relation->size(); ++k) {
    const JsonCursor e = relation->Element(k);
    if (Status st = ArrayUpTo(e, 3, 3, "numbers ([i, j, count])"); !st) return st;
    auto i = e.Element(0).Integer(0, static_cast<int64_t>(n) - 1);
    if (!i) return i.status();
    auto j = e.Element(1).Integer(0, static_cast<int64_t>(n) - 1);
    if (!j) return j.status();
    auto count = e.Element(2).Integer(0, UINT32_MAX);
    if (!count) return count.status();
    state.co_bends[static_cast<size_t>(*i) * n + static_cast<size_t>(*j)] =
        static_cast<uint32_t>(*count);
  }

  auto groups = root.Member("groups");
  if (!groups) return groups.status();
  if (Status st = ArrayUpTo(*groups, 0, n, "groups"); !st) return st;
  for (size_t k = 0; k < groups->size(); ++k) {
    const JsonCursor e = groups->Element(k);
    if (Status st = e.ExpectKeys({"time", "area", "continued", "channels"}); !st) return st;
    AttentionGroup g;
    auto t = e.NumberAt("time");
    if (!t) return t.status();
    auto area = e.NumberAt("area");
    if (!area) return area.status();
    if (!std::isfinite(*t) || !std::isfinite(*area)) return e.Error("expected finite numbers");
    g.time = *t;
    g.area = static_cast<float>(*area);
    auto cont = e.Member("continued");
    if (!cont) return cont.status();
    auto b = cont->Bool();
    if (!b) return b.status();
    g.continued = *b;
    auto members = e.Member("channels");
    if (!members) return members.status();
    if (Status st = ArrayUpTo(*members, 1, n, "channels"); !st) return st;
    for (size_t j = 0; j < members->size(); ++j) {
      auto c = members->Element(j).Integer(0, static_cast<int64_t>(n) - 1);
      if (!c) return c.status();
      g.channels.push_back(static_cast<int>(*c));
    }
    state.groups.push_back(std::move(g));
  }

  // "replay" (version 2): where the driven channels last chose to replay.
  if (root.Has("replay")) {
    auto replay = root.Member("replay");
    if (!replay) return replay.status();
    if (Status st = ArrayUpTo(*replay, 0, static_cast<size_t>(settings.blend), "replay places");
        !st) {
      return st;
    }
    for (size_t k = 0; k < replay->size(); ++k) {
      const JsonCursor e = replay->Element(k);
      if (Status st = ArrayUpTo(e, 3, 3, "numbers (time, weight, distance)"); !st) return st;
      double v[3];
      for (size_t j = 0; j < 3; ++j) {
        auto x = e.Element(j).Number();
        if (!x) return x.status();
        if (!std::isfinite(*x) || std::fabs(*x) > 3.0e38) {
          return e.Element(j).Error("expected a finite number");
        }
        v[j] = *x;
      }
      if (v[0] < 0.0 || v[0] >= static_cast<double>(*steps)) {
        return e.Element(0).Error("expected a step in [0, " + std::to_string(*steps) + ")");
      }
      state.replay.push_back({v[0], static_cast<float>(v[1]), static_cast<float>(v[2])});
    }
  }

  auto generator = std::make_unique<Generator>(std::move(channels), settings);
  generator->LoadState(std::move(state));
  return generator;
}

Expected<std::unique_ptr<Generator>> LoadMemory(const std::string& path) {
  auto text = core::ReadFile(path, kMaxFileBytes);
  if (!text) return text.status();
  return MemoryFromJson(*text, path);
}

}  // namespace kinevo::learn::mogen
