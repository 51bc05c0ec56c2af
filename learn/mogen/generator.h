// The MoGen generator: the Simulation-Theory motion generator of Li's paper
// §2.3 (papers/000), as read in DESIGN §6 and docs/MOGEN.md.
//
//   motion(Tc) = <Tc, ALL(t), attention, relation, User>
//
// Each step (Step()):
//   1. Every channel the user does not drive takes f_i(Tc + ΔT) from the time
//      T_i of its highest attention att_i (the step rule: copy f_i(T + ΔT),
//      or velocity f_i(Tc) + f_i(T + ΔT) - f_i(T)); a driven channel takes
//      the user's value. Between steps the curve is linear (the paper's
//      interpolation), which is also how ALL(t) is read at fractional times.
//   2. The new samples go into ALL(t) (one SegmentMemory per channel) and
//      the relation matrix counts which channels bend together.
//   3. The ST rules recompute the attention for the next step:
//        ST1_i(t) = sum_{k=0..maxlen} 1/((k+1) sqrt(2 pi) sigma)
//                   * sum_{tau in g(i, f_i(Tc - k))} exp(-(t - (tau + k))^2 / 2 sigma^2)
//      (the lag k shifts each match back to the time it aligns with Tc, and
//      a match must have the same direction as the curve at Tc - k);
//        ST2(t) = sum_i w_i ST1_i(t)   (w_i = 1 in the paper; by default a
//      channel the user drives weighs more: GeneratorSettings::driven_weight);
//      ST3 takes the maxima T_j of ST2 (plus the continuation T + ΔT of each
//      current group: the simulation being replayed), sorts them by the area
//      of ST2 over [T_j, T_j + ΔT], and divides the channels into as few
//      groups as it can: in that order, a channel joins the first T_j at
//      which its ST1, pulled towards its related channels' by the relation
//      matrix, is at least group_ratio of its best. Each group's attention
//      is raised at its T_j above every other time of its channels; then all
//      attention decays and is renormalised so that each channel's total
//      stays 1.
//
// Times inside the generator are steps (t ΔT seconds). ST1/ST2 are kept as
// lists of kernel centres and a sparse accumulator ("lists of key points",
// §2.3.4), so a step costs O(Fea * maxlen * N + N^2 * maxima), not the
// history's length.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "learn/mogen/completer.h"
#include "learn/mogen/segment_memory.h"

namespace kinevo::learn::mogen {

enum class StepRule : uint8_t {
  kCopy,      // f_i(Tc + ΔT) = f_i(T + ΔT): the paper's rule
  kVelocity,  // f_i(Tc + ΔT) = f_i(Tc) + f_i(T + ΔT) - f_i(T)
  // The copy rule with the jump at a change of T faded out: the offset
  // f_i(Tc) - f_i(T) seen when T jumps is added and decays by blend_decay
  // per step (our improvement; docs/MOGEN.md says why).
  kBlend,
};
// "copy", "velocity", "blend".
const char* StepRuleName(StepRule rule);
bool ParseStepRule(std::string_view name, StepRule* rule);

// One DIM channel: a DOF or an environment dimension.
struct DimChannel {
  std::string name;         // unique: the DOF's name, or the dimension's
  float tolerance = 1e-3f;  // in the channel's units: bend hysteresis and merge distance, >= 0
};

struct GeneratorSettings {
  int maxlen = 4;                // ST1 lags k = 0..maxlen, in [0, 64]
  float sigma = 1.0f;            // ST1's Gaussian width in steps, in [0.25, 8]
  int maxima = 8;                // ST2 maxima ST3 considers, in [1, 64]
  float group_ratio = 0.7f;      // in (0, 1]: how much worse than its best a channel's group may be
  float relation_weight = 0.5f;  // >= 0: the pull of related channels in the division
  float persistence = 0.5f;      // >= 0: the continuation's area bonus (1 + persistence)
  float attention_decay = 0.1f;  // in [0, 1): the global decay per step
  int attention_keys = 8;        // key points of att_i kept per channel, in [1, 64]
  // The weight of a channel the user drives, in ST2 and in the division's
  // relation pull: the user's channels are the observed truth, the others
  // echo the generator's own output. With balance_driven the weight is
  // driven_weight * (undriven channels / driven channels), so the user's
  // channels weigh driven_weight times the rest together. The paper's ST2
  // is driven_weight 1 without balance (PaperSettings()).
  float driven_weight = 4.0f;  // >= 0
  bool balance_driven = true;
  // Where the user drives channels, the driven channels decide where in the
  // history we are (our change, docs/MOGEN.md "What we changed"): each ST3
  // candidate T_j (ST2's maxima and the continuations), moved by up to
  // ±1 step, is scored by the squared distance between the driven
  // channels' last `window` steps and theirs before T_j; every channel
  // follows the best one (one group), and the undriven channels take the
  // mean of f_i(T + ΔT) over the `blend` best, weighted by 1 / distance.
  // window 0 is the paper's ST3 alone (PaperSettings()); in autopilot
  // (nothing driven) ST3 decides alone either way.
  int window = 8;  // steps, in [0, 64]
  int blend = 4;   // candidates blended, in [1, 16]
  StepRule rule = StepRule::kCopy;
  float blend_decay = 0.85f;  // in [0, 1): kBlend's offset decay per step
  // ALL(t)'s limits; the tolerance comes from each channel.
  int max_segment_length = 32;
  int max_segments = 128;
  // Remembered times per stored segment; ST1 reads only the newest
  // st1_occurrences of them (its cost grows with them), the window match
  // and the replay reach all (a still pose recurs often: with 4 the
  // training's stance was forgotten behind the test's own frames).
  int max_occurrences = 16;
  int st1_occurrences = 4;  // in [1, max_occurrences]
  int64_t max_span = 1 << 17;
};

// The rules exactly as the paper writes them, where we chose otherwise by
// default (docs/MOGEN.md): every channel weighs 1 in ST2, and ST3 alone
// picks T (window 0, blend 1).
GeneratorSettings PaperSettings();

// A settings check naming the first bad member ("maxlen: expected an integer
// in [0, 64], got 80"); empty when they are valid.
std::string ValidateSettings(const GeneratorSettings& settings);

// One group of ST3: the channels synchronised by one simulation at time T.
struct AttentionGroup {
  double time = 0.0;          // T_j in steps
  float area = 0.0f;          // its ST2 area (with the continuation bonus)
  bool continued = false;     // the previous group's T + ΔT
  std::vector<int> channels;  // ascending
};

// A key point of att_i(t).
struct AttentionKey {
  double time = 0.0;  // steps
  float value = 0.0f;
};

// One place the undriven channels replay from when the driven channels
// pick T (GeneratorSettings::window): f_i(time + ΔT), weighted.
struct ReplayTime {
  double time = 0.0;      // steps
  float weight = 0.0f;    // the weights of one step sum to 1
  float distance = 0.0f;  // the driven channels' window distance there
};

class Generator final : public Completer {
 public:
  // Asserts that the settings validate and the channels are not empty.
  Generator(std::vector<DimChannel> channels, const GeneratorSettings& settings);

  int channel_count() const override { return static_cast<int>(channels_.size()); }
  std::string_view name() const override { return "mogen"; }
  void Observe(std::span<const float> frame, std::span<const uint8_t> driven) override;
  std::span<const float> Step() override;
  // Replays the simulations the last step selected (the T_i and replay
  // places move on by ΔT a frame) without re-running ST on imagined frames:
  // Predict(1) is what Step() commits with no input; later frames are what
  // Step() would give while every replay goes on (docs/MOGEN.md, choice 9).
  std::vector<float> Predict(int n) const override;
  // The full imagery loop: ST1–ST3 re-run on each imagined frame, as the
  // earlier Predict() did; about n steps' cost. For comparison and tests.
  std::vector<float> PredictSimulating(int n) const;
  int64_t step_count() const override { return steps_; }

  // ---- readable state, for plots and the editor ----------------------------
  const std::vector<DimChannel>& channels() const { return channels_; }
  const GeneratorSettings& settings() const { return settings_; }
  void set_rule(StepRule rule) { settings_.rule = rule; }
  // The groups of the last ST3, largest area first.
  const std::vector<AttentionGroup>& groups() const { return recent_.groups; }
  // att_i as key points, by time; empty before the first ST3.
  std::span<const AttentionKey> attention(int channel) const;
  // The places the undriven channels replayed from in the last step, best
  // first; empty when ST3 alone decided (window 0, or nothing driven).
  const std::vector<ReplayTime>& replay() const { return recent_.replay; }
  // T_i: the time of channel i's highest attention (steps), -1 when none.
  double selected_time(int channel) const { return recent_.selected[static_cast<size_t>(channel)]; }
  // ST2 at step t as the last ST3 saw it (0 outside the history or where no
  // channel matched): for plotting ST2 over [Tc - window, Tc].
  float St2At(int64_t t) const;
  // ST1_i at time t (steps) as the last ST3 saw it.
  float St1At(int channel, double t) const;
  // R_ij in [0, 1]: how often channels i and j bend together.
  float Relation(int i, int j) const;
  const SegmentMemory& memory(int channel) const { return memory_[static_cast<size_t>(channel)]; }
  // Heap bytes of ALL(t), the relation counts and the scratch buffers.
  size_t MemoryBytes() const;

  // ---- the memory file (memory_file.cpp) ------------------------------------
  struct State;
  State SaveState() const;
  // Replaces everything but the settings and channels; the caller checked
  // the state's sizes against them.
  void LoadState(State state);

 private:
  // What one step needs besides ALL(t): the recent frames and the attention.
  struct Recent {
    std::vector<float> frames;    // the last maxlen + 2 committed frames, oldest first
    int count = 0;                // frames held (<= maxlen + 2)
    std::vector<uint8_t> driven;  // the mask of the last step
    std::vector<std::vector<AttentionKey>> attention;
    std::vector<double> selected;
    std::vector<float> offset;    // kBlend's fading offsets
    std::vector<uint8_t> jumped;  // 1 where T_i did not just advance by ΔT
    std::vector<AttentionGroup> groups;
    std::vector<ReplayTime> replay;  // the driven channels' choice, best first
    int64_t now = -1;                // Tc: the step of the newest frame
  };

  float RecentValue(const Recent& r, int channel, int k) const;  // f_i(Tc - k)
  void PushRecent(Recent& r, std::span<const float> frame) const;
  // Rule 1: the frame at Tc + ΔT from r's attention; `driven` channels take
  // `user`.
  // `imagined`: Predict's frames after the committed history, read where a
  // replay passes Tc.
  void NextFrame(const Recent& r, std::span<const float> user, std::span<const uint8_t> driven,
                 std::vector<float>& offset, std::span<float> out,
                 std::span<const float> imagined = {}) const;
  // f_i(t) from ALL(t), or past it from `imagined` (frame-major).
  std::optional<float> HistoryValue(size_t channel, double t,
                                    std::span<const float> imagined) const;
  // Rules ST1, ST2, ST3 on ALL(t) and r's recent frames: updates r's
  // attention, selection and groups, and s (declared below).

  std::vector<DimChannel> channels_;
  GeneratorSettings settings_;
  std::vector<SegmentMemory> memory_;
  Recent recent_;
  int64_t steps_ = 0;
  std::vector<float> user_;
  std::vector<uint8_t> user_driven_;
  bool observed_ = false;
  std::vector<float> frame_;
  // Relation: bend co-occurrence counts (N x N) and bends per channel.
  std::vector<uint32_t> co_bends_;
  std::vector<uint32_t> bends_;
  std::vector<int64_t> last_bend_;

  // ST1 / ST2 as the rules last left them.
  struct Centre {
    double time;
    float weight;
  };
  struct Candidate {
    double time;
    float area;
    bool continued;
  };
  struct Scratch {
    std::vector<Centre> centres;       // ST1 kernel centres, all channels
    std::vector<size_t> centre_begin;  // channel i's are [begin[i], begin[i+1])
    std::vector<float> st2;            // ring over max_span steps, allocated on first use
    std::vector<int64_t> touched;      // steps where st2 is nonzero
    std::vector<Candidate> candidates;
    std::vector<float> scores;  // N x candidates
    std::vector<float> pulled;
    std::vector<float> relation;      // R_ij, N x N
    std::vector<int> query_channels;  // the driven channels of the window match
    std::vector<float> query;         // their last `window` samples, channel-major
    int64_t latest = -1;              // the newest step ST2 covers
  };
  void Simulate(Recent& r, std::span<const uint8_t> driven, Scratch& s) const;
  // The driven channels' window match over s.candidates: fills r.replay,
  // moves the best candidate to its refined time and returns its index;
  // -1 when nothing matched.
  int MatchDrivenWindow(Recent& r, std::span<const uint8_t> driven, int64_t latest,
                        int64_t earliest, Scratch& s) const;
  float KernelSum(const Scratch& s, int channel, double t) const;
  float Gauss(double d) const;

  Scratch scratch_;                  // the committed step's, for plots
  mutable Scratch predict_scratch_;  // Predict's, so plots do not see imagined steps
  std::vector<float> kernel_;        // exp(-(j - f)^2 / 2 sigma^2) by (f bin, j)
  std::vector<float> gauss_;         // exp(-d^2 / 2 sigma^2) over |d| in [0, radius]
  int radius_ = 3;
};

// Everything SaveState/LoadState move; sizes follow channel_count().
struct Generator::State {
  int64_t steps = 0;
  std::vector<SegmentMemory> memory;
  std::vector<float> recent_frames;  // count frames, oldest first
  int recent_count = 0;
  std::vector<uint8_t> driven;
  std::vector<std::vector<AttentionKey>> attention;
  std::vector<double> selected;
  std::vector<float> offset;
  std::vector<uint8_t> jumped;
  std::vector<AttentionGroup> groups;
  std::vector<ReplayTime> replay;
  std::vector<uint32_t> co_bends;
  std::vector<uint32_t> bends;
  std::vector<int64_t> last_bend;
};

}  // namespace kinevo::learn::mogen
