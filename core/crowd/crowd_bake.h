// Crowd agents baked to ordinary characters (issue 15: "each agent can be a
// character playing a gait cycle fitted to its trajectory"): the flock is
// simulated from its spawn, the chosen agents' trajectories are recorded,
// and each becomes a new character of the crowd's skeleton whose clip is
// core/direct's solve of that trajectory as a timed path (the walk's gait
// cycle extended along it, feet planted by two-bone IK during stance).
// AddBaked puts the characters, their clips and tracks into a project; the
// editor wraps it in one undo step (ui/crowd: crowds stay out of commands).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/crowd/crowd_document.h"
#include "core/project/project.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core::crowd {

// The most agents one bake turns into characters: each is a skeleton copy,
// a clip and a track, and the solver's cost grows with the pairs.
inline constexpr int kMaxBaked = 32;

struct BakeOptions {
  float seconds = 10.0f;      // simulated and baked, (0, 120]
  float path_spacing = 1.0f;  // seconds between the recorded path's points
};

struct BakedCrowd {
  std::vector<std::string> names;  // the new characters, one per agent
  std::vector<Clip> clips;         // their solved walks, in the same order
  Skeleton skeleton;               // the crowd character's, shared by all
};

// Fails naming the problem ("crowd bake: agent 12000 of 1000 does not
// exist", "crowd bake: 40 agents, at most 32") or with MakeFlock's or the
// solver's message.
Expected<BakedCrowd> BakeAgents(const Project& project, const CrowdSpec& spec,
                                std::span<const int> agents, const BakeOptions& options = {});

// Adds the baked characters (nodes at the origin), their clips and a track
// each that plays its clip from 0. On failure (a name already taken, an
// invalid result) the project is unchanged.
Status AddBaked(const BakedCrowd& baked, Project* project);

}  // namespace kinevo::core::crowd
