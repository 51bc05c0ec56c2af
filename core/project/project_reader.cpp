// JSON text -> Project for .kinevo files (format in docs/FILE_FORMAT.md).
//
// Sections:
//   4. JsonReader: a sticky-error layer over core::JsonCursor (which owns
//      paths, type names and "<source> <pointer>: ..." formatting)
//   5. JSON -> Project
// (section 1, the enum names, is core/project/project_format.h; 2-3 are
// project_writer.cpp, 6 is project_io.cpp)
//
// Reading parses with nlohmann-json and walks the document with a reader
// that records the first error (with its JSON pointer) and turns every later
// read into a no-op, so the schema code reads straight through without an
// error check per field.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/project/project_format.h"
#include "core/project/project_io.h"
#include "core/project/sample_block.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core::project_format {
namespace {

// Counts above these are refused before anything is reserved: a real project
// is orders of magnitude smaller, so a larger count means a damaged or hostile
// file (the 1 GiB size limit bounds the rest).
constexpr size_t kMaxSceneObjects = 1'000'000;  // nodes, characters, props, cameras each
constexpr size_t kMaxJoints = 10'000;           // per skeleton
constexpr size_t kMaxDofsPerJoint = 6;          // 3 rotations + 3 translations
constexpr size_t kMaxClips = 100'000;
constexpr size_t kMaxChannels = 100'000;  // per clip
constexpr size_t kMaxKeys = 10'000'000;   // per channel
constexpr size_t kMaxTracks = 10'000;
constexpr size_t kMaxStrips = 1'000'000;  // per track

// ---------------------------------------------------------------------------
// 4. JsonReader

using Json = nlohmann::json;

// A value in the document, or nullopt for a value that could not be reached
// (an error was noted). Paths, type names and "<source> <pointer>: ..." come
// from core::JsonCursor; this layer adds the stickiness and the words of the
// file format (limits, unknown fields, ranges, enum names).
using At = std::optional<JsonCursor>;

std::string NumberText(const Json& j) {
  if (j.is_number_float()) {
    char buf[40];
    std::snprintf(buf, sizeof(buf), "%.9g", j.get<double>());
    return buf;
  }
  return j.dump();
}

// Typed reads that check the JSON type, record the first error, and return
// a default value once an error has been recorded (so callers read on and
// check ok() where it matters: before using a count, an index, or building a
// structure).
class JsonReader {
 public:
  bool ok() const { return error_.ok(); }
  const Status& error() const { return error_; }

  // Records `error` unless an earlier one was recorded.
  void Note(Status error) {
    if (ok()) error_ = std::move(error);
  }
  void Fail(const At& v, std::string_view problem) {
    if (ok() && v) error_ = v->Error(problem);
  }

  // Checks that v is an object and has no fields outside `fields`.
  bool Object(const At& v, std::initializer_list<std::string_view> fields) {
    if (!ok() || !v) return false;
    if (Status s = v->ExpectObject(); !s.ok()) {
      Note(std::move(s));
      return false;
    }
    if (const At unknown = v->FirstUnknownMember(fields)) {
      std::string known;
      for (std::string_view f : fields) known += (known.empty() ? "" : ", ") + std::string(f);
      Fail(unknown, "unknown field (expected " + known + ")");
      return false;
    }
    return true;
  }

  At Field(const At& object, std::string_view key) {
    if (!ok() || !object || !object->value().is_object()) return {};
    At field = object->Find(key);
    if (!field) Note(object->ErrorAt(key, "required field is missing"));
    return field;
  }

  // Checks that v is an array of at most max_count elements; its size, or 0.
  size_t Array(const At& v, size_t max_count, std::string_view what) {
    if (!ok() || !v) return 0;
    if (Status s = v->ExpectArray(); !s.ok()) {
      Note(std::move(s));
      return 0;
    }
    const size_t n = v->size();
    if (n > max_count) {
      Fail(v, std::to_string(n) + " entries exceed the limit of " + std::to_string(max_count) +
                  " " + std::string(what));
      return 0;
    }
    return n;
  }

  At Element(const At& array, size_t i) {
    if (!ok() || !array || !array->value().is_array() || i >= array->size()) return {};
    return array->Element(i);
  }

  float Float(const At& v) {
    if (!ok() || !v) return 0.0f;
    const Expected<double> d = v->Number();
    if (!d.ok()) {
      Note(d.status());
      return 0.0f;
    }
    const std::optional<float> f = PlainFloat(v->value());
    if (!f) {
      Fail(v, "the number " + NumberText(v->value()) + " is outside the range of a 32-bit float");
      return 0.0f;
    }
    return *f;
  }

  // The format's words for a bad integer name the number itself ("got 0.5",
  // "the integer 4294967296 is out of range"), unlike JsonCursor::Integer.
  int Int(const At& v) {
    if (!ok() || !v) return 0;
    const Json& j = v->value();
    if (!j.is_number()) {
      Fail(v, "expected an integer, got " + JsonTypeName(j));
      return 0;
    }
    if (!j.is_number_integer()) {
      Fail(v, "expected an integer, got " + NumberText(j));
      return 0;
    }
    const bool fits = j.is_number_unsigned()
                          ? j.get<uint64_t>() <= uint64_t{std::numeric_limits<int>::max()}
                          : (j.get<int64_t>() >= std::numeric_limits<int>::min() &&
                             j.get<int64_t>() <= std::numeric_limits<int>::max());
    if (!fits) {
      Fail(v, "the integer " + j.dump() + " is out of range");
      return 0;
    }
    return static_cast<int>(j.get<int64_t>());
  }

  // An integer that must lie in [lo, hi]; `rule` explains the range.
  int Index(const At& v, int lo, int hi, const std::string& rule) {
    const int x = Int(v);
    if (ok() && v && (x < lo || x > hi)) {
      Fail(v, std::to_string(x) + " is out of range; " + rule);
    }
    return x;
  }

  bool Bool(const At& v) {
    if (!ok() || !v) return false;
    if (!v->value().is_boolean()) {
      Fail(v, "expected true or false, got " + JsonTypeName(v->value()));
      return false;
    }
    return v->value().get<bool>();
  }

  std::string String(const At& v) {
    if (!ok() || !v) return {};
    Expected<std::string> s = v->String();
    if (!s.ok()) {
      Note(s.status());
      return {};
    }
    return std::move(s).value();
  }

  template <typename E, size_t N>
  E Enum(const At& v, const EnumName<E> (&table)[N], std::string_view what) {
    const std::string s = String(v);
    if (!ok() || !v) return table[0].value;
    if (const std::optional<E> e = ValueOf(table, s)) return *e;
    Fail(v, "unknown " + std::string(what) + " \"" + s + "\" (expected " + Choices(table) + ")");
    return table[0].value;
  }

  // An array of exactly n numbers.
  void Floats(const At& v, float* out, size_t n) {
    if (!ok() || !v) return;
    const Json& j = v->value();
    if (!j.is_array() || j.size() != n) {
      Fail(v, "expected an array of " + std::to_string(n) + " numbers, got " +
                  (j.is_array() ? "an array of " + std::to_string(j.size()) : JsonTypeName(j)));
      return;
    }
    for (size_t i = 0; i < n; ++i) {
      // As the field shorthands below: a cursor only for a value that fails.
      const std::optional<float> f = j[i].is_number() ? PlainFloat(j[i]) : std::nullopt;
      out[i] = f ? *f : Float(Element(v, i));
    }
  }
  glm::vec2 Vec2(const At& v) {
    float f[2] = {0, 0};
    Floats(v, f, 2);
    return {f[0], f[1]};
  }
  glm::vec3 Vec3(const At& v) {
    float f[3] = {0, 0, 0};
    Floats(v, f, 3);
    return {f[0], f[1], f[2]};
  }
  glm::quat Quat(const At& v) {  // [x, y, z, w]
    float f[4] = {0, 0, 0, 1};
    Floats(v, f, 4);
    return glm::quat(f[3], f[0], f[1], f[2]);
  }

  // Shorthands for a field of an object. Most reads succeed, and a cursor
  // costs a path allocation, so a field that already has the wanted kind is
  // read straight from the document; anything else takes the full read, whose
  // cursor words the error.
  float FloatAt(const At& o, std::string_view key) {
    if (const Json* j = Leaf(o, key); j != nullptr && j->is_number()) {
      if (const std::optional<float> f = PlainFloat(*j)) return *f;
    }
    return Float(Field(o, key));
  }
  bool BoolAt(const At& o, std::string_view key) {
    if (const Json* j = Leaf(o, key); j != nullptr && j->is_boolean()) return j->get<bool>();
    return Bool(Field(o, key));
  }
  std::string StringAt(const At& o, std::string_view key) {
    if (const Json* j = Leaf(o, key); j != nullptr && j->is_string()) return j->get<std::string>();
    return String(Field(o, key));
  }
  template <typename E, size_t N>
  E EnumAt(const At& o, std::string_view key, const EnumName<E> (&table)[N],
           std::string_view what) {
    if (const Json* j = Leaf(o, key); j != nullptr && j->is_string()) {
      if (const std::optional<E> e = ValueOf(table, j->get_ref<const std::string&>())) return *e;
    }
    return Enum(Field(o, key), table, what);
  }
  glm::vec3 Vec3At(const At& o, std::string_view key) { return Vec3(Field(o, key)); }
  glm::quat QuatAt(const At& o, std::string_view key) { return Quat(Field(o, key)); }

 private:
  // Member `key` of object o as it is in the document, or nullptr (also
  // after an error); no cursor is made.
  const Json* Leaf(const At& o, std::string_view key) const {
    if (!ok() || !o || !o->value().is_object()) return nullptr;
    const auto it = o->value().find(key);
    return it == o->value().end() ? nullptr : &*it;
  }
  // A number as a float, or nullopt when a 32-bit float cannot hold it.
  static std::optional<float> PlainFloat(const Json& number) {
    const double d = number.get<double>();
    if (!(std::abs(d) <= static_cast<double>(std::numeric_limits<float>::max()))) {
      return std::nullopt;
    }
    return static_cast<float>(d);
  }

  Status error_;
};

// ---------------------------------------------------------------------------
// 5. JSON -> Project

std::string EarlierRange(const char* what, size_t i) {
  return "must be an earlier " + std::string(what) + " (0.." + std::to_string(i - 1) + ")";
}

// A node index held by a character, prop or camera: [0, node_count).
int ReadNodeRef(JsonReader& r, const At& owner, size_t node_count) {
  const std::string rule = node_count == 0
                               ? "the scene has no nodes"
                               : "must name a node (0.." + std::to_string(node_count - 1) + ")";
  return r.Index(r.Field(owner, "node"), 0, static_cast<int>(node_count) - 1, rule);
}

// `label` names the character as Scene::Validate does ("character 0 'hero'"),
// so a skeleton the builder refuses reads as it did when the scene check
// found it.
void ReadSkeleton(JsonReader& r, const At& v, const std::string& label, Skeleton& skeleton) {
  if (!r.Object(v, {"joints"})) return;
  SkeletonBuilder builder;
  const At joints = r.Field(v, "joints");
  const size_t n = r.Array(joints, kMaxJoints, "joints per skeleton");
  for (size_t i = 0; i < n && r.ok(); ++i) {
    const At j = r.Element(joints, i);
    if (!r.Object(j, {"name", "parent", "rest_translation", "rest_rotation", "order", "dofs"}))
      return;
    std::string name = r.StringAt(j, "name");
    // AddJoint takes the parent on trust; Build would catch a bad one
    // later, but only here can the message point into the file.
    const int parent =
        i == 0
            ? r.Index(r.Field(j, "parent"), -1, -1,
                      "the first joint is the root; its parent must be -1")
            : r.Index(r.Field(j, "parent"), 0, static_cast<int>(i) - 1,
                      "a joint's parent " + EarlierRange("joint", i) + "; only joint 0 is a root");
    const glm::vec3 t = r.Vec3At(j, "rest_translation");
    const glm::quat q = r.QuatAt(j, "rest_rotation");
    const RotationOrder order = r.EnumAt(j, "order", kRotationOrders, "rotation order");

    const At dofs = r.Field(j, "dofs");
    const size_t m = r.Array(dofs, kMaxDofsPerJoint, "DOFs per joint");
    std::vector<DofSpec> specs(m);
    std::vector<std::string> dof_names(m);
    bool seen[6] = {};
    for (size_t k = 0; k < m && r.ok(); ++k) {
      const At d = r.Element(dofs, k);
      if (!r.Object(d, {"name", "kind", "min", "max", "default"})) return;
      dof_names[k] = r.StringAt(d, "name");
      const At kind_at = r.Field(d, "kind");
      specs[k].kind = r.Enum(kind_at, kDofKinds, "DOF kind");
      if (r.ok() && seen[static_cast<int>(specs[k].kind)]) {
        r.Fail(kind_at, "the joint already has a DOF of kind " +
                            std::string(NameOf(kDofKinds, specs[k].kind)) +
                            " (each kind at most once)");
      }
      seen[static_cast<int>(specs[k].kind)] = true;
      specs[k].min = r.FloatAt(d, "min");
      specs[k].max = r.FloatAt(d, "max");
      specs[k].default_value = r.FloatAt(d, "default");
    }
    if (!r.ok()) return;
    const int first_dof = builder.DofCount();
    builder.AddJoint(std::move(name), parent, t, q, order, specs);
    // AddJoint names DOFs "<joint>.<kind>"; the file keeps names as they were.
    for (size_t k = 0; k < m; ++k) {
      builder.SetDofName(first_dof + static_cast<int>(k), std::move(dof_names[k]));
    }
  }
  if (!r.ok()) return;
  Expected<Skeleton> built = builder.Build();
  if (!built.ok()) {
    // The builder's refusal is about the skeleton as a whole, not one value,
    // so it names the file alone, as Validate's messages do.
    r.Note(Status::Error(v->source() + ": " + label + " skeleton: " + built.message()));
    return;
  }
  skeleton = std::move(built).value();
}

void ReadScene(JsonReader& r, const At& v, Scene& scene) {
  if (!r.Object(v, {"nodes", "characters", "props", "cameras"})) return;

  const At nodes = r.Field(v, "nodes");
  const size_t node_count = r.Array(nodes, kMaxSceneObjects, "nodes");
  scene.nodes.reserve(node_count);
  for (size_t i = 0; i < node_count && r.ok(); ++i) {
    const At e = r.Element(nodes, i);
    if (!r.Object(e, {"name", "parent", "kind", "payload", "position", "rotation", "scale", "pivot",
                      "visible"})) {
      return;
    }
    Node n;
    n.name = r.StringAt(e, "name");
    n.parent = r.Index(r.Field(e, "parent"), -1, static_cast<int>(i) - 1,
                       i == 0 ? std::string("the first node's parent must be -1 (top level)")
                              : "a node's parent must be -1 (top level) or an earlier node (0.." +
                                    std::to_string(i - 1) + ")");
    n.kind = r.EnumAt(e, "kind", kNodeKinds, "node kind");
    n.payload = r.Int(r.Field(e, "payload"));  // checked below, once the payload counts are known
    n.position = r.Vec3At(e, "position");
    n.rotation = r.QuatAt(e, "rotation");
    n.scale = r.Vec3At(e, "scale");
    n.pivot = r.Vec3At(e, "pivot");
    n.visible = r.BoolAt(e, "visible");
    scene.nodes.push_back(std::move(n));
  }

  const At characters = r.Field(v, "characters");
  const size_t character_count = r.Array(characters, kMaxSceneObjects, "characters");
  scene.characters.reserve(character_count);
  for (size_t i = 0; i < character_count && r.ok(); ++i) {
    const At e = r.Element(characters, i);
    if (!r.Object(e, {"name", "node", "skeleton"})) return;
    Character c;
    c.name = r.StringAt(e, "name");
    c.node = ReadNodeRef(r, e, node_count);
    ReadSkeleton(r, r.Field(e, "skeleton"), "character " + std::to_string(i) + " '" + c.name + "'",
                 c.skeleton);
    scene.characters.push_back(std::move(c));
  }

  const At props = r.Field(v, "props");
  const size_t prop_count = r.Array(props, kMaxSceneObjects, "props");
  scene.props.reserve(prop_count);
  for (size_t i = 0; i < prop_count && r.ok(); ++i) {
    const At e = r.Element(props, i);
    if (!r.Object(e, {"name", "node", "kind", "size"})) return;
    Prop p;
    p.name = r.StringAt(e, "name");
    p.node = ReadNodeRef(r, e, node_count);
    p.kind = r.EnumAt(e, "kind", kPropKinds, "prop kind");
    p.size = r.Vec3At(e, "size");
    scene.props.push_back(std::move(p));
  }

  const At cameras = r.Field(v, "cameras");
  const size_t camera_count = r.Array(cameras, kMaxSceneObjects, "cameras");
  scene.cameras.reserve(camera_count);
  for (size_t i = 0; i < camera_count && r.ok(); ++i) {
    const At e = r.Element(cameras, i);
    if (!r.Object(e, {"name", "node", "fov_y", "near_plane", "far_plane"})) return;
    Camera c;
    c.name = r.StringAt(e, "name");
    c.node = ReadNodeRef(r, e, node_count);
    c.fov_y = r.FloatAt(e, "fov_y");
    c.near_plane = r.FloatAt(e, "near_plane");
    c.far_plane = r.FloatAt(e, "far_plane");
    scene.cameras.push_back(std::move(c));
  }

  // Payload indices, now that every payload list has been read.
  for (size_t i = 0; i < scene.nodes.size() && r.ok(); ++i) {
    const Node& n = scene.nodes[i];
    const At payload = r.Field(r.Element(nodes, i), "payload");
    size_t count = 0;
    const char* what = "";
    switch (n.kind) {
      case NodeKind::kGroup:
        if (n.payload != -1) {
          r.Fail(payload,
                 std::to_string(n.payload) + " is out of range; a group node has no payload (-1)");
        }
        continue;
      case NodeKind::kCharacter:
        count = scene.characters.size(), what = "character";
        break;
      case NodeKind::kProp:
        count = scene.props.size(), what = "prop";
        break;
      case NodeKind::kCamera:
        count = scene.cameras.size(), what = "camera";
        break;
    }
    if (n.payload < 0 || static_cast<size_t>(n.payload) >= count) {
      r.Fail(payload,
             std::to_string(n.payload) + " is out of range; a " + what + " node's payload " +
                 (count == 0 ? "must name a " + std::string(what) + ", and the scene has none"
                             : "must name a " + std::string(what) + " (0.." +
                                   std::to_string(count - 1) + ")"));
    }
  }
}

// One entry of a channel's "modifiers" array; its "kind" picks the fields.
void ReadModifier(JsonReader& r, const At& v, Modifier& m) {
  if (!r.ok() || !v) return;
  if (Status s = v->ExpectObject(); !s.ok()) return r.Note(std::move(s));
  const At kind_at = r.Field(v, "kind");
  const std::string kind = r.String(kind_at);
  if (!r.ok()) return;
  if (kind == "noise") {
    if (!r.Object(v, {"kind", "muted", "amplitude", "scale", "phase", "seed"})) return;
    NoiseModifier n;
    n.amplitude = r.FloatAt(v, "amplitude");
    n.scale = r.FloatAt(v, "scale");
    n.phase = r.FloatAt(v, "phase");
    n.seed = r.Int(r.Field(v, "seed"));
    m.params = n;
  } else if (kind == "cycles") {
    if (!r.Object(v, {"kind", "muted", "before", "after"})) return;
    CyclesModifier c;
    c.before = r.EnumAt(v, "before", kCycleModes, "cycle mode");
    c.after = r.EnumAt(v, "after", kCycleModes, "cycle mode");
    m.params = c;
  } else if (kind == "envelope") {
    if (!r.Object(v, {"kind", "muted", "reference", "points"})) return;
    EnvelopeModifier e;
    e.reference = r.FloatAt(v, "reference");
    const At points = r.Field(v, "points");
    const size_t n = r.Array(points, kMaxEnvelopePoints, "envelope points");
    e.points.resize(n);
    for (size_t i = 0; i < n && r.ok(); ++i) {
      const glm::vec2 p = r.Vec2(r.Element(points, i));  // [time, scale]
      e.points[i] = {p.x, p.y};
    }
    m.params = std::move(e);
  } else if (kind == "stepped") {
    if (!r.Object(v, {"kind", "muted", "step", "offset"})) return;
    SteppedModifier st;
    st.step = r.FloatAt(v, "step");
    st.offset = r.FloatAt(v, "offset");
    m.params = st;
  } else if (kind == "generator") {
    if (!r.Object(v, {"kind", "muted", "coefficients", "additive"})) return;
    GeneratorModifier g;
    const At coefficients = r.Field(v, "coefficients");
    const size_t n = r.Array(coefficients, kMaxGeneratorOrder + 1, "generator coefficients");
    g.coefficients.resize(n);
    for (size_t i = 0; i < n && r.ok(); ++i)
      g.coefficients[i] = r.Float(r.Element(coefficients, i));
    g.additive = r.BoolAt(v, "additive");
    m.params = std::move(g);
  } else {
    return r.Fail(kind_at, "unknown modifier kind \"" + kind +
                               "\" (expected noise, cycles, envelope, stepped or generator)");
  }
  if (r.ok() && v->Has("muted")) m.muted = r.BoolAt(v, "muted");  // optional: false
  if (!r.ok()) return;
  if (std::string problem = ModifierProblem(m); !problem.empty()) r.Fail(v, problem);
}

// "keys": the key objects, in order; empty after noting an error.
std::vector<Key> ReadKeyObjects(JsonReader& r, const At& keys_at) {
  const size_t n = r.Array(keys_at, kMaxKeys, "keys per channel");
  std::vector<Key> keys;
  keys.reserve(n);
  for (size_t i = 0; i < n && r.ok(); ++i) {
    const At e = r.Element(keys_at, i);
    if (!r.Object(e, {"time", "value", "interpolation", "easing", "left_type", "left_handle",
                      "right_type", "right_handle"})) {
      return {};
    }
    Key k;
    const At time_at = r.Field(e, "time");
    k.time = r.Float(time_at);
    if (r.ok() && i > 0 && !(k.time > keys.back().time)) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "time %.9g is not after the previous key's %.9g",
                    static_cast<double>(k.time), static_cast<double>(keys.back().time));
      r.Fail(time_at, std::string(buf) + "; keys must have strictly increasing times");
    }
    k.value = r.FloatAt(e, "value");
    k.interpolation = r.EnumAt(e, "interpolation", kInterpolations, "interpolation");
    const At easing_at = r.Field(e, "easing");
    const std::string easing = r.String(easing_at);
    if (r.ok()) {
      if (const std::optional<Easing> parsed = ParseEasing(easing)) {
        k.easing = *parsed;
      } else {
        r.Fail(easing_at, "unknown easing \"" + easing +
                              "\" (expected a family and a mode, such as \"quad.in_out\")");
      }
    }
    k.left_type = r.EnumAt(e, "left_type", kHandleTypes, "handle type");
    k.left_handle = r.Vec2(r.Field(e, "left_handle"));
    k.right_type = r.EnumAt(e, "right_type", kHandleTypes, "handle type");
    k.right_handle = r.Vec2(r.Field(e, "right_handle"));
    keys.push_back(k);
  }
  if (!r.ok()) return {};
  return keys;
}

// "block" (version 2): the curve of a binary block (sample_block.h); empty
// after noting an error.
Curve ReadBlock(JsonReader& r, const At& block_at, float frame_rate, size_t* count) {
  const std::string block = r.String(block_at);
  if (!r.ok()) return {};
  Curve curve;
  std::string problem;
  if (!DecodeBlock(block, frame_rate, kMaxKeys, &curve, count, &problem)) {
    r.Fail(block_at, problem);
    return {};
  }
  return curve;
}

// Version 2: a channel holds either "keys" (objects) or a "block" (a base64
// string of plain linear keys, sample_block.h), never both.
void ReadChannel(JsonReader& r, const At& v, Channel& channel, int version, float frame_rate) {
  const bool binary = version >= 2 && r.ok() && v && v->value().is_object() && v->Has("block");
  if (binary && v->Has("keys")) {
    r.Fail(v->Find("keys"), "a channel has either \"keys\" or a \"block\", not both");
    return;
  }
  if (!r.Object(v, {"target", "kind", "extrapolation", binary ? "block" : "keys", "modifiers"})) {
    return;
  }
  // Optional: only channels with modifiers write the array.
  if (r.ok() && v->Has("modifiers")) {
    const At stack = r.Field(v, "modifiers");
    const size_t m = r.Array(stack, kMaxModifiers, "modifiers per channel");
    channel.modifiers.resize(m);
    for (size_t i = 0; i < m && r.ok(); ++i) {
      ReadModifier(r, r.Element(stack, i), channel.modifiers[i]);
    }
  }
  channel.target = r.StringAt(v, "target");
  channel.kind = r.EnumAt(v, "kind", kChannelKinds, "channel kind");
  const Extrapolation extrapolation =
      r.EnumAt(v, "extrapolation", kExtrapolations, "extrapolation");
  const At keys_at = r.Field(v, binary ? "block" : "keys");
  size_t n = 0;
  if (binary) {
    channel.curve = ReadBlock(r, keys_at, frame_rate, &n);
  } else {
    std::vector<Key> keys = ReadKeyObjects(r, keys_at);
    n = keys.size();
    // The curve recalculates handles, which every in-memory curve has already
    // had done (RecalculateHandles is idempotent), so saved handles come back
    // exactly; hand-edited ones are normalised the way the editor would.
    channel.curve = Curve(std::move(keys));
  }
  if (!r.ok()) return;
  channel.curve.set_extrapolation(extrapolation);
  if (static_cast<size_t>(channel.curve.KeyCount()) != n) {
    r.Fail(keys_at, "keys too close in time merged into one (" + std::to_string(n) +
                        " keys became " + std::to_string(channel.curve.KeyCount()) +
                        "); keys must lie more than 1e-6 s apart");
  }
}

void ReadClip(JsonReader& r, const At& v, Clip& clip, int version) {
  if (!r.Object(v, {"name", "character", "duration", "frame_rate", "loop", "label", "feel",
                    "channels"})) {
    return;
  }
  clip.name = r.StringAt(v, "name");
  clip.character = r.StringAt(v, "character");
  clip.duration = r.FloatAt(v, "duration");
  clip.frame_rate = r.FloatAt(v, "frame_rate");
  clip.loop = r.BoolAt(v, "loop");
  if (r.ok() && v->Has("label")) clip.label = r.StringAt(v, "label");  // optional
  if (r.ok() && v->Has("feel")) {  // optional: unrated clips omit it
    clip.feel = r.Index(r.Field(v, "feel"), 0, 5, "a feel rating is 1..5 (0 = not rated)");
  }
  const At channels = r.Field(v, "channels");
  const size_t n = r.Array(channels, kMaxChannels, "channels per clip");
  clip.channels.resize(n);
  for (size_t i = 0; i < n && r.ok(); ++i) {
    ReadChannel(r, r.Element(channels, i), clip.channels[i], version, clip.frame_rate);
  }
}

void ReadTimeline(JsonReader& r, const At& v, Timeline& tl) {
  if (!r.Object(v, {"start", "end", "frame_rate", "mode", "tracks"})) return;
  tl.start = r.FloatAt(v, "start");
  tl.end = r.FloatAt(v, "end");
  tl.frame_rate = r.FloatAt(v, "frame_rate");
  tl.mode = r.EnumAt(v, "mode", kPlayModes, "play mode");
  const At tracks = r.Field(v, "tracks");
  const size_t n = r.Array(tracks, kMaxTracks, "tracks");
  tl.tracks.resize(n);
  for (size_t i = 0; i < n && r.ok(); ++i) {
    const At e = r.Element(tracks, i);
    if (!r.Object(e, {"name", "character", "weight", "mute", "strips"})) return;
    Track& track = tl.tracks[i];
    track.name = r.StringAt(e, "name");
    track.character = r.StringAt(e, "character");
    track.weight = r.FloatAt(e, "weight");
    track.mute = r.BoolAt(e, "mute");
    const At strips = r.Field(e, "strips");
    const size_t m = r.Array(strips, kMaxStrips, "strips per track");
    track.strips.resize(m);
    for (size_t k = 0; k < m && r.ok(); ++k) {
      const At s = r.Element(strips, k);
      if (!r.Object(s, {"clip", "start", "offset", "length", "speed", "blend_in", "blend_out",
                        "loop_clip"})) {
        return;
      }
      ClipStrip& strip = track.strips[k];
      strip.clip = r.StringAt(s, "clip");
      strip.start = r.FloatAt(s, "start");
      strip.offset = r.FloatAt(s, "offset");
      strip.length = r.FloatAt(s, "length");
      strip.speed = r.FloatAt(s, "speed");
      strip.blend_in = r.FloatAt(s, "blend_in");
      strip.blend_out = r.FloatAt(s, "blend_out");
      strip.loop_clip = r.BoolAt(s, "loop_clip");
    }
  }
}

// "extensions": optional; each member kept as compact JSON text for the layer
// that owns it (Project::extensions).
void ReadExtensions(JsonReader& r, const At& root, std::map<std::string, std::string>& out) {
  if (!r.ok() || !root->Has("extensions")) return;
  const At ext = root->Find("extensions");
  if (Status s = ext->ExpectObject(); !s.ok()) {
    r.Note(std::move(s));
    return;
  }
  for (const auto& [name, value] : ext->value().items()) {
    if (!IsExtensionName(name)) {
      r.Note(ext->ErrorAt(name, "an extension name is 1-64 characters of a-z, 0-9, '_', '.', '-'"));
      return;
    }
    out[name] = value.dump();
  }
}

// Format versions 1 and 2 (2 = 1 plus binary channels, "block"). A later
// version adds a reader for itself and migrates older documents up to it here.
void ReadProject(JsonReader& r, const At& root, Project& project, int version) {
  if (!r.Object(root, {"format", "version", "name", "scene", "clips", "timeline", "extensions"})) {
    return;
  }
  project.name = r.StringAt(root, "name");
  ReadScene(r, r.Field(root, "scene"), project.scene);
  const At clips = r.Field(root, "clips");
  const size_t n = r.Array(clips, kMaxClips, "clips");
  project.clips.resize(n);
  for (size_t i = 0; i < n && r.ok(); ++i)
    ReadClip(r, r.Element(clips, i), project.clips[i], version);
  ReadTimeline(r, r.Field(root, "timeline"), project.timeline);
  ReadExtensions(r, root, project.extensions);
}

// "<source> line L, column C (byte B): not valid JSON: <reason>".
std::string DescribeParseError(const std::string& source, std::string_view text,
                               const Json::parse_error& e) {
  // e.byte counts characters read, so the offending character is at e.byte - 1.
  const size_t offset = std::min<size_t>(e.byte == 0 ? 0 : e.byte - 1, text.size());
  size_t line = 1, line_start = 0;
  for (size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') ++line, line_start = i + 1;
  }
  std::string reason = e.what();
  if (const size_t at = reason.find("parse error"); at != std::string::npos) {
    if (const size_t colon = reason.find(": ", at); colon != std::string::npos) {
      reason = reason.substr(colon + 2);
    }
  }
  std::string message = source + " line " + std::to_string(line) + ", column " +
                        std::to_string(offset - line_start + 1) + " (byte " +
                        std::to_string(offset) + "): not valid JSON: " + reason;
  if (e.byte > text.size()) message += " (the file ends early; it may be truncated)";
  return message;
}

}  // namespace

Expected<Project> ParseProject(std::string_view text, const std::string& source) {
  if (text.size() > kMaxProjectFileBytes) {
    return Status::Error(source + ": " + std::to_string(text.size()) +
                         " bytes exceed the limit of 1 GiB for a project");
  }
  if (text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return Status::Error(source + ": the file is empty; it is not a Kinevo project");
  }
  Json doc;
  try {
    doc = Json::parse(text.begin(), text.end());
  } catch (const Json::parse_error& e) {
    return Status::Error(DescribeParseError(source, text, e));
  } catch (const Json::exception& e) {  // e.g. a number too large for a double
    return Status::Error(source + ": not valid JSON: " + e.what());
  } catch (const std::bad_alloc&) {
    return Status::Error(source + ": not enough memory to read the file");
  }

  JsonReader r;
  const At root = JsonCursor(doc, source);
  if (!doc.is_object()) {
    return Status::Error(source + ": expected a JSON object at the top level, got " +
                         JsonTypeName(doc) + "; this is not a Kinevo project file");
  }
  // The format tag and the version come first: a file of another kind or of
  // a newer version must be refused for that reason, not for its fields.
  const auto format_it = doc.find("format");
  if (format_it == doc.end()) {
    return Status::Error(source +
                         " /format: required field is missing; this is not a Kinevo project file");
  }
  if (!format_it->is_string() || format_it->get_ref<const std::string&>() != kFormatTag) {
    return Status::Error(source + " /format: expected \"" + std::string(kFormatTag) + "\", got " +
                         (format_it->is_string() ? "\"" + format_it->get<std::string>() + "\""
                                                 : JsonTypeName(*format_it)) +
                         "; this is not a Kinevo project file");
  }
  const int version = r.Int(r.Field(root, "version"));
  if (!r.ok()) return r.error();
  if (version > kProjectFormatVersion) {
    return Status::Error(source + " /version: file format version " + std::to_string(version) +
                         " is newer than this Kinevo (reads up to " +
                         std::to_string(kProjectFormatVersion) + ")");
  }
  if (version < 1) {
    return Status::Error(source + " /version: file format version " + std::to_string(version) +
                         " is not valid (versions start at 1)");
  }

  Project project;
  ReadProject(r, root, project, version);
  if (!r.ok()) return r.error();
  if (Status s = project.Validate(); !s) return Status::Error(source + ": " + s.message());
  return project;
}

}  // namespace kinevo::core::project_format
