#pragma once

// When the editor may sleep until the next input event instead of drawing
// frames nobody needs. Drawing as fast as the machine allows while nothing
// changes would keep both cores of a software-rendered machine busy (and take
// them from a GA run or a render job). The editor draws every frame while it
// is busy (playing, a mouse button held, an automated run) and for a short
// while after the last input, so hover highlights and ImGui's own animations
// settle; otherwise it waits for events, waking at least every kIdleTimeout
// seconds so background jobs (autosave, rendering) report progress.
namespace kinevo::ui {

class FramePacer {
 public:
  static constexpr int kAwakeFrames = 30;
  static constexpr double kIdleTimeout = 0.25;  // seconds

  // How long to wait for events before the next frame (0: poll and draw now).
  double WaitSeconds(bool busy) {
    if (busy) awake_ = kAwakeFrames;
    return awake_ > 0 ? 0.0 : kIdleTimeout;
  }
  // After waiting `waited` of `timeout` seconds for events: a wait cut short
  // means input arrived, so the editor stays awake for a while.
  void AfterWait(double timeout, double waited) {
    if (timeout <= 0.0) {
      if (awake_ > 0) --awake_;
    } else if (waited < timeout * 0.9) {
      awake_ = kAwakeFrames;
    }
  }
  bool awake() const { return awake_ > 0; }

 private:
  int awake_ = kAwakeFrames;
};

}  // namespace kinevo::ui
