#include "learn/classifier/dataset.h"

#include "core/project/project_io.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/temp_dir.h"
#include "core/skeleton/skeleton_builder.h"

namespace kinevo::learn {
namespace {

std::string TempPath(const std::string& name) {
  return (kinevo::testing::TestTempDir("kinevo_dataset_test") / name).string();
}

nlohmann::json SmallDataset() {
  return nlohmann::json::parse(R"({
    "format": "kinevo-motion-dataset",
    "version": 1,
    "sections": [{"name": "legs", "dofs": [0, 1]}, {"name": "arms", "dofs": [2]}],
    "examples": [
      {"label": "walk", "name": "w1", "frame_rate": 24,
       "frames": [[0.0, 0.5, 1.0], [0.1, 0.4, 1.0], [0.2, 0.3, 1.0]]},
      {"label": "wave", "frames": [[0, 0, 0, 7], [1, 1, 1, 7]], "dof_count": 3,
       "section_labels": {"legs": "walk"}}
    ]
  })");
}

TEST(Dataset, ParsesInlineExamples) {
  auto dataset = DatasetFromJson(SmallDataset(), "d.json", "");
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  ASSERT_EQ(dataset->examples.size(), 2u);
  ASSERT_EQ(dataset->sections.size(), 2u);
  EXPECT_EQ(dataset->sections[1].name, "arms");
  const LabelledMotion& walk = dataset->examples[0];
  EXPECT_EQ(walk.label, "walk");
  EXPECT_EQ(walk.name, "w1");
  EXPECT_EQ(walk.clip.frame_count(), 3);
  EXPECT_EQ(walk.clip.channel_count(), 3);
  EXPECT_EQ(walk.clip.dof_count(), 3);
  EXPECT_EQ(walk.clip.frame_rate(), 24.0f);
  EXPECT_FLOAT_EQ(walk.clip.at(2, 0), 0.2f);
  EXPECT_FLOAT_EQ(walk.clip.at(1, 1), 0.4f);
  const LabelledMotion& wave = dataset->examples[1];
  EXPECT_EQ(wave.clip.dof_count(), 3);
  EXPECT_EQ(wave.clip.channel_count(), 4);
  EXPECT_EQ(wave.clip.environment_names().size(), 1u);
  EXPECT_EQ(wave.clip.frame_rate(), 30.0f);  // the default
  EXPECT_EQ(wave.section_labels.at("legs"), "walk");
}

TEST(Dataset, LabelsAreTheStandardOnesThenUserLabelsInOrderOfUse) {
  auto dataset = DatasetFromJson(SmallDataset(), "d.json", "");
  ASSERT_TRUE(dataset.ok());
  const std::vector<std::string> labels = DatasetLabels(*dataset);
  EXPECT_EQ(labels, (std::vector<std::string>{"walk", "run", "kick", "punch", "jump", "wave"}));
  nlohmann::json j = SmallDataset();
  j["labels"] = {"wave", "walk"};
  auto fixed = DatasetFromJson(j, "d.json", "");
  ASSERT_TRUE(fixed.ok()) << fixed.message();
  EXPECT_EQ(DatasetLabels(*fixed), (std::vector<std::string>{"wave", "walk"}));
}

struct BadDatasetCase {
  const char* name;
  std::function<void(nlohmann::json&)> damage;
  const char* message;
};

class BadDataset : public ::testing::TestWithParam<BadDatasetCase> {};

TEST_P(BadDataset, FailsWithTheJsonPath) {
  nlohmann::json j = SmallDataset();
  GetParam().damage(j);
  auto dataset = DatasetFromJson(j, "d.json", "");
  ASSERT_FALSE(dataset.ok());
  EXPECT_EQ(dataset.message(), GetParam().message);
}

INSTANTIATE_TEST_SUITE_P(
    Damaged, BadDataset,
    ::testing::Values(
        BadDatasetCase{"ShortFrame",
                       [](nlohmann::json& j) { j["examples"][0]["frames"][2].erase(1); },
                       "d.json /examples/0/frames/2: expected 3 values (as in frame 0), got 2"},
        BadDatasetCase{"StringValue",
                       [](nlohmann::json& j) { j["examples"][1]["frames"][1][3] = "seven"; },
                       "d.json /examples/1/frames/1/3: expected a number, got a string"},
        BadDatasetCase{"NoLabel", [](nlohmann::json& j) { j["examples"][0].erase("label"); },
                       "d.json /examples/0: missing member \"label\""},
        BadDatasetCase{"NoMotion", [](nlohmann::json& j) { j["examples"][0].erase("frames"); },
                       "d.json /examples/0: missing the motion: give \"project\" + \"clip\", "
                       "\"bvh\", \"gltf\" or inline \"frames\""},
        BadDatasetCase{"BothMotions",
                       [](nlohmann::json& j) {
                         j["examples"][0]["project"] = "demo.kinevo";
                         j["examples"][0]["clip"] = "walk";
                       },
                       "d.json /examples/0: give one motion source (\"project\" + \"clip\", "
                       "\"bvh\", \"gltf\" or inline \"frames\"), not \"project\" and "
                       "\"frames\""},
        BadDatasetCase{"CaptureWithoutCharacter",
                       [](nlohmann::json& j) {
                         j["examples"][0].erase("frames");
                         j["examples"][0]["bvh"] = "walk.bvh";
                       },
                       "d.json /examples/0/bvh: a capture needs the dataset's \"character\" to "
                       "be retargeted onto"},
        BadDatasetCase{"DofNameWithoutCharacter",
                       [](nlohmann::json& j) { j["sections"][1]["dofs"] = {"l_knee.rx"}; },
                       "d.json /sections/1/dofs/0: a DOF or joint given by name needs the "
                       "dataset's \"character\""},
        BadDatasetCase{"UnknownSplit", [](nlohmann::json& j) { j["examples"][0]["split"] = "dev"; },
                       "d.json /examples/0/split: expected \"train\" or \"test\", got \"dev\""},
        BadDatasetCase{"MirrorWithoutCharacter",
                       [](nlohmann::json& j) { j["examples"][0]["mirror"] = true; },
                       "d.json /examples/0/mirror: mirroring needs the dataset's \"character\""},
        BadDatasetCase{"FirstBinTooLarge",
                       [](nlohmann::json& j) {
                         j["spectrum"] = {{"bin_count", 8}, {"first_bin", 30}};
                       },
                       "d.json /spectrum: spectrum first_bin: expected 0 .. 25 (first_bin + "
                       "bin_count <= 33), got 30"},
        BadDatasetCase{"SectionBeyondChannels",
                       [](nlohmann::json& j) { j["sections"][1]["dofs"] = {5}; },
                       "d.json /examples/0: section \"arms\" uses DOF 5 but this motion has 3 "
                       "channels"},
        BadDatasetCase{"UnknownSectionOverride",
                       [](nlohmann::json& j) {
                         j["examples"][1]["section_labels"] = {{"tail", "walk"}};
                       },
                       "d.json /examples/1/section_labels: names unknown section \"tail\""},
        BadDatasetCase{
            "LabelNotListed",
            [](nlohmann::json& j) {
              j["labels"] = {"walk", "run"};
            },
            "d.json /examples/1/label: label \"wave\" is not in the dataset's \"labels\""},
        BadDatasetCase{"DofCountTooLarge",
                       [](nlohmann::json& j) { j["examples"][1]["dof_count"] = 9; },
                       "d.json /examples/1/dof_count: expected an integer in [1, 4], got 9"},
        BadDatasetCase{"WrongFormat", [](nlohmann::json& j) { j["format"] = "kinevo-mlp"; },
                       "d.json /format: expected \"kinevo-motion-dataset\", got \"kinevo-mlp\""},
        BadDatasetCase{"NewerVersion", [](nlohmann::json& j) { j["version"] = 3; },
                       "d.json /version: the dataset was written by a newer Kinevo (format "
                       "version 3; this build reads up to 1)"},
        BadDatasetCase{"DuplicateSection",
                       [](nlohmann::json& j) { j["sections"][1]["name"] = "legs"; },
                       "d.json /sections/1/name: section \"legs\" is defined twice"}),
    [](const ::testing::TestParamInfo<BadDatasetCase>& info) { return info.param.name; });

TEST(Dataset, MissingProjectNamesTheExample) {
  nlohmann::json j = SmallDataset();
  j["examples"][0].erase("frames");
  j["examples"][0]["project"] = "no_such_dir/none.kinevo";
  j["examples"][0]["clip"] = "walk";
  auto dataset = DatasetFromJson(j, "d.json", "");
  ASSERT_FALSE(dataset.ok());
  EXPECT_EQ(dataset.message().rfind("d.json /examples/0/project: cannot load the project: ", 0), 0u)
      << dataset.message();
}

TEST(Dataset, ReadsClipsFromAProjectRelativeToTheDatasetFile) {
  // A one-joint character with 2 DOFs and a 1 s clip at 10 fps keying only
  // the second DOF linearly from 0 to 1.
  core::SkeletonBuilder skeleton_builder;
  skeleton_builder.AddJoint("hip", -1, glm::vec3(0.0f), glm::quat(1, 0, 0, 0),
                            core::RotationOrder::kXYZ,
                            {core::DofSpec{core::DofKind::kRotateX, -1, 1, 0.25f},
                             core::DofSpec{core::DofKind::kRotateY, -1, 1, 0}});
  core::Skeleton skeleton = skeleton_builder.Build().value();
  ASSERT_TRUE(skeleton.Validate().ok());
  core::Project project;
  project.scene.AddCharacter("walker", skeleton);
  core::Clip clip;
  clip.name = "swing";
  clip.character = "walker";
  clip.duration = 1.0f;
  clip.frame_rate = 10.0f;
  clip.GetOrAddChannel("hip.ry").curve =
      core::Curve({core::MakeKey(0.0f, 0.0f, core::Interpolation::kLinear),
                   core::MakeKey(1.0f, 1.0f, core::Interpolation::kLinear)});
  project.clips.push_back(clip);
  const std::filesystem::path dir = std::filesystem::path(TempPath("projects")) / "sub";
  std::filesystem::create_directories(dir);
  ASSERT_TRUE(core::SaveProject(project, (dir / "walker.kinevo").string()).ok());

  const std::string dataset_path = TempPath("with_project.json");
  std::ofstream(dataset_path) << R"({"format": "kinevo-motion-dataset", "version": 1,
    "examples": [{"label": "walk", "project": "projects/sub/walker.kinevo", "clip": "swing"}]})";
  auto dataset = LoadDataset(dataset_path);
  ASSERT_TRUE(dataset.ok()) << dataset.message();
  ASSERT_EQ(dataset->examples.size(), 1u);
  const LabelledMotion& m = dataset->examples[0];
  EXPECT_EQ(m.name, "swing");
  EXPECT_EQ(m.clip.frame_count(), 11);
  EXPECT_EQ(m.clip.dof_count(), 2);
  EXPECT_FLOAT_EQ(m.clip.at(4, 0), 0.25f);  // the unanimated DOF holds its default
  EXPECT_NEAR(m.clip.at(4, 1), 0.4f, 1e-6f);

  std::ofstream(dataset_path) << R"({"format": "kinevo-motion-dataset", "version": 1,
    "examples": [{"label": "walk", "project": "projects/sub/walker.kinevo", "clip": "run"}]})";
  auto missing = LoadDataset(dataset_path);
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find(" /examples/0/clip: project "), std::string::npos)
      << missing.message();
  EXPECT_NE(missing.message().find("has no clip \"run\""), std::string::npos) << missing.message();
}

TEST(Dataset, SaveThenLoadKeepsEveryExample) {
  auto dataset = DatasetFromJson(SmallDataset(), "d.json", "");
  ASSERT_TRUE(dataset.ok());
  const std::string path = TempPath("roundtrip.json");
  ASSERT_TRUE(SaveDataset(*dataset, path).ok());
  auto loaded = LoadDataset(path);
  ASSERT_TRUE(loaded.ok()) << loaded.message();
  ASSERT_EQ(loaded->examples.size(), 2u);
  EXPECT_EQ(loaded->sections, dataset->sections);
  for (size_t i = 0; i < 2; ++i) {
    const LabelledMotion& a = dataset->examples[i];
    const LabelledMotion& b = loaded->examples[i];
    EXPECT_EQ(a.label, b.label);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.section_labels, b.section_labels);
    EXPECT_EQ(a.clip.values(), b.clip.values());
    EXPECT_EQ(a.clip.dof_count(), b.clip.dof_count());
    EXPECT_EQ(a.clip.frame_rate(), b.clip.frame_rate());
  }
}

}  // namespace
}  // namespace kinevo::learn
