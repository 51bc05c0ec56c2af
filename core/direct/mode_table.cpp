#include "core/direct/mode_table.h"

#include <string>

namespace kinevo::core::direct {

namespace {
constexpr const char* kModeNames[kModeCount] = {"walk", "run", "skip",      "span",
                                                "duck", "nod", "handshake", "wait"};
constexpr const char* kInputNames[kInputCount] = {"resource_busy", "partner", "partner_away",
                                                  "barrier",       "trap",    "low_opening",
                                                  "meet",          "fast",    "clear"};
}  // namespace

const char* ModeName(Mode m) {
  return kModeNames[static_cast<int>(m)];
}
const char* InputName(Input i) {
  return kInputNames[static_cast<int>(i)];
}

std::optional<Mode> ParseMode(std::string_view name) {
  for (int i = 0; i < kModeCount; ++i)
    if (name == kModeNames[i]) return static_cast<Mode>(i);
  return std::nullopt;
}

std::optional<Input> ParseInput(std::string_view name) {
  for (int i = 0; i < kInputCount; ++i)
    if (name == kInputNames[i]) return static_cast<Input>(i);
  return std::nullopt;
}

const char* ModeTable::Refusal(Mode q, Input s, Mode to) {
  (void)q;
  if (to == Mode::kHandshake && s != Input::kPartner)
    return "a handshake needs the partner at the meeting point: only the 'partner' input can "
           "lead to it";
  if ((to == Mode::kWait || to == Mode::kHandshake) && (s == Input::kClear || s == Input::kFast))
    return "standing when nothing is in the way never ends: the input would not change while the "
           "character stands";
  return nullptr;
}

const char* ModeTable::RefuseHold(float seconds) {
  if (!(seconds >= 0.0f && seconds <= kMaxHold)) return "a hold time is 0 to 60 seconds";
  return nullptr;
}

bool ModeTable::Overridden(Mode q, Input s) const {
  static const ModeTable def = Default();
  return Next(q, s) != def.Next(q, s);
}

ModeTable ModeTable::Default() {
  ModeTable t;
  for (int q = 0; q < kModeCount; ++q) {
    auto& row = t.next[q];
    row[static_cast<int>(Input::kResourceBusy)] = Mode::kWait;
    row[static_cast<int>(Input::kPartner)] = Mode::kHandshake;
    row[static_cast<int>(Input::kPartnerAway)] = Mode::kWait;
    row[static_cast<int>(Input::kBarrier)] = Mode::kSpan;
    row[static_cast<int>(Input::kTrap)] = Mode::kSpan;
    row[static_cast<int>(Input::kLowOpening)] = Mode::kDuck;
    row[static_cast<int>(Input::kMeet)] = Mode::kNod;
    row[static_cast<int>(Input::kFast)] = Mode::kRun;
    row[static_cast<int>(Input::kClear)] = Mode::kWalk;
  }
  // A runner who meets someone keeps running (no time to nod).
  t.next[static_cast<int>(Mode::kRun)][static_cast<int>(Input::kMeet)] = Mode::kRun;
  // Happy after a handshake: skip away (held for a cycle, see hold).
  t.next[static_cast<int>(Mode::kHandshake)][static_cast<int>(Input::kClear)] = Mode::kSkip;
  t.next[static_cast<int>(Mode::kHandshake)][static_cast<int>(Input::kMeet)] = Mode::kSkip;
  t.hold.fill(0.0f);
  t.hold[static_cast<int>(Mode::kSkip)] = 1.1f;
  t.hold[static_cast<int>(Mode::kNod)] = 0.8f;
  return t;
}

}  // namespace kinevo::core::direct
