// The deterministic state machine (Q, Σ, δ) of motion fusion's collaboration
// layer (paper 002, "Discrete Motion Decision-Making"): Q the motion modes,
// Σ the space-time constraints a character perceives, δ: Q x Σ -> Q the
// transition table. The table is data (saved in the "direct" document and
// editable) so an animator can change what a character does at a barrier.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace kinevo::core::direct {

// Q.
enum class Mode { kWalk, kRun, kSkip, kSpan, kDuck, kNod, kHandshake, kWait };
inline constexpr int kModeCount = 8;

// Σ, in the order of precedence when several hold at once (a character at a
// busy bridge waits whatever else it sees): the perception step reports the
// first that holds.
enum class Input {
  kResourceBusy,  // the exclusive resource ahead is held by someone else
  kPartner,       // at a handshake meeting point with the partner there too
  kPartnerAway,   // at a handshake meeting point, the partner not there yet
  kBarrier,       // a barrier across the path, lower than the character's hip
  kTrap,          // a gap in the ground to span
  kLowOpening,    // a door or tunnel lower than the character
  kMeet,          // another character passes close by (active collaboration)
  kFast,          // the path asks for more than walking speed
  kClear,         // nothing
};
inline constexpr int kInputCount = 9;

const char* ModeName(Mode m);
std::optional<Mode> ParseMode(std::string_view name);
const char* InputName(Input i);
std::optional<Input> ParseInput(std::string_view name);

struct ModeTable {
  // next[q][σ] = δ(q, σ).
  std::array<std::array<Mode, kInputCount>, kModeCount> next{};
  // A mode entered is kept at least this long (seconds) unless the input
  // that arrives has higher precedence than the one that caused it: a skip
  // after a handshake lasts a cycle rather than one frame.
  std::array<float, kModeCount> hold{};

  // The paper's figure 2 extended to every (mode, input): a barrier or a
  // trap -> span, a low opening -> duck, a partner -> handshake, a busy
  // resource or an absent partner -> wait, meeting someone -> nod (a runner keeps running), a
  // fast path -> run, clear -> walk except right after a handshake, which
  // turns into a skip.
  static ModeTable Default();

  // Why δ(q, s) = `to` is refused, or nullptr when it is allowed. The
  // refused entries are those that would stop a character for ever or make
  // a mode the solver cannot pose: a handshake needs a partner there (only
  // on `partner`), and waiting or shaking hands when nothing is in the way
  // (`clear`, `fast`) never ends, since the input would not change while
  // the character stands.
  static const char* Refusal(Mode q, Input s, Mode to);
  // The same for a hold time (seconds): [0, kMaxHold].
  static const char* RefuseHold(float seconds);
  static constexpr float kMaxHold = 60.0f;
  // Entries that differ from Default() (what the editor highlights).
  bool Overridden(Mode q, Input s) const;

  Mode Next(Mode q, Input s) const { return next[static_cast<int>(q)][static_cast<int>(s)]; }
  bool operator==(const ModeTable&) const = default;
};

}  // namespace kinevo::core::direct
