// The objective functions and penalties of evolution (Zakaria §3.1.3, §4;
// DESIGN §5), each computed from the candidate's FK over its sampled frames.
// All follow FitnessTerm's convention: higher is better, penalties <= 0.
//
// Geometry is in the character's model space; `up` is the height axis
// (glTF's +Y by default). Times are seconds, distances metres, angles radians.
#pragma once

#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "evolve/fitness/fitness_term.h"

namespace kinevo::evolve {

// A point carried by a joint: its origin plus `offset` in the joint's local
// frame (e.g. the toe tip below the ankle).
struct EffectorPoint {
  int joint = -1;
  glm::vec3 offset{0.0f};
};

// An axis-aligned box in model space (a scene kBox prop expressed in the
// character's space). `size` holds the full extents, like core::Prop.
struct Box {
  glm::vec3 center{0.0f};
  glm::vec3 size{0.5f};

  // Inside or on the surface.
  bool Contains(const glm::vec3& p) const;
  // How deep p is inside: the distance to the nearest face, 0 outside.
  float Penetration(const glm::vec3& p) const;
};

// The maximum height over all frames of an end effector ("the maximum height
// of an arm swing"). Metres.
class MaxHeightTerm : public FitnessTerm {
 public:
  explicit MaxHeightTerm(EffectorPoint effector, glm::vec3 up = {0.0f, 1.0f, 0.0f});
  std::string Name() const override;
  core::Status Validate(const core::Skeleton& skeleton) const override;
  double Evaluate(const Candidate& candidate) const override;
  std::vector<int> JointsRead(const core::Skeleton& skeleton) const override;

 private:
  EffectorPoint effector_;
  glm::vec3 up_;
};

// Proximity of an end effector to a target point over time: minus the
// distance, aggregated over the frames as the mean, the minimum (closest
// approach) or the value at the last frame. Metres, <= 0.
class TargetDistanceTerm : public FitnessTerm {
 public:
  enum class Aggregate { kMean, kMin, kFinal };
  TargetDistanceTerm(EffectorPoint effector, glm::vec3 target,
                     Aggregate aggregate = Aggregate::kMean);
  std::string Name() const override;
  core::Status Validate(const core::Skeleton& skeleton) const override;
  double Evaluate(const Candidate& candidate) const override;
  std::vector<int> JointsRead(const core::Skeleton& skeleton) const override;

 private:
  EffectorPoint effector_;
  glm::vec3 target_;
  Aggregate aggregate_;
};

// The number of times a foot hits a box placed in front: the number of
// separate entries of the foot into the box volume, i.e. maximal runs of
// consecutive frames in which any of the foot's points is inside (a foot
// already inside at frame 0 counts as one entry). A count, >= 0.
class BoxHitsTerm : public FitnessTerm {
 public:
  BoxHitsTerm(std::vector<EffectorPoint> foot, Box box);
  std::string Name() const override;
  core::Status Validate(const core::Skeleton& skeleton) const override;
  double Evaluate(const Candidate& candidate) const override;
  std::vector<int> JointsRead(const core::Skeleton& skeleton) const override;

 private:
  std::vector<EffectorPoint> foot_;
  Box box_;
};

// No contact with a box on the path: penalises the whole body's penetration.
// Every joint origin and `bone_samples` evenly spaced interior points of each
// bone (parent origin to child origin) are tested; the penalty is minus the
// sum over frames of the deepest penetration at that frame times the frame
// step 1 / frame_rate (metre-seconds, <= 0; 0 means no contact at all).
class BoxAvoidanceTerm : public FitnessTerm {
 public:
  explicit BoxAvoidanceTerm(Box box, int bone_samples = 3);
  std::string Name() const override;
  double Evaluate(const Candidate& candidate) const override;

 private:
  Box box_;
  int bone_samples_;
};

// Kick duration: the time the effector spends above `height`, with its
// height linearly interpolated between frames (so a crossing between two
// frames counts the exact fraction). Seconds, >= 0.
class KickDurationTerm : public FitnessTerm {
 public:
  KickDurationTerm(EffectorPoint effector, float height, glm::vec3 up = {0.0f, 1.0f, 0.0f});
  std::string Name() const override;
  core::Status Validate(const core::Skeleton& skeleton) const override;
  double Evaluate(const Candidate& candidate) const override;
  std::vector<int> JointsRead(const core::Skeleton& skeleton) const override;

 private:
  EffectorPoint effector_;
  float height_;
  glm::vec3 up_;
};

// Joint-limit penalty: minus the mean over frames of the summed amount by
// which the DOFs exceed their limits, sum_d max(0, q_d - max_d, min_d - q_d).
// `dofs` empty means every DOF of the skeleton. Radians or metres, <= 0.
class JointLimitTerm : public FitnessTerm {
 public:
  explicit JointLimitTerm(std::vector<int> dofs = {});
  std::string Name() const override;
  core::Status Validate(const core::Skeleton& skeleton) const override;
  double Evaluate(const Candidate& candidate) const override;
  std::vector<int> JointsRead(const core::Skeleton& skeleton) const override;

 private:
  std::vector<int> dofs_;
};

// Jerk penalty: minus the RMS over DOFs and frames of the third derivative,
// by the forward difference (q[f+3] - 3 q[f+2] + 3 q[f+1] - q[f]) * rate^3.
// `dofs` empty means the DOFs the genome evolves. Units per s^3, <= 0; 0 for
// clips shorter than 4 frames.
class JerkTerm : public FitnessTerm {
 public:
  explicit JerkTerm(std::vector<int> dofs = {});
  std::string Name() const override;
  core::Status Validate(const core::Skeleton& skeleton) const override;
  double Evaluate(const Candidate& candidate) const override;
  std::vector<int> JointsRead(const core::Skeleton& skeleton) const override;

 private:
  std::vector<int> dofs_;
};

}  // namespace kinevo::evolve
