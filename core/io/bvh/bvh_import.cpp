#include "core/io/bvh/bvh_import.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <set>

#include "core/base/atomic_file.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kDegToRad = kPi / 180.0f;

// Lines and whitespace-separated tokens with 1-based line numbers.
class Lexer {
 public:
  explicit Lexer(std::string_view text) : text_(text) {}

  // The next token, or empty at the end of the text.
  std::string_view Next() {
    SkipSpace();
    const size_t start = pos_;
    while (pos_ < text_.size() && !IsSpace(text_[pos_])) ++pos_;
    token_line_ = line_;
    return text_.substr(start, pos_ - start);
  }
  // The rest of the current line, trimmed (for names, which may hold spaces).
  std::string_view RestOfLine() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t')) ++pos_;
    const size_t start = pos_;
    while (pos_ < text_.size() && text_[pos_] != '\n' && text_[pos_] != '\r') ++pos_;
    size_t end = pos_;
    while (end > start && (text_[end - 1] == ' ' || text_[end - 1] == '\t')) --end;
    token_line_ = line_;
    return text_.substr(start, end - start);
  }
  // The next non-empty line (for frame data); false at the end.
  bool NextLine(std::string_view* out, int* line) {
    while (pos_ < text_.size()) {
      // Finish the current line first.
      const size_t start = pos_;
      while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      std::string_view l = text_.substr(start, pos_ - start);
      const int number = line_;
      if (pos_ < text_.size()) {
        ++pos_;
        ++line_;
      }
      if (l.find_first_not_of(" \t\r") != std::string_view::npos) {
        *out = l;
        *line = number;
        return true;
      }
    }
    return false;
  }
  // Moves to the start of the next line (after "Frame Time: x").
  void SkipLine() {
    while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
    if (pos_ < text_.size()) {
      ++pos_;
      ++line_;
    }
  }
  int line() const { return token_line_; }

 private:
  static bool IsSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
  }
  void SkipSpace() {
    while (pos_ < text_.size() && IsSpace(text_[pos_])) {
      if (text_[pos_] == '\n') ++line_;
      ++pos_;
    }
  }
  std::string_view text_;
  size_t pos_ = 0;
  int line_ = 1;
  int token_line_ = 1;
};

bool ParseFloat(std::string_view s, float* out) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  const auto r = std::from_chars(s.data(), s.data() + s.size(), *out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(*out);
}

struct BvhChannel {
  bool rotation = false;
  int axis = 0;
};

struct BvhJoint {
  std::string name;
  int parent = -1;
  glm::vec3 offset{0.0f};
  std::vector<BvhChannel> channels;
  bool end_site = false;
};

std::optional<BvhChannel> ParseChannel(std::string_view s) {
  if (s.size() != 9) return std::nullopt;
  std::string lower(s);
  for (char& c : lower) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  const char axis = lower[0];
  if (axis < 'x' || axis > 'z') return std::nullopt;
  const std::string_view kind = std::string_view(lower).substr(1);
  if (kind == "rotation") return BvhChannel{true, axis - 'x'};
  if (kind == "position") return BvhChannel{false, axis - 'x'};
  return std::nullopt;
}

RotationOrder OrderFromChannels(const std::vector<BvhChannel>& channels) {
  // Listed first = outermost matrix factor = applied last.
  std::vector<int> applied;
  for (auto it = channels.rbegin(); it != channels.rend(); ++it) {
    if (it->rotation) applied.push_back(it->axis);
  }
  for (int axis = 0; axis < 3; ++axis) {
    if (std::find(applied.begin(), applied.end(), axis) == applied.end()) applied.push_back(axis);
  }
  for (RotationOrder o : kAllRotationOrders) {
    const auto axes = RotationOrderAxes(o);
    if (axes[0] == applied[0] && axes[1] == applied[1] && axes[2] == applied[2]) return o;
  }
  return RotationOrder::kXYZ;
}

std::string Stem(const std::string& name) {
  const size_t slash = name.find_last_of('/');
  std::string base = slash == std::string::npos ? name : name.substr(slash + 1);
  const size_t dot = base.find_last_of('.');
  if (dot != std::string::npos && dot > 0) base = base.substr(0, dot);
  return base.empty() ? "bvh" : base;
}

}  // namespace

float GuessBvhScale(float rest_height) {
  if (rest_height < 3.0f) return 1.0f;
  if (rest_height < 60.0f) return 0.0254f / 0.45f;
  if (rest_height < 600.0f) return 0.01f;
  return 0.001f;
}

Expected<ImportResult> ImportBvhFromText(std::string_view text, const std::string& name,
                                         const BvhImportOptions& options) {
  const std::string file = [&] {
    const size_t slash = name.find_last_of('/');
    return slash == std::string::npos ? name : name.substr(slash + 1);
  }();
  Lexer lex(text);
  auto error = [&](int line, const std::string& what) {
    return Status::Error(file + " line " + std::to_string(line) + ": " + what);
  };
  auto expect_float = [&](float* v, const char* what) -> Status {
    const std::string_view t = lex.Next();
    if (t.empty())
      return error(lex.line(), std::string("file ends where ") + what + " was expected");
    if (!ParseFloat(t, v))
      return error(lex.line(), std::string("expected ") + what + ", got '" + std::string(t) + "'");
    return Status::Ok();
  };

  // --- HIERARCHY
  std::string_view tok = lex.Next();
  if (tok != "HIERARCHY") return error(lex.line(), "expected HIERARCHY at the start of a BVH file");
  std::vector<BvhJoint> joints;
  std::vector<int> stack;  // open joints
  int total_channels = 0;
  bool pending = false;  // a joint header was read; its '{' must follow
  tok = lex.Next();
  if (tok != "ROOT") return error(lex.line(), "expected ROOT, got '" + std::string(tok) + "'");
  while (true) {
    if (tok == "ROOT" || tok == "JOINT" || tok == "End") {
      if (pending) return error(lex.line(), "expected '{' after the joint name");
      if (tok == "ROOT" && !joints.empty()) {
        return error(lex.line(), "a second ROOT; Kinevo reads BVH files with one skeleton");
      }
      if (tok != "ROOT" && stack.empty())
        return error(lex.line(), "'" + std::string(tok) + "' outside any joint");
      if (static_cast<int>(joints.size()) >= options.max_joints) {
        return error(lex.line(), "more than " + std::to_string(options.max_joints) + " joints");
      }
      BvhJoint j;
      j.parent = stack.empty() ? -1 : stack.back();
      if (tok == "End") {
        const std::string_view site = lex.Next();
        if (site != "Site") return error(lex.line(), "expected 'End Site'");
        if (joints[stack.back()].end_site)
          return error(lex.line(), "an End Site cannot have children");
        j.end_site = true;
        j.name = joints[stack.back()].name + "_end";
      } else {
        j.name = std::string(lex.RestOfLine());
        if (j.name.empty()) return error(lex.line(), "joint without a name");
      }
      joints.push_back(std::move(j));
      pending = true;
    } else if (tok == "{") {
      if (!pending) return error(lex.line(), "unexpected '{'");
      pending = false;
      stack.push_back(static_cast<int>(joints.size()) - 1);
    } else if (tok == "}") {
      if (pending || stack.empty()) return error(lex.line(), "unexpected '}'");
      stack.pop_back();
      if (stack.empty()) {
        tok = lex.Next();
        break;
      }
    } else if (tok == "OFFSET") {
      if (pending || stack.empty()) return error(lex.line(), "OFFSET outside a joint's braces");
      for (int k = 0; k < 3; ++k) {
        if (Status s = expect_float(&joints[stack.back()].offset[k], "an OFFSET number"); !s.ok())
          return s;
      }
    } else if (tok == "CHANNELS") {
      if (pending || stack.empty()) return error(lex.line(), "CHANNELS outside a joint's braces");
      BvhJoint& j = joints[stack.back()];
      if (j.end_site) return error(lex.line(), "an End Site has no channels");
      if (!j.channels.empty())
        return error(lex.line(), "joint '" + j.name + "' has a second CHANNELS line");
      const std::string_view count_tok = lex.Next();
      int count = -1;
      const auto r = std::from_chars(count_tok.data(), count_tok.data() + count_tok.size(), count);
      if (r.ec != std::errc() || r.ptr != count_tok.data() + count_tok.size() || count < 0 ||
          count > 6) {
        return error(lex.line(),
                     "expected a channel count 0..6, got '" + std::string(count_tok) + "'");
      }
      std::set<std::pair<bool, int>> seen;
      for (int k = 0; k < count; ++k) {
        const std::string_view ct = lex.Next();
        const auto ch = ParseChannel(ct);
        if (!ch) {
          return error(lex.line(), "expected a channel name (Xposition ... Zrotation), got '" +
                                       std::string(ct) + "'");
        }
        if (!seen.insert({ch->rotation, ch->axis}).second) {
          return error(lex.line(),
                       "channel '" + std::string(ct) + "' listed twice for joint '" + j.name + "'");
        }
        j.channels.push_back(*ch);
      }
      total_channels += count;
    } else if (tok.empty()) {
      return error(lex.line(), "file ends inside the HIERARCHY (missing '}')");
    } else {
      return error(lex.line(), "unexpected '" + std::string(tok) + "' in the HIERARCHY");
    }
    tok = lex.Next();
  }

  // --- MOTION
  if (tok != "MOTION")
    return error(lex.line(), "expected MOTION after the hierarchy, got '" + std::string(tok) + "'");
  tok = lex.Next();
  if (tok != "Frames:") return error(lex.line(), "expected 'Frames:'");
  const std::string_view frames_tok = lex.Next();
  long long frame_count = -1;
  {
    const auto r =
        std::from_chars(frames_tok.data(), frames_tok.data() + frames_tok.size(), frame_count);
    if (r.ec != std::errc() || r.ptr != frames_tok.data() + frames_tok.size() || frame_count < 1) {
      return error(lex.line(),
                   "expected a frame count >= 1, got '" + std::string(frames_tok) + "'");
    }
  }
  // Bound before multiplying: frame_count can be as large as long long holds
  // ("Frames: 000002000000000000000000"), so frames x channels may not fit.
  if (frame_count > options.max_values / std::max(1, total_channels)) {
    return error(lex.line(), std::to_string(frame_count) + " frames of " +
                                 std::to_string(total_channels) + " channels exceed the limit of " +
                                 std::to_string(options.max_values) + " values");
  }
  // Every frame needs at least one character per value: a cheap bound that
  // stops a huge "Frames:" from reserving memory the file cannot fill.
  if (total_channels > 0 && frame_count > static_cast<long long>(text.size())) {
    return error(lex.line(),
                 "'Frames: " + std::to_string(frame_count) + "' is more than the file can hold");
  }
  if (lex.Next() != "Frame" || lex.Next() != "Time:")
    return error(lex.line(), "expected 'Frame Time:'");
  float frame_time = 0.0f;
  if (Status s = expect_float(&frame_time, "the frame time in seconds"); !s.ok()) return s;
  if (!(frame_time > 0.0f) || frame_time > 60.0f) {
    return error(lex.line(), "frame time must be in (0, 60] seconds");
  }
  lex.SkipLine();

  std::vector<float> values(static_cast<size_t>(frame_count) * total_channels);
  for (long long f = 0; f < frame_count; ++f) {
    std::string_view line;
    int line_no = 0;
    if (!lex.NextLine(&line, &line_no)) {
      return error(lex.line(), "file ends after " + std::to_string(f) + " of " +
                                   std::to_string(frame_count) + " frames");
    }
    int got = 0;
    size_t i = 0;
    float* row = values.data() + static_cast<size_t>(f) * total_channels;
    while (i < line.size()) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
      if (i >= line.size()) break;
      size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
      const std::string_view number = line.substr(i, j - i);
      if (got < total_channels) {
        if (!ParseFloat(number, &row[got])) {
          return error(line_no, "value " + std::to_string(got + 1) + " '" + std::string(number) +
                                    "' is not a number");
        }
      }
      ++got;
      i = j;
    }
    if (got != total_channels) {
      return error(line_no, "expected " + std::to_string(total_channels) + " channel values, got " +
                                std::to_string(got));
    }
  }
  ImportResult result;
  {
    std::string_view extra;
    int extra_line = 0;
    if (lex.NextLine(&extra, &extra_line)) {
      result.warnings.push_back(file + " line " + std::to_string(extra_line) +
                                ": text after the last of " + std::to_string(frame_count) +
                                " frames is ignored");
    }
  }

  // --- Units.
  std::vector<glm::vec3> rest_pos(joints.size());
  float lo = INFINITY, hi = -INFINITY;
  for (size_t j = 0; j < joints.size(); ++j) {
    rest_pos[j] =
        joints[j].offset + (joints[j].parent >= 0 ? rest_pos[joints[j].parent] : glm::vec3(0.0f));
    lo = std::min(lo, rest_pos[j].y);
    hi = std::max(hi, rest_pos[j].y);
  }
  const float scale = options.scale > 0.0f ? options.scale : GuessBvhScale(hi - lo);

  // --- Frame rate: 1 / Frame Time, snapped to an integer within 0.1%.
  float rate = 1.0f / frame_time;
  if (std::abs(rate - std::round(rate)) <= 1e-3f * rate) rate = std::round(rate);

  // --- Skeleton.
  ImportedCharacter character;
  character.name = Stem(name);
  SkeletonBuilder sk;
  std::vector<int> first_channel(joints.size());
  {
    int c = 0;
    for (size_t j = 0; j < joints.size(); ++j) {
      first_channel[j] = c;
      c += static_cast<int>(joints[j].channels.size());
    }
  }
  std::set<std::string> names;
  for (size_t j = 0; j < joints.size(); ++j) {
    std::string jn = joints[j].name;
    for (int k = 2; names.count(jn); ++k) jn = joints[j].name + "_" + std::to_string(k);
    names.insert(jn);
    joints[j].name = jn;
    std::vector<DofSpec> dofs;
    for (const BvhChannel& ch : joints[j].channels) {
      DofSpec d;
      d.kind = ch.rotation ? static_cast<DofKind>(static_cast<int>(DofKind::kRotateX) + ch.axis)
                           : static_cast<DofKind>(static_cast<int>(DofKind::kTranslateX) + ch.axis);
      if (!ch.rotation) {
        d.min = -1000.0f;
        d.max = 1000.0f;
      }
      dofs.push_back(d);
    }
    sk.AddJoint(jn, joints[j].parent, joints[j].offset * scale, glm::quat(1, 0, 0, 0),
                OrderFromChannels(joints[j].channels), dofs);
  }

  // --- Clip: one linear key per frame and channel, rotations made continuous.
  Clip clip;
  clip.name = character.name;
  clip.character = character.name;
  clip.frame_rate = rate;
  clip.duration = frame_count > 1 ? static_cast<float>(frame_count - 1) / rate : 1.0f / rate;
  std::vector<float> times(frame_count);
  for (long long f = 0; f < frame_count; ++f)
    times[f] = static_cast<float>(static_cast<double>(f) / rate);  // as Bake samples
  clip.channels.reserve(total_channels);
  // Per joint: the continuous Euler angles of every frame first, then each
  // channel's keys written in place (a capture has frames x channels keys, so
  // this loop is most of the import).
  std::vector<glm::vec3> angles(frame_count);
  const Key proto = MakeKey(0.0f, 0.0f, Interpolation::kLinear);
  for (size_t j = 0; j < joints.size(); ++j) {
    const std::vector<BvhChannel>& chans = joints[j].channels;
    if (chans.empty()) continue;
    const Joint& joint = sk.joint(static_cast<int>(j));
    const float* first = values.data() + first_channel[j];
    int rot_index[3] = {-1, -1, -1};  // channel offset of each rotation axis
    int rot_count = 0;
    for (size_t k = 0; k < chans.size(); ++k) {
      if (chans[k].rotation) {
        rot_index[chans[k].axis] = static_cast<int>(k);
        ++rot_count;
      }
    }
    if (rot_count > 0) {
      glm::vec3 prev(0.0f);
      for (long long f = 0; f < frame_count; ++f) {
        const float* row = first + static_cast<size_t>(f) * total_channels;
        glm::vec3 a(0.0f);
        for (int axis = 0; axis < 3; ++axis) {
          if (rot_index[axis] >= 0) a[axis] = row[rot_index[axis]] * kDegToRad;
        }
        if (f > 0) {
          bool jump = false;
          for (int axis = 0; axis < 3; ++axis) jump |= std::abs(a[axis] - prev[axis]) > 0.5f * kPi;
          if (jump) {
            // Same rotation, nearest to the previous frame: removes 2*pi wraps
            // and the (a + pi, pi - b, c + pi) flip of three-axis joints.
            a = rot_count == 3 ? QuatToEulerNear(joint.order, EulerToQuat(joint.order, a), prev)
                               : glm::vec3(UnwrapAngle(a.x, prev.x), UnwrapAngle(a.y, prev.y),
                                           UnwrapAngle(a.z, prev.z));
          }
        }
        prev = a;
        angles[f] = a;
      }
    }
    for (size_t k = 0; k < chans.size(); ++k) {
      const bool rotation = chans[k].rotation;
      const int axis = chans[k].axis;
      const int d = rotation ? joint.rotation_dof[axis] : joint.translation_dof[axis];
      const Dof& dof = sk.dof(d);
      float min = dof.min, max = dof.max;
      std::vector<Key> keys;
      keys.reserve(static_cast<size_t>(frame_count));
      for (long long f = 0; f < frame_count; ++f) {
        const float v =
            rotation ? angles[f][axis] : first[static_cast<size_t>(f) * total_channels + k] * scale;
        Key& key = keys.emplace_back(proto);
        key.time = times[f];
        key.value = v;
        key.left_handle = key.right_handle = glm::vec2(times[f], v);
        min = std::min(min, v);
        max = std::max(max, v);
      }
      sk.SetDofLimits(d, min, max);
      Channel ch;
      ch.target = dof.name;
      ch.curve = Curve(std::move(keys));
      clip.channels.push_back(std::move(ch));
    }
  }
  Expected<Skeleton> built = sk.Build();
  if (!built.ok()) return Status::Error(file + ": " + built.message());
  character.skeleton = std::move(built).value();
  result.characters.push_back(std::move(character));
  result.clips.push_back(std::move(clip));
  return result;
}

Expected<ImportResult> ImportBvh(const std::string& path, const BvhImportOptions& options) {
  Expected<std::string> text = ReadFile(path, options.max_file_bytes);
  if (!text.ok()) return text.status();
  return ImportBvhFromText(*text, path, options);
}

}  // namespace kinevo::core
