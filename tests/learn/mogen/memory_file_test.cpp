#include "learn/mogen/memory_file.h"

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "learn/mogen/synthetic_gait.h"  // tests/learn/mogen

namespace kinevo::learn::mogen {
namespace {

using testing::Channels;
using testing::GaitFrame;

std::unique_ptr<Generator> Trained(int steps = 160) {
  auto g = std::make_unique<Generator>(Channels(3), GeneratorSettings{});
  for (int t = 0; t < steps; ++t) {
    g->Observe(GaitFrame(3, t, 20.0), std::vector<uint8_t>(3, 1));
    g->Step();
  }
  return g;
}

TEST(MemoryFile, RoundTripContinuesBitForBit) {
  auto a = Trained();
  const std::string text = MemoryToJson(*a);
  auto loaded = MemoryFromJson(text, "walk_memory.json");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  Generator& b = **loaded;
  EXPECT_EQ(MemoryToJson(b), text);
  EXPECT_EQ(b.step_count(), a->step_count());
  EXPECT_EQ(a->Predict(20), b.Predict(20));
  const std::vector<uint8_t> driven{1, 0, 0};
  for (int t = 160; t < 220; ++t) {
    const std::vector<float> f = GaitFrame(3, t, 20.0);
    a->Observe(f, driven);
    b.Observe(f, driven);
    const std::span<const float> fa = a->Step();
    const std::span<const float> fb = b.Step();
    for (int c = 0; c < 3; ++c) ASSERT_EQ(fa[c], fb[c]) << "step " << t;
  }
}

// Saved in supervise mode, the driven channels' replay places go with the
// file (version 2), and the loaded generator continues bit for bit.
TEST(MemoryFile, ReplayPlacesRoundTrip) {
  auto a = Trained();
  const std::vector<uint8_t> driven{1, 0, 0};
  for (int t = 160; t < 180; ++t) {
    a->Observe(GaitFrame(3, t, 20.0), driven);
    a->Step();
  }
  ASSERT_FALSE(a->replay().empty());
  const std::string text = MemoryToJson(*a);
  EXPECT_EQ(nlohmann::json::parse(text)["version"], 2);
  auto loaded = MemoryFromJson(text, "m.json");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  Generator& b = **loaded;
  ASSERT_EQ(b.replay().size(), a->replay().size());
  EXPECT_EQ(b.replay()[0].time, a->replay()[0].time);
  EXPECT_EQ(a->Predict(20), b.Predict(20));
  for (int t = 180; t < 220; ++t) {
    const std::vector<float> f = GaitFrame(3, t, 20.0);
    a->Observe(f, driven);
    b.Observe(f, driven);
    const std::span<const float> fa = a->Step();
    const std::span<const float> fb = b.Step();
    for (int c = 0; c < 3; ++c) ASSERT_EQ(fa[c], fb[c]) << "step " << t;
  }
}

// A version 1 file (before the window match) reads as the generator that
// wrote it: no window, no blend, ST1 over every remembered occurrence.
TEST(MemoryFile, VersionOneStillReads) {
  auto g = Trained();
  nlohmann::json doc = nlohmann::json::parse(MemoryToJson(*g));
  doc["version"] = 1;
  doc["settings"].erase("window");
  doc["settings"].erase("blend");
  doc["settings"].erase("st1_occurrences");
  doc.erase("replay");
  auto loaded = MemoryFromJson(doc.dump(), "old.json");
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  EXPECT_EQ((*loaded)->settings().window, 0);
  EXPECT_EQ((*loaded)->settings().blend, 1);
  EXPECT_EQ((*loaded)->settings().st1_occurrences, g->settings().max_occurrences);
  EXPECT_TRUE((*loaded)->replay().empty());
}

TEST(MemoryFile, SavesAndLoadsAFile) {
  auto a = Trained(40);
  const std::string path =
      (std::filesystem::temp_directory_path() / "kinevo_mogen_memory_test.json").string();
  ASSERT_TRUE(SaveMemory(*a, path).ok());
  auto b = LoadMemory(path);
  ASSERT_TRUE(b.ok()) << b.message();
  EXPECT_EQ(MemoryToJson(**b), MemoryToJson(*a));
  std::filesystem::remove(path);
  auto missing = LoadMemory(path);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find(path), std::string::npos) << missing.message();
}

// A damaged file fails with the file's name and the JSON path of the damage.
void ExpectFailure(const std::function<void(nlohmann::json&)>& damage, const std::string& message) {
  auto g = Trained();
  nlohmann::json doc = nlohmann::json::parse(MemoryToJson(*g));
  damage(doc);
  auto loaded = MemoryFromJson(doc.dump(), "m.json");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.message(), message);
}

TEST(MemoryFile, NotJson) {
  auto loaded = MemoryFromJson("{\"format\": ", "m.json");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.message().rfind("m.json", 0), 0u) << loaded.message();
}

TEST(MemoryFile, WrongFormat) {
  ExpectFailure([](nlohmann::json& d) { d["format"] = "kinevo-model"; },
                "m.json /format: expected \"kinevo-mogen-memory\", got \"kinevo-model\"");
}

TEST(MemoryFile, UnknownKey) {
  ExpectFailure([](nlohmann::json& d) { d["settings"]["maxlenn"] = 3; },
                "m.json /settings/maxlenn: unknown key");
}

TEST(MemoryFile, SettingOutOfRange) {
  ExpectFailure([](nlohmann::json& d) { d["settings"]["maxlen"] = 1000; },
                "m.json /settings/maxlen: expected an integer in [0, 64], got 1000");
}

TEST(MemoryFile, BadRule) {
  ExpectFailure([](nlohmann::json& d) { d["settings"]["rule"] = "teleport"; },
                "m.json /settings/rule: expected \"copy\", \"velocity\" or \"blend\", got "
                "\"teleport\"");
}

TEST(MemoryFile, TooManyChannelsAreRefusedBeforeAllocating) {
  ExpectFailure(
      [](nlohmann::json& d) {
        d["channels"] = nlohmann::json::array();
        for (int i = 0; i < kMaxChannels + 1; ++i) d["channels"].push_back(nullptr);
      },
      "m.json /channels: expected 1 to 4096 channels, got 4097");
}

TEST(MemoryFile, StateCountMustMatchChannels) {
  ExpectFailure([](nlohmann::json& d) { d["state"].erase(d["state"].begin()); },
                "m.json /state: expected 3 to 3 channel states, got 2");
}

TEST(MemoryFile, SegmentTooLong) {
  ExpectFailure(
      [](nlohmann::json& d) {
        for (auto& seg : d["state"][1]["segments"]) {
          if (!seg.is_null()) {
            seg["values"] = std::vector<float>(40, 0.5f);
            break;
          }
        }
      },
      "m.json /state/1/segments/0/values: expected 2 to 33 values, got 40");
}

TEST(MemoryFile, SegmentValueNotANumber) {
  ExpectFailure([](nlohmann::json& d) { d["state"][0]["segments"][0]["values"][1] = "x"; },
                "m.json /state/0/segments/0/values/1: expected a number, got a string");
}

TEST(MemoryFile, OccurrenceAfterTheEnd) {
  ExpectFailure([](nlohmann::json& d) { d["state"][2]["segments"][0]["starts"][0] = 1 << 30; },
                "m.json /state/2/segments/0/starts/0: expected an integer in [0, 160], got "
                "1073741824");
}

TEST(MemoryFile, RecentFramesMustMatch) {
  ExpectFailure([](nlohmann::json& d) { d["recent"][0].push_back(1.0); },
                "m.json /recent/0: expected 3 to 3 values, got 4");
}

TEST(MemoryFile, RelationIndexOutOfRange) {
  ExpectFailure(
      [](nlohmann::json& d) {
        d["relation"] = nlohmann::json::array({{0, 7, 1}});
      },
      "m.json /relation/0/1: expected an integer in [0, 2], got 7");
}

TEST(MemoryFile, ReplayPlaceAfterTheEnd) {
  ExpectFailure(
      [](nlohmann::json& d) {
        d["replay"] = {{1e6, 1.0, 0.0}};
      },
      "m.json /replay/0/0: expected a step in [0, 160)");
}

TEST(MemoryFile, NewerVersionIsRefused) {
  ExpectFailure([](nlohmann::json& d) { d["version"] = 3; },
                "m.json /version: expected an integer in [1, 2], got 3");
}

}  // namespace
}  // namespace kinevo::learn::mogen
