#include "core/direct/planner.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace kinevo::core::direct {

namespace {

// How far ahead (metres) a character sees a prop or the start of a resource.
constexpr float kLookahead = 0.5f;
// A character stops this far from a handshake's meeting point, so the two
// stand an arm's length apart, just beyond d_max of each other.
constexpr float kHandshakeStop = 0.46f;
// Partners closer than this to their meeting point do not avoid each other.
constexpr float kMeetingZone = 2.0f;
constexpr float kMeetDistance = 1.6f;  // another character this close is "met"
constexpr float kLateralRate = 0.5f;   // m/s sideways while stepping aside
constexpr float kMaxLateral = 1.2f;

glm::vec2 Right(glm::vec2 t) {
  return {-t.y, t.x};
}

struct Interval {
  int prop;
  float enter, exit;
};

struct Handshake {
  int collab;
  int partner;
  float stop_s;
};

struct Agent {
  const DirectedCharacter* spec = nullptr;
  float height = 1.75f;
  AgentState st;
  float lateral_target = 0.0f;
  Input cause = Input::kClear;
  float mode_since = 0.0f;
  bool arrived = false;
  std::vector<Interval> bridges;
  std::vector<Handshake> handshakes;
};

struct Meeting {
  bool done = false;
  float started = -1.0f;
};

struct Resource {
  int holder = -1;
  int interval_owner_index = -1;  // index into the holder's bridges
  int use = -1;                   // index into Plan::resources
};

}  // namespace

glm::vec2 Plan::Root(int character, const AgentState& s) const {
  const GroundPath& p = paths[character];
  return p.Position(s.s) + Right(p.Tangent(s.s)) * s.lateral;
}

Expected<Plan> PlanScene(const DirectScene& scene, const PlanOptions& options) {
  if (!(options.frame_rate > 0.0f && options.frame_rate <= 240.0f))
    return Status::Error("direct plan: frame rate must be in (0, 240]");
  if (!(options.horizon > 0.0f && options.horizon <= 30.0f))
    return Status::Error("direct plan: horizon must be in (0, 30] seconds");
  if (!(options.time_limit > 0.0f && options.time_limit <= 3600.0f))
    return Status::Error("direct plan: time limit must be in (0, 3600] seconds");
  const int n = static_cast<int>(scene.characters.size());
  if (!options.heights.empty() && static_cast<int>(options.heights.size()) != n)
    return Status::Error("direct plan: expected " + std::to_string(n) + " heights, got " +
                         std::to_string(options.heights.size()));

  Plan plan;
  plan.frame_rate = options.frame_rate;
  std::vector<Agent> agents(n);
  for (int i = 0; i < n; ++i) {
    const DirectedCharacter& c = scene.characters[i];
    plan.paths.emplace_back(c.path);
    agents[i].spec = &c;
    agents[i].height = options.heights.empty() ? 1.75f : options.heights[i];
  }
  for (int i = 0; i < n; ++i) {
    for (int p = 0; p < static_cast<int>(scene.props.size()); ++p) {
      if (scene.props[p].kind != PropKind::kBridge) continue;
      for (glm::vec2 iv : plan.paths[i].Intervals(scene.props[p], 0.3f))
        agents[i].bridges.push_back({p, iv.x, iv.y});
    }
    std::sort(agents[i].bridges.begin(), agents[i].bridges.end(),
              [](const Interval& a, const Interval& b) { return a.enter < b.enter; });
  }
  for (int c = 0; c < static_cast<int>(scene.collaborations.size()); ++c) {
    const Collaboration& h = scene.collaborations[c];
    const int a = scene.FindCharacter(h.a), b = scene.FindCharacter(h.b);
    if (a < 0 || b < 0) return Status::Error("direct plan: collaboration names no character");
    agents[a].handshakes.push_back({c, b, plan.paths[a].FirstApproach(h.xz, kHandshakeStop)});
    agents[b].handshakes.push_back({c, a, plan.paths[b].FirstApproach(h.xz, kHandshakeStop)});
  }
  std::vector<Meeting> meetings(scene.collaborations.size());
  std::vector<Resource> resources(scene.props.size());
  // requested[i][k]: when agent i asked for its k-th bridge interval (-1: not yet).
  std::vector<std::vector<float>> requested(n);
  for (int i = 0; i < n; ++i) requested[i].assign(agents[i].bridges.size(), -1.0f);
  // When each pair was last in a predicted collision (-inf: never), so one
  // encounter is reported once even when its prediction flickers.
  std::vector<float> last_conflict(static_cast<size_t>(n) * n, -1e30f);

  plan.states.assign(n, {});
  plan.arrival.assign(n, -1.0f);
  const float dt = 1.0f / options.frame_rate;
  const int max_frames = static_cast<int>(options.time_limit * options.frame_rate) + 1;

  auto clearance = [&](int a, int b) {
    return 0.5f * std::max(agents[a].height, agents[b].height);
  };
  auto root_at = [&](int i, const AgentState& s) { return plan.Root(i, s); };
  // Advances a state by tau seconds at its speed (no decisions): the
  // prediction of "motion simulation ahead".
  // Where each must stop this step (a meeting point, a busy resource, its
  // end): predictions do not walk past it.
  std::vector<float> stop_at(n);
  auto predict = [&](int i, AgentState s, float tau) {
    s.s = std::min(s.s + s.speed * tau, std::max(s.s, stop_at[i]));
    return s;
  };
  // First predicted contact of a and b within the horizon; < 0 if none.
  auto first_contact = [&](int a, const AgentState& sa, int b, const AgentState& sb) {
    const float d_max = clearance(a, b);
    // Neither can cover more ground than its speed allows: pairs too far
    // apart to meet within the horizon need no sampling.
    const float now = glm::distance(root_at(a, sa), root_at(b, sb));
    if (now - (sa.speed + sb.speed) * options.horizon >= d_max) return -1.0f;
    for (float tau = 0.0f; tau <= options.horizon + 1e-4f; tau += 0.25f) {
      const AgentState pa = predict(a, sa, tau), pb = predict(b, sb, tau);
      if (glm::distance(root_at(a, pa), root_at(b, pb)) >= d_max) continue;
      if (!options.confirm || options.confirm(a, pa, b, pb)) return tau;
    }
    return -1.0f;
  };
  auto in_meeting = [&](int a, int b) {
    for (const Handshake& h : agents[a].handshakes) {
      if (h.partner != b || meetings[h.collab].done) continue;
      const glm::vec2 m = scene.collaborations[h.collab].xz;
      if (glm::distance(root_at(a, agents[a].st), m) < kMeetingZone &&
          glm::distance(root_at(b, agents[b].st), m) < kMeetingZone)
        return true;
    }
    return false;
  };

  float last_arrival = -1.0f;
  for (int f = 0; f < max_frames; ++f) {
    const float t = f * dt;
    for (int i = 0; i < n; ++i) plan.states[i].push_back(agents[i].st);
    plan.frame_count = f + 1;
    bool all = true;
    for (const Agent& a : agents) all = all && a.arrived;
    if (all && t >= last_arrival + 1.0f) break;

    // Exclusive resources: release what has been passed, then grant free
    // ones by priority plus waiting time (no starvation); a holder never
    // waits for the resource it holds, so a grant always ends (no deadlock).
    for (size_t p = 0; p < resources.size(); ++p) {
      Resource& r = resources[p];
      if (r.holder >= 0) {
        const Agent& h = agents[r.holder];
        if (h.arrived || h.st.s > h.bridges[r.interval_owner_index].exit) {
          plan.resources[r.use].released = t;
          r.holder = -1;
        }
      }
      if (r.holder >= 0) continue;
      int best = -1, best_k = -1;
      float best_score = -1e30f;
      for (int i = 0; i < n; ++i)
        for (size_t k = 0; k < agents[i].bridges.size(); ++k) {
          if (agents[i].bridges[k].prop != static_cast<int>(p) || requested[i][k] < 0.0f) continue;
          const float score = agents[i].spec->priority + options.aging * (t - requested[i][k]);
          if (score > best_score) best_score = score, best = i, best_k = static_cast<int>(k);
        }
      if (best >= 0) {
        r.holder = best;
        r.interval_owner_index = best_k;
        plan.resources.push_back({static_cast<int>(p), best, requested[best][best_k], t, -1.0f});
        r.use = static_cast<int>(plan.resources.size()) - 1;
        requested[best][best_k] = -2.0f;  // granted: no longer asking
      }
    }

    // Perception and the mode table, from this step's states.
    for (int i = 0; i < n; ++i) {
      Agent& a = agents[i];
      const GroundPath& path = plan.paths[i];
      stop_at[i] = path.Length();
      if (a.arrived) {
        a.st.mode = Mode::kWait;
        a.st.speed = 0.0f;
        a.st.partner = -1;
        continue;
      }
      const float v0 = path.DesiredSpeed(a.st.s, a.spec->speed);
      Input input = Input::kClear;
      auto raise = [&](Input in) {
        if (static_cast<int>(in) < static_cast<int>(input)) input = in;
      };
      for (size_t k = 0; k < a.bridges.size(); ++k) {
        const Interval& iv = a.bridges[k];
        if (a.st.s > iv.exit || a.st.s + kLookahead + v0 * dt < iv.enter) continue;
        if (resources[iv.prop].holder == i && resources[iv.prop].interval_owner_index == int(k))
          continue;
        if (requested[i][k] == -1.0f) requested[i][k] = t;
        raise(Input::kResourceBusy);
        stop_at[i] = std::min(stop_at[i], std::max(a.st.s, iv.enter - kLookahead));
      }
      a.st.partner = -1;
      for (const Handshake& h : a.handshakes) {
        Meeting& m = meetings[h.collab];
        if (m.done || a.st.s > h.stop_s + 0.05f) continue;
        stop_at[i] = std::min(stop_at[i], h.stop_s);
        if (a.st.s < h.stop_s - 0.02f) continue;
        const Agent& b = agents[h.partner];
        float partner_stop = 0.0f;
        for (const Handshake& hb : b.handshakes)
          if (hb.collab == h.collab) partner_stop = hb.stop_s;
        if (b.st.s >= partner_stop - 0.02f) {
          if (m.started < 0.0f) m.started = t;
          if (t - m.started >= scene.collaborations[h.collab].duration) {
            m.done = true;
            stop_at[i] = path.Length();
            continue;
          }
          raise(Input::kPartner);
          a.st.partner = h.partner;
        } else {
          raise(Input::kPartnerAway);
        }
      }
      for (const DirectProp& p : scene.props) {
        const bool ahead = p.Contains(path.Position(a.st.s), 0.2f) ||
                           p.Contains(path.Position(a.st.s + 0.3f), 0.2f);
        if (p.kind == PropKind::kBarrier && ahead) raise(Input::kBarrier);
        if (p.kind == PropKind::kTrap && ahead) raise(Input::kTrap);
        if ((p.kind == PropKind::kDoor || p.kind == PropKind::kTunnel) &&
            p.Contains(path.Position(a.st.s), 0.35f) && p.height < a.height + 0.05f)
          raise(Input::kLowOpening);
      }
      const glm::vec2 me = root_at(i, a.st);
      const glm::vec2 facing = path.Tangent(a.st.s);
      for (int j = 0; j < n; ++j) {
        if (j == i) continue;
        const glm::vec2 d = root_at(j, agents[j].st) - me;
        if (glm::length(d) < kMeetDistance && glm::dot(d, facing) > 0.0f) raise(Input::kMeet);
      }
      if (v0 > options.fast_speed) raise(Input::kFast);

      const Mode next = scene.table.Next(a.st.mode, input);
      const bool held = t - a.mode_since < scene.table.hold[static_cast<int>(a.st.mode)] &&
                        static_cast<int>(input) >= static_cast<int>(a.cause);
      if (next != a.st.mode && !held) {
        a.st.mode = next;
        a.cause = input;
        a.st.cause = input;
        a.mode_since = t;
      }
      switch (a.st.mode) {
        case Mode::kWait:
        case Mode::kHandshake:
          a.st.speed = 0.0f;
          break;
        case Mode::kDuck:
          a.st.speed = 0.75f * v0;
          break;
        default:
          a.st.speed = v0;
          break;
      }
      if (a.st.s >= stop_at[i] - 1e-4f) a.st.speed = 0.0f;
    }

    // Collisions predicted ahead and their avoidance by the yielder.
    std::vector<float> factor(n, 1.0f);
    std::vector<char> yielding(n, 0);
    for (int a = 0; a < n; ++a)
      for (int b = a + 1; b < n; ++b) {
        float& last = last_conflict[static_cast<size_t>(a) * n + b];
        if (in_meeting(a, b)) continue;
        const float hit = first_contact(a, agents[a].st, b, agents[b].st);
        if (hit < 0.0f) continue;
        // The lower priority yields (ties: the later character), except that
        // whoever is on an exclusive resource keeps going (it must clear it)
        // and a character that has arrived stays where it is.
        auto holds = [&](int i) {
          for (const Resource& r : resources)
            if (r.holder == i) return true;
          return false;
        };
        int y = (agents[a].spec->priority < agents[b].spec->priority) ? a : b;
        if (agents[a].spec->priority == agents[b].spec->priority) y = b;
        if (holds(y) && !holds(a + b - y)) y = a + b - y;
        if (agents[y].arrived && !agents[a + b - y].arrived) y = a + b - y;
        const int other = a + b - y;
        Agent& ay = agents[y];
        const glm::vec2 to_other = root_at(other, agents[other].st) - root_at(y, ay.st);
        const glm::vec2 right = Right(plan.paths[y].Tangent(ay.st.s));
        const float side = glm::dot(to_other, right) > 0.0f ? -1.0f : 1.0f;
        struct Option {
          float factor, offset, cost;
        };
        std::vector<Option> opts;
        const float offsets[] = {0.0f, 0.3f, 0.6f, 0.9f, kMaxLateral};
        const float factors[] = {1.0f, 0.6f, 0.3f, 0.0f};
        // Slowing down only helps against someone who moves on: waiting for
        // a character who stands still would last for ever.
        const bool other_moves = agents[other].st.speed > 0.0f && !agents[other].arrived;
        for (float f_ : factors)
          for (float o : offsets)
            for (float sgn : {side, -side}) {
              if (o == 0.0f && sgn != side) continue;
              const float off = sgn * o;
              float cost = 0.0f;
              switch (ay.spec->avoidance) {
                case Avoidance::kTurn:
                  if (f_ != 1.0f) continue;
                  cost = std::abs(off - ay.st.lateral);
                  break;
                case Avoidance::kSpeed:
                  if (o != 0.0f) continue;
                  cost = 1.0f - f_;
                  break;
                case Avoidance::kBoth:
                  // Both at once: slower and aside, each by as little as will do.
                  if (f_ == 1.0f || o == 0.0f) continue;
                  cost = (1.0f - f_) / 0.7f + std::abs(off) / kMaxLateral;
                  break;
              }
              if (f_ < 1.0f && !other_moves) continue;
              if (sgn != side) cost += 0.05f;
              opts.push_back({f_, off, cost});
            }
        std::stable_sort(opts.begin(), opts.end(),
                         [](const Option& l, const Option& r) { return l.cost < r.cost; });
        auto clears = [&](const Option& o) {
          AgentState trial = ay.st;
          trial.speed *= o.factor;
          trial.lateral = o.offset;
          return ((y == a) ? first_contact(a, trial, b, agents[b].st)
                           : first_contact(a, agents[a].st, b, trial)) < 0.0f;
        };
        // The cheapest option of the character's strategy that clears the
        // prediction; when its strategy cannot (a speed change never clears
        // a meeting on one line), the cheapest sidestep; else stop aside.
        Option chosen{0.0f, side * kMaxLateral, 0.0f};
        bool found = false;
        for (const Option& o : opts)
          if (clears(o)) {
            chosen = o;
            found = true;
            break;
          }
        if (!found)
          for (float o : offsets)
            for (float sgn : {side, -side}) {
              const Option turn{1.0f, sgn * o, 0.0f};
              if (!found && o > 0.0f && clears(turn)) chosen = turn, found = true;
            }
        const Avoidance used = chosen.factor < 1.0f && chosen.offset != 0.0f ? Avoidance::kBoth
                               : chosen.factor < 1.0f                        ? Avoidance::kSpeed
                                                                             : Avoidance::kTurn;
        factor[y] = std::min(factor[y], chosen.factor);
        if (std::abs(chosen.offset) > std::abs(ay.lateral_target) || !yielding[y])
          ay.lateral_target = chosen.offset;
        yielding[y] = 1;
        if (t - last > 1.0f) {
          const AgentState pa = predict(a, agents[a].st, hit), pb = predict(b, agents[b].st, hit);
          plan.collisions.push_back({a, b, y, t, t + hit, 0.5f * (root_at(a, pa) + root_at(b, pb)),
                                     used, ay.spec->avoidance});
        }
        last = t;
      }
    // Back onto the path once nobody is in the way there.
    for (int i = 0; i < n; ++i) {
      Agent& a = agents[i];
      if (yielding[i] || a.lateral_target == 0.0f) continue;
      AgentState trial = a.st;
      trial.lateral = 0.0f;
      bool clear = true;
      for (int j = 0; j < n && clear; ++j)
        if (j != i && !in_meeting(std::min(i, j), std::max(i, j)))
          clear = (i < j ? first_contact(i, trial, j, agents[j].st)
                         : first_contact(j, agents[j].st, i, trial)) < 0.0f;
      if (clear) a.lateral_target = 0.0f;
    }

    for (int i = 0; i < n; ++i) {
      Agent& a = agents[i];
      if (a.arrived) continue;
      a.st.speed *= factor[i];
      a.st.s = std::min(a.st.s + a.st.speed * dt, std::max(stop_at[i], a.st.s));
      const float dl = a.lateral_target - a.st.lateral;
      a.st.lateral += std::clamp(dl, -kLateralRate * dt, kLateralRate * dt);
      if (a.st.s >= plan.paths[i].Length() - 1e-3f && std::abs(a.st.lateral) < 0.02f) {
        a.arrived = true;
        plan.arrival[i] = t + dt;
        last_arrival = std::max(last_arrival, t + dt);
      }
    }
  }
  return plan;
}

}  // namespace kinevo::core::direct
