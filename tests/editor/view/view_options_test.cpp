// The view options' JSON in the preferences file: round trip, defaults for
// absent members, and bad values named by their JSON path.
#include "ui/view/view_options.h"

#include <gtest/gtest.h>

#include "ui/preferences.h"

namespace kinevo::ui {
namespace {

core::Status Read(const std::string& text, ViewOptions* options) {
  const nlohmann::json j = nlohmann::json::parse(text);
  return ViewOptionsFromJson(core::JsonCursor(j, "prefs.json", "/view"), options);
}

TEST(ViewOptionsJson, AnUnknownKeyIsRefusedByName) {
  ViewOptions v;
  const core::Status s = Read(R"({"onion": {"befor": 3}})", &v);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.message(), "prefs.json /view/onion/befor: unknown key");
}

TEST(ViewOptionsJson, ACountOutOfRangeIsRefusedAndChangesNothing) {
  ViewOptions v;
  const core::Status s = Read(R"({"paths": {"enabled": true}, "onion": {"before": 99}})", &v);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.message(), "prefs.json /view/onion/before: expected an integer in [0, 20], got 99");
  EXPECT_EQ(v, ViewOptions{});
}

TEST(ViewOptionsJson, AColourMustBeThreeChannelsInZeroToOne) {
  ViewOptions v;
  core::Status s = Read(R"({"onion": {"past_color": [1, 0]}})", &v);
  ASSERT_FALSE(s);
  EXPECT_EQ(
      s.message(),
      "prefs.json /view/onion/past_color: expected a colour [r, g, b] with channels in [0, 1]");
  s = Read(R"({"paths": {"future_color": [0, 2, 0]}})", &v);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.message(), "prefs.json /view/paths/future_color/1: expected a channel in [0, 1]");
}

TEST(ViewOptionsJson, AbsentMembersKeepTheirValues) {
  ViewOptions v;
  v.onion.step = 7;
  ASSERT_TRUE(Read(R"({"onion": {"enabled": true}})", &v));
  EXPECT_TRUE(v.onion.enabled);
  EXPECT_EQ(v.onion.step, 7);
  EXPECT_EQ(v.paths, MotionPathOptions{});
}

TEST(ViewOptionsJson, RoundTripsThroughThePreferencesFile) {
  EditorPreferences p;
  p.view.onion = {true, 5, 4, 2, true, true, 0.7f, {0.1f, 0.2f, 0.3f}, {0.4f, 0.5f, 0.6f}};
  p.view.paths = {true, 12, 24, true, false, {1.0f, 0.0f, 0.5f}, {0.0f, 1.0f, 0.25f}};
  const core::Expected<EditorPreferences> back =
      PreferencesFromJson(PreferencesToJson(p), "prefs.json");
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->view, p.view);
}

TEST(ViewOptionsJson, APreferencesFileWithABadViewNamesThePath) {
  const core::Expected<EditorPreferences> p =
      PreferencesFromJson(R"({"version": 1, "view": {"paths": {"before": -1}}})", "prefs.json");
  ASSERT_FALSE(p);
  EXPECT_EQ(p.message(), "prefs.json /view/paths/before: expected an integer in [0, 600], got -1");
}

}  // namespace
}  // namespace kinevo::ui
