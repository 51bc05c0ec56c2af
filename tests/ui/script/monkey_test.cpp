// The editor monkey's action stream (ui/script/monkey.h), without a window:
// a seed gives the same actions, points stay in the window, about half aim
// at published anchors, and every action is whole (buttons released).
#include "ui/script/monkey.h"

#include <map>
#include <set>

#include <gtest/gtest.h>

namespace kinevo::ui {
namespace {

const glm::vec2 kWindow{1280.0f, 720.0f};

std::map<std::string, glm::vec2> Anchors() {
  return {{"menu:File", {20, 10}}, {"joint:l_knee", {600, 400}}, {"curve.key:3", {900, 600}}};
}

TEST(Monkey, ASeedGivesTheSameActionsAndAnotherSeedOthers) {
  Monkey a(7), b(7), c(8);
  int differ = 0;
  for (int i = 0; i < 200; ++i) {
    const MonkeyAction x = a.Next(kWindow, Anchors()), y = b.Next(kWindow, Anchors());
    const MonkeyAction z = c.Next(kWindow, Anchors());
    ASSERT_EQ(x.description, y.description) << "action " << i;
    ASSERT_EQ(x.frames.size(), y.frames.size());
    differ += x.description != z.description;
  }
  EXPECT_GT(differ, 150);
}

TEST(Monkey, ActionsStayInTheWindowReleaseTheirButtonsAndMixEveryKind) {
  Monkey m(1);
  std::set<std::string> kinds;
  int aimed = 0, pointed = 0;
  for (int i = 0; i < 2000; ++i) {
    const MonkeyAction act = m.Next(kWindow, Anchors());
    ASSERT_FALSE(act.frames.empty()) << act.description;
    kinds.insert(act.description.substr(0, act.description.find(' ')));
    for (const UiScript::InputFrame& f : act.frames) {
      if (!f.move) continue;
      // Anchors are hit within 3 px, so a point may lie that far outside.
      ASSERT_GE(f.mouse.x, -3.0f) << act.description;
      ASSERT_LE(f.mouse.x, kWindow.x + 3.0f) << act.description;
      ASSERT_GE(f.mouse.y, -3.0f) << act.description;
      ASSERT_LE(f.mouse.y, kWindow.y + 3.0f) << act.description;
    }
    const UiScript::InputFrame& last = act.frames.back();
    EXPECT_FALSE(last.buttons[0] || last.buttons[1] || last.buttons[2]) << act.description;
    if (act.description.rfind("click", 0) == 0 || act.description.rfind("drag", 0) == 0) {
      ++pointed;
      aimed += act.description.find("(@") != std::string::npos;
    }
  }
  EXPECT_EQ(kinds, (std::set<std::string>{"click", "drag", "press", "wheel", "type", "wait"}));
  // Half the clicks and drags aim at an anchor.
  EXPECT_NEAR(static_cast<double>(aimed) / pointed, 0.5, 0.05);
}

TEST(Monkey, WithoutAnchorsEveryPointIsAnywhere) {
  Monkey m(3);
  for (int i = 0; i < 300; ++i) {
    const MonkeyAction act = m.Next(kWindow, {});
    EXPECT_EQ(act.description.find("(@"), std::string::npos) << act.description;
  }
}

}  // namespace
}  // namespace kinevo::ui
