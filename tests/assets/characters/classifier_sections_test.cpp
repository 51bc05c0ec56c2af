#include "assets/characters/classifier_sections.h"

#include <fstream>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "assets/characters/humanoid.h"
#include "assets/characters/walker.h"

namespace kinevo::assets {
namespace {

// Every DOF of the skeleton appears in exactly one section, except the
// root's ground-plane DOFs, which appear in none.
void ExpectPartitionWithoutGroundPlane(const core::Skeleton& skeleton,
                                       const std::vector<SectionDofNames>& sections) {
  std::multiset<std::string> seen;
  for (const SectionDofNames& s : sections) {
    for (const std::string& dof : s.dofs) {
      EXPECT_GE(skeleton.FindDof(dof), 0) << dof;
      seen.insert(dof);
    }
  }
  for (int d = 0; d < skeleton.DofCount(); ++d) {
    const std::string& name = skeleton.dof(d).name;
    const bool ground = name == "hips.tx" || name == "hips.tz" || name == "hips.ry";
    EXPECT_EQ(seen.count(name), ground ? 0u : 1u) << name;
  }
}

TEST(ClassifierSections, HumanoidHasFiveLimbSectionsWithoutTheGroundPlane) {
  const auto sections = ClassifierSections(kHumanoidName);
  ASSERT_EQ(sections.size(), 5u);
  EXPECT_EQ(sections[0].name, "left_leg");
  EXPECT_EQ(sections[4].name, "spine_head");
  EXPECT_EQ(sections[0].dofs.front(), "l_thigh.rx");
  EXPECT_EQ(sections[4].dofs.front(), "hips.ty");
  ExpectPartitionWithoutGroundPlane(MakeHumanoid(), sections);
}

TEST(ClassifierSections, WalkerKeepsHeightButNotTravel) {
  const auto sections = ClassifierSections(kWalkerName);
  ASSERT_EQ(sections.size(), 5u);
  EXPECT_EQ(sections[4].dofs, std::vector<std::string>{"hips.ty"});
  ExpectPartitionWithoutGroundPlane(MakeWalker(), sections);
}

TEST(ClassifierSections, OtherCharactersHaveNone) {
  EXPECT_TRUE(ClassifierSections("robot").empty());
}

// The bundled dataset lists the humanoid's sections by DOF name; they must
// be the ones train would use without them.
TEST(ClassifierSections, BundledDatasetListsTheHumanoidSections) {
  std::ifstream in(std::string(KINEVO_TEST_DATA_DIR) + "/learn/standard_motions.json");
  ASSERT_TRUE(in.good());
  const nlohmann::json dataset = nlohmann::json::parse(in, nullptr, false);
  ASSERT_FALSE(dataset.is_discarded());
  const auto sections = ClassifierSections(kHumanoidName);
  ASSERT_EQ(dataset["sections"].size(), sections.size());
  for (size_t s = 0; s < sections.size(); ++s) {
    EXPECT_EQ(dataset["sections"][s]["name"], sections[s].name);
    EXPECT_EQ(dataset["sections"][s]["dofs"].get<std::vector<std::string>>(), sections[s].dofs);
  }
}

}  // namespace
}  // namespace kinevo::assets
