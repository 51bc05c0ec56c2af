// Curve modifiers: an ordered stack on a channel that reshapes what its keys
// give, as Blender's F-curve modifiers do. The keys stay editable underneath;
// Bake (core/command: BakeModifiersCommand) turns the result into keys.
//
// Evaluation: the keys, then the stack in order, each modifier a function of
// the channel below it, f_i(t) = M_i(f_{i-1}, t) with f_{-1} = the keys. Value
// modifiers (noise, envelope, generator) change f_{i-1}(t); time modifiers
// (cycles, stepped) read f_{i-1} at another time. Every modifier is stateless
// (noise is hashed from its seed and the lattice cell), so any t evaluates
// alone and the result does not depend on the order of sampling or on threads.
#pragma once

#include <span>
#include <string_view>
#include <variant>
#include <vector>

#include "core/curve/curve.h"

namespace kinevo::core {

// Adds amplitude * n(t / scale + phase), where n is 1D value noise in [-1, 1]:
// a value per integer lattice point hashed from (seed, point), joined by the
// smoothstep s^2 (3 - 2 s). So n(k) = LatticeNoise(seed, k) exactly at every
// integer k, and n is C1 in between.
struct NoiseModifier {
  float amplitude = 0.1f;  // in the channel's unit, >= 0
  float scale = 0.25f;     // seconds per lattice cell, > 0
  float phase = 0.0f;      // lattice cells added to t / scale
  int seed = 1;
  bool operator==(const NoiseModifier&) const = default;
};

// What a cycles modifier does on one side of the keys' range [t0, t1].
//   kNone: the channel below, unchanged.
//   kRepeat: f(t0 + (t - t0) mod P), P = t1 - t0.
//   kRepeatOffset: the same plus n * (f(t1) - f(t0)) for the n-th cycle, so a
//     walk's root continues without a jump.
//   kMirror: odd cycles run backwards (ping-pong).
enum class CycleMode { kNone, kRepeat, kRepeatOffset, kMirror };

// Repeats the keys' range [first key, last key] before and after it. A
// channel with fewer than two keys (P = 0) is left unchanged.
struct CyclesModifier {
  CycleMode before = CycleMode::kRepeat;
  CycleMode after = CycleMode::kRepeat;
  bool operator==(const CyclesModifier&) const = default;
};

struct EnvelopePoint {
  float time = 0.0f;   // seconds
  float scale = 1.0f;  // factor applied to (f - reference)
  bool operator==(const EnvelopePoint&) const = default;
};

// reference + (f(t) - reference) * s(t), where s interpolates the control
// points linearly and holds the first and last beyond them (1 with none).
// Points are sorted by strictly increasing time.
struct EnvelopeModifier {
  float reference = 0.0f;
  std::vector<EnvelopePoint> points;
  bool operator==(const EnvelopeModifier&) const = default;
};

// Holds the channel below for `step` frames ("animating on twos" is step 2):
// f(o + floor((t - o) / h) * h), with h = step / frame_rate and
// o = offset / frame_rate.
struct SteppedModifier {
  float step = 2.0f;    // frames, >= 1 (fractional allowed)
  float offset = 0.0f;  // frames
  bool operator==(const SteppedModifier&) const = default;
};

// p(t) = c0 + c1 t + c2 t^2 + ... (t in seconds); added to the channel below,
// or replacing it.
struct GeneratorModifier {
  std::vector<float> coefficients{0.0f, 1.0f};  // at most kMaxGeneratorOrder + 1
  bool additive = true;
  bool operator==(const GeneratorModifier&) const = default;
};

inline constexpr int kMaxGeneratorOrder = 8;
inline constexpr int kMaxEnvelopePoints = 1000;
inline constexpr int kMaxModifiers = 64;  // per channel

using ModifierParams = std::variant<NoiseModifier, CyclesModifier, EnvelopeModifier,
                                    SteppedModifier, GeneratorModifier>;

struct Modifier {
  ModifierParams params;
  bool muted = false;  // a muted modifier passes the channel below through
  bool operator==(const Modifier&) const = default;
};

// "noise", "cycles", "envelope", "stepped", "generator": the kinds in variant
// order (the project file's "kind" and the editor's names).
inline constexpr int kModifierKindCount = 5;
std::string_view ModifierKindName(int kind_index);
std::string_view ModifierKindName(const Modifier& modifier);
// A modifier of that kind with its default parameters; kind_index in
// [0, kModifierKindCount).
Modifier MakeModifier(int kind_index);
std::string_view CycleModeName(CycleMode mode);  // "none", "repeat", "repeat_offset", "mirror"

// Checks parameters (finite numbers, scale > 0, step >= 1, sorted envelope
// points, bounded counts). Returns "" when valid, else the problem in words
// for the caller to prefix with its place.
std::string ModifierProblem(const Modifier& modifier);

// The value of n at x (see NoiseModifier): LatticeNoise(seed, k) at integers.
float ValueNoise(int seed, double x);
// The value in [-1, 1] that seed's noise takes at lattice point k.
float LatticeNoise(int seed, long long k);

// The keys then the stack at time t. `frame_rate` (> 0) converts the stepped
// modifier's frames to seconds. With an empty stack this is curve.Evaluate(t).
// Stateless and allocation-free (one pass down the stack for the times, one
// up for the values); for many samples of one channel, ModifierCursor
// (core/curve/modifier_cursor.h) is faster.
float EvaluateModified(const Curve& curve, std::span<const Modifier> stack, float frame_rate,
                       float t);
// The definition EvaluateModified unrolls, written as the recursion
// f_i(t) = M_i(f_{i-1}, t); the same floats. Kept as the tests' reference.
float EvaluateModifiedRecursive(const Curve& curve, std::span<const Modifier> stack,
                                float frame_rate, float t);

// How many numbers steer the modifier (its parameters; envelope points count
// two each), for the Control measure.
int ModifierParameterCount(const Modifier& modifier);

}  // namespace kinevo::core
