// Sections: 1. per-character setup  2. the pose of one state (for the
// planner's joint-level prediction)  3. fitting a whole trajectory (cycle
// extension, displacement mapping, mode overlays)  4. planting the feet
// 5. checking and reporting  6. SolveCommand.
#include "core/direct/solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <type_traits>

#include <glm/gtc/quaternion.hpp>

#include "core/base/status_try.h"
#include "core/blend/blend_space.h"
#include "core/direct/gait_fit.h"
#include "core/direct/spacetime.h"
#include "core/skeleton/ik.h"

namespace kinevo::core::direct {

namespace {

constexpr float kPi = std::numbers::pi_v<float>;
constexpr float kStandBlend = 0.35f;  // seconds to settle into / out of standing
constexpr float kOverlayRamp = 0.3f;  // seconds a duck or a handshake fades in and out

float Heading(glm::vec2 d) {
  return std::atan2(d.x, d.y);
}  // radians about +Y from +Z
float Wrap(float a) {
  return a - 2.0f * kPi * std::round(a / (2.0f * kPi));
}

// ---- 1. setup ---------------------------------------------------------------
struct Actor {
  const Skeleton* skeleton = nullptr;
  BipedJoints joints;
  GaitCycle cycle;
  BodyShape shape;
  glm::vec3 node{0.0f};               // the character node's world position
  std::vector<float> rest;            // the standing pose (GaitCycle::stand_phase)
  std::array<float, 2> leg_length{};  // hip to knee plus knee to ankle at rest, per side
};

Expected<Actor> MakeActor(const Project& project, const DirectedCharacter& c,
                          std::string_view source) {
  const std::string where = std::string(source) + ": directed character '" + c.character + "'";
  const int ci = project.scene.FindCharacter(c.character);
  if (ci < 0) return Status::Error(where + " is not in the scene");
  const Character& ch = project.scene.characters[ci];
  Actor a;
  a.skeleton = &ch.skeleton;
  auto joints = BipedJoints::Find(ch.skeleton, c.character);
  if (!joints.ok()) return Status::Error(std::string(source) + ": " + joints.message());
  a.joints = *joints;
  Expected<GaitCycle> cycle = Status::Error("");
  if (!c.blend.empty()) {
    // The gait for this path's speed: the blend space's mix there.
    auto doc = blend::ProjectBlendDocument(project, source);
    if (!doc.ok()) return doc.status();
    const int b = doc->Find(c.blend);
    if (b < 0) return Status::Error(where + ": blend space '" + c.blend + "' does not exist");
    if (doc->spaces[b].character != c.character)
      return Status::Error(where + ": blend space '" + c.blend + "' blends '" +
                           doc->spaces[b].character + "', not this character");
    auto e = blend::BlendEvaluator::Build(project, doc->spaces[b], where);
    if (!e.ok()) return e.status();
    cycle = AnalyseGait(ch.skeleton, a.joints, e->Bake({c.speed, 0.0f}, c.blend, 60.0f));
  } else {
    const int clip = project.FindClip(c.clip);
    if (clip < 0) return Status::Error(where + ": clip '" + c.clip + "' does not exist");
    if (project.clips[clip].character != c.character)
      return Status::Error(where + ": clip '" + c.clip + "' animates '" +
                           project.clips[clip].character + "', not this character");
    cycle = AnalyseGait(ch.skeleton, a.joints, project.clips[clip]);
  }
  if (!cycle.ok()) return Status::Error(where + ": " + cycle.message());
  a.cycle = std::move(*cycle);
  a.shape = BodyShape::For(ch.skeleton);
  const std::vector<glm::mat4> world = project.scene.WorldMatrices();
  if (ch.node >= 0) {
    const glm::mat4& m = world[ch.node];
    const glm::mat3 r(m);
    if (glm::length(r[0] - glm::vec3(1, 0, 0)) > 1e-4f ||
        glm::length(r[1] - glm::vec3(0, 1, 0)) > 1e-4f ||
        glm::length(r[2] - glm::vec3(0, 0, 1)) > 1e-4f)
      return Status::Error(where +
                           ": its node is rotated or scaled; paths are solved for "
                           "characters whose nodes are only moved");
    a.node = glm::vec3(m[3]);
  }
  a.rest.resize(ch.skeleton.DofCount());
  a.cycle.PoseAt(a.cycle.stand_phase, a.rest);
  const std::vector<glm::mat4> rest = ch.skeleton.Forward(ch.skeleton.DefaultPose());
  for (int side = 0; side < 2; ++side) {
    const auto& leg = a.joints.legs[side];
    a.leg_length[side] = glm::distance(glm::vec3(rest[leg[0]][3]), glm::vec3(rest[leg[1]][3])) +
                         glm::distance(glm::vec3(rest[leg[1]][3]), glm::vec3(rest[leg[2]][3]));
  }
  return a;
}

void ToWorld(const Skeleton& s, std::span<const float> q, glm::vec3 node,
             std::vector<glm::mat4>* scratch, BodyPose* out) {
  scratch->resize(s.JointCount());
  s.Forward(q, *scratch);
  out->joints.resize(s.JointCount());
  for (int j = 0; j < s.JointCount(); ++j) out->joints[j] = glm::vec3((*scratch)[j][3]) + node;
}

// Places the root of pose q at ground point `xz` (world) turned to `heading`.
void PlaceRoot(const Actor& a, glm::vec2 xz, float heading, std::span<float> q, glm::vec3* euler) {
  const Joint& root = a.skeleton->joint(a.joints.root);
  q[a.joints.root_translation[0]] = xz.x - a.node.x - root.rest_translation.x;
  q[a.joints.root_translation[2]] = xz.y - a.node.z - root.rest_translation.z;
  TurnRoot(*a.skeleton, a.joints.root, Wrap(heading - Heading(a.cycle.heading)), q, euler);
}

// ---- 2. one state's pose (no history: the planner's prediction) -------------
void QuickPose(const Actor& a, const GroundPath& path, const AgentState& st, BodyPose* out,
               std::vector<float>* q, std::vector<glm::mat4>* scratch) {
  q->resize(a.skeleton->DofCount());
  const float phase = st.s / a.cycle.advance;
  a.cycle.PoseAt(phase, *q);
  const glm::vec2 t = path.Tangent(st.s);
  const glm::vec2 xz = path.Position(st.s) + glm::vec2(-t.y, t.x) * st.lateral;
  glm::vec3 euler(0.0f);
  PlaceRoot(a, xz, Heading(t), *q, &euler);
  ToWorld(*a.skeleton, *q, a.node, scratch, out);
}

// ---- 3. fitting a trajectory -------------------------------------------------
struct Fitted {
  std::vector<float> q;  // frames x dofs
  std::vector<std::array<bool, 2>> planted;
  std::vector<float> heading;  // radians, per frame
};

// Contiguous runs of one mode: [first, last] frames.
struct Run {
  Mode mode;
  int first, last;
};
std::vector<Run> Runs(const std::vector<AgentState>& states) {
  std::vector<Run> runs;
  for (int f = 0; f < static_cast<int>(states.size()); ++f) {
    if (runs.empty() || runs.back().mode != states[f].mode)
      runs.push_back({states[f].mode, f, f});
    else
      runs.back().last = f;
  }
  return runs;
}

// 0 -> 1 over `ramp` frames after `first`, 1 -> 0 before `last`.
float Ramp(int f, const Run& r, float ramp_frames) {
  const float in = (f - r.first + 1) / ramp_frames, out = (r.last - f + 1) / ramp_frames;
  const float w = std::clamp(std::min(in, out), 0.0f, 1.0f);
  return w * w * (3.0f - 2.0f * w);
}

Fitted Fit(const Actor& a, int index, const Plan& plan, const DirectScene& scene) {
  const int frames = plan.frame_count;
  const int dofs = a.skeleton->DofCount();
  const float fps = plan.frame_rate;
  const GroundPath& path = plan.paths[index];
  const std::vector<AgentState>& st = plan.states[index];
  const GaitCycle& cyc = a.cycle;
  Fitted out;
  out.q.assign(static_cast<size_t>(frames) * dofs, 0.0f);
  out.planted.assign(frames, {false, false});
  out.heading.assign(frames, 0.0f);

  // Standing weight: eases in when the character stops, out when it moves.
  std::vector<float> stand(frames, 0.0f);
  float w = 0.0f;
  for (int f = 0; f < frames; ++f) {
    const int g = std::min(f + 1, frames - 1);
    const bool moving =
        st[g].s > st[f].s + 1e-5f || std::abs(st[g].lateral - st[f].lateral) > 1e-5f;
    if (f == 0) w = moving ? 0.0f : 1.0f;
    w = std::clamp(w + (moving ? -1.0f : 1.0f) / (kStandBlend * fps), 0.0f, 1.0f);
    stand[f] = w * w * (3.0f - 2.0f * w);
  }
  // Heading: the direction of the root's motion on the ground (path tangent
  // turned by the sideways step), toward the partner while shaking hands,
  // held while standing; eased so a turn takes a few frames.
  float heading = Heading(path.Tangent(st[0].s));
  for (int f = 0; f < frames; ++f) {
    const int f0 = std::max(f - 1, 0), f1 = std::min(f + 1, frames - 1);
    const float ds = st[f1].s - st[f0].s;
    float target = heading;
    if (st[f].partner >= 0) {
      const glm::vec2 d =
          plan.Root(st[f].partner, plan.states[st[f].partner][f]) - plan.Root(index, st[f]);
      if (glm::length(d) > 1e-3f) target = Heading(d);
    } else if (ds > 1e-4f) {
      const glm::vec2 t = path.Tangent(st[f].s);
      const float slope = (st[f1].lateral - st[f0].lateral) / ds;
      target = Heading(t) + std::atan(slope) * -1.0f;
    }
    heading += Wrap(target - heading) * std::min(1.0f, 8.0f / fps);
    out.heading[f] = heading;
  }

  const std::vector<Run> runs = Runs(st);
  std::vector<int> run_of(frames);
  for (int r = 0; r < static_cast<int>(runs.size()); ++r)
    for (int f = runs[r].first; f <= runs[r].last; ++f) run_of[f] = r;
  // Span heights: the arc must clear every barrier the root passes over.
  std::vector<float> span_height(runs.size(), 0.0f);
  for (size_t r = 0; r < runs.size(); ++r) {
    if (runs[r].mode != Mode::kSpan) continue;
    const float len = static_cast<float>(runs[r].last - runs[r].first + 2);
    float h = 0.15f;
    for (int f = runs[r].first; f <= runs[r].last; ++f) {
      const float u = (f - runs[r].first + 1) / len;
      const glm::vec2 p = plan.Root(index, st[f]);
      for (const DirectProp& prop : scene.props) {
        float need = 0.0f;
        if (prop.kind == PropKind::kBarrier && prop.Contains(p, 0.3f)) need = prop.height + 0.1f;
        if (prop.kind == PropKind::kTrap && prop.Contains(p, 0.3f)) need = 0.15f;
        h = std::max(h, need / std::max(0.2f, 4.0f * u * (1.0f - u)));
      }
    }
    span_height[r] = std::min(h, 0.9f);
  }

  std::vector<glm::mat4> scratch;
  std::vector<float> q(dofs);
  glm::vec3 euler(0.0f);
  {
    std::vector<float> q0(dofs);
    cyc.PoseAt(0.0f, q0);
    const Joint& root = a.skeleton->joint(a.joints.root);
    for (int axis = 0; axis < 3; ++axis)
      if (root.rotation_dof[axis] >= 0) euler[axis] = q0[root.rotation_dof[axis]];
  }
  for (int f = 0; f < frames; ++f) {
    const AgentState& s = st[f];
    const float phase = s.s / cyc.advance;
    const float u = phase - std::floor(phase);
    cyc.PoseAt(phase, q);
    const float wstand = stand[f];
    for (int d = 0; d < dofs; ++d) q[d] += (a.rest[d] - q[d]) * wstand;
    // Cycle extension and displacement mapping: the root's ground travel
    // within the cycle around its mean advance, added along the path.
    const glm::vec2 travel = cyc.TravelAt(u);
    const float along = s.s + (travel.x - cyc.advance * u) * (1.0f - wstand);
    const glm::vec2 t = path.Tangent(along);
    const glm::vec2 right{-t.y, t.x};
    const glm::vec2 xz = path.Position(along) + right * (s.lateral + travel.y * (1.0f - wstand));
    PlaceRoot(a, xz, out.heading[f], q, &euler);
    std::array<bool, 2> planted = cyc.PlantedAt(u);
    if (wstand > 0.999f)
      planted = {true, true};
    else if (wstand > 0.0f)
      planted = {false, false};

    const Run& run = runs[run_of[f]];
    const int ty = a.joints.root_translation[1];
    const float ramp = kOverlayRamp * fps;
    switch (s.mode) {
      case Mode::kSpan: {
        const float v = (f - run.first + 1) / static_cast<float>(run.last - run.first + 2);
        if (ty >= 0) q[ty] += span_height[run_of[f]] * 4.0f * v * (1.0f - v);
        planted = {false, false};
        break;
      }
      case Mode::kDuck: {
        float lowest = a.joints.height;
        for (const DirectProp& prop : scene.props)
          if ((prop.kind == PropKind::kDoor || prop.kind == PropKind::kTunnel) &&
              prop.Contains(plan.Root(index, s), 1.0f))
            lowest = std::min(lowest, prop.height);
        const float depth =
            std::clamp(a.joints.height - lowest + 0.12f, 0.0f, 0.35f * a.joints.hip_height);
        const float wd = Ramp(f, run, ramp);
        if (ty >= 0) q[ty] -= depth * wd;
        if (a.joints.spine_pitch >= 0) q[a.joints.spine_pitch] += 1.2f * depth * wd;
        if (a.joints.neck_pitch >= 0) q[a.joints.neck_pitch] -= 0.6f * depth * wd;
        break;
      }
      case Mode::kNod: {
        const float v = (f - run.first + 1) / static_cast<float>(run.last - run.first + 2);
        if (a.joints.neck_pitch >= 0) q[a.joints.neck_pitch] += 0.35f * std::sin(kPi * v);
        break;
      }
      case Mode::kSkip: {
        const float hop = 0.06f * std::abs(std::sin(2.0f * kPi * u));
        if (ty >= 0) q[ty] += hop;
        if (hop > 0.01f) planted = {false, false};
        break;
      }
      case Mode::kHandshake: {
        if (a.joints.right_arm[0] < 0 || s.partner < 0) break;
        const glm::vec2 mine = plan.Root(index, s);
        const glm::vec2 theirs = plan.Root(s.partner, plan.states[s.partner][f]);
        const glm::vec2 mid = 0.5f * (mine + theirs);
        const float shake = 0.03f * std::sin(2.0f * kPi * 2.5f * f / fps);
        const glm::vec3 target(mid.x - a.node.x, 0.62f * a.joints.height + shake, mid.y - a.node.z);
        auto chain = IkChain(*a.skeleton, a.joints.right_arm[0], a.joints.right_arm[2]);
        if (!chain.ok()) break;
        std::vector<float> reach = q;
        IkOptions ik;
        ik.restarts = 2;
        SolveCcd(*a.skeleton, *chain, target, reach, ik);
        const float wh = Ramp(f, run, ramp);
        for (int d = 0; d < dofs; ++d) q[d] += (reach[d] - q[d]) * wh;
        break;
      }
      default:
        break;
    }
    out.planted[f] = planted;
    std::copy(q.begin(), q.end(), out.q.begin() + static_cast<size_t>(f) * dofs);
  }
  return out;
}

// ---- 3b. the space-time pass and the limb filter ------------------------------
// A body that must move away from another at one frame: d(f) . away >= need.
struct KeepOut {
  int frame = 0;
  glm::vec2 away{1.0f, 0.0f};  // unit, on the ground
  float need = 0.0f;           // metres
};

// Cutting-plane rounds of the reach rows (each one KKT solve or a few).
constexpr int kReachRounds = 8;

struct RectifyStats {
  int rounds = 0;
  int active = 0;
  float shift_max = 0.0f;
};

// The planted stretches of one foot: [first, last] frames.
std::vector<std::pair<int, int>> Stances(const Fitted& fit, int side) {
  std::vector<std::pair<int, int>> out;
  const int frames = static_cast<int>(fit.planted.size());
  for (int f = 0; f < frames; ++f) {
    if (!fit.planted[f][side]) continue;
    const int first = f;
    while (f + 1 < frames && fit.planted[f + 1][side]) ++f;
    out.push_back({first, f});
  }
  return out;
}

// Solving after the fit, for one character (the solver calls it per
// character; the others enter only through `keep_out`). Unknowns: the root's
// ground displacement d(f) = (dx, dz) per frame. Rows: d = 0 at the first
// and last frames, at arrival and at the ends of a handshake (the path's
// points and times and the meeting stay where the planner put them); for
// each stance frame f of a foot planted at frame f0, the hip within reach of
// the plant, |h0(f) + d(f) - d(f0)| <= r(f) with h0 the fit's hip offset
// from the planted ankle on the ground and r the ground reach left by the
// hip's height above the ankle (as cutting planes, below); and each
// keep-out. Then the Kalman smoother on the limbs; the IK pins the feet
// after this returns.
void Rectify(const Actor& a, int index, const Plan& plan, const std::vector<KeepOut>& keep_out,
             const SolveOptions& o, Fitted* fit, RectifyStats* stats) {
  const Skeleton& sk = *a.skeleton;
  const int dofs = sk.DofCount();
  const int frames = static_cast<int>(fit->planted.size());
  const int tx = a.joints.root_translation[0], tz = a.joints.root_translation[2];
  if (o.spacetime && frames >= 3) {
    // The fitted hips and ankles once (d moves them rigidly on the ground).
    std::vector<std::array<glm::vec3, 2>> hip(frames), ankle(frames);
    std::vector<glm::mat4> global(sk.JointCount());
    for (int f = 0; f < frames; ++f) {
      sk.Forward(std::span<const float>(fit->q.data() + static_cast<size_t>(f) * dofs, dofs),
                 global);
      for (int side = 0; side < 2; ++side) {
        hip[f][side] = glm::vec3(global[a.joints.legs[side][0]][3]);
        ankle[f][side] = glm::vec3(global[a.joints.legs[side][2]][3]);
      }
    }
    SpaceTimeProblem p;
    p.frames = frames;
    p.channels = 2;
    p.smoothness = o.smoothness;
    auto pin = [&](int f) {
      for (int c = 0; c < 2; ++c) p.equalities.push_back({{{f, c, 1.0f}}, 0.0f});
    };
    pin(0);
    pin(frames - 1);
    const std::vector<AgentState>& st = plan.states[index];
    const int arrival = plan.arrival[index] >= 0.0f
                            ? static_cast<int>(std::lround(plan.arrival[index] * plan.frame_rate))
                            : -1;
    if (arrival > 0 && arrival < frames - 1) pin(arrival);
    for (int f = 1; f + 1 < frames; ++f)
      if ((st[f].partner >= 0) != (st[f - 1].partner >= 0) ||
          (st[f].partner >= 0) != (st[f + 1].partner >= 0))
        pin(f);
    std::vector<float> d(static_cast<size_t>(frames) * 2, 0.0f);
    std::array<std::vector<std::pair<int, int>>, 2> stances = {Stances(*fit, 0), Stances(*fit, 1)};
    // The reach |h0 + D| <= r (h0 the fit's hip offset from the plant, D =
    // d(f) - d(f0)) is a disc; each row is the half-plane tangent to it in the
    // direction u of the current offset, u . D <= r - u . h0, which holds
    // for every point of the disc. Rows accumulate (cutting planes) until no
    // stance frame is outside its disc: first the frames within 15 cm of
    // their reach, then each round the ones still outside.
    for (const KeepOut& k : keep_out)
      p.inequalities.push_back({{{k.frame, 0, -k.away.x}, {k.frame, 1, -k.away.y}}, -k.need});
    for (int round = 0; round < kReachRounds; ++round) {
      int added = 0;
      for (int side = 0; side < 2; ++side) {
        const float reach = o.reach_margin * a.leg_length[side];
        for (const auto& [f0, f1] : stances[side]) {
          const glm::vec2 d0(d[f0 * 2], d[f0 * 2 + 1]);
          const glm::vec2 plant(ankle[f0][side].x, ankle[f0][side].z);
          for (int f = f0 + 1; f <= f1; ++f) {
            // The ground reach left by the hip's height above the ankle, and
            // never less than the fit's own (a leg straight at mid-stance
            // reaches its fitted ankle, whatever the margin says).
            const float dy = hip[f][side].y - ankle[f][side].y;
            const glm::vec2 hip_g(hip[f][side].x, hip[f][side].z);
            const float own = glm::distance(hip_g, glm::vec2(ankle[f][side].x, ankle[f][side].z));
            const float r = std::max(std::sqrt(std::max(0.0f, reach * reach - dy * dy)), own);
            const glm::vec2 h0 = hip_g - plant;
            const glm::vec2 h = h0 + glm::vec2(d[f * 2], d[f * 2 + 1]) - d0;
            const float len = glm::length(h);
            if (len < 1e-5f || len < (round == 0 ? r - 0.15f : r + 1e-4f)) continue;
            const glm::vec2 u = h / len;
            p.inequalities.push_back(
                {{{f, 0, u.x}, {f, 1, u.y}, {f0, 0, -u.x}, {f0, 1, -u.y}}, r - glm::dot(u, h0)});
            ++added;
          }
        }
      }
      if (added == 0 && round > 0) break;
      if (p.inequalities.empty()) break;
      auto sol = SolveSpaceTime(p);
      if (!sol.ok()) break;  // keep the last displacement: the IK still pins the feet
      d = std::move(sol->displacement);
      stats->active = sol->active;
      stats->rounds = round + 1;
    }
    for (int f = 0; f < frames; ++f) {
      float* q = fit->q.data() + static_cast<size_t>(f) * dofs;
      q[tx] += d[f * 2];
      q[tz] += d[f * 2 + 1];
      stats->shift_max = std::max(stats->shift_max, glm::length(glm::vec2(d[f * 2], d[f * 2 + 1])));
    }
  }
  if (o.filter_limbs && frames >= 2) {
    KalmanSettings ks = o.limb_filter;
    ks.dt = 1.0f / plan.frame_rate;
    std::vector<float> channel(frames);
    for (int dof = 0; dof < dofs; ++dof) {
      if (sk.dof(dof).joint == a.joints.root) continue;
      for (int f = 0; f < frames; ++f) channel[f] = fit->q[static_cast<size_t>(f) * dofs + dof];
      SmoothConstantVelocity(channel, ks);
      for (int f = 0; f < frames; ++f) fit->q[static_cast<size_t>(f) * dofs + dof] = channel[f];
    }
  }
}

// ---- 3c. the per-character cache key (SolveCache) -------------------------------
template <typename T>
void AppendBytes(std::string* key, const T* data, size_t count) {
  static_assert(std::is_trivially_copyable_v<T>);
  key->append(reinterpret_cast<const char*>(data), count * sizeof(T));
}
template <typename T>
void AppendValue(std::string* key, const T& v) {
  AppendBytes(key, &v, 1);
}

// Everything Fit and PlantFeet read for character `index`, as bytes: equal
// keys give byte-identical clips. States are written field by field (no
// padding bytes in the key).
std::string FitKey(const Actor& a, int index, const Plan& plan, const DirectScene& scene,
                   const SolveOptions& o) {
  std::string key;
  // The space-time pass and the limb filter.
  AppendValue(&key, o.spacetime);
  AppendValue(&key, o.smoothness);
  AppendValue(&key, o.reach_margin);
  AppendValue(&key, o.keep_out);
  AppendValue(&key, o.keep_out_rounds);
  AppendValue(&key, o.filter_limbs);
  AppendValue(&key, o.limb_filter);
  AppendBytes(&key, a.leg_length.data(), a.leg_length.size());
  const DirectedCharacter& c = scene.characters[index];
  key += scene.clip_prefix + c.character;
  key.push_back('\0');
  AppendValue(&key, plan.frame_rate);
  AppendValue(&key, plan.frame_count);
  // The actor: gait cycle, node, rest pose, the biped's joints and skeleton.
  const GaitCycle& g = a.cycle;
  AppendValue(&key, g.period);
  AppendValue(&key, g.advance);
  AppendValue(&key, g.heading);
  AppendValue(&key, g.frames);
  AppendValue(&key, g.dof_count);
  AppendValue(&key, g.stand_phase);
  AppendBytes(&key, g.pose.data(), g.pose.size());
  AppendBytes(&key, g.travel.data(), g.travel.size());
  for (const auto& p : g.planted) key.push_back(char(p[0] | (p[1] << 1)));
  AppendValue(&key, a.node);
  AppendBytes(&key, a.rest.data(), a.rest.size());
  AppendValue(&key, a.joints.root);
  AppendValue(&key, a.joints.root_translation);
  AppendValue(&key, a.joints.legs);
  AppendValue(&key, a.joints.right_arm);
  AppendValue(&key, a.joints.spine_pitch);
  AppendValue(&key, a.joints.neck_pitch);
  AppendValue(&key, a.joints.height);
  AppendValue(&key, a.joints.hip_height);
  const Skeleton& sk = *a.skeleton;
  AppendValue(&key, sk.JointCount());
  AppendValue(&key, sk.DofCount());
  for (int j = 0; j < sk.JointCount(); ++j) {
    const Joint& jt = sk.joint(j);
    AppendValue(&key, jt.parent);
    AppendValue(&key, jt.rest_translation);
    AppendValue(&key, jt.rest_rotation);
    AppendValue(&key, jt.order);
    AppendValue(&key, jt.rotation_dof);
    AppendValue(&key, jt.translation_dof);
  }
  for (int d = 0; d < sk.DofCount(); ++d) {
    key += sk.dof(d).name;
    key.push_back('\0');
  }
  // The path and the planned states.
  for (const PathPoint& p : c.path) {
    AppendValue(&key, p.xz);
    AppendValue(&key, p.time);
  }
  for (const AgentState& st : plan.states[index]) {
    AppendValue(&key, st.s);
    AppendValue(&key, st.lateral);
    AppendValue(&key, st.speed);
    AppendValue(&key, st.mode);
    AppendValue(&key, st.partner);
    // A handshake reaches for the partner's planned root.
    if (st.partner >= 0) {
      const int f = static_cast<int>(&st - plan.states[index].data());
      AppendValue(&key, plan.Root(st.partner, plan.states[st.partner][f]));
    }
  }
  // The props (span heights, duck depths).
  for (const DirectProp& p : scene.props) {
    AppendValue(&key, p.kind);
    AppendValue(&key, p.xz);
    AppendValue(&key, p.yaw);
    AppendValue(&key, p.width);
    AppendValue(&key, p.depth);
    AppendValue(&key, p.height);
  }
  return key;
}

// ---- 4. planting the feet ---------------------------------------------------
struct SlideStats {
  float max = 0.0f, sum = 0.0f;
  int frames = 0, unreached = 0;
};

void PlantFeet(const Actor& a, float fps, Fitted* fit, SlideStats* stats) {
  const int dofs = a.skeleton->DofCount();
  const int frames = static_cast<int>(fit->planted.size());
  std::vector<glm::mat4> global(a.skeleton->JointCount());
  for (int side = 0; side < 2; ++side) {
    const auto& leg = a.joints.legs[side];
    auto chain = IkChain(*a.skeleton, leg[0], leg[2]);
    if (!chain.ok()) continue;
    IkOptions ik;
    ik.restarts = 0;
    ik.tolerance = 2e-4f;
    int f = 0;
    while (f < frames) {
      if (!fit->planted[f][side]) {
        ++f;
        continue;
      }
      std::span<float> q0(fit->q.data() + static_cast<size_t>(f) * dofs, dofs);
      a.skeleton->Forward(q0, global);
      const glm::vec3 anchor(global[leg[2]][3]);
      for (; f < frames && fit->planted[f][side]; ++f) {
        std::span<float> q(fit->q.data() + static_cast<size_t>(f) * dofs, dofs);
        a.skeleton->Forward(q, global);
        const glm::vec3 ankle(global[leg[2]][3]);
        const glm::vec3 target(anchor.x, ankle.y, anchor.z);
        const glm::vec3 knee(global[leg[1]][3]);
        const float yaw = fit->heading[f];
        const glm::vec3 pole = knee + glm::vec3(std::sin(yaw), 0.0f, std::cos(yaw));
        const IkResult r = SolveTwoBone(*a.skeleton, *chain, target, pole, q, ik);
        a.skeleton->Forward(q, global);
        const glm::vec3 now(global[leg[2]][3]);
        const float slide = glm::distance(glm::vec2(now.x, now.z), glm::vec2(anchor.x, anchor.z));
        stats->max = std::max(stats->max, slide);
        stats->sum += slide;
        ++stats->frames;
        if (!r.reached && slide > 0.005f) ++stats->unreached;
      }
    }
  }
  (void)fps;
}

std::string Meters(float m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", m);
  return b;
}
std::string Millimetres(float m) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f mm", m * 1000.0f);
  return b;
}

// The report's per-character lines that come from the plan (the foot slide
// comes from the fit).
CharacterReport ReportFor(const DirectScene& scene, const Plan& pl, int i,
                          const std::string& clip) {
  CharacterReport cr;
  cr.character = scene.characters[i].character;
  cr.clip = clip;
  cr.path_length = pl.paths[i].Length();
  cr.arrival = pl.arrival[i];
  for (const Run& r : Runs(pl.states[i])) {
    ModeSpan m;
    m.mode = r.mode;
    m.cause = pl.states[i][r.first].cause;
    m.t0 = r.first / pl.frame_rate;
    m.t1 = r.last / pl.frame_rate;
    m.s0 = pl.states[i][r.first].s;
    m.s1 = pl.states[i][r.last].s;
    cr.modes.push_back(m);
  }
  return cr;
}

}  // namespace

// ---- 5. solve, check, report ------------------------------------------------
Expected<SolveResult> SolveScene(const Project& project, const DirectScene& scene,
                                 const SolveOptions& options, std::string_view source,
                                 SolveCache* cache) {
  const int n = static_cast<int>(scene.characters.size());
  std::vector<Actor> actors;
  for (const DirectedCharacter& c : scene.characters) {
    auto a = MakeActor(project, c, source);
    if (!a.ok()) return a.status();
    actors.push_back(std::move(*a));
  }
  PlanOptions po;
  po.frame_rate = options.frame_rate;
  po.horizon = options.horizon;
  po.time_limit = options.time_limit;
  for (const Actor& a : actors) po.heights.push_back(a.joints.height);
  std::vector<GroundPath> paths;
  for (const DirectedCharacter& c : scene.characters) paths.emplace_back(c.path);
  // The joint-level stage of the paper's test on predicted states.
  BodyPose pa, pb;
  std::vector<float> qa, qb;
  std::vector<glm::mat4> scratch;
  po.confirm = [&](int a, const AgentState& sa, int b, const AgentState& sb) {
    QuickPose(actors[a], paths[a], sa, &pa, &qa, &scratch);
    QuickPose(actors[b], paths[b], sb, &pb, &qb, &scratch);
    const float d_max = 0.5f * std::max(actors[a].joints.height, actors[b].joints.height);
    const ContactTest c = TestContact(actors[a].shape, pa, actors[b].shape, pb, d_max);
    // A margin so that bodies predicted to pass within 5 cm count as a hit:
    // the planned poses are not the final ones (stride phase, IK).
    return c.roots_close && c.gap < 0.05f;
  };
  auto plan = PlanScene(scene, po);
  if (!plan.ok()) return plan.status();

  SolveResult result;
  result.plan = std::move(*plan);
  const Plan& pl = result.plan;
  const int frames = pl.frame_count;
  result.bodies.assign(n, {});
  SolveReport& rep = result.report;
  rep.duration = (frames - 1) / pl.frame_rate;
  rep.frames = frames;
  rep.collisions = pl.collisions;
  rep.resources = pl.resources;
  // Each character: fit, space-time, filter, feet; then, while bodies
  // touch, the characters involved again with keep-out rows (the yielder of
  // the pair moves, or both when neither yielded), a few rounds.
  //
  // With a cache, a character whose inputs (FitKey) equal its entry's takes
  // its fit and its first produce (no keep-out rows) from the entry; the
  // keep-out rounds then run exactly as without a cache, so the result is
  // the same bytes.
  std::vector<Fitted> fitted(n);
  std::vector<std::string> keys(n);
  std::vector<const SolveCache::Entry*> hits(n, nullptr);
  for (int i = 0; i < n; ++i) {
    if (cache != nullptr) {
      keys[i] = FitKey(actors[i], i, pl, scene, options);
      auto hit = cache->entries.find(scene.characters[i].character);
      if (hit != cache->entries.end() && hit->second.key == keys[i]) hits[i] = &hit->second;
    }
    if (hits[i] != nullptr) {
      fitted[i].q = hits[i]->fit_q;
      fitted[i].planted = hits[i]->fit_planted;
      fitted[i].heading = hits[i]->fit_heading;
      ++result.reused;
    } else {
      fitted[i] = Fit(actors[i], i, pl, scene);
      ++result.fitted;
    }
  }
  std::vector<SlideStats> slides(n);
  std::vector<RectifyStats> rectified(n);
  std::vector<std::vector<KeepOut>> keep_out(n);
  auto produce = [&](int i) {
    const Actor& a = actors[i];
    Fitted fit = fitted[i];
    slides[i] = {};
    rectified[i] = {};
    Rectify(a, i, pl, keep_out[i], options, &fit, &rectified[i]);
    PlantFeet(a, pl.frame_rate, &fit, &slides[i]);
    const int dofs = a.skeleton->DofCount();
    result.bodies[i].resize(frames);
    for (int f = 0; f < frames; ++f)
      ToWorld(*a.skeleton,
              std::span<const float>(fit.q.data() + static_cast<size_t>(f) * dofs, dofs), a.node,
              &scratch, &result.bodies[i][f]);
    return fit;
  };
  std::vector<Fitted> final_fit(n);
  SolveCache next_cache;
  for (int i = 0; i < n; ++i) {
    if (hits[i] != nullptr) {
      const SolveCache::Entry& e = *hits[i];
      final_fit[i] = fitted[i];
      final_fit[i].q = e.first_q;
      result.bodies[i] = e.first_bodies;
      slides[i] = {e.slide_max, e.slide_sum, e.stance_frames, e.ik_unreached};
      rectified[i] = {e.rect_rounds, e.rect_active, e.rect_shift_max};
    } else {
      final_fit[i] = produce(i);
    }
    if (cache != nullptr) {
      SolveCache::Entry& e = next_cache.entries[scene.characters[i].character];
      e.key = keys[i];
      e.fit_q = fitted[i].q;
      e.fit_planted = fitted[i].planted;
      e.fit_heading = fitted[i].heading;
      e.first_q = final_fit[i].q;
      e.first_bodies = result.bodies[i];
      e.slide_max = slides[i].max;
      e.slide_sum = slides[i].sum;
      e.stance_frames = slides[i].frames;
      e.ik_unreached = slides[i].unreached;
      e.rect_rounds = rectified[i].rounds;
      e.rect_active = rectified[i].active;
      e.rect_shift_max = rectified[i].shift_max;
    }
  }
  if (cache != nullptr) *cache = std::move(next_cache);
  auto contact = [&](int a, int b, int f) {
    const float d_max = 0.5f * std::max(actors[a].joints.height, actors[b].joints.height);
    return TestContact(actors[a].shape, result.bodies[a][f], actors[b].shape, result.bodies[b][f],
                       d_max);
  };
  auto shaking = [&](int a, int b, int f) {
    return pl.states[a][f].partner == b && pl.states[b][f].partner == a;
  };
  for (int round = 0; options.spacetime && round < options.keep_out_rounds; ++round) {
    std::vector<char> redo(n, 0);
    for (int f = 0; f < frames; ++f)
      for (int a = 0; a < n; ++a)
        for (int b = a + 1; b < n; ++b) {
          if (shaking(a, b, f)) continue;
          const ContactTest c = contact(a, b, f);
          if (!c.roots_close || c.gap >= options.keep_out) continue;
          const glm::vec3 ra = result.bodies[a][f].joints[actors[a].joints.root];
          const glm::vec3 rb = result.bodies[b][f].joints[actors[b].joints.root];
          glm::vec2 away(ra.x - rb.x, ra.z - rb.z);
          away = glm::length(away) > 1e-4f ? glm::normalize(away) : glm::vec2(1.0f, 0.0f);
          // Asked from both (each half the shortfall) unless one of them
          // yields to the other in the plan's collision list: then all of it.
          const float need = 2.0f * options.keep_out - c.gap;
          int yielder = -1;
          for (const CollisionEvent& e : pl.collisions)
            if ((e.a == a && e.b == b) || (e.a == b && e.b == a)) yielder = e.yielder;
          // The rows accumulate over rounds: a frame asked again asks more.
          auto ask = [&](int who, glm::vec2 dir, float amount) {
            keep_out[who].push_back({f, dir, amount});
            redo[who] = 1;
          };
          if (yielder == a)
            ask(a, away, need);
          else if (yielder == b)
            ask(b, -away, need);
          else
            ask(a, away, 0.5f * need), ask(b, -away, 0.5f * need);
        }
    if (std::find(redo.begin(), redo.end(), 1) == redo.end()) break;
    for (int i = 0; i < n; ++i)
      if (redo[i]) final_fit[i] = produce(i);
  }
  for (int i = 0; i < n; ++i) {
    const Actor& a = actors[i];
    const Fitted& fit = final_fit[i];
    const SlideStats& slide = slides[i];
    const int dofs = a.skeleton->DofCount();
    Clip clip;
    clip.name = scene.clip_prefix + scene.characters[i].character;
    clip.character = scene.characters[i].character;
    clip.frame_rate = pl.frame_rate;
    clip.duration = std::max(1.0f / pl.frame_rate, rep.duration);
    clip.label = "direct";
    for (int d = 0; d < dofs; ++d) {
      std::vector<Key> keys;
      keys.reserve(frames);
      for (int f = 0; f < frames; ++f)
        keys.push_back(MakeKey(f / pl.frame_rate, fit.q[static_cast<size_t>(f) * dofs + d],
                               Interpolation::kLinear));
      clip.channels.push_back(
          {a.skeleton->dof(d).name, ChannelKind::kDof, Curve(std::move(keys)), {}});
    }
    result.clips.push_back(std::move(clip));
    result.shapes.push_back(a.shape);

    CharacterReport cr = ReportFor(scene, pl, i, result.clips.back().name);
    cr.foot_slide_max = slide.max;
    cr.foot_slide_mean = slide.frames > 0 ? slide.sum / slide.frames : 0.0f;
    cr.stance_frames = slide.frames;
    cr.ik_unreached = slide.unreached;
    cr.spacetime_active = rectified[i].active;
    cr.root_shift_max = rectified[i].shift_max;
    rep.characters.push_back(std::move(cr));
  }

  // Interpenetration on the final poses, frame by frame.
  rep.min_gap = std::numeric_limits<float>::infinity();
  std::vector<std::vector<char>> touching(static_cast<size_t>(n) * n);
  for (auto& t : touching) t.assign(frames, 0);
  for (int f = 0; f < frames; ++f) {
    bool any = false;
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        if (shaking(a, b, f)) continue;
        const ContactTest c = contact(a, b, f);
        if (c.roots_close) rep.min_gap = std::min(rep.min_gap, c.gap);
        if (c.touching) touching[static_cast<size_t>(a) * n + b][f] = 1, any = true;
      }
    if (any) ++rep.interpenetrating_frames;
  }
  for (const CollisionEvent& e : rep.collisions) {
    const int f0 = std::clamp(static_cast<int>(e.time * pl.frame_rate), 0, frames - 1);
    const int f1 =
        std::clamp(static_cast<int>((e.predicted + 1.0f) * pl.frame_rate), 0, frames - 1);
    bool hit = false;
    for (int f = f0; f <= f1; ++f) hit = hit || touching[static_cast<size_t>(e.a) * n + e.b][f];
    for (int who : {e.a, e.b}) {
      ++rep.characters[who].collisions_found;
      if (!hit) ++rep.characters[who].collisions_avoided;
    }
    ++rep.characters[e.yielder].yielded;
  }
  return result;
}

Expected<SolveResult> SolveProject(const Project& project, const SolveOptions& options,
                                   std::string_view source, SolveCache* cache) {
  auto it = project.extensions.find(kExtensionName);
  if (it == project.extensions.end())
    return Status::Error(std::string(source) +
                         ": nothing is directed (the project has no \"direct\" extension)");
  auto scene = ReadDirectScene(it->second, std::string(source) + " /extensions/direct");
  if (!scene.ok()) return scene.status();
  return SolveScene(project, *scene, options, source, cache);
}

std::string SolveReport::Text(const DirectScene& scene) const {
  std::string out;
  for (size_t i = 0; i < characters.size(); ++i) {
    const CharacterReport& c = characters[i];
    out += c.character + " -> clip " + c.clip + ": path " + Meters(c.path_length) + " m, ";
    out += c.arrival >= 0.0f ? "reached its end at " + Meters(c.arrival) + " s\n"
                             : std::string("DID NOT reach its end\n");
    out += "  modes:";
    for (const ModeSpan& m : c.modes)
      out += std::string(" ") + ModeName(m.mode) + " " + Meters(m.s0) + "-" + Meters(m.s1) +
             " m (" + Meters(m.t0) + "-" + Meters(m.t1) + " s);";
    out += "\n  collisions: " + std::to_string(c.collisions_found) + " found, " +
           std::to_string(c.collisions_avoided) + " avoided\n";
    for (const CollisionEvent& e : collisions) {
      if (e.a != static_cast<int>(i) && e.b != static_cast<int>(i)) continue;
      const int other = e.a == static_cast<int>(i) ? e.b : e.a;
      out += "    with " + scene.characters[other].character + " at " + Meters(e.predicted) +
             " s near (" + Meters(e.where.x) + ", " + Meters(e.where.y) +
             "): " + scene.characters[e.yielder].character + " yielded by " +
             AvoidanceName(e.strategy) +
             (e.strategy != e.requested
                  ? std::string(" (its '") + AvoidanceName(e.requested) + "' could not clear it)"
                  : std::string()) +
             "\n";
    }
    out += "  foot slide during stance: max " + Millimetres(c.foot_slide_max) + ", mean " +
           Millimetres(c.foot_slide_mean) + " over " + std::to_string(c.stance_frames) +
           " foot-frames";
    if (c.ik_unreached > 0)
      out += " (" + std::to_string(c.ik_unreached) + " out of the leg's reach)";
    out += "\n  space-time: " + std::to_string(c.spacetime_active) +
           " constraints held, root moved up to " + Millimetres(c.root_shift_max) + "\n";
  }
  for (const ResourceUse& r : resources)
    out += "resource " + scene.props[r.prop].name + ": " + scene.characters[r.character].character +
           " asked at " + Meters(r.requested) + " s, got it at " + Meters(r.granted) +
           " s, left at " +
           (r.released >= 0.0f ? Meters(r.released) + " s" : std::string("the end")) + "\n";
  out +=
      "interpenetrating frames: " + std::to_string(interpenetrating_frames) + " of " +
      std::to_string(frames) + "; closest bodies: " +
      (std::isinf(min_gap) ? std::string("never within d_max") : Millimetres(min_gap) + " apart") +
      "\n";
  return out;
}

// ---- 6. the command ---------------------------------------------------------
namespace {

class ApplySolve final : public Command {
 public:
  explicit ApplySolve(std::vector<Clip> clips) : clips_(std::move(clips)) {}

  Status Apply(Project& project) override {
    before_clips_ = project.clips;
    before_timeline_ = project.timeline;
    Project next = project;
    float longest = next.timeline.start;
    for (const Clip& c : clips_) {
      if (const int i = next.FindClip(c.name); i >= 0)
        next.clips[i] = c;
      else
        next.clips.push_back(c);
      Track* track = nullptr;
      for (Track& t : next.timeline.tracks)
        if (t.character == c.character) track = &t;
      if (!track) {
        next.timeline.tracks.push_back({c.character, c.character, 1.0f, false, {}});
        track = &next.timeline.tracks.back();
      }
      ClipStrip strip;
      strip.clip = c.name;
      strip.start = 0.0f;
      strip.length = c.duration;
      strip.loop_clip = false;
      track->strips = {strip};
      longest = std::max(longest, c.duration);
    }
    next.timeline.end = std::max(next.timeline.end, longest);
    if (Status s = next.Validate(); !s.ok()) return Status::Error("Direct: solve: " + s.message());
    project.clips = std::move(next.clips);
    project.timeline = std::move(next.timeline);
    return Status::Ok();
  }
  void Revert(Project& project) override {
    project.clips = before_clips_;
    project.timeline = before_timeline_;
  }
  std::string Label() const override {
    return "Direct: solve " + std::to_string(clips_.size()) + " characters";
  }

 private:
  std::vector<Clip> clips_;
  std::vector<Clip> before_clips_;
  Timeline before_timeline_;
};

}  // namespace

std::unique_ptr<Command> SolveCommand(std::vector<Clip> clips) {
  return std::make_unique<ApplySolve>(std::move(clips));
}

}  // namespace kinevo::core::direct
