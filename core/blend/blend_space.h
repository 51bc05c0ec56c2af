// Blend spaces: clips placed on one parameter (speed) or two (speed x
// direction), mixed by weights that sum to 1 and are 1 at each clip's own
// point, and played phase-aligned so gaits of different cycle lengths keep
// their feet in step (paper 003 §2.3's blending; paper 002's gait per path
// speed).
//
//   1D  piecewise linear between the two neighbouring samples; clamped to
//       the end samples outside their range.
//   2D  gradient-band interpolation (Johansen 2009, Unity's "freeform
//       cartesian"): h_i(p) = min over j != i of clamp(1 - (p - p_i).(p_j -
//       p_i) / |p_j - p_i|^2, 0, 1), w_i = h_i / sum h. Chosen over a
//       Delaunay triangulation with barycentric weights because it needs no
//       triangulation to store, rebuild or repair (collinear or thin sets
//       of points have no degenerate triangles), is continuous everywhere,
//       extends outside the samples' hull without a special case, and lets
//       every sample pull on its neighbourhood rather than only its
//       triangle's three. The price: inside a triangle it is not linear, so
//       the 2D mix's speed follows the clips' speeds less exactly than 1D.
//       Axes are scaled by the samples' extent on each, so metres per
//       second and radians weigh alike.
//
// Phase alignment: a gait clip's cycle is analysed once (core/direct's
// AnalyseGait: the feet's height and speed against the ground), its left
// foot's touchdown is its phase origin, and the mix plays every clip at the
// same normalised phase u in [0, 1) from that origin (a time warp: clip i at
// (u + phi_i) T_i). The mix's cycle lasts T = sum w_i v_i T_i / sum w_i v_i
// (T_i periods, v_i ground speeds): the blended stride sum w_i A_i over T
// gives the speed sum w_i v_i, which in 1D on a speed axis whose samples sit
// at their clips' speeds is exactly the parameter.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include "core/base/status.h"
#include "core/clip/clip.h"
#include "core/command/command.h"
#include "core/direct/gait_fit.h"
#include "core/skeleton/skeleton.h"

namespace kinevo::core {
struct Project;
}

namespace kinevo::core::blend {

// Project::extensions key of the document.
inline constexpr const char* kExtensionName = "blend";
inline constexpr int kMaxSpaces = 64;
inline constexpr int kMaxSamples = 64;
inline constexpr double kMaxParameter = 1000.0;

// One clip at its point in the space (`at.y` unused in 1D).
struct BlendSample {
  std::string clip;
  glm::vec2 at{0.0f};
  bool operator==(const BlendSample&) const = default;
};

struct BlendSpace {
  std::string name;       // unique in the document
  std::string character;  // every sample's clip animates this character
  int dimensions = 1;     // 1 or 2
  // What each axis means to the animator ("speed" in m/s, "direction" in
  // radians); only the names of the first `dimensions` are used.
  std::string axis_x = "speed";
  std::string axis_y = "direction";
  std::vector<BlendSample> samples;  // 1 .. kMaxSamples, points distinct
  bool operator==(const BlendSpace&) const = default;
};

// Project::extensions["blend"].
struct BlendDocument {
  std::vector<BlendSpace> spaces;
  int Find(std::string_view name) const;  // -1 if absent
  bool operator==(const BlendDocument&) const = default;
};

// Reads the document, refusing with `source` and the JSON path ("demo.kinevo
// /extensions/blend/spaces/0/samples/1/at: expected 1 number (a 1D space),
// got 2"): unknown keys, counts beyond the bounds, duplicate names, a 2D
// space with all samples on one line, repeated points. It does not look at
// the project (BlendEvaluator::Build does).
Expected<BlendDocument> ReadBlendDocument(std::string_view text, std::string_view source);
// Compact canonical JSON (what SetExtensionCommand stores); reading it back
// gives an equal document.
std::string WriteBlendDocument(const BlendDocument& document);

// The weights at x of samples at `positions` (1D): the two neighbours of x
// share linearly, ends clamp. Sums to 1; 1 at each sample's position.
// `positions` distinct, at least one.
std::vector<float> Weights1D(std::span<const float> positions, float x);
// Gradient-band weights at p of samples at `points` (2D, the contract at the
// top of this file), each axis divided by `scale` first. Sums to 1; 1 at
// each sample's point. `points` distinct, at least one.
std::vector<float> WeightsGradientBand(std::span<const glm::vec2> points, glm::vec2 p,
                                       glm::vec2 scale = {1.0f, 1.0f});
// The space's weights at p, one per sample in sample order.
std::vector<float> BlendWeights(const BlendSpace& space, glm::vec2 p);

// What the evaluator found in one sample's clip.
struct SourceCycle {
  float period = 1.0f;  // seconds the clip's cycle lasts (its duration if not a gait)
  float speed = 0.0f;   // m/s over the ground (0 if not a gait)
  float phase = 0.0f;   // the left foot's touchdown as a fraction of the cycle
  bool gait = false;    // AnalyseGait found a cycle with planted feet
};

// A mix at one point of the space.
struct BlendMix {
  std::vector<float> weights;  // per sample, summing to 1
  float period = 1.0f;         // seconds, the mixed cycle
  float speed = 0.0f;          // m/s, sum w_i v_i
  float phase = 0.0f;          // the mix's phase origin (weighted circular mean of phi_i)
};

// A space with its clips analysed, ready to mix: built once when the space
// or its clips change, then read-only (as ozz's builders: Build validates,
// nothing fails afterwards). Holds copies of the clips and the skeleton.
class BlendEvaluator {
 public:
  // Fails naming `where` ("blend space 'locomotion'") when the character or a
  // clip is missing, a clip animates another character, or a clip has no
  // animated channel.
  static Expected<BlendEvaluator> Build(const Project& project, const BlendSpace& space,
                                        std::string_view where = "");

  const BlendSpace& space() const { return space_; }
  const Skeleton& skeleton() const { return skeleton_; }
  const std::vector<SourceCycle>& sources() const { return sources_; }
  // The DOFs some sample's clip animates, in DOF order.
  const std::vector<int>& animated_dofs() const { return animated_dofs_; }

  // The weights, period, speed and phase origin at p. With `calibrate` (and
  // a gait among the sources) the period is then corrected once by the
  // mixed cycle's own measured stride A_mix (T = A_mix / sum w_i v_i):
  // mixing joint angles shortens the legs' reach a little between two gaits
  // (5 % at a walk/run half-way), which the linear estimate cannot see.
  BlendMix MixAt(glm::vec2 p, bool calibrate = true) const;
  // The mixed pose at mix phase u in [0, 1) (wrapped) into q (DofCount()):
  // rotations of three-DOF joints by weighted quaternion blend (nlerp,
  // hemisphere-aligned), converted back to the joint's Euler DOFs; every
  // other DOF by the weighted mean.
  void PoseAt(const BlendMix& mix, float u, std::span<float> q) const;
  // The mix at p as an ordinary looping clip: one cycle, linear keys at
  // every frame of `frame_rate` on every DOF some source animates, the last
  // frame equal to the first.
  Clip Bake(glm::vec2 p, std::string name, float frame_rate = 30.0f) const;
  // The same for a mix already made (MixAt), e.g. the preview's.
  Clip BakeMix(const BlendMix& mix, std::string name, float frame_rate = 30.0f) const;

 private:
  BlendSpace space_;
  Skeleton skeleton_;
  std::vector<Clip> clips_;
  std::vector<std::vector<int>> dof_channels_;  // per clip: channel -> DOF
  std::vector<SourceCycle> sources_;
  std::vector<int> animated_dofs_;  // DOFs any source animates, in DOF order
  // Joints with all three rotation DOFs, one of them animated: PoseAt mixes
  // these as quaternions.
  std::vector<int> ball_joints_;
  std::optional<direct::BipedJoints> joints_;
};

// The cycle samples at which `foot` touches down (planted after airborne,
// cyclically), where an airborne gap shorter than `min_gap` samples does not
// count (a blended or captured foot flickers at the threshold). Empty when
// the foot never lifts or never plants.
std::vector<int> Touchdowns(std::span<const std::array<bool, 2>> planted, int foot, int min_gap);

// A 1D speed space of the named clips of one character, each placed at its
// measured ground speed (MeasuredSpeed), so the parameter is the mix's
// speed. Fails when a clip is missing or not a gait, or two clips measure
// the same speed (within 1 cm/s).
Expected<BlendSpace> MakeSpeedSpace(const Project& project, std::string name,
                                    std::span<const std::string> clips);

// The project's document, an empty one when it has none; refused (with the
// JSON path under `source` /extensions/blend) when bad.
Expected<BlendDocument> ProjectBlendDocument(const Project& project,
                                             std::string_view source = "project");
// Adds (or, when one of that name exists, replaces) the space in the
// project's document: one undo step, "New blend space 'locomotion'".
Expected<std::unique_ptr<Command>> PutBlendSpaceCommand(const Project& project, BlendSpace space);
// Bakes space `name` at p into a new clip named `clip_name` (made unique
// against the project's clips, "locomotion 1.80 (2)"): one undo step, "Bake
// blend space 'locomotion'". The clip is an ordinary clip after that.
Expected<std::unique_ptr<Command>> BakeBlendCommand(const Project& project, std::string_view name,
                                                    glm::vec2 p, std::string clip_name);

// The mix's measured speed: AnalyseGait's advance over period of a baked
// clip, for tests and the report (0 when the clip is not a gait).
float MeasuredSpeed(const Skeleton& skeleton, std::string_view character, const Clip& clip);

}  // namespace kinevo::core::blend
