#include "core/direct/direct_scene.h"

#include <gtest/gtest.h>

#include <string>

namespace kinevo::core::direct {
namespace {

void ExpectError(const std::string& text, const std::string& message) {
  auto r = ReadDirectScene(text, "f.kinevo /extensions/direct");
  ASSERT_FALSE(r.ok()) << text;
  EXPECT_EQ(r.message(), message);
}

const std::string kTwo =
    R"({"characters":[{"character":"a","clip":"walk","path":[{"x":0,"z":0},{"x":1,"z":0}]},)"
    R"({"character":"b","clip":"walk","path":[{"x":0,"z":1},{"x":1,"z":1}]}])";

TEST(ReadDirectScene, RefusesBadDocumentsNamingThePath) {
  ExpectError("[]", "f.kinevo /extensions/direct /: expected an object, got an array");
  ExpectError("{}", "f.kinevo /extensions/direct /: missing member \"characters\"");
  ExpectError(R"({"characters":[]})",
              "f.kinevo /extensions/direct /characters: expected 1 to 64 characters, got 0");
  ExpectError(R"({"characters":[{"character":"a","clip":"w","path":[{"x":0,"z":0}]}]})",
              "f.kinevo /extensions/direct /characters/0/path: expected 2 to 4096 points, got 1");
  ExpectError(
      R"({"characters":[{"character":"a","clip":"w","path":[{"x":0,"z":0},{"x":"1","z":0}]}]})",
      "f.kinevo /extensions/direct /characters/0/path/1/x: expected a number, got a string");
  ExpectError(
      R"({"characters":[{"character":"a","clip":"w","path":[{"x":0,"z":0},{"x":1e9,"z":0}]}]})",
      "f.kinevo /extensions/direct /characters/0/path/1/x: expected a coordinate within "
      "10000 m of the origin");
  ExpectError(
      R"({"characters":[{"character":"a","clip":"w","path":[{"x":0,"z":0,"t":2},{"x":1,"z":0,"t":1}]}]})",
      "f.kinevo /extensions/direct /characters/0/path/1/t: expected a time after the "
      "previous point's 2.000000 s");
  ExpectError(
      R"({"characters":[{"character":"a","clip":"w","path":[{"x":0,"z":0},{"x":0,"z":0}]}]})",
      "f.kinevo /extensions/direct /characters/0/path/1: the point repeats the previous one");
  ExpectError(
      R"({"characters":[{"character":"a","clip":"w","speed":0,"path":[{"x":0,"z":0},{"x":1,"z":0}]}]})",
      "f.kinevo /extensions/direct /characters/0/speed: expected a number in [0.05, 10], got 0");
  ExpectError(
      R"({"characters":[{"character":"a","clip":"w","avoidance":"fly","path":[{"x":0,"z":0},{"x":1,"z":0}]}]})",
      "f.kinevo /extensions/direct /characters/0/avoidance: expected \"turn\", \"speed\" "
      "or \"both\", got \"fly\"");
  ExpectError(
      R"({"characters":[{"character":"a","clip":"w","path":[{"x":0,"z":0},{"x":1,"z":0}],"colour":1}]})",
      "f.kinevo /extensions/direct /characters/0/colour: unknown key");
  ExpectError(kTwo.substr(0, kTwo.size() - 1) +
                  R"(,{"character":"a","clip":"w","path":[{"x":0,"z":0},{"x":1,"z":0}]}]})",
              "f.kinevo /extensions/direct /characters/2/character: 'a' is directed twice");
  ExpectError(kTwo + R"(,"props":[{"name":"p","kind":"wall","x":0,"z":0}]})",
              "f.kinevo /extensions/direct /props/0/kind: expected barrier, door, tunnel, trap or "
              "bridge, got \"wall\"");
  ExpectError(kTwo + R"(,"collaborations":[{"kind":"handshake","a":"a","b":"c","x":0,"z":0}]})",
              "f.kinevo /extensions/direct /collaborations/0/b: 'c' is not a directed character");
  ExpectError(
      kTwo + R"(,"collaborations":[{"kind":"handshake","a":"a","b":"a","x":0,"z":0}]})",
      "f.kinevo /extensions/direct /collaborations/0/b: a character cannot shake its own hand");
  ExpectError(kTwo + R"(,"table":{"walk":{"barrier":"fly"}}})",
              "f.kinevo /extensions/direct /table/walk/barrier: unknown motion mode \"fly\"");
  ExpectError(kTwo + R"(,"table":{"walk":{"wall":"span"}}})",
              "f.kinevo /extensions/direct /table/walk/wall: unknown input");
  ExpectError(kTwo + R"(,"table":{"walk":{"meet":"handshake"}}})",
              "f.kinevo /extensions/direct /table/walk/meet: \"handshake\" refused: a handshake "
              "needs the partner at the meeting point: only the 'partner' input can lead to it");
  ExpectError(kTwo + R"(,"table":{"run":{"clear":"wait"}}})",
              "f.kinevo /extensions/direct /table/run/clear: \"wait\" refused: standing when "
              "nothing is in the way never ends: the input would not change while the character "
              "stands");
  ExpectError(kTwo + R"(,"table":{"hold":{"skip":61}}})",
              "f.kinevo /extensions/direct /table/hold/skip: expected a number in [0, 60], got 61");
}

TEST(ReadDirectScene, ReadsDefaultsAndRoundTripsExactly) {
  auto r = ReadDirectScene(kTwo + "}", "x");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->characters.size(), 2u);
  EXPECT_FLOAT_EQ(r->characters[0].speed, 1.1f);
  EXPECT_EQ(r->characters[0].avoidance, Avoidance::kBoth);
  EXPECT_EQ(r->table, ModeTable::Default());

  DirectScene s = *r;
  s.characters[1].avoidance = Avoidance::kSpeed;
  s.characters[1].priority = 3;
  s.characters[1].path[1].time = 2.5f;
  s.characters[1].blend = "locomotion";
  s.props.push_back({"bridge", PropKind::kBridge, {1.5f, -2.25f}, 0.3f, 1.0f, 4.0f, 0.0f});
  s.collaborations.push_back({"a", "b", {0.5f, 0.5f}, 2.0f});
  s.table.next[int(Mode::kWalk)][int(Input::kBarrier)] = Mode::kWait;
  s.table.hold[int(Mode::kNod)] = 0.25f;
  const std::string text = WriteDirectScene(s);
  auto back = ReadDirectScene(text, "x");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(WriteDirectScene(*back), text);
  EXPECT_EQ(back->characters[1].avoidance, Avoidance::kSpeed);
  EXPECT_EQ(back->characters[1].priority, 3);
  EXPECT_EQ(back->characters[1].blend, "locomotion");
  EXPECT_EQ(back->characters[0].blend, "");
  EXPECT_FLOAT_EQ(back->characters[1].path[1].time, 2.5f);
  EXPECT_FLOAT_EQ(back->characters[0].path[1].time, -1.0f);
  EXPECT_EQ(back->props[0].kind, PropKind::kBridge);
  EXPECT_FLOAT_EQ(back->props[0].xz.y, -2.25f);
  EXPECT_EQ(back->table, s.table);
  EXPECT_EQ(back->table.Next(Mode::kWalk, Input::kBarrier), Mode::kWait);
}

TEST(DirectProp, ContainsRespectsYawAndMargin) {
  DirectProp door{"door", PropKind::kDoor, {2.0f, 0.0f}, 1.5707964f, 1.6f, 0.2f, 1.5f};
  // Turned a quarter: its 0.2 m depth runs along X, its 1.6 m width along Z.
  EXPECT_TRUE(door.Contains({2.05f, 0.7f}));
  EXPECT_FALSE(door.Contains({2.2f, 0.0f}));
  EXPECT_TRUE(door.Contains({2.2f, 0.0f}, 0.15f));
  EXPECT_FALSE(door.Contains({2.0f, 0.9f}));
}

}  // namespace
}  // namespace kinevo::core::direct
