#include "ui/script/monkey.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <iterator>

namespace kinevo::ui {
namespace {

std::string PointText(glm::vec2 p) {
  char text[48];
  std::snprintf(text, sizeof(text), "%.0f,%.0f", p.x, p.y);
  return text;
}

// What a user presses in an editor: every key of ui/input/keys.h but the
// modifiers on their own.
constexpr Key kFirstKey = Key::kA;
constexpr Key kLastKey = Key::kKeypadDecimal;

}  // namespace

glm::vec2 Monkey::Point(glm::vec2 window, const std::map<std::string, glm::vec2>& anchors,
                        std::string* name) {
  name->clear();
  if (!anchors.empty() && rng_.Bernoulli(0.5)) {
    auto it = anchors.begin();
    std::advance(it, static_cast<std::ptrdiff_t>(rng_.Below(anchors.size())));
    *name = it->first;
    // A few pixels off, as a hand would land.
    return it->second + glm::vec2(rng_.Uniform(-3.0, 3.0), rng_.Uniform(-3.0, 3.0));
  }
  return {static_cast<float>(rng_.Uniform(0.0, window.x)),
          static_cast<float>(rng_.Uniform(0.0, window.y))};
}

KeyChord Monkey::Chord() {
  KeyChord c;
  const int first = static_cast<int>(kFirstKey), last = static_cast<int>(kLastKey);
  c.key = static_cast<Key>(rng_.UniformInt(first, last));
  // Most presses are plain; shortcuts with modifiers come often enough to
  // reach undo, redo, copy, paste and the menus' chords.
  c.ctrl = rng_.Bernoulli(0.2);
  c.shift = rng_.Bernoulli(0.15);
  c.alt = rng_.Bernoulli(0.05);
  return c;
}

MonkeyAction Monkey::Next(glm::vec2 window, const std::map<std::string, glm::vec2>& anchors) {
  MonkeyAction a;
  using Frame = UiScript::InputFrame;
  const double roll = rng_.Uniform();
  std::string anchor;
  if (roll < 0.40) {  // click, mostly left, sometimes right (context menus) or middle
    const glm::vec2 p = Point(window, anchors, &anchor);
    const double b = rng_.Uniform();
    const int button = b < 0.8 ? 0 : b < 0.95 ? 1 : 2;
    Frame f;
    f.move = true;
    f.mouse = p;
    if (rng_.Bernoulli(0.1)) f.key.shift = true;
    if (rng_.Bernoulli(0.05)) f.key.ctrl = true;
    a.frames.push_back(f);
    f.buttons[button] = true;
    a.frames.push_back(f);
    f.buttons[button] = false;
    a.frames.push_back(f);
    // A double click now and then (tracks open a strip's clip on one).
    if (button == 0 && rng_.Bernoulli(0.08)) {
      f.buttons[0] = true;
      a.frames.push_back(f);
      f.buttons[0] = false;
      a.frames.push_back(f);
    }
    static constexpr std::array<const char*, 3> kButtons = {"", " right", " middle"};
    a.description =
        "click " + PointText(p) + (anchor.empty() ? "" : " (@" + anchor + ")") + kButtons[button];
  } else if (roll < 0.62) {  // drag: orbit, box select, key and handle moves, sliders, strips
    const glm::vec2 from = Point(window, anchors, &anchor);
    glm::vec2 to = rng_.Bernoulli(0.5)
                       ? from + glm::vec2(rng_.Normal() * 60.0, rng_.Normal() * 60.0)
                       : glm::vec2(rng_.Uniform(0.0, window.x), rng_.Uniform(0.0, window.y));
    to = glm::clamp(to, glm::vec2(0.0f), window - 1.0f);
    const double b = rng_.Uniform();
    const int button = b < 0.75 ? 0 : b < 0.85 ? 1 : 2;
    const int steps = rng_.UniformInt(2, 12);
    Frame f;
    f.move = true;
    f.mouse = from;
    f.key.ctrl = rng_.Bernoulli(0.1);
    f.key.shift = rng_.Bernoulli(0.1);
    f.key.alt = rng_.Bernoulli(0.05);
    a.frames.push_back(f);
    f.buttons[button] = true;
    a.frames.push_back(f);
    for (int i = 1; i <= steps; ++i) {
      f.mouse = from + (to - from) * (static_cast<float>(i) / steps);
      a.frames.push_back(f);
    }
    // Sometimes a key or the right button lands mid-drag (Esc, right click
    // cancel; S scales).
    if (rng_.Bernoulli(0.1)) {
      Frame interrupt = f;
      interrupt.key = KeyChord{rng_.Bernoulli(0.5) ? Key::kEscape : Chord().key};
      a.frames.push_back(interrupt);
    }
    f.buttons[button] = false;
    a.frames.push_back(f);
    a.description = "drag " + PointText(from) + (anchor.empty() ? "" : " (@" + anchor + ")") +
                    " -> " + PointText(to) + " button " + std::to_string(button);
  } else if (roll < 0.87) {  // a key with modifiers
    Frame f;
    f.key = Chord();
    a.frames.push_back(f);
    a.frames.push_back(Frame{});
    a.description = std::string("press ") + (f.key.ctrl ? "ctrl+" : "") +
                    (f.key.shift ? "shift+" : "") + (f.key.alt ? "alt+" : "") +
                    std::string(KeyName(f.key.key));
  } else if (roll < 0.94) {  // wheel over a point: zoom, scroll
    Frame f;
    f.move = true;
    f.mouse = Point(window, anchors, &anchor);
    a.frames.push_back(f);
    f.move = false;
    f.wheel = static_cast<float>(rng_.UniformInt(-3, 3));
    f.key.ctrl = rng_.Bernoulli(0.3);
    a.frames.push_back(f);
    a.description = "wheel " + std::to_string(static_cast<int>(f.wheel)) + " at " +
                    PointText(a.frames.front().mouse);
  } else if (roll < 0.98) {  // typing into whatever field has focus
    static constexpr char kCharacters[] = "0123456789.-+e abcxyz_/";
    Frame f;
    const int n = rng_.UniformInt(1, 6);
    for (int i = 0; i < n; ++i) f.text += kCharacters[rng_.Below(sizeof(kCharacters) - 1)];
    a.frames.push_back(f);
    a.frames.push_back(Frame{});
    a.description = "type '" + f.text + "'";
  } else {  // a pause: let playback, jobs and animations run
    const int n = rng_.UniformInt(1, 20);
    a.frames.assign(n, Frame{});
    a.description = "wait " + std::to_string(n);
  }
  return a;
}

}  // namespace kinevo::ui
