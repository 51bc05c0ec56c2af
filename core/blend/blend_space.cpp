#include "core/blend/blend_space.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include <nlohmann/json.hpp>

#include "core/base/json_reader.h"
#include "core/base/status_try.h"
#include "core/base/unique_name.h"
#include "core/direct/gait_fit.h"
#include "core/math/euler.h"
#include "core/project/project.h"

namespace kinevo::core::blend {

namespace {

constexpr float kTwoPi = 2.0f * std::numbers::pi_v<float>;

float Wrap01(float u) {
  u -= std::floor(u);
  return u >= 1.0f ? 0.0f : u;
}

Status ReadAt(const JsonCursor& sample, int dimensions, glm::vec2* out) {
  auto at = sample.Member("at");
  if (!at.ok()) return at.status();
  KINEVO_TRY(at->ExpectArray());
  if (at->size() != size_t(dimensions))
    return at->Error("expected " + std::to_string(dimensions) + " number" +
                     (dimensions == 1 ? " (a 1D space)" : "s (a 2D space)") + ", got " +
                     std::to_string(at->size()));
  for (int k = 0; k < dimensions; ++k) {
    JsonCursor e = at->Element(k);
    auto n = e.Number();
    if (!n.ok()) return n.status();
    if (!std::isfinite(*n) || std::abs(*n) > kMaxParameter)
      return e.Error("expected a number within " + std::to_string(int(kMaxParameter)) + " of 0");
    (*out)[k] = static_cast<float>(*n);
  }
  return Status::Ok();
}

Status ReadSpace(const JsonCursor& c, BlendSpace* out) {
  KINEVO_TRY(c.ExpectKeys({"name", "character", "dimensions", "axes", "samples"}));
  auto name = c.StringAt("name");
  if (!name.ok()) return name.status();
  if (name->empty() || name->size() > 64)
    return c.ErrorAt("name", "expected a name of 1 to 64 characters");
  out->name = *name;
  auto character = c.StringAt("character");
  if (!character.ok()) return character.status();
  if (character->empty()) return c.ErrorAt("character", "expected a character's name");
  out->character = *character;
  KINEVO_TRY(c.OptionalInteger("dimensions", 1, 2, &out->dimensions));
  if (auto axes = c.Find("axes")) {
    KINEVO_TRY(axes->ExpectArray());
    if (axes->size() != size_t(out->dimensions))
      return axes->Error("expected " + std::to_string(out->dimensions) + " axis names, got " +
                         std::to_string(axes->size()));
    for (int k = 0; k < out->dimensions; ++k) {
      auto s = axes->Element(k).String();
      if (!s.ok()) return s.status();
      (k == 0 ? out->axis_x : out->axis_y) = *s;
    }
  }
  auto samples = c.Member("samples");
  if (!samples.ok()) return samples.status();
  KINEVO_TRY(samples->ExpectArray());
  if (samples->size() < 1 || samples->size() > size_t(kMaxSamples))
    return samples->Error("expected 1 to " + std::to_string(kMaxSamples) + " samples, got " +
                          std::to_string(samples->size()));
  for (size_t i = 0; i < samples->size(); ++i) {
    JsonCursor s = samples->Element(i);
    KINEVO_TRY(s.ExpectKeys({"clip", "at"}));
    BlendSample sample;
    auto clip = s.StringAt("clip");
    if (!clip.ok()) return clip.status();
    if (clip->empty()) return s.ErrorAt("clip", "expected a clip's name");
    sample.clip = *clip;
    KINEVO_TRY(ReadAt(s, out->dimensions, &sample.at));
    for (const BlendSample& other : out->samples)
      if (glm::all(glm::lessThan(glm::abs(other.at - sample.at), glm::vec2(1e-5f))))
        return s.ErrorAt("at", "the point repeats the sample of clip '" + other.clip + "'");
    out->samples.push_back(std::move(sample));
  }
  if (out->dimensions == 2 && out->samples.size() >= 2) {
    // Gradient bands need the points to span the plane, or the y axis means
    // nothing and its scale is zero.
    const glm::vec2 a = out->samples[0].at;
    glm::vec2 far = a;
    for (const BlendSample& s : out->samples)
      if (glm::length(s.at - a) > glm::length(far - a)) far = s.at;
    const glm::vec2 d = glm::normalize(far - a);
    bool spans = false;
    for (const BlendSample& s : out->samples) {
      const glm::vec2 r = s.at - a;
      if (std::abs(r.x * d.y - r.y * d.x) > 1e-4f) spans = true;
    }
    if (!spans) return samples->Error("the samples of a 2D space lie on one line (make it 1D)");
  }
  return Status::Ok();
}

// Each axis's extent over the samples, 1 where they do not spread.
glm::vec2 AxisScale(const BlendSpace& space) {
  glm::vec2 lo(1e30f), hi(-1e30f);
  for (const BlendSample& s : space.samples) lo = glm::min(lo, s.at), hi = glm::max(hi, s.at);
  glm::vec2 scale = hi - lo;
  for (int k = 0; k < 2; ++k)
    if (!(scale[k] > 1e-6f)) scale[k] = 1.0f;
  return scale;
}

}  // namespace

int BlendDocument::Find(std::string_view name) const {
  for (size_t i = 0; i < spaces.size(); ++i)
    if (spaces[i].name == name) return static_cast<int>(i);
  return -1;
}

Expected<BlendDocument> ReadBlendDocument(std::string_view text, std::string_view source) {
  auto json = ParseJson(text, source);
  if (!json.ok()) return json.status();
  const JsonCursor root(*json, std::string(source));
  KINEVO_TRY(root.ExpectKeys({"spaces"}));
  auto spaces = root.Member("spaces");
  if (!spaces.ok()) return spaces.status();
  KINEVO_TRY(spaces->ExpectArray());
  if (spaces->size() > size_t(kMaxSpaces))
    return spaces->Error("expected at most " + std::to_string(kMaxSpaces) + " blend spaces, got " +
                         std::to_string(spaces->size()));
  BlendDocument document;
  for (size_t i = 0; i < spaces->size(); ++i) {
    BlendSpace space;
    KINEVO_TRY(ReadSpace(spaces->Element(i), &space));
    if (document.Find(space.name) >= 0)
      return spaces->Element(i).ErrorAt("name", "'" + space.name + "' names two blend spaces");
    document.spaces.push_back(std::move(space));
  }
  return document;
}

std::string WriteBlendDocument(const BlendDocument& document) {
  nlohmann::json spaces = nlohmann::json::array();
  for (const BlendSpace& s : document.spaces) {
    nlohmann::json samples = nlohmann::json::array();
    for (const BlendSample& b : s.samples) {
      nlohmann::json at = nlohmann::json::array({b.at.x});
      if (s.dimensions == 2) at.push_back(b.at.y);
      samples.push_back({{"clip", b.clip}, {"at", at}});
    }
    nlohmann::json axes = nlohmann::json::array({s.axis_x});
    if (s.dimensions == 2) axes.push_back(s.axis_y);
    spaces.push_back({{"name", s.name},
                      {"character", s.character},
                      {"dimensions", s.dimensions},
                      {"axes", axes},
                      {"samples", samples}});
  }
  return nlohmann::json({{"spaces", spaces}}).dump();
}

std::vector<float> Weights1D(std::span<const float> positions, float x) {
  const size_t n = positions.size();
  std::vector<float> w(n, 0.0f);
  if (n == 0) return w;
  // The nearest sample at or below x and the nearest above it.
  int below = -1, above = -1;
  for (size_t i = 0; i < n; ++i) {
    if (positions[i] <= x && (below < 0 || positions[i] > positions[below])) below = int(i);
    if (positions[i] > x && (above < 0 || positions[i] < positions[above])) above = int(i);
  }
  if (below < 0) {
    w[above] = 1.0f;
  } else if (above < 0) {
    w[below] = 1.0f;
  } else {
    const float s = (x - positions[below]) / (positions[above] - positions[below]);
    w[below] = 1.0f - s;
    w[above] = s;
  }
  return w;
}

std::vector<float> WeightsGradientBand(std::span<const glm::vec2> points, glm::vec2 p,
                                       glm::vec2 scale) {
  const size_t n = points.size();
  std::vector<float> w(n, 0.0f);
  if (n == 0) return w;
  if (n == 1) return w[0] = 1.0f, w;
  const glm::vec2 inv = 1.0f / scale;
  float total = 0.0f;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec2 pi = points[i] * inv, r = p * inv - pi;
    float h = 1.0f;
    for (size_t j = 0; j < n && h > 0.0f; ++j) {
      if (j == i) continue;
      const glm::vec2 e = points[j] * inv - pi;
      h = std::min(h, std::clamp(1.0f - glm::dot(r, e) / glm::dot(e, e), 0.0f, 1.0f));
    }
    w[i] = h;
    total += h;
  }
  if (total <= 0.0f) {
    // Cannot happen for distinct points (the sample extreme along p's
    // direction keeps h = 1), but a weight set must never be all zero.
    size_t nearest = 0;
    for (size_t i = 1; i < n; ++i)
      if (glm::length((points[i] - p) * inv) < glm::length((points[nearest] - p) * inv))
        nearest = i;
    w.assign(n, 0.0f);
    w[nearest] = 1.0f;
    return w;
  }
  for (float& x : w) x /= total;
  return w;
}

std::vector<float> BlendWeights(const BlendSpace& space, glm::vec2 p) {
  if (space.dimensions == 1) {
    std::vector<float> xs;
    for (const BlendSample& s : space.samples) xs.push_back(s.at.x);
    return Weights1D(xs, p.x);
  }
  std::vector<glm::vec2> points;
  for (const BlendSample& s : space.samples) points.push_back(s.at);
  return WeightsGradientBand(points, p, AxisScale(space));
}

Expected<BlendEvaluator> BlendEvaluator::Build(const Project& project, const BlendSpace& space,
                                               std::string_view where_in) {
  const std::string where =
      where_in.empty() ? "blend space '" + space.name + "'" : std::string(where_in);
  const int character = project.scene.FindCharacter(space.character);
  if (character < 0)
    return Status::Error(where + ": character '" + space.character + "' does not exist");
  if (space.samples.empty()) return Status::Error(where + ": has no samples");
  BlendEvaluator e;
  e.space_ = space;
  e.skeleton_ = project.scene.characters[character].skeleton;
  auto joints = direct::BipedJoints::Find(e.skeleton_, space.character);
  if (joints.ok()) e.joints_ = *joints;
  std::vector<bool> animated(e.skeleton_.DofCount(), false);
  for (const BlendSample& s : space.samples) {
    const int clip = project.FindClip(s.clip);
    if (clip < 0) return Status::Error(where + ": clip '" + s.clip + "' does not exist");
    const Clip& c = project.clips[clip];
    if (c.character != space.character)
      return Status::Error(where + ": clip '" + s.clip + "' animates '" + c.character + "', not '" +
                           space.character + "'");
    e.clips_.push_back(c);
    e.dof_channels_.push_back(ResolveDofChannels(c, e.skeleton_));
    bool any = false;
    for (size_t ch = 0; ch < c.channels.size(); ++ch) {
      const int dof = e.dof_channels_.back()[ch];
      if (dof >= 0 && IsAnimated(c.channels[ch])) animated[dof] = any = true;
    }
    if (!any) return Status::Error(where + ": clip '" + s.clip + "' animates no DOF");
    SourceCycle src;
    src.period = c.duration;
    if (joints.ok() && c.loop) {
      if (auto cycle = direct::AnalyseGait(e.skeleton_, *joints, c); cycle.ok()) {
        // The left foot's touchdown: the first planted sample after an
        // airborne one (cyclically); a foot that never lifts leaves phase 0.
        const int n = cycle->frames;
        const std::vector<int> downs =
            Touchdowns(std::span(cycle->planted).first(size_t(n)), 0, std::max(1, n / 8));
        const int touchdown = downs.empty() ? -1 : downs[0];
        src.gait = true;
        src.period = cycle->period;
        src.speed = cycle->advance / cycle->period;
        src.phase = touchdown < 0 ? 0.0f : float(touchdown) / float(n);
      }
    }
    e.sources_.push_back(src);
  }
  for (int d = 0; d < e.skeleton_.DofCount(); ++d)
    if (animated[d]) e.animated_dofs_.push_back(d);
  for (int j = 0; j < e.skeleton_.JointCount(); ++j) {
    const auto& r = e.skeleton_.joint(j).rotation_dof;
    if (r[0] >= 0 && r[1] >= 0 && r[2] >= 0 && (animated[r[0]] || animated[r[1]] || animated[r[2]]))
      e.ball_joints_.push_back(j);
  }
  return e;
}

std::vector<int> Touchdowns(std::span<const std::array<bool, 2>> planted, int foot, int min_gap) {
  const int n = static_cast<int>(planted.size());
  std::vector<int> downs;
  if (n == 0) return downs;
  int first_planted = -1;
  for (int k = 0; k < n && first_planted < 0; ++k)
    if (planted[k][foot]) first_planted = k;
  if (first_planted < 0) return downs;
  // Walk once round the cycle from a planted sample; a run of airborne
  // samples at least min_gap long ends a stance, and its end is a touchdown.
  int gap = 0;
  for (int i = 1; i <= n; ++i) {
    const int k = (first_planted + i) % n;
    if (!planted[k][foot]) {
      ++gap;
      continue;
    }
    if (gap >= min_gap) downs.push_back(k);
    gap = 0;
  }
  std::sort(downs.begin(), downs.end());
  return downs;
}

BlendMix BlendEvaluator::MixAt(glm::vec2 p, bool calibrate) const {
  BlendMix mix;
  mix.weights = BlendWeights(space_, p);
  float wv = 0.0f, wvt = 0.0f, wt = 0.0f;
  glm::vec2 phase(0.0f);
  for (size_t i = 0; i < sources_.size(); ++i) {
    const float w = mix.weights[i];
    const SourceCycle& s = sources_[i];
    wv += w * s.speed;
    wvt += w * s.speed * s.period;
    wt += w * s.period;
    phase += w * glm::vec2(std::cos(kTwoPi * s.phase), std::sin(kTwoPi * s.phase));
  }
  mix.speed = wv;
  mix.period = wv > 1e-6f ? wvt / wv : wt;
  mix.phase = glm::length(phase) > 1e-6f ? Wrap01(std::atan2(phase.y, phase.x) / kTwoPi) : 0.0f;
  if (calibrate && joints_ && wv > 1e-6f) {
    // A pure sample is its own clip: nothing to correct.
    bool pure = false;
    for (float w : mix.weights) pure = pure || w > 1.0f - 1e-6f;
    if (!pure) {
      auto cycle = direct::AnalyseGait(skeleton_, *joints_, BakeMix(mix, "calibrate", 60.0f));
      if (cycle.ok() && cycle->advance > 0.0f) mix.period = cycle->advance / wv;
    }
  }
  return mix;
}

void BlendEvaluator::PoseAt(const BlendMix& mix, float u, std::span<float> q) const {
  const int dofs = skeleton_.DofCount();
  std::vector<float> one(dofs);
  for (int d = 0; d < dofs; ++d) q[d] = 0.0f;
  // Joints with three rotation DOFs mix as rotations: the weighted sum of
  // their quaternions, each turned into the first source's hemisphere (q and
  // -q are one rotation), normalised (nlerp). The other DOFs (translations,
  // hinges and two-axis joints, whose mixed rotation could need an axis they
  // lack) mix linearly.
  std::vector<glm::quat> sum(ball_joints_.size(), glm::quat(0.0f, 0.0f, 0.0f, 0.0f));
  bool first = true;
  float total = 0.0f;
  for (size_t i = 0; i < clips_.size(); ++i) {
    const float w = mix.weights[i];
    if (w <= 0.0f) continue;
    const SourceCycle& s = sources_[i];
    // Every source at the same phase from its own left touchdown; the mix's
    // phase 0 sits at the weighted origin, so a pure sample plays its clip
    // unshifted. A clip that is not a cycle plays once over the mix.
    const float time = clips_[i].loop ? Wrap01(u + s.phase - mix.phase) * clips_[i].duration
                                      : std::clamp(u, 0.0f, 1.0f) * clips_[i].duration;
    SamplePose(clips_[i], dof_channels_[i], skeleton_, time, one);
    for (int d = 0; d < dofs; ++d) q[d] += w * one[d];
    for (size_t k = 0; k < ball_joints_.size(); ++k) {
      const Joint& j = skeleton_.joint(ball_joints_[k]);
      glm::quat r = EulerToQuat(j.order, glm::vec3(one[j.rotation_dof[0]], one[j.rotation_dof[1]],
                                                   one[j.rotation_dof[2]]));
      if (!first && glm::dot(sum[k], r) < 0.0f) r = -r;
      sum[k] += w * r;
    }
    first = false;
    total += w;
  }
  if (total > 0.0f && std::abs(total - 1.0f) > 1e-6f)
    for (int d = 0; d < dofs; ++d) q[d] /= total;
  for (size_t k = 0; k < ball_joints_.size(); ++k) {
    const float norm = glm::length(sum[k]);
    if (!(norm > 1e-6f)) continue;  // opposite rotations cancel: keep the Euler mix
    const Joint& j = skeleton_.joint(ball_joints_[k]);
    const auto& d = j.rotation_dof;
    // Of the Euler triples of the mixed rotation, the one nearest the
    // angles' own mix (so a cycle's angles do not jump by 2 pi).
    const glm::vec3 mean(q[d[0]], q[d[1]], q[d[2]]);
    const glm::vec3 angles = QuatToEulerNear(j.order, sum[k] / norm, mean);
    // Where the two mixes agree (one source, equal rotations, one axis
    // moving) keep the mean exactly: the round trip through a quaternion
    // would only add float noise to channels that are constant or linear.
    const glm::vec3 off = glm::abs(angles - mean);
    if (std::max({off.x, off.y, off.z}) < 1e-5f) continue;
    for (int axis = 0; axis < 3; ++axis) q[d[axis]] = skeleton_.dof(d[axis]).Clamp(angles[axis]);
  }
}

Clip BlendEvaluator::Bake(glm::vec2 p, std::string name, float frame_rate) const {
  return BakeMix(MixAt(p), std::move(name), frame_rate);
}

Clip BlendEvaluator::BakeMix(const BlendMix& mix, std::string name, float frame_rate) const {
  Clip clip;
  clip.name = std::move(name);
  clip.character = space_.character;
  clip.frame_rate = frame_rate;
  clip.loop = true;
  clip.label = clips_.empty() ? "" : clips_[0].label;
  const int frames = std::max(2, static_cast<int>(std::lround(mix.period * frame_rate)));
  clip.duration = mix.period;
  std::vector<std::vector<Key>> keys(animated_dofs_.size());
  std::vector<float> q(skeleton_.DofCount());
  for (int f = 0; f <= frames; ++f) {
    // The last key repeats the first so the loop closes exactly.
    PoseAt(mix, f == frames ? 0.0f : float(f) / float(frames), q);
    const float t = f == frames ? mix.period : mix.period * float(f) / float(frames);
    for (size_t k = 0; k < animated_dofs_.size(); ++k)
      keys[k].push_back(MakeKey(t, q[animated_dofs_[k]], Interpolation::kLinear));
  }
  for (size_t k = 0; k < animated_dofs_.size(); ++k) {
    Channel ch;
    ch.target = skeleton_.dof(animated_dofs_[k]).name;
    ch.curve = Curve(std::move(keys[k]));
    clip.channels.push_back(std::move(ch));
  }
  return clip;
}

float MeasuredSpeed(const Skeleton& skeleton, std::string_view character, const Clip& clip) {
  auto joints = direct::BipedJoints::Find(skeleton, character);
  if (!joints.ok()) return 0.0f;
  auto cycle = direct::AnalyseGait(skeleton, *joints, clip);
  if (!cycle.ok()) return 0.0f;
  return cycle->advance / cycle->period;
}

}  // namespace kinevo::core::blend

namespace kinevo::core::blend {

Expected<BlendSpace> MakeSpeedSpace(const Project& project, std::string name,
                                    std::span<const std::string> clips) {
  BlendSpace space;
  space.name = std::move(name);
  const std::string where = "blend space '" + space.name + "'";
  if (clips.empty()) return Status::Error(where + ": no clips given");
  for (const std::string& c : clips) {
    const int i = project.FindClip(c);
    if (i < 0) return Status::Error(where + ": clip '" + c + "' does not exist");
    const Clip& clip = project.clips[i];
    if (space.character.empty()) space.character = clip.character;
    if (clip.character != space.character)
      return Status::Error(where + ": clip '" + c + "' animates '" + clip.character + "', not '" +
                           space.character + "'");
    const int ch = project.scene.FindCharacter(clip.character);
    if (ch < 0) return Status::Error(where + ": character '" + clip.character + "' does not exist");
    const float v = MeasuredSpeed(project.scene.characters[ch].skeleton, clip.character, clip);
    if (!(v > 0.0f))
      return Status::Error(where + ": clip '" + c + "' is not a gait (no planted feet found)");
    for (const BlendSample& s : space.samples)
      if (std::abs(s.at.x - v) < 0.01f)
        return Status::Error(where + ": clips '" + s.clip + "' and '" + c +
                             "' have the same speed");
    space.samples.push_back({c, {std::round(v * 1000.0f) / 1000.0f, 0.0f}});
  }
  return space;
}

}  // namespace kinevo::core::blend

namespace kinevo::core::blend {

Expected<BlendDocument> ProjectBlendDocument(const Project& project, std::string_view source) {
  auto it = project.extensions.find(kExtensionName);
  if (it == project.extensions.end()) return BlendDocument{};
  return ReadBlendDocument(it->second, std::string(source) + " /extensions/blend");
}

Expected<std::unique_ptr<Command>> PutBlendSpaceCommand(const Project& project, BlendSpace space) {
  auto doc = ProjectBlendDocument(project);
  if (!doc.ok()) return doc.status();
  const std::string label = "New blend space '" + space.name + "'";
  if (const int i = doc->Find(space.name); i >= 0)
    doc->spaces[i] = std::move(space);
  else
    doc->spaces.push_back(std::move(space));
  // What is stored must read back: the same checks as loading.
  const std::string text = WriteBlendDocument(*doc);
  auto check = ReadBlendDocument(text, "blend space");
  if (!check.ok()) return check.status();
  return SetExtensionCommand(kExtensionName, text, label);
}

Expected<std::unique_ptr<Command>> BakeBlendCommand(const Project& project, std::string_view name,
                                                    glm::vec2 p, std::string clip_name) {
  auto doc = ProjectBlendDocument(project);
  if (!doc.ok()) return doc.status();
  const int i = doc->Find(name);
  if (i < 0) return Status::Error("Bake blend: no blend space '" + std::string(name) + "'");
  auto e = BlendEvaluator::Build(project, doc->spaces[i]);
  if (!e.ok()) return e.status();
  std::set<std::string> taken;
  for (const Clip& c : project.clips) taken.insert(c.name);
  Clip clip = e->Bake(p, UniqueName(clip_name, taken));
  std::vector<std::unique_ptr<Command>> steps;
  steps.push_back(AddClipCommand(std::move(clip)));
  return MacroCommand("Bake blend space '" + std::string(name) + "'", std::move(steps));
}

}  // namespace kinevo::core::blend
