// Spring-damper chains: secondary motion (tails, antennae, ponytails, a prop
// hanging from a hand) that follows the animated joints with lag, overshoot
// and settling.
//
// A chain is a list of joints of one skeleton, each the child of the one
// before: joints[0] is the anchor (its position comes from the animation),
// joints[1..N] are the N simulated points, one per link; the rotation DOFs
// of joints[0..N-1] are what the simulation writes (joint i turns so that
// its child lands on point i+1).
//
// The integrator: semi-implicit (symplectic) Euler at a fixed internal
// substep h = 1/240 s, whatever the clip's frame rate: forces give new
// velocities, the velocities new positions; then kConstraintPasses
// Gauss-Seidel passes restore the link lengths (position-based dynamics: each
// link's two points move half of the error each, the anchor's link moves only
// its free end) and the velocities become what the points really moved.
// Because the substep is fixed in seconds, 24, 30, 60 and 120 fps sample the
// same simulation: frame times that fall on a substep get the same value, the
// others the linear interpolation of the two substeps around them. The
// explicit spring is stable while h·ω < 2 for the chain's stiffest mode (about
// 2·sqrt(k/m)); ChainProblem keeps h·2·sqrt(k/m) <= 1 and h·c/m <= 1.
//
// Forces on point i (mass m), with d_i the animated link vector (where the
// animation puts point i relative to point i-1):
//   spring of link i:  s_i = k (x_{i-1} + d_i + p_i − x_i), on point i, and
//                      −s_i on point i−1 (equal and opposite: it only
//                      stores energy)
//   damper:            −c (v_i − u_i), u_i the animation's velocity of point
//                      i (it removes only the motion the simulation adds: a
//                      chain carried at constant speed does not trail)
//   gravity:           m·g along −Y
// p_i = (N − i + 1)·R·(m·g/k)·Y is a preload: link i's spring carries the
// weight of points i..N, so at the rest orientation of the anchor's parent
// (R = identity) the animated pose is the hanging pose and a chain at rest
// stays at rest; when the parent turns, the preload turns with it and gravity
// pulls the chain down relative to its animated shape. So the stiffness pulls
// toward the animated shape carried by the simulated parent (the tip lags
// more than the root), and energy decays whenever c > 0.
//
// Space: the skeleton's model space, gravity along −Y (the character's node
// is taken to be upright).
#pragma once

#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core::secondary {

// The internal substep, seconds.
inline constexpr float kSubstep = 1.0f / 240.0f;
// Bounds of a chain the readers and ChainProblem accept.
inline constexpr int kMaxChainLinks = 64;

// A chain as the animator sets it up (stored in the "secondary" document).
struct SpringChain {
  std::string name;                 // unique in the document; shown in the panel
  std::string character;            // the character whose skeleton `joints` name
  std::vector<std::string> joints;  // 2..kMaxChainLinks+1 names, each the child of the previous
  float stiffness = 20.0f;          // k, N/m per link, in [0, 10000]
  float damping = 0.8f;             // c, N·s/m per link, in [0, 1000]
  float gravity = 9.81f;            // m/s² along −Y, in [0, 100]
  float mass = 0.2f;                // kg per link, in [0.001, 100]

  bool operator==(const SpringChain&) const = default;
};

// The parameter checks of a chain alone ("" when fine), phrased for a JSON
// path prefix: "stiffness 1e6 is outside [0, 10000]", "stiffness / mass ...".
std::string ChainProblem(const SpringChain& chain);

// The words the settings checks of the chains and the ragdoll use: a number
// as "%g" prints it, and "WHAT V is outside [LO, HI]" for a value that is not
// finite or not within [lo, hi] ("" when it is).
std::string SettingNumber(float v);
std::string RangeProblem(const char* what, float v, float lo, float hi);

// A chain resolved against its skeleton: joint indices, link lengths,
// rotation DOFs. Made only by ResolveChain, which checks the joints exist,
// each is the child of the one before, every link has a length > 1 mm and
// every turning joint has at least one rotation DOF.
struct ResolvedChain {
  std::vector<int> joints;     // N + 1 joint indices
  std::vector<float> lengths;  // N link lengths, metres (index i: joints[i] -> joints[i+1])
  int anchor_parent = -1;      // the parent of joints[0], -1 when it is the root
  int links() const { return static_cast<int>(lengths.size()); }
};
Expected<ResolvedChain> ResolveChain(const SpringChain& chain, const Skeleton& skeleton);

// The simulated points of a chain: N + 1 positions and velocities (index 0 is
// the anchor, set from the animation every substep).
struct ChainState {
  std::vector<glm::vec3> x;
  std::vector<glm::vec3> v;
  std::vector<glm::vec3> f;  // scratch of StepChain (forces, then old positions)
};
// Length-constraint passes per substep.
inline constexpr int kConstraintPasses = 4;

// Per-substep inputs from the animation: the anchor's position and velocity,
// and the goal offsets d_i + p_i for i = 1..N (index 0 unused).
struct ChainDrive {
  glm::vec3 anchor{0.0f};
  glm::vec3 anchor_velocity{0.0f};
  std::vector<glm::vec3> offsets;
  // The animation's velocity of every point (index 0 the anchor's): the
  // damper acts on the simulated velocity relative to it.
  std::vector<glm::vec3> velocities;
};

// The energy the test and the panel read: kinetic + spring + gravitational
// potential (relative to y = 0) of points 1..N, joules.
double ChainEnergy(const SpringChain& chain, const ChainDrive& drive, const ChainState& state);

// One substep of length h of the integrator above. `lengths` has N entries,
// `drive.offsets` and the state N + 1. Does not allocate.
void StepChain(const SpringChain& chain, std::span<const float> lengths, const ChainDrive& drive,
               float h, ChainState& state);

// Drives a resolved chain from animated poses: computes the anchor and the
// goal offsets from the pose's FK, and writes the simulated points back into
// the pose's rotation DOFs (clamped to their limits).
class ChainRig {
 public:
  ChainRig(const Skeleton& skeleton, SpringChain chain, ResolvedChain resolved);

  // Resets the state to the animated pose q with velocities from q_next, one
  // substep later.
  void Reset(std::span<const float> q, std::span<const float> q_next);
  // Advances one substep toward pose q (the animation at the substep's end).
  void Step(std::span<const float> q);
  // Overwrites the chain's rotation DOFs in q so that each turning joint
  // points at the simulated next point (the swing from the animated
  // direction; twist is kept), clamped to the DOFs' limits.
  void WritePose(std::span<float> q);
  // Moves every point and the anchor by `delta` (a looping clip's root
  // jumping back at the wrap), keeping the velocities.
  void Translate(const glm::vec3& delta);

  const ChainState& state() const { return state_; }
  const ChainDrive& drive() const { return drive_; }
  const SpringChain& chain() const { return chain_; }

 private:
  void ComputeDrive(std::span<const float> q, ChainDrive& out);

  const Skeleton* skeleton_;
  SpringChain chain_;
  ResolvedChain resolved_;
  glm::mat3 parent_rest_inverse_{1.0f};  // inverse rest rotation of the anchor's parent
  ChainState state_;
  ChainDrive drive_;
  std::vector<glm::mat4> global_;                        // scratch FK
  std::vector<glm::vec3> animated_, animated_previous_;  // the animation's points
};

// The clip with the chain baked: its turning joints' rotation DOF channels
// replaced by linear keys at every frame (then reduced within 1e-4 rad),
// simulated from the clip's pose at 0 s. A looping clip is simulated for one
// extra cycle first, so its baked cycle starts from the settled motion.
// Fails with the chain's name when it does not resolve against the skeleton.
Expected<Clip> BakeChain(const Clip& clip, const Skeleton& skeleton, const SpringChain& chain);

}  // namespace kinevo::core::secondary
