#include "core/direct/mode_table.h"

#include <gtest/gtest.h>

namespace kinevo::core::direct {
namespace {

TEST(ModeTable, NamesRoundTripAndUnknownNamesAreRefused) {
  for (int q = 0; q < kModeCount; ++q) EXPECT_EQ(ParseMode(ModeName(Mode(q))), Mode(q));
  for (int s = 0; s < kInputCount; ++s) EXPECT_EQ(ParseInput(InputName(Input(s))), Input(s));
  EXPECT_FALSE(ParseMode("crawl"));
  EXPECT_FALSE(ParseInput("wall"));
  EXPECT_STREQ(ModeName(Mode::kHandshake), "handshake");
  EXPECT_STREQ(InputName(Input::kLowOpening), "low_opening");
}

TEST(ModeTable, DefaultIsThePapersFigureTwoFromWalk) {
  const ModeTable t = ModeTable::Default();
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kPartner), Mode::kHandshake);
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kTrap), Mode::kSpan);
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kBarrier), Mode::kSpan);
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kLowOpening), Mode::kDuck);
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kMeet), Mode::kNod);
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kFast), Mode::kRun);
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kResourceBusy), Mode::kWait);
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kPartnerAway), Mode::kWait);
  EXPECT_EQ(t.Next(Mode::kWalk, Input::kClear), Mode::kWalk);
}

TEST(ModeTable, DefaultRowsOutsideWalk) {
  const ModeTable t = ModeTable::Default();
  EXPECT_EQ(t.Next(Mode::kRun, Input::kMeet), Mode::kRun);  // no time to nod
  EXPECT_EQ(t.Next(Mode::kHandshake, Input::kClear), Mode::kSkip);
  EXPECT_EQ(t.Next(Mode::kHandshake, Input::kMeet), Mode::kSkip);
  EXPECT_EQ(t.Next(Mode::kSkip, Input::kClear), Mode::kWalk);
  EXPECT_EQ(t.Next(Mode::kDuck, Input::kClear), Mode::kWalk);
  EXPECT_EQ(t.Next(Mode::kWait, Input::kClear), Mode::kWalk);
  EXPECT_EQ(t.Next(Mode::kSpan, Input::kLowOpening), Mode::kDuck);
  EXPECT_EQ(t.Next(Mode::kNod, Input::kBarrier), Mode::kSpan);
  EXPECT_FLOAT_EQ(t.hold[int(Mode::kSkip)], 1.1f);
  EXPECT_FLOAT_EQ(t.hold[int(Mode::kWalk)], 0.0f);
  // Every entry of the 8 x 9 table is filled with a mode that exists.
  int walk_entries = 0;
  for (const auto& row : t.next)
    for (Mode m : row) {
      EXPECT_GE(int(m), 0);
      EXPECT_LT(int(m), kModeCount);
      walk_entries += m == Mode::kWalk;
    }
  EXPECT_EQ(walk_entries, 7);  // clear -> walk from every mode but handshake (-> skip)
}

TEST(ModeTable, RefusesEntriesThatStopACharacterForEver) {
  // Every default entry is allowed (the editor's Reset gives a valid table).
  const ModeTable t = ModeTable::Default();
  for (int q = 0; q < kModeCount; ++q)
    for (int s = 0; s < kInputCount; ++s)
      EXPECT_EQ(ModeTable::Refusal(Mode(q), Input(s), t.Next(Mode(q), Input(s))), nullptr)
          << q << " " << s;
  // A handshake only with a partner there; never standing on clear or fast.
  int refused = 0;
  for (int q = 0; q < kModeCount; ++q)
    for (int s = 0; s < kInputCount; ++s)
      for (int to = 0; to < kModeCount; ++to)
        refused += ModeTable::Refusal(Mode(q), Input(s), Mode(to)) != nullptr;
  // Per row: handshake on the 8 inputs but partner, wait on clear and fast.
  EXPECT_EQ(refused, kModeCount * (8 + 2));
  EXPECT_NE(ModeTable::Refusal(Mode::kWalk, Input::kBarrier, Mode::kHandshake), nullptr);
  EXPECT_EQ(ModeTable::Refusal(Mode::kWalk, Input::kBarrier, Mode::kWait), nullptr);
  EXPECT_NE(ModeTable::RefuseHold(-0.1f), nullptr);
  EXPECT_NE(ModeTable::RefuseHold(60.5f), nullptr);
  EXPECT_EQ(ModeTable::RefuseHold(2.0f), nullptr);
}

TEST(ModeTable, OverriddenMarksOnlyChangedEntries) {
  ModeTable t = ModeTable::Default();
  t.next[int(Mode::kWalk)][int(Input::kBarrier)] = Mode::kWait;
  int overridden = 0;
  for (int q = 0; q < kModeCount; ++q)
    for (int s = 0; s < kInputCount; ++s) overridden += t.Overridden(Mode(q), Input(s));
  EXPECT_EQ(overridden, 1);
  EXPECT_TRUE(t.Overridden(Mode::kWalk, Input::kBarrier));
  EXPECT_FALSE(t.Overridden(Mode::kRun, Input::kBarrier));
}

}  // namespace
}  // namespace kinevo::core::direct
