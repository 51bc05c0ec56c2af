// Project -> JSON text for .kinevo files (layout in docs/FILE_FORMAT.md).
//
// Sections:
//   2. JsonWriter: a streaming pretty-printer whose float text round-trips
//   3. Project -> JSON
// (section 1, the enum names, is core/project/project_format.h; 4-5 are
// project_reader.cpp, 6 is project_io.cpp)
//
// Writing does not go through a JSON DOM: the writer streams text so that the
// layout (one key per line, small vectors inline) and the float text are
// ours.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "core/base/json_reader.h"
#include "core/project/project_format.h"
#include "core/project/project_io.h"
#include "core/project/sample_block.h"

namespace kinevo::core::project_format {
namespace {

// ---------------------------------------------------------------------------
// 2. JsonWriter

// Strict UTF-8 (no overlong forms, no surrogates, nothing above U+10FFFF), as
// the JSON parser demands when the file is read back.
bool IsValidUtf8(std::string_view s) {
  size_t i = 0;
  const size_t n = s.size();
  while (i < n) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    int extra = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // allowed range of the first continuation byte
    if (c >= 0xC2 && c <= 0xDF) {
      extra = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      extra = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      extra = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (i + extra >= n) return false;  // truncated sequence
    for (int k = 1; k <= extra; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (k == 1 ? (b < lo || b > hi) : (b < 0x80 || b > 0xBF)) return false;
    }
    i += 1 + extra;
  }
  return true;
}

// Appends s as a JSON string literal. Bytes of invalid UTF-8 become U+FFFD so
// the text stays parseable (the writer reports them as an issue first).
void AppendQuoted(std::string& out, std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  const bool valid = IsValidUtf8(s);
  out += '"';
  size_t plain = 0;  // start of the run of bytes that need no escaping
  for (size_t i = 0; i < s.size(); ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c != '"' && c != '\\' && (c < 0x80 || valid)) continue;
    out.append(s.data() + plain, i - plain);
    plain = i + 1;
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\f':
        out += "\\f";
        break;
      default:
        if (c < 0x20) {
          out += "\\u00";
          out += kHex[c >> 4];
          out += kHex[c & 15];
        } else {
          out += "\xEF\xBF\xBD";  // a byte of invalid UTF-8
        }
    }
  }
  out.append(s.data() + plain, s.size() - plain);
  out += '"';
}

// Appends the shortest text that reads back as exactly `v` (finite). The
// reader parses numbers as double and rounds to float, so the shortest float
// text is kept only when that double rounding gives v back; otherwise the
// exact double value of v is written (17 digits), which always does. -0 is
// written "-0.0" because a JSON parser reads "-0" as the integer 0.
void AppendFloat(std::string& out, float v) {
  if (v == 0.0f) {
    out += std::signbit(v) ? "-0.0" : "0";
    return;
  }
  char buf[64];
  auto result = std::to_chars(buf, buf + sizeof(buf), v);
  double back = 0.0;
  std::from_chars(buf, result.ptr, back);
  if (static_cast<float>(back) != v) {
    result = std::to_chars(buf, buf + sizeof(buf), static_cast<double>(v));
  }
  out.append(buf, result.ptr);
}

enum class Layout { kBlock, kInline };

// Streams pretty-printed JSON: block containers put each member on its own
// line (indented two spaces per level), inline containers and everything
// inside them stay on one line. Also notes the first value that would not
// read back exactly (a non-finite float, invalid UTF-8) with its JSON pointer.
class JsonWriter {
 public:
  explicit JsonWriter(std::string& out) : out_(out) {}

  void BeginObject(Layout layout = Layout::kBlock) {
    BeforeValue();
    Push(false, layout);
    out_ += '{';
  }
  void EndObject() { Pop('}'); }
  void BeginArray(Layout layout = Layout::kBlock) {
    BeforeValue();
    Push(true, layout);
    out_ += '[';
  }
  void EndArray() { Pop(']'); }

  // Starts an object member; the next value written is its value.
  void Key(std::string_view key) {
    Frame& f = stack_.back();
    assert(!f.array);
    Separate(f);
    f.key = key;
    AppendQuoted(out_, key);
    out_ += ": ";
  }

  void Float(float v) {
    BeforeValue();
    if (std::isfinite(v)) {
      AppendFloat(out_, v);
    } else {
      Note(std::isnan(v) ? "is NaN, not a number a file can hold" : "is infinite");
      out_ += "null";
    }
  }
  void Int(long long v) {
    BeforeValue();
    out_ += std::to_string(v);
  }
  void Bool(bool v) {
    BeforeValue();
    out_ += v ? "true" : "false";
  }
  void String(std::string_view s) {
    BeforeValue();
    if (!IsValidUtf8(s)) Note("is not valid UTF-8 text");
    AppendQuoted(out_, s);
  }

  // A value that is already JSON text (an extension document, compact),
  // written as it is.
  void Raw(std::string_view json_text) {
    BeforeValue();
    out_ += json_text;
  }

  // Convenience: "key": value.
  void Field(std::string_view key, float v) {
    Key(key);
    Float(v);
  }
  void Field(std::string_view key, int v) {
    Key(key);
    Int(v);
  }
  void Field(std::string_view key, bool v) {
    Key(key);
    Bool(v);
  }
  void Field(std::string_view key, std::string_view v) {
    Key(key);
    String(v);
  }
  void Field(std::string_view key, const std::string& v) {
    Key(key);
    String(v);
  }
  void Field(std::string_view key, const char* v) {
    Key(key);
    String(v);
  }
  void Floats(std::string_view key, std::initializer_list<float> values) {
    Key(key);
    BeginArray(Layout::kInline);
    for (float v : values) Float(v);
    EndArray();
  }

  // "<pointer> <problem>" for the first value that would not read back, or "".
  const std::string& issue() const { return issue_; }

 private:
  struct Frame {
    bool array = false;
    bool inline_layout = false;
    size_t count = 0;      // members / elements started so far
    std::string_view key;  // the current member's key (objects)
  };

  void Push(bool array, Layout layout) {
    const bool in = layout == Layout::kInline || (!stack_.empty() && stack_.back().inline_layout);
    stack_.push_back({array, in, 0, {}});
  }
  void Pop(char close) {
    const Frame f = stack_.back();
    stack_.pop_back();
    if (f.count > 0 && !f.inline_layout) NewLine(stack_.size());
    out_ += close;
  }
  void Separate(Frame& f) {
    if (f.count > 0) out_ += ',';
    if (f.inline_layout) {
      if (f.count > 0) out_ += ' ';
    } else {
      NewLine(stack_.size());
    }
    ++f.count;
  }
  void BeforeValue() {
    if (!stack_.empty() && stack_.back().array) Separate(stack_.back());
  }
  void NewLine(size_t depth) {
    out_ += '\n';
    out_.append(2 * depth, ' ');
  }
  void Note(std::string_view problem) {
    if (!issue_.empty()) return;
    for (const Frame& f : stack_) {
      issue_ += '/';
      issue_ += f.array ? std::to_string(f.count - 1) : JsonPointerToken(f.key);
    }
    issue_ += ' ';
    issue_ += problem;
  }

  std::string& out_;
  std::vector<Frame> stack_;
  std::string issue_;
};

// ---------------------------------------------------------------------------
// 3. Project -> JSON

void WriteVec2(JsonWriter& w, std::string_view key, const glm::vec2& v) {
  w.Floats(key, {v.x, v.y});
}
void WriteVec3(JsonWriter& w, std::string_view key, const glm::vec3& v) {
  w.Floats(key, {v.x, v.y, v.z});
}
// Quaternions as [x, y, z, w], as glTF stores them.
void WriteQuat(JsonWriter& w, std::string_view key, const glm::quat& q) {
  w.Floats(key, {q.x, q.y, q.z, q.w});
}

void WriteSkeleton(JsonWriter& w, const Skeleton& skeleton) {
  // Each joint lists its DOFs in global-index order. AddJoint gives a joint's
  // DOFs consecutive indices in list order, joint after joint, so reading the
  // joints back in order reproduces every DOF index.
  std::vector<std::vector<int>> dofs_of(skeleton.JointCount());
  for (int d = 0; d < skeleton.DofCount(); ++d) {
    const int j = skeleton.dof(d).joint;
    if (j >= 0 && j < skeleton.JointCount()) dofs_of[j].push_back(d);
  }
  w.BeginObject();
  w.Key("joints");
  w.BeginArray();
  for (int j = 0; j < skeleton.JointCount(); ++j) {
    const Joint& joint = skeleton.joint(j);
    w.BeginObject();
    w.Field("name", joint.name);
    w.Field("parent", joint.parent);
    WriteVec3(w, "rest_translation", joint.rest_translation);
    WriteQuat(w, "rest_rotation", joint.rest_rotation);
    w.Field("order", NameOf(kRotationOrders, joint.order));
    w.Key("dofs");
    w.BeginArray();
    for (int d : dofs_of[j]) {
      const Dof& dof = skeleton.dof(d);
      w.BeginObject(Layout::kInline);
      w.Field("name", dof.name);
      w.Field("kind", NameOf(kDofKinds, dof.kind));
      w.Field("min", dof.min);
      w.Field("max", dof.max);
      w.Field("default", dof.default_value);
      w.EndObject();
    }
    w.EndArray();
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

void WriteScene(JsonWriter& w, const Scene& scene) {
  w.BeginObject();
  w.Key("nodes");
  w.BeginArray();
  for (const Node& n : scene.nodes) {
    w.BeginObject();
    w.Field("name", n.name);
    w.Field("parent", n.parent);
    w.Field("kind", NameOf(kNodeKinds, n.kind));
    w.Field("payload", n.payload);
    WriteVec3(w, "position", n.position);
    WriteQuat(w, "rotation", n.rotation);
    WriteVec3(w, "scale", n.scale);
    WriteVec3(w, "pivot", n.pivot);
    w.Field("visible", n.visible);
    w.EndObject();
  }
  w.EndArray();

  w.Key("characters");
  w.BeginArray();
  for (const Character& c : scene.characters) {
    w.BeginObject();
    w.Field("name", c.name);
    w.Field("node", c.node);
    w.Key("skeleton");
    WriteSkeleton(w, c.skeleton);
    w.EndObject();
  }
  w.EndArray();

  w.Key("props");
  w.BeginArray();
  for (const Prop& p : scene.props) {
    w.BeginObject();
    w.Field("name", p.name);
    w.Field("node", p.node);
    w.Field("kind", NameOf(kPropKinds, p.kind));
    WriteVec3(w, "size", p.size);
    w.EndObject();
  }
  w.EndArray();

  w.Key("cameras");
  w.BeginArray();
  for (const Camera& c : scene.cameras) {
    w.BeginObject();
    w.Field("name", c.name);
    w.Field("node", c.node);
    w.Field("fov_y", c.fov_y);
    w.Field("near_plane", c.near_plane);
    w.Field("far_plane", c.far_plane);
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

void WriteModifiers(JsonWriter& w, const std::vector<Modifier>& stack) {
  w.Key("modifiers");
  w.BeginArray();
  for (const Modifier& m : stack) {
    w.BeginObject(Layout::kInline);
    w.Field("kind", ModifierKindName(m));
    if (m.muted) w.Field("muted", true);
    if (const auto* n = std::get_if<NoiseModifier>(&m.params)) {
      w.Field("amplitude", n->amplitude);
      w.Field("scale", n->scale);
      w.Field("phase", n->phase);
      w.Field("seed", n->seed);
    } else if (const auto* c = std::get_if<CyclesModifier>(&m.params)) {
      w.Field("before", NameOf(kCycleModes, c->before));
      w.Field("after", NameOf(kCycleModes, c->after));
    } else if (const auto* e = std::get_if<EnvelopeModifier>(&m.params)) {
      w.Field("reference", e->reference);
      w.Key("points");
      w.BeginArray(Layout::kInline);
      for (const EnvelopePoint& p : e->points) {
        w.BeginArray(Layout::kInline);
        w.Float(p.time);
        w.Float(p.scale);
        w.EndArray();
      }
      w.EndArray();
    } else if (const auto* st = std::get_if<SteppedModifier>(&m.params)) {
      w.Field("step", st->step);
      w.Field("offset", st->offset);
    } else if (const auto* g = std::get_if<GeneratorModifier>(&m.params)) {
      w.Key("coefficients");
      w.BeginArray(Layout::kInline);
      for (float c : g->coefficients) w.Float(c);
      w.EndArray();
      w.Field("additive", g->additive);
    }
    w.EndObject();
  }
  w.EndArray();
}

// "keys": one inline object per key.
void WriteKeys(JsonWriter& w, const Curve& curve) {
  w.Key("keys");
  w.BeginArray();
  for (const Key& k : curve.keys()) {
    // Every field is written, whatever the interpolation, so that a key
    // reads back equal (Key::operator== compares them all).
    w.BeginObject(Layout::kInline);
    w.Field("time", k.time);
    w.Field("value", k.value);
    w.Field("interpolation", NameOf(kInterpolations, k.interpolation));
    w.Field("easing", EasingName(k.easing));
    w.Field("left_type", NameOf(kHandleTypes, k.left_type));
    WriteVec2(w, "left_handle", k.left_handle);
    w.Field("right_type", NameOf(kHandleTypes, k.right_type));
    WriteVec2(w, "right_handle", k.right_handle);
    w.EndObject();
  }
  w.EndArray();
}

void WriteClip(JsonWriter& w, const Clip& clip) {
  w.BeginObject();
  w.Field("name", clip.name);
  w.Field("character", clip.character);
  w.Field("duration", clip.duration);
  w.Field("frame_rate", clip.frame_rate);
  w.Field("loop", clip.loop);
  if (!clip.label.empty()) w.Field("label", clip.label);  // optional: unlabelled clips omit it
  if (clip.feel != 0) w.Field("feel", clip.feel);         // optional: unrated clips omit it
  w.Key("channels");
  w.BeginArray();
  for (const Channel& ch : clip.channels) {
    w.BeginObject();
    w.Field("target", ch.target);
    w.Field("kind", NameOf(kChannelKinds, ch.kind));
    w.Field("extrapolation", NameOf(kExtrapolations, ch.curve.extrapolation()));
    if (const BlockKind block = BlockKindOf(ch.curve, clip.frame_rate); block != BlockKind::kNone) {
      // A capture's plain linear keys, as binary (sample_block.h).
      w.Field("block", EncodeBlock(ch.curve, block));
    } else {
      WriteKeys(w, ch.curve);
    }
    if (!ch.modifiers.empty()) WriteModifiers(w, ch.modifiers);  // optional: most have none
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

void WriteTimeline(JsonWriter& w, const Timeline& tl) {
  w.BeginObject();
  w.Field("start", tl.start);
  w.Field("end", tl.end);
  w.Field("frame_rate", tl.frame_rate);
  w.Field("mode", NameOf(kPlayModes, tl.mode));
  w.Key("tracks");
  w.BeginArray();
  for (const Track& track : tl.tracks) {
    w.BeginObject();
    w.Field("name", track.name);
    w.Field("character", track.character);
    w.Field("weight", track.weight);
    w.Field("mute", track.mute);
    w.Key("strips");
    w.BeginArray();
    for (const ClipStrip& s : track.strips) {
      w.BeginObject();
      w.Field("clip", s.clip);
      w.Field("start", s.start);
      w.Field("offset", s.offset);
      w.Field("length", s.length);
      w.Field("speed", s.speed);
      w.Field("blend_in", s.blend_in);
      w.Field("blend_out", s.blend_out);
      w.Field("loop_clip", s.loop_clip);
      w.EndObject();
    }
    w.EndArray();
    w.EndObject();
  }
  w.EndArray();
  w.EndObject();
}

}  // namespace

std::string WriteProject(const Project& project, std::string* issue) {
  // Reserving the whole text up front saves the copies of a growing string:
  // a key line is about 240 bytes, everything else is small beside the keys.
  // Binary channels take 5.3 or 10.7 bytes per key (sample_block.h) and
  // make the file version 2; a project without any stays version 1, which
  // older builds read.
  size_t items = 64 + project.scene.nodes.size() + project.timeline.tracks.size();
  size_t block_bytes = 0;
  bool binary = false;
  for (const Character& c : project.scene.characters) {
    items += static_cast<size_t>(c.skeleton.JointCount() + c.skeleton.DofCount());
  }
  for (const Clip& clip : project.clips) {
    items += clip.channels.size();
    for (const Channel& ch : clip.channels) {
      if (BlockKindOf(ch.curve, clip.frame_rate) != BlockKind::kNone) {
        binary = true;
        block_bytes += 32 + static_cast<size_t>(ch.curve.KeyCount()) * 11;
      } else {
        items += static_cast<size_t>(ch.curve.KeyCount());
      }
    }
  }
  for (const Track& t : project.timeline.tracks) items += t.strips.size();
  size_t extension_bytes = 0;
  for (const auto& [name, text] : project.extensions)
    extension_bytes += name.size() + text.size() + 8;
  std::string out;
  out.reserve(items * 256 + block_bytes + extension_bytes);
  JsonWriter w(out);
  w.BeginObject();
  w.Field("format", kFormatTag);
  w.Field("version", binary ? kProjectFormatVersion : 1);
  w.Field("name", project.name);
  w.Key("scene");
  WriteScene(w, project.scene);
  w.Key("clips");
  w.BeginArray();
  for (const Clip& clip : project.clips) WriteClip(w, clip);
  w.EndArray();
  w.Key("timeline");
  WriteTimeline(w, project.timeline);
  if (!project.extensions.empty()) {
    // Kept verbatim: each is the compact JSON text its owner made.
    w.Key("extensions");
    w.BeginObject();
    for (const auto& [name, text] : project.extensions) {
      w.Key(name);
      w.Raw(text);
    }
    w.EndObject();
  }
  w.EndObject();
  out += '\n';
  if (issue != nullptr) *issue = w.issue();
  return out;
}

}  // namespace kinevo::core::project_format
