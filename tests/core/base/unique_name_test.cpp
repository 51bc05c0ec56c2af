// UniqueName: the one rule for names that must not clash.
#include "core/base/unique_name.h"

#include <gtest/gtest.h>

namespace kinevo::core {
namespace {

TEST(UniqueName, AnEmptyNameIsNamedUnnamed) {
  EXPECT_EQ(UniqueName("", {}), "unnamed");
  EXPECT_EQ(UniqueName("", {"unnamed"}), "unnamed (2)");
  EXPECT_EQ(UniqueName("", {"unnamed"}, NameNumbering::kUnderscore), "unnamed_2");
}

TEST(UniqueName, AFreeNameStaysAndATakenOneIsNumbered) {
  EXPECT_EQ(UniqueName("walk", {}), "walk");
  EXPECT_EQ(UniqueName("walk", {"walk"}), "walk (2)");
  EXPECT_EQ(UniqueName("walk", {"walk", "walk (2)"}), "walk (3)");
  // A gap is filled: the first free number wins.
  EXPECT_EQ(UniqueName("walk", {"walk", "walk (3)"}), "walk (2)");
}

TEST(UniqueName, JointNamesStayOneWord) {
  EXPECT_EQ(UniqueName("hip", {"hip"}, NameNumbering::kUnderscore), "hip_2");
  EXPECT_EQ(UniqueName("hip", {"hip", "hip_2"}, NameNumbering::kUnderscore), "hip_3");
  // The other spelling does not count as taken.
  EXPECT_EQ(UniqueName("hip", {"hip", "hip (2)"}, NameNumbering::kUnderscore), "hip_2");
}

}  // namespace
}  // namespace kinevo::core
