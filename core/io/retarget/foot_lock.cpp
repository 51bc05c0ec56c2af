#include "core/io/retarget/foot_lock.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <glm/geometric.hpp>

#include "core/skeleton/ik.h"

namespace kinevo::core {
namespace {

struct Stance {
  int first = 0, last = 0;  // frames, inclusive
  glm::vec3 plant{0.0f};
};

float HorizontalDistance(const glm::vec3& a, const glm::vec3& b) {
  return std::hypot(a.x - b.x, a.z - b.z);
}

// Mean horizontal ankle speed over consecutive pairs of stance frames.
double StanceSpeed(const std::vector<glm::vec3>& ankle, const std::vector<Stance>& stances,
                   float rate) {
  double sum = 0.0;
  int pairs = 0;
  for (const Stance& s : stances) {
    for (int f = s.first; f < s.last; ++f) {
      sum += HorizontalDistance(ankle[f + 1], ankle[f]) * rate;
      ++pairs;
    }
  }
  return pairs > 0 ? sum / pairs : 0.0;
}

std::vector<glm::vec3> JointPath(const Skeleton& sk, const std::vector<std::vector<float>>& poses,
                                 int joint) {
  std::vector<glm::vec3> path(poses.size());
  std::vector<glm::mat4> global(static_cast<size_t>(sk.JointCount()));
  for (size_t f = 0; f < poses.size(); ++f) {
    sk.Forward(poses[f], global);
    path[f] = glm::vec3(global[joint][3]);
  }
  return path;
}

std::vector<Stance> FindStances(const std::vector<glm::vec3>& ankle, float rate,
                                const FootLockOptions& o) {
  const int n = static_cast<int>(ankle.size());
  float lowest = ankle[0].y;
  for (const glm::vec3& p : ankle) lowest = std::min(lowest, p.y);
  std::vector<bool> contact(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) {
    const int a = std::max(f - 1, 0), b = std::min(f + 1, n - 1);
    const float speed = b > a ? HorizontalDistance(ankle[b], ankle[a]) * rate / (b - a) : 0.0f;
    contact[f] = ankle[f].y <= lowest + o.contact_height && speed <= o.contact_speed;
  }
  std::vector<Stance> stances;
  for (int f = 0; f < n;) {
    if (!contact[f]) {
      ++f;
      continue;
    }
    int e = f;
    while (e + 1 < n && contact[e + 1]) ++e;
    if (e - f + 1 >= o.min_stance_frames) {
      Stance s{f, e, glm::vec3(0.0f)};
      for (int g = f; g <= e; ++g) s.plant += ankle[g];
      s.plant /= static_cast<float>(e - f + 1);
      stances.push_back(s);
    }
    f = e + 1;
  }
  return stances;
}

}  // namespace

Expected<FootLockReport> LockFeet(Clip& clip, const Skeleton& sk, const FootLockOptions& o) {
  FootLockReport report;
  const std::array<std::array<const char*, 3>, 2> legs = {
      {{"l_thigh", "l_knee", "l_ankle"}, {"r_thigh", "r_knee", "r_ankle"}}};
  std::array<std::vector<int>, 2> chains;
  for (int side = 0; side < 2; ++side) {
    for (const char* name : legs[side]) {
      const int j = sk.FindJoint(name);
      if (j < 0) return report;
      chains[side].push_back(j);
    }
    if (sk.joint(chains[side][1]).parent != chains[side][0] ||
        sk.joint(chains[side][2]).parent != chains[side][1]) {
      return report;
    }
  }
  Expected<BakedClip> baked_or = Bake(clip, sk);
  if (!baked_or) return baked_or.status();
  const BakedClip baked = std::move(baked_or).value();
  const int frames = baked.frame_count();
  const float rate = baked.frame_rate();
  if (frames < 2) return report;
  std::vector<std::vector<float>> poses(static_cast<size_t>(frames));
  for (int f = 0; f < frames; ++f) {
    const auto p = baked.Pose(f);
    poses[f].assign(p.begin(), p.end());
  }
  const int blend = std::max(0, static_cast<int>(std::lround(o.blend_seconds * rate)));
  std::vector<bool> changed_dof(static_cast<size_t>(sk.DofCount()), false);

  for (int side = 0; side < 2; ++side) {
    const std::vector<int>& chain = chains[side];
    const std::vector<glm::vec3> ankle = JointPath(sk, poses, chain[2]);
    const std::vector<glm::vec3> knee = JointPath(sk, poses, chain[1]);
    const std::vector<glm::vec3> hip = JointPath(sk, poses, chain[0]);
    const std::vector<Stance> stances = FindStances(ankle, rate, o);
    report.stances += static_cast<int>(stances.size());
    report.stance_speed_before[side] = StanceSpeed(ankle, stances, rate);
    // Weight and plant per frame: 1 inside a stance, ramps over `blend`
    // frames either side.
    std::vector<float> weight(static_cast<size_t>(frames), 0.0f);
    std::vector<glm::vec3> plant(static_cast<size_t>(frames), glm::vec3(0.0f));
    for (const Stance& s : stances) {
      report.locked_frames += s.last - s.first + 1;
      for (int f = std::max(0, s.first - blend); f <= std::min(frames - 1, s.last + blend); ++f) {
        float w = 1.0f;
        if (f < s.first) w = 1.0f - static_cast<float>(s.first - f) / (blend + 1);
        if (f > s.last) w = 1.0f - static_cast<float>(f - s.last) / (blend + 1);
        if (w > weight[f]) {
          weight[f] = w;
          plant[f] = s.plant;
        }
      }
    }
    IkOptions ik;
    ik.restarts = 0;  // stay near the captured pose: no random restarts
    // 0.1 mm would already be 1.2 cm/s of jitter at 120 Hz.
    ik.tolerance = 1e-6f;
    ik.max_iterations = 128;
    for (int f = 0; f < frames; ++f) {
      if (!(weight[f] > 0.0f)) continue;
      const glm::vec3 target = glm::mix(ankle[f], plant[f], weight[f]);
      // The captured knee, pushed further out from the hip-ankle line, keeps
      // the leg bending the way it did.
      const glm::vec3 mid = 0.5f * (hip[f] + ankle[f]);
      const glm::vec3 pole = knee[f] + (knee[f] - mid);
      std::vector<float> q = poses[f];
      SolveTwoBone(sk, chain, target, pole, q, ik);
      for (int d = 0; d < sk.DofCount(); ++d) {
        if (q[d] != poses[f][d]) changed_dof[d] = true;
      }
      poses[f] = std::move(q);
    }
  }

  // Write back the rewritten DOFs: one linear key per baked frame.
  for (int d = 0; d < sk.DofCount(); ++d) {
    if (!changed_dof[d]) continue;
    std::vector<Key> keys;
    keys.reserve(static_cast<size_t>(frames));
    for (int f = 0; f < frames; ++f) {
      const float t = std::min(static_cast<float>(static_cast<double>(f) / rate), clip.duration);
      keys.push_back(MakeKey(t, poses[f][d], Interpolation::kLinear));
    }
    clip.GetOrAddChannel(sk.dof(d).name).curve = Curve(std::move(keys));
  }

  Expected<BakedClip> locked_or = Bake(clip, sk);
  if (!locked_or) return locked_or.status();
  const BakedClip locked = std::move(locked_or).value();
  for (int side = 0; side < 2; ++side) {
    const char* foot = legs[side][2];
    Expected<FootSkate> before = MeasureFootSkate(sk, baked, foot);
    Expected<FootSkate> after = MeasureFootSkate(sk, locked, foot);
    if (!before) return before.status();
    if (!after) return after.status();
    report.before[side] = *before;
    report.after[side] = *after;
    std::vector<std::vector<float>> after_poses(static_cast<size_t>(frames));
    for (int f = 0; f < frames; ++f) {
      const auto p = locked.Pose(f);
      after_poses[f].assign(p.begin(), p.end());
    }
    // The same stance frames as detected before locking.
    std::vector<std::vector<float>> before_poses(static_cast<size_t>(frames));
    for (int f = 0; f < frames; ++f) {
      const auto p = baked.Pose(f);
      before_poses[f].assign(p.begin(), p.end());
    }
    const std::vector<Stance> stances =
        FindStances(JointPath(sk, before_poses, chains[side][2]), rate, o);
    report.stance_speed_after[side] =
        StanceSpeed(JointPath(sk, after_poses, chains[side][2]), stances, rate);
  }
  return report;
}

}  // namespace kinevo::core
