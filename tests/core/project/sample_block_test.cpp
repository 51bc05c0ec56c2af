// Dense channels in project files (format version 2): a capture's per-frame
// linear keys are written as a float32 block and read back exactly; other
// curves keep their key objects; version 1 files (today's captures, key by
// key) still load; a damaged block is refused with the file, the channel's
// JSON path and the byte offset, before anything large is allocated.
#include "core/project/sample_block.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/base/base64.h"
#include "core/project/project_io.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::core {
namespace {

using Json = nlohmann::json;
using project_format::BlockKind;
using project_format::BlockKindOf;
using project_format::DecodeBlock;
using project_format::DenseKeyTime;

// One linear key per frame at `rate` from `start`, values from `value(i)`,
// made as the BVH importer makes them.
template <typename F>
Curve Sampled(float start, float rate, int count, F value) {
  std::vector<Key> keys;
  for (int i = 0; i < count; ++i) {
    keys.push_back(MakeKey(DenseKeyTime(start, rate, static_cast<size_t>(i)), value(i),
                           Interpolation::kLinear));
  }
  return Curve(std::move(keys));
}

// A character with two DOFs and a 120 Hz capture of 300 frames on both, plus
// a keyed clip.
Project CaptureProject() {
  Project p;
  p.name = "capture";
  SkeletonBuilder b;
  b.AddJoint("hips", -1, {0, 1, 0}, glm::quat(1, 0, 0, 0), RotationOrder::kZYX,
             {{DofKind::kTranslateY, -5.0f, 5.0f, 0.0f}, {DofKind::kRotateX, -7.0f, 7.0f, 0.0f}});
  p.scene.AddCharacter("actor", b.Build().value());
  Clip capture;
  capture.name = "capture";
  capture.character = "actor";
  capture.frame_rate = 120.0f;
  capture.duration = 299.0f / 120.0f;
  // Values of every magnitude, signed zeros and denormals: float32 is exact.
  capture.GetOrAddChannel("hips.ty").curve = Sampled(0.0f, 120.0f, 300, [](int i) {
    return i % 7 == 0 ? -0.0f : std::sin(0.1f * i) * std::pow(10.0f, (i % 50) - 25.0f);
  });
  capture.GetOrAddChannel("hips.rx").curve =
      Sampled(0.0f, 120.0f, 300, [](int i) { return i == 5 ? 1e-40f : 0.01f * i; });
  capture.channels[1].curve.set_extrapolation(Extrapolation::kCycle);
  p.clips.push_back(capture);
  Clip keyed;
  keyed.name = "keyed";
  keyed.character = "actor";
  keyed.GetOrAddChannel("hips.rx").curve = Curve({MakeKey(0.0f, 0.0f), MakeKey(1.0f, 1.0f)});
  p.clips.push_back(keyed);
  return p;
}

std::string LoadError(const std::string& text) {
  Expected<Project> loaded = ProjectFromJson(text, "cap.kinevo");
  EXPECT_FALSE(loaded.ok());
  return loaded.ok() ? std::string("(loaded)") : loaded.message();
}

// The capture project's text with channel 0's block replaced by `bytes`.
std::string WithBlock(const std::string& bytes) {
  Json doc = Json::parse(ProjectToJson(CaptureProject()));
  doc["clips"][0]["channels"][0]["block"] = EncodeBase64(bytes);
  return doc.dump(1);
}

std::string U32(uint32_t v) {
  std::string s;
  for (int b = 0; b < 4; ++b) s += static_cast<char>((v >> (8 * b)) & 0xFF);
  return s;
}

std::string Floats(std::vector<float> values) {
  std::string s;
  for (float v : values) s += U32(std::bit_cast<uint32_t>(v));
  return s;
}

std::string SampledBlock(uint32_t count, float start, std::vector<float> values) {
  return "KVS1" + U32(count) + Floats({start}) + Floats(std::move(values));
}

const std::string kPlace = "cap.kinevo /clips/0/channels/0/block: ";

// ---------------------------------------------------------------------------
// Damaged blocks first

TEST(SampleBlockDamage, TruncatedBlockNamesTheChannelAndTheByte) {
  EXPECT_EQ(LoadError(WithBlock(SampledBlock(300, 0.0f, std::vector<float>(120, 0.5f)))),
            kPlace +
                "byte 4: the header counts 300 keys but the block holds 480 bytes of keys "
                "(120 keys); the block is truncated");
  EXPECT_EQ(LoadError(WithBlock("KVK1" + U32(20) + Floats({0.0f, 1.0f, 0.5f}))),
            kPlace +
                "byte 4: the header counts 20 keys but the block holds 12 bytes of keys (1 "
                "keys); the block is truncated");
}

TEST(SampleBlockDamage, HugeCountIsRefusedBeforeAllocating) {
  EXPECT_EQ(LoadError(WithBlock(SampledBlock(0xFFFFFFFFu, 0.0f, {1.0f, 2.0f}))),
            kPlace + "byte 4: the header counts 4294967295 keys, more than the limit of 10000000");
}

TEST(SampleBlockDamage, BadMagicShortHeaderAndBadBase64) {
  EXPECT_EQ(LoadError(WithBlock("KVS2" + U32(1) + Floats({0.0f, 1.0f}))),
            kPlace + "byte 0: not a channel block (expected \"KVS1\" or \"KVK1\")");
  EXPECT_EQ(LoadError(WithBlock("KVS")),
            kPlace + "byte 0: the block has 3 bytes, fewer than its 8-byte header");
  Json doc = Json::parse(ProjectToJson(CaptureProject()));
  std::string data = doc["clips"][0]["channels"][0]["block"];
  data[40] = '*';
  doc["clips"][0]["channels"][0]["block"] = data;
  EXPECT_EQ(LoadError(doc.dump()),
            kPlace + "not valid base64 (a character outside the alphabet, or misplaced '=')");
  doc["clips"][0]["channels"][0]["block"] = data.substr(0, 41);
  EXPECT_EQ(LoadError(doc.dump()),
            kPlace + "not valid base64 (its length, 41, is not a multiple of 4)");
  doc["clips"][0]["channels"][0]["block"] = 42;
  EXPECT_EQ(LoadError(doc.dump()), kPlace + "expected a string, got a number");
}

TEST(SampleBlockDamage, NonFiniteOrUnorderedKeysNameTheirByte) {
  std::vector<float> v(300, 0.0f);
  v[10] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_EQ(LoadError(WithBlock(SampledBlock(300, 0.0f, v))),
            kPlace + "byte 52: key 10: the value is not a finite number");
  EXPECT_EQ(LoadError(WithBlock(SampledBlock(300, 3e38f, std::vector<float>(300, 0.0f)))),
            kPlace +
                "byte 16: key 1: falls at the same time as the key before it (the start "
                "and the frame rate give no strictly increasing times)");
  EXPECT_EQ(
      LoadError(WithBlock(SampledBlock(3, std::numeric_limits<float>::infinity(), {0, 0, 0}))),
      kPlace + "byte 8: the start time is not a finite number");
  EXPECT_EQ(LoadError(WithBlock("KVK1" + U32(3) + Floats({0.0f, 1.0f, 0.5f, 2.0f, 0.25f, 3.0f}))),
            kPlace +
                "byte 24: key 2: its time is not after the previous key's; keys must have "
                "strictly increasing times");
  EXPECT_EQ(
      LoadError(WithBlock("KVK1" + U32(2) +
                          Floats({0.0f, 1.0f, std::numeric_limits<float>::infinity(), 2.0f}))),
      kPlace + "byte 16: key 1: the time is not a finite number");
}

TEST(SampleBlockDamage, StructureOfTheChannelIsChecked) {
  Json doc = Json::parse(ProjectToJson(CaptureProject()));
  Json both = doc;
  both["clips"][0]["channels"][0]["keys"] = Json::array();
  EXPECT_EQ(LoadError(both.dump()),
            "cap.kinevo /clips/0/channels/0/keys: a channel has either \"keys\" or a \"block\", "
            "not both");
  Json old = doc;
  old["version"] = 1;  // version 1 has no binary channels
  EXPECT_EQ(LoadError(old.dump()),
            "cap.kinevo /clips/0/channels/0/block: unknown field (expected target, kind, "
            "extrapolation, keys, modifiers)");
  Json rate = doc;
  rate["clips"][0]["frame_rate"] = 0;
  EXPECT_EQ(LoadError(rate.dump()),
            kPlace + "a sampled block needs the clip's frame_rate to be a positive number");
}

TEST(SampleBlockDamage, DecoderNeverReadsPastTheBlock) {
  // Every prefix of a valid block of either kind is refused, none crashes.
  for (const std::string& block :
       {SampledBlock(20, 0.5f, std::vector<float>(20, 1.0f)),
        "KVK1" + U32(3) + Floats({0.0f, 1.0f, 0.5f, 2.0f, 0.75f, 3.0f})}) {
    for (size_t n = 0; n < block.size(); ++n) {
      Curve curve;
      size_t count = 0;
      std::string problem;
      EXPECT_FALSE(
          DecodeBlock(EncodeBase64(block.substr(0, n)), 30.0f, 1000, &curve, &count, &problem))
          << n;
      EXPECT_FALSE(problem.empty());
      EXPECT_TRUE(curve.empty());
    }
    Curve curve;
    size_t count = 0;
    std::string problem;
    ASSERT_TRUE(DecodeBlock(EncodeBase64(block), 30.0f, 1000, &curve, &count, &problem)) << problem;
    EXPECT_EQ(count, block[2] == 'S' ? 20u : 3u);
    EXPECT_EQ(curve.KeyCount(), block[2] == 'S' ? 20 : 3);
    // A sampled block comes back in sampled form, 4 bytes a key.
    EXPECT_EQ(curve.IsSampled(), block[2] == 'S');
    EXPECT_EQ(curve.KeyTime(1), block[2] == 'S' ? DenseKeyTime(0.5f, 30.0f, 1) : 0.5f);
  }
}

// ---------------------------------------------------------------------------
// Which curves are binary

TEST(SampleBlockKind, PlainLinearKeysAreBinarySampledWhenOnePerFrame) {
  const auto ramp = [](int i) { return 0.5f * i; };
  EXPECT_EQ(BlockKindOf(Sampled(0.0f, 120.0f, 16, ramp), 120.0f), BlockKind::kSampled);
  EXPECT_EQ(BlockKindOf(Sampled(1.25f, 30.0f, 40, ramp), 30.0f), BlockKind::kSampled);
  EXPECT_EQ(BlockKindOf(Sampled(0.0f, 120.0f, 15, ramp), 120.0f), BlockKind::kNone);  // few
  EXPECT_EQ(BlockKindOf(Sampled(0.0f, 120.0f, 40, ramp), 60.0f), BlockKind::kKeyed);
  Curve gap = Sampled(0.0f, 120.0f, 40, ramp);
  gap.RemoveKey(20);  // a reduced capture
  EXPECT_EQ(BlockKindOf(gap, 120.0f), BlockKind::kKeyed);
  Curve bezier = Sampled(0.0f, 120.0f, 40, ramp);
  Key k = bezier.key(3);
  k.interpolation = Interpolation::kBezier;
  bezier.SetKey(3, k);
  EXPECT_EQ(BlockKindOf(bezier, 120.0f), BlockKind::kNone);
  Curve moved = Sampled(0.0f, 120.0f, 40, ramp);
  moved.MoveHandle(7, true, {moved.key(7).time - 0.001f, 9.0f});  // an edited handle
  EXPECT_EQ(BlockKindOf(moved, 120.0f), BlockKind::kNone);
}

// ---------------------------------------------------------------------------
// Round trips

TEST(SampleBlockRoundTrip, CaptureComesBackExactly) {
  Project p = CaptureProject();
  Curve reduced = p.clips[0].channels[1].curve;  // a keyed block too
  for (int i = reduced.KeyCount() - 2; i > 0; i -= 3) reduced.RemoveKey(i);
  p.clips[0].GetOrAddChannel("box.height", ChannelKind::kEnvironment).curve = reduced;
  const std::string text = ProjectToJson(p);
  const Json doc = Json::parse(text);
  EXPECT_EQ(doc["version"], 2);
  const Json& ch = doc["clips"][0]["channels"][0];
  EXPECT_FALSE(ch.contains("keys"));
  // 12-byte header + 300 float32 in base64.
  EXPECT_EQ(ch["block"].get<std::string>().size(), (12 + 4 * 300 + 2) / 3 * 4);
  EXPECT_EQ(doc["clips"][0]["channels"][2]["block"].get<std::string>().substr(0, 4), "S1ZL");
  EXPECT_TRUE(doc["clips"][1]["channels"][0].contains("keys"));  // a keyed clip stays keyed
  Expected<Project> back = ProjectFromJson(text, "cap.kinevo");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_TRUE(*back == p);  // every key, handle and extrapolation
  // The sampled blocks come back in sampled form: 4 bytes a key in memory.
  EXPECT_TRUE(back->clips[0].channels[0].curve.IsSampled());
  EXPECT_TRUE(back->clips[0].channels[1].curve.IsSampled());
  EXPECT_EQ(back->clips[0].channels[0].curve.KeyBytes(), 4u * 300u);
  EXPECT_FALSE(back->clips[0].channels[2].curve.IsSampled());  // the reduced one is keyed
  // Bit for bit, signed zeros and denormals included.
  for (int c = 0; c < 3; ++c) {
    const Curve& a = p.clips[0].channels[c].curve;
    const Curve& b = back->clips[0].channels[c].curve;
    ASSERT_EQ(a.KeyCount(), b.KeyCount());
    for (int i = 0; i < a.KeyCount(); ++i) {
      ASSERT_EQ(std::bit_cast<uint32_t>(a.key(i).value), std::bit_cast<uint32_t>(b.key(i).value));
      ASSERT_EQ(std::bit_cast<uint32_t>(a.key(i).time), std::bit_cast<uint32_t>(b.key(i).time));
    }
  }
  EXPECT_EQ(ProjectToJson(*back), text);
}

TEST(SampleBlockRoundTrip, ProjectWithoutBinaryChannelsStaysVersionOne) {
  Project p = CaptureProject();
  p.clips.erase(p.clips.begin());
  EXPECT_EQ(Json::parse(ProjectToJson(p))["version"], 1);
}

TEST(SampleBlockRoundTrip, VersionOneCaptureKeyByKeyStillLoads) {
  // Written by the build before binary channels (tests/data/project/SOURCES.txt).
  Expected<Project> old = LoadProject(KINEVO_TEST_DATA_DIR "/project/capture_v1.kinevo");
  ASSERT_TRUE(old.ok()) << old.message();
  const Clip& clip = old->clips.back();
  ASSERT_EQ(clip.FrameCount(), 20);
  ASSERT_EQ(clip.channels.size(), 9u);
  EXPECT_EQ(clip.channels[0].curve.KeyCount(), 20);
  EXPECT_EQ(clip.channels[0].curve.key(19).value, 0.10724444f);  // as the file writes it
  EXPECT_EQ(BlockKindOf(clip.channels[0].curve, clip.frame_rate), BlockKind::kSampled);
  // Saved again it is version 2 and reads back equal.
  const std::string text = ProjectToJson(*old);
  EXPECT_EQ(Json::parse(text)["version"], 2);
  Expected<Project> again = ProjectFromJson(text, "capture.kinevo");
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_TRUE(*again == *old);
}

}  // namespace
}  // namespace kinevo::core
