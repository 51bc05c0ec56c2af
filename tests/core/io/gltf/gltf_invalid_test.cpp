// Bad glTF input: every file of the Khronos validator suite and of tinygltf's
// regression inputs either loads or is refused with a message naming the file
// (and the JSON path); the suite's clean assets load; and crafted files for
// each guard (huge data-URI allocation, ../ and directory URIs, GLB chunk
// lengths, nesting, cycles, accessor ranges) are refused with the exact place.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "core/io/gltf/gltf_import.h"

namespace kinevo::core {
namespace {

namespace fs = std::filesystem;
const std::string kInvalid = std::string(KINEVO_TEST_DATA_DIR) + "/invalid";

std::vector<std::vector<std::string>> ReadTsv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cols;
    std::stringstream ss(line);
    std::string col;
    while (std::getline(ss, col, '\t')) cols.push_back(col);
    rows.push_back(cols);
  }
  return rows;
}

std::string FileName(const std::string& path) {
  return fs::path(path).filename().string();
}

TEST(GltfInvalid, ValidatorSuiteCleanAssetsLoadAndRefusalsNameTheFile) {
  const auto rows = ReadTsv(kInvalid + "/gltf-validator/EXPECTED.tsv");
  ASSERT_GT(rows.size(), 250u);
  int clean = 0, refused = 0;
  for (const auto& row : rows) {
    if (row.size() < 3 || row[0] == "asset") continue;
    const std::string path = kInvalid + "/gltf-validator/" + row[0];
    const int errors = std::stoi(row[2]);
    Expected<ImportResult> r = ImportGltf(path);
    if (errors == 0) {
      ++clean;
      EXPECT_TRUE(r.ok()) << row[0] << ": " << r.message();
    }
    if (!r.ok()) {
      ++refused;
      EXPECT_EQ(r.message().rfind(FileName(path), 0), 0u) << row[0] << ": " << r.message();
    }
  }
  EXPECT_EQ(clean, 73);
  EXPECT_GT(refused, 60);
}

// KINEVO_EXPECTED.tsv pins the outcome of every .gltf/.glb under invalid/, so a
// change in what the importer accepts is a visible, reviewed change.
TEST(GltfInvalid, EveryFileHasItsRecordedOutcome) {
  std::map<std::string, std::string> expected;
  for (const auto& row : ReadTsv(kInvalid + "/KINEVO_EXPECTED.tsv")) {
    ASSERT_EQ(row.size(), 2u);
    expected[row[0]] = row[1];
  }
  int files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kInvalid)) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".gltf" && ext != ".glb") continue;
    ++files;
    const std::string rel = fs::relative(entry.path(), kInvalid).string();
    Expected<ImportResult> r = ImportGltf(entry.path().string());
    ASSERT_TRUE(expected.count(rel)) << rel << " is not in KINEVO_EXPECTED.tsv";
    EXPECT_EQ(r.ok() ? "load" : "refuse", expected[rel]) << rel << ": " << r.message();
    if (!r.ok()) {
      EXPECT_NE(r.message().find(entry.path().filename().string()), std::string::npos)
          << r.message();
    }
  }
  EXPECT_EQ(files, static_cast<int>(expected.size()));
}

TEST(GltfInvalid, TinygltfRegressionInputs) {
  // #416: a short "URI" that tinygltf 2.7 turns into an ~8 EiB allocation.
  Expected<ImportResult> r = ImportGltf(kInvalid + "/tinygltf/tests/issue-416.gltf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("issue-416.gltf /asset/version:", 0), 0u) << r.message();
  // Out-of-range buffer view length, written as 1e300.
  r = ImportGltf(kInvalid + "/tinygltf/models/BoundsChecking/integer-out-of-bounds.gltf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message().rfind("integer-out-of-bounds.gltf /bufferViews/0/byteLength:", 0), 0u)
      << r.message();
  r = ImportGltf(kInvalid + "/tinygltf/models/BoundsChecking/invalid-buffer-view-index.gltf");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "invalid-buffer-view-index.gltf /bufferViews/0/buffer: the file has no buffers");
  r = ImportGltf(kInvalid + "/tinygltf/models/BoundsChecking/invalid-buffer-index.gltf");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("/bufferViews/"), std::string::npos) << r.message();
}

// --- Crafted inputs, one per guard.

std::string Glb(const std::string& json, const std::string& bin) {
  std::string j = json;
  while (j.size() % 4) j += ' ';
  std::string out = "glTF";
  auto u32 = [&](uint32_t v) {
    for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
  };
  u32(2);
  u32(static_cast<uint32_t>(12 + 8 + j.size() + (bin.empty() ? 0 : 8 + bin.size())));
  u32(static_cast<uint32_t>(j.size()));
  u32(0x4E4F534Au);
  out += j;
  if (!bin.empty()) {
    u32(static_cast<uint32_t>(bin.size()));
    u32(0x004E4942u);
    out += bin;
  }
  return out;
}

constexpr const char* kAsset = R"("asset": {"version": "2.0"})";

std::string Refusal(std::string_view bytes, const std::string& name = "bad.gltf") {
  Expected<ImportResult> r = ImportGltfFromMemory(bytes, name);
  EXPECT_FALSE(r.ok()) << "loaded: " << std::string(bytes.substr(0, 200));
  return r.ok() ? std::string() : r.message();
}

TEST(GltfGuard, DataUriSizeIsCheckedBeforeDecoding) {
  const std::string json =
      std::string("{") + kAsset +
      R"(, "buffers": [{"byteLength": 9223372036854775000, "uri": "data:application/octet-stream;base64,AAAA"}]})";
  EXPECT_EQ(Refusal(json).rfind("bad.gltf /buffers/0/byteLength:", 0), 0u);
  const std::string mismatch =
      std::string("{") + kAsset +
      R"(, "buffers": [{"byteLength": 4, "uri": "data:application/octet-stream;base64,AAAA"}]})";
  EXPECT_EQ(Refusal(mismatch),
            "bad.gltf /buffers/0/byteLength: 4 bytes declared, but the data URI holds 3");
  const std::string bad64 =
      std::string("{") + kAsset +
      R"(, "buffers": [{"byteLength": 3, "uri": "data:application/octet-stream;base64,AA*A"}]})";
  EXPECT_EQ(Refusal(bad64), "bad.gltf /buffers/0/uri: data URI is not valid base64");
}

TEST(GltfGuard, ImageUrisAreCheckedThoughImagesAreNotRead) {
  // issue-416's URI with a valid asset: refused before tinygltf decodes it.
  EXPECT_EQ(
      Refusal(R"({"images":[{"uri":"%!QAAAQAAA5"}],"asset":{"version":"2.0"}})", "issue-416.gltf"),
      "issue-416.gltf /images/0/uri: '%!QAAAQAAA5' is not a valid URI (bad percent-encoding)");
  EXPECT_EQ(Refusal(R"({"images":[{"uri":"../../etc/passwd"}],"asset":{"version":"2.0"}})"),
            "bad.gltf /images/0/uri: '../../etc/passwd' leaves the asset's folder (..); Kinevo "
            "reads only files inside it");
}

TEST(GltfGuard, UrisMayNotLeaveTheFolderOrNameADirectory) {
  const fs::path dir =
      fs::temp_directory_path() / ("kinevo_gltf_guard_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "asset" / "sub");
  { std::ofstream(dir / "secret.bin") << "0123456789"; }
  auto write = [&](const std::string& name, const std::string& uri) {
    std::ofstream(dir / "asset" / name)
        << "{" << kAsset << R"(, "buffers": [{"byteLength": 4, "uri": ")" << uri << R"("}]})";
    return (dir / "asset" / name).string();
  };
  Expected<ImportResult> r = ImportGltf(write("up.gltf", "../secret.bin"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "up.gltf /buffers/0/uri: '../secret.bin' leaves the asset's folder (..); Kinevo reads "
            "only files inside it");
  r = ImportGltf(write("up2.gltf", "sub/%2E%2E/%2E%2E/secret.bin"));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("leaves the asset's folder"), std::string::npos) << r.message();
  r = ImportGltf(write("abs.gltf", (dir / "secret.bin").string()));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("abs.gltf /buffers/0/uri:"), std::string::npos);
  EXPECT_NE(r.message().find("absolute path"), std::string::npos);
  r = ImportGltf(write("dir.gltf", "sub"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(), "dir.gltf /buffers/0/uri: 'sub' names a directory, not a file");
  r = ImportGltf(write("pct.gltf", "a%zz.bin"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "pct.gltf /buffers/0/uri: 'a%zz.bin' is not a valid URI (bad percent-encoding)");
  { std::ofstream(dir / "asset" / "short.bin") << "01"; }
  r = ImportGltf(write("short.gltf", "short.bin"));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.message(),
            "short.gltf /buffers/0/uri: 'short.bin' has 2 bytes but byteLength says 4");
  fs::remove_all(dir);
}

TEST(GltfGuard, GlbContainerIsChecked) {
  const std::string ok = Glb(std::string("{") + kAsset + "}", "");
  Expected<ImportResult> r = ImportGltfFromMemory(ok, "ok.glb");
  EXPECT_TRUE(r.ok()) << r.message();
  std::string lying = ok;
  lying[12] = static_cast<char>(0xff);  // JSON chunk longer than the file
  lying[13] = static_cast<char>(0xff);
  EXPECT_EQ(Refusal(lying, "lying.glb"),
            "lying.glb: GLB chunk 0 claims 65535 bytes, more than the file holds");
  std::string wrong_total = ok;
  wrong_total[8] = static_cast<char>(wrong_total[8] + 4);
  EXPECT_NE(Refusal(wrong_total, "total.glb").find("total.glb: GLB header says"),
            std::string::npos);
  const std::string no_bin =
      Glb(std::string("{") + kAsset + R"(, "buffers": [{"byteLength": 8}]})", "");
  EXPECT_EQ(Refusal(no_bin, "nobin.glb"),
            "nobin.glb /buffers/0: refers to the GLB's BIN chunk, but the file has none");
  const std::string small_bin =
      Glb(std::string("{") + kAsset + R"(, "buffers": [{"byteLength": 8}]})", std::string(4, '\0'));
  EXPECT_EQ(Refusal(small_bin, "small.glb"),
            "small.glb /buffers/0/byteLength: 8 bytes, but the BIN chunk holds only 4");
  EXPECT_EQ(Refusal(std::string("glTF\x02\0\0", 7), "short.glb"),
            "short.glb: GLB header is truncated (7 of 12 bytes)");
}

TEST(GltfGuard, JsonDepthSyntaxAndVersion) {
  std::string deep = std::string("{") + kAsset + ", \"extras\": ";
  for (int i = 0; i < 100000; ++i) deep += '[';
  EXPECT_EQ(Refusal(deep), "bad.gltf: JSON nests deeper than 64 levels");
  EXPECT_NE(Refusal("{\"asset\": ").find("bad.gltf: invalid JSON at byte"), std::string::npos);
  EXPECT_EQ(Refusal(R"({"asset": {"version": "3.0"}})"),
            "bad.gltf /asset/version: glTF 3.0 is not supported; Kinevo reads glTF 2.x");
  EXPECT_EQ(Refusal(R"({"nodes": []})"), "bad.gltf /asset: missing; every glTF file must have one");
  EXPECT_EQ(Refusal("[]"), "bad.gltf /: the JSON root must be an object");
}

TEST(GltfGuard, NodeCyclesAndSharedChildrenAreRefused) {
  const std::string cycle =
      std::string("{") + kAsset +
      R"(, "nodes": [{"children": [1]}, {"children": [0]}], "skins": [{"joints": [0, 1]}]})";
  EXPECT_NE(Refusal(cycle).find("is part of a cycle of children"), std::string::npos);
  const std::string shared =
      std::string("{") + kAsset +
      R"(, "nodes": [{"children": [2]}, {"children": [2]}, {}], "skins": [{"joints": [2]}]})";
  EXPECT_EQ(Refusal(shared),
            "bad.gltf /nodes/1/children/0: node 2 already has parent 0; glTF nodes form trees");
  const std::string missing = std::string("{") + kAsset + R"(, "nodes": [{"children": [7]}]})";
  EXPECT_EQ(Refusal(missing), "bad.gltf /nodes/0/children/0: node 7 does not exist");
}

// One node rotated by a LINEAR sampler whose accessors the cases below break.
std::string AnimatedNode(const std::string& input_accessor, const std::string& output_accessor,
                         size_t bin_size) {
  return std::string("{") + kAsset + R"(, "nodes": [{"name": "n"}],
    "buffers": [{"byteLength": )" +
         std::to_string(bin_size) + R"(}],
    "bufferViews": [{"buffer": 0, "byteLength": )" +
         std::to_string(bin_size) + R"(}],
    "accessors": [)" +
         input_accessor + ", " + output_accessor + R"(],
    "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}],
                    "samplers": [{"input": 0, "output": 1}]}]})";
}

std::string Floats(std::initializer_list<float> v) {
  std::string out(v.size() * 4, '\0');
  size_t i = 0;
  for (float f : v) std::memcpy(&out[4 * i++], &f, 4);
  return out;
}

TEST(GltfGuard, AccessorsAndSamplersAreBoundsChecked) {
  const std::string bin =
      Floats({0, 1, 0, 0, 0, 1, 0, 0.7071f, 0, 0.7071f});  // 2 times, 2 quaternions
  const std::string times =
      R"({"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]})";
  const std::string quats =
      R"({"bufferView": 0, "byteOffset": 8, "componentType": 5126, "count": 2, "type": "VEC4"})";
  Expected<ImportResult> good =
      ImportGltfFromMemory(Glb(AnimatedNode(times, quats, bin.size()), bin), "good.glb");
  ASSERT_TRUE(good.ok()) << good.message();
  ASSERT_EQ(good->clips.size(), 1u);
  EXPECT_FLOAT_EQ(good->clips[0].duration, 1.0f);

  const std::string too_many =
      R"({"bufferView": 0, "byteOffset": 8, "componentType": 5126, "count": 3, "type": "VEC4"})";
  EXPECT_EQ(Refusal(Glb(AnimatedNode(times, too_many, bin.size()), bin), "range.glb"),
            "range.glb /accessors/1: 3 elements starting at byte 8 do not fit in buffer view 0 (40 "
            "bytes)");
  const std::string huge =
      R"({"bufferView": 0, "byteOffset": 8, "componentType": 5126, "count": 4611686018427387904, "type": "VEC4"})";
  EXPECT_NE(Refusal(Glb(AnimatedNode(times, huge, bin.size()), bin), "huge.glb")
                .find("huge.glb /accessors/1/count:"),
            std::string::npos);
  const std::string vec3 =
      R"({"bufferView": 0, "byteOffset": 8, "componentType": 5126, "count": 2, "type": "VEC3"})";
  EXPECT_EQ(Refusal(Glb(AnimatedNode(times, vec3, bin.size()), bin), "type.glb"),
            "type.glb /accessors/1/type: has 3 components per element; "
            "/animations/0/samplers/0/output needs 4");
  const std::string one =
      R"({"bufferView": 0, "byteOffset": 8, "componentType": 5126, "count": 1, "type": "VEC4"})";
  EXPECT_EQ(Refusal(Glb(AnimatedNode(times, one, bin.size()), bin), "count.glb"),
            "count.glb /animations/0/samplers/0/output: has 1 elements; 2 keys with LINEAR need 2");
  const std::string backwards = Floats({1, 0, 0, 0, 0, 1, 0, 0.7071f, 0, 0.7071f});
  EXPECT_EQ(Refusal(Glb(AnimatedNode(times, quats, backwards.size()), backwards), "order.glb"),
            "order.glb /accessors/0: key times must not decrease (key 1)");
}

TEST(GltfGuard, MorphWeightsAloneAreRefusedNamingThem) {
  Expected<ImportResult> r =
      ImportGltf(std::string(KINEVO_TEST_DATA_DIR) +
                 "/gltf/AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("AnimatedMorphCube.glb: nothing Kinevo can import"), std::string::npos)
      << r.message();
  EXPECT_NE(r.message().find("/animations/0/channels/0: morph target weights"), std::string::npos)
      << r.message();
  GltfImportOptions strict;
  strict.strict = true;
  r = ImportGltf(std::string(KINEVO_TEST_DATA_DIR) +
                     "/gltf/InterpolationTest/glTF-Binary/InterpolationTest.glb",
                 strict);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.message().find("scale animation of node"), std::string::npos) << r.message();
}

}  // namespace
}  // namespace kinevo::core
