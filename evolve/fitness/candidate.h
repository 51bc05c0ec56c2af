// Candidate: one genome made visible to the fitness terms — its motion baked
// at the clip's frames and the forward kinematics of every frame.
//
// A Candidate only points into buffers owned by a CandidateBaker
// (fitness/motion_evaluator.h); it is valid until that baker bakes the next
// genome. Positions are in the character's model space (the space of
// core::Skeleton::Forward): the app expresses scene props (boxes, targets)
// in that space before handing them to the terms.
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"
#include "evolve/genome/genome.h"

namespace kinevo::evolve {

struct Candidate {
  uint64_t id = 0;                 // the individual's id (what the user's ranking refers to)
  const Genome* genome = nullptr;  // the genome being evaluated
  const core::Skeleton* skeleton = nullptr;
  const core::BakedClip* motion = nullptr;  // DOFs then environment channels, frame-major
  float duration = 1.0f;                    // seconds; frame f is at min(f / frame_rate, duration)
  // JointCount() model-space matrices per frame, frame-major.
  std::span<const glm::mat4> globals;

  int FrameCount() const { return motion->frame_count(); }
  int JointCount() const { return skeleton->JointCount(); }
  float FrameRate() const { return motion->frame_rate(); }
  // The time of frame f, as core::Bake samples it.
  float FrameTime(int f) const {
    return std::min(static_cast<float>(f / static_cast<double>(motion->frame_rate())), duration);
  }
  // DOF value (radians or metres) at a frame.
  float Dof(int frame, int dof) const { return motion->at(frame, dof); }
  const glm::mat4& Global(int frame, int joint) const {
    return globals[static_cast<size_t>(frame) * static_cast<size_t>(JointCount()) +
                   static_cast<size_t>(joint)];
  }
  // The joint's origin in model space.
  glm::vec3 Position(int frame, int joint) const { return glm::vec3(Global(frame, joint)[3]); }
  // A point fixed to the joint (given in the joint's local frame, e.g. the
  // toe tip below the ankle), in model space.
  glm::vec3 Point(int frame, int joint, const glm::vec3& local) const {
    return glm::vec3(Global(frame, joint) * glm::vec4(local, 1.0f));
  }
};

}  // namespace kinevo::evolve
